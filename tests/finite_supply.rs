//! The Finite model's oil supply (max_film_line, axial_grooves): the published tables it
//! reproduces (Raimondi & Boyd; Lund & Thomsen's two-groove bearing), the closed form of a
//! centred grooved bearing, conservation of the flows, the continuity of F while grooves fixed
//! in the bearing slide through the turning mesh, and K, C as exact derivatives of the discrete
//! model.

mod finite_support;

use lubejoint::physics::{
    BearingGeometry, Cavitation, FilmModel, FilmOutput, Finite, FiniteMesh, FiniteOptions,
    Kinematics, Supply,
};
use nalgebra::{Matrix2, Vector2};
use std::f64::consts::{PI, TAU};

const DEG: f64 = PI / 180.0;

fn options(n_theta: usize, n_z: usize, cavitation: Cavitation, supply: Supply) -> FiniteOptions {
    FiniteOptions {
        n_theta,
        n_z,
        cavitation,
        supply,
        mesh: FiniteMesh::Uniform,
        ..FiniteOptions::default()
    }
}

fn grooves(pressure_pa: f64, count: usize, angle_rad: f64) -> Supply {
    Supply::AxialGrooves {
        pressure_pa,
        count,
        angle_rad,
        width_rad: 20.0 * DEG,
    }
}

fn evaluate(g: BearingGeometry, o: FiniteOptions, k: &Kinematics) -> FilmOutput {
    Finite::new(g, o).unwrap().evaluate(k).unwrap()
}

/// S = (R/c)² μ N L D / W, N in rev/s: the load number of the finite-bearing tables.
fn sommerfeld_number(g: &BearingGeometry, n_rev_s: f64, load_n: f64) -> f64 {
    (g.radius_m() / g.clearance_m).powi(2) * g.viscosity_pa_s * n_rev_s * g.length_m * g.diameter_m
        / load_n
}

fn at(g: &BearingGeometry, eps: f64, angle: f64, v: [f64; 2], omega: f64) -> Kinematics {
    let c = g.clearance_m;
    Kinematics::new([eps * c * angle.cos(), eps * c * angle.sin()], v, omega)
}

