//! K, C and ∂F/∂ω by forward-mode automatic differentiation (`num_dual::Dual64`) of each
//! model's generic force code: one pass per input (e_x, e_y, v_x, v_y, ω), exact to rounding.

use super::Scalar;
use crate::physics::{FilmCoefficients, Kinematics};
use nalgebra::{Matrix2, Vector2};
use num_dual::Dual64;

/// Below this ε the line of centres of Gümbel and Dynamic is differentiated at ε = this value
/// along the same direction (+X at e = 0).
///
/// Why: u = e/|e| has an infinite derivative at e = 0, and the rotation terms of ∂F/∂e are
/// differences of O(1) parts that cancel to O(ε), losing ~ulp/ε relative accuracy. At 1e-8 that
/// loss and the O(ε) shift of the evaluation point are both ~1e-8 relative. For Gümbel, whose
/// force is not differentiable at e = 0 (its zone turns with e), this gives the one-sided
/// limit along the reported line of centres; Dynamic is smooth there and this is its derivative.
pub(crate) const EPS_LINEARIZATION_FLOOR: f64 = 1e-8;

/// A force written once for any scalar.
pub(crate) trait GenericForce {
    /// Whether the force code divides by |e| (line-of-centres basis), see
    /// [`EPS_LINEARIZATION_FLOOR`].
    const USES_LINE_OF_CENTRES: bool;
    fn clearance_m(&self) -> f64;
    fn force<T: Scalar>(&self, e: [T; 2], v: [T; 2], omega: T) -> [T; 2];
}

/// The dynamic coefficients of `model` at `kinematics` (already validated).
pub(crate) fn coefficients<M: GenericForce>(
    model: &M,
    kinematics: &Kinematics,
) -> FilmCoefficients {
    let mut e = [kinematics.eccentricity_m.x, kinematics.eccentricity_m.y];
    if M::USES_LINE_OF_CENTRES {
        let c = model.clearance_m();
        let norm = e[0].hypot(e[1]);
        if norm < EPS_LINEARIZATION_FLOOR * c {
            let (ux, uy) = if norm > 0.0 {
                (e[0] / norm, e[1] / norm)
            } else {
                (1.0, 0.0)
            };
            e = [
                EPS_LINEARIZATION_FLOOR * c * ux,
                EPS_LINEARIZATION_FLOOR * c * uy,
            ];
        }
    }
    let v = [kinematics.velocity_m_s.x, kinematics.velocity_m_s.y];
    let omega = kinematics.omega_rad_s;
    let seed = |x: f64, on: bool| {
        if on {
            Dual64::from_re(x).derivative()
        } else {
            Dual64::from_re(x)
        }
    };
    // Column j = ∂F/∂input_j.
    let column = |j: usize| {
        let f = model.force(
            [seed(e[0], j == 0), seed(e[1], j == 1)],
            [seed(v[0], j == 2), seed(v[1], j == 3)],
            seed(omega, j == 4),
        );
        Vector2::new(f[0].eps, f[1].eps)
    };
    let (de_x, de_y, dv_x, dv_y) = (column(0), column(1), column(2), column(3));
    FilmCoefficients {
        stiffness_n_m: -Matrix2::from_columns(&[de_x, de_y]),
        damping_n_s_m: -Matrix2::from_columns(&[dv_x, dv_y]),
        force_per_omega_n_s: column(4),
    }
}
