//! Pairwise risk levels F (paper eqs. 10–11): ego–object for the warnings, object–object for
//! traffic-risk monitoring (§IV-A), and F of sampled ego candidates for planning (§IV-C).

mod ego;
mod matrix;
mod plan;

pub use ego::EgoRisk;
pub use matrix::{object_pair_risk, RiskMatrix};
pub use plan::{candidate_risks, CandidateRisk};
