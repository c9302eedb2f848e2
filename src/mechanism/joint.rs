//! What the mechanism needs from the lubricated joint: a force law F(e, v, omega).
//!
//! Besides every [`FilmModel`], two stand-ins used in co-simulation: [`LinearizedForce`]
//! (the film linearised about the start of a communication step, docs/theory.md section 4) and
//! [`HeldForce`] (zero-order hold, the plain Gauss–Seidel coupling).

use crate::physics::{FilmCoefficients, FilmError, FilmModel, Kinematics};
use nalgebra::{Matrix2, Vector2};
use serde::{Deserialize, Serialize};

/// Force of the joint on the journal (the rod end P), from the journal motion relative to
/// the bearing (the slider), docs/theory.md section 1 conventions.
pub trait JointForce {
    /// F [N] at `kinematics`.
    fn force(&mut self, kinematics: &Kinematics) -> Result<Vector2<f64>, FilmError>;

    /// F and its derivatives K = −∂F/∂e, C = −∂F/∂v, ∂F/∂omega (they build the integrator's
    /// Jacobian, so they may be approximate but should capture the stiff part).
    fn force_and_coefficients(
        &mut self,
        kinematics: &Kinematics,
    ) -> Result<(Vector2<f64>, FilmCoefficients), FilmError>;

    /// A force law with a state of its own (the mass-conserving film) advances it over an
    /// accepted integrator step of `step_s` from `kinematics` (its start), and says it did;
    /// the force is a function of the state and the kinematics, fixed within a step.
    fn advance_state(&mut self, _kinematics: &Kinematics, _step_s: f64) -> Result<bool, FilmError> {
        Ok(false)
    }
}

impl<T: FilmModel> JointForce for T {
    fn advance_state(&mut self, kinematics: &Kinematics, step_s: f64) -> Result<bool, FilmError> {
        if !self.has_film_state() {
            return Ok(false);
        }
        FilmModel::advance(self, kinematics, step_s)?;
        Ok(true)
    }

    fn force(&mut self, kinematics: &Kinematics) -> Result<Vector2<f64>, FilmError> {
        Ok(self.evaluate(kinematics)?.force_n)
    }

    fn force_and_coefficients(
        &mut self,
        kinematics: &Kinematics,
    ) -> Result<(Vector2<f64>, FilmCoefficients), FilmError> {
        let (output, coefficients) = self.evaluate_linearized(kinematics)?;
        Ok((output.force_n, coefficients))
    }
}

/// F = F0 − K(e − e_ref) − C(v − v_ref) + (∂F/∂omega)(omega − omega_ref): the film linearised
/// about a reference point (the force the SliderCrank FMU uses within one linearised
/// co-simulation step).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct LinearizedForce {
    /// Force at the reference point [N].
    pub f0_n: Vector2<f64>,
    /// K = −∂F/∂e [N/m].
    pub stiffness_n_m: Matrix2<f64>,
    /// C = −∂F/∂v [N·s/m].
    pub damping_n_s_m: Matrix2<f64>,
    /// ∂F/∂omega [N·s/rad]; zero drops the omega dependence.
    pub force_per_omega_n_s: Vector2<f64>,
    /// Reference eccentricity [m].
    pub e_ref_m: Vector2<f64>,
    /// Reference velocity [m/s].
    pub v_ref_m_s: Vector2<f64>,
    /// Reference relative angular velocity [rad/s].
    pub omega_ref_rad_s: f64,
}

impl LinearizedForce {
    /// The linearisation of a film at `reference` from its force and coefficients there.
    pub fn new(
        reference: &Kinematics,
        f0_n: Vector2<f64>,
        coefficients: &FilmCoefficients,
    ) -> Self {
        Self {
            f0_n,
            stiffness_n_m: coefficients.stiffness_n_m,
            damping_n_s_m: coefficients.damping_n_s_m,
            force_per_omega_n_s: coefficients.force_per_omega_n_s,
            e_ref_m: reference.eccentricity_m,
            v_ref_m_s: reference.velocity_m_s,
            omega_ref_rad_s: reference.omega_rad_s,
        }
    }

    fn coefficients(&self) -> FilmCoefficients {
        FilmCoefficients {
            stiffness_n_m: self.stiffness_n_m,
            damping_n_s_m: self.damping_n_s_m,
            force_per_omega_n_s: self.force_per_omega_n_s,
        }
    }
}

/// Rejects non-finite kinematics: a linear law has no collapse of its own, but NaN must not
/// flow silently into the integrator.
fn check_finite(kinematics: &Kinematics) -> Result<(), FilmError> {
    let components = [
        ("e_x", kinematics.eccentricity_m.x),
        ("e_y", kinematics.eccentricity_m.y),
        ("v_x", kinematics.velocity_m_s.x),
        ("v_y", kinematics.velocity_m_s.y),
        ("omega", kinematics.omega_rad_s),
    ];
    for (name, value) in components {
        if !value.is_finite() {
            return Err(FilmError::NonFiniteInput { name, value });
        }
    }
    Ok(())
}

impl JointForce for LinearizedForce {
    fn force(&mut self, kinematics: &Kinematics) -> Result<Vector2<f64>, FilmError> {
        check_finite(kinematics)?;
        Ok(self.f0_n
            - self.stiffness_n_m * (kinematics.eccentricity_m - self.e_ref_m)
            - self.damping_n_s_m * (kinematics.velocity_m_s - self.v_ref_m_s)
            + self.force_per_omega_n_s * (kinematics.omega_rad_s - self.omega_ref_rad_s))
    }

    fn force_and_coefficients(
        &mut self,
        kinematics: &Kinematics,
    ) -> Result<(Vector2<f64>, FilmCoefficients), FilmError> {
        Ok((self.force(kinematics)?, self.coefficients()))
    }
}

/// A constant force (zero-order hold over a communication step). Its coefficients are zero,
/// which is exactly why holding F is explicit in the squeeze-film damping.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct HeldForce {
    /// The held force [N].
    pub force_n: Vector2<f64>,
}

impl JointForce for HeldForce {
    fn force(&mut self, kinematics: &Kinematics) -> Result<Vector2<f64>, FilmError> {
        check_finite(kinematics)?;
        Ok(self.force_n)
    }

    fn force_and_coefficients(
        &mut self,
        kinematics: &Kinematics,
    ) -> Result<(Vector2<f64>, FilmCoefficients), FilmError> {
        Ok((
            self.force(kinematics)?,
            FilmCoefficients {
                stiffness_n_m: Matrix2::zeros(),
                damping_n_s_m: Matrix2::zeros(),
                force_per_omega_n_s: Vector2::zeros(),
            },
        ))
    }
}
