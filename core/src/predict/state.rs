//! An object's motion over ground, expressed in the road's Frenet frame: what the modes and
//! their probabilities are built from.

use crate::geometry::Vec2;
use crate::object::Object;
use crate::predict::context::EgoContext;
use crate::predict::error::{PredictError, Quantity};
use crate::predict::limits;
use crate::predict::road::{Road, RoadPoint};

/// Smallest 1 − κ·d used to scale between the object's own lane and the reference line. It is
/// 1 on a straight road and 0.99 for a lane 3.5 m inside a 250 m curve; it reaches 0 only at
/// the centre of curvature, where no lane exists. The clamp keeps the scale finite there.
const MIN_LANE_SCALE: f32 = 0.1;

/// An object's state relative to the road.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub struct RoadState {
    /// The object's position in the road frame.
    pub at: RoadPoint,
    /// Its lane: 0 the ego lane, positive to the left (lateral offset rounded to lanes).
    pub lane: i8,
    /// Ground velocity in the ego frame, m/s (relative velocity + ego velocity).
    pub velocity: Vec2,
    /// Ground acceleration in the ego frame, m/s² (relative acceleration + ego acceleration).
    pub accel: Vec2,
    /// Ground speed, m/s.
    pub speed: f32,
    /// Speed along the road (the tangent at the foot point), m/s; negative when oncoming.
    pub v_along: f32,
    /// Lateral speed relative to the road, m/s, positive to the left: ḋ in the Frenet frame.
    pub v_lat: f32,
    /// Acceleration along the road, m/s².
    pub a_along: f32,
    /// Lateral acceleration relative to the road, m/s², positive left: the ground lateral
    /// acceleration minus the centripetal κ_lane·v_along² that following the curved lane needs,
    /// so a car holding its lane through a bend shows zero.
    pub a_lat: f32,
    /// Lateral speed implied by the heading, m/s, when the radar reports one: the speed along
    /// the heading times the sine of the heading's angle to the road. Invariant to the 180°
    /// ambiguity of a reported orientation.
    pub v_lat_heading: Option<f32>,
    /// Unit vector along the reported heading, turned by 180° when it points against the
    /// velocity (a reported orientation can be 180° off; vehicles do not drive backwards at
    /// speed).
    pub heading: Option<Vec2>,
    /// 1 − κ·d (clamped ≥ 0.1): the object's lane is this much shorter than the reference line
    /// per unit of reference arc length.
    pub lane_scale: f32,
}

impl RoadState {
    /// The state of `object` on `road`, with lanes `lane_width` wide. Rejects a non-finite or
    /// out-of-range ego, or object position, velocity, acceleration or heading (see
    /// [`crate::predict::limits`]).
    pub fn of(
        object: &Object,
        ego: &EgoContext,
        road: &Road,
        lane_width: f32,
    ) -> Result<Self, PredictError> {
        ego.validate()?;
        let id = object.id;
        check(id, object.position, limits::MAX_COORD, Quantity::Position)?;
        check(
            id,
            object.velocity_rel,
            limits::MAX_REL_SPEED,
            Quantity::Velocity,
        )?;
        check(
            id,
            object.accel_rel,
            limits::MAX_REL_ACCEL,
            Quantity::Acceleration,
        )?;
        let heading = match object.heading {
            Some(h) if !h.is_finite() => {
                return Err(PredictError::NonFiniteObject {
                    id,
                    quantity: Quantity::Heading,
                })
            }
            Some(h) => Some(libm::remainderf(h, core::f32::consts::TAU)),
            None => None,
        };

        let velocity = object.velocity_rel + ego.ground_velocity();
        let accel = object.accel_rel + ego.ground_accel();
        let at = road.frenet(object.position);
        let n = at.normal();
        let v_along = velocity.dot(at.tangent);
        let v_lat = velocity.dot(n);
        let lane_scale = (1.0 - road.curvature() * at.d).max(MIN_LANE_SCALE);
        let lane_curvature = road.curvature() / lane_scale;
        let a_along = accel.dot(at.tangent);
        let a_lat = accel.dot(n) - lane_curvature * v_along * v_along;
        let heading = heading.map(|h| {
            let (c, s) = crate::geometry::trig::sincos(h);
            let dir = Vec2::new(c, s);
            if dir.dot(velocity) < 0.0 {
                -dir
            } else {
                dir
            }
        });
        let v_lat_heading = heading.map(|dir| velocity.dot(dir) * dir.dot(n));
        Ok(Self {
            at,
            lane: Road::lane_of(at.d, lane_width),
            velocity,
            accel,
            speed: velocity.norm(),
            v_along,
            v_lat,
            a_along,
            a_lat,
            v_lat_heading,
            heading,
            lane_scale,
        })
    }
}

fn check(id: u8, v: Vec2, max: f32, quantity: Quantity) -> Result<(), PredictError> {
    if !v.is_finite() {
        return Err(PredictError::NonFiniteObject { id, quantity });
    }
    if libm::fabsf(v.x) > max || libm::fabsf(v.y) > max {
        return Err(PredictError::ObjectOutOfRange { id, quantity });
    }
    Ok(())
}
