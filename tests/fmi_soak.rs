//! Soak: 10⁶ communication steps of the JournalBearing (Dynamic model), 10⁵ with the Finite
//! model (its warm-start field travels in every FMU state) and 10⁶ of the SliderCrank, through
//! the raw C ABI with changing inputs, outputs read every step, the linearisation every 100th
//! step, and an FMU state updated, serialized, deserialized, set and freed every 100th: the
//! process's resident memory after warm-up must stay flat (within 1 MiB).
//!
//! One test in its own binary, so no other test's allocations move the resident size.

mod common;

use common::raw::{RawFmu, Records};
use common::*;
use fmi::fmi2::binding::*;
use std::time::Instant;

/// Resident set size of this process [KiB], from /proc/self/status.
fn rss_kib() -> u64 {
    let status = std::fs::read_to_string("/proc/self/status").expect("/proc/self/status");
    status
        .lines()
        .find_map(|line| line.strip_prefix("VmRSS:"))
        .and_then(|rest| rest.trim().trim_end_matches("kB").trim().parse().ok())
        .expect("VmRSS in /proc/self/status")
}

const OK: fmi2Status = fmi2Status_fmi2OK;

/// What one step of a soak does, given the step number.
struct Soak<'a> {
    fmu: &'a RawFmu,
    c: fmi2Component,
    inputs: Vec<u32>,
    outputs: Vec<u32>,
    linearization: Vec<u32>,
    values: fn(usize) -> Vec<f64>,
    h: f64,
    state: fmi2FMUstate,
}

impl Soak<'_> {
    /// Steps `range`, checking every status; returns the outputs' sum (used, so the reads are
    /// not optimised away, and checked finite).
    fn run(&mut self, range: std::ops::Range<usize>) -> f64 {
        let lib = &self.fmu.lib;
        let mut sum = 0.0;
        let mut y = vec![0.0; self.outputs.len().max(self.linearization.len())];
        for k in range {
            let u = (self.values)(k);
            // SAFETY: a live instance; arrays of the lengths passed.
            unsafe {
                let status = lib.fmi2SetReal(self.c, self.inputs.as_ptr(), u.len(), u.as_ptr());
                assert_eq!(status, OK, "step {k}: fmi2SetReal");
                let status = lib.fmi2DoStep(self.c, k as f64 * self.h, self.h, 1);
                assert_eq!(status, OK, "step {k}: fmi2DoStep");
                let n = self.outputs.len();
                let status = lib.fmi2GetReal(self.c, self.outputs.as_ptr(), n, y.as_mut_ptr());
                assert_eq!(status, OK, "step {k}: fmi2GetReal");
                sum += y[..n].iter().sum::<f64>();
                if k % 100 == 0 && !self.linearization.is_empty() {
                    let n = self.linearization.len();
                    let refs = self.linearization.as_ptr();
                    assert_eq!(lib.fmi2GetReal(self.c, refs, n, y.as_mut_ptr()), OK);
                }
                if k % 100 == 50 {
                    self.cycle_state(k);
                }
            }
        }
        assert!(sum.is_finite());
        sum
    }

    /// Update the kept state, serialize it, deserialize a copy, restore it, free the copy.
    fn cycle_state(&mut self, k: usize) {
        let lib = &self.fmu.lib;
        // SAFETY: a live instance and its own states; buffers of the sizes passed.
        unsafe {
            assert_eq!(lib.fmi2GetFMUstate(self.c, &mut self.state), OK, "step {k}");
            let mut size = 0;
            assert_eq!(
                lib.fmi2SerializedFMUstateSize(self.c, self.state, &mut size),
                OK
            );
            let mut bytes = vec![0 as fmi2Byte; size];
            let status = lib.fmi2SerializeFMUstate(self.c, self.state, bytes.as_mut_ptr(), size);
            assert_eq!(status, OK);
            let mut copy: fmi2FMUstate = std::ptr::null_mut();
            assert_eq!(
                lib.fmi2DeSerializeFMUstate(self.c, bytes.as_ptr(), size, &mut copy),
                OK
            );
            assert_eq!(lib.fmi2SetFMUstate(self.c, copy), OK);
            assert_eq!(lib.fmi2FreeFMUstate(self.c, &mut copy), OK);
        }
    }
}

fn bearing_inputs(k: usize) -> Vec<f64> {
    let angle = 1e-3 * k as f64;
    let r = 20e-6 * (0.1 + 0.8 * (1.7e-5 * k as f64).sin().abs());
    let e = [r * angle.cos(), r * angle.sin()];
    vec![e[0], e[1], -0.1 * e[1], 0.1 * e[0], 250.0]
}

