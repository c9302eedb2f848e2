//! fmi2GetDirectionalDerivative of JournalBearing: `J · seed` for any outputs and inputs.
//!
//! Exact where the model has the derivative: F from K, C and dF/domega; eps and h_min from
//! their closed forms. Every other output (K, C themselves, p_max, the angles, the losses, and
//! any output added to the variable table later) gets a central difference quotient of the
//! model's own evaluation, computed on copies of the instance so that its cached outputs and
//! the Finite model's warm start stay exactly as they were (docs/fmus.md lists which is which).

use super::variables::*;
use super::{Evaluation, Failure, JournalBearing};
use crate::fmi2::{Access, CoSimModel, ValueRef, VarType};
use crate::fmus::declare::RAD;
use crate::physics::{finite::EPS_MESH_FOLLOWS, FilmCoefficients};

/// Relative step of the difference quotient. The truncation error is O(δ²) of the output's
/// curvature scale, the rounding error O(1e-16/δ), and the Finite model's solver tolerance
/// (1e-10) divided by δ stays at 1e-6 of the output: 1e-4 balances the three.
const RELATIVE_STEP: f64 = 1e-4;

/// The seed as a change of the five inputs (e_x, e_y, v_x, v_y, omega); a non-finite seed
/// has no meaningful product and is refused by name.
pub(super) fn input_change(knowns: &[ValueRef], seed: &[f64]) -> Result<[f64; 5], String> {
    let mut dx = [0.0; 5];
    for (&vr, &d) in knowns.iter().zip(seed) {
        if !d.is_finite() {
            let name = super::variable(vr).name;
            return Err(format!("the seed of {name} is {d}: seeds must be finite"));
        }
        if let Some(j) = INPUTS.iter().position(|&input| input == vr) {
            dx[j] += d;
        }
    }
    Ok(dx)
}

/// Angles are wrapped to [0, 2π): their difference is taken the short way round.
fn is_angle(vr: ValueRef) -> bool {
    matches!(
        super::variable(vr).ty,
        VarType::Real { unit: Some(unit), .. } if unit.name == RAD.name
    )
}

impl JournalBearing {
    /// `out[i]` = the change of `unknowns[i]` for the input change `dx` (to first order) at
    /// the current inputs.
    pub(super) fn directional(
        &mut self,
        unknowns: &[ValueRef],
        dx: &[f64; 5],
        out: &mut [f64],
    ) -> Result<(), String> {
        let coefficients = self.coefficients_untouched()?;
        let mut quotients: Option<Vec<f64>> = None;
        for (i, (slot, &vr)) in out.iter_mut().zip(unknowns).enumerate() {
            *slot = match self.exact(vr, dx, &coefficients) {
                Some(value) => value,
                None => {
                    if quotients.is_none() {
                        quotients = Some(self.difference_quotient(unknowns, dx)?);
                    }
                    quotients.as_ref().expect("just computed")[i]
                }
            };
        }
        Ok(())
    }

    /// K, C and dF/domega at the current inputs, without replacing a cached plain evaluation
    /// (a copy computes them then): reading a derivative never changes what F reads back.
    fn coefficients_untouched(&mut self) -> Result<FilmCoefficients, String> {
        let result = match &self.evaluation {
            Evaluation::Linearized(_) | Evaluation::Stale => self.linearized(),
            Evaluation::Output(_) => self.clone().linearized(),
        };
        result
            .map(|(_, coefficients)| coefficients)
            .map_err(Failure::message)
    }

