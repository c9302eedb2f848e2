//! Physics checks of the Finite (FVM) model against independent references.

use lubejoint::physics::{
    BearingGeometry, Cavitation, FilmModel, Finite, FiniteMesh, FiniteOptions, Kinematics,
};
use nalgebra::Vector2;
use std::f64::consts::PI;

/// Short-bearing positive-part (Gümbel-type) force, computed independently of the model by
/// adaptive double-exponential quadrature of F = −∫∫ max(0, p_short) n R dθ dz with
/// p_short = G(θ)(z² − L²/4)/(2h³), G = 6μω ∂θh + 12μ ∂t h (docs/theory.md section 2).
fn short_bearing_positive_force(g: &BearingGeometry, k: &Kinematics) -> Vector2<f64> {
    let (ex, ey) = (k.eccentricity_m.x, k.eccentricity_m.y);
    let (vx, vy) = (k.velocity_m_s.x, k.velocity_m_s.y);
    let (mu, om, c, l, r) = (
        g.viscosity_pa_s,
        k.omega_rad_s,
        g.clearance_m,
        g.length_m,
        g.radius_m(),
    );
    let big_g = |t: f64| {
        let dth = ex * t.sin() - ey * t.cos();
        let dt = -vx * t.cos() - vy * t.sin();
        6.0 * mu * om * dth + 12.0 * mu * dt
    };
    let h = |t: f64| c - ex * t.cos() - ey * t.sin();
    let p = |t: f64, z: f64| (big_g(t) * (z * z - l * l / 4.0) / (2.0 * h(t).powi(3))).max(0.0);
    // G = a sinθ + b cosθ changes sign at θ0 and θ0 + π: split there so that each piece is smooth.
    let a = 6.0 * mu * om * ex - 12.0 * mu * vy;
    let b = -6.0 * mu * om * ey - 12.0 * mu * vx;
    let theta0 = (-b).atan2(a);
    let mut f = Vector2::zeros();
    for (component, trig) in [(0, f64::cos as fn(f64) -> f64), (1, f64::sin)] {
        let line = |t: f64| {
            quadrature::double_exponential::integrate(|z| p(t, z), -l / 2.0, l / 2.0, 1e-12)
                .integral
                * trig(t)
        };
        let mut total = 0.0;
        for start in [theta0, theta0 + PI] {
            total +=
                quadrature::double_exponential::integrate(line, start, start + PI, 1e-10).integral;
        }
        f[component] = -r * total;
    }
    f
}

fn sci(values: &[f64]) -> String {
    let parts: Vec<String> = values.iter().map(|v| format!("{v:.3e}")).collect();
    parts.join(", ")
}

fn options(n_theta: usize, n_z: usize, cavitation: Cavitation) -> FiniteOptions {
    FiniteOptions {
        n_theta,
        n_z,
        cavitation,
        mesh: FiniteMesh::Uniform,
        ..FiniteOptions::default()
    }
}

fn relative_error(a: Vector2<f64>, b: Vector2<f64>) -> f64 {
    (a - b).norm() / b.norm()
}

/// A state with rotation and squeeze in a general direction (not along an axis).
fn general_state(g: &BearingGeometry, eps: f64) -> Kinematics {
    let c = g.clearance_m;
    let angle: f64 = 0.7;
    Kinematics::new(
        [eps * c * angle.cos(), eps * c * angle.sin()],
        [0.3 * c * 100.0, -0.2 * c * 100.0],
        250.0,
    )
}

fn force(g: BearingGeometry, o: FiniteOptions, k: &Kinematics) -> Vector2<f64> {
    Finite::new(g, o).unwrap().evaluate(k).unwrap().force_n
}

