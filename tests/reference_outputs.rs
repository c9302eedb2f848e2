//! Both packaged FMUs, driven through the raw C ABI with the committed inputs
//! `tests/reference/<Model>/<Model>_in.csv`, reproduce the committed reference outputs
//! `<Model>_ref.csv` (the files `cargo xtask cross-check` ships beside the FMUs).
//!
//! How the references were made: `cargo run --release --example reference_outputs`, from the
//! physics and mechanism code directly (no FMI layer); see that file for the scenarios. So this
//! test checks the FMI layer and packaging against the plain models, and, since a reference
//! could share a bug with the model it came from, each reference is also checked here against
//! something independent of the model code:
//! * JournalBearing (dynamic short-bearing model): F by adaptive quadrature of the short-bearing
//!   pressure over the arc where it is positive (not the model's closed-form integrals), p_max
//!   by a search over that arc, eps and h_min from their definitions;
//! * SliderCrank (journal on a linear spring-damper): the work-energy balance, mechanical energy
//!   − film work = its initial value (the crank is free, so nothing else does work).

mod common;

use common::raw::{RawFmu, Records};
use common::*;
use fmi::fmi2::binding::*;
use std::path::PathBuf;

/// A cross-check CSV: the names after `time` and the rows (time first).
struct Table {
    names: Vec<String>,
    rows: Vec<Vec<f64>>,
}

impl Table {
    fn read(model: &str, suffix: &str) -> Table {
        let path = PathBuf::from(env!("CARGO_MANIFEST_DIR"))
            .join(format!("tests/reference/{model}/{model}{suffix}"));
        let text =
            std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
        let mut lines = text.lines();
        let header: Vec<String> = lines
            .next()
            .expect("a header")
            .split(',')
            .map(|n| n.trim_matches('"').to_string())
            .collect();
        assert_eq!(header[0], "time");
        let rows = lines
            .map(|line| {
                line.split(',')
                    .map(|x| x.parse().expect("a number"))
                    .collect()
            })
            .collect();
        Table {
            names: header[1..].to_vec(),
            rows,
        }
    }

    fn column(&self, name: &str) -> usize {
        1 + self
            .names
            .iter()
            .position(|n| n == name)
            .unwrap_or_else(|| panic!("column {name}"))
    }
}

/// `StopTime` and friends from `<Model>_ref.opt`.
fn option(model: &str, key: &str) -> f64 {
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join(format!("tests/reference/{model}/{model}_ref.opt"));
    let text = std::fs::read_to_string(&path).unwrap();
    text.lines()
        .find_map(|l| l.strip_prefix(&format!("{key},")))
        .unwrap_or_else(|| panic!("{key} in {}", path.display()))
        .trim()
        .parse()
        .unwrap()
}

/// An initialized instance with default parameters.
fn initialized(fmu: &RawFmu, records: &Records) -> fmi2Component {
    let c = fmu.instantiate(c"reference", records, false);
    assert!(!c.is_null());
    // SAFETY: a live instance.
    unsafe {
        assert_eq!(fmu.lib.fmi2SetupExperiment(c, 0, 0.0, 0.0, 0, 0.0), 0);
        assert_eq!(fmu.lib.fmi2EnterInitializationMode(c), 0);
        assert_eq!(fmu.lib.fmi2ExitInitializationMode(c), 0);
    }
    c
}

fn set(fmu: &RawFmu, c: fmi2Component, vrs: &[u32], values: &[f64]) {
    // SAFETY: a live instance, arrays of equal length.
    let status = unsafe {
        fmu.lib
            .fmi2SetReal(c, vrs.as_ptr(), vrs.len(), values.as_ptr())
    };
    assert_eq!(status, fmi2Status_fmi2OK);
}

fn get(fmu: &RawFmu, c: fmi2Component, vrs: &[u32]) -> Vec<f64> {
    let mut out = vec![0.0; vrs.len()];
    // SAFETY: as above.
    let status = unsafe {
        fmu.lib
            .fmi2GetReal(c, vrs.as_ptr(), vrs.len(), out.as_mut_ptr())
    };
    assert_eq!(status, fmi2Status_fmi2OK);
    out
}

/// The largest deviation of `got` from the reference column `j`, relative to that column's
/// range (how the cross-check's band measures it too).
struct Deviation {
    worst: Vec<f64>,
    range: Vec<f64>,
}