/// Raimondi & Boyd, "A solution for the finite journal bearing and its application to analysis
/// and design", ASLE Trans. 1 (1958), Part III, the table for the full (360°) bearing with
/// L/D = 1 (as reprinted in Shigley's Mechanical Engineering Design, table of Raimondi–Boyd
/// performance variables). Its boundary conditions: oil at zero gauge pressure on the axial
/// line through the maximum film, Reynolds (Swift–Stieber) condition at the film's end, i.e.
/// supply = max_film_line with supply_pressure = 0 and cavitation = reynolds. Rows used
/// (ε, S = (R/c)² μN/P, attitude φ [deg], Q/(R c N L), Q_s/Q), N in rev/s, P = W/(L D):
///   ε = 0.6: S = 0.121,  φ = 50.58°, Q/(RcNL) = 4.33, Q_s/Q = 0.680
///   ε = 0.8: S = 0.0446, φ = 36.24°, Q/(RcNL) = 4.62, Q_s/Q = 0.842
/// The periodic film (supply = none) is shown beside it: its attitude is off by degrees, the
/// shift the supply line accounts for.
#[test]
fn raimondi_boyd_full_bearing_l_over_d_1() {
    let g = BearingGeometry::paper(1.0);
    let (r, c, l) = (g.radius_m(), g.clearance_m, g.length_m);
    let omega = 250.0;
    let n_rev_s = omega / TAU;
    for (eps, s_table, phi_table, q_table, qs_ratio_table) in [
        (0.2, 0.631, 74.02, 3.59, 0.280),
        (0.4, 0.264, 63.10, 3.99, 0.497),
        (0.6, 0.121, 50.58, 4.33, 0.680),
        (0.8, 0.0446, 36.24, 4.62, 0.842),
        (0.9, 0.0188, 26.45, 4.74, 0.919),
    ] {
        let k = at(&g, eps, 0.0, [0.0, 0.0], omega);
        let mut result = Vec::new();
        for supply in [Supply::MaxFilmLine { pressure_pa: 0.0 }, Supply::None] {
            let o = evaluate(g, options(180, 60, Cavitation::Reynolds, supply), &k);
            // The load balancing the film: W = −F; attitude = angle from W to e.
            let w = -o.force_n;
            let e = k.eccentricity_m;
            let phi = (e.perp(&w).abs()).atan2(e.dot(&w)) / DEG;
            let s = sommerfeld_number(&g, n_rev_s, w.norm());
            let qs = o.side_flow_m3_s / (r * c * n_rev_s * l);
            println!(
                "eps {eps} {supply:?}: S {s:.4} (table {s_table}), phi {phi:.2} (table {phi_table}), \
                 Qs/(RcNL) {qs:.3} (table {:.3}), supply {:.3e} side {:.3e}",
                q_table * qs_ratio_table,
                o.supply_flow_m3_s,
                o.side_flow_m3_s
            );
            result.push((s, phi, qs));
        }
        let (s, phi, qs) = result[0];
        assert!(
            (s / s_table - 1.0).abs() < 0.02,
            "eps {eps}: S {s} vs {s_table}"
        );
        assert!(
            (phi - phi_table).abs() < 0.7,
            "eps {eps}: phi {phi} vs {phi_table}"
        );
        let qs_table = q_table * qs_ratio_table;
        assert!(
            (qs / qs_table - 1.0).abs() < 0.01,
            "eps {eps}: Qs {qs} vs {qs_table}"
        );
        if eps <= 0.4 {
            let phi_periodic = result[1].1;
            assert!(
                (phi_periodic - phi_table).abs() > 2.0,
                "eps {eps}: the periodic film's attitude {phi_periodic} should be off the table's {phi_table}"
            );
        }
    }
}

