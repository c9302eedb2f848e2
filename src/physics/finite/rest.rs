//! The centred rest state, where the film force is not differentiable: K, C and ∂F/∂ω are
//! the one-sided slopes along each perturbation.

use super::assemble::{self, Columns, Frame, Perturbation};
use super::field::LineOfCentres;
use super::linearize::finite_coefficients;
use super::{complementarity, free_supplied_cells, short_bearing_guess, supply, Finite};
use crate::physics::{Cavitation, FilmCoefficients, FilmError};
use nalgebra::{Matrix2, Vector2};

impl Finite {
    /// No load at all: the source is zero (e = 0, v = 0, no supply pressure and the ends at
    /// p_a = 0), so p ≡ 0 and every cell is on the edge of cavitating. (With p_a > 0 the
    /// centred film is full, p ≡ p_a, and differentiable: the adjoint serves it.) F is then
    /// positively homogeneous to first order: along a direction x, F(δx) = δ F₁(x) + O(δ²),
    /// F₁ the force of the same cavitation problem with A unchanged and b = db/dx. K, C and
    /// ∂F/∂ω are these one-sided slopes (the adjoint's, on the all-cavitated set, would be
    /// zero).
    pub(super) fn at_rest(&self) -> bool {
        let coef = &self.inner.coef;
        (0..coef.beta.len()).all(|k| coef.column_source(k) == 0.0 && coef.end_source(k) == 0.0)
    }

    pub(super) fn coefficients_at_rest(
        &mut self,
        dir: LineOfCentres,
        frame: &Frame,
    ) -> Result<FilmCoefficients, FilmError> {
        let d_er = self.response_at_rest(frame, Perturbation::Radial)?;
        let d_vr = self.response_at_rest(frame, Perturbation::RadialVelocity)?;
        let d_vt = self.response_at_rest(frame, Perturbation::TangentialVelocity)?;
        let d_omega = self.response_at_rest(frame, Perturbation::Omega)?;
        // At e = 0 the line of centres is +X by convention, so e along +Y turns a mesh that
        // follows e by 90°: F(J δ) = J F(δ) unless grooves fixed in the bearing or a fixed mesh
        // break that symmetry, where the tangential response is taken on the mesh as it is.
        let symmetric =
            !self.inner.layout.fixed_in_bearing && self.inner.arcs.shift_per_turn == 0.0;
        let d_et = if symmetric {
            [-d_er[1], d_er[0]]
        } else {
            self.response_at_rest(frame, Perturbation::TangentialFixedMesh)?
        };
        let rot = Matrix2::new(dir.cos_phi, -dir.sin_phi, dir.sin_phi, dir.cos_phi);
        let dfde = rot * Matrix2::new(d_er[0], d_et[0], d_er[1], d_et[1]) * rot.transpose();
        let dfdv = rot * Matrix2::new(d_vr[0], d_vt[0], d_vr[1], d_vt[1]) * rot.transpose();
        finite_coefficients(FilmCoefficients {
            stiffness_n_m: -dfde,
            damping_n_s_m: -dfdv,
            force_per_omega_n_s: rot * Vector2::new(d_omega[0], d_omega[1]),
        })
    }

    /// F₁ along `direction` at rest (see `at_rest`), in the line-of-centres frame.
    fn response_at_rest(
        &mut self,
        frame: &Frame,
        direction: Perturbation,
    ) -> Result<[f64; 2], FilmError> {
        let inner = &mut *self.inner;
        // This problem has an operator of its own: the solver's factors no longer fit the last
        // evaluation's.
        inner.operator_for = None;
        let mut slope = Columns::default();
        slope.fill_derivative(&inner.theta, &inner.axial, frame, direction);
        supply::impose_derivative(&inner.supply, &inner.theta, direction, &mut slope);
        // The operator at rest with the source's slope as its source.
        let mut problem = inner.coef.clone();
        for (k, beta) in problem.beta.iter_mut().enumerate() {
            *beta = slope.column_source(k);
        }
        problem.supply_pressure_pa = 0.0;
        // At rest p_a = 0 (`at_rest`), so the ends add nothing to the slope's source.
        problem.ambient_pa = 0.0;
        let m = inner.axial.m;
        let mut cavitated = vec![false; inner.pressure.len()];
        short_bearing_guess(&problem, &inner.modes, &mut cavitated);
        free_supplied_cells(&inner.supply, m, &mut cavitated);
        let mut p = vec![0.0; inner.pressure.len()];
        match self.options.cavitation {
            Cavitation::Reynolds | Cavitation::MassConserving => {
                // Mass-conserving: at fixed film content, the locked cavity stays put.
                complementarity::solve_reynolds(
                    &mut inner.ws,
                    &problem,
                    &inner.axial,
                    &inner.modes,
                    self.options.tolerance,
                    &inner.locked,
                    true,
                    &mut cavitated,
                    &mut p,
                )?;
            }
            Cavitation::Clip => {
                cavitated.fill(false);
                complementarity::solve_free(
                    &mut inner.ws,
                    &problem,
                    &inner.modes,
                    &cavitated,
                    true,
                    &mut p,
                )?;
                p.iter_mut().for_each(|v| *v = v.max(0.0));
            }
        }
        Ok(assemble::force(&problem, &inner.axial, &p))
    }
}
