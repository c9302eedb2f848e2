//! The mass-conserving (JFO / Elrod–Adams) Finite film: exact oil bookkeeping, an exact
//! transport solution, the steady Swift–Stieber limit, dynamic loads where the film has not
//! refilled, and bad input.

use lubejoint::physics::{
    BearingGeometry, Cavitation, FilmError, FilmModel, FilmOutput, Finite, FiniteMesh,
    FiniteOptions, Kinematics, Supply,
};
use nalgebra::Vector2;
use std::f64::consts::{PI, TAU};

const DEG: f64 = PI / 180.0;
/// Journal speed of these tests [rad/s] (about 3000 rpm, the paper's crank speed range).
const OMEGA: f64 = 300.0;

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

/// The same cells fixed in the bearing for `reynolds` (the paper's mesh) as the
/// mass-conserving model always uses.
fn reynolds_options(n_theta: usize, n_z: usize, supply: Supply) -> FiniteOptions {
    FiniteOptions {
        mesh: FiniteMesh::Paper,
        ..options(n_theta, n_z, Cavitation::Reynolds, supply)
    }
}

fn grooves(pressure_pa: f64) -> Supply {
    Supply::AxialGrooves {
        pressure_pa,
        count: 2,
        angle_rad: 0.0,
        width_rad: 20.0 * DEG,
    }
}

/// A whirling, squeezing orbit: ε(t) = 0.5 + 0.3 sin(1.7 Ω t) at the angle Ω t.
fn orbit(g: &BearingGeometry, whirl_rad_s: f64, t: f64, omega: f64) -> Kinematics {
    let c = g.clearance_m;
    let a = 1.7 * whirl_rad_s;
    let eps = 0.5 + 0.3 * (a * t).sin();
    let deps = 0.3 * a * (a * t).cos();
    let (s, co) = (whirl_rad_s * t).sin_cos();
    Kinematics::new(
        [eps * c * co, eps * c * s],
        [
            c * (deps * co - eps * whirl_rad_s * s),
            c * (deps * s + eps * whirl_rad_s * co),
        ],
        omega,
    )
}

/// The oil balance of a mass-conserving film over a whirling, squeezing orbit with a supply:
/// the film volume the model reports changes by exactly Σ (supply_flow − side_flow) Δt (the
/// scheme is a finite-volume balance of every cell, so the only error is round-off). For the
/// `reynolds` film on the same orbit the same balance is printed: it has no film history, so it
/// loses (or creates) the oil of every cavity that opens (or closes).
#[test]
fn film_volume_changes_by_the_net_inflow() {
    let g = BearingGeometry::paper(0.5);
    let whirl = OMEGA / 3.0;
    let steps = 1200;
    let dt = 2.0 * TAU / whirl / steps as f64;
    for supply in [
        Supply::MaxFilmLine { pressure_pa: 2e5 },
        grooves(1e5),
        Supply::None,
    ] {
        for ambient in [0.0, 1e5] {
            let o = FiniteOptions {
                ambient_pressure_pa: ambient,
                ..options(48, 12, Cavitation::MassConserving, supply)
            };
            let mut model = Finite::new(g, o).unwrap();
            let start = model.evaluate(&orbit(&g, whirl, 0.0, OMEGA)).unwrap();
            let (mut net_inflow, mut min_fill, mut iterations) = (0.0, 1.0_f64, 0);
            for i in 0..steps {
                let k = orbit(&g, whirl, i as f64 * dt, OMEGA);
                model.advance(&k, dt).unwrap();
                let step = model.last_film_step().unwrap();
                net_inflow += (step.supply_flow_m3_s - step.side_flow_m3_s) * dt;
                // The outputs after a step report that step's flows, whatever e is asked.
                let next = model
                    .evaluate(&orbit(&g, whirl, (i + 1) as f64 * dt, OMEGA))
                    .unwrap();
                assert_eq!(
                    (next.side_flow_m3_s, next.supply_flow_m3_s),
                    (step.side_flow_m3_s, step.supply_flow_m3_s)
                );
                iterations = iterations.max(step.iterations);
                let fractions = model.film_fractions().unwrap();
                min_fill = fractions.iter().copied().fold(min_fill, f64::min);
            }
            let end = model
                .evaluate(&orbit(&g, whirl, steps as f64 * dt, OMEGA))
                .unwrap();
            let change = end.film_volume_m3 - start.film_volume_m3;
            let imbalance = (change - net_inflow).abs() / start.film_volume_m3;
            println!(
                "{supply:?}, ambient {ambient:e} Pa: volume {:.4e} -> {:.4e} m^3, net inflow \
                 {net_inflow:.4e} m^3, imbalance {imbalance:.2e} of the volume, lowest fill \
                 {min_fill:.3}, at most {iterations} solves per step",
                start.film_volume_m3, end.film_volume_m3
            );
            assert!(imbalance < 1e-10, "imbalance {imbalance:e}");
            // The orbit does open cavities (otherwise this would test nothing beyond Reynolds).
            assert!(min_fill < 0.9, "lowest fill {min_fill}");
        }
    }
    // Reynolds: the same bookkeeping with its instantaneous film (trapezoidal flows).
    for supply in [Supply::MaxFilmLine { pressure_pa: 2e5 }, grooves(1e5)] {
        let mut model = Finite::new(g, reynolds_options(48, 12, supply)).unwrap();
        let outputs: Vec<FilmOutput> = (0..=steps)
            .map(|i| {
                model
                    .evaluate(&orbit(&g, whirl, i as f64 * dt, OMEGA))
                    .unwrap()
            })
            .collect();
        let net_inflow: f64 = outputs
            .windows(2)
            .map(|w| {
                0.5 * dt
                    * (w[0].supply_flow_m3_s - w[0].side_flow_m3_s + w[1].supply_flow_m3_s
                        - w[1].side_flow_m3_s)
            })
            .sum();
        let change = outputs[steps].film_volume_m3 - outputs[0].film_volume_m3;
        let imbalance = (change - net_inflow).abs() / outputs[0].film_volume_m3;
        println!("reynolds, {supply:?}: imbalance {imbalance:.3e} of the volume");
        assert!(imbalance.is_finite());
    }
}

