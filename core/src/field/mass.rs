//! Virtual mass M = m·T·(α·v^β + γ) (paper eq. 5, after Wang et al.'s driving-safety field).

use crate::params::MassParams;

/// km/h per m/s.
pub const KMH_PER_MPS: f32 = 3.6;

/// Highest speed the mass formula is evaluated at, km/h. v^6.687 grows so fast that the
/// formula is only meaningful over road speeds; 300 km/h keeps M finite (≈ 575·m·T) for any
/// input and is above every vehicle this firmware sees.
const MAX_SPEED_KMH: f32 = 300.0;

/// The virtual mass of a road user of mass `mass` (kg) and type factor `type_factor` at
/// ground speed `speed` (m/s).
///
/// The speed enters the formula in **km/h**. The paper takes α, β, γ from the driving-safety
/// field literature, fitted on accident data recorded in km/h; with m/s the α·v^β term is
/// below 10⁻³ against γ = 0.3345 at every road speed (at 40 m/s: 1.566e-14 · 40^6.687 =
/// 8.1e-4), so speed would never change the consequence of a collision. With km/h,
/// α·v^β + γ is 0.3345 at rest, 0.3346 at 30 km/h, 0.418 at 80 km/h, 0.954 at 108 km/h and
/// 2.48 at 130 km/h: the consequence grows steeply at highway speed, as intended. Negative or non-finite speeds count as 0 and speeds above 300 km/h as 300, so M is
/// always finite and positive for positive m·T.
pub fn virtual_mass(mass: f32, type_factor: f32, speed: f32, p: &MassParams) -> f32 {
    let v = speed * KMH_PER_MPS;
    let v = if v.is_finite() {
        v.clamp(0.0, MAX_SPEED_KMH)
    } else {
        0.0
    };
    let term = if v > 0.0 {
        p.alpha * libm::powf(v, p.beta)
    } else {
        0.0
    };
    mass * type_factor * (term + p.gamma)
}