    /// The derivative in closed form, for the outputs that have one.
    fn exact(&self, vr: ValueRef, dx: &[f64; 5], coefficients: &FilmCoefficients) -> Option<f64> {
        let (k, c, w) = (
            coefficients.stiffness_n_m,
            coefficients.damping_n_s_m,
            coefficients.force_per_omega_n_s,
        );
        let force = |i: usize| {
            -(k[(i, 0)] * dx[0] + k[(i, 1)] * dx[1]) - (c[(i, 0)] * dx[2] + c[(i, 1)] * dx[3])
                + w[i] * dx[4]
        };
        let clearance_m = self.parameters.clearance_m;
        // eps = |e|/c has a corner at e = 0; 0 is its symmetric derivative there (what a
        // central difference gives, and the only answer linear in the seed).
        let e_norm_m = self.e_m[0].hypot(self.e_m[1]);
        // The direction e/|e| first: |e| c underflows to 0 for a subnormal |e| (0/0 then).
        let eps = || {
            if e_norm_m > 0.0 {
                (self.e_m[0] / e_norm_m * dx[0] + self.e_m[1] / e_norm_m * dx[1]) / clearance_m
            } else {
                0.0
            }
        };
        // The Finite model's K and C at (almost) e = 0, where its pressure field vanishes or
        // its mesh has no line of centres to turn with, are not the slope of the force it
        // returns (e.g. 0 with clip cavitation): the force is differenced there instead.
        let centred_finite =
            self.parameters.model == MODEL_FINITE && e_norm_m <= EPS_MESH_FOLLOWS * clearance_m;
        match vr {
            F_X | F_Y if centred_finite => None,
            F_X => Some(force(0)),
            F_Y => Some(force(1)),
            EPS => Some(eps()),
            H_MIN => Some(-clearance_m * eps()),
            _ => None,
        }
    }

    /// `(y(x + t·dx) − y(x − t·dx)) / 2t` for every unknown, from two evaluations of copies of
    /// this instance. `t` makes the largest input change `RELATIVE_STEP` of that input's
    /// scale: the distance to the wall for e (so x ± t·dx never reaches it), the larger of |v|
    /// and c·|omega| for v, and |omega| (or |v|/c) for omega.
    fn difference_quotient(
        &self,
        unknowns: &[ValueRef],
        dx: &[f64; 5],
    ) -> Result<Vec<f64>, String> {
        let clearance_m = self.parameters.clearance_m;
        let eps = self.e_m[0].hypot(self.e_m[1]) / clearance_m;
        let speed_m_s = self.v_m_s[0].hypot(self.v_m_s[1]);
        let omega = self.omega_rad_s.abs();
        // 1 rad/s keeps the scales positive for a journal at rest.
        let omega_scale = omega.max(speed_m_s / clearance_m).max(1.0);
        let e_scale_m = clearance_m * (1.0 - eps);
        let v_scale_m_s = speed_m_s.max(clearance_m * omega_scale);
        let scales = [e_scale_m, e_scale_m, v_scale_m_s, v_scale_m_s, omega_scale];
        // The quotient is linear in the seed: take it along the seed divided by its largest
        // component, so that a huge seed cannot overflow the step.
        let size = dx.iter().fold(0.0, |m: f64, d| m.max(d.abs()));
        if size == 0.0 {
            return Ok(vec![0.0; unknowns.len()]);
        }
        let direction = dx.map(|d| d / size);
        let largest = direction
            .iter()
            .zip(scales)
            .map(|(d, scale)| d.abs() / scale)
            .fold(0.0, f64::max);
        let t = RELATIVE_STEP / largest;
        let plus = self.perturbed(unknowns, &direction, t)?;
        let minus = self.perturbed(unknowns, &direction, -t)?;
        Ok(unknowns
            .iter()
            .zip(plus.iter().zip(&minus))
            .map(|(&vr, (p, m))| {
                let mut difference = p - m;
                if is_angle(vr) {
                    difference = (difference + std::f64::consts::PI)
                        .rem_euclid(std::f64::consts::TAU)
                        - std::f64::consts::PI;
                }
                difference / (2.0 * t) * size
            })
            .collect())
    }

    /// The unknowns read from a copy of this instance moved to x + t·dx.
    fn perturbed(&self, unknowns: &[ValueRef], dx: &[f64; 5], t: f64) -> Result<Vec<f64>, String> {
        let mut copy = self.clone();
        // Warnings of a neighbouring point are not the instance's: the copy has its own record.
        copy.warned_resolution = super::WarnedResolution::default();
        for (&vr, d) in INPUTS.iter().zip(dx) {
            let value = copy.get_real(vr)? + t * d;
            copy.set_real(vr, value)?;
        }
        copy.prepare_get(Access::Real, unknowns);
        unknowns
            .iter()
            .map(|&vr| {
                copy.get_real(vr).map_err(|e| {
                    format!(
                        "the difference quotient of {} needs the film at a neighbouring point: {e}",
                        super::variable(vr).name
                    )
                })
            })
            .collect()
    }
}
