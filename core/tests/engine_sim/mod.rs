//! A small exact world for the engine tests: a road of constant curvature, an ego on its lane
//! centre, and objects following scripted longitudinal and lateral profiles, sampled the way
//! the ARS408 reports them (relative velocity without the ego-rotation term, quantised to
//! the radar's resolution).
#![allow(dead_code)]

use edrf_core::{
    Direction, DynProp, EgoMotion, Engine, Level, Object, ObjectClass, Outputs, Snapshot,
    Timestamp, Vec2, VehicleParams,
};

/// A car in the world.
#[derive(Clone, Copy, Debug)]
pub struct Car {
    /// Radar ID.
    pub id: u8,
    /// Arc length of the centre along the road centreline, m.
    pub s: f64,
    /// Lateral offset of the centre from the ego lane centre, m.
    pub d: f64,
    /// Speed along the road, m/s (negative: oncoming).
    pub v: f64,
    /// Acceleration along the road, m/s².
    pub a: f64,
    /// Lateral speed, m/s.
    pub vd: f64,
    /// Lateral acceleration, m/s².
    pub ad: f64,
    /// Length, width, m.
    pub length: f64,
    /// Width, m.
    pub width: f64,
    /// Probability of existence.
    pub prob: Option<f32>,
    /// Script: called every sim step with (time, car) to change a, vd, ad.
    pub script: fn(f64, &mut Car),
}

/// No script.
pub fn keep(_: f64, _: &mut Car) {}

impl Car {
    /// A car at `gap` metres of free space ahead of the ego bumper, lateral `d`, speed `v`.
    pub fn ahead(id: u8, gap: f64, d: f64, v: f64) -> Car {
        Car {
            id,
            s: gap + FRONT + 2.3,
            d,
            v,
            a: 0.0,
            vd: 0.0,
            ad: 0.0,
            length: 4.6,
            width: 1.8,
            prob: Some(1.0),
            script: keep,
        }
    }
}

/// Ego front bumper ahead of the rear axle, m.
pub const FRONT: f64 = 3.7;

/// The world.
pub struct World {
    /// Road curvature, 1/m.
    pub k: f64,
    /// Time, s.
    pub t: f64,
    /// Ego arc length (rear axle), speed, acceleration.
    pub ego_s: f64,
    /// Ego speed.
    pub ego_v: f64,
    /// Ego acceleration.
    pub ego_a: f64,
    /// Objects.
    pub cars: Vec<Car>,
    /// Radar cycle, s.
    pub cycle: f64,
    /// Robot driver: brake at -4 m/s² from 1.2 s after the first FCW warning (0.2 s ramp).
    pub robot: bool,
    /// Time of the first FCW warning.
    pub fcw_at: Option<f64>,
    /// Time of the first cut-in warning.
    pub cut_in_at: Option<f64>,
    /// Count of cycles with FCW warning / caution, cut-in warning / caution.
    pub counts: [u32; 4],
    /// Constant-velocity and acceleration-aware TTC of car 0 at the first FCW warning, s.
    pub fcw_ttc: Option<(f64, f64)>,
    /// Lateral offset of car 0 when the first cut-in warning came, m.
    pub cut_in_d: Option<f64>,
    meas: u16,
}

fn q(x: f64, step: f64) -> f32 {
    ((x / step).round() * step) as f32
}

impl World {
    /// A world with an ego at `v` on a road of curvature `k`.
    pub fn new(k: f64, v: f64, cars: Vec<Car>) -> World {
        World {
            k,
            t: 0.0,
            ego_s: 0.0,
            ego_v: v,
            ego_a: 0.0,
            cars,
            cycle: 0.07,
            robot: false,
            fcw_at: None,
            cut_in_at: None,
            counts: [0; 4],
            fcw_ttc: None,
            cut_in_d: None,
            meas: 0,
        }
    }

    fn pose(&self, s: f64, d: f64) -> (f64, f64, f64) {
        let k = self.k;
        let th = k * s;
        if k.abs() < 1e-9 {
            (s, d, 0.0)
        } else {
            (
                th.sin() / k - d * th.sin(),
                (1.0 - th.cos()) / k + d * th.cos(),
                th,
            )
        }
    }