impl Deviation {
    fn new(reference: &Table) -> Self {
        let n = reference.names.len();
        let range = (1..=n)
            .map(|j| {
                let column = reference.rows.iter().map(|r| r[j]);
                let max = column.clone().fold(f64::MIN, f64::max);
                let min = column.fold(f64::MAX, f64::min);
                (max - min).max(max.abs().max(min.abs()) * 1e-12)
            })
            .collect();
        Self {
            worst: vec![0.0; n],
            range,
        }
    }

    fn add(&mut self, got: &[f64], reference_row: &[f64]) {
        for (j, (g, r)) in got.iter().zip(&reference_row[1..]).enumerate() {
            self.worst[j] = self.worst[j].max((g - r).abs() / self.range[j]);
        }
    }

    fn check(&self, model: &str, names: &[String], tolerance: f64) {
        for (name, worst) in names.iter().zip(&self.worst) {
            eprintln!("{model} {name}: largest deviation {worst:.2e} of the range");
            assert!(
                *worst <= tolerance,
                "{model} {name} deviates by {worst:e} of its range from the reference"
            );
        }
    }
}

/// Linear interpolation of the table's columns at `t_s` (the cross-check rule for inputs).
fn interpolate(table: &Table, t_s: f64) -> Vec<f64> {
    let rows = &table.rows;
    let i = rows
        .partition_point(|r| r[0] <= t_s)
        .clamp(1, rows.len() - 1);
    let (a, b) = (&rows[i - 1], &rows[i]);
    let w = ((t_s - a[0]) / (b[0] - a[0])).clamp(0.0, 1.0);
    a[1..]
        .iter()
        .zip(&b[1..])
        .map(|(x, y)| x + w * (y - x))
        .collect()
}

/// Replays `<model>_in.csv` into the packaged FMU (default parameters) as an importer does
/// (the inputs of each reference time set, then the step to it) and returns how far its
/// outputs deviate from `<model>_ref.csv`.
fn replay(model: &str) -> (Vec<String>, Deviation) {
    let fmu = RawFmu::load(&fmu_path(model)).expect("the FMU loads");
    let inputs = Table::read(model, "_in.csv");
    let reference = Table::read(model, "_ref.csv");
    assert!(reference.names.len() <= 10, "the cross-check's limit");
    let input_names: Vec<&str> = inputs.names.iter().map(String::as_str).collect();
    let output_names: Vec<&str> = reference.names.iter().map(String::as_str).collect();
    let (in_vrs, out_vrs) = (
        vrs(&fmu.import, &input_names),
        vrs(&fmu.import, &output_names),
    );
    let declared = fmu
        .model_description_xml()
        .expect("modelDescription.xml")
        .matches("causality=\"input\"")
        .count();
    assert_eq!(in_vrs.len(), declared, "{model}_in.csv has every input");
    assert_eq!(
        reference.rows.last().unwrap()[0],
        option(model, "StopTime"),
        "the reference ends at StopTime"
    );
    let records = Records::default();
    let c = initialized(&fmu, &records);
    let mut deviation = Deviation::new(&reference);
    let mut previous_t = 0.0;
    for reference_row in &reference.rows {
        let t = reference_row[0];
        set(&fmu, c, &in_vrs, &interpolate(&inputs, t));
        if t > previous_t {
            // SAFETY: a live instance.
            let status = unsafe { fmu.lib.fmi2DoStep(c, previous_t, t - previous_t, 1) };
            assert_eq!(status, fmi2Status_fmi2OK, "{model} at t = {previous_t}");
            previous_t = t;
        }
        deviation.add(&get(&fmu, c, &out_vrs), reference_row);
    }
    // SAFETY: a live instance.
    unsafe { fmu.lib.fmi2FreeInstance(c) };
    (reference.names, deviation)
}

#[test]
fn journal_bearing_reproduces_its_reference() {
    let (names, deviation) = replay(FMU);
    // The FMU runs the same model code: only rounding may differ.
    deviation.check(FMU, &names, 1e-12);
}

