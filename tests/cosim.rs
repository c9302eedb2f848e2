//! The master end to end through the real FMUs: the linearised co-simulation against the
//! monolithic run of the same models (one ODE, no FMI), the reference of docs/theory.md section 4.
//! Needs fmu-build/*.fmu built from the current source (`cargo xtask test` builds them first).

mod common;

use std::f64::consts::TAU;

use lubejoint::physics::Cavitation;
use lubejoint_cosim::master::{Coupling, MasterError};
use lubejoint_cosim::study::{errors, run_case, Case, CaseCoupling, CaseResult, ModelChoice};

/// Fails the test unless fmu-build/ holds both FMUs built from the current source (the cases
/// below load them by their default paths).
fn require_fmus() {
    common::fmu_path(common::FMU);
    common::fmu_path(common::CRANK_FMU);
}

fn run(case: &Case) -> CaseResult {
    run_case(case, &mut |_| {}).unwrap_or_else(|e| panic!("{e}"))
}

/// Relative RMS of the e difference over the 5th revolution (the paper compares after 4).
fn orbit_difference(a: &CaseResult, b: &CaseResult) -> f64 {
    let window = (4.0 * TAU, 5.0 * TAU);
    assert!(errors::window(&b.samples, window).len() >= 360);
    errors::orbit_relative_rms(&a.samples, &b.samples, window)
        .expect("both runs sample the same crank angles")
}

#[test]
fn linearized_cosimulation_matches_the_monolithic_run() {
    require_fmus();
    // Within 0.05 % relative RMS in e over the 5th revolution (measured: see the printout).
    for model in [ModelChoice::Dynamic, ModelChoice::Finite] {
        for ld in [0.2, 0.5] {
            let cosim = run(&Case::paper(model, ld));
            let mut reference = Case::paper(model, ld);
            reference.coupling = CaseCoupling::Monolithic;
            let monolithic = run(&reference);
            let difference = orbit_difference(&cosim, &monolithic);
            eprintln!(
                "{} L/D = {ld}: relative RMS difference in e {:.4} %, {} communication steps",
                model.name(),
                100.0 * difference,
                cosim.steps
            );
            assert!(
                difference < 5e-4,
                "{} at L/D = {ld}: {difference}",
                model.name()
            );
        }
    }
}

/// A stateful bearing: the mass-conserving film through the FMU, whose film content the
/// master advances step by step (inputs at the start of each step, a rejected trial restored
/// with fmi2SetFMUstate), against the monolithic ODE, which advances the same film over each
/// accepted integrator step. Within 0.05 % RMS in e over all 5 revolutions, start-up included.
/// The monolithic run advances the film at each of its ~2e5 integrator steps (about 3 minutes),
/// hence one test per L/D, so that they run side by side.
fn mass_conserving_cosimulation_matches_the_monolithic_run(ld: f64) {
    require_fmus();
    let case = Case::fed_pin(Cavitation::MassConserving, ld);
    let cosim = run(&case);
    let mut reference = case.clone();
    reference.coupling = CaseCoupling::Monolithic;
    let monolithic = run(&reference);
    let difference =
        errors::orbit_relative_rms(&cosim.samples, &monolithic.samples, (0.0, 5.0 * TAU))
            .expect("both runs sample the same crank angles");
    eprintln!(
        "mass_conserving L/D = {ld}: relative RMS difference in e over 5 revolutions {:.4} %, \
         {} communication steps",
        100.0 * difference,
        cosim.steps
    );
    assert!(difference < 5e-4, "L/D = {ld}: {difference}");
}

#[test]
fn linearized_cosimulation_of_the_mass_conserving_film_matches_the_monolithic_run() {
    mass_conserving_cosimulation_matches_the_monolithic_run(0.5);
}

/// Where the content's lag mattered most (0.053 % before the master extrapolated the content's
/// drift over each step; 0.020 % with it). At L/D 0.2 the default fixed cells are too wide for
/// the film's pressure peak: the run carries the load but in 353 715 steps, and its monolithic
/// reference on 360 cells takes most of an hour, so the tests stop at L/D 0.5 and 1.0.
#[test]
fn the_mass_conserving_film_at_l_over_d_1_matches_the_monolithic_run() {
    mass_conserving_cosimulation_matches_the_monolithic_run(1.0);
}

#[test]
fn zero_order_hold_at_its_default_step_follows_the_monolithic_run() {
    require_fmus();
    // Over one revolution at L/D = 1.0 the held force at the default 0.1 µs step follows the
    // monolithic ODE (the same film model integrated inside one ODE, no FMI) to about 0.002 %
    // RMS in e. A 1 µs step looks harmless at the end of the revolution but is 11 % off in the
    // middle of it, near the minimum film: hence the whole orbit, not the last sample.
    let mut zoh = Case::paper(ModelChoice::Dynamic, 1.0);
    zoh.revolutions = 1.0;
    zoh.coupling = CaseCoupling::Fmi(Coupling::ZeroOrderHold { step_s: 1e-7 });
    let mut monolithic = zoh.clone();
    monolithic.coupling = CaseCoupling::Monolithic;
    let (a, b) = (run(&zoh), run(&monolithic));
    let last = |r: &CaseResult| *r.samples.last().unwrap();
    assert!((last(&a).q_rad - TAU).abs() < 1e-9 && (last(&b).q_rad - TAU).abs() < 1e-9);
    let difference = errors::orbit_relative_rms(&a.samples, &b.samples, (0.0, TAU))
        .expect("both runs sample the same crank angles");
    eprintln!(
        "zoh 0.1 µs vs monolithic, L/D 1.0: relative RMS difference in e {:.4} %",
        100.0 * difference
    );
    assert!(
        difference < 2e-4,
        "relative RMS difference in e {difference}"
    );
}

#[test]
fn missing_fmu_and_unknown_variable_are_clear_errors() {
    require_fmus();
    let mut case = Case::paper(ModelChoice::Dynamic, 0.5);
    case.bearing_fmu = "fmu-build/NoSuch.fmu".into();
    let error = run_case(&case, &mut |_| {}).unwrap_err();
    assert!(matches!(error, MasterError::FmuLoad { .. }), "{error}");

    // The bearing FMU where the mechanism is expected: it has no 'crank_length'.
    let mut case = Case::paper(ModelChoice::Dynamic, 0.5);
    case.crank_fmu = "fmu-build/JournalBearing.fmu".into();
    let error = run_case(&case, &mut |_| {}).unwrap_err();
    assert!(
        matches!(&error, MasterError::UnknownVariable { name, .. } if name == "crank_length"),
        "{error}"
    );
}
