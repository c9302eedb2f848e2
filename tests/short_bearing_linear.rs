//! K, C and ∂F/∂ω of the short-bearing models against central finite differences of the force
//! (computed here, not in the model), behaviour at e = 0, input validation, and a property test.

use lubejoint::physics::{
    BearingGeometry, Dynamic, Film, FilmError, FilmModel, FilmSpec, Kinematics, Quadrature,
};
use nalgebra::{Matrix2, Vector2};
use proptest::prelude::*;

fn geometry() -> BearingGeometry {
    BearingGeometry::paper(0.3)
}

fn specs() -> Vec<FilmSpec> {
    vec![
        FilmSpec::Sommerfeld,
        FilmSpec::Gumbel,
        FilmSpec::Dynamic {
            quadrature: Quadrature::Exact,
        },
        FilmSpec::Dynamic {
            quadrature: Quadrature::Rectangle { points: 100 },
        },
    ]
}

fn force(model: &mut Film, e: Vector2<f64>, v: Vector2<f64>, w: f64) -> Vector2<f64> {
    let k = Kinematics {
        eccentricity_m: e,
        velocity_m_s: v,
        omega_rad_s: w,
    };
    model.evaluate(&k).unwrap().force_n
}

/// Central differences with steps 1e-6 of the scale of each input (truncation ~1e-12 relative,
/// rounding ~1e-10 relative).
fn finite_differences(
    model: &mut Film,
    k: &Kinematics,
) -> (Matrix2<f64>, Matrix2<f64>, Vector2<f64>) {
    let c = geometry().clearance_m;
    let (e, v, w) = (k.eccentricity_m, k.velocity_m_s, k.omega_rad_s);
    let he = 1e-6 * c;
    let hv = 1e-6 * (v.norm() + c * w.abs() + c);
    let hw = 1e-6 * (w.abs() + 1.0);
    let mut kk = Matrix2::zeros();
    let mut cc = Matrix2::zeros();
    for j in 0..2 {
        let mut d = Vector2::zeros();
        d[j] = he;
        let col = (force(model, e + d, v, w) - force(model, e - d, v, w)) / (2.0 * he);
        kk.set_column(j, &(-col));
        d[j] = hv;
        let col = (force(model, e, v + d, w) - force(model, e, v - d, w)) / (2.0 * hv);
        cc.set_column(j, &(-col));
    }
    let dw = (force(model, e, v, w + hw) - force(model, e, v, w - hw)) / (2.0 * hw);
    (kk, cc, dw)
}

fn state(eps: f64, phi: f64, v: [f64; 2], w: f64) -> Kinematics {
    let c = geometry().clearance_m;
    Kinematics::new([c * eps * phi.cos(), c * eps * phi.sin()], v, w)
}

#[test]
fn coefficients_match_central_differences() {
    let states = [
        state(0.3, 0.5, [1e-3, -2e-3], 250.0),
        state(0.7, 2.0, [-2e-3, 1e-3], 250.0),
        state(0.7, -2.5, [3e-4, 4e-3], -100.0),
        state(0.9, 4.0, [1e-4, 1e-4], 250.0),
        state(0.95, 1.0, [-1e-3, 0.0], 0.0),
    ];
    for spec in specs() {
        let mut model = Film::new(geometry(), &spec).unwrap();
        for k in &states {
            let (_, coeff) = model.evaluate_linearized(k).unwrap();
            let (kk, cc, dw) = finite_differences(&mut model, k);
            let tol = 1e-6;
            let rk = (coeff.stiffness_n_m - kk).norm() / kk.norm();
            let rc = (coeff.damping_n_s_m - cc).norm() / cc.norm();
            let rw = (coeff.force_per_omega_n_s - dw).norm() / dw.norm().max(1e-300);
            assert!(
                rk < tol && rc < tol && rw < tol,
                "{spec:?} {k:?}: K {rk:e} C {rc:e} w {rw:e}"
            );
        }
    }
}