/// The short-bearing force of the dynamic model from its definition: the pressure
/// p(θ, z) = G(θ)(z² − L²/4)/(2h³), G = 6μω ∂θh + 12μ ∂t h, kept where it is positive
/// (G < 0) and integrated numerically; also its largest value, at z = 0.
fn short_bearing_by_quadrature(e: [f64; 2], v: [f64; 2], omega: f64) -> ([f64; 2], f64) {
    // The FMU's default bearing: the paper's, L/D = 0.5.
    let (d, l, c, mu): (f64, f64, f64, f64) = (0.020, 0.010, 20e-6, 0.0117);
    let r = 0.5 * d;
    let h = |t: f64| c - e[0] * t.cos() - e[1] * t.sin();
    // G(θ) = a sinθ + b cosθ = |(a, b)| sin(θ + δ): negative on (π − δ, 2π − δ).
    let a = 6.0 * mu * omega * e[0] - 12.0 * mu * v[1];
    let b = -6.0 * mu * omega * e[1] - 12.0 * mu * v[0];
    let g = |t: f64| a * t.sin() + b * t.cos();
    let delta = b.atan2(a);
    let (from, to) = (std::f64::consts::PI - delta, std::f64::consts::TAU - delta);
    // F = −∫∫ p n R dθ dz = (R L³/12) ∫ G n / h³ dθ over the positive arc.
    let integral = |n: fn(f64) -> f64| {
        quadrature::double_exponential::integrate(|t| g(t) * n(t) / h(t).powi(3), from, to, 1e-12)
            .integral
    };
    let k = r * l.powi(3) / 12.0;
    let force = [k * integral(f64::cos), k * integral(f64::sin)];
    // p(θ, 0) = −G L²/(8h³): dense sampling, then golden-section refinement.
    let p = |t: f64| -g(t) * l * l / (8.0 * h(t).powi(3));
    let n = 4000;
    let dt = (to - from) / n as f64;
    let best = (0..=n)
        .map(|i| from + i as f64 * dt)
        .max_by(|x, y| p(*x).total_cmp(&p(*y)))
        .unwrap();
    let (mut lo, mut hi) = (best - dt, best + dt);
    let golden = 0.5 * (5f64.sqrt() - 1.0);
    for _ in 0..100 {
        let (x1, x2) = (hi - golden * (hi - lo), lo + golden * (hi - lo));
        if p(x1) < p(x2) {
            lo = x1;
        } else {
            hi = x2;
        }
    }
    (force, p(0.5 * (lo + hi)))
}

#[test]
fn journal_bearing_reference_matches_the_short_bearing_definition() {
    let inputs = Table::read(FMU, "_in.csv");
    let reference = Table::read(FMU, "_ref.csv");
    let column = |name| reference.column(name);
    let c = 20e-6;
    let mut worst = [0.0f64; 4];
    for (row, r) in inputs.rows.iter().zip(&reference.rows) {
        let (e, v, omega) = ([row[1], row[2]], [row[3], row[4]], row[5]);
        let (force, p_max) = short_bearing_by_quadrature(e, v, omega);
        let size = force[0].hypot(force[1]);
        let eps = e[0].hypot(e[1]) / c;
        let errors = [
            (r[column("F_x")] - force[0]).abs() / size,
            (r[column("F_y")] - force[1]).abs() / size,
            (r[column("p_max")] - p_max).abs() / p_max,
            (r[column("eps")] - eps).abs() + (r[column("h_min")] - c * (1.0 - eps)).abs() / c,
        ];
        for (w, e) in worst.iter_mut().zip(errors) {
            *w = w.max(e);
        }
    }
    eprintln!("relative deviations F_x, F_y, p_max, eps + h_min: {worst:?}");
    // The quadrature is asked for 1e-12 and the search converges to rounding (measured: all
    // within 1e-14).
    assert!(worst[0] <= 1e-11 && worst[1] <= 1e-11, "{worst:?}");
    assert!(worst[2] <= 1e-11, "{worst:?}");
    assert!(worst[3] <= 1e-14, "{worst:?}");
}

#[test]
fn slider_crank_reproduces_its_reference() {
    let (names, deviation) = replay(CRANK_FMU);
    // The FMU integrates at its default tolerance (rtol 1e-6), the reference at 1e-10: over
    // 500 communication steps the global error stays below 1e-4 of each signal's range
    // (measured: at most 2e-5, in the mechanical energy, whose range is small).
    deviation.check(CRANK_FMU, &names, 1e-4);
}

#[test]
fn slider_crank_reference_balances_work_and_energy() {
    let reference = Table::read(CRANK_FMU, "_ref.csv");
    let (energy, work) = (
        reference.column("mechanical_energy"),
        reference.column("film_work"),
    );
    let initial = reference.rows[0][energy];
    let worst = reference
        .rows
        .iter()
        .map(|r| (r[energy] - r[work] - initial).abs() / initial)
        .fold(0.0, f64::max);
    eprintln!("work-energy balance: largest relative residual {worst:.2e}");
    let exchanged = reference.rows.last().unwrap()[work].abs() / initial;
    assert!(exchanged > 1e-3, "the spring-damper does exchange energy");
    assert!(worst <= 1e-8, "{worst:e}");
}
