//! The film content of the mass-conserving model: the film fraction of every cell of the mesh
//! fixed in the bearing, and how a saved content is checked before it is trusted.
//!
//! The oil in cell (k, j) is θ_kj ∫ h dθ over the cell, with h taken at the stored
//! eccentricity (the journal position the content was computed for). The cells never move, so
//! the content needs no remapping from one step to the next.

use crate::physics::FilmError;
use serde::{Deserialize, Serialize};

/// Film fractions on the cells of the fixed mesh (cell order k·m + j, m the folded axial
/// count; cell k spans θ ∈ [2πk/n, 2π(k + 1)/n] from +X).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub(super) struct FilmContent {
    /// θ of each cell, in [0, 1].
    pub fraction: Vec<f64>,
    /// The journal eccentricity the content's h is taken at [m].
    pub eccentricity_m: [f64; 2],
    /// [side, supply] flows of the step that produced this content [m³/s] (None for the
    /// initial fill). They are what the outputs report: the implicit step's own end-of-step
    /// rates, so that Σ h (supply − side) over the steps is the change of the oil volume to
    /// round-off, which flows recomputed from a later pressure field would only approximate.
    pub step_flows_m3_s: Option<[f64; 2]>,
    /// Length of the step that produced this content [s] (None for the initial fill): the
    /// next step closes the gap between this content's eccentricity and its input at this
    /// step's rate (mass_conserving.rs).
    pub step_s: Option<f64>,
}

fn damaged(reason: String) -> FilmError {
    FilmError::InvalidState { reason }
}

impl FilmContent {
    /// The flows of the step that produced this content. Not inlined: where the caller holds
    /// an `Option<FilmContent>`, LLVM would otherwise test this field's discriminant before
    /// the outer one, a branch on the uninitialised bytes of a `None` that valgrind rightly
    /// reports (harmless, but it hides real reports).
    #[inline(never)]
    pub fn step_flows(&self) -> Option<[f64; 2]> {
        self.step_flows_m3_s
    }

    /// Refuses a content that cannot belong to a mesh of `n_theta` × `m` cells with
    /// clearance `clearance_m`, saying what is wrong.
    pub fn check(&self, n_theta: usize, m: usize, clearance_m: f64) -> Result<(), FilmError> {
        if self.fraction.len() != n_theta * m {
            return Err(damaged(format!(
                "film fraction has {} cells, the mesh {} × {} = {}",
                self.fraction.len(),
                n_theta,
                m,
                n_theta * m
            )));
        }
        if let Some((c, &value)) = self
            .fraction
            .iter()
            .enumerate()
            .find(|(_, v)| !(0.0..=1.0).contains(*v))
        {
            return Err(damaged(format!(
                "film fraction {value} at cell {c} is not in [0, 1]"
            )));
        }
        if let Some(flows) = self.step_flows_m3_s {
            if !flows.iter().all(|q| q.is_finite()) {
                return Err(damaged(format!("step flows {flows:?} m³/s are not finite")));
            }
        }
        if let Some(step_s) = self.step_s {
            if !(step_s.is_finite() && step_s > 0.0) {
                return Err(damaged(format!(
                    "step length {step_s} s is not finite and > 0"
                )));
            }
        }
        let [ex, ey] = self.eccentricity_m;
        let eps = ex.hypot(ey) / clearance_m;
        // NaN fails too.
        if eps.is_nan() || eps >= 1.0 {
            return Err(damaged(format!(
                "eccentricity ({ex}, {ey}) m of the content is not inside the clearance"
            )));
        }
        Ok(())
    }
}
