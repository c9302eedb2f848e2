//! The film content of the mass-conserving model: the film fraction of every cell, on the mesh
//! it was computed on, and how a saved content is checked before it is trusted.
//!
//! The content of cell (k, j) is θ_kj ∫ h dθ over the cell's θ span, with h taken at the stored
//! eccentricity: storing the mesh faces in the bearing frame and e with the fractions lets a
//! later mesh (turned with the line of centres, regraded with ε) take the content over exactly.

use crate::physics::FilmError;
use serde::{Deserialize, Serialize};
use std::f64::consts::TAU;

/// Film fractions on the cells of one mesh (cell order k·m + j, m the folded axial count).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub(super) struct FilmContent {
    /// θ of each cell, in [0, 1].
    pub fraction: Vec<f64>,
    /// Bearing-frame angles of the n + 1 θ faces the fractions live on [rad], ascending,
    /// the last 2π beyond the first.
    pub face_theta_rad: Vec<f64>,
    /// The journal eccentricity the content's h is taken at [m].
    pub eccentricity_m: [f64; 2],
}

fn damaged(reason: String) -> FilmError {
    FilmError::InvalidState { reason }
}

impl FilmContent {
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
        let faces = &self.face_theta_rad;
        if faces.len() != n_theta + 1 {
            return Err(damaged(format!(
                "{} cell faces for a mesh of {} θ cells",
                faces.len(),
                n_theta
            )));
        }
        if faces.iter().any(|f| !f.is_finite()) || faces.windows(2).any(|w| w[1] <= w[0]) {
            return Err(damaged(
                "the cell faces are not finite and strictly ascending".to_string(),
            ));
        }
        let span = faces[n_theta] - faces[0];
        if (span - TAU).abs() > 1e-9 * TAU {
            return Err(damaged(format!("the cell faces span {span} rad, not 2π")));
        }
        let [ex, ey] = self.eccentricity_m;
        let eps = ex.hypot(ey) / clearance_m;
        if eps.is_nan() || eps >= 1.0 {
            return Err(damaged(format!(
                "eccentricity ({ex}, {ey}) m of the content is not inside the clearance"
            )));
        }
        Ok(())
    }
}
