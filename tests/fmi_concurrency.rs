//! N instances of each FMU stepped concurrently from N threads (all 2N at once, started
//! together by a barrier) give bit for bit the results of the same runs one after another:
//! instances share no mutable state and a thread's results do not depend on the others.

mod common;

use common::*;
use fmi::fmi2::import::Fmi2Import;
use fmi::fmi2::instance::{CoSimulation, Common, InstanceCS};
use std::sync::Barrier;

/// Instances (and threads) per FMU.
const N: usize = 8;
const BEARING_STEPS: usize = 5000;
const CRANK_STEPS: usize = 10_000;

const CRANK_OUTPUTS: [&str; 14] = [
    "e_x",
    "e_y",
    "v_x",
    "v_y",
    "omega",
    "q",
    "q_dot",
    "A",
    "A_dot",
    "X",
    "X_dot",
    "crank_torque",
    "mechanical_energy",
    "film_work",
];

/// Every output after every step, as bits.
type Trace = Vec<u64>;

fn initialized_with(
    import: &Fmi2Import,
    name: &str,
    reals: &[(&str, f64)],
    integers: &[(&str, i32)],
) -> InstanceCS {
    let mut fmu = in_initialization(import, name);
    for &(variable, value) in reals {
        Common::set_real(&mut fmu, &[vr(import, variable)], &[value]).unwrap();
    }
    for &(variable, value) in integers {
        Common::set_integer(&mut fmu, &[vr(import, variable)], &[value]).unwrap();
    }
    Common::exit_initialization_mode(&mut fmu).unwrap();
    fmu
}

/// Run `k` of the bearing: film model k % 4 (the finite one on a small mesh), its own length
/// and an orbit of its own, every output read after every step.
fn bearing_run(import: &Fmi2Import, k: usize, start: &Barrier) -> Trace {
    let model = 1 + (k % 4) as i32;
    let length = 0.004 + 0.001 * k as f64;
    let mut fmu = initialized_with(
        import,
        &format!("bearing{k}"),
        &[("L", length)],
        &[("model", model), ("n_theta", 24), ("n_z", 8)],
    );
    let (inputs, outputs) = (vrs(import, &INPUTS), vrs(import, &OUTPUTS));
    let (h, c) = (1e-5, 20e-6);
    let mut trace = Vec::with_capacity(BEARING_STEPS * OUTPUTS.len());
    start.wait();
    for step in 0..BEARING_STEPS {
        let angle = 0.01 * step as f64 + k as f64;
        let radius = c * (0.1 + 0.8 * (0.003 * step as f64 + 0.2 * k as f64).sin().abs());
        let e = [radius * angle.cos(), radius * angle.sin()];
        let values = [
            e[0],
            e[1],
            -0.02 * e[1],
            0.02 * e[0],
            150.0 + 10.0 * k as f64,
        ];
        Common::set_real(&mut fmu, &inputs, &values).unwrap();
        fmu.do_step(step as f64 * h, h, true).unwrap();
        let y = get_reals(&mut fmu, &outputs).unwrap();
        trace.extend(y.iter().map(|v| v.to_bits()));
    }
    trace
}

/// Run `k` of the mechanism: its own initial crank speed and a stiff spring-damper joint.
fn crank_run(import: &Fmi2Import, k: usize, start: &Barrier) -> Trace {
    let mut fmu = initialized_with(
        import,
        &format!("crank{k}"),
        &[("crank_speed_0", 200.0 + 10.0 * k as f64)],
        &[("gravity_direction", 1 + (k % 3) as i32)],
    );
    let linear = vrs(import, &["K_xx", "K_yy", "C_xx", "C_yy"]);
    let stiffness = 1e6 * (1.0 + k as f64);
    Common::set_real(&mut fmu, &linear, &[stiffness, stiffness, 1e3, 1e3]).unwrap();
    let outputs = vrs(import, &CRANK_OUTPUTS);
    let h = 1e-5;
    let mut trace = Vec::with_capacity(CRANK_STEPS * CRANK_OUTPUTS.len());
    start.wait();
    for step in 0..CRANK_STEPS {
        fmu.do_step(step as f64 * h, h, true).unwrap();
        let y = get_reals(&mut fmu, &outputs).unwrap();
        trace.extend(y.iter().map(|v| v.to_bits()));
    }
    trace
}

#[test]
fn concurrent_instances_give_exactly_the_sequential_results() {
    let (bearing, crank_path) = (import(), fmu_path(CRANK_FMU));
    let crank: Fmi2Import = fmi::import::from_path(crank_path).unwrap();
    let alone = Barrier::new(1);
    let sequential: Vec<(Trace, Trace)> = (0..N)
        .map(|k| {
            (
                bearing_run(&bearing, k, &alone),
                crank_run(&crank, k, &alone),
            )
        })
        .collect();
    // The runs differ from each other, so a mix-up between instances would show.
    for k in 1..N {
        assert_ne!(sequential[k].0, sequential[0].0, "bearing run {k}");
        assert_ne!(sequential[k].1, sequential[0].1, "crank run {k}");
    }
    for round in 0..2 {
        let start = Barrier::new(2 * N);
        let concurrent: Vec<(Trace, Trace)> = std::thread::scope(|scope| {
            let (bearing, crank, start) = (&bearing, &crank, &start);
            let bearings: Vec<_> = (0..N)
                .map(|k| scope.spawn(move || bearing_run(bearing, k, start)))
                .collect();
            let cranks: Vec<_> = (0..N)
                .map(|k| scope.spawn(move || crank_run(crank, k, start)))
                .collect();
            bearings
                .into_iter()
                .zip(cranks)
                .map(|(b, c)| (b.join().unwrap(), c.join().unwrap()))
                .collect()
        });
        for (k, (got, want)) in concurrent.iter().zip(&sequential).enumerate() {
            assert!(got.0 == want.0, "round {round}: bearing run {k} differs");
            assert!(got.1 == want.1, "round {round}: crank run {k} differs");
        }
    }
}
