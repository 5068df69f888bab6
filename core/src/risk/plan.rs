//! The planning application (paper §IV-C): F of each sampled ego candidate against every
//! object, so a planner can weigh safety against its other criteria.

use super::EgoRisk;
use crate::field::{EgoField, ObjectField};

/// The risk of one candidate: the largest F over all objects and which object it is.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub struct CandidateRisk {
    /// max over objects of F_candidate,object.
    pub f: f32,
    /// Index into the object slice of the maximising object, `None` when all F are 0.
    pub object: Option<usize>,
}

/// For every candidate ego field, F against every object: `per_object[k][i]` receives F of
/// candidate k against object i (rows beyond the slices' lengths are left untouched), and the
/// returned row-wise maxima go into `out[k]`. Bounded work: |candidates| × |objects| searches.
pub fn candidate_risks<const N: usize>(
    candidates: &[EgoField],
    objects: &[ObjectField],
    floor: f32,
    per_object: &mut [[f32; N]],
    out: &mut [CandidateRisk],
) {
    for (k, cand) in candidates.iter().enumerate() {
        let mut er = EgoRisk::new(*cand, floor);
        let mut best = CandidateRisk::default();
        for (i, o) in objects.iter().enumerate() {
            let f = er.risk(o).value;
            if let Some(row) = per_object.get_mut(k) {
                if let Some(cell) = row.get_mut(i) {
                    *cell = f;
                }
            }
            if f > best.f {
                best = CandidateRisk { f, object: Some(i) };
            }
        }
        if let Some(slot) = out.get_mut(k) {
            *slot = best;
        }
    }
}
