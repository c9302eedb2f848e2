//! The adaptive mesh of the Finite model: its accuracy promise against a much finer mesh, its
//! self-convergence, the long- and short-bearing limits (closed forms), and smoothness in ε.

use lubejoint::physics::{
    BearingGeometry, Cavitation, FilmModel, Finite, FiniteMesh, FiniteOptions, Gumbel, Kinematics,
};
use nalgebra::Vector2;
use std::f64::consts::PI;

fn adaptive(cavitation: Cavitation, accuracy: f64) -> FiniteOptions {
    FiniteOptions {
        cavitation,
        accuracy,
        mesh: FiniteMesh::Adaptive,
        ..FiniteOptions::default()
    }
}

fn force(g: BearingGeometry, o: FiniteOptions, k: &Kinematics) -> Vector2<f64> {
    Finite::new(g, o).unwrap().evaluate(k).unwrap().force_n
}

/// Rotation, pure squeeze (approach along the line of centres), a mix, and a mix dominated by
/// the tangential velocity (whirl), at ε with the line of centres at 0.7 rad.
fn motions(g: &BearingGeometry, eps: f64) -> [(&'static str, Kinematics); 4] {
    let c = g.clearance_m;
    let (s, co) = 0.7_f64.sin_cos();
    let e = [eps * c * co, eps * c * s];
    let omega = 250.0;
    let v = 0.05 * c * omega;
    let along = |r: f64, t: f64| [v * (r * co - t * s), v * (r * s + t * co)];
    [
        ("rotation", Kinematics::new(e, [0.0, 0.0], omega)),
        ("squeeze", Kinematics::new(e, along(1.0, 0.0), 0.0)),
        ("mixed", Kinematics::new(e, along(1.0, 0.3), omega)),
        ("whirl", Kinematics::new(e, along(-0.2, 2.0), omega)),
    ]
}

/// The promise of `mesh = adaptive`: |F − F_converged| ≤ accuracy · |F_converged| over ε up to
/// 0.99, L/D 0.1 … 2, in rotation, squeeze and mixed motion. The converged force is that of a
/// different, much finer mesh: 320 × 96 cells (6× the adaptive θ count, 4× its z count),
/// uniform in z with the plain wall conductance, θ graded toward h_min at 0.95 ε. Its own
/// error is about 0.05 % (the 160 × 48 mesh differs from it by at most 0.16 %, and the scheme
/// is second order), well below the 1 % checked.
#[test]
fn adaptive_mesh_meets_its_accuracy() {
    let reference = |cavitation| FiniteOptions {
        cavitation,
        mesh: FiniteMesh::Uniform,
        n_theta: 320,
        n_z: 96,
        theta_grading: 0.95,
        ..FiniteOptions::default()
    };
    let accuracy = 0.01;
    let mut worst: f64 = 0.0;
    for l_over_d in [0.1, 0.25, 0.5, 1.0, 2.0] {
        let g = BearingGeometry::paper(l_over_d);
        for eps in [0.1, 0.5, 0.8, 0.9, 0.95, 0.98, 0.99] {
            let mut row = format!("L/D {l_over_d:4} eps {eps:4}:");
            for (name, k) in motions(&g, eps) {
                // Clip on part of the grid keeps the run short; Reynolds (the default) on all.
                let clip_too = eps >= 0.9 && name != "whirl";
                let cavitations: &[Cavitation] = if clip_too {
                    &[Cavitation::Reynolds, Cavitation::Clip]
                } else {
                    &[Cavitation::Reynolds]
                };
                for &cavitation in cavitations {
                    let f_ref = force(g, reference(cavitation), &k);
                    let f = force(g, adaptive(cavitation, accuracy), &k);
                    let error = (f - f_ref).norm() / f_ref.norm();
                    worst = worst.max(error);
                    row += &format!(" {name}/{cavitation:?} {:.3}%", 100.0 * error);
                    assert!(
                        error <= accuracy,
                        "L/D {l_over_d} eps {eps} {name} {cavitation:?}: error {error:.4} > {accuracy}"
                    );
                }
            }
            println!("{row}");
        }
    }
    println!("worst relative error {:.3}% (target 1%)", 100.0 * worst);
}

/// Self-convergence of the adaptive mesh: accuracy 0.04 → 0.01 → 0.0025 roughly doubles the
/// cells each way; the differences between successive forces must shrink with an observed
/// order (from the actual cell counts) near 2, the scheme's order, also at ε = 0.99.
#[test]
fn adaptive_mesh_self_convergence() {
    let g = BearingGeometry::paper(0.5);
    for eps in [0.9, 0.99] {
        for (name, k) in motions(&g, eps).into_iter().take(2) {
            let mut cells = Vec::new();
            let mut forces = Vec::new();
            for accuracy in [0.04, 0.01, 0.0025] {
                let mut model = Finite::new(g, adaptive(Cavitation::Reynolds, accuracy)).unwrap();
                forces.push(model.evaluate(&k).unwrap().force_n);
                let field = model.pressure_field().unwrap();
                cells.push((field.theta_rad.len() * field.z_m.len()) as f64);
            }
            let d1 = (forces[0] - forces[1]).norm();
            let d2 = (forces[1] - forces[2]).norm();
            // Cells grow like h⁻², so the mesh size ratio is the square root of the count ratio.
            let refinement = (cells[2] / cells[1]).sqrt();
            let order = (d1 / d2).ln() / refinement.ln();
            println!(
                "eps {eps} {name}: cells {cells:?}, differences {:.2e} {:.2e} (relative), \
                 observed order {order:.2}",
                d1 / forces[2].norm(),
                d2 / forces[2].norm()
            );
            assert!(d2 < d1, "{name} eps {eps}: {d1:e} then {d2:e}");
            assert!(order > 1.6, "{name} eps {eps}: order {order}");
        }
    }
}

/// Long-bearing limit. Clip (the linear solution with its negative part removed) of an
/// infinitely long bearing in steady rotation is the half-Sommerfeld solution; per unit length,
/// with k = 6 μ ω R³ / c² (e.g. Hamrock, Fundamentals of Fluid Film Lubrication, ch. 10):
///   along the line of centres  F_r = −k · 2ε² / ((2 + ε²)(1 − ε²)),
///   perpendicular to it         F_t =  k · π ε / ((2 + ε²) √(1 − ε²)).
/// The end leakage of a finite bearing costs a fraction of order D/L, so the error must fall
/// roughly like 1/L and be small at L/D = 8.
#[test]
fn clip_tends_to_the_long_bearing_closed_form() {
    let eps: f64 = 0.6;
    let mut errors = Vec::new();
    for l_over_d in [2.0, 4.0, 8.0] {
        let g = BearingGeometry::paper(l_over_d);
        let (r, c, mu, omega) = (g.radius_m(), g.clearance_m, g.viscosity_pa_s, 250.0);
        let k = Kinematics::new([eps * c, 0.0], [0.0, 0.0], omega);
        let f = force(g, adaptive(Cavitation::Clip, 1e-3), &k) / g.length_m;
        let scale = 6.0 * mu * omega * r.powi(3) / (c * c);
        let e2 = eps * eps;
        let long = Vector2::new(
            -scale * 2.0 * e2 / ((2.0 + e2) * (1.0 - e2)),
            scale * PI * eps / ((2.0 + e2) * (1.0 - e2).sqrt()),
        );
        let error = (f - long).norm() / long.norm();
        println!("L/D {l_over_d}: F/L {f:?} vs long bearing {long:?}: {error:.4}");
        errors.push(error);
    }
    assert!(
        errors[1] < 0.65 * errors[0] && errors[2] < 0.65 * errors[1],
        "{errors:?}"
    );
    assert!(errors[2] < 0.1, "{errors:?}");
}

/// Short-bearing limit: as L/D → 0 the θ pressure flow is O((L/D)²) against the axial one, so
/// Clip in steady rotation tends to the Gümbel closed form (src/physics/short_bearing, which
/// tests/short_bearing.rs checks against its own references), the error falling like (L/D)².
#[test]
fn clip_tends_to_gumbel_as_length_shrinks() {
    for eps in [0.5, 0.8] {
        let mut errors = Vec::new();
        for l_over_d in [0.1, 0.05, 0.025] {
            let g = BearingGeometry::paper(l_over_d);
            let k = Kinematics::new([0.0, eps * g.clearance_m], [0.0, 0.0], 250.0);
            let f = force(g, adaptive(Cavitation::Clip, 1e-3), &k);
            let short = Gumbel::new(g).unwrap().evaluate(&k).unwrap().force_n;
            errors.push((f - short).norm() / short.norm());
        }
        println!("eps {eps}: relative difference to Gümbel at L/D 0.1, 0.05, 0.025: {errors:?}");
        assert!(
            errors[1] < 0.4 * errors[0] && errors[2] < 0.4 * errors[1],
            "{errors:?}"
        );
        assert!(errors[2] < 5e-3, "{errors:?}");
    }
}

/// The adaptive mesh keeps its cell counts and moves its grading smoothly with ε, so F is a
/// smooth function of e: along ε = 1 − 0.5·0.02^s (s uniform, 0.5 … 0.99) the second
/// differences of ln|F| and of the attitude of F stay at the size a smooth curve gives (a
/// remeshing jump of 1 % would be 1e-2).
#[test]
fn adaptive_force_is_smooth_in_eps() {
    let g = BearingGeometry::paper(0.5);
    for cavitation in [Cavitation::Reynolds, Cavitation::Clip] {
        let mut model = Finite::new(g, adaptive(cavitation, 0.01)).unwrap();
        let n = 300;
        let samples: Vec<(f64, f64)> = (0..=n)
            .map(|i| {
                let eps = 1.0 - 0.5 * 0.02_f64.powf(i as f64 / n as f64);
                let k = Kinematics::new(
                    [0.0, eps * g.clearance_m],
                    [0.0, 0.01 * g.clearance_m * 250.0],
                    250.0,
                );
                let f = model.evaluate(&k).unwrap().force_n;
                (f.norm().ln(), f.y.atan2(f.x))
            })
            .collect();
        let second = |pick: fn(&(f64, f64)) -> f64| {
            samples
                .windows(3)
                .map(|w| (pick(&w[0]) - 2.0 * pick(&w[1]) + pick(&w[2])).abs())
                .fold(0.0, f64::max)
        };
        let (d2_log, d2_angle) = (second(|s| s.0), second(|s| s.1));
        println!(
            "{cavitation:?}: max second difference ln|F| {d2_log:.2e}, attitude {d2_angle:.2e}"
        );
        assert!(d2_log < 1e-3 && d2_angle < 1e-3, "{d2_log:e} {d2_angle:e}");
    }
}

/// The paper's mesh is fixed in the bearing: its cell centres are at (k + ½)·2π/n from +X
/// whatever the journal does, turning (e, v) by one cell (2π/n) maps the mesh onto itself and
/// turns F exactly with it, while turning by half a cell changes |F| (by the discretisation
/// error), unlike the turning meshes.
#[test]
fn paper_mesh_is_fixed_in_the_bearing() {
    let g = BearingGeometry::paper(0.5);
    let n = 30;
    let options = FiniteOptions {
        mesh: FiniteMesh::Paper,
        n_theta: n,
        n_z: 30,
        ..FiniteOptions::default()
    };
    let c = g.clearance_m;
    let at = |angle: f64| {
        let (s, co) = angle.sin_cos();
        Kinematics::new(
            [0.8 * c * co, 0.8 * c * s],
            [0.003 * co - 0.001 * s, 0.003 * s + 0.001 * co],
            250.0,
        )
    };
    let mut model = Finite::new(g, options).unwrap();
    let f0 = model.evaluate(&at(0.3)).unwrap().force_n;
    let field = model.pressure_field().unwrap();
    for (k, theta) in field.theta_rad.iter().enumerate() {
        let expected = (k as f64 + 0.5) * 2.0 * PI / n as f64;
        assert!(
            (theta - expected).abs() < 1e-12,
            "cell {k}: {theta} vs {expected}"
        );
    }
    let cell = 2.0 * PI / n as f64;
    let f1 = Finite::new(g, options)
        .unwrap()
        .evaluate(&at(0.3 + cell))
        .unwrap()
        .force_n;
    let turned = nalgebra::Rotation2::new(cell) * f0;
    assert!(
        (f1 - turned).norm() < 1e-9 * f0.norm(),
        "{f1:?} vs {turned:?}"
    );
    let half = Finite::new(g, options)
        .unwrap()
        .evaluate(&at(0.3 + 0.5 * cell))
        .unwrap()
        .force_n;
    let change = (half.norm() - f0.norm()).abs() / f0.norm();
    println!("paper mesh: |F| changes by {change:.2e} when e turns by half a cell");
    assert!(change > 1e-6, "{change:e}");
}