/// Exact solution of the JFO equations in a cavity (p = 0 everywhere): the oil per unit angle
/// q = θ h is carried at half the surface speed, ∂q/∂t + (ω/2) ∂q/∂θ = 0, so with a journal held
/// at e = (ε c, 0) and a uniform initial fill θ₀ (q₀ = θ₀ h), q(θ, t) = θ₀ h(θ − ωt/2). It stays
/// a cavity (θ ≤ 1) while θ₀ (1 + ε)/(1 − ε) ≤ 1. The cell averages of the exact θ
/// (∫ q dθ / ∫ h dθ over the cell) against the model's, after a quarter turn of the oil, with the
/// time step refined with the cells (Courant number 0.5): first-order upwind transport and
/// implicit Euler, so the order should approach 1.
#[test]
fn cavity_transport_matches_the_exact_solution() {
    let g = BearingGeometry::paper(0.5);
    let (c, eps, fill) = (g.clearance_m, 0.3, 0.5);
    let e_x = eps * c;
    let k = Kinematics::new([e_x, 0.0], [0.0, 0.0], OMEGA);
    // ∫ h(θ − s) dθ over [a, b], h(θ) = c − e_x cos θ.
    let h_integral = |a: f64, b: f64, s: f64| c * (b - a) - e_x * ((b - s).sin() - (a - s).sin());
    let shift = PI / 2.0;
    let mut errors = Vec::new();
    for n in [32, 64, 128, 256] {
        let o = FiniteOptions {
            initial_fill: fill,
            ..options(n, 4, Cavitation::MassConserving, Supply::None)
        };
        let mut model = Finite::new(g, o).unwrap();
        let dtheta = TAU / n as f64;
        let steps = (shift / (0.5 * dtheta)).round() as usize;
        let dt = shift / (0.5 * OMEGA) / steps as f64;
        for _ in 0..steps {
            model.advance(&k, dt).unwrap();
            let step = model.last_film_step().unwrap();
            assert_eq!(step.side_flow_m3_s, 0.0);
        }
        let fractions = model.film_fractions().unwrap();
        let m = fractions.len() / n;
        let mut error = 0.0;
        for cell in 0..n {
            let (a, b) = (cell as f64 * dtheta, (cell + 1) as f64 * dtheta);
            let exact = fill * h_integral(a, b, shift) / h_integral(a, b, 0.0);
            for j in 0..m {
                error += (fractions[cell * m + j] - exact).abs() / (n * m) as f64;
            }
        }
        // Still a cavity everywhere: no pressure.
        assert_eq!(model.evaluate(&k).unwrap().force_n, Vector2::zeros());
        errors.push(error);
    }
    let orders: Vec<f64> = errors.windows(2).map(|w| (w[0] / w[1]).log2()).collect();
    println!("cavity transport: L1 errors {errors:?}, observed orders {orders:.3?}");
    assert!(orders.last().unwrap() > &0.85, "orders {orders:?}");
}

