//! Slider–crank physics and API, with test force laws (tests/mechanism_support).

mod mechanism_support;

use lubejoint::mechanism::*;
use lubejoint::physics::{BearingGeometry, FilmError, FilmModel, Kinematics};
use mechanism_support::{StiffFilm, ZeroFilm};
use std::f64::consts::TAU;

fn tolerances(rtol: f64) -> Tolerances {
    // atol on e and v scaled with rtol from the defaults (1e-10 m, 1e-7 m/s at rtol 1e-6).
    Tolerances {
        rtol,
        atol_e_m: 1e-4 * rtol,
        atol_v_m_s: 1e-1 * rtol,
        ..Tolerances::default()
    }
}

fn options(revolutions: f64, rtol: f64) -> SimulationOptions {
    SimulationOptions {
        end: End::Revolutions { count: revolutions },
        sampling: Sampling::CrankAngle {
            points_per_revolution: 36,
        },
        tolerances: tolerances(rtol),
    }
}

fn last(v: &[f64]) -> f64 {
    *v.last().unwrap()
}

#[test]
fn zero_film_force_conserves_mechanical_energy() {
    // Conservation law: with F = 0 and τ = 0 only gravity (conservative) acts, so T + V is
    // constant. The crank speed must still vary (energy flows between crank, rod and
    // gravity), otherwise the test would be trivial.
    for gravity in [
        GravityDirection::AlongX,
        GravityDirection::MinusY,
        GravityDirection::Off,
    ] {
        let params = Parameters {
            gravity_direction: gravity,
            ..Parameters::default()
        };
        let mut film = ZeroFilm(BearingGeometry::paper(0.5));
        let s = simulate(&mut film, &params, &options(4.0, 1e-8)).unwrap();
        let e0 = s.mechanical_energy_j[0];
        let drift = s
            .mechanical_energy_j
            .iter()
            .map(|e| (e - e0).abs())
            .fold(0.0, f64::max);
        assert!(drift < 1e-7 * e0, "{gravity:?}: drift {drift} J of {e0} J");
        let (lo, hi) = s
            .q_dot_rad_s
            .iter()
            .fold((f64::MAX, f64::MIN), |(a, b), &w| (a.min(w), b.max(w)));
        assert!(hi - lo > 1.0, "{gravity:?}: crank speed barely varies");
        assert!(s.film_work_j.iter().all(|&w| w == 0.0));
        assert!((last(&s.q_rad) - 4.0 * TAU).abs() < 1e-12);
    }
}

fn energy_balance_error(k: f64, c: f64, rtol: f64, drive: CrankDrive) -> (f64, f64, f64) {
    let params = Parameters {
        drive,
        ..Parameters::default()
    };
    let mut film = StiffFilm::new(k, c);
    let s = simulate(&mut film, &params, &options(2.0, rtol)).unwrap();
    let max_eps = s.eps.iter().cloned().fold(0.0, f64::max);
    let n = s.len() - 1;
    let change = s.mechanical_energy_j[n] - s.mechanical_energy_j[0];
    let work = s.film_work_j[n] + s.drive_work_j[n];
    (change - work, s.film_work_j[n], max_eps)
}

#[test]
fn energy_lost_equals_film_work() {
    // Work–energy theorem: ΔE_mech = ∫F·v dt (+ ∫τ q̇ dt for the driven crank), with F·v and
    // τ q̇ integrated as quadratures independently of E. The law is stiff (c_eff up to
    // ~1e7 N·s/m near ε ≈ 0.97). The mismatch must shrink with the tolerance (convergence),
    // and be small against the film work at rtol 1e-9.
    for drive in [
        CrankDrive::default(),
        CrankDrive::ConstantSpeed { speed_rad_s: 250.0 },
    ] {
        let (loose, _, _) = energy_balance_error(1e7, 1e5, 1e-7, drive);
        let (tight, film_work, max_eps) = energy_balance_error(1e7, 1e5, 1e-9, drive);
        assert!(
            max_eps > 0.9,
            "{drive:?}: law not stiff enough, eps {max_eps}"
        );
        assert!(
            film_work < -0.05,
            "{drive:?}: film dissipates {film_work} J"
        );
        assert!(
            tight.abs() < 1e-4 * film_work.abs(),
            "{drive:?}: mismatch {tight} J vs film work {film_work} J"
        );
        assert!(
            tight.abs() < 0.1 * loose.abs(),
            "{drive:?}: no convergence: {loose} -> {tight}"
        );
    }
}

