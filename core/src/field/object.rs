//! An object's complete field: EDRF = M·max(Σ p_i·DRP_i, DRP_occ) (paper eqs. 4–6 plus the
//! footprint occupancy term).

use super::mass::virtual_mass;
use super::mode::{check_probability, ModeField};
use super::occupancy::Footprint;
use super::RiskField;
use crate::capacity::MAX_MODES;
use crate::error::{finite, InputError, Quantity};
use crate::geometry::{Aabb, Vec2};
use crate::mode::Modes;
use crate::object::Object;
use crate::params::Params;

/// Smallest footprint side, m: radars report 0 for unmeasured sizes; a 0.2 m square is the
/// size of a post and keeps the occupancy term meaningful.
const MIN_SIZE: f32 = 0.2;
/// Largest footprint side, m (a road train is 53 m); larger values are radar garbage.
const MAX_SIZE: f32 = 60.0;
/// Largest accepted |position| component, m (the ARS408 reports up to 250 m).
const MAX_POSITION: f32 = 1000.0;
/// Largest accepted |relative velocity| component, m/s (the ARS408's VrelLong spans ±128).
const MAX_VELOCITY: f32 = 200.0;
/// Above this ground speed, m/s, the velocity direction is the footprint heading when the
/// radar reports none: slower, radar velocity noise makes the direction meaningless.
const HEADING_FROM_VELOCITY: f32 = 1.0;

/// Per mode, a bit mask of path segments (bit j = segment j).
pub type SegmentMasks = [u16; MAX_MODES];

/// The field of one object for one cycle.
#[derive(Clone, Debug, PartialEq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub struct ObjectField {
    modes: heapless::Vec<ModeField, MAX_MODES>,
    footprint: Footprint,
    /// The footprint's axis-aligned box, for the occupancy term of every bound.
    fp_box: Aabb,
    /// DRP inside the footprint, q·s_occ².
    occ_height: f32,
    /// 1/(2·edge²) of the occupancy's Gaussian edge.
    occ_inv2: f32,
    mass: f32,
    speed: f32,
    /// ln M, ln(number of modes), ln(q·s_occ²), for the log-domain bounds.
    ln_mass: f32,
    ln_modes: f32,
    ln_occ: f32,
}

impl ObjectField {
    /// The field of `object` with predicted `modes` (probabilities need not sum to 1; they are
    /// normalised here) when the ego drives at `ego_speed` m/s along its x axis (the object's
    /// ground velocity is `velocity_rel + (ego_speed, 0)`, the ARS408 convention).
    ///
    /// Rejects non-finite or absurd positions, velocities and path points, negative or
    /// non-finite probabilities and all-zero probabilities. Sizes outside 0.2…60 m are clamped
    /// (the radar reports 0 for "not measured"). An object without modes keeps its occupancy
    /// term.
    pub fn new(
        object: &Object,
        modes: &Modes,
        ego_speed: f32,
        params: &Params,
    ) -> Result<ObjectField, InputError> {
        let pos = object.position;
        if !pos.is_finite() {
            return Err(InputError::non_finite(Quantity::ObjectPosition));
        }
        if pos.x.abs() > MAX_POSITION || pos.y.abs() > MAX_POSITION {
            return Err(InputError::OutOfRange {
                what: Quantity::ObjectPosition,
                value: if pos.x.abs() > pos.y.abs() {
                    pos.x
                } else {
                    pos.y
                },
            });
        }
        let vel = object.velocity_rel;
        if !vel.is_finite() {
            return Err(InputError::non_finite(Quantity::ObjectVelocity));
        }
        if vel.x.abs() > MAX_VELOCITY || vel.y.abs() > MAX_VELOCITY {
            return Err(InputError::OutOfRange {
                what: Quantity::ObjectVelocity,
                value: if vel.x.abs() > vel.y.abs() {
                    vel.x
                } else {
                    vel.y
                },
            });
        }
        let ego_speed = crate::error::in_range(ego_speed, 0.0, 100.0, Quantity::EgoSpeed)?;
        let ground = vel + Vec2::new(ego_speed, 0.0);
        let speed = ground.norm();
        let axis = match object.heading {
            Some(h) => {
                let h = finite(h, Quantity::ObjectHeading)?;
                if h.abs() > 8.0 {
                    return Err(InputError::OutOfRange {
                        what: Quantity::ObjectHeading,
                        value: h,
                    });
                }
                {
                    let (c, s) = crate::geometry::trig::sincos(h);
                    Vec2::new(c, s)
                }
            }
            None if speed > HEADING_FROM_VELOCITY => ground * (1.0 / speed),
            None => Vec2::new(1.0, 0.0),
        };
        let length = finite(object.length, Quantity::ObjectSize)?.clamp(MIN_SIZE, MAX_SIZE);
        let width = finite(object.width, Quantity::ObjectSize)?.clamp(MIN_SIZE, MAX_SIZE);
        let footprint = Footprint {
            centre: pos,
            axis,
            half_length: 0.5 * length,
            half_width: 0.5 * width,
        };

        let mut total = 0.0;
        for (i, m) in modes.iter().enumerate() {
            total += check_probability(m.probability, i as u8)?;
        }
        if !modes.is_empty() && (total.is_nan() || total <= 0.0 || total.is_infinite()) {
            return Err(InputError::NoProbability);
        }
        let mut fields = heapless::Vec::new();
        for (i, m) in modes.iter().enumerate() {
            let mf = ModeField::new(m, m.probability / total, i as u8, &params.object)?;
            // Capacity is the same MAX_MODES as `Modes`, so this never fails.
            let _ = fields.push(mf);
        }

        let class = params.classes.get(object.class);
        let mass = virtual_mass(class.mass, class.type_factor, speed, &params.mass);
        let reach = params.occupancy.reach;
        let edge = params.occupancy.edge.max(1e-3);
        let occ_height = params.object.q * reach * reach;
        let ln_modes = libm::logf(fields.len().max(1) as f32);
        Ok(ObjectField {
            modes: fields,
            fp_box: footprint.bbox(),
            footprint,
            occ_height,
            occ_inv2: 1.0 / (2.0 * edge * edge),
            mass,
            speed,
            ln_mass: if mass > 0.0 {
                libm::logf(mass)
            } else {
                f32::NEG_INFINITY
            },
            ln_modes,
            ln_occ: if occ_height > 0.0 {
                libm::logf(occ_height)
            } else {
                f32::NEG_INFINITY
            },
        })
    }