    /// Advances the truth by `dt`, in 1 ms steps.
    pub fn advance(&mut self, dt: f64) {
        let n = (dt / 1e-3).round() as usize;
        for _ in 0..n {
            let h = 1e-3;
            if self.robot {
                if let Some(tw) = self.fcw_at {
                    let tb = self.t - (tw + 1.2);
                    self.ego_a = if tb < 0.0 {
                        0.0
                    } else {
                        -4.0 * (tb / 0.2).min(1.0)
                    };
                }
            }
            self.ego_v = (self.ego_v + self.ego_a * h).max(0.0);
            if self.ego_v == 0.0 {
                self.ego_a = 0.0;
            }
            self.ego_s += self.ego_v * h;
            for c in &mut self.cars {
                (c.script)(self.t, c);
                let stopped = c.v.abs() < 1e-9 && c.a <= 0.0;
                if !stopped {
                    let nv = c.v + c.a * h;
                    c.v = if c.v > 0.0 { nv.max(0.0) } else { nv };
                }
                c.s += c.v * h;
                c.vd += c.ad * h;
                c.d += c.vd * h;
            }
            self.t += h;
        }
    }

    /// Free space from the ego bumper to car `i`'s near end along the road, m.
    pub fn gap(&self, i: usize) -> f64 {
        let c = &self.cars[i];
        c.s - 0.5 * c.length - (self.ego_s + FRONT)
    }

    /// The ego motion as the vehicle sends it.
    pub fn ego_motion(&self) -> EgoMotion {
        let now = self.now();
        EgoMotion {
            speed: q(self.ego_v, 0.02),
            direction: if self.ego_v > 0.0 {
                Direction::Forward
            } else {
                Direction::Standstill
            },
            yaw_rate: (self.ego_v * self.k) as f32,
            steering_angle: None,
            speed_time: now,
            yaw_rate_time: now,
        }
    }

    /// The monotonic time now.
    pub fn now(&self) -> Timestamp {
        Timestamp::from_micros((self.t * 1e6).round() as u64 + 1_000_000)
    }

    /// The radar snapshot now.
    pub fn snapshot(&mut self) -> Snapshot {
        self.meas = self.meas.wrapping_add(1);
        let mut snap = Snapshot::empty(self.meas, self.now());
        let (ex, ey, eth) = self.pose(self.ego_s, 0.0);
        let (es, ec) = eth.sin_cos();
        let to_ego = |x: f64, y: f64| {
            (
                (x - ex) * ec + (y - ey) * es,
                -(x - ex) * es + (y - ey) * ec,
            )
        };
        let rot = |x: f64, y: f64| (x * ec + y * es, -x * es + y * ec);
        let ego_vel = (self.ego_v * ec, self.ego_v * es);
        let ego_acc = (
            self.ego_a * ec - self.ego_v * self.ego_v * self.k * es,
            self.ego_a * es + self.ego_v * self.ego_v * self.k * ec,
        );
        for c in &self.cars {
            // The radar reports the centre of the face nearest the ego: the rear of a car
            // going our way, turned with its heading (its velocity direction).
            let (cx, cy, th) = self.pose(c.s, c.d);
            let psi = if c.v.abs() > 0.5 {
                (c.vd / c.v.abs()).atan()
            } else {
                0.0
            };
            let h = th
                + if c.v < 0.0 {
                    std::f64::consts::PI - psi
                } else {
                    psi
                };
            let sign = if c.v < 0.0 { -1.0 } else { 1.0 };
            let (x, y) = (
                cx - sign * 0.5 * c.length * h.cos(),
                cy - sign * 0.5 * c.length * h.sin(),
            );
            let (px, py) = to_ego(x, y);
            if !(0.0..=200.0).contains(&px) || py.abs() > 40.0 {
                continue;
            }
            let (s, co) = th.sin_cos();
            let vel = (c.v * co - c.vd * s, c.v * s + c.vd * co);
            let acc = (
                c.a * co - c.v * c.v * self.k * s - c.ad * s,
                c.a * s + c.v * c.v * self.k * co + c.ad * co,
            );
            let vrel = rot(vel.0 - ego_vel.0, vel.1 - ego_vel.1);
            let arel = rot(acc.0 - ego_acc.0, acc.1 - ego_acc.1);
            let obj = Object {
                id: c.id,
                position: Vec2::new(q(px, 0.2), q(py, 0.2)),
                velocity_rel: Vec2::new(q(vrel.0, 0.25), q(vrel.1, 0.25)),
                accel_rel: Vec2::new(q(arel.0, 0.01), q(arel.1, 0.01)),
                heading: None,
                length: c.length as f32,
                width: c.width as f32,
                class: ObjectClass::Car,
                dyn_prop: if c.v.abs() < 0.5 {
                    DynProp::Stationary
                } else if c.v < 0.0 {
                    DynProp::Oncoming
                } else {
                    DynProp::Moving
                },
                prob_exist: c.prob,
                rcs: 10.0,
            };
            let _ = snap.objects.push(obj);
        }
        snap
    }