#[test]
fn finite_at_centre() {
    // e = 0 with and without motion; Sommerfeld and Dynamic are smooth there, so their K and C
    // must also match central differences about e = 0. Gümbel's zone turns with e, so only its
    // +X one-sided limit exists: compare with K at e = (1e-6 c, 0).
    let c = geometry().clearance_m;
    for spec in specs() {
        let mut model = Film::new(geometry(), &spec).unwrap();
        for (v, w) in [
            ([0.0, 0.0], 0.0),
            ([0.0, 0.0], 250.0),
            ([1e-3, -5e-4], 250.0),
            ([0.0, 2e-3], -40.0),
        ] {
            let k = Kinematics::new([0.0, 0.0], v, w);
            let (out, coeff) = model.evaluate_linearized(&k).unwrap();
            let values = [
                out.force_n.x,
                out.force_n.y,
                out.p_max_pa,
                out.p_max_angle_rad,
                out.theta_1_rad,
                out.theta_2_rad,
                out.friction_torque_n_m,
                out.power_loss_w,
                out.h_min_m,
            ];
            assert!(values.iter().all(|x| x.is_finite()), "{spec:?}: {out:?}");
            let all = coeff.stiffness_n_m.iter().chain(coeff.damping_n_s_m.iter());
            assert!(all
                .chain(coeff.force_per_omega_n_s.iter())
                .all(|x| x.is_finite()));
            assert_eq!(out.eps, 0.0);
            assert_eq!(out.h_min_m, c);
            if v == [0.0, 0.0] {
                continue; // F ≡ 0 near this point only to first order in e for some models
            }
            let near = Kinematics::new([1e-6 * c, 0.0], v, w);
            let (_, coeff_near) = model.evaluate_linearized(&near).unwrap();
            // K ~ C (|ω| + |v|/c) by dimensions: the natural scale of a stiffness error here.
            let speed = w.abs() + Vector2::new(v[0], v[1]).norm() / c;
            let k_scale = coeff.damping_n_s_m.norm() * speed;
            let rk = (coeff.stiffness_n_m - coeff_near.stiffness_n_m).norm() / k_scale;
            let rc = (coeff.damping_n_s_m - coeff_near.damping_n_s_m).norm()
                / coeff.damping_n_s_m.norm();
            assert!(rk < 1e-4 && rc < 1e-4, "{spec:?}: K {rk:e} C {rc:e}");
            if !matches!(spec, FilmSpec::Gumbel) {
                let (kk, cc, _) = finite_differences(&mut model, &k);
                let err = (coeff.stiffness_n_m - kk).norm() / k_scale;
                assert!(err < 1e-6, "{spec:?}: K vs differences {err:e}");
                assert!(
                    (coeff.damping_n_s_m - cc).norm() < 1e-6 * cc.norm(),
                    "{spec:?}"
                );
            }
        }
    }
}

#[test]
fn rejects_bad_input() {
    let c = geometry().clearance_m;
    for spec in specs() {
        let mut model = Film::new(geometry(), &spec).unwrap();
        for eps in [1.0, 1.5] {
            let k = Kinematics::new([0.0, -eps * c], [0.0, 0.0], 100.0);
            assert!(matches!(
                model.evaluate(&k),
                Err(FilmError::FilmCollapse { .. })
            ));
            assert!(matches!(
                model.evaluate_linearized(&k),
                Err(FilmError::FilmCollapse { .. })
            ));
        }
        for bad in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
            for k in [
                Kinematics::new([bad, 0.0], [0.0, 0.0], 1.0),
                Kinematics::new([0.0, 0.0], [0.0, bad], 1.0),
                Kinematics::new([0.0, 0.0], [0.0, 0.0], bad),
            ] {
                assert!(matches!(
                    model.evaluate(&k),
                    Err(FilmError::NonFiniteInput { .. })
                ));
            }
        }
        for (name, g) in [
            (
                "c",
                BearingGeometry {
                    clearance_m: 0.0,
                    ..geometry()
                },
            ),
            (
                "c",
                BearingGeometry {
                    clearance_m: -1e-6,
                    ..geometry()
                },
            ),
            (
                "mu",
                BearingGeometry {
                    viscosity_pa_s: 0.0,
                    ..geometry()
                },
            ),
            (
                "mu",
                BearingGeometry {
                    viscosity_pa_s: -1.0,
                    ..geometry()
                },
            ),
            (
                "L",
                BearingGeometry {
                    length_m: 0.0,
                    ..geometry()
                },
            ),
            (
                "L",
                BearingGeometry {
                    length_m: f64::NAN,
                    ..geometry()
                },
            ),
        ] {
            match Film::new(g, &spec) {
                Err(FilmError::InvalidParameter { name: n, .. }) => assert_eq!(n, name),
                other => panic!("{spec:?} {name}: {other:?}"),
            }
        }
    }
    assert!(matches!(
        Dynamic::new(geometry(), Quadrature::Rectangle { points: 0 }),
        Err(FilmError::InvalidParameter { name: "points", .. })
    ));
    assert!(Dynamic::new(geometry(), Quadrature::Rectangle { points: 1 }).is_ok());
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(400))]
    // Any valid state: every output finite, power loss ≥ 0, K and C finite.
    #[test]
    fn outputs_finite_for_valid_inputs(
        eps in 0.0..0.9999f64, phi in -4.0..4.0f64,
        vx in -0.05..0.05f64, vy in -0.05..0.05f64, w in -2000.0..2000.0f64, which in 0usize..4,
    ) {
        let c = geometry().clearance_m;
        let k = Kinematics::new([c * eps * phi.cos(), c * eps * phi.sin()], [vx, vy], w);
        let mut model = Film::new(geometry(), &specs()[which]).unwrap();
        let (out, coeff) = model.evaluate_linearized(&k).unwrap();
        let values = [
            out.force_n.x, out.force_n.y, out.p_max_pa, out.p_max_angle_rad, out.theta_1_rad,
            out.theta_2_rad, out.friction_torque_n_m, out.power_loss_w,
        ];
        prop_assert!(values.iter().all(|x| x.is_finite()));
        prop_assert!(out.power_loss_w >= 0.0 && out.p_max_pa >= 0.0);
        prop_assert!(coeff.stiffness_n_m.iter().chain(coeff.damping_n_s_m.iter()).all(|x| x.is_finite()));
    }
}
