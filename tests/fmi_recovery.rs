//! Recovery from failed steps and errors, through the real FMUs:
//!
//! * a film collapse in fmi2DoStep (fmi2Discard): the master restores the last good FMU
//!   states, retries with a smaller step and the run completes;
//! * the master library's own run recovers from trial steps that run into the wall;
//! * after fmi2Error an instance is reset (or set to an FMU state saved before) and reused,
//!   with exactly the results of a fresh one.

mod common;

use std::f64::consts::TAU;

use common::*;
use fmi::fmi2::import::Fmi2Import;
use fmi::fmi2::instance::{CoSimulation, Common, InstanceCS};
use fmi::fmi2::Fmi2Error;
use fmi::traits::FmiStatus;
use lubejoint_cosim::master::{run, Coupling, Slave, StepOutcome};
use lubejoint_cosim::study::{Case, ModelChoice};

const KINEMATICS: [&str; 5] = ["e_x", "e_y", "v_x", "v_y", "omega"];
const LINEARIZATION: [&str; 10] = [
    "F_x", "F_y", "K_xx", "K_xy", "K_yx", "K_yy", "C_xx", "C_xy", "C_yx", "C_yy",
];
const REFERENCES: [&str; 4] = ["e_x_ref", "e_y_ref", "v_x_ref", "v_y_ref"];

/// What a hand-written master saw over one coupled run.
#[derive(Debug, Default)]
struct Run {
    t_s: f64,
    accepted: usize,
    bearing_discards: usize,
    crank_discards: usize,
    largest_eps: f64,
    q_rad: f64,
}

/// A minimal linearised co-simulation of the slider-crank on the paper's bearing (L/D = 0.2,
/// Dynamic model) up to `t_end_s`, with communication steps of at most `h_max_s`. Before
/// every step both FMU states are saved; a step that either FMU discards is undone by
/// restoring them and retried with a quarter of the step; after an accepted step the step
/// doubles again. With large steps the mechanism overshoots into the wall (the bearing's
/// fmi2DoStep discards: film collapse) and the retries must carry the run through.
fn coupled_run(instance: &str, t_end_s: f64, h_max_s: f64) -> Run {
    let mut crank = Slave::load(&fmu_path(CRANK_FMU), &format!("{instance}-crank")).unwrap();
    let mut bearing = Slave::load(&fmu_path(FMU), &format!("{instance}-bearing")).unwrap();
    crank.enter_init(0.0, t_end_s).unwrap();
    crank.exit_init().unwrap();
    bearing.enter_init(0.0, t_end_s).unwrap();
    bearing.set_real_by_name("L", 0.2 * 0.020).unwrap();
    bearing.exit_init().unwrap();
    let crank_kinematics = crank.real_refs(&KINEMATICS).unwrap();
    let crank_linear = crank.real_refs(&LINEARIZATION).unwrap();
    let crank_references = crank.real_refs(&REFERENCES).unwrap();
    let crank_q = crank.real_refs(&["q"]).unwrap();
    let bearing_kinematics = bearing.real_refs(&KINEMATICS).unwrap();
    let bearing_linear = bearing.real_refs(&LINEARIZATION).unwrap();
    let bearing_eps = bearing.real_refs(&["eps"]).unwrap();

    let mut run = Run::default();
    let mut h = h_max_s;
    let mut kinematics = [0.0; 5];
    crank.get_reals(&crank_kinematics, &mut kinematics).unwrap();
    while run.t_s < t_end_s * (1.0 - 1e-12) {
        assert!(h > 1e-12, "the retries did not find a step: {run:?}");
        assert!(run.accepted < 100_000, "{run:?}");
        let step = h.min(t_end_s - run.t_s);
        crank.save_state().unwrap();
        bearing.save_state().unwrap();
        // The bearing's force and its linearisation at the step's start go to the mechanism.
        bearing.set_reals(&bearing_kinematics, &kinematics).unwrap();
        let mut linear = [0.0; 10];
        bearing.get_reals(&bearing_linear, &mut linear).unwrap();
        crank.set_reals(&crank_linear, &linear).unwrap();
        crank
            .set_reals(&crank_references, &kinematics[..4])
            .unwrap();
        let mut next = [0.0; 5];
        let completed = match crank.do_step(run.t_s, step).unwrap() {
            StepOutcome::Discarded => {
                run.crank_discards += 1;
                false
            }
            StepOutcome::Completed => {
                crank.get_reals(&crank_kinematics, &mut next).unwrap();
                bearing.set_reals(&bearing_kinematics, &next).unwrap();
                match bearing.do_step(run.t_s, step).unwrap() {
                    StepOutcome::Discarded => {
                        run.bearing_discards += 1;
                        false
                    }
                    StepOutcome::Completed => true,
                }
            }
        };
        if !completed {
            crank.restore_state().unwrap();
            bearing.restore_state().unwrap();
            h = step / 4.0;
            continue;
        }
        let mut eps = [0.0];
        bearing.get_reals(&bearing_eps, &mut eps).unwrap();
        run.largest_eps = run.largest_eps.max(eps[0]);
        kinematics = next;
        run.t_s += step;
        run.accepted += 1;
        h = (2.0 * step).min(h_max_s);
    }
    let mut q = [0.0];
    crank.get_reals(&crank_q, &mut q).unwrap();
    run.q_rad = q[0];
    crank.terminate().unwrap();
    bearing.terminate().unwrap();
    run
}