/// Largest |F| of a history [N].
fn largest(forces: &[Vector2<f64>]) -> f64 {
    forces.iter().fold(0.0, |m, f| m.max(f.norm()))
}

/// The steady Swift–Stieber limit. A journal held still at (ε, 37°) turning at ω, the film fed
/// at the supply pressure 0 (gauge: the supply refills the film without pushing oil back
/// against the rotation) through the max-film line or two 20° grooves centred on the max- and
/// min-film lines: every cavity then ends at a supply edge, where both models put a full film.
/// At rupture JFO and Swift–Stieber impose the same condition (the cavity's first cell has θ ≤ 1
/// exactly when the Reynolds residual there is ≥ 0, assemble.rs's rows), so the steady
/// mass-conserving film is the `reynolds` film on the same cells (the paper mesh is the mesh
/// fixed in the bearing): the same cavitated cells and the same force, up to the active-set
/// tolerance (1e-10 relative). No discretisation error separates them, so the bound is 1e-9.
///
/// With a pressurised supply the two differ, as they must: JFO's film re-forms ahead of the
/// supply where the supply's back-flow meets the partial film (a front with ∂p/∂n ≠ 0), which
/// Swift–Stieber cannot represent; that difference (measured 3e-3 to 1.5e-2 at 1e5 Pa) is
/// asserted to be seen, so that the agreement above is not the comparison failing to look.
#[test]
fn steady_fed_film_is_the_swift_stieber_film() {
    let g = BearingGeometry::paper(0.5);
    let c = g.clearance_m;
    let phi = 37.0 * DEG;
    let (n, n_z) = (48, 12);
    let m = n_z / 2;
    let dt = TAU / OMEGA / 50.0;
    for eps in [0.6, 0.8] {
        let k = Kinematics::new([eps * c * phi.cos(), eps * c * phi.sin()], [0.0; 2], OMEGA);
        for pressure_pa in [0.0, 1e5] {
            let grooves = Supply::AxialGrooves {
                pressure_pa,
                count: 2,
                angle_rad: phi + PI,
                width_rad: 20.0 * DEG,
            };
            for supply in [Supply::MaxFilmLine { pressure_pa }, grooves] {
                let o = options(n, n_z, Cavitation::MassConserving, supply);
                let mut model = Finite::new(g, o).unwrap();
                let mut reynolds = Finite::new(g, reynolds_options(n, n_z, supply)).unwrap();
                let expected = reynolds.evaluate(&k).unwrap().force_n;
                // March from a full film until the content stops changing (the force alone
                // settles sooner: it sees only which cells have θ < 1).
                let mut fractions = vec![1.0; n * m];
                let mut steps = 0;
                loop {
                    model.advance(&k, dt).unwrap();
                    steps += 1;
                    let next = model.film_fractions().unwrap();
                    let change = next
                        .iter()
                        .zip(&fractions)
                        .fold(0.0_f64, |a, (x, y)| a.max((x - y).abs()));
                    fractions.copy_from_slice(next);
                    if change <= 1e-13 {
                        break;
                    }
                    assert!(steps < 2000, "{supply:?}: not steady after {steps} steps");
                }
                let force = model.evaluate(&k).unwrap().force_n;
                let difference = (force - expected).norm() / expected.norm();
                let field = reynolds.pressure_field().unwrap();
                // A supplied column is full in both (p = 0 there with a supply at 0 Pa).
                let supplied = |theta: f64| match supply {
                    Supply::AxialGrooves { .. } => [phi, phi + PI].iter().any(|centre| {
                        let d = (theta - centre).rem_euclid(TAU);
                        d.min(TAU - d) < 10.0 * DEG
                    }),
                    _ => false,
                };
                // Folded row j is the j-th unfolded row from the end z = −L/2.
                let mismatched = (0..n * m)
                    .filter(|&cl| {
                        let (kk, j) = (cl / m, cl % m);
                        let reynolds_cavity = field.pressure_pa[kk * n_z + j] == 0.0;
                        !supplied(field.theta_rad[kk]) && (fractions[cl] < 1.0) != reynolds_cavity
                    })
                    .count();
                let cavitated = fractions.iter().filter(|&&t| t < 1.0).count();
                println!(
                    "eps {eps}, {supply:?}: steady after {steps} steps, |F| {:.2} N, relative \
                     difference from reynolds {difference:.2e}, {cavitated} cavitated cells, \
                     {mismatched} cells cavitated in one model only",
                    force.norm()
                );
                assert!(cavitated > n * m / 4, "the film did cavitate");
                if pressure_pa == 0.0 {
                    assert!(difference < 1e-9, "difference {difference:e}");
                    assert_eq!(mismatched, 0);
                } else {
                    assert!(difference > 1e-3, "difference {difference:e}");
                }
            }
        }
    }
}

