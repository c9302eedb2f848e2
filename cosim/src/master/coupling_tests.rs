//! The linearised coupling with the real FMUs (fmu-build/, from `cargo xtask fmu` on the
//! current source): failed bearing outputs in trial steps are redone smaller, a persistent
//! failure ends the run at min_step_s with the bearing's reason, and steps forced through at
//! min_step_s are counted.
//! Faults are injected by handing the real bearing FMU a journal at the clearance, so it
//! answers fmi2Error from its own fmi2GetReal and goes into its Error state.

use super::*;
use crate::master::{load, CommunicationPoint, MasterError};
use crate::study::{Case, ModelChoice};
use std::path::PathBuf;

#[path = "../../../xtask/src/source_stamp.rs"]
mod source_stamp;

/// `fmu-build/<id>.fmu` of the workspace. Panics, so the test fails, when fmu-build/ is
/// missing or was not packaged from the current source (`cargo xtask fmu` builds it).
fn fmu(identifier: &str) -> PathBuf {
    let root = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("..");
    if let Err(message) = source_stamp::check_fresh(&root) {
        panic!("{message}");
    }
    root.join(format!("fmu-build/{identifier}.fmu"))
}

struct Run {
    result: Result<(), MasterError>,
    stats: CouplingStats,
    points: Vec<CommunicationPoint>,
    /// (t, inputs the bearing held) at each of its fmi2DoStep calls.
    bearing_steps: Vec<(f64, [f64; 5])>,
}

/// The paper's dynamic bearing at L/D = 0.5 over a quarter revolution, linearised coupling
/// `coupling`, with `fault` deciding which trial steps (t, h) fail in the bearing.
fn coupled(coupling: Coupling, fault: Option<Box<dyn FnMut(f64, f64) -> bool>>) -> Run {
    let mut case = Case::paper(ModelChoice::Dynamic, 0.5);
    case.revolutions = 0.25;
    case.bearing_fmu = fmu("JournalBearing");
    case.crank_fmu = fmu("SliderCrank");
    let setup = case.cosimulation_setup(coupling);
    let end_s = setup.end_time_s;
    let mut crank = load(&setup.crank_fmu, "crank", &setup.crank_parameters, end_s).unwrap();
    let mut bearing = load(
        &setup.bearing_fmu,
        "bearing",
        &setup.bearing_parameters,
        end_s,
    )
    .unwrap();
    let mut coupler = Coupler::new(&mut bearing, &mut crank, &coupling).unwrap();
    coupler.fault = fault;
    let Coupling::Linearized {
        rtol,
        atol_n,
        initial_step_s,
        min_step_s,
        max_step_s,
    } = coupling
    else {
        unreachable!("linearized only")
    };
    let mut points = Vec::new();
    let result = coupler.run_linearized(
        end_s,
        setup.end_crank_angle_rad,
        rtol,
        atol_n,
        initial_step_s,
        min_step_s,
        max_step_s,
        &mut |p| points.push(p),
    );
    Run {
        result,
        stats: coupler.stats,
        bearing_steps: coupler.bearing_steps,
        points,
    }
}

/// (q, e_x, e_y) at `t_s`, linearly interpolated between communication points.
fn at(points: &[CommunicationPoint], t_s: f64) -> [f64; 3] {
    let i = points
        .partition_point(|p| p.t_s <= t_s)
        .clamp(1, points.len() - 1);
    let (p, q) = (&points[i - 1], &points[i]);
    let w = (t_s - p.t_s) / (q.t_s - p.t_s);
    let lerp = |a: f64, b: f64| a + w * (b - a);
    [
        lerp(p.q_rad, q.q_rad),
        lerp(p.e_m.x, q.e_m.x),
        lerp(p.e_m.y, q.e_m.y),
    ]
}

/// Bearing failures for trial steps longer than 1 µs while 1 ms ≤ t < 2 ms.
fn fails_long_steps_early(t_s: f64, h_s: f64) -> bool {
    (1e-3..2e-3).contains(&t_s) && h_s > 1e-6
}

