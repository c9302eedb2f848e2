//! The interface shared by all film models: geometry, kinematics, outputs, errors.

use nalgebra::{Matrix2, Vector2};
use serde::{Deserialize, Serialize};

/// Bearing geometry and lubricant (docs/theory.md section 1).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct BearingGeometry {
    /// Journal diameter D [m].
    pub diameter_m: f64,
    /// Bearing length L [m].
    pub length_m: f64,
    /// Radial clearance c [m].
    pub clearance_m: f64,
    /// Dynamic viscosity μ [Pa·s].
    pub viscosity_pa_s: f64,
}

impl BearingGeometry {
    /// The paper's bearing (Table 2): D = 20 mm, c = 20 µm, μ = 0.0117 Pa·s, L = ld · D.
    pub fn paper(length_to_diameter: f64) -> Self {
        Self {
            diameter_m: 0.020,
            length_m: 0.020 * length_to_diameter,
            clearance_m: 20e-6,
            viscosity_pa_s: 0.0117,
        }
    }

    /// Journal radius R = D/2 [m].
    pub fn radius_m(&self) -> f64 {
        0.5 * self.diameter_m
    }

    /// Rejects non-finite or non-positive dimensions and viscosity, and c ≥ R.
    pub fn validate(&self) -> Result<(), FilmError> {
        let checks = [
            ("D", self.diameter_m),
            ("L", self.length_m),
            ("c", self.clearance_m),
            ("mu", self.viscosity_pa_s),
        ];
        for (name, value) in checks {
            if !value.is_finite() || value <= 0.0 {
                return Err(FilmError::InvalidParameter {
                    name,
                    value,
                    reason: "must be finite and > 0",
                });
            }
        }
        if self.clearance_m >= self.radius_m() {
            return Err(FilmError::InvalidParameter {
                name: "c",
                value: self.clearance_m,
                reason: "must be smaller than the journal radius D/2",
            });
        }
        Ok(())
    }
}

/// Journal motion relative to the bearing, in the bearing frame (docs/theory.md section 1).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Kinematics {
    /// e = journal centre − bearing centre [m].
    pub eccentricity_m: Vector2<f64>,
    /// v = de/dt [m/s].
    pub velocity_m_s: Vector2<f64>,
    /// Journal angular velocity relative to the bearing, counter-clockwise positive [rad/s].
    pub omega_rad_s: f64,
}

impl Kinematics {
    pub fn new(e_m: [f64; 2], v_m_s: [f64; 2], omega_rad_s: f64) -> Self {
        Self {
            eccentricity_m: Vector2::new(e_m[0], e_m[1]),
            velocity_m_s: Vector2::new(v_m_s[0], v_m_s[1]),
            omega_rad_s,
        }
    }

    /// Checks every component is finite and the film has not collapsed; returns ε = |e|/c.
    pub fn validate(&self, geometry: &BearingGeometry) -> Result<f64, FilmError> {
        let components = [
            ("e_x", self.eccentricity_m.x),
            ("e_y", self.eccentricity_m.y),
            ("v_x", self.velocity_m_s.x),
            ("v_y", self.velocity_m_s.y),
            ("omega", self.omega_rad_s),
        ];
        for (name, value) in components {
            if !value.is_finite() {
                return Err(FilmError::NonFiniteInput { name, value });
            }
        }
        let eps = self.eccentricity_m.norm() / geometry.clearance_m;
        if eps >= 1.0 {
            return Err(FilmError::FilmCollapse { eps });
        }
        Ok(eps)
    }
}

