//! One crank revolution of the monolithic slider–crank with a stiff test force law
//! (squeeze-film-like, stiffening towards contact), to time the integrator's own overhead.

use criterion::{criterion_group, criterion_main, Criterion};
use lubejoint::mechanism::{simulate, End, Parameters, Sampling, SimulationOptions, Tolerances};
use lubejoint::physics::{
    BearingGeometry, FilmCoefficients, FilmError, FilmModel, FilmOutput, Kinematics,
};
use nalgebra::{Matrix2, Vector2};
use std::hint::black_box;

/// F = −k0 e/(1 − ε²) − c0 v/(1 − ε²)^{3/2}, analytic K and C.
struct StiffLaw {
    geometry: BearingGeometry,
    k0: f64,
    c0: f64,
}

impl StiffLaw {
    fn eval(&self, k: &Kinematics) -> Result<(FilmOutput, FilmCoefficients), FilmError> {
        let eps = k.validate(&self.geometry)?;
        let c2 = self.geometry.clearance_m.powi(2);
        let e = k.eccentricity_m;
        let v = k.velocity_m_s;
        let a = 1.0 / (1.0 - eps * eps);
        let b = a * a.sqrt();
        let force = -e * (self.k0 * a) - v * (self.c0 * b);
        let ds_de = e.transpose() * (2.0 / c2);
        let stiffness = Matrix2::identity() * (self.k0 * a)
            + e * ds_de * (self.k0 * a * a)
            + v * ds_de * (self.c0 * 1.5 * b * a);
        let output = FilmOutput {
            force_n: force,
            eps,
            h_min_m: self.geometry.clearance_m * (1.0 - eps),
            p_max_pa: 0.0,
            p_max_angle_rad: 0.0,
            theta_1_rad: 0.0,
            theta_2_rad: 0.0,
            friction_torque_n_m: 0.0,
            power_loss_w: 0.0,
            side_flow_m3_s: 0.0,
            supply_flow_m3_s: 0.0,
            ..FilmOutput::default()
        };
        let coefficients = FilmCoefficients {
            stiffness_n_m: stiffness,
            damping_n_s_m: Matrix2::identity() * (self.c0 * b),
            force_per_omega_n_s: Vector2::zeros(),
        };
        Ok((output, coefficients))
    }
}

impl FilmModel for StiffLaw {
    fn geometry(&self) -> &BearingGeometry {
        &self.geometry
    }
    fn evaluate(&mut self, k: &Kinematics) -> Result<FilmOutput, FilmError> {
        Ok(self.eval(k)?.0)
    }
    fn evaluate_linearized(
        &mut self,
        k: &Kinematics,
    ) -> Result<(FilmOutput, FilmCoefficients), FilmError> {
        self.eval(k)
    }
}

fn one_revolution(c: &mut Criterion) {
    let params = Parameters::default();
    let options = SimulationOptions {
        end: End::Revolutions { count: 1.0 },
        sampling: Sampling::CrankAngle {
            points_per_revolution: 360,
        },
        tolerances: Tolerances::default(),
    };
    // k0 = 1e6 N/m, c0 = 1e4 N·s/m: the journal runs to ε ≈ 0.997 (c_eff ~ 1e7 N·s/m).
    let mut law = StiffLaw {
        geometry: BearingGeometry::paper(0.5),
        k0: 1e6,
        c0: 1e4,
    };
    let series = simulate(&mut law, &params, &options).expect("benchmark run");
    let max_eps = series.eps.iter().cloned().fold(0.0, f64::max);
    println!("one revolution: {:?}, max eps {max_eps:.4}", series.stats);
    c.bench_function("mechanism/one_revolution_stiff_law", |b| {
        b.iter(|| simulate(black_box(&mut law), &params, &options).expect("benchmark run"))
    });
}

criterion_group!(benches, one_revolution);
criterion_main!(benches);
