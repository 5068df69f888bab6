//! The road centreline: segments of constant curvature, in closed form so positions do not
//! accumulate integration error over a long scenario.

use super::spec::RoadSegment;

/// A pose on the plane: position and heading, world frame (x east, y north, heading from x
/// counter-clockwise).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Pose {
    /// x, m.
    pub x: f64,
    /// y, m.
    pub y: f64,
    /// Heading, rad.
    pub heading: f64,
}

#[derive(Clone, Copy, Debug)]
struct Piece {
    start_s: f64,
    curvature: f64,
    start: Pose,
}

/// The road: station 0 is at the world origin heading along x.
#[derive(Clone, Debug)]
pub struct Road {
    pieces: Vec<Piece>,
}

impl Road {
    /// The road from its segments; empty means straight.
    pub fn new(segments: &[RoadSegment]) -> Self {
        let mut pieces = Vec::with_capacity(segments.len().max(1));
        let mut start = Pose::default();
        let mut s = 0.0;
        for seg in segments {
            let curvature = if seg.radius == 0.0 {
                0.0
            } else {
                1.0 / seg.radius
            };
            let piece = Piece {
                start_s: s,
                curvature,
                start,
            };
            start = piece.pose_at(s + seg.length);
            s += seg.length;
            pieces.push(piece);
        }
        if pieces.is_empty() {
            pieces.push(Piece {
                start_s: 0.0,
                curvature: 0.0,
                start,
            });
        }
        Self { pieces }
    }

    fn piece(&self, s: f64) -> &Piece {
        // Stations before 0 extend the first piece backwards; beyond the end, the last piece
        // continues, so every station has a pose.
        let idx = self.pieces.partition_point(|p| p.start_s <= s);
        &self.pieces[idx.saturating_sub(1)]
    }

    /// Curvature at station `s`, 1/m, positive turning left.
    pub fn curvature(&self, s: f64) -> f64 {
        self.piece(s).curvature
    }

    /// Centreline pose at station `s`.
    pub fn pose(&self, s: f64) -> Pose {
        self.piece(s).pose_at(s)
    }
}

impl Piece {
    fn pose_at(&self, s: f64) -> Pose {
        let ds = s - self.start_s;
        let h0 = self.start.heading;
        if self.curvature.abs() < 1e-12 {
            Pose {
                x: self.start.x + ds * h0.cos(),
                y: self.start.y + ds * h0.sin(),
                heading: h0,
            }
        } else {
            let h = h0 + self.curvature * ds;
            Pose {
                x: self.start.x + (h.sin() - h0.sin()) / self.curvature,
                y: self.start.y - (h.cos() - h0.cos()) / self.curvature,
                heading: h,
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn quarter_circle_ends_where_geometry_says() {
        let r = 100.0;
        let road = Road::new(&[RoadSegment {
            length: r * core::f64::consts::FRAC_PI_2,
            radius: r,
        }]);
        let p = road.pose(r * core::f64::consts::FRAC_PI_2);
        assert!((p.x - r).abs() < 1e-9 && (p.y - r).abs() < 1e-9, "{p:?}");
        assert!((p.heading - core::f64::consts::FRAC_PI_2).abs() < 1e-12);
    }

    #[test]
    fn pieces_join_continuously() {
        let road = Road::new(&[
            RoadSegment {
                length: 50.0,
                radius: 0.0,
            },
            RoadSegment {
                length: 80.0,
                radius: -300.0,
            },
        ]);
        let a = road.pose(50.0 - 1e-9);
        let b = road.pose(50.0);
        assert!((a.x - b.x).abs() < 1e-6 && (a.y - b.y).abs() < 1e-6);
        assert!(road.curvature(60.0) < 0.0 && road.curvature(10.0) == 0.0);
        assert!(road.pose(-10.0).x < 0.0);
    }
}