/// Classical rigid slider–crank: X = r cos q + sqrt(l² − r² sin² q).
fn rigid_x(params: &Parameters, q: f64) -> f64 {
    let (r, l) = (params.crank_length_m, params.rod_length_m);
    r * q.cos() + (l * l - (r * q.sin()).powi(2)).sqrt()
}

#[test]
fn stiff_joint_approaches_rigid_slider_crank() {
    // Independent closed form (rigid kinematics). The joint deflection scales like 1/k, so
    // ten times the stiffness must cut the deviation by about ten, and it must stay below the
    // deflection bound of the stiffer joint (~3000 N inertial load / 3e9 N/m = 1 µm).
    let params = Parameters::default();
    let mut deviations = Vec::new();
    for k in [3e8, 3e9] {
        let mut film = StiffFilm::new(k, 1e5);
        let s = simulate(&mut film, &params, &options(2.0, 1e-8)).unwrap();
        let dev = (0..s.len())
            .map(|i| (s.slider_x_m[i] - rigid_x(&params, s.q_rad[i])).abs())
            .fold(0.0, f64::max);
        deviations.push(dev);
    }
    assert!(deviations[1] < 2e-6, "deviation {deviations:?}");
    let ratio = deviations[0] / deviations[1];
    assert!((5.0..20.0).contains(&ratio), "deviation {deviations:?}");
}

/// Rigid slider–crank energy at crank angle q and constant speed w (closed-form kinematics:
/// sin A = −r sin q / l, Ȧ = −r cos q w/(l cos A), Ẋ = −r sin q w − l sin A Ȧ).
fn rigid_energy(p: &Parameters, q: f64, w: f64) -> f64 {
    let (r, l, a) = (p.crank_length_m, p.rod_length_m, p.rod_com_distance_m);
    let sa = -r * q.sin() / l;
    let ca = (1.0 - sa * sa).sqrt();
    let ad = -r * q.cos() * w / (l * ca);
    let xd = -r * q.sin() * w - l * sa * ad;
    let cqa = q.cos() * ca + q.sin() * sa;
    let t = 0.5 * p.crank_inertia_kg_m2 * w * w
        + 0.5 * p.rod_mass_kg * (r * r * w * w + a * a * ad * ad + 2.0 * r * a * cqa * w * ad)
        + 0.5 * p.rod_inertia_kg_m2 * ad * ad
        + 0.5 * p.slider_mass_kg * xd * xd;
    let g = p.gravity_m_s2;
    let x = r * q.cos() + l * ca;
    t - g * (p.rod_mass_kg * (r * q.cos() + a * ca) + p.slider_mass_kg * x)
}

#[test]
fn constant_speed_drive_keeps_speed_and_reports_rigid_torque() {
    // q̇ must be exactly the drive speed; samples at q_k must sit at t_k = q_k/w. For a
    // nearly rigid joint the torque must match the rigid mechanism's τ = dE/dq (energy
    // balance at constant w: τ w = dE/dt), E from closed-form kinematics, dE/dq by central
    // differences. Compared after the start-up transient, within 1% of the torque range.
    let w = 250.0;
    let params = Parameters {
        drive: CrankDrive::ConstantSpeed { speed_rad_s: w },
        ..Parameters::default()
    };
    let mut film = StiffFilm::new(3e9, 1e5);
    let s = simulate(&mut film, &params, &options(2.0, 1e-8)).unwrap();
    assert!(s.q_dot_rad_s.iter().all(|&qd| qd == w));
    for i in 0..s.len() {
        assert!((s.t_s[i] - s.q_rad[i] / w).abs() < 1e-12, "sample {i}");
    }
    let range = s
        .crank_torque_n_m
        .iter()
        .map(|t| t.abs())
        .fold(0.0, f64::max);
    assert!(range > 1.0, "torque range {range}");
    let dq = 1e-5;
    for i in (0..s.len()).filter(|&i| s.q_rad[i] >= TAU) {
        let q = s.q_rad[i];
        let rigid =
            (rigid_energy(&params, q + dq, w) - rigid_energy(&params, q - dq, w)) / (2.0 * dq);
        let got = s.crank_torque_n_m[i];
        assert!(
            (got - rigid).abs() < 0.01 * range,
            "q {q}: torque {got} vs rigid {rigid} (range {range})"
        );
    }
}