/// Lund & Thomsen, "A calculation method and data for the dynamic coefficients of
/// oil-lubricated journal bearings", in Topics in Fluid Film Bearing and Rotor Bearing System
/// Design and Optimization, ASME (1978): the table of the two-axial-groove bearing, two 20°
/// grooves at the horizontal split (160° lands), load vertical between them, isoviscous, with
/// the Swift–Stieber condition, at L/D = 0.5 and 1. Here: supply = axial_grooves, 2 grooves
/// centred at 0 and π, 20° wide, at zero gauge pressure, cavitation = reynolds, the default
/// (adaptive) mesh at accuracy 1e-3.
///
/// Rows (S = μ N L D (R/c)² / W with N in rev/s, ε, attitude φ [deg], then K̄ = k c / W and
/// B̄ = b c ω / W in their frame: x along the load, y horizontal, rotating from x to y):
/// (S, ε, φ, K̄xx, K̄xy, K̄yx, K̄yy, B̄xx, B̄xy, B̄yy). Their frame is ours turned by −90°
/// (x = −Y, y = X), the load is W = −F and points along −Y, and e lies at φ from it in the
/// direction of rotation.
///
/// The periodic film (supply = none) is evaluated beside it: its attitude is degrees off,
/// which is what the grooves account for.
#[test]
fn lund_thomsen_two_axial_groove_bearing() {
    let table: [(f64, [[f64; 10]; 3]); 2] = [
        (
            0.5,
            [
                [
                    1.656, 0.244, 65.85, 1.69, 5.06, -2.20, 1.95, 9.93, 2.15, 4.80,
                ],
                [
                    0.580, 0.477, 51.01, 2.67, 3.70, -0.78, 1.75, 6.96, 1.94, 2.40,
                ],
                [
                    0.244, 0.655, 40.25, 4.21, 3.74, -0.13, 1.64, 6.87, 1.82, 1.54,
                ],
            ],
        ),
        (
            1.0,
            [
                [
                    0.991, 0.150, 70.58, 1.56, 7.29, -2.16, 1.52, 14.66, 1.58, 4.49,
                ],
                [
                    0.235, 0.460, 49.27, 2.19, 3.57, -0.80, 1.55, 7.36, 1.89, 2.19,
                ],
                [
                    0.108, 0.650, 39.72, 3.45, 3.34, -0.23, 1.44, 6.89, 1.72, 1.43,
                ],
            ],
        ),
    ];
    let omega = 250.0;
    let n_rev_s = omega / TAU;
    // Our X, Y → their (x, y) = (−Y, X).
    let turn = Matrix2::new(0.0, -1.0, 1.0, 0.0);
    for (l_over_d, rows) in table {
        let g = BearingGeometry::paper(l_over_d);
        let c = g.clearance_m;
        for [s_table, eps, phi_table, coefficients @ ..] in rows {
            let k = at(&g, eps, -90.0 * DEG + phi_table * DEG, [0.0, 0.0], omega);
            let mut attitude = Vec::new();
            for supply in [grooves(0.0, 2, 0.0), Supply::None] {
                let o = FiniteOptions {
                    supply,
                    accuracy: 1e-3,
                    ..FiniteOptions::default()
                };
                let (out, linear) = Finite::new(g, o).unwrap().evaluate_linearized(&k).unwrap();
                let w = -out.force_n;
                // The load's direction seen from −Y, positive in the direction of rotation: the
                // attitude error (0 where the table's φ holds).
                let phi_error = (-w.x).atan2(-w.y) / DEG;
                let s = sommerfeld_number(&g, n_rev_s, w.norm());
                let stiffness = turn * linear.stiffness_n_m * turn.transpose() * c / w.norm();
                let damping = turn * linear.damping_n_s_m * turn.transpose() * c * omega / w.norm();
                let got = [
                    stiffness[(0, 0)],
                    stiffness[(0, 1)],
                    stiffness[(1, 0)],
                    stiffness[(1, 1)],
                    damping[(0, 0)],
                    damping[(0, 1)],
                    damping[(1, 1)],
                ];
                println!(
                    "L/D {l_over_d} eps {eps} {supply:?}: S {s:.4} (table {s_table}), attitude \
                     error {phi_error:.2} deg, K, B {got:.2?} (table {coefficients:.2?})"
                );
                attitude.push(phi_error);
                if supply == Supply::None {
                    continue;
                }
                // The table's S and φ have four figures.
                assert!(
                    (s / s_table - 1.0).abs() < 0.01,
                    "L/D {l_over_d} eps {eps}: S {s} vs {s_table}"
                );
                assert!(
                    phi_error.abs() < 0.25,
                    "L/D {l_over_d} eps {eps}: attitude {phi_error} deg off the table's"
                );
                // The table prints three figures; its K̄ and B̄ are differences of pressures
                // integrated on a coarser grid (the tolerance ROSS's validation uses too).
                for (name, (value, expected)) in ["Kxx", "Kxy", "Kyx", "Kyy", "Bxx", "Bxy", "Byy"]
                    .iter()
                    .zip(got.iter().zip(coefficients))
                {
                    assert!(
                        (value - expected).abs() <= 0.06 + 0.06 * expected.abs(),
                        "L/D {l_over_d} eps {eps}: {name} {value} vs {expected}"
                    );
                }
            }
            assert!(
                attitude[1].abs() > 2.0,
                "L/D {l_over_d} eps {eps}: the periodic film's attitude should be off the \
                 grooved table's, by {} deg",
                attitude[1]
            );
        }
    }
}