/// Force, oil volume and lowest film fraction after every `every`-th of `steps` steps of `dt`
/// along `path` from t = 0 (each output at the end of its step).
struct History {
    force_n: Vec<Vector2<f64>>,
    volume_m3: Vec<f64>,
    lowest_fill: Vec<f64>,
}

fn history(
    g: &BearingGeometry,
    o: FiniteOptions,
    path: &dyn Fn(f64) -> Kinematics,
    steps: usize,
    dt: f64,
    every: usize,
) -> History {
    let mut model = Finite::new(*g, o).unwrap();
    let mut h = History {
        force_n: Vec::new(),
        volume_m3: Vec::new(),
        lowest_fill: Vec::new(),
    };
    for i in 0..steps {
        model.advance(&path(i as f64 * dt), dt).unwrap();
        if (i + 1) % every == 0 {
            let out = model.evaluate(&path((i + 1) as f64 * dt)).unwrap();
            h.force_n.push(out.force_n);
            h.volume_m3.push(out.film_volume_m3);
            let fractions = model.film_fractions().unwrap_or(&[1.0]);
            h.lowest_fill
                .push(fractions.iter().copied().fold(1.0, f64::min));
        }
    }
    h
}

/// Mean |a − b| over the samples, relative to the largest |a|.
fn mean_difference<T: Copy>(
    a: &[T],
    b: &[T],
    norm: impl Fn(T, T) -> f64,
    size: impl Fn(T) -> f64,
) -> f64 {
    let scale = a.iter().fold(0.0_f64, |m, &x| m.max(size(x)));
    a.iter().zip(b).map(|(&x, &y)| norm(x, y)).sum::<f64>() / a.len() as f64 / scale
}

/// Observed orders from the differences of successive refinements by 2 (Richardson: with
/// error C hᵖ, |u_h − u_h/2| / |u_h/2 − u_h/4| = 2ᵖ), for the force and the oil volume.
fn observed_orders(runs: &[History]) -> ([f64; 2], [f64; 2]) {
    let force = |a: &History, b: &History| {
        mean_difference(&b.force_n, &a.force_n, |x, y| (x - y).norm(), |x| x.norm())
    };
    let volume = |a: &History, b: &History| {
        mean_difference(&b.volume_m3, &a.volume_m3, |x, y| (x - y).abs(), f64::abs)
    };
    let orders = |d: &dyn Fn(&History, &History) -> f64| {
        let diffs: Vec<f64> = runs.windows(2).map(|w| d(&w[0], &w[1])).collect();
        [(diffs[0] / diffs[1]).log2(), (diffs[1] / diffs[2]).log2()]
    };
    (orders(&force), orders(&volume))
}

