//! The zero-order hold's stability limit through the real FMUs: the limit estimated from the
//! linearised run (2 Re μ/|μ|² over the eigenvalues of G C) against the onset of step-to-step
//! force oscillation the hold shows beyond it, the measured limits of docs/theory.md, `cosim
//! run` refusing a step above it, and the hold reading K and C only when they are recorded.
//! Needs fmu-build/*.fmu packaged from the current source (`cargo xtask fmu`).

mod support;

use std::process::Command;

use lubejoint_cosim::case_file::{self, paper_case_text, FilmModelName};
use lubejoint_cosim::master::Coupling;
use lubejoint_cosim::study::zoh_stability::{settle_zoh_step, zoh_step_limit};
use lubejoint_cosim::study::{run_case, Case, CaseCoupling};

use support::{fmu, root, scratch};

fn paper(ld: f64, sets: &[&str]) -> Case {
    let mut overrides: Vec<String> = sets.iter().map(|s| s.to_string()).collect();
    for (key, id) in [
        ("bearing_fmu", "JournalBearing"),
        ("crank_fmu", "SliderCrank"),
    ] {
        overrides.push(format!("run.{key}={:?}", fmu(id).display().to_string()));
    }
    case_file::parse(&paper_case_text(FilmModelName::Dynamic, ld), &overrides)
        .unwrap()
        .1
}

fn zoh(case: &Case, step_s: f64) -> Case {
    Case {
        coupling: CaseCoupling::Fmi(Coupling::ZeroOrderHold { step_s }),
        ..case.clone()
    }
}

#[test]
fn the_limit_is_where_the_held_force_starts_to_oscillate() {
    // docs/theory.md section 4 measured the hold's limit on the paper's case by the force
    // reversing from step to step: about 5e-8 s at L/D 0.5 and 1e-8 s at L/D 0.2.
    let mut limits = Vec::new();
    for (ld, measured_s) in [(0.5, 5e-8), (0.2, 1e-8)] {
        let limit = zoh_step_limit(&paper(ld, &["run.revolutions=1"])).unwrap();
        println!("L/D {ld}: {limit:?}");
        assert!(
            (0.5..=2.0).contains(&(limit.step_limit_s / measured_s)),
            "L/D {ld}: limit {} s, measured {measured_s} s",
            limit.step_limit_s
        );
        limits.push(limit);
    }
    // Over the first thin film of L/D 0.5 (the limit is set there, 0.78 revolutions in): a smooth
    // solution reverses its force increment only at the extrema of F, an unstable hold at
    // nearly every step while the film is thin.
    let case = paper(0.5, &["run.revolutions=0.8"]);
    let limit_s = limits[0].step_limit_s;
    let below = run_case(&zoh(&case, 0.7 * limit_s), &mut |_| {}).unwrap();
    let above = run_case(&zoh(&case, 2.0 * limit_s), &mut |_| {}).unwrap();
    let (below_reversals, above_reversals) = (
        below.force_reversals.unwrap(),
        above.force_reversals.unwrap(),
    );
    println!(
        "reversals: {below_reversals} of {} steps at 0.7 x the limit, {above_reversals} of {} at 2 x",
        below.steps, above.steps
    );
    assert!(below_reversals < 20, "{below_reversals} below the limit");
    assert!(
        above_reversals > 1000,
        "{above_reversals} above the limit: the hold should oscillate"
    );
}

#[test]
fn the_hold_records_k_and_c_only_when_asked() {
    let case = paper(0.5, &["run.revolutions=0.05"]);
    let plain = run_case(&zoh(&case, 3e-8), &mut |_| {}).unwrap();
    assert!(plain
        .samples
        .iter()
        .all(|p| p.film.stiffness_n_m.norm() == 0.0 && p.film.damping_n_s_m.norm() == 0.0));
    let asked = Case {
        output_stiffness: true,
        ..zoh(&case, 3e-8)
    };
    let recorded = run_case(&asked, &mut |_| {}).unwrap();
    // Past the start (a centred journal) the film has stiffness and damping.
    let last = recorded.samples.last().unwrap();
    assert!(last.film.stiffness_n_m.norm() > 0.0 && last.film.damping_n_s_m.norm() > 0.0);
    // The same trajectory: K and C are read after the force, never fed back.
    assert_eq!(plain.samples.len(), recorded.samples.len());
    for (a, b) in plain.samples.iter().zip(&recorded.samples) {
        assert_eq!((a.e_m, a.force_n), (b.e_m, b.force_n));
    }
}

#[test]
fn settling_the_step_keeps_a_stable_one_and_halves_the_limit_without_one() {
    let case = paper(0.5, &["run.revolutions=0.3", "run.coupling=zoh"]);
    let mut chosen = case.clone();
    let limit = settle_zoh_step(&mut chosen, None, false).unwrap().unwrap();
    assert_eq!(
        chosen.coupling,
        CaseCoupling::Fmi(Coupling::ZeroOrderHold {
            step_s: 0.5 * limit.step_limit_s
        })
    );
    let mut kept = case.clone();
    settle_zoh_step(&mut kept, Some(0.9 * limit.step_limit_s), false).unwrap();
    assert_eq!(
        kept.coupling,
        CaseCoupling::Fmi(Coupling::ZeroOrderHold {
            step_s: 0.9 * limit.step_limit_s
        })
    );
    let mut refused = case.clone();
    let message = settle_zoh_step(&mut refused, Some(1.1 * limit.step_limit_s), false).unwrap_err();
    assert!(message.contains("stability limit"), "{message}");
    // Unless asked to run it anyway.
    let mut allowed = case.clone();
    settle_zoh_step(&mut allowed, Some(1.1 * limit.step_limit_s), true).unwrap();
    assert_eq!(
        allowed.coupling,
        CaseCoupling::Fmi(Coupling::ZeroOrderHold {
            step_s: 1.1 * limit.step_limit_s
        })
    );
    // A linearised case is left alone.
    let mut linearized = paper(0.5, &["run.revolutions=0.3"]);
    assert_eq!(
        settle_zoh_step(&mut linearized, Some(1.0), false).unwrap(),
        None
    );
}

#[test]
fn cosim_run_refuses_a_step_above_the_limit_before_it_runs() {
    let dir = scratch("zoh_refused");
    let out = dir.join("run.csv");
    let run = Command::new(env!("CARGO_BIN_EXE_cosim"))
        .arg("run")
        .arg("--case")
        .arg(root().join("examples/cases/paper_dynamic_ld0.5.toml"))
        .arg("--bearing-fmu")
        .arg(fmu("JournalBearing"))
        .arg("--crank-fmu")
        .arg(fmu("SliderCrank"))
        .args(["--set", "run.coupling=zoh", "--set", "run.step=1e-6"])
        .arg("--out")
        .arg(&out)
        .output()
        .unwrap();
    assert!(!run.status.success());
    let stderr = String::from_utf8_lossy(&run.stderr);
    for part in [
        "run.step = 1e-6 s",
        "stability limit",
        "explicit Euler",
        "linearized",
    ] {
        assert!(
            stderr.contains(part),
            "{stderr:?} does not mention {part:?}"
        );
    }
    assert!(!out.exists());
    assert!(!out.with_extension("summary.json").exists());
}
