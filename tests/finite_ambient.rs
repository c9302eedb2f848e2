//! The Finite model with the bearing ends held at an ambient pressure p_a > 0 (gauge, above the
//! cavitation pressure; 1e5 Pa: ends open to the atmosphere), for every cavitation option: the
//! exact shift of a full film, the cavitated film's convergence and complementarity, K and C as
//! the derivatives of the evaluated force, and the mass and energy balances.

mod finite_support;

use lubejoint::physics::{
    BearingGeometry, Cavitation, FilmModel, FilmOutput, Finite, FiniteMesh, FiniteOptions,
    Kinematics, Supply,
};
use nalgebra::{Matrix2, Vector2};

const ATMOSPHERE: f64 = 1e5;

fn options(cavitation: Cavitation, ambient_pressure_pa: f64) -> FiniteOptions {
    FiniteOptions {
        cavitation,
        ambient_pressure_pa,
        ..FiniteOptions::default()
    }
}

fn uniform(n: usize, cavitation: Cavitation, ambient_pressure_pa: f64) -> FiniteOptions {
    FiniteOptions {
        n_theta: n,
        n_z: n,
        mesh: FiniteMesh::Uniform,
        ..options(cavitation, ambient_pressure_pa)
    }
}

fn at(g: &BearingGeometry, eps: f64, angle: f64, v: [f64; 2], omega: f64) -> Kinematics {
    let c = g.clearance_m;
    Kinematics::new([eps * c * angle.cos(), eps * c * angle.sin()], v, omega)
}

/// Output and the folded field (θ × z, as `pressure_field` lays it out).
fn solve(g: BearingGeometry, o: FiniteOptions, k: &Kinematics) -> (FilmOutput, Vec<f64>) {
    let mut model = Finite::new(g, o).unwrap();
    let out = model.evaluate(k).unwrap();
    (out, model.pressure_field().unwrap().pressure_pa)
}

/// Full film: the discrete operator maps a constant to zero but for the wall links of the end
/// rows, i.e. the constant c solves the homogeneous problem with the ends (and any supply) at
/// c. So when no cell cavitates, raising the ends by Δ (and a supply with them) raises the
/// field by exactly Δ in every cell, and the force does not change (the force weights of a
/// constant sum to zero around the periodic mesh). Expected numbers: this argument, not the
/// model. Without a supply a film is full once p_a exceeds its own negative excursion: a
/// small ε, compared at p_a = 1e5 and 2e5; with a supply at 5 MPa the film is full at p_a = 0
/// already, compared with ends and supply both raised by 1e5. Clip and Reynolds are then the
/// same linear solution.
#[test]
fn full_film_shifts_by_the_ambient_pressure() {
    let g = BearingGeometry::paper(0.5);
    let k = at(&g, 0.02, 0.8, [0.0, 0.0], 250.0);
    let groove = |p: f64| Supply::AxialGrooves {
        pressure_pa: p,
        count: 2,
        angle_rad: 0.5,
        width_rad: 0.3,
    };
    let cases = [
        (Supply::None, Supply::None, ATMOSPHERE, 2.0 * ATMOSPHERE),
        (
            Supply::MaxFilmLine { pressure_pa: 5e6 },
            Supply::MaxFilmLine {
                pressure_pa: 5e6 + ATMOSPHERE,
            },
            0.0,
            ATMOSPHERE,
        ),
        (groove(5e6), groove(5e6 + ATMOSPHERE), 0.0, ATMOSPHERE),
    ];
    for (low_supply, high_supply, low, high) in cases {
        let k = if low_supply == Supply::None {
            k
        } else {
            // A long bearing turning slowly: the supply pressure dominates (as in
            // finite_supply.rs `clip_without_cavitation_conserves`).
            at(&g, 0.1, 0.8, [0.0, 0.0], 20.0)
        };
        let g = if low_supply == Supply::None {
            g
        } else {
            BearingGeometry::paper(2.0)
        };
        for cavitation in [Cavitation::Reynolds, Cavitation::Clip] {
            for mesh in [FiniteMesh::Uniform, FiniteMesh::Adaptive, FiniteMesh::Paper] {
                let run = |supply: Supply, ambient: f64| {
                    let o = FiniteOptions {
                        mesh,
                        supply,
                        ..options(cavitation, ambient)
                    };
                    solve(g, o, &k)
                };
                let (a, pa) = run(low_supply, low);
                let (b, pb) = run(high_supply, high);
                let p_min = pa.iter().cloned().fold(f64::INFINITY, f64::min);
                assert!(p_min > 0.0, "{low_supply:?}: the film cavitates ({p_min})");
                let shift = high - low;
                let worst = pa
                    .iter()
                    .zip(&pb)
                    .map(|(x, y)| (y - x - shift).abs())
                    .fold(0.0, f64::max);
                let df = (b.force_n - a.force_n).norm() / a.force_n.norm();
                println!(
                    "{low_supply:?} {cavitation:?} {mesh:?}: |F| {:.6e} N, p_min {p_min:.3e} Pa, \
                     max |p(high) - p(low) - shift| {worst:.2e} Pa, |dF|/|F| {df:.2e}",
                    a.force_n.norm()
                );
                let p_scale = b.p_max_pa;
                assert!(worst < 1e-10 * p_scale, "{worst} Pa");
                assert!(df < 1e-9, "{df}");
                assert!((b.p_max_pa - a.p_max_pa - shift).abs() < 1e-10 * p_scale);
                assert_eq!(b.cavitated_area_fraction, 0.0);
                // The same full film carries the same flows (they depend on differences; the
                // scale is the Couette flow ωRcL).
                let q = k.omega_rad_s * g.radius_m() * g.clearance_m * g.length_m;
                let dq = (b.side_flow_m3_s - a.side_flow_m3_s).abs();
                assert!(
                    dq < 1e-9 * q,
                    "side flow {} vs {}",
                    b.side_flow_m3_s,
                    a.side_flow_m3_s
                );
            }
        }
    }
}