/// Mesh study at a fixed step (the cells and rows each doubled three times from
/// `coarse`), then a step study on the second mesh (Δt halved three times, outputs compared
/// at the coarsest step's times). Returns (force, volume) orders of each.
fn convergence_study(
    g: &BearingGeometry,
    path: &dyn Fn(f64) -> Kinematics,
    o: &dyn Fn(usize, usize) -> FiniteOptions,
    coarse: (usize, usize),
    steps: usize,
    dt: f64,
) -> [([f64; 2], [f64; 2]); 2] {
    let (n, n_z) = coarse;
    let meshes: Vec<History> = (0..4)
        .map(|l| history(g, o(n << l, n_z << l), path, steps, dt, 1))
        .collect();
    let times: Vec<History> = (0..4)
        .map(|l| {
            history(
                g,
                o(2 * n, 2 * n_z),
                path,
                steps << l,
                dt / f64::from(1 << l),
                1 << l,
            )
        })
        .collect();
    [observed_orders(&meshes), observed_orders(&times)]
}

/// A journal in reversing pure squeeze, e_y = a sin Ωt (a = 0.6 c, Ω = 1000 rad/s), ω = 0, the
/// ends at 1e5 Pa (so oil enters through the ends and the film does not starve).
const SQUEEZE_RAD_S: f64 = 1000.0;

fn squeeze(g: &BearingGeometry, t: f64) -> Kinematics {
    let (a, w) = (0.6 * g.clearance_m, SQUEEZE_RAD_S);
    Kinematics::new([0.0, a * (w * t).sin()], [0.0, a * w * (w * t).cos()], 0.0)
}

/// Reversing squeeze over 1.5 periods. `reynolds` has no memory: its pressure returns the
/// instant the motion squeezes a side again. The mass-conserving film on that side still holds
/// the cavity opened while it separated (with ω = 0 nothing carries it away: θh is conserved
/// in a cavitated cell, fed only by its full neighbours and the ends), so its force lags until
/// the cavity has refilled: a difference of order one where θ < 1 somewhere (measured 0.55 of
/// the peak force without a supply, 0.34 with the max-film line), none where the film is full
/// everywhere (then both solve the same problem, so to the active-set tolerance).
///
/// Convergence (orders from three refinements by 2): in the mesh, of the force history, at a
/// fixed step; in the step, of the oil-volume history on a fixed mesh. The force depends on Δt
/// only through which cells are locked cavitated (below 1e-4 of the peak here), so the
/// volume is the measure of the time discretisation: implicit Euler, order → 1. Measured
/// (mesh 16×4 … 128×32, Δt = T/200; step T/200 … T/1600 on 32×8): force 1.84, 1.71 (no
/// supply) and 1.70, 1.81 (max-film line); volume in the step 0.74, 0.88 and 0.82, 0.92 (still
/// rising toward 1). The asserted bounds leave margin below these.
#[test]
fn reversing_squeeze_lags_reynolds_until_the_film_refills() {
    let g = BearingGeometry::paper(0.5);
    let period = TAU / SQUEEZE_RAD_S;
    let path = |t: f64| squeeze(&g, t);
    let steps = 300;
    let dt = period / 200.0;
    for supply in [Supply::None, Supply::MaxFilmLine { pressure_pa: 1e5 }] {
        let o = |n: usize, n_z: usize| FiniteOptions {
            ambient_pressure_pa: 1e5,
            ..options(n, n_z, Cavitation::MassConserving, supply)
        };
        let mc = history(&g, o(32, 8), &path, steps, dt, 1);
        let re = history(&g, reynolds_options(32, 8, supply), &path, steps, dt, 1);
        let peak = largest(&re.force_n);
        let (mut lag, mut full_film) = (0.0_f64, 0.0_f64);
        for i in 0..steps {
            let d = (mc.force_n[i] - re.force_n[i]).norm() / peak;
            if mc.lowest_fill[i] < 1.0 {
                lag = lag.max(d);
            } else {
                full_film = full_film.max(d);
            }
        }
        let [(mesh_f, _), (_, step_v)] = convergence_study(&g, &path, &o, (16, 4), steps, dt);
        println!(
            "squeeze, {supply:?}: largest difference from reynolds {lag:.3} of the peak \
             {peak:.0} N where theta < 1, {full_film:.1e} where full; observed orders: mesh \
             (force) {mesh_f:.2?}, step (volume) {step_v:.2?}"
        );
        assert!(lag > 0.2, "lag {lag}");
        assert!(full_film < 1e-8, "full film {full_film:e}");
        assert!(mesh_f.iter().all(|&p| p > 1.4), "mesh orders {mesh_f:?}");
        assert!(step_v.iter().all(|&p| p > 0.6), "step orders {step_v:?}");
    }
}