fn crank_inputs(k: usize) -> Vec<f64> {
    let stiffness = 1e6 * (1.0 + 0.5 * (1e-4 * k as f64).sin());
    vec![stiffness, stiffness, 1e3, 1e3]
}

/// Runs `steps` steps after `warm_up` ones, sampling the resident size; returns
/// (RSS after warm-up, largest RSS seen, RSS at the end) in KiB.
fn soak(label: &str, mut soak: Soak, warm_up: usize, steps: usize) -> (u64, u64, u64) {
    let lib = &soak.fmu.lib;
    let started = Instant::now();
    soak.run(0..warm_up);
    let before = rss_kib();
    let mut peak = before;
    let samples = 20;
    for chunk in 0..samples {
        let from = warm_up + chunk * steps / samples;
        soak.run(from..from + steps / samples);
        peak = peak.max(rss_kib());
    }
    let after = rss_kib();
    eprintln!(
        "soak {label}: {steps} steps after {warm_up} of warm-up in {:.1} s; RSS after warm-up \
         {before} KiB, peak {peak} KiB, end {after} KiB",
        started.elapsed().as_secs_f64()
    );
    // SAFETY: the soak's live instance (its state is freed with it).
    unsafe {
        assert_eq!(lib.fmi2Terminate(soak.c), OK);
        lib.fmi2FreeInstance(soak.c);
    }
    (before, peak, after)
}

/// An initialized instance with the integer parameters `integers` set.
fn start(fmu: &RawFmu, records: &Records, integers: &[(&str, i32)]) -> fmi2Component {
    let c = fmu.instantiate(c"soak", records, false);
    assert!(!c.is_null());
    // SAFETY: a live instance; one-element arrays.
    unsafe {
        assert_eq!(fmu.lib.fmi2SetupExperiment(c, 0, 0.0, 0.0, 0, 0.0), OK);
        assert_eq!(fmu.lib.fmi2EnterInitializationMode(c), OK);
        for &(name, value) in integers {
            let vr = vr(&fmu.import, name);
            assert_eq!(fmu.lib.fmi2SetInteger(c, &vr, 1, &value), OK);
        }
        assert_eq!(fmu.lib.fmi2ExitInitializationMode(c), OK);
    }
    c
}

const MIB: u64 = 1024;

fn assert_flat(fmu: &str, (before, peak, after): (u64, u64, u64)) {
    assert!(
        peak - before < MIB && after.abs_diff(before) < MIB,
        "{fmu}: resident memory grew from {before} KiB to {peak} KiB (end {after} KiB)"
    );
}

#[test]
fn a_million_steps_keep_memory_flat() {
    let [bearing, crank] = raw_fmus();
    let records = Records::default();
    let names = |fmu: &RawFmu, names: &[&str]| vrs(&fmu.import, names);
    let bearing_soak = |c| Soak {
        fmu: &bearing,
        c,
        inputs: names(&bearing, &INPUTS),
        outputs: names(&bearing, &["F_x", "F_y", "eps", "p_max"]),
        linearization: names(&bearing, &OUTPUTS),
        values: bearing_inputs,
        h: 1e-6,
        state: std::ptr::null_mut(),
    };
    let dynamic = start(&bearing, &records, &[]);
    let label = "JournalBearing (dynamic)";
    assert_flat(label, soak(label, bearing_soak(dynamic), 50_000, 1_000_000));
    let mesh = [("model", 4), ("n_theta", 16), ("n_z", 8)];
    let finite = start(&bearing, &records, &mesh);
    let label = "JournalBearing (finite 16 x 8)";
    assert_flat(label, soak(label, bearing_soak(finite), 10_000, 100_000));

    let crank_soak = Soak {
        fmu: &crank,
        c: start(&crank, &records, &[]),
        inputs: names(&crank, &["K_xx", "K_yy", "C_xx", "C_yy"]),
        outputs: names(
            &crank,
            &["e_x", "e_y", "v_x", "v_y", "q", "mechanical_energy"],
        ),
        linearization: vec![],
        values: crank_inputs,
        h: 1e-5,
        state: std::ptr::null_mut(),
    };
    assert_flat(
        "SliderCrank",
        soak("SliderCrank", crank_soak, 50_000, 1_000_000),
    );
    assert!(
        records.lock().unwrap().is_empty(),
        "nothing went wrong, so nothing was logged"
    );
}