/// Clip tends to the short-bearing positive-part force as L/D → 0: the θ pressure flow is
/// O((L/D)²) relative to the axial one. Reference: the independent quadrature above. The mesh
/// (120 × 80) keeps the discretisation error (~1e-4) well below the modelling error at
/// L/D = 0.02.
#[test]
fn clip_tends_to_short_bearing_as_length_shrinks() {
    let mut errors = Vec::new();
    for ld in [0.5, 0.1, 0.02] {
        let g = BearingGeometry::paper(ld);
        let k = general_state(&g, 0.6);
        let f = force(g, options(120, 80, Cavitation::Clip), &k);
        errors.push(relative_error(f, short_bearing_positive_force(&g, &k)));
    }
    println!(
        "relative error vs short bearing at L/D = 0.5, 0.1, 0.02: {}",
        sci(&errors)
    );
    assert!(errors[1] < 0.2 * errors[0], "{errors:?}");
    assert!(errors[2] < 0.2 * errors[1], "{errors:?}");
    assert!(errors[2] < 2e-3, "{errors:?}");
}

/// Without the circumferential flow term every θ column is an independent 1-D problem whose
/// complementarity solution is the positive part of the short-bearing parabola, so the FVM must
/// converge to the same quadrature reference as the mesh refines (at any L/D).
#[test]
fn without_circumferential_flow_reynolds_converges_to_short_bearing() {
    let g = BearingGeometry::paper(0.5);
    let k = general_state(&g, 0.6);
    let reference = short_bearing_positive_force(&g, &k);
    let errors: Vec<f64> = [30, 60, 120]
        .iter()
        .map(|&n| {
            let o = FiniteOptions {
                circumferential_flow: false,
                ..options(n, n, Cavitation::Reynolds)
            };
            relative_error(force(g, o, &k), reference)
        })
        .collect();
    println!(
        "short-equation FVM error at 30, 60, 120 cells: {}",
        sci(&errors)
    );
    assert!(
        errors[1] < 0.3 * errors[0] && errors[2] < 0.3 * errors[1],
        "{errors:?}"
    );
    assert!(errors[2] < 1e-3, "{errors:?}");
}

/// Differences between successive meshes (30 → 60 → 120 → 240 cells per direction): they must
/// shrink, and the observed order log2(d1/d2) must be about 1 or better (the Swift–Stieber
/// free boundary is captured to a cell, so second order is not guaranteed). The reference is the
/// sequence itself (a self-convergence test); ε = 0.99 is only reported.
#[test]
fn mesh_convergence() {
    let g = BearingGeometry::paper(0.5);
    for (eps, grading, assert) in [
        (0.5, 0.0, true),
        (0.9, 0.0, true),
        (0.9, 0.9, true),
        (0.99, 0.0, false),
        (0.99, 0.9, false),
    ] {
        let k = Kinematics::new([0.0, eps * g.clearance_m], [0.0, 0.0], 250.0);
        let f: Vec<Vector2<f64>> = [30, 60, 120, 240]
            .iter()
            .map(|&n| {
                let o = FiniteOptions {
                    theta_grading: grading,
                    ..options(n, n, Cavitation::Reynolds)
                };
                force(g, o, &k)
            })
            .collect();
        let d: Vec<f64> = (0..3)
            .map(|i| (f[i] - f[i + 1]).norm() / f[3].norm())
            .collect();
        let order = [(d[0] / d[1]).log2(), (d[1] / d[2]).log2()];
        println!(
            "eps {eps} grading {grading}: |F| = {:.5?} N, relative differences {}, \
             observed orders {order:.2?}",
            f.iter().map(|v| v.norm()).collect::<Vec<_>>(),
            sci(&d)
        );
        if assert {
            assert!(d[1] < d[0] && d[2] < d[1], "{d:?}");
            assert!(order.iter().all(|&o| o > 0.9), "{order:?}");
            assert!(d[2] < 2e-3, "{d:?}");
        }
    }
}

