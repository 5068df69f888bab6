//! Input ranges outside which a value cannot be a measurement, only a decoding or wiring fault.
//!
//! They are far wider than any real traffic so that no plausible input is ever refused, and
//! narrow enough that every square, product and sum the predictor forms stays many orders of
//! magnitude below `f32::MAX` (so no intermediate overflows to infinity).

/// Largest accepted |x| or |y| of an object position or a supplied path point, m. The ARS408
/// reports at most ±500 m; a 6 s path at 150 m/s adds 900 m.
pub const MAX_COORD: f32 = 2000.0;

/// Largest accepted |component| of an object's relative velocity, m/s. The ARS408 encodes
/// ±128 m/s; an object ahead of an ego reversing at full speed could add the ego speed.
pub const MAX_REL_SPEED: f32 = 300.0;

/// Largest accepted |component| of an object's relative acceleration, m/s² (the ARS408 encodes
/// at most ±10 m/s²; 10 g is beyond any road vehicle).
pub const MAX_REL_ACCEL: f32 = 100.0;

/// Largest accepted ego speed, m/s (the ARS408 speed input tops out at 163.8 m/s).
pub const MAX_EGO_SPEED: f32 = 170.0;

/// Largest accepted |ego longitudinal acceleration|, m/s².
pub const MAX_EGO_ACCEL: f32 = 100.0;

/// Largest accepted |ego yaw rate|, rad/s (the ARS408 input encodes ±327.68 °/s = 5.72 rad/s).
pub const MAX_EGO_YAW_RATE: f32 = 6.0;

/// Largest accepted |road-wheel steering angle|, rad. tan δ grows without bound towards π/2;
/// no road vehicle steers beyond about 0.7 rad.
pub const MAX_STEERING_ANGLE: f32 = 1.2;

/// Largest accepted |ego path curvature| given directly, 1/m (a 1 m radius: tighter than any
/// vehicle can turn).
pub const MAX_EGO_CURVATURE: f32 = 1.0;
