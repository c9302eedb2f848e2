//! What fmi2GetDirectionalDerivative costs next to a plain evaluation, on the JournalBearing
//! model behind the C ABI (no FFI, no importer): per point of a slowly moving journal,
//!
//! outputs:  every output read after new inputs (one linearised evaluation);
//! jacobian: that, plus the 17 × 5 output Jacobian column by column, as a generic master asks
//!           for it (K, C, p_max, ... by central differences: two evaluations per column);
//! domega:   that, plus dF/domega (exact: from the coefficients already evaluated), as our
//!           master asks for it every step.

use criterion::{criterion_group, criterion_main, Criterion};
use lubejoint::fmi2::{Access, CoSimModel, Experiment};
use lubejoint::fmus::journal_bearing::variables::*;
use lubejoint::fmus::JournalBearing;
use std::hint::black_box;

const OUTPUTS: [u32; 17] = [
    F_X,
    F_Y,
    EPS,
    H_MIN,
    P_MAX,
    THETA_1,
    THETA_2,
    K_XX,
    K_XY,
    K_YX,
    K_YY,
    C_XX,
    C_XY,
    C_YX,
    C_YY,
    FRICTION_TORQUE,
    POWER_LOSS,
];

fn bearing(model: i32) -> JournalBearing {
    let mut bearing = JournalBearing::default();
    bearing.set_integer(MODEL, model).unwrap();
    bearing.exit_initialization(&Experiment::default()).unwrap();
    bearing
}

/// Moves the journal a little (ε ≈ 0.57) and reads every output.
fn step(bearing: &mut JournalBearing, k: usize) {
    let inputs = [9e-6 + 1e-10 * (k % 100) as f64, -7e-6, 2e-3, -1e-3, 180.0];
    for (&vr, value) in INPUTS.iter().zip(inputs) {
        bearing.set_real(vr, value).unwrap();
    }
    bearing.prepare_get(Access::Real, &OUTPUTS);
    for vr in OUTPUTS {
        black_box(bearing.get_real(vr).unwrap());
    }
}

fn bench(crit: &mut Criterion) {
    for (name, model) in [("dynamic", MODEL_DYNAMIC), ("finite", MODEL_FINITE)] {
        let mut group = crit.benchmark_group(format!("directional_derivative/{name}"));
        let mut out = [0.0; 17];
        let mut b = bearing(model);
        let mut k = 0;
        group.bench_function("outputs", |bench| {
            bench.iter(|| {
                k += 1;
                step(&mut b, k);
            })
        });
        group.bench_function("jacobian", |bench| {
            bench.iter(|| {
                k += 1;
                step(&mut b, k);
                for &input in INPUTS {
                    b.directional_derivative(&OUTPUTS, &[input], &[1.0], &mut out)
                        .unwrap();
                    black_box(&out);
                }
            })
        });
        group.bench_function("domega", |bench| {
            bench.iter(|| {
                k += 1;
                step(&mut b, k);
                b.directional_derivative(&[F_X, F_Y], &[OMEGA], &[1.0], &mut out[..2])
                    .unwrap();
                black_box(&out);
            })
        });
        group.finish();
    }
}

criterion_group!(benches, bench);
criterion_main!(benches);