/// The Reynolds solution satisfies the discrete complementarity conditions (p ≥ 0,
/// A p − b ≥ −tol, p·(A p − b) ≈ 0) to the solver tolerance, for steady and squeezing states.
#[test]
fn complementarity_holds_at_the_solution() {
    let g = BearingGeometry::paper(0.4);
    for eps in [0.1, 0.6, 0.95] {
        let mut model = Finite::new(g, FiniteOptions::default()).unwrap();
        model.evaluate(&general_state(&g, eps)).unwrap();
        let field = model.pressure_field().unwrap();
        assert!(field.pressure_pa.iter().all(|&p| p >= 0.0));
        let violation = model.complementarity_violation().unwrap();
        assert!(violation < 1e-9, "eps {eps}: violation {violation:e}");
    }
}

/// Reynolds vs Clip. A is an M-matrix (A⁻¹ ≥ 0) and the complementarity solution p_R has
/// A p_R − b = r ≥ 0, so p_R − p_lin = A⁻¹ r ≥ 0; with p_R ≥ 0 this gives p_R ≥ max(0, p_lin)
/// = p_clip in every cell. Hence the Reynolds positive zone contains the Clip zone, and p_max
/// and the integrated pressure are at least as large.
#[test]
fn reynolds_pressure_dominates_clip() {
    let g = BearingGeometry::paper(0.5);
    for k in [
        Kinematics::new([0.0, 0.7 * g.clearance_m], [0.0, 0.0], 250.0),
        general_state(&g, 0.6),
    ] {
        let run = |cavitation| {
            let mut m = Finite::new(g, options(60, 30, cavitation)).unwrap();
            let out = m.evaluate(&k).unwrap();
            (out, m.pressure_field().unwrap())
        };
        let (out_r, field_r) = run(Cavitation::Reynolds);
        let (out_c, field_c) = run(Cavitation::Clip);
        let scale = out_r.p_max_pa;
        for (pr, pc) in field_r.pressure_pa.iter().zip(&field_c.pressure_pa) {
            assert!(pr >= &(pc - 1e-9 * scale), "{pr} < {pc}");
        }
        let sum = |f: &[f64]| f.iter().sum::<f64>();
        assert!(sum(&field_r.pressure_pa) > sum(&field_c.pressure_pa));
        assert!(out_r.p_max_pa >= out_c.p_max_pa);
        // The Reynolds zone strictly extends past the Clip zone at its end (the film runs on
        // until p = ∂p/∂θ = 0 instead of stopping where the linear solution turns negative).
        let span = |o: &lubejoint::physics::FilmOutput| {
            (o.theta_2_rad - o.theta_1_rad).rem_euclid(2.0 * PI)
        };
        assert!(
            span(&out_r) > span(&out_c),
            "{} <= {}",
            span(&out_r),
            span(&out_c)
        );
    }
}

/// Energy balance: the power the journal puts into the film, −T ω − F·v, equals the viscous
/// dissipation reported as power loss, for the complementarity solution (where p·r = 0). This
/// ties the torque, the force and the power loss together through a conservation law.
#[test]
fn power_loss_balances_journal_work() {
    let g = BearingGeometry::paper(0.5);
    for eps in [0.0, 0.3, 0.8] {
        let k = general_state(&g, eps);
        let out = Finite::new(g, FiniteOptions::default())
            .unwrap()
            .evaluate(&k)
            .unwrap();
        let input = -out.friction_torque_n_m * k.omega_rad_s - out.force_n.dot(&k.velocity_m_s);
        assert!(out.power_loss_w > 0.0);
        assert!(
            (input - out.power_loss_w).abs() < 1e-8 * out.power_loss_w,
            "eps {eps}: {input} vs {}",
            out.power_loss_w
        );
        // Petroff: at e = 0 the torque is the concentric −2π μ ω R³ L / c.
        if eps == 0.0 {
            let r = g.radius_m();
            let petroff = -2.0 * PI * g.viscosity_pa_s * k.omega_rad_s * r.powi(3) * g.length_m
                / g.clearance_m;
            assert!((out.friction_torque_n_m - petroff).abs() < 1e-12 * petroff.abs());
        }
    }
}
