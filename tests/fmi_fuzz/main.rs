//! Property test of both FMUs' C ABI: random call sequences with random and hostile arguments,
//! each call checked against a reference model of the FMI 2.0 co-simulation state machine
//! (standard section 4.2.4; the layer's reading of it is in src/fmi2/instance.rs).
//!
//! The sequences mix two live instances (either FMU, made through either packaged binary), a
//! NULL component and a component pointing at zeroed memory. Arguments include calls in the
//! wrong state, NULL pointers where the standard allows them (zero-length arrays, a NULL
//! FMU state to free) and where it does not, unknown and wrong-type value references, NaN,
//! ±Inf, huge, negative and zero step sizes and inputs, eccentricities beyond the clearance,
//! bad and unknown parameters, FMU states of another instance, serialized states that are
//! truncated, bit-flipped, of the other FMU or plain garbage.
//!
//! Every call must return a valid fmi2Status, exactly the one the reference predicts where it
//! is determined (state-machine errors, argument checks, film collapse) and one of the possible
//! ones where it depends on the physics; values read back must be what was set (or restored)
//! and finite; an error, discard or warning must be logged (under a declared category, with a
//! "%s" format) unless the master switched that category off; nothing may panic, abort or
//! take longer than `LUBEJOINT_FUZZ_CALL_TIMEOUT_S` (default 20 s; a watchdog ends the
//! process with the call sequence when one does).
//!
//! Budget: `LUBEJOINT_FUZZ_CASES` sequences (default 10000, about 7 s in release: what
//! `cargo xtask test` runs) of up to `LUBEJOINT_FUZZ_OPS` random calls (default 48) after a
//! prologue that makes an instance in each slot; `LUBEJOINT_FUZZ_SEED` fixes the seed (else a
//! random one is printed, with the statistics); `LUBEJOINT_FUZZ_PHASES=1` also prints how often
//! each function was called in each state. A longer run:
//!
//! ```sh
//! LUBEJOINT_FUZZ_CASES=300000 cargo test --release --test fmi_fuzz -- --nocapture
//! ```

#[path = "../common/mod.rs"]
mod common;

mod call;
mod checks;
mod exec;
mod ops;
mod reference;
mod tables;

use checks::*;
use exec::*;
use ops::*;
use reference::*;
use tables::*;

use common::raw::{callbacks, status_name, RawFmu, Records};
use fmi::fmi2::binding::*;
use fmi::traits::FmiImport;
use proptest::collection::vec;
use proptest::prelude::*;
use proptest::test_runner::{Config, RngSeed, TestCaseError, TestRunner};
use std::collections::HashMap;
use std::ffi::{c_char, CString};
use std::sync::{Mutex, OnceLock};
use std::time::{Duration, Instant};

fn env<T: std::str::FromStr>(name: &str, default: T) -> T {
    std::env::var(name)
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(default)
}