/// A steady state (v = 0) with a supply: the oil the supply delivers leaves through the ends,
/// supply_flow = side_flow to solver precision (the discrete conservation law; flows.rs), for
/// every supply, with and without supply pressure, over the range of ε.
#[test]
fn steady_supply_flow_equals_side_flow() {
    let g = BearingGeometry::paper(0.5);
    let supplies = [
        Supply::MaxFilmLine { pressure_pa: 0.0 },
        Supply::MaxFilmLine { pressure_pa: 2e5 },
        grooves(0.0, 2, 0.0),
        grooves(2e5, 2, 0.0),
        grooves(2e5, 1, 1.0),
        grooves(5e5, 3, -0.4),
    ];
    for supply in supplies {
        for (eps, angle) in [(0.05, 0.3), (0.5, 2.0), (0.9, -1.2), (0.98, 0.7)] {
            let k = at(&g, eps, angle, [0.0, 0.0], 250.0);
            let o = evaluate(g, options(30, 30, Cavitation::Reynolds, supply), &k);
            let imbalance = (o.supply_flow_m3_s - o.side_flow_m3_s) / o.side_flow_m3_s;
            println!(
                "{supply:?} eps {eps}: side {:.4e} supply {:.4e} rel {imbalance:.1e}",
                o.side_flow_m3_s, o.supply_flow_m3_s
            );
            assert!(o.side_flow_m3_s > 0.0);
            assert!(imbalance.abs() < 1e-8, "{supply:?} eps {eps}: {imbalance}");
        }
    }
}

/// Clip solves the linear problem and zeroes the negative pressures; where nothing is clipped
/// (a supply pressure above the film's own pressure variation: a long bearing turning slowly)
/// it is the full-film solution and conserves mass exactly too.
#[test]
fn clip_without_cavitation_conserves() {
    let g = BearingGeometry::paper(2.0);
    for supply in [
        Supply::MaxFilmLine { pressure_pa: 5e6 },
        grooves(5e6, 2, 0.5),
    ] {
        let k = at(&g, 0.1, 0.8, [0.0, 0.0], 20.0);
        let mut model = Finite::new(g, options(30, 30, Cavitation::Clip, supply)).unwrap();
        let o = model.evaluate(&k).unwrap();
        let field = model.pressure_field().unwrap();
        let p_min = field
            .pressure_pa
            .iter()
            .cloned()
            .fold(f64::INFINITY, f64::min);
        assert!(
            p_min > 0.0,
            "{supply:?}: the film cavitates (p_min {p_min})"
        );
        let imbalance = (o.supply_flow_m3_s - o.side_flow_m3_s) / o.side_flow_m3_s;
        assert!(imbalance.abs() < 1e-9, "{supply:?}: {imbalance}");
    }
}

/// With squeeze the film's volume changes: inflow − outflow = dV/dt of the film between the
/// grooves. Full film (no cavitation: a high supply pressure in a long, slowly turning bearing),
/// so that volume is all of the land. Closed form: ∂h/∂t = −v_x cos θ − v_y sin θ integrates to zero around the circle,
/// so the land changes by minus the groove's part: for one groove centred at θ = 0 of
/// half-width a, dV/dt = −R L ∫_{−a}^{a} ∂h/∂t dθ = 2 R L v_x sin a. With the line of centres
/// along +X and 36 cells (10°), the 20° groove covers exactly two cells, so the discrete land
/// is that arc. The supply line has no width: dV/dt = 0.
#[test]
fn squeeze_inflow_minus_outflow_is_the_volume_rate() {
    let g = BearingGeometry::paper(2.0);
    let (r, l) = (g.radius_m(), g.length_m);
    let v = [1e-4, -7e-5];
    let half_width = 10.0 * DEG;
    for cavitation in [Cavitation::Reynolds, Cavitation::Clip] {
        for (supply, expected) in [
            (grooves(5e6, 1, 0.0), 2.0 * r * l * v[0] * half_width.sin()),
            (Supply::MaxFilmLine { pressure_pa: 5e6 }, 0.0),
        ] {
            let k = at(&g, 0.1, 0.0, v, 20.0);
            let mut model = Finite::new(g, options(36, 30, cavitation, supply)).unwrap();
            let o = model.evaluate(&k).unwrap();
            let p_min = model
                .pressure_field()
                .unwrap()
                .pressure_pa
                .iter()
                .cloned()
                .fold(f64::INFINITY, f64::min);
            assert!(p_min > 0.0, "the film cavitates (p_min {p_min})");
            let rate = o.supply_flow_m3_s - o.side_flow_m3_s;
            println!(
                "{cavitation:?} {supply:?}: in − out {rate:.6e}, dV/dt {expected:.6e} (side {:.3e})",
                o.side_flow_m3_s
            );
            assert!(
                (rate - expected).abs() < 1e-9 * o.side_flow_m3_s,
                "{cavitation:?} {supply:?}: {rate} vs {expected}"
            );
        }
    }
}

