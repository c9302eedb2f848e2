//! K, C and ∂F/∂ω of the Finite model from its discrete solution: the adjoint away from rest,
//! the one-sided slopes of the homogeneous problem at rest (rest.rs).

use super::assemble::{Frame, Perturbation};
use super::field::LineOfCentres;
use super::{not_finite, sensitivity, Finite, EPS_MESH_FOLLOWS};
use crate::physics::{Cavitation, FilmCoefficients, FilmError, FilmOutput, Kinematics, Supply};
use nalgebra::{Matrix2, Vector2};

impl Finite {
    pub(super) fn coefficients(
        &mut self,
        dir: LineOfCentres,
        frame: &Frame,
        output: &FilmOutput,
        kinematics: &Kinematics,
    ) -> Result<FilmCoefficients, FilmError> {
        if self.at_rest() {
            return self.coefficients_at_rest(dir, frame);
        }
        let clipped = self.options.cavitation == Cavitation::Clip;
        let solution = sensitivity::Solution {
            coef: &self.inner.coef,
            linear: if clipped {
                &self.inner.linear
            } else {
                &self.inner.pressure
            },
            pressure: &self.inner.pressure,
            clipped,
            supply: &self.inner.supply,
        };
        self.inner.adjoint.solve(
            &mut self.inner.ws,
            &self.inner.modes,
            &self.inner.axial,
            &solution,
        );
        let mut d = |direction| {
            self.inner.adjoint.force_derivative(
                &self.inner.theta,
                &self.inner.axial,
                frame,
                &solution,
                direction,
            )
        };
        let d_er = d(Perturbation::Radial);
        let d_vr = d(Perturbation::RadialVelocity);
        let d_vt = d(Perturbation::TangentialVelocity);
        let d_omega = d(Perturbation::Omega);
        let rot = Matrix2::new(dir.cos_phi, -dir.sin_phi, dir.sin_phi, dir.cos_phi);
        let dfdv_local = Matrix2::new(d_vr[0], d_vt[0], d_vr[1], d_vt[1]);
        let dfdv = rot * dfdv_local * rot.transpose();
        let dfde_r = rot * Vector2::new(d_er[0], d_er[1]);
        let eps = frame.e_r / self.geometry.clearance_m;
        let dfde_t = if eps > EPS_MESH_FOLLOWS && !self.inner.layout.fixed_in_bearing {
            // F(Q e, Q v) = Q F(e, v) for every rotation Q (the mesh turns with e), so along
            // e_t: |e| ∂F/∂e_t = J F − (∂F/∂v) J v, J the 90° rotation. This includes the mesh
            // turning, so it is the exact derivative of what `evaluate` returns.
            // Grooves fixed in the bearing break that symmetry: turning e by dφ also moves
            // them through the mesh, which adds (dψ_arc/dφ) ∂F/∂(shift).
            let f = output.force_n;
            let v = kinematics.velocity_m_s;
            let jf = Vector2::new(-f.y, f.x);
            let jv = Vector2::new(-v.y, v.x);
            let shift_per_turn = self.inner.arcs.shift_per_turn;
            let shift = if shift_per_turn != 0.0 {
                let d_shift = d(Perturbation::SupplyShift);
                rot * Vector2::new(d_shift[0], d_shift[1]) * shift_per_turn
            } else {
                Vector2::zeros()
            };
            (jf - dfdv * jv + shift) / frame.e_r
        } else {
            // A mesh fixed in the bearing does not move when e turns (nor, by convention, the
            // +X line of centres at e = 0). On it the grooves stay put and the max-film line
            // slides through the cells instead: dψ_arc/dφ is one more than on a turning mesh.
            let d_et = d(Perturbation::TangentialFixedMesh);
            let mut dfde_t = rot * Vector2::new(d_et[0], d_et[1]);
            let shift_per_turn = self.inner.arcs.shift_per_turn + 1.0;
            let supplied = self.options.supply != Supply::None;
            if self.inner.layout.fixed_in_bearing && eps > EPS_MESH_FOLLOWS && supplied {
                let d_shift = d(Perturbation::SupplyShift);
                dfde_t += rot * Vector2::new(d_shift[0], d_shift[1]) * shift_per_turn / frame.e_r;
            }
            dfde_t
        };
        let mut dfde_local = Matrix2::zeros();
        dfde_local.set_column(0, &dfde_r);
        dfde_local.set_column(1, &dfde_t);
        let dfde = dfde_local * rot.transpose();
        finite_coefficients(FilmCoefficients {
            stiffness_n_m: -dfde,
            damping_n_s_m: -dfdv,
            force_per_omega_n_s: rot * Vector2::new(d_omega[0], d_omega[1]),
        })
    }
}

pub(super) fn finite_coefficients(
    coefficients: FilmCoefficients,
) -> Result<FilmCoefficients, FilmError> {
    let finite = coefficients.stiffness_n_m.iter().all(|x| x.is_finite())
        && coefficients.damping_n_s_m.iter().all(|x| x.is_finite())
        && coefficients
            .force_per_omega_n_s
            .iter()
            .all(|x| x.is_finite());
    if finite {
        Ok(coefficients)
    } else {
        Err(not_finite())
    }
}