#[test]
fn random_call_sequences_follow_the_fmi2_state_machine() {
    let fmus = common::raw_fmus();
    let tables = [0, 1].map(|i| {
        Table::parse(
            &fmus[i]
                .model_description_xml()
                .expect("readable modelDescription.xml"),
        )
    });
    let world = World { fmus, tables };
    let cases: u32 = env("LUBEJOINT_FUZZ_CASES", 10_000);
    let max_ops: usize = env("LUBEJOINT_FUZZ_OPS", 48);
    let seed: u64 = env("LUBEJOINT_FUZZ_SEED", {
        let now = std::time::SystemTime::now();
        now.duration_since(std::time::UNIX_EPOCH)
            .unwrap()
            .as_nanos() as u64
    });
    start_watchdog(Duration::from_secs(env(
        "LUBEJOINT_FUZZ_CALL_TIMEOUT_S",
        20,
    )));
    *STATS.lock().unwrap() = Some(Stats::default());
    let config = Config {
        cases,
        failure_persistence: None,
        rng_seed: RngSeed::Fixed(seed),
        max_shrink_iters: 2000,
        ..Config::default()
    };
    let started = Instant::now();
    let mut runner = TestRunner::new(config);
    let result = runner.run(&sequence(max_ops), |steps| {
        if let Some(stats) = STATS.lock().unwrap().as_mut() {
            stats.sequences += 1;
        }
        Exec::new(&world).run(&steps).map_err(TestCaseError::fail)
    });
    let elapsed = started.elapsed();
    let stats = STATS.lock().unwrap().take().unwrap();
    let mut functions: Vec<_> = stats.functions.iter().collect();
    functions.sort();
    eprintln!(
        "fmi_fuzz: seed {seed}: {} sequences ({cases} cases of a prologue and up to {max_ops} \
         random operations; more while shrinking), {} fmi2 calls in {:.1} s; statuses OK {} \
         Warning {} Discard {} Error {} Fatal {} other {}",
        stats.sequences,
        stats.calls,
        elapsed.as_secs_f64(),
        stats.statuses[0],
        stats.statuses[1],
        stats.statuses[2],
        stats.statuses[3],
        stats.statuses[4],
        stats.statuses[5],
    );
    eprintln!("fmi_fuzz: calls per function {functions:?}");
    eprintln!(
        "fmi_fuzz: bit-flipped serialized states accepted {}, refused {}",
        stats.flipped[0], stats.flipped[1]
    );
    if std::env::var_os("LUBEJOINT_FUZZ_PHASES").is_some() {
        let mut phases: Vec<_> = stats.phases.iter().collect();
        phases.sort();
        eprintln!("fmi_fuzz: calls per (function, phase before) {phases:?}");
    }
    if let Err(e) = result {
        panic!("seed {seed} (LUBEJOINT_FUZZ_SEED={seed} reproduces it): {e}");
    }
}

