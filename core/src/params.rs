//! Model parameters: the paper's Tables II and III, and the per-class values the paper leaves
//! open.

use crate::object::ObjectClass;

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

/// Virtual-mass parameters (paper Table II): M = m·T·(α·v^β + γ), with v in **km/h** (see
/// [`crate::field::virtual_mass`] for why).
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

/// Default mass and type factor T of one object class (the paper gives neither; see
/// `docs/deviations.md`, "Type factor and class masses").
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub struct ClassParams {
    /// Mass m used when nothing better is known, kg.
    pub mass: f32,
    /// Type factor T, dimensionless.
    pub type_factor: f32,
}

/// [`ClassParams`] for every [`ObjectClass`].
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub struct ClassTable {
    /// Unclassified objects.
    pub unknown: ClassParams,
    /// Passenger cars.
    pub car: ClassParams,
    /// Trucks and buses.
    pub truck: ClassParams,
    /// Motorcycles.
    pub motorcycle: ClassParams,
    /// Bicycles.
    pub bicycle: ClassParams,
    /// Pedestrians.
    pub pedestrian: ClassParams,
}

impl ClassTable {
    /// Masses of typical road users; T lifts vulnerable users so that m·T is of the order of
    /// a car's: the consequence of a collision is the harm to either party, and a 75 kg
    /// pedestrian hit by a car is not a 20 times smaller risk than a car.
    ///
    /// | class | m (kg) | T | m·T |
    /// |---|---|---|---|
    /// | unknown | 1500 | 1 | 1500 (treated as a car: the conservative guess) |
    /// | car | 1500 | 1 | 1500 |
    /// | truck | 12000 | 1 | 12000 (mass already says it) |
    /// | motorcycle | 250 | 4 | 1000 |
    /// | bicycle | 90 | 10 | 900 |
    /// | pedestrian | 75 | 15 | 1125 |
    pub const DEFAULT: ClassTable = ClassTable {
        unknown: ClassParams {
            mass: 1500.0,
            type_factor: 1.0,
        },
        car: ClassParams {
            mass: 1500.0,
            type_factor: 1.0,
        },
        truck: ClassParams {
            mass: 12000.0,
            type_factor: 1.0,
        },
        motorcycle: ClassParams {
            mass: 250.0,
            type_factor: 4.0,
        },
        bicycle: ClassParams {
            mass: 90.0,
            type_factor: 10.0,
        },
        pedestrian: ClassParams {
            mass: 75.0,
            type_factor: 15.0,
        },
    };

    /// The entry for `class`.
    pub const fn get(&self, class: ObjectClass) -> ClassParams {
        match class {
            ObjectClass::Unknown => self.unknown,
            ObjectClass::Car => self.car,
            ObjectClass::Truck => self.truck,
            ObjectClass::Motorcycle => self.motorcycle,
            ObjectClass::Bicycle => self.bicycle,
            ObjectClass::Pedestrian => self.pedestrian,
        }
    }
}

/// The occupancy term: the object's footprint carries risk even when its predicted paths
/// have zero length (a stopped car), which the paper's a(s) = q(s − s_pt)² cannot express.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub struct OccupancyParams {
    /// Reference length s_occ, m: inside the footprint DRP_occ = q·s_occ², the height a
    /// mode of length s_occ has at its start. 30 m is the path of an object at 5 m/s over
    /// the 6 s look-ahead, so a stopped car is about as present as a slow one.
    pub reach: f32,
    /// Width of the Gaussian fall-off outside the footprint, m (the paper's initial width c,
    /// so the footprint edge looks like the start of a path).
    pub edge: f32,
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
    /// Per-class mass and type factor (not in the paper).
    pub classes: ClassTable,
    /// Footprint occupancy (not in the paper).
    pub occupancy: OccupancyParams,
    /// Interaction risk below which F is reported as 0 and grid regions are culled: the
    /// searches prove F ≤ this floor instead of locating it. 1e-6 is about eleven orders of
    /// magnitude below F of a car directly ahead.
    pub negligible_ir: f32,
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
        classes: ClassTable::DEFAULT,
        occupancy: OccupancyParams {
            reach: 30.0,
            edge: 0.5,
        },
        negligible_ir: 1e-6,
    };
}

impl Default for Params {
    fn default() -> Self {
        Self::PAPER
    }
}
