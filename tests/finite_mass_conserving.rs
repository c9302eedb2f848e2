//! The mass-conserving (JFO / Elrod–Adams) Finite film: exact oil bookkeeping, an exact
//! transport solution, the steady Swift–Stieber limit, dynamic loads where the film has not
//! refilled, and bad input.

use lubejoint::physics::{
    BearingGeometry, Cavitation, FilmModel, FilmOutput, Finite, FiniteMesh, FiniteOptions,
    Kinematics, Supply,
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
                let next = model.evaluate(&orbit(&g, whirl, (i + 1) as f64 * dt, OMEGA)).unwrap();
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
