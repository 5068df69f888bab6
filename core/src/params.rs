//! Model parameters: the paper's Tables II and III, and the per-class values the paper leaves
//! open.

/// Parameters of an object's Gaussian field (paper Table II): a(s) = q(s − s_pt)²,
/// σ(s) = (b + k·κ̄)·s + c.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub struct ObjectFieldParams {
    /// Steepness q of the height parabola, 1/m².
    pub q: f32,
    /// Base growth b of the width along s.
    pub b: f32,
    /// Curvature gain k of the width growth, m.
    pub k: f32,
    /// Initial width c, m.
    pub c: f32,
}

/// Parameters of the ego's Laplace-like field (paper Table III): a_ego(s) = q_ego·|s − v·t_la|,
/// λ(s) = (b_ego + k_ego·|δ|)·s + c_ego.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub struct EgoFieldParams {
    /// Slope q_ego of the linear height, 1/m.
    pub q: f32,
    /// Base growth b_ego of the width along s.
    pub b: f32,
    /// Steering gain k_ego of the width growth, 1/rad.
    pub k: f32,
    /// Initial width c_ego, m.
    pub c: f32,
    /// Look-ahead time t_la, s.
    pub look_ahead: f32,
}

/// Virtual-mass parameters (paper Table II): M = m·T·(α·v^β + γ).
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub struct MassParams {
    /// α.
    pub alpha: f32,
    /// β.
    pub beta: f32,
    /// γ.
    pub gamma: f32,
}

/// All field parameters.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub struct Params {
    /// Object field (Table II).
    pub object: ObjectFieldParams,
    /// Ego field (Table III).
    pub ego: EgoFieldParams,
    /// Virtual mass (Table II).
    pub mass: MassParams,
}

impl Params {
    /// The paper's values: Table II (q 1e-4, b 0.04, k 1, c 0.5, α 1.566e-14, β 6.687,
    /// γ 0.3345), Table III (q_ego 0.004, b_ego 0.05, k_ego 1, c_ego 0.5) and t_la = 6 s.
    pub const PAPER: Params = Params {
        object: ObjectFieldParams {
            q: 1e-4,
            b: 0.04,
            k: 1.0,
            c: 0.5,
        },
        ego: EgoFieldParams {
            q: 0.004,
            b: 0.05,
            k: 1.0,
            c: 0.5,
            look_ahead: 6.0,
        },
        mass: MassParams {
            alpha: 1.566e-14,
            beta: 6.687,
            gamma: 0.3345,
        },
    };
}

impl Default for Params {
    fn default() -> Self {
        Self::PAPER
    }
}