/// The whirling, squeezing orbit of the balance test (whirl ω/3, ε 0.5 ± 0.3 at 1.7× the whirl)
/// over one whirl period, ends at 1e5 Pa: the same convergence study. The cavity's oil is now
/// carried by the first-order upwind transport, which limits the film content to order 1 at
/// best and, where the cavity has fronts, below it; refining θ alone (n_z = 8) shows it.
/// Measured: cells and rows refined together (16×4 … 128×32, Δt = T/200), force 1.84, 1.86
/// (the axial error, of order 2, dominates the force) but volume only 0.01, 0.45 (not yet
/// asymptotic: its differences hardly shrink, 4e-3, 4e-3, 3e-3 of the volume, so it is printed,
/// not asserted); θ alone (16 … 128), force 1.51, 1.19 and volume 0.46, 0.65; the step
/// (T/200 … T/1600 on 32×8), volume 0.92, 0.96.
#[test]
fn whirling_orbit_converges_in_mesh_and_step() {
    let g = BearingGeometry::paper(0.5);
    let whirl = OMEGA / 3.0;
    let path = |t: f64| orbit(&g, whirl, t, OMEGA);
    let steps = 200;
    let dt = TAU / whirl / steps as f64;
    let supply = Supply::MaxFilmLine { pressure_pa: 1e5 };
    let o = |n: usize, n_z: usize| FiniteOptions {
        ambient_pressure_pa: 1e5,
        ..options(n, n_z, Cavitation::MassConserving, supply)
    };
    let [(mesh_f, mesh_v), (_, step_v)] = convergence_study(&g, &path, &o, (16, 4), steps, dt);
    let theta_only: Vec<History> = (0..4)
        .map(|l| history(&g, o(16 << l, 8), &path, steps, dt, 1))
        .collect();
    let (theta_f, theta_v) = observed_orders(&theta_only);
    println!(
        "whirl: observed orders: mesh (force) {mesh_f:.2?}, mesh (volume) {mesh_v:.2?}, theta \
         only (force) {theta_f:.2?}, theta only (volume) {theta_v:.2?}, step (volume) \
         {step_v:.2?}"
    );
    assert!(mesh_f.iter().all(|&p| p > 1.5), "mesh orders {mesh_f:?}");
    assert!(theta_f.iter().all(|&p| p > 0.9), "theta orders {theta_f:?}");
    assert!(
        theta_v.iter().all(|&p| p > 0.3),
        "theta volume orders {theta_v:?}"
    );
    assert!(step_v.iter().all(|&p| p > 0.8), "step orders {step_v:?}");
}