/// Every single-bit flip of a serialized FMU state (of each FMU, and of the bearing with the
/// finite model's warm start and with the rectangle rule; taken right after initialization
/// and after 20 steps) is either refused by
/// fmi2DeSerializeFMUstate or gives a state that, once set, answers a read of every output
/// and a step with a valid status other than fmi2Fatal, without a panic and within the
/// watchdog's limit.
#[test]
fn every_bit_flip_of_a_serialized_state_is_refused_or_harmless() {
    let fmus = common::raw_fmus();
    start_watchdog(Duration::from_secs(env(
        "LUBEJOINT_FUZZ_CALL_TIMEOUT_S",
        20,
    )));
    let configurations: [(usize, &[(&str, i32)]); 5] = [
        (BEARING, &[]),
        (BEARING, &[("model", 4), ("n_theta", 12), ("n_z", 6)]),
        (
            BEARING,
            &[
                ("model", 4),
                ("n_theta", 12),
                ("n_z", 6),
                ("supply", 3),
                ("groove_count", 3),
            ],
        ),
        (BEARING, &[("quadrature", 2), ("quadrature_points", 50)]),
        (1, &[]),
    ];
    let cases = configurations
        .iter()
        .flat_map(|&(which, integers)| [0, 20].map(|steps| (which, integers, steps)));
    for (which, integers, steps) in cases {
        let fmu = &fmus[which];
        let table = Table::parse(
            &fmu.model_description_xml()
                .expect("readable modelDescription.xml"),
        );
        let outputs: Vec<u32> = table
            .of(Ty::Real)
            .filter(|v| v.causality == Causality::Output)
            .map(|v| v.vr)
            .collect();
        let inputs: Vec<u32> = table
            .of(Ty::Real)
            .filter(|v| v.causality == Causality::Input)
            .map(|v| v.vr)
            .collect();
        let records = Records::default();
        let c = fmu.instantiate(c"flips", &records, false);
        assert!(!c.is_null());
        let lib = &fmu.lib;
        let h = 1e-5;
        let (mut accepted, mut refused, mut size) = (0, 0, 0);
        // SAFETY: a live instance and its own states; arrays of the lengths passed.
        unsafe {
            assert_eq!(lib.fmi2SetupExperiment(c, 0, 0.0, 0.0, 0, 0.0), OK);
            assert_eq!(lib.fmi2EnterInitializationMode(c), OK);
            for &(name, value) in integers {
                let vr = table.vr(name);
                assert_eq!(lib.fmi2SetInteger(c, &vr, 1, &value), OK);
            }
            assert_eq!(lib.fmi2ExitInitializationMode(c), OK);
            // A working point: e at half the clearance for the bearing, a stiff joint for
            // the mechanism (the first inputs are F_x, F_y, K_xx, ...).
            let point: Vec<f64> = (0..inputs.len())
                .map(|i| match (which, i) {
                    (BEARING, 0) => 1e-5,
                    (BEARING, 1) => -3e-6,
                    (BEARING, 4) => 200.0,
                    (BEARING, _) => 1e-4,
                    (_, 2 | 5) => 1e6,
                    (_, 6 | 9) => 1e3,
                    _ => 0.0,
                })
                .collect();
            assert_eq!(
                lib.fmi2SetReal(c, inputs.as_ptr(), inputs.len(), point.as_ptr()),
                OK
            );
            for k in 0..steps {
                assert_eq!(lib.fmi2DoStep(c, k as f64 * h, h, 1), OK);
            }
            let mut good: fmi2FMUstate = std::ptr::null_mut();
            assert_eq!(lib.fmi2GetFMUstate(c, &mut good), OK);
            assert_eq!(lib.fmi2SerializedFMUstateSize(c, good, &mut size), OK);
            let mut bytes = vec![0 as fmi2Byte; size];
            assert_eq!(
                lib.fmi2SerializeFMUstate(c, good, bytes.as_mut_ptr(), size),
                OK
            );
            let mut y = vec![0.0; outputs.len()];
            for bit in 0..8 * size {
                *RUNNING.lock().unwrap() = Some((
                    Instant::now(),
                    format!(
                        "{} {integers:?} after {steps} steps: bit {bit} flipped",
                        fmu.identifier
                    ),
                ));
                let mut flipped = bytes.clone();
                flipped[bit / 8] ^= 1 << (bit % 8);
                let mut state: fmi2FMUstate = std::ptr::null_mut();
                let status = lib.fmi2DeSerializeFMUstate(c, flipped.as_ptr(), size, &mut state);
                if status == OK {
                    accepted += 1;
                    assert_eq!(lib.fmi2SetFMUstate(c, state), OK, "bit {bit}");
                    let n = outputs.len();
                    let statuses = [
                        lib.fmi2GetReal(c, outputs.as_ptr(), n, y.as_mut_ptr()),
                        lib.fmi2DoStep(c, steps as f64 * h, 1e-9, 1),
                        lib.fmi2GetReal(c, outputs.as_ptr(), n, y.as_mut_ptr()),
                    ];
                    assert!(
                        statuses.iter().all(|&s| s < FATAL_STATUS),
                        "bit {bit}: {statuses:?}"
                    );
                    assert_eq!(lib.fmi2FreeFMUstate(c, &mut state), OK);
                } else {
                    assert_eq!(status, ERROR_STATUS, "bit {bit}");
                    refused += 1;
                }
                assert_eq!(lib.fmi2SetFMUstate(c, good), OK, "bit {bit}");
                let mut records = records.lock().unwrap();
                for record in records.iter() {
                    if let Err(message) = check_record(record) {
                        panic!("{} {integers:?}, bit {bit}: {message}", fmu.identifier);
                    }
                }
                records.clear();
            }
            *RUNNING.lock().unwrap() = None;
            lib.fmi2FreeInstance(c);
        }
        eprintln!(
            "bit flips of a {size}-byte {} {integers:?} state after {steps} steps: {accepted} \
             accepted and harmless, {refused} refused",
            fmu.identifier
        );
    }
}