/// With cavitation the ends at p_a change the force (they feed the cavity's borders and lift
/// the whole full film), and the discrete force with p_a = 1e5 converges with the mesh like
/// the one with the ends at 0 (finite_physics.rs `mesh_convergence`: first order or better,
/// successive differences falling). The complementarity conditions hold to the solver
/// tolerance (p ≥ 0, A p − b ≥ 0, p·(A p − b) = 0, with b including the ends' source).
#[test]
fn cavitated_film_with_open_ends_converges() {
    let g = BearingGeometry::paper(0.5);
    // (ε = 0.9 behaves alike: orders 4.2, 2.3, the ends' effect 2.2 % at 160 cells, but
    // costs minutes at 160 cells.)
    let eps = 0.6;
    let k = at(&g, eps, std::f64::consts::FRAC_PI_2, [0.0, 0.0], 250.0);
    let force = |n: usize, ambient: f64| solve(g, uniform(n, Cavitation::Reynolds, ambient), &k).0;
    // Coarser than finite_physics.rs: with p_a > 0 the cavity does not reach the ends, so
    // every cavitated cell is in the separable solver's capacitance set (cost ~ |P|³).
    let meshes = [20, 40, 80, 160];
    let f: Vec<Vector2<f64>> = meshes
        .iter()
        .map(|&n| force(n, ATMOSPHERE).force_n)
        .collect();
    let f0: Vec<Vector2<f64>> = meshes.iter().map(|&n| force(n, 0.0).force_n).collect();
    let d: Vec<f64> = (0..3)
        .map(|i| (f[i] - f[i + 1]).norm() / f[3].norm())
        .collect();
    let order = [(d[0] / d[1]).log2(), (d[1] / d[2]).log2()];
    let change = (f[3] - f0[3]).norm() / f0[3].norm();
    println!(
        "eps {eps}: |F(1e5)| = {:.5?} N, |F(0)| = {:.5?} N, relative differences {d:.3?}, \
         orders {order:.2?}, |F(1e5) - F(0)|/|F(0)| at 160: {change:.3e}",
        f.iter().map(|v| v.norm()).collect::<Vec<_>>(),
        f0.iter().map(|v| v.norm()).collect::<Vec<_>>(),
    );
    assert!(d[1] < d[0] && d[2] < d[1], "{d:?}");
    assert!(order.iter().all(|&o| o > 0.9), "{order:?}");
    assert!(d[2] < 2e-3, "{d:?}");
    // The change is far above the discretisation error of either force.
    assert!(change > 10.0 * d[2], "{change}");
    for cavitation in [Cavitation::Reynolds, Cavitation::MassConserving] {
        let mut model = Finite::new(g, options(cavitation, ATMOSPHERE)).unwrap();
        let out = model.evaluate(&k).unwrap();
        assert!(out.cavitated_area_fraction > 0.0 || cavitation == Cavitation::MassConserving);
        let violation = model.complementarity_violation().unwrap();
        println!("eps {eps} {cavitation:?}: complementarity violation {violation:.2e}");
        assert!(violation < 1e-9, "eps {eps}: violation {violation:e}");
    }
}