    /// The prepared modes.
    pub fn modes(&self) -> &[ModeField] {
        &self.modes
    }
    /// The footprint rectangle.
    pub fn footprint(&self) -> &Footprint {
        &self.footprint
    }
    /// Virtual mass M.
    pub fn mass(&self) -> f32 {
        self.mass
    }
    /// Ground speed used for M, m/s.
    pub fn speed(&self) -> f32 {
        self.speed
    }

    /// DRP_occ at `p`: q·s_occ² inside the footprint, Gaussian fall-off of width `edge`
    /// outside.
    pub fn occupancy(&self, p: Vec2) -> f32 {
        self.occ_height * libm::expf(-self.footprint.dist2(p) * self.occ_inv2)
    }

    /// DRP^C = Σ p_i·DRP_i (paper eq. 4). Computed through the same masked projection as
    /// [`ObjectField::value_masked`] with all segments, so both give bit-identical results.
    pub fn drp_modes(&self, p: Vec2) -> f32 {
        let masks = self.all_segments();
        self.modes
            .iter()
            .zip(masks.iter())
            .map(|(m, &k)| m.weighted_drp_masked(p, k))
            .sum()
    }

    /// max(DRP^C, DRP_occ): the occupancy is a certainty of presence now, not a further
    /// hypothesis, so it does not add to the modes' probability mass.
    pub fn drp(&self, p: Vec2) -> f32 {
        self.drp_modes(p).max(self.occupancy(p))
    }

    /// Upper bound over the disc from the mode boxes and the footprint (cheap, coarse).
    pub fn upper_bound_box(&self, c: Vec2, r: f32) -> f32 {
        let modes: f32 = self.modes.iter().map(|m| m.upper_bound_box(c, r)).sum();
        self.mass * modes.max(self.occ_bound(c, r))
    }

    /// Upper bound over the disc, segment by segment (tighter, costs about one evaluation).
    pub fn upper_bound_segments(&self, c: Vec2, r: f32) -> f32 {
        let modes: f32 = self
            .modes
            .iter()
            .map(|m| m.upper_bound_segments(c, r))
            .sum();
        self.mass * modes.max(self.occ_bound(c, r))
    }

    /// ln of an upper bound of EDRF over the square of half side `r` around `c`, and so
    /// over the disc of radius `r` (see [`ModeField::ln_upper_bound`]); the
    /// sum over n modes is bounded by n times its largest term. Gives up refining once the
    /// bound is provably ≤ `ln_cut`.
    pub fn ln_upper_bound(&self, c: Vec2, r: f32, ln_cut: f32) -> f32 {
        self.ln_upper_bound_masked(c, r, ln_cut, &self.all_segments())
    }