/// Centred journal (e = 0), supply pressure p_s in two 20° grooves: h = c is uniform and there
/// is no hydrodynamic source, so each land (arc length X = R(π − 20°)) solves Laplace's
/// equation (1/R²) p_θθ + p_zz = 0 with p = p_s on its edges and 0 at z = ±L/2. Separating
/// variables (x the arc length from the land's edge):
///   p = Σ_{n odd} (4 p_s/(nπ)) (−1)^((n−1)/2) cos(nπz/L) cosh(nπ(x − X/2)/L) / cosh(nπX/(2L)).
/// The field must match it cell by cell. Its end flow per land and end is
///   (c³/12μ) Σ_{n odd} (8 p_s/(nπ)) tanh(nπX/(2L)),
/// which diverges like (4 p_s/π) ln n: at the corners where the groove meets the open end the
/// pressure jumps from p_s to 0. So the pure-supply flow of a full-length groove open at the
/// film's ends has no mesh limit; the closed form predicts instead how it grows: each halving of
/// the cells adds (c³/12μ)(8 p_s/π) ln 2 per land (four corners, each (2 p_s/π) ln 2).
#[test]
fn centred_grooved_bearing_matches_the_laplace_solution() {
    let g = BearingGeometry::paper(0.5);
    let (r, c, mu, l) = (g.radius_m(), g.clearance_m, g.viscosity_pa_s, g.length_m);
    let p_s = 2e5;
    let land = r * (PI - 20.0 * DEG);
    let series = |x: f64, z: f64| -> f64 {
        (0..2000)
            .map(|i| {
                let n = (2 * i + 1) as f64;
                let k = n * PI / l;
                let sign = if i % 2 == 0 { 1.0 } else { -1.0 };
                // cosh ratio written with exponentials that cannot overflow.
                let ratio = ((-k * x).exp() + (-k * (land - x)).exp()) / (1.0 + (-k * land).exp());
                4.0 * p_s / (n * PI) * sign * (k * z).cos() * ratio
            })
            .sum()
    };
    let k = at(&g, 0.0, 0.0, [0.0, 0.0], 250.0);
    // At e = 0 the line of centres is +X, so the uniform 72-cell mesh has faces every 5° from
    // θ = 180°: the grooves at 0 and π (±10°) cover whole cells.
    let mut model = Finite::new(
        g,
        options(72, 40, Cavitation::Reynolds, grooves(p_s, 2, 0.0)),
    )
    .unwrap();
    let o = model.evaluate(&k).unwrap();
    let field = model.pressure_field().unwrap();
    let n_z = field.z_m.len();
    // Away from the corners, where the jump from p_s to 0 makes the scheme first order.
    let mut worst = 0.0_f64;
    for (i, &theta) in field.theta_rad.iter().enumerate() {
        // Arc length from the nearest land edge at θ = 10° (first land) or 190° (second).
        let from_edge = if theta < PI {
            theta - 10.0 * DEG
        } else {
            theta - 190.0 * DEG
        };
        if from_edge <= 0.0 || from_edge >= PI - 20.0 * DEG {
            continue;
        }
        for (j, &z) in field.z_m.iter().enumerate() {
            if z.abs() > 0.3 * l {
                continue;
            }
            let err = (field.pressure_pa[i * n_z + j] - series(r * from_edge, z)).abs();
            worst = worst.max(err);
        }
    }
    // Measured: 0.9 % of p_s on this 72 × 40 mesh.
    println!(
        "largest deviation from the series: {:.2e} of p_s",
        worst / p_s
    );
    assert!(worst < 0.015 * p_s, "largest deviation {worst} Pa");
    assert!((o.supply_flow_m3_s / o.side_flow_m3_s - 1.0).abs() < 1e-9);

    let mut flows = Vec::new();
    for level in 0..3 {
        let scale = 1 << level;
        let o = evaluate(
            g,
            options(
                72 * scale,
                20 * scale,
                Cavitation::Reynolds,
                grooves(p_s, 2, 0.0),
            ),
            &k,
        );
        flows.push(o.side_flow_m3_s);
    }
    let per_halving = 2.0 * c.powi(3) / (12.0 * mu) * 8.0 * p_s / PI * 2f64.ln();
    let steps: Vec<f64> = flows
        .windows(2)
        .map(|w| (w[1] - w[0]) / per_halving)
        .collect();
    // Measured: 1.002 and 1.000.
    println!("flows {flows:?}; growth per halving / closed form: {steps:.3?}");
    assert!(
        (steps[1] - 1.0).abs() < 0.05,
        "growth per halving {steps:?} of the closed form"
    );
}