/// The paper's bearing in steady rotation (ω 250 rad/s) with the ends at 0 and at 1e5 Pa, on
/// the default (adaptive) mesh. Expected from the comparison principle of the obstacle
/// problem (A an M-matrix, b growing with p_a): raising the ends raises the field cell by
/// cell, so p_max rises, the cavity can only shrink and the force changes; the values are
/// printed for the record.
#[test]
fn ambient_pressure_changes_the_cavitated_force() {
    for ld in [0.2, 0.5, 1.0] {
        let g = BearingGeometry::paper(ld);
        for eps in [0.3, 0.6, 0.9] {
            let k = at(&g, eps, 0.0, [0.0, 0.0], 250.0);
            for cavitation in [Cavitation::Reynolds, Cavitation::Clip] {
                let (a, _) = solve(g, options(cavitation, 0.0), &k);
                let (b, _) = solve(g, options(cavitation, ATMOSPHERE), &k);
                let change = (b.force_n - a.force_n).norm() / a.force_n.norm();
                println!(
                    "L/D {ld} eps {eps} {cavitation:?}: F(0) = [{:.2}, {:.2}] N, F(1e5) = \
                     [{:.2}, {:.2}] N, |dF|/|F| {change:.3e}; p_max {:.4e} -> {:.4e} Pa; \
                     cavitated {:.3} -> {:.3}; side flow {:.4e} -> {:.4e} m^3/s",
                    a.force_n.x,
                    a.force_n.y,
                    b.force_n.x,
                    b.force_n.y,
                    a.p_max_pa,
                    b.p_max_pa,
                    a.cavitated_area_fraction,
                    b.cavitated_area_fraction,
                    a.side_flow_m3_s,
                    b.side_flow_m3_s,
                );
                assert!(change > 1e-4);
                assert!(b.p_max_pa > a.p_max_pa);
                assert!(b.cavitated_area_fraction <= a.cavitated_area_fraction);
            }
        }
    }
}

/// K = −∂F/∂e, C = −∂F/∂v, ∂F/∂ω against central differences of the model's own force with
/// the ends at 1e5 Pa, to the tolerance of finite_model.rs `coefficients_match_finite_
/// differences` (1e-6 relative): the end source d_k t_j p_a moves with h³ at the cell centres,
/// which enters K through the adjoint; C does not see it. Also at e = 0, where with p_a > 0 the
/// film is full (p ≡ p_a) and the force is differentiable.
#[test]
fn coefficients_match_finite_differences_with_open_ends() {
    use FiniteMesh::{Adaptive, Paper, Uniform};
    let g = BearingGeometry::paper(0.5);
    let grooves = Supply::AxialGrooves {
        pressure_pa: 2e5,
        count: 2,
        angle_rad: 0.3,
        width_rad: 0.35,
    };
    let none = Supply::None;
    for (mesh, cavitation, grading, supply, eps, angle) in [
        (Uniform, Cavitation::Reynolds, 0.0, none, 0.6, 0.4),
        (Uniform, Cavitation::Clip, 0.0, none, 0.6, 0.4),
        (Uniform, Cavitation::Reynolds, 0.8, none, 0.85, -2.0),
        (Uniform, Cavitation::Clip, 0.8, none, 0.3, 2.5),
        (Adaptive, Cavitation::Reynolds, 0.0, none, 0.95, 1.1),
        (Adaptive, Cavitation::Clip, 0.0, none, 0.7, -0.6),
        (Adaptive, Cavitation::Reynolds, 0.0, none, 0.4, 2.9),
        (Paper, Cavitation::Reynolds, 0.0, none, 0.6, 0.4),
        (Paper, Cavitation::Clip, 0.0, none, 0.85, -2.0),
        (Paper, Cavitation::MassConserving, 0.0, none, 0.6, 0.4),
        (Adaptive, Cavitation::Reynolds, 0.0, grooves, 0.6, 0.4),
        // e = 0 is not at rest with p_a > 0 (the film is full, p ≡ p_a): on the mesh fixed in
        // the bearing the force is smooth there. (A mesh turning with e points along +X at
        // e = 0 and along ±e otherwise, so with v ≠ 0 its central differences there see the
        // mesh turn by 180°: a discretisation-size difference, not a derivative.)
        (Paper, Cavitation::Reynolds, 0.0, none, 0.0, 0.0),
        (Paper, Cavitation::Clip, 0.0, none, 0.0, 0.0),
    ] {
        let k = at(&g, eps, angle, [0.004, -0.003], 250.0);
        let o = FiniteOptions {
            mesh,
            theta_grading: grading,
            supply,
            ..options(cavitation, ATMOSPHERE)
        };
        let (_, coef) = Finite::new(g, o).unwrap().evaluate_linearized(&k).unwrap();
        let f = |k: &Kinematics| Finite::new(g, o).unwrap().evaluate(k).unwrap().force_n;
        let fd = finite_support::central_differences(f, &k, g.clearance_m);
        let rel = |a: Matrix2<f64>, b: Matrix2<f64>| (a - b).norm() / b.norm();
        let (rk, rc) = (
            rel(coef.stiffness_n_m, fd.stiffness_n_m),
            rel(coef.damping_n_s_m, fd.damping_n_s_m),
        );
        let rw = (coef.force_per_omega_n_s - fd.force_per_omega_n_s).norm()
            / fd.force_per_omega_n_s.norm().max(1e-300);
        println!(
            "{mesh:?} {cavitation:?} g {grading} {supply:?} eps {eps}: K rel {rk:.2e}, \
             C rel {rc:.2e}, dF/dw rel {rw:.2e}"
        );
        assert!(
            rk < 1e-6,
            "K {} vs FD {}",
            coef.stiffness_n_m,
            fd.stiffness_n_m
        );
        assert!(
            rc < 1e-6,
            "C {} vs FD {}",
            coef.damping_n_s_m,
            fd.damping_n_s_m
        );
        if eps > 0.0 {
            assert!(
                rw < 1e-5,
                "dF/dω {} vs {}",
                coef.force_per_omega_n_s,
                fd.force_per_omega_n_s
            );
        }
    }
}

