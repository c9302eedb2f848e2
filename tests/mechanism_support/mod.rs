//! Test force laws for the mechanism tests (stand-ins for the film models being written).
#![allow(dead_code)]

use lubejoint::physics::{
    BearingGeometry, FilmCoefficients, FilmError, FilmModel, FilmOutput, Kinematics,
};
use nalgebra::{Matrix2, Vector2};

fn output(force_n: Vector2<f64>, eps: f64, geometry: &BearingGeometry) -> FilmOutput {
    FilmOutput {
        force_n,
        eps,
        h_min_m: geometry.clearance_m * (1.0 - eps),
        p_max_pa: 0.0,
        p_max_angle_rad: 0.0,
        theta_1_rad: 0.0,
        theta_2_rad: 0.0,
        friction_torque_n_m: 0.0,
        power_loss_w: 0.0,
        side_flow_m3_s: 0.0,
        supply_flow_m3_s: 0.0,
        ..FilmOutput::default()
    }
}

/// F = 0 everywhere (no collapse check: the joint is simply absent).
pub struct ZeroFilm(pub BearingGeometry);

impl FilmModel for ZeroFilm {
    fn geometry(&self) -> &BearingGeometry {
        &self.0
    }
    fn evaluate(&mut self, k: &Kinematics) -> Result<FilmOutput, FilmError> {
        let eps = k.eccentricity_m.norm() / self.0.clearance_m;
        Ok(output(Vector2::zeros(), eps, &self.0))
    }
    fn evaluate_linearized(
        &mut self,
        k: &Kinematics,
    ) -> Result<(FilmOutput, FilmCoefficients), FilmError> {
        Ok((
            self.evaluate(k)?,
            FilmCoefficients {
                stiffness_n_m: Matrix2::zeros(),
                damping_n_s_m: Matrix2::zeros(),
                force_per_omega_n_s: Vector2::zeros(),
            },
        ))
    }
}

/// A squeeze-film-like nonlinear law that stiffens towards contact (s = ε²):
///   F = −k0 e/(1 − s) − c0 (v − ½ omega R e)/(1 − s)^{3/2},  R = rotation by +90°.
/// The ½ omega R e term mimics the hydrodynamic wedge (the film sees v − ½ omega × e), so
/// ∂F/∂omega ≠ 0. Collapses (error) at ε ≥ 1. K, C, ∂F/∂omega are analytic.
pub struct StiffFilm {
    pub geometry: BearingGeometry,
    pub k0_n_m: f64,
    pub c0_n_s_m: f64,
    pub evaluations: u64,
}

impl StiffFilm {
    pub fn new(k0_n_m: f64, c0_n_s_m: f64) -> Self {
        Self {
            geometry: BearingGeometry::paper(0.5),
            k0_n_m,
            c0_n_s_m,
            evaluations: 0,
        }
    }

    fn parts(
        &mut self,
        k: &Kinematics,
    ) -> Result<(Vector2<f64>, f64, FilmCoefficients), FilmError> {
        self.evaluations += 1;
        let eps = k.validate(&self.geometry)?;
        let c2 = self.geometry.clearance_m.powi(2);
        let e = k.eccentricity_m;
        let s = e.norm_squared() / c2;
        let rot = Matrix2::new(0.0, -1.0, 1.0, 0.0);
        let a = 1.0 / (1.0 - s);
        let b = a * a.sqrt();
        let da = a * a;
        let db = 1.5 * b * a;
        let w = k.velocity_m_s - rot * e * (0.5 * k.omega_rad_s);
        let force = -e * (self.k0_n_m * a) - w * (self.c0_n_s_m * b);
        let ds_de = e.transpose() * (2.0 / c2);
        let stiffness = Matrix2::identity() * (self.k0_n_m * a)
            + e * ds_de * (self.k0_n_m * da)
            + w * ds_de * (self.c0_n_s_m * db)
            - rot * (self.c0_n_s_m * b * 0.5 * k.omega_rad_s);
        let coefficients = FilmCoefficients {
            stiffness_n_m: stiffness,
            damping_n_s_m: Matrix2::identity() * (self.c0_n_s_m * b),
            force_per_omega_n_s: rot * e * (0.5 * self.c0_n_s_m * b),
        };
        Ok((force, eps, coefficients))
    }
}

impl FilmModel for StiffFilm {
    fn geometry(&self) -> &BearingGeometry {
        &self.geometry
    }
    fn evaluate(&mut self, k: &Kinematics) -> Result<FilmOutput, FilmError> {
        let (force, eps, _) = self.parts(k)?;
        Ok(output(force, eps, &self.geometry))
    }
    fn evaluate_linearized(
        &mut self,
        k: &Kinematics,
    ) -> Result<(FilmOutput, FilmCoefficients), FilmError> {
        let (force, eps, coefficients) = self.parts(k)?;
        Ok((output(force, eps, &self.geometry), coefficients))
    }
}