fn supplies() -> [Supply; 5] {
    [
        Supply::None,
        Supply::MaxFilmLine { pressure_pa: 0.0 },
        Supply::MaxFilmLine { pressure_pa: 3e5 },
        grooves(0.0, 2, 0.0),
        grooves(3e5, 3, 0.9),
    ]
}

/// K = −∂F/∂e, C = −∂F/∂v, ∂F/∂ω against central differences of the model's own force (fresh
/// models, so the warm start plays no part), for every supply, both cavitation options, the
/// uniform and the graded mesh. The tangential derivative of a groove supply includes the
/// grooves moving through the mesh as the line of centres turns.
#[test]
fn coefficients_match_finite_differences_for_every_supply() {
    let g = BearingGeometry::paper(0.5);
    for supply in supplies() {
        use FiniteMesh::{Adaptive, Paper, Uniform};
        for (mesh, cavitation, grading, eps, angle) in [
            (Uniform, Cavitation::Reynolds, 0.0, 0.6, 0.4),
            (Uniform, Cavitation::Clip, 0.0, 0.6, 0.4),
            (Uniform, Cavitation::Reynolds, 0.8, 0.85, -2.0),
            (Uniform, Cavitation::Clip, 0.8, 0.3, 2.5),
            // The adaptive mesh is graded with ε and turns; the paper's stays in the bearing.
            (Adaptive, Cavitation::Reynolds, 0.0, 0.85, -2.0),
            (Adaptive, Cavitation::Clip, 0.0, 0.6, 0.4),
            (Paper, Cavitation::Reynolds, 0.0, 0.85, -2.0),
            (Paper, Cavitation::Clip, 0.0, 0.6, 0.4),
        ] {
            let o = FiniteOptions {
                theta_grading: grading,
                mesh,
                ..options(30, 30, cavitation, supply)
            };
            let k = at(&g, eps, angle, [0.004, -0.003], 250.0);
            let (_, coef) = Finite::new(g, o).unwrap().evaluate_linearized(&k).unwrap();
            let f = |k: &Kinematics| evaluate(g, o, k).force_n;
            let fd = finite_support::central_differences(f, &k, g.clearance_m);
            let (fd_k, fd_c, fd_w) = (fd.stiffness_n_m, fd.damping_n_s_m, fd.force_per_omega_n_s);
            let rel = |a: Matrix2<f64>, b: Matrix2<f64>| (a - b).norm() / b.norm();
            let (rk, rc) = (rel(coef.stiffness_n_m, fd_k), rel(coef.damping_n_s_m, fd_c));
            let rw = (coef.force_per_omega_n_s - fd_w).norm() / fd_w.norm();
            println!("{mesh:?} {supply:?} {cavitation:?} g {grading}: K {rk:.1e} C {rc:.1e} dF/dω {rw:.1e}");
            let what = format!("{mesh:?} {supply:?} {cavitation:?} g {grading}");
            assert!(rk < 1e-6, "{what}: K {} vs FD {}", coef.stiffness_n_m, fd_k);
            assert!(rc < 1e-6, "{what}: C {} vs FD {}", coef.damping_n_s_m, fd_c);
            assert!(
                rw < 1e-6,
                "{what}: dF/dω {} vs FD {}",
                coef.force_per_omega_n_s,
                fd_w
            );
        }
    }
}

