//! Short-bearing (Ocvirk) film models: Sommerfeld, Gümbel and the paper's Dynamic model
//! (docs/theory.md section 2).
//!
//! All three integrate the same short-bearing pressure
//! `p(θ, z) = G(θ)(z² − L²/4)/(2h³)` and differ only in where they keep it:
//! the full circle (Sommerfeld), the fixed half ψ ∈ [0, π] (Gümbel), or the half circle where
//! `G < 0`, i.e. where the pressure is really positive (Dynamic).
//!
//! Layout: [`kinematics`] (line-of-centres basis, Cartesian so that e = 0 is harmless),
//! [`integrals`] (the J integrals: closed forms and the paper's rectangle rule),
//! [`sommerfeld`], [`gumbel`], [`dynamic`] (the models), [`outputs`] (p_max, θ1/θ2, torque,
//! power) and [`linearize`] (K and C by forward-mode automatic differentiation).
//!
//! The force code of each model is generic over a [`Scalar`] (f64 or a `num_dual` dual number)
//! so that the very same expressions give F and its exact derivatives.

mod dynamic;
mod gumbel;
mod integrals;
mod kinematics;
mod linearize;
mod outputs;
mod sommerfeld;

pub use dynamic::Dynamic;
pub use gumbel::Gumbel;
pub use sommerfeld::Sommerfeld;

use num_dual::DualNum;

/// The scalar the force code is written for: f64 for evaluation, a dual number for K and C.
pub(crate) trait Scalar: DualNum<Primitive = f64> + Copy {}
impl<T: DualNum<Primitive = f64> + Copy> Scalar for T {}

use crate::physics::{
    BearingGeometry, FilmCoefficients, FilmError, FilmModel, FilmOutput, Kinematics,
};
use kinematics::Frame;
use linearize::{coefficients, GenericForce};
use outputs::{assemble, Zone};

/// What tells the three short-bearing models apart: the force expression (from
/// [`GenericForce`]) and the pressure zone their derived outputs report.
pub(crate) trait ShortBearing: GenericForce {
    fn geometry(&self) -> &BearingGeometry;
    fn zone(&self, frame: &Frame<f64>) -> Zone;
    /// The fraction of the surface where the model's pressure is zero.
    fn cavitated_area_fraction(&self) -> f64;
}

/// Every short-bearing model is a film model through the shared evaluation below.
impl<M: ShortBearing> FilmModel for M {
    fn geometry(&self) -> &BearingGeometry {
        ShortBearing::geometry(self)
    }

    fn evaluate(&mut self, kinematics: &Kinematics) -> Result<FilmOutput, FilmError> {
        evaluate(self, kinematics)
    }

    fn evaluate_linearized(
        &mut self,
        kinematics: &Kinematics,
    ) -> Result<(FilmOutput, FilmCoefficients), FilmError> {
        evaluate_linearized(self, kinematics)
    }
}

/// `FilmModel::evaluate` of every short-bearing model.
fn evaluate<M: ShortBearing>(model: &M, kinematics: &Kinematics) -> Result<FilmOutput, FilmError> {
    let geometry = ShortBearing::geometry(model);
    kinematics.validate(geometry)?;
    let e = [kinematics.eccentricity_m.x, kinematics.eccentricity_m.y];
    let v = [kinematics.velocity_m_s.x, kinematics.velocity_m_s.y];
    let frame = Frame::new(geometry, e, v, kinematics.omega_rad_s);
    let force = model.force(e, v, kinematics.omega_rad_s);
    let zone = model.zone(&frame);
    let fraction = model.cavitated_area_fraction();
    checked(assemble(
        geometry, kinematics, &frame, force, &zone, fraction,
    ))
}

/// `FilmModel::evaluate_linearized` of every short-bearing model.
fn evaluate_linearized<M: ShortBearing>(
    model: &M,
    kinematics: &Kinematics,
) -> Result<(FilmOutput, FilmCoefficients), FilmError> {
    let output = evaluate(model, kinematics)?;
    let k = checked_coefficients(coefficients(model, kinematics))?;
    Ok((output, k))
}

/// Finite inputs can still overflow (|v| near f64::MAX): report that instead of an Inf.
fn checked(output: FilmOutput) -> Result<FilmOutput, FilmError> {
    let values = [
        ("F_x", output.force_n.x),
        ("F_y", output.force_n.y),
        ("p_max", output.p_max_pa),
        ("friction_torque", output.friction_torque_n_m),
        ("power_loss", output.power_loss_w),
    ];
    for (name, value) in values {
        if !value.is_finite() {
            return Err(FilmError::NonFiniteInput { name, value });
        }
    }
    Ok(output)
}

fn checked_coefficients(k: FilmCoefficients) -> Result<FilmCoefficients, FilmError> {
    let all = k
        .stiffness_n_m
        .iter()
        .chain(k.damping_n_s_m.iter())
        .chain(k.force_per_omega_n_s.iter());
    for &value in all {
        if !value.is_finite() {
            return Err(FilmError::NonFiniteInput {
                name: "K/C (overflow)",
                value,
            });
        }
    }
    Ok(k)
}