/// A steady Reynolds film conserves mass in its full region, so with a supply the oil it
/// takes in equals what leaves through the ends, net of what the ends feed back into the
/// cavity's borders when p < p_a there (finite_supply.rs `steady_supply_flow_equals_side_flow`
/// with the ends at 1e5 Pa). Expected: 0 to rounding.
#[test]
fn steady_fed_film_with_open_ends_conserves_mass() {
    let g = BearingGeometry::paper(0.5);
    let supplies = [
        Supply::MaxFilmLine { pressure_pa: 0.0 },
        Supply::MaxFilmLine { pressure_pa: 2e5 },
        Supply::AxialGrooves {
            pressure_pa: 2e5,
            count: 2,
            angle_rad: 0.0,
            width_rad: 0.35,
        },
        Supply::AxialGrooves {
            pressure_pa: 5e5,
            count: 3,
            angle_rad: -0.4,
            width_rad: 0.35,
        },
    ];
    for supply in supplies {
        for (eps, angle) in [(0.05, 0.3), (0.5, 2.0), (0.9, -1.2), (0.98, 0.7)] {
            let k = at(&g, eps, angle, [0.0, 0.0], 250.0);
            for mesh in [FiniteMesh::Uniform, FiniteMesh::Adaptive] {
                let o = FiniteOptions {
                    mesh,
                    supply,
                    ..uniform(30, Cavitation::Reynolds, ATMOSPHERE)
                };
                let (out, _) = solve(g, o, &k);
                // Near the centre the supply line at 0 Pa draws oil in through the ends at p_a:
                // both flows are then negative.
                let scale = out.side_flow_m3_s.abs().max(out.supply_flow_m3_s.abs());
                let imbalance = (out.supply_flow_m3_s - out.side_flow_m3_s) / scale;
                println!(
                    "{supply:?} {mesh:?} eps {eps}: side {:.4e} supply {:.4e} rel {imbalance:.1e}",
                    out.side_flow_m3_s, out.supply_flow_m3_s
                );
                assert!(scale > 0.0);
                assert!(imbalance.abs() < 1e-8, "{supply:?} eps {eps}: {imbalance}");
            }
        }
    }
}

/// Energy: the viscous dissipation (power loss) equals the power the journal puts in, −Tω −
/// F·v, less the work p_a Q_side the oil leaving through the ends does against the ambient
/// pressure (finite_physics.rs `power_loss_balances_journal_work` has p_a = 0). An identity of
/// the discrete complementarity solution (p·(A p − b) = 0), so to rounding.
#[test]
fn power_loss_balances_journal_work_with_open_ends() {
    let g = BearingGeometry::paper(0.5);
    for eps in [0.0, 0.3, 0.8] {
        let c = g.clearance_m;
        let k = at(&g, eps, 0.7, [0.3 * c * 100.0, -0.2 * c * 100.0], 250.0);
        let (out, _) = solve(g, options(Cavitation::Reynolds, ATMOSPHERE), &k);
        let input = -out.friction_torque_n_m * k.omega_rad_s - out.force_n.dot(&k.velocity_m_s);
        let expected = input - ATMOSPHERE * out.side_flow_m3_s;
        println!(
            "eps {eps}: power loss {:.6e} W, journal work {input:.6e} W, p_a Q_side {:.3e} W",
            out.power_loss_w,
            ATMOSPHERE * out.side_flow_m3_s
        );
        assert!(out.power_loss_w > 0.0);
        assert!(
            (expected - out.power_loss_w).abs() < 1e-8 * out.power_loss_w,
            "eps {eps}: {expected} vs {}",
            out.power_loss_w
        );
    }
}