#[test]
fn state_save_restore_is_bit_identical() {
    // Determinism: a clone and a serde (JSON, float_roundtrip) copy must continue exactly
    // like the original.
    let mut integrator = MechanismIntegrator::new(Parameters::default(), tolerances(1e-7)).unwrap();
    let mut film = StiffFilm::new(1e7, 1e5);
    integrator.advance_to(&mut film, 3e-3).unwrap();
    assert_eq!(integrator.time_s(), 3e-3);
    let cloned = integrator.clone();
    let json = serde_json::to_string(&integrator).unwrap();
    let restored: MechanismIntegrator = serde_json::from_str(&json).unwrap();
    assert_eq!(restored, integrator);
    let mut runs = [integrator, cloned, restored];
    for run in runs.iter_mut() {
        for k in 1..=20 {
            let mut film = StiffFilm::new(1e7, 1e5);
            run.advance_to(&mut film, 3e-3 + k as f64 * 5e-4).unwrap();
        }
    }
    assert_eq!(runs[0], runs[1]);
    assert_eq!(runs[0], runs[2]);
    assert_eq!(runs[0].time_s(), 3e-3 + 20.0 * 5e-4);
}

#[test]
fn communication_points_do_not_change_the_solution_beyond_tolerance() {
    // Stopping at 100 exact communication points vs one run: both solve the same ODE, so
    // they agree to the (global) tolerance level: e within ~1e-3 of the clearance.
    let params = Parameters::default();
    let t_end = 0.02;
    let mut one = MechanismIntegrator::new(params, tolerances(1e-8)).unwrap();
    one.advance_to(&mut StiffFilm::new(1e7, 1e5), t_end)
        .unwrap();
    let mut many = MechanismIntegrator::new(params, tolerances(1e-8)).unwrap();
    let mut film = StiffFilm::new(1e7, 1e5);
    for k in 1..=100 {
        let t = t_end * k as f64 / 100.0;
        many.advance_to(&mut film, t).unwrap();
        assert_eq!(many.time_s(), t);
    }
    let de = (one.state() - many.state()).fixed_rows::<2>(2).amax();
    assert!(de < 2e-8, "e differs by {de} m");
    assert!((one.state()[0] - many.state()[0]).abs() < 1e-6);
}

#[test]
fn linearized_force_matches_the_film_to_first_order() {
    // Taylor: F(x + d) − [F0 − K de − C dv + F_w dw] = O(|d|²); halving d must quarter it.
    let mut film = StiffFilm::new(1e7, 1e5);
    let reference = Kinematics::new([8e-6, -5e-6], [1e-3, 2e-3], -40.0);
    let (out, coefficients) = film.evaluate_linearized(&reference).unwrap();
    let mut linear = LinearizedForce::new(&reference, out.force_n, &coefficients);
    let residual = |scale: f64, film: &mut StiffFilm, linear: &mut LinearizedForce| {
        let k = Kinematics::new(
            [8e-6 + 1e-7 * scale, -5e-6 - 2e-7 * scale],
            [1e-3 - 1e-4 * scale, 2e-3 + 5e-5 * scale],
            -40.0 + 3.0 * scale,
        );
        (film.force(&k).unwrap() - linear.force(&k).unwrap()).norm()
    };
    let r1 = residual(1.0, &mut film, &mut linear);
    let r2 = residual(0.5, &mut film, &mut linear);
    assert!((3.0..5.0).contains(&(r1 / r2)), "residuals {r1} {r2}");
    assert_eq!(linear.force(&reference).unwrap(), out.force_n);
    let mut held = HeldForce {
        force_n: out.force_n,
    };
    assert_eq!(
        held.force(&Kinematics::new([0.0; 2], [0.0; 2], 0.0))
            .unwrap(),
        out.force_n
    );
}

#[test]
fn bad_parameters_are_reported_by_name() {
    let cases = [
        (
            Parameters {
                rod_length_m: 0.04,
                ..Parameters::default()
            },
            "l",
        ),
        (
            Parameters {
                slider_mass_kg: f64::NAN,
                ..Parameters::default()
            },
            "m_s",
        ),
        (
            Parameters {
                rod_inertia_kg_m2: 0.0,
                ..Parameters::default()
            },
            "J_r",
        ),
        (
            Parameters {
                drive: CrankDrive::Free {
                    initial_speed_rad_s: f64::INFINITY,
                },
                ..Parameters::default()
            },
            "crank speed",
        ),
    ];
    for (params, name) in cases {
        let error = simulate(&mut StiffFilm::new(1e7, 1e5), &params, &options(1.0, 1e-6));
        match error {
            Err(SimulationError::InvalidParameter(p)) => assert_eq!(p.name, name),
            other => panic!("expected invalid {name}, got {other:?}"),
        }
    }
    let mut bad = options(1.0, 1e-6);
    bad.tolerances.rtol = -1.0;
    let error = simulate(&mut StiffFilm::new(1e7, 1e5), &Parameters::default(), &bad);
    assert!(matches!(
        error,
        Err(SimulationError::InvalidOption { name: "rtol", .. })
    ));
}