    /// ln of the cheapest upper bound over the disc: per mode its whole-path box bound, n
    /// times the largest, against the footprint's.
    pub fn ln_upper_bound_box(&self, c: Vec2, r: f32) -> f32 {
        let mut best = f32::NEG_INFINITY;
        for m in &self.modes {
            best = best.max(m.ln_upper_bound_box(c, r));
        }
        let occ = self.ln_occ - self.fp_box.dist2_grown(c, r) * self.occ_inv2;
        (best + self.ln_modes).max(occ) + self.ln_mass
    }

    /// Per mode, the segments that can be nearest for a point of the disc (see
    /// [`crate::geometry::PathFrame::candidate_segments`]): compute once per region, then
    /// evaluate many points of it with [`ObjectField::value_masked`].
    pub fn segment_masks(&self, c: Vec2, r: f32) -> SegmentMasks {
        let mut m = [0u16; MAX_MODES];
        for (mode, slot) in self.modes.iter().zip(m.iter_mut()) {
            *slot = mode.frame().candidate_segments(c, r);
        }
        m
    }

    /// Masks with every segment of every mode.
    pub fn all_segments(&self) -> SegmentMasks {
        let mut m = [0u16; MAX_MODES];
        for (mode, slot) in self.modes.iter().zip(m.iter_mut()) {
            *slot = mode.frame().all_segments();
        }
        m
    }

    /// EDRF at `p` with projections restricted to `masks`; bit-identical to
    /// [`RiskField::value`] for points of the disc the masks were made for.
    pub fn value_masked(&self, p: Vec2, masks: &SegmentMasks) -> f32 {
        let modes: f32 = self
            .modes
            .iter()
            .zip(masks.iter())
            .map(|(m, &k)| m.weighted_drp_masked(p, k))
            .sum();
        self.mass * modes.max(self.occupancy(p))
    }

    /// [`ObjectField::ln_upper_bound`] with per-mode segment masks valid for the square
    /// (made for its circumscribed disc, radius √2·`r`).
    pub fn ln_upper_bound_masked(&self, c: Vec2, r: f32, ln_cut: f32, masks: &SegmentMasks) -> f32 {
        let cut = ln_cut - self.ln_mass - self.ln_modes;
        let mut ls = [f32::NEG_INFINITY; MAX_MODES];
        let mut best = f32::NEG_INFINITY;
        for ((m, l), &k) in self.modes.iter().zip(ls.iter_mut()).zip(masks.iter()) {
            *l = m.ln_upper_bound_masked(c, r, cut, k);
            if *l > best {
                best = *l;
            }
        }
        let occ = self.ln_occ - self.fp_box.dist2_grown(c, r) * self.occ_inv2;
        let mut modes = best + self.ln_modes;
        if modes > cut + self.ln_modes && best > f32::NEG_INFINITY {
            // The n·max bound did not cull: the log-sum-exp of the terms is tighter.
            let sum: f32 = ls
                .iter()
                .filter(|&&l| l > best - 20.0)
                .map(|&l| libm::expf(l - best))
                .sum();
            modes = best + libm::logf(sum);
        }
        modes.max(occ) + self.ln_mass
    }

    /// The footprint distance is 1-Lipschitz, so it is at least dist(c) − r over the disc.
    fn occ_bound(&self, c: Vec2, r: f32) -> f32 {
        let d = (libm::sqrtf(self.footprint.dist2(c)) - r).max(0.0);
        self.occ_height * libm::expf(-d * d * self.occ_inv2)
    }

    /// The largest value of EDRF anywhere.
    pub fn peak(&self) -> f32 {
        let modes: f32 = self.modes.iter().map(|m| m.peak()).sum();
        self.mass * modes.max(self.occ_height)
    }
}

impl RiskField for ObjectField {
    fn value(&self, p: Vec2) -> f32 {
        self.mass * self.drp(p)
    }
    fn upper_bound(&self, c: Vec2, r: f32) -> f32 {
        self.upper_bound_segments(c, r)
    }
    /// Outside the union of the mode supports (each at floor/(n+1)) and the footprint's,
    /// every one of the n + 1 terms is below floor/(n+1), so the sum and the max are below
    /// `floor`.
    fn support(&self, floor: f32) -> Aabb {
        if self.mass <= 0.0 {
            return Aabb::EMPTY;
        }
        let share = floor / (self.mass * (self.modes.len() as f32 + 1.0));
        let mut b = Aabb::EMPTY;
        for m in &self.modes {
            b = b.union(m.support(share));
        }
        if self.occ_height > share {
            let edge = libm::sqrtf(0.5 / self.occ_inv2);
            let rho = edge
                * libm::sqrtf(2.0 * libm::logf(self.occ_height / share.max(f32::MIN_POSITIVE)));
            b = b.union(self.footprint.bbox().inflated(rho));
        }
        b
    }
}