/// Half-frequency whirl: the journal on a circle at ε = 0.5 whirling at ω/2. The gap turns at
/// ω/2 and a cavity's oil is carried at ω/2 too, so relative to the line of centres nothing
/// moves: from a uniform fill θ₀ = 0.5 (a cavity everywhere, ends at 0 Pa so nothing enters)
/// the exact film stays θ ≡ θ₀ with p ≡ 0 (the wedge and the squeeze cancel exactly,
/// 6μ(ω − 2Ω) = 0). On the fixed cells, though, the oil profile θ₀ h(θ − ωt/2) travels
/// through the mesh, which is where a first-order upwind transport converges slowly. The L1
/// error of θ after one whirl at Courant number 1 (one cell per step): measured orders 0.64,
/// 0.79, 0.89, 0.94 for n = 32 … 512, i.e. about 0.7 on practical meshes and 1 only
/// asymptotically.
#[test]
fn half_frequency_whirl_keeps_the_uniform_fill() {
    let g = BearingGeometry::paper(0.5);
    let (c, eps, fill) = (g.clearance_m, 0.5, 0.5);
    let whirl = 0.5 * OMEGA;
    let path = |t: f64| {
        let (s, co) = (whirl * t).sin_cos();
        Kinematics::new(
            [eps * c * co, eps * c * s],
            [-eps * c * whirl * s, eps * c * whirl * co],
            OMEGA,
        )
    };
    let mut errors = Vec::new();
    for n in [32, 64, 128, 256, 512] {
        let o = FiniteOptions {
            initial_fill: fill,
            ..options(n, 4, Cavitation::MassConserving, Supply::None)
        };
        let mut model = Finite::new(g, o).unwrap();
        let dt = TAU / whirl / n as f64;
        for i in 0..n {
            model.advance(&path(i as f64 * dt), dt).unwrap();
            let out = model.evaluate(&path((i + 1) as f64 * dt)).unwrap();
            assert_eq!(
                out.force_n,
                Vector2::zeros(),
                "a cavity everywhere carries no load"
            );
        }
        let fractions = model.film_fractions().unwrap();
        let error =
            fractions.iter().map(|t| (t - fill).abs()).sum::<f64>() / fractions.len() as f64;
        errors.push(error);
    }
    let orders: Vec<f64> = errors.windows(2).map(|w| (w[0] / w[1]).log2()).collect();
    println!("half-frequency whirl: L1 errors {errors:.3?}, observed orders {orders:.3?}");
    assert!(orders.iter().all(|&p| p > 0.55), "orders {orders:?}");
    assert!(orders.last().unwrap() > &0.85, "orders {orders:?}");
}

/// Bad input to the mass-conserving film: every case is an error naming the value, and a
/// refused step leaves the film content (and the last step's bookkeeping) as they were.
#[test]
fn bad_input_is_refused_by_name() {
    let g = BearingGeometry::paper(0.5);
    let c = g.clearance_m;
    let o = options(24, 6, Cavitation::MassConserving, Supply::None);
    let good = Kinematics::new([0.5 * c, 0.0], [0.0, 0.1 * c * OMEGA], OMEGA);
    let dt = 1e-4;
    let mut model = Finite::new(g, o).unwrap();
    model.advance(&good, dt).unwrap();
    let content = model.film_fractions().unwrap().to_vec();
    let message = |e: FilmError| e.to_string();

    for step in [0.0, -1e-4, f64::NAN, f64::INFINITY] {
        let error = model.advance(&good, step).unwrap_err();
        assert!(
            matches!(error, FilmError::InvalidParameter { name: "step", value, .. }
                if value.to_bits() == step.to_bits()),
            "{error:?}"
        );
        assert!(message(error).contains(&format!("step = {step}")));
    }
    let nan = f64::NAN;
    for (name, k) in [
        ("e_x", Kinematics::new([nan, 0.0], [0.0; 2], OMEGA)),
        ("e_y", Kinematics::new([0.0, nan], [0.0; 2], OMEGA)),
        ("v_x", Kinematics::new([0.0; 2], [nan, 0.0], OMEGA)),
        (
            "v_y",
            Kinematics::new([0.0; 2], [0.0, f64::INFINITY], OMEGA),
        ),
        ("omega", Kinematics::new([0.0; 2], [0.0; 2], nan)),
    ] {
        let error = model.advance(&k, dt).unwrap_err();
        assert!(
            matches!(error, FilmError::NonFiniteInput { name: n, .. } if n == name),
            "{name}: {error:?}"
        );
        assert!(message(error).contains(name));
        assert!(matches!(
            model.evaluate(&k),
            Err(FilmError::NonFiniteInput { .. })
        ));
    }
    // |e| ≥ c, and |e| < c with e + vΔt outside (the step's end must be inside too).
    for (eps, k) in [
        (1.0, Kinematics::new([c, 0.0], [0.0; 2], OMEGA)),
        (1.5, Kinematics::new([0.0, -1.5 * c], [0.0; 2], OMEGA)),
        (
            1.05,
            Kinematics::new([0.95 * c, 0.0], [0.1 * c / dt, 0.0], OMEGA),
        ),
    ] {
        let error = model.advance(&k, dt).unwrap_err();
        assert!(
            matches!(error, FilmError::FilmCollapse { eps: e } if (e - eps).abs() < 1e-12),
            "{error:?}"
        );
        assert!(message(error).contains("eps = 1"));
    }
    assert_eq!(model.film_fractions().unwrap(), content.as_slice());
    assert!(
        model.last_film_step().is_none(),
        "a refused step reports no bookkeeping"
    );
    // The model still steps after the refusals.
    model.advance(&good, dt).unwrap();

    for fill in [-0.1, 1.5, f64::NAN] {
        let o = FiniteOptions {
            initial_fill: fill,
            ..o
        };
        let error = Finite::new(g, o).unwrap_err();
        assert!(
            matches!(
                error,
                FilmError::InvalidParameter {
                    name: "initial_fill",
                    ..
                }
            ),
            "{error:?}"
        );
        assert!(message(error).contains(&format!("initial_fill = {fill}")));
    }
    for ambient in [-1.0, -1e5, f64::NAN, f64::INFINITY] {
        let o = FiniteOptions {
            ambient_pressure_pa: ambient,
            ..o
        };
        let error = Finite::new(g, o).unwrap_err();
        assert!(
            matches!(
                error,
                FilmError::InvalidParameter {
                    name: "ambient_pressure",
                    ..
                }
            ),
            "{error:?}"
        );
        assert!(message(error).contains(&format!("ambient_pressure = {ambient}")));
    }
}