    /// Runs the engine for `duration` s (or until a car touches the ego, or the ego stops with
    /// the robot on), recording warnings. Returns the impact speed (km/h) if any car was hit.
    pub fn run(&mut self, engine: &mut Engine, duration: f64) -> Option<f64> {
        let end = self.t + duration;
        let mut k = 0u32;
        while self.t < end {
            let snap = self.snapshot();
            let ego = self.ego_motion();
            let out: Outputs = engine.step(&ego, Some(&snap), self.now()).clone();
            self.record(&out);
            // 66/72/69 ms: ARS408 cycles are not fixed.
            let dt = [0.066, 0.072, 0.069][(k % 3) as usize];
            k += 1;
            for _ in 0..(dt / 0.001) as usize {
                self.advance(0.001);
                for i in 0..self.cars.len() {
                    let c = self.cars[i];
                    let overlap = (c.d.abs()) < 0.5 * (c.width + 1.85);
                    if overlap && self.gap(i) <= 0.0 && self.gap(i) > -(c.length + 4.7) {
                        return Some((self.ego_v - c.v.max(0.0)).max(0.0) * 3.6);
                    }
                }
            }
            if self.robot && self.ego_v <= 0.0 {
                return None;
            }
        }
        None
    }

    /// Constant-velocity and acceleration-aware TTC to car 0 now.
    pub fn ttc0(&self) -> Option<(f64, f64)> {
        let c = self.cars.first()?;
        let g = self.gap(0);
        let u = self.ego_v - c.v;
        let ca = self.ego_a - c.a;
        let cv = if u > 0.0 { g / u } else { f64::INFINITY };
        // g = u t + ca t²/2
        let acc = if ca.abs() < 1e-9 {
            cv
        } else {
            let disc = u * u + 2.0 * ca * g;
            if disc < 0.0 {
                f64::INFINITY
            } else {
                (-u + disc.sqrt()) / ca
            }
        };
        Some((cv, acc))
    }

    fn record(&mut self, out: &Outputs) {
        if out.fcw.level == Level::Warning {
            self.counts[0] += 1;
            if self.fcw_at.is_none() {
                self.fcw_at = Some(self.t);
                self.fcw_ttc = self.ttc0();
            }
        }
        if out.fcw.level == Level::Caution {
            self.counts[1] += 1;
        }
        if out.cut_in.level == Level::Warning {
            self.counts[2] += 1;
            if self.cut_in_at.is_none() {
                self.cut_in_at = Some(self.t);
                self.cut_in_d = self.cars.first().map(|c| c.d);
            }
        }
        if out.cut_in.level == Level::Caution {
            self.counts[3] += 1;
        }
    }
}

/// A default engine.
pub fn engine() -> Engine {
    Engine::new(VehicleParams::PASSENGER_CAR, edrf_core::Params::PAPER)
}
