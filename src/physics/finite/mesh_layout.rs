//! Which mesh an evaluation uses: the cell counts, how the θ cells are graded and whether
//! they turn with the line of centres, resolved once from the options when the model is built.
//!
//! `Adaptive` fixes the cell counts from the accuracy and L/D at construction and lets only the
//! grading vary with ε (smoothly), so the force has no jumps along a trajectory. The θ faces sit
//! near the Sommerfeld angles of ε: with grading 1, in the mapped angle γ, tan(ψ/2) =
//! √((1 + ε)/(1 − ε)) tan(γ/2), the short-bearing pressure sin ψ/(1 + ε cos ψ)³ dψ/dγ becomes
//! the trigonometric polynomial sin γ (1 − ε cos γ)² / (1 − ε²)^{5/2}, and the long-bearing one
//! is as tame, so a fixed number of γ cells resolves the peak about equally well at every ε.

use crate::physics::{BearingGeometry, Cavitation, FiniteMesh, FiniteOptions};

#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) struct MeshLayout {
    pub n_theta: usize,
    pub n_z: usize,
    /// θ grading toward h_min (see `ThetaMesh::rebuild`); 0 = uniform.
    pub theta_grading: f64,
    /// Axial grading toward the ends (see `AxialMesh::new`); 0 = uniform.
    pub end_grading: f64,
    /// Parabola-exact wall conductance (see `AxialMesh::new`).
    pub parabolic_wall: bool,
    /// Cells fixed in the bearing frame (the paper's mesh) instead of turning with e.
    pub fixed_in_bearing: bool,
}

impl MeshLayout {
    /// The layout of `options`; `MassConserving` always gets uniform θ cells fixed in the
    /// bearing (its film content lives on the cells, which must not move).
    pub fn new(options: &FiniteOptions, geometry: &BearingGeometry) -> Self {
        let layout = Self::turning_or_fixed(options, geometry);
        if options.cavitation != Cavitation::MassConserving {
            return layout;
        }
        let n_theta = match options.mesh {
            FiniteMesh::Adaptive => fixed_theta_count(options.accuracy),
            FiniteMesh::Uniform | FiniteMesh::Paper => layout.n_theta,
        };
        Self {
            n_theta,
            theta_grading: 0.0,
            fixed_in_bearing: true,
            ..layout
        }
    }

    fn turning_or_fixed(options: &FiniteOptions, geometry: &BearingGeometry) -> Self {
        match options.mesh {
            FiniteMesh::Uniform => Self {
                n_theta: options.n_theta,
                n_z: options.n_z,
                theta_grading: options.theta_grading,
                end_grading: 0.0,
                parabolic_wall: false,
                fixed_in_bearing: false,
            },
            FiniteMesh::Paper => Self {
                n_theta: options.n_theta,
                n_z: options.n_z,
                theta_grading: 0.0,
                end_grading: 0.0,
                parabolic_wall: false,
                fixed_in_bearing: true,
            },
            FiniteMesh::Adaptive => {
                adaptive(options.accuracy, geometry.length_m / geometry.diameter_m)
            }
        }
    }
}

/// Fraction of `accuracy` given to each direction's discretisation error (the rest is margin
/// for states between those measured).
const SHARE: f64 = 0.35;
/// θ error ≈ THETA_ERROR / n_theta², measured at grading 0.95 (the worst case over ε ≤ 0.99,
/// L/D 0.1 … 2, rotation, squeeze and mixed states, against a 320 × 96 mesh).
const THETA_ERROR: f64 = 9.2;
/// θ grading of the adaptive mesh: the Sommerfeld angles of 0.95 ε (1 would leave a single
/// cell over most of the divergent film at ε = 0.99; 0.95 measured best).
const THETA_GRADING: f64 = 0.95;
/// θ error ≈ FIXED_THETA_ERROR / n_theta² of the uniform mesh fixed in the bearing (the
/// mass-conserving film's), measured over ε 0.3 … 0.9 against the converged `reynolds` answer
/// (tests/finite_mass_conserving.rs, `fixed_mesh_accuracy`).
const FIXED_THETA_ERROR: f64 = 40.0;

/// The θ count of the fixed uniform mesh for `accuracy`.
fn fixed_theta_count(accuracy: f64) -> usize {
    ((FIXED_THETA_ERROR / (SHARE * accuracy)).sqrt().ceil() as usize).clamp(16, MAX_CELLS)
}

/// Bound on either adaptive count (far above what the accepted accuracies ask for).
const MAX_CELLS: usize = 1024;

/// The adaptive cell counts and gradings (tests/finite_accuracy.rs checks the errors they give).
fn adaptive(accuracy: f64, l_over_d: f64) -> MeshLayout {
    // Axial error ≈ z_error / n_z²: measured 0.38 (L/D 0.1), 1.15 (0.25), 1.74 (0.5),
    // 1.7 (1), 2.0 (2) with the grading below; this fit bounds it.
    // (Written so that no L/D, however extreme, overflows.)
    let z_error = 2.2 / (1.0 + 0.15 / l_over_d);
    // Short bearings keep the parabola-exact uniform cells; longer ones, whose pressure falls
    // from a plateau near the ends, grade toward the ends.
    let end_grading = (0.6 + 0.18 * l_over_d.log2()).clamp(0.0, 0.9);
    // At most √(9.2 / 3.5e-5) ≈ 513 cells for the smallest accepted accuracy.
    let count = |error: f64, min: usize| {
        ((error / (SHARE * accuracy)).sqrt().ceil() as usize).clamp(min, MAX_CELLS)
    };
    MeshLayout {
        n_theta: count(THETA_ERROR, 16),
        n_z: count(z_error, 6),
        theta_grading: THETA_GRADING,
        end_grading,
        parabolic_wall: true,
        fixed_in_bearing: false,
    }
}