/// What a film model returns for one evaluation. Angles are θ in the bearing frame,
/// counter-clockwise from +X, wrapped to [0, 2π).
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct FilmOutput {
    /// Force of the film on the journal [N].
    pub force_n: Vector2<f64>,
    /// Eccentricity ratio ε = |e|/c [-].
    pub eps: f64,
    /// Minimum film thickness c(1 − ε) [m].
    pub h_min_m: f64,
    /// Largest film pressure [Pa] (0 when no positive pressure exists).
    pub p_max_pa: f64,
    /// Angle θ where the pressure is largest [rad].
    pub p_max_angle_rad: f64,
    /// Start θ1 of the positive-pressure zone [rad] (for full-film models the full circle
    /// starts at the maximum film thickness).
    pub theta_1_rad: f64,
    /// End θ2 of the positive-pressure zone [rad].
    pub theta_2_rad: f64,
    /// Viscous friction torque of the film on the journal about its axis [N·m]
    /// (opposes omega: negative for omega > 0).
    pub friction_torque_n_m: f64,
    /// Power dissipated in the film by shear [W] (≥ 0).
    pub power_loss_w: f64,
    /// Net flow leaving the film through both ends [m³/s].
    pub side_flow_m3_s: f64,
    /// Flow entering the film through the oil supply [m³/s] (0 without a supply).
    pub supply_flow_m3_s: f64,
    /// Oil volume in the clearance [m³]. Finite `MassConserving`: Σ θ ∫h dA over the cells,
    /// the film content itself. Finite `Reynolds` and `Clip` do not track what is in the
    /// cavity: their cells with p > 0 (and supplied cells) count full, the cavitated ones
    /// (p = 0) empty. The short-bearing models assume a full clearance: 2πRLc.
    pub film_volume_m3: f64,
    /// Fraction of the bearing surface that is cavitated [-]. Finite `MassConserving`: the
    /// area of the cells with film fraction θ < 1; `Reynolds` and `Clip`: of the cells with
    /// p = 0. Short-bearing models, where their pressure is zero: 0 (Sommerfeld), 0.5
    /// (Gümbel and Dynamic, whose positive zone is half the circle).
    pub cavitated_area_fraction: f64,
}

/// Linearisation of the force about the evaluated point, at fixed omega
/// (rotordynamics convention, docs/theory.md section 1).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct FilmCoefficients {
    /// K_ij = −∂F_i/∂e_j [N/m].
    pub stiffness_n_m: Matrix2<f64>,
    /// C_ij = −∂F_i/∂v_j [N·s/m].
    pub damping_n_s_m: Matrix2<f64>,
    /// ∂F_i/∂omega [N·s/rad], needed by the mechanism's Jacobian (omega is a state function).
    pub force_per_omega_n_s: Vector2<f64>,
}

/// Why a film model could not produce a force.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum FilmError {
    #[error("parameter {name} = {value} is invalid: {reason}")]
    InvalidParameter {
        name: &'static str,
        value: f64,
        reason: &'static str,
    },
    #[error("input {name} = {value} is not finite")]
    NonFiniteInput { name: &'static str, value: f64 },
    #[error("film collapse: eccentricity ratio eps = {eps} >= 1 (journal touches the bearing)")]
    FilmCollapse { eps: f64 },
    /// A saved model state (the mass-conserving film content) that cannot be the model's.
    #[error("invalid film state: {reason}")]
    InvalidState { reason: String },
    #[error("{solver} did not converge: residual {residual:e} after {iterations} iterations")]
    NotConverged {
        solver: &'static str,
        iterations: usize,
        residual: f64,
    },
}

/// A film-force model: F(e, v, omega) plus derived outputs.
///
/// `&mut self` because a model may keep a warm start (the Finite model keeps its last pressure
/// field); the result must not depend on that warm start beyond the solver tolerance.
pub trait FilmModel {
    /// The geometry the model was built for (already validated).
    fn geometry(&self) -> &BearingGeometry;

    /// Force and derived outputs at `kinematics`.
    fn evaluate(&mut self, kinematics: &Kinematics) -> Result<FilmOutput, FilmError>;

    /// Force, derived outputs and the dynamic coefficients K, C (analytic or automatic
    /// differentiation of the model; never finite differences inside the model).
    fn evaluate_linearized(
        &mut self,
        kinematics: &Kinematics,
    ) -> Result<(FilmOutput, FilmCoefficients), FilmError>;

    /// Whether the model carries a film state in time (the mass-conserving Finite model):
    /// then `evaluate` answers for the current content and `advance` moves it.
    fn has_film_state(&self) -> bool {
        false
    }

    /// Moves the film content from t to t + `step_s` with the inputs at t (e extrapolated by
    /// v over the step, v and omega held). A no-op for models without a film state. On an
    /// error the content is the one before the call (only warm starts may differ).
    fn advance(&mut self, kinematics: &Kinematics, step_s: f64) -> Result<(), FilmError> {
        let _ = (kinematics, step_s);
        Ok(())
    }
}