/// A film that refuses (collapse) once ε ≥ 1 but otherwise exerts no force: the journal
/// leaves the bearing within microseconds.
struct CollapsingFilm(BearingGeometry);

impl FilmModel for CollapsingFilm {
    fn geometry(&self) -> &BearingGeometry {
        &self.0
    }
    fn evaluate(&mut self, k: &Kinematics) -> Result<lubejoint::physics::FilmOutput, FilmError> {
        k.validate(&self.0)?;
        ZeroFilm(self.0).evaluate(k)
    }
    fn evaluate_linearized(
        &mut self,
        k: &Kinematics,
    ) -> Result<
        (
            lubejoint::physics::FilmOutput,
            lubejoint::physics::FilmCoefficients,
        ),
        FilmError,
    > {
        k.validate(&self.0)?;
        ZeroFilm(self.0).evaluate_linearized(k)
    }
}

#[test]
fn film_collapse_is_reported_with_time_and_state() {
    let geometry = BearingGeometry::paper(0.5);
    let result = simulate(
        &mut CollapsingFilm(geometry),
        &Parameters::default(),
        &options(1.0, 1e-6),
    );
    match result {
        Err(SimulationError::StepTooSmall {
            t_s,
            state,
            last: Some(EvalError::Film(FilmError::FilmCollapse { eps })),
            ..
        }) => {
            // Starting from v = 0, the rod end accelerates at ~r q̇² ≈ 3.2e3 m/s² relative to
            // the free slider: e = a t²/2 reaches c = 20 µm at t ≈ sqrt(2c/a) ≈ 1.1e-4 s.
            assert!(t_s > 5e-5 && t_s < 3e-4, "t {t_s}");
            assert!(eps >= 1.0);
            let e = (state.e_m[0].powi(2) + state.e_m[1].powi(2)).sqrt();
            assert!(e <= geometry.clearance_m && e > 0.99 * geometry.clearance_m);
        }
        other => panic!("expected a collapse, got {other:?}"),
    }
}

#[test]
fn going_back_in_time_is_an_error() {
    let mut integrator =
        MechanismIntegrator::new(Parameters::default(), Tolerances::default()).unwrap();
    let mut film = StiffFilm::new(1e7, 1e5);
    integrator.advance_to(&mut film, 1e-3).unwrap();
    assert!(matches!(
        integrator.advance_to(&mut film, 5e-4),
        Err(SimulationError::BadEndTime { .. })
    ));
    assert!(matches!(
        integrator.advance_to(&mut film, f64::NAN),
        Err(SimulationError::BadEndTime { .. })
    ));
}

#[test]
fn sampling_at_times_matches_the_end_state() {
    // Dense output at a sample that coincides with the end time must equal the integrator's
    // own end state (the Hermite interpolant is exact at step ends).
    let params = Parameters::default();
    let t_end = 0.01;
    let options = SimulationOptions {
        end: End::Time { t_end_s: t_end },
        sampling: Sampling::Times(vec![0.0, 0.25 * t_end, 0.5 * t_end, t_end]),
        tolerances: tolerances(1e-8),
    };
    let s = simulate(&mut StiffFilm::new(1e7, 1e5), &params, &options).unwrap();
    assert_eq!(s.t_s, vec![0.0, 0.25 * t_end, 0.5 * t_end, t_end]);
    let mut integrator = MechanismIntegrator::new(params, options.tolerances).unwrap();
    integrator
        .advance_to(&mut StiffFilm::new(1e7, 1e5), t_end)
        .unwrap();
    let y = integrator.state();
    // Same step sequence (the observer does not steer steps) and s = 1 in the interpolant.
    assert_eq!(last(&s.e_x_m), y[2]);
    assert_eq!(last(&s.v_y_m_s), y[5]);
    assert_eq!(last(&s.q_rad), y[0]);
}