/// A bearing with a state advances it over [t, t + h] from the inputs at t, so every
/// fmi2DoStep(t, h) of the bearing, accepted or rejected later, must find the inputs of the
/// communication point at t, not those of the trial's end. Faults are injected so that rejected
/// trials (whose restore must also put the inputs back) are among them.
#[test]
fn the_bearing_steps_from_the_inputs_at_the_start_of_each_step() {
    let run = coupled(
        Coupling::linearized_default(),
        Some(Box::new(fails_long_steps_early)),
    );
    run.result.unwrap();
    assert!(run.stats.rejected_steps >= 1, "{:?}", run.stats);
    assert!(run.bearing_steps.len() > run.stats.accepted_steps);
    for (t_s, held) in &run.bearing_steps {
        let point = run
            .points
            .iter()
            .find(|p| p.t_s == *t_s)
            .unwrap_or_else(|| panic!("a bearing step at t = {t_s:e} s, no point there"));
        let expected = [
            point.e_m.x,
            point.e_m.y,
            point.v_m_s.x,
            point.v_m_s.y,
            point.omega_rad_s,
        ];
        assert_eq!(
            held, &expected,
            "inputs held at the bearing's step from t = {t_s:e} s"
        );
    }
}

#[test]
fn failed_bearing_outputs_in_trial_steps_are_redone_smaller() {
    let clean = coupled(Coupling::linearized_default(), None);
    clean.result.unwrap();
    assert_eq!(clean.stats.failed_trials, 0);
    let faulty = coupled(
        Coupling::linearized_default(),
        Some(Box::new(fails_long_steps_early)),
    );
    faulty.result.unwrap();
    let stats = faulty.stats;
    assert!(stats.failed_trials >= 1, "{stats:?}");
    assert!(stats.rejected_steps >= stats.failed_trials, "{stats:?}");
    // Within the faulty window every accepted step is at most 1 µs long.
    let window: Vec<_> = faulty
        .points
        .windows(2)
        .filter(|w| (1e-3..2e-3).contains(&w[0].t_s))
        .map(|w| w[1].t_s - w[0].t_s)
        .collect();
    assert!(!window.is_empty() && window.iter().all(|&h| h <= 1e-6 * (1.0 + 1e-9)));
    // Both runs are error-controlled solutions of the same problem (rtol 1e-3 on the force):
    // later on they agree to well within that.
    let t = 6e-3;
    let (a, b) = (at(&clean.points, t), at(&faulty.points, t));
    assert!((a[0] - b[0]).abs() <= 1e-4 * a[0], "q {a:?} vs {b:?}");
    let e_size = a[1].hypot(a[2]);
    assert!(
        (a[1] - b[1]).hypot(a[2] - b[2]) <= 1e-2 * e_size,
        "e {a:?} vs {b:?}"
    );
}

#[test]
fn a_persistent_bearing_failure_ends_the_run_at_min_step_with_its_reason() {
    let run = coupled(
        Coupling::linearized_default(),
        Some(Box::new(|t_s, _| t_s >= 1e-3)),
    );
    let error = run.result.unwrap_err();
    let MasterError::TrialFailed {
        t_s,
        min_step_s,
        ref reason,
    } = error
    else {
        panic!("{error}");
    };
    assert!((1e-3..1.1e-3).contains(&t_s), "{error}");
    assert_eq!(min_step_s, 1e-12);
    assert!(reason.contains("fmi2GetReal"), "{error}");
    let text = error.to_string();
    assert!(
        text.contains("min_step_s") && text.contains("1e-12"),
        "{text}"
    );
    // Each quarter of the step, from the last accepted one down to 1e-12 s, was tried.
    assert!(run.stats.failed_trials >= 10, "{:?}", run.stats);
}

#[test]
fn steps_forced_through_at_min_step_are_counted() {
    // A tolerance no step of 10 µs can meet: every step is accepted at min_step_s.
    let strict = Coupling::Linearized {
        rtol: 1e-12,
        atol_n: 1e-12,
        initial_step_s: 1e-5,
        min_step_s: 1e-5,
        max_step_s: 1e-5,
    };
    let forced = coupled(strict, None);
    forced.result.unwrap();
    let stats = forced.stats;
    assert!(stats.forced_steps >= 1, "{stats:?}");
    assert!(stats.forced_steps <= stats.accepted_steps, "{stats:?}");
    // No step below min_step_s (but the last, which the end time may cut short).
    let steps: Vec<f64> = forced
        .points
        .windows(2)
        .map(|w| w[1].t_s - w[0].t_s)
        .collect();
    assert!(
        steps[..steps.len() - 1]
            .iter()
            .all(|&h| h >= 1e-5 * (1.0 - 1e-9)),
        "{stats:?}"
    );
    let clean = coupled(Coupling::linearized_default(), None);
    assert_eq!(clean.stats.forced_steps, 0, "{:?}", clean.stats);
}
