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
    /// Jakobsson–Floberg–Olsson mass conservation (Elrod–Adams, complementarity form): each
    /// cell has p ≥ 0 and a film fraction 0 ≤ θ ≤ 1 with p (1 − θ) = 0, and the film content
    /// is a state that `FilmModel::advance` carries from one time to the next.
    MassConserving,
}

/// How the Finite model lays out its cells.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum FiniteMesh {
    /// The model picks the cell counts from `accuracy` and L/D (once, when it is built) and
    /// grades the θ cells toward h_min smoothly with ε, the axial cells toward the ends, so that
    /// the force is within `accuracy` of the mesh-converged one for ε ≤ 0.99. Default.
    Adaptive,
    /// `n_theta` × `n_z` cells turning with the line of centres (graded by `theta_grading`).
    Uniform,
    /// `n_theta` × `n_z` uniform cells fixed in the bearing frame, θ faces at 2πk/n_theta from
    /// +X (the paper's mesh).
    Paper,
}

/// Options of the Finite (FVM) model. Part of a saved model state (postcard, which is not
/// self-describing and ignores `#[serde(default)]`): adding, removing or reordering a field
/// changes the layout of every saved state, which the FMU's state format version must follow.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct FiniteOptions {
    /// Cells around the circumference (paper: 30; at least 4).
    pub n_theta: usize,
    /// Cells along the axis (paper: 30; at least 4).
    pub n_z: usize,
    pub cavitation: Cavitation,
    /// Relative tolerance of the complementarity solve.
    pub tolerance: f64,
    /// Keep the circumferential (θ) pressure-flow term (default). `false` drops it, so the
    /// FVM solves the short-bearing equation numerically (paper Table 8).
    pub circumferential_flow: bool,
    /// Grading of the θ mesh toward the minimum film, in [0, 1): 0 = uniform (the paper's
    /// mesh, default). g > 0 places the cell faces at the Sommerfeld angles of an eccentricity
    /// g·ε, so cells near h_min shrink like √((1 − gε)/(1 + gε)) (the pressure peak's width
    /// scales like √(1 − ε)).
    pub theta_grading: f64,
    /// The mesh.
    pub mesh: FiniteMesh,
    /// `Adaptive` only: the target relative error of the film force against the mesh-converged
    /// solution, in [`MIN_ACCURACY`, `MAX_ACCURACY`] (default 0.01).
    pub accuracy: f64,
    /// Where oil is supplied (default: nowhere, the periodic film).
    pub supply: Supply,
    /// Gauge pressure above the cavitation pressure at both ends z = ±L/2 [Pa] (default 0;
    /// about 1e5 for ends open to the atmosphere), for every cavitation option.
    pub ambient_pressure_pa: f64,
    /// `MassConserving` only: the film fraction θ of every cell at the start, in [0, 1]
    /// (default 1, a full film).
    pub initial_fill: f64,
}

/// Oil supply of the Finite model: where the film is held at the supply pressure. The
/// short-bearing models have no supply.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub enum Supply {
    /// None: the film is periodic around the circumference (p ≥ 0 only).
    #[default]
    None,
    /// p = `pressure_pa` on the axial line through the maximum film (moves with the journal;
    /// the assumption of the published finite-bearing tables).
    MaxFilmLine { pressure_pa: f64 },
    /// `count` equally spaced axial grooves fixed in the bearing, running the whole length;
    /// the first centred at `angle_rad` (counter-clockwise from +X), each `width_rad` wide;
    /// p = `pressure_pa` over them.
    AxialGrooves {
        pressure_pa: f64,
        count: usize,
        angle_rad: f64,
        width_rad: f64,
    },
}

impl Supply {
    /// The supply's gauge pressure [Pa] (0 without a supply).
    pub fn pressure_pa(&self) -> f64 {
        match *self {
            Supply::None => 0.0,
            Supply::MaxFilmLine { pressure_pa } | Supply::AxialGrooves { pressure_pa, .. } => {
                pressure_pa
            }
        }
    }
}

/// Smallest accepted `accuracy` (the finest adaptive mesh still costs about a millisecond).
pub const MIN_ACCURACY: f64 = 1e-4;
/// Largest accepted `accuracy` (coarser meshes stop resolving the peak at all).
pub const MAX_ACCURACY: f64 = 0.1;

fn default_accuracy() -> f64 {
    0.01
}

impl Default for FiniteOptions {
    fn default() -> Self {
        Self {
            n_theta: 30,
            n_z: 30,
            cavitation: Cavitation::Reynolds,
            tolerance: 1e-10,
            circumferential_flow: true,
            theta_grading: 0.0,
            mesh: FiniteMesh::Adaptive,
            accuracy: default_accuracy(),
            supply: Supply::None,
            ambient_pressure_pa: 0.0,
            initial_fill: 1.0,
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