/// What the mesh fixed in the bearing costs in accuracy. The mass-conserving film needs uniform
/// cells that do not turn with the line of centres (their content is never remapped); the
/// steady test above shows its fed film is the `reynolds` film on the paper mesh, so the
/// paper mesh's error is its error. Against the converged force of tests/finite_accuracy.rs
/// (320 × 96 cells graded toward h_min, itself within about 0.05 %), in rotation with the
/// line of centres at 0.7 rad (between faces), L/D 0.5, n_z = 96 so that the θ error shows:
/// the relative error times n_theta² must stay below FIXED_THETA_ERROR = 40 of
/// src/physics/finite/mesh_layout.rs, which sizes the mass-conserving adaptive mesh from it.
/// Printed beside it: the error of the turning mesh graded toward h_min (the adaptive mesh's
/// θ cells) with the same counts.
#[test]
fn fixed_mesh_accuracy() {
    let g = BearingGeometry::paper(0.5);
    let c = g.clearance_m;
    let reference = FiniteOptions {
        mesh: FiniteMesh::Uniform,
        n_theta: 320,
        n_z: 96,
        theta_grading: 0.95,
        ..FiniteOptions::default()
    };
    let force =
        |o: FiniteOptions, k: &Kinematics| Finite::new(g, o).unwrap().evaluate(k).unwrap().force_n;
    let (s, co) = 0.7_f64.sin_cos();
    let mut worst = 0.0_f64;
    for eps in [0.3, 0.5, 0.7, 0.9] {
        let k = Kinematics::new([eps * c * co, eps * c * s], [0.0; 2], OMEGA);
        let converged = force(reference, &k);
        let error = |o: FiniteOptions| (force(o, &k) - converged).norm() / converged.norm();
        let fixed = |n_theta: usize| FiniteOptions {
            n_theta,
            n_z: 96,
            ..reynolds_options(n_theta, 96, Supply::None)
        };
        let mut line = format!("eps {eps}: fixed mesh error x n_theta^2:");
        for n in [32, 64, 128] {
            let scaled = error(fixed(n)) * (n * n) as f64;
            worst = worst.max(scaled);
            line += &format!(" {scaled:.1} ({n})");
        }
        // The turning mesh graded as the adaptive one is, with the same counts.
        let graded = |n_theta: usize| FiniteOptions {
            theta_grading: 0.95,
            ..options(n_theta, 96, Cavitation::Reynolds, Supply::None)
        };
        for n in [32, 64] {
            line += &format!(
                "; {n} cells: fixed {:.2e}, turning graded {:.2e}",
                error(fixed(n)),
                error(graded(n))
            );
        }
        println!("{line}");
    }
    assert!(worst < 40.0, "worst error x n^2 {worst}");
}