#[test]
fn a_collapse_is_undone_and_smaller_steps_complete_the_run() {
    host_log::install();
    // One crank revolution at the nominal 250 rad/s.
    let t_end_s = TAU / 250.0;
    let coarse = coupled_run("coarse", t_end_s, 1e-3);
    assert!(
        coarse.bearing_discards >= 1,
        "1 ms steps must run the journal into the wall: {coarse:?}"
    );
    let collapses = host_log::records_of("coarse-bearing")
        .into_iter()
        .filter(|(_, _, text)| text.contains("fmi2DoStep") && text.contains("film collapse"))
        .count();
    assert_eq!(collapses, coarse.bearing_discards, "every discard said why");
    assert!((coarse.t_s - t_end_s).abs() < 1e-12, "{coarse:?}");
    assert!(coarse.largest_eps < 1.0, "{coarse:?}");
    // The recovered run went round like one that never collapsed (0.1 ms steps).
    let fine = coupled_run("fine", t_end_s, 1e-4);
    assert_eq!(fine.bearing_discards, 0, "{fine:?}");
    assert!(
        (coarse.q_rad - fine.q_rad).abs() < 0.01 * TAU,
        "{coarse:?} vs {fine:?}"
    );
    eprintln!("recovery: {coarse:?}; reference {fine:?}");
}

#[test]
fn the_master_run_recovers_from_trial_steps_into_the_wall() {
    host_log::install();
    let mut case = Case::paper(ModelChoice::Dynamic, 0.2);
    case.revolutions = 1.0;
    let coupling = Coupling::Linearized {
        rtol: 1e-3,
        atol_n: 1e-3,
        initial_step_s: 1e-3,
        min_step_s: 1e-12,
        max_step_s: 1e-3,
    };
    let result = run(&case.cosimulation_setup(coupling), &mut |_| {}).unwrap();
    // The trial steps that ended past the clearance: the master saw |e| >= c, restored both
    // FMU states and went on with a smaller step, without asking the bearing for a force it
    // cannot have (so the bearing logged no error).
    let collapses = result.stats.collapsed_trials;
    assert!(
        collapses >= 1,
        "no trial step collapsed: {:?}",
        result.stats
    );
    assert!(
        result.stats.rejected_steps >= collapses,
        "{:?}",
        result.stats
    );
    let bearing_errors = host_log::records_of("bearing")
        .into_iter()
        .filter(|(level, _, _)| *level == log::Level::Error)
        .count();
    assert_eq!(
        bearing_errors, 0,
        "the bearing was asked about a collapsed film"
    );
    let last = result.samples.last().unwrap();
    assert!((last.q_rad - TAU).abs() < 1e-6, "{last:?}");
    assert!(result
        .samples
        .iter()
        .all(|p| p.eps < 1.0 && p.force_n.iter().all(|f| f.is_finite())));
    eprintln!(
        "master: {collapses} collapsed trial steps, {:?}",
        result.stats
    );
}