/// Grooves fixed in the bearing slide through the θ mesh (which turns with the line of
/// centres) as e turns slowly at fixed |e|: F must not jump when a groove edge passes a cell
/// centre. Over two cells (24°) in 0.01° steps every step of F is compared with the tangent
/// step −K (J e) Δφ the model's own K predicts: a jump would show as a step many times the
/// prediction (a whole 12° cell switching in or out changes F by percents, i.e. hundreds of
/// steps). Only a change of the derivative is allowed where an edge crosses a centre (the
/// Shortley–Weller coupling is continuous but not smooth there), so the bound is a factor 3.
#[test]
fn force_has_no_jumps_along_a_slow_rotation() {
    let g = BearingGeometry::paper(0.5);
    for (cavitation, supply) in [
        (Cavitation::Reynolds, grooves(3e5, 2, 0.0)),
        (Cavitation::Clip, grooves(3e5, 2, 0.0)),
        (Cavitation::Reynolds, grooves(0.0, 3, 0.2)),
    ] {
        let mut model = Finite::new(g, options(30, 30, cavitation, supply)).unwrap();
        let step = 0.01 * DEG;
        let mut worst = 0.0_f64;
        let mut previous: Option<(Vector2<f64>, Vector2<f64>)> = None;
        for i in 0..=2400 {
            let k = at(&g, 0.7, 0.05 + i as f64 * step, [0.0, 0.0], 250.0);
            let (o, coef) = model.evaluate_linearized(&k).unwrap();
            let e = k.eccentricity_m;
            let tangent = -(coef.stiffness_n_m * Vector2::new(-e.y, e.x)) * step;
            if let Some((f_before, tangent_before)) = previous {
                let predicted = 0.5 * (tangent + tangent_before).norm();
                worst = worst.max((o.force_n - f_before).norm() / predicted);
            }
            previous = Some((o.force_n, tangent));
        }
        println!("{cavitation:?} {supply:?}: largest step / predicted {worst:.3}");
        assert!(
            worst < 3.0,
            "{cavitation:?} {supply:?}: a step {worst}× the tangent"
        );
    }
}

/// On the mesh fixed in the bearing (faces at 2πk/n) turning the grooves and the journal
/// together by a whole number of cells maps the discrete problem onto itself, so the force
/// must turn with them to round-off: F(α + δ, φ + δ) = R(δ) F(α, φ). Every line of centres
/// around the circle is visited, those near φ = π too, where the mesh starts a whole turn
/// below the grooves' angles.
#[test]
fn fixed_mesh_force_turns_with_the_grooves() {
    let g = BearingGeometry::paper(0.5);
    let n = 48;
    for cavitation in [Cavitation::Reynolds, Cavitation::Clip] {
        let o = |angle: f64| FiniteOptions {
            mesh: FiniteMesh::Paper,
            ..options(n, 8, cavitation, grooves(1e5, 1, angle))
        };
        let reference = evaluate(g, o(0.0), &at(&g, 0.6, 0.3, [0.0, 0.0], 250.0)).force_n;
        for i in 1..n {
            let delta = TAU * i as f64 / n as f64;
            let f = evaluate(g, o(delta), &at(&g, 0.6, 0.3 + delta, [0.0, 0.0], 250.0)).force_n;
            let turned =
                Matrix2::new(delta.cos(), -delta.sin(), delta.sin(), delta.cos()) * reference;
            let error = (f - turned).norm() / reference.norm();
            assert!(
                error < 1e-9,
                "{cavitation:?}, turned by {i} cells: error {error:e}"
            );
        }
    }
}
