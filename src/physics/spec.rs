//! Run-time choice of film model and its options (what the FMU parameters and the CLI select).

use serde::{Deserialize, Serialize};

/// How the Dynamic model evaluates its J integrals.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum Quadrature {
    /// Closed-form antiderivatives over the moving limits (default).
    Exact,
    /// The paper's rectangle rule with `points` points over the positive half (paper: 100).
    Rectangle { points: usize },
}

/// Cavitation treatment of the Finite (FVM) model.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum Cavitation {
    /// p ≥ 0 complementarity (Swift–Stieber / Reynolds boundary condition). Default.
    Reynolds,
    /// Solve the linear problem, then zero the negative pressures (2-D half-Sommerfeld).
    Clip,
}

/// Options of the Finite (FVM) model.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct FiniteOptions {
    /// Cells around the circumference (paper: 30; at least 4).
    pub n_theta: usize,
    /// Cells along the axis (paper: 30; at least 4).
    pub n_z: usize,
    pub cavitation: Cavitation,
    /// Relative tolerance of the complementarity solve.
    pub tolerance: f64,
}

impl Default for FiniteOptions {
    fn default() -> Self {
        Self {
            n_theta: 30,
            n_z: 30,
            cavitation: Cavitation::Reynolds,
            tolerance: 1e-10,
        }
    }
}

/// Which film model, with its options.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub enum FilmSpec {
    Sommerfeld,
    Gumbel,
    Dynamic { quadrature: Quadrature },
    Finite(FiniteOptions),
}