/// Steps `steps` of `h` (step k from k·h), with every output read after each.
fn trace(fmu: &mut InstanceCS, outputs: &[u32], steps: std::ops::Range<usize>, h: f64) -> Vec<u64> {
    let mut bits = Vec::new();
    for k in steps {
        fmu.do_step(k as f64 * h, h, true).unwrap();
        let y = get_reals(fmu, outputs).unwrap();
        bits.extend(y.iter().map(|v| v.to_bits()));
    }
    bits
}

/// Puts an initialized instance's inputs to a working point (the same every time).
type Prepare = fn(&Fmi2Import, &mut InstanceCS);

fn bearing_point(import: &Fmi2Import, fmu: &mut InstanceCS) {
    let inputs = vrs(import, &INPUTS);
    let point = [1.2e-5, -4e-6, 1e-3, 2e-3, 200.0];
    Common::set_real(fmu, &inputs, &point).unwrap();
}

fn crank_point(import: &Fmi2Import, fmu: &mut InstanceCS) {
    let linear = vrs(import, &["K_xx", "K_yy", "C_xx", "C_yy"]);
    Common::set_real(fmu, &linear, &[2e6, 2e6, 1e3, 1e3]).unwrap();
}

/// After fmi2Error (a step at the wrong time) the instance is in the Error state: it
/// refuses to step but can be read. Reset and initialized again it runs exactly like a
/// fresh instance; set to a state saved before the error it continues exactly as before.
fn error_then_reuse(import: &Fmi2Import, outputs: &[&str], prepare: Prepare) {
    let outputs = vrs(import, outputs);
    let h = 1e-5;
    let mut fresh = initialized(import, "fresh");
    prepare(import, &mut fresh);
    let expected = trace(&mut fresh, &outputs, 0..400, h);

    let mut fmu = initialized(import, "reused");
    prepare(import, &mut fmu);
    let first_half = trace(&mut fmu, &outputs, 0..200, h);
    assert!(first_half == expected[..first_half.len()]);
    let saved = fmu.get_fmu_state().unwrap();
    let t = 200.0 * h;
    assert!(matches!(
        fmu.do_step(t + 1.0, h, true),
        Err(Fmi2Error::Error)
    ));
    assert!(
        matches!(fmu.do_step(t, h, true), Err(Fmi2Error::Error)),
        "no step from the Error state"
    );
    assert!(
        get_reals(&mut fmu, &outputs).is_ok(),
        "readable for debugging"
    );

    // Back to the saved state: the second half is the fresh run's.
    fmu.set_fmu_state(&saved).ok().unwrap();
    let second_half = trace(&mut fmu, &outputs, 200..400, h);
    assert!(
        second_half == expected[first_half.len()..],
        "restored run differs"
    );

    // Error again, then fmi2Reset and a new initialization: a fresh instance's run.
    assert!(matches!(
        fmu.do_step(f64::NAN, h, true),
        Err(Fmi2Error::Error)
    ));
    Common::reset(&mut fmu).unwrap();
    Common::setup_experiment(&mut fmu, None, 0.0, None).unwrap();
    Common::enter_initialization_mode(&mut fmu).unwrap();
    Common::exit_initialization_mode(&mut fmu).unwrap();
    prepare(import, &mut fmu);
    assert!(
        trace(&mut fmu, &outputs, 0..400, h) == expected,
        "reset run differs"
    );
}

#[test]
fn after_an_error_the_journal_bearing_is_reset_or_restored_and_reused() {
    let import = import();
    error_then_reuse(&import, &OUTPUTS, bearing_point);
}

#[test]
fn after_an_error_the_slider_crank_is_reset_or_restored_and_reused() {
    let path = fmu_path(CRANK_FMU);
    let import: Fmi2Import = fmi::import::from_path(path).unwrap();
    let outputs = [
        "e_x",
        "e_y",
        "v_x",
        "v_y",
        "q",
        "q_dot",
        "mechanical_energy",
    ];
    error_then_reuse(&import, &outputs, crank_point);
}
