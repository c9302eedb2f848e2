//! JournalBearing with `cavitation = mass_conserving` through the packaged FMU's C ABI: the
//! film content is a state that fmi2DoStep advances from the inputs set before the call, that
//! fmi2Get/SetFMUstate and serialization carry, that fmi2Reset puts back to `initial_fill`,
//! and that a discarded step leaves at the last accepted point. Raw calls, so that every
//! status (fmi2Warning, fmi2Discard) is checked exactly.
//!
//! The expected values come from closed forms (the clearance volume π D L c), from a second
//! method (the `reynolds` film, which a full mass-conserving film equals), or from a second
//! instance driven to the same point (the state must be all that matters).

mod common;

use common::raw::status_name;
use common::session::Session;
use common::*;
use fmi::fmi2::binding::*;

/// The FMU's default bearing (docs/fmus.md): D = 20 mm, L = 10 mm, c = 20 µm.
const D_M: f64 = 0.020;
const L_M: f64 = 0.010;
const C_M: f64 = 20e-6;
const STEP_S: f64 = 1e-5;

const CAVITATION_REYNOLDS: i32 = 1;
const CAVITATION_MASS_CONSERVING: i32 = 3;

/// Every output of the FMU, by name.
const OUTPUTS: [&str; 24] = [
    "F_x",
    "F_y",
    "eps",
    "h_min",
    "p_max",
    "theta_1",
    "theta_2",
    "K_xx",
    "K_xy",
    "K_yx",
    "K_yy",
    "C_xx",
    "C_xy",
    "C_yx",
    "C_yy",
    "friction_torque",
    "power_loss",
    "side_flow",
    "supply_flow",
    "film_volume",
    "cavitated_area_fraction",
    "p_max_angle",
    // Twice on purpose: a repeated reference in one call is answered twice.
    "F_x",
    "film_volume",
];

/// A finite bearing on the paper's mesh (fixed in the bearing, a coarse 24 × 8 for speed), fed
/// at 0.1 MPa on the max-film line so that the film does not starve, with `cavitation` and
/// `initial_fill`.
fn bearing(cavitation: i32, initial_fill: f64) -> Session {
    let s = Session::new(FMU);
    s.initialize(|s| {
        for (name, value) in [
            ("model", 4),
            ("mesh", 3),
            ("n_theta", 24),
            ("n_z", 8),
            ("cavitation", cavitation),
            ("supply", 2),
        ] {
            s.set_integer(name, value);
        }
        s.set_real("supply_pressure", 1e5);
        s.set_real("initial_fill", initial_fill);
    });
    s
}

/// The journal's kinematics at time t: a whirl of radius 0.5 c at Ω = 125 rad/s (half the
/// journal speed: the half-frequency whirl that carries the film around) with a radial
/// squeeze of 0.2 c at 3Ω, ω = 250 rad/s.
fn orbit(t_s: f64) -> [f64; 5] {
    let big_omega = 125.0;
    let (radius, radius_dot) = (
        C_M * (0.5 + 0.2 * (3.0 * big_omega * t_s).sin()),
        C_M * 0.2 * 3.0 * big_omega * (3.0 * big_omega * t_s).cos(),
    );
    let (sin, cos) = (big_omega * t_s).sin_cos();
    [
        radius * cos,
        radius * sin,
        radius_dot * cos - radius * big_omega * sin,
        radius_dot * sin + radius * big_omega * cos,
        250.0,
    ]
}

fn set_inputs(s: &Session, x: [f64; 5]) {
    for (name, value) in INPUTS.iter().zip(x) {
        s.set_real(name, value);
    }
}

/// `steps` steps along the orbit from step `first` (inputs at t set before each step, as the
/// standard orders them); returns every output after each step, with the next inputs set.
fn march(s: &Session, first: usize, steps: usize) -> Vec<Vec<f64>> {
    (first..first + steps)
        .map(|n| {
            let t_s = n as f64 * STEP_S;
            set_inputs(s, orbit(t_s));
            s.ok(s.step(t_s, STEP_S), &format!("fmi2DoStep at t = {t_s}"));
            set_inputs(s, orbit(t_s + STEP_S));
            s.reals(&OUTPUTS)
        })
        .collect()
}

fn film_volume(s: &Session) -> f64 {
    s.real("film_volume")
}

/// Before any step the film is `initial_fill` everywhere: the oil volume is initial_fill
/// times the clearance volume π D L c (∫h dθ = 2πc whatever e, since h = c − e·n), and a full
/// film is the `reynolds` film (Swift–Stieber is JFO's limit where nothing has cavitated yet).
#[test]
fn before_the_first_step_the_film_is_the_initial_fill() {
    let full = bearing(CAVITATION_MASS_CONSERVING, 1.0);
    let reynolds = bearing(CAVITATION_REYNOLDS, 1.0);
    let clearance_volume_m3 = std::f64::consts::PI * D_M * L_M * C_M;
    for s in [&full, &reynolds] {
        set_inputs(s, orbit(0.0));
    }
    let volume = film_volume(&full);
    assert!(
        (volume - clearance_volume_m3).abs() <= 1e-9 * clearance_volume_m3,
        "full film: {volume} m3 vs π D L c = {clearance_volume_m3}"
    );
    let forces = ["F_x", "F_y", "p_max"];
    let (mass_conserving, reference) = (full.reals(&forces), reynolds.reals(&forces));
    for ((name, got), want) in forces.iter().zip(&mass_conserving).zip(&reference) {
        // Both are complementarity solves to the model's relative tolerance 1e-10.
        assert!(
            (got - want).abs() <= 1e-8 * want.abs(),
            "{name}: mass_conserving {got} vs reynolds {want}"
        );
    }

    let partial = bearing(CAVITATION_MASS_CONSERVING, 0.6);
    set_inputs(&partial, orbit(0.0));
    let volume = film_volume(&partial);
    assert!(
        (volume - 0.6 * clearance_volume_m3).abs() <= 1e-9 * clearance_volume_m3,
        "initial_fill 0.6: {volume} m3 vs 0.6 π D L c"
    );
}

/// fmi2DoStep(t, h) advances the content from the inputs set before it; the outputs read
/// after it are those of the new content with the inputs set then. film_volume is the
/// content itself, so two instances stepped alike and then given different inputs read the
/// same volume (bit for bit) but different forces; an instance given other inputs before the
/// step has another content.
#[test]
fn a_step_advances_the_film_from_the_inputs_set_before_it() {
    let a = bearing(CAVITATION_MASS_CONSERVING, 1.0);
    let b = bearing(CAVITATION_MASS_CONSERVING, 1.0);
    let other = bearing(CAVITATION_MASS_CONSERVING, 1.0);
    // Journal moving away from the wall: the film has to draw oil, so its content changes.
    let receding = [0.6 * C_M, 0.0, -0.2, 0.0, 250.0];
    let approaching = [0.6 * C_M, 0.0, 0.2, 0.0, 250.0];
    set_inputs(&a, receding);
    set_inputs(&b, receding);
    set_inputs(&other, approaching);
    for (n, s) in [&a, &b, &other].into_iter().enumerate() {
        s.ok(s.step(0.0, STEP_S), &format!("instance {n}: first step"));
    }
    set_inputs(&a, [0.5 * C_M, 0.1 * C_M, 0.0, 0.0, 250.0]);
    set_inputs(&b, [-0.3 * C_M, 0.0, 0.1, 0.0, 100.0]);
    let (va, vb, v_other) = (film_volume(&a), film_volume(&b), film_volume(&other));
    assert_eq!(va, vb, "film_volume depends on the content only");
    assert_ne!(
        a.real("F_x"),
        b.real("F_x"),
        "the force is that of the content with the inputs set now"
    );
    assert_ne!(
        va, v_other,
        "the step used the velocity set before it: a receding and an approaching journal \
         leave different contents"
    );
    // Reading again changes nothing; a second step from the same inputs does.
    assert_eq!(film_volume(&a), va);
    a.ok(a.step(STEP_S, STEP_S), "second step");
    assert_ne!(film_volume(&a), va, "the second step moved the content");
}

/// fmi2GetFMUstate/fmi2SetFMUstate and fmi2(De)SerializeFMUstate carry the film content:
/// after restoring a state taken mid-run, the same steps give the same outputs bit for bit,
/// in the same instance and in a fresh one.
#[test]
fn fmu_states_carry_the_film() {
    let s = bearing(CAVITATION_MASS_CONSERVING, 0.9);
    march(&s, 0, 20);
    let state = s.get_state();
    let bytes = s.serialize();
    let at_state = film_volume(&s);
    let first = march(&s, 20, 20);
    assert_ne!(
        film_volume(&s),
        at_state,
        "the steps after the state moved the film"
    );

    s.set_state(state);
    assert_eq!(
        film_volume(&s),
        at_state,
        "fmi2SetFMUstate restored the film"
    );
    let again = march(&s, 20, 20);
    assert_eq!(
        first, again,
        "the same steps from the restored state, bit for bit"
    );
    s.free_state(state);

    let fresh = bearing(CAVITATION_MASS_CONSERVING, 0.9);
    let (status, errors) = fresh.restore(&bytes);
    fresh.ok(status, &format!("deserialize ({errors:?})"));
    assert_eq!(film_volume(&fresh), at_state);
    assert_eq!(
        march(&fresh, 20, 20),
        first,
        "a fresh instance from the bytes, bit for bit"
    );
}

/// fmi2Reset puts the film back to initial_fill: after a run and a reset, the instance reads
/// exactly what a new instance reads.
#[test]
fn reset_puts_the_film_back_to_the_initial_fill() {
    let s = bearing(CAVITATION_MASS_CONSERVING, 0.7);
    set_inputs(&s, orbit(0.0));
    let initial = film_volume(&s);
    march(&s, 0, 30);
    assert_ne!(film_volume(&s), initial, "the run moved the film");

    s.reset();
    s.initialize(|s| {
        for (name, value) in [
            ("model", 4),
            ("mesh", 3),
            ("n_theta", 24),
            ("n_z", 8),
            ("cavitation", CAVITATION_MASS_CONSERVING),
            ("supply", 2),
        ] {
            s.set_integer(name, value);
        }
        s.set_real("supply_pressure", 1e5);
        s.set_real("initial_fill", 0.7);
    });
    set_inputs(&s, orbit(0.0));
    let fresh = bearing(CAVITATION_MASS_CONSERVING, 0.7);
    set_inputs(&fresh, orbit(0.0));
    assert_eq!(film_volume(&s), initial);
    assert_eq!(s.reals(&OUTPUTS), fresh.reals(&OUTPUTS), "bit for bit");
}

/// The discard sequence with the stateful film: e_x = 0.5 c, ω = 250, step; e_x = 1.05 c, step
/// → fmi2Discard. Every output then reads with fmi2Warning the last accepted point: the
/// content after the first step with that step's inputs, which a second instance stepped
/// once gives bit for bit. The status queries and fmi2Terminate answer fmi2OK.
#[test]
fn a_discard_keeps_the_last_accepted_film() {
    let s = bearing(CAVITATION_MASS_CONSERVING, 1.0);
    let accepted = [0.5 * C_M, 0.0, 0.0, 0.0, 250.0];
    set_inputs(&s, accepted);
    s.ok(s.step(0.0, STEP_S), "first step");
    s.set_real("e_x", 1.05 * C_M);
    assert_eq!(status_name(s.step(STEP_S, STEP_S)), "fmi2Discard");
    let discards = s.messages(fmi2Status_fmi2Discard);
    assert!(
        discards
            .iter()
            .any(|m| m.contains("eps") && m.contains("last accepted point")),
        "{discards:?}"
    );

    let (status, after) = s.try_reals(&OUTPUTS);
    assert_eq!(status_name(status), "fmi2Warning");
    let warnings = s.messages(fmi2Status_fmi2Warning);
    assert!(
        warnings.iter().any(|m| m.contains("last accepted point")),
        "{warnings:?}"
    );
    let reference = bearing(CAVITATION_MASS_CONSERVING, 1.0);
    set_inputs(&reference, accepted);
    reference.ok(reference.step(0.0, STEP_S), "reference step");
    assert_eq!(after, reference.reals(&OUTPUTS), "bit for bit");

    let lib = &s.fmu.lib;
    let mut time_s = f64::NAN;
    s.ok(
        unsafe { lib.fmi2GetRealStatus(s.c, fmi2StatusKind_fmi2LastSuccessfulTime, &mut time_s) },
        "fmi2GetRealStatus",
    );
    assert_eq!(time_s, STEP_S, "the discarded step committed nothing");
    let mut terminated = 1;
    s.ok(
        unsafe { lib.fmi2GetBooleanStatus(s.c, fmi2StatusKind_fmi2Terminated, &mut terminated) },
        "fmi2GetBooleanStatus",
    );
    s.ok(unsafe { lib.fmi2Terminate(s.c) }, "fmi2Terminate");
    assert!(s.messages(fmi2Status_fmi2Error).is_empty());
}

/// Bad inputs to a stateful step: a non-finite input or a journal at the wall is discarded
/// with the input named, before the film is touched; a step size <= 0 is an error naming it.
#[test]
fn bad_inputs_and_steps_are_refused_by_name() {
    let s = bearing(CAVITATION_MASS_CONSERVING, 1.0);
    let state = s.get_state();
    for (name, value, expected) in [
        ("v_x", f64::NAN, "v_x"),
        ("omega", f64::INFINITY, "omega"),
        ("e_y", 1.2 * C_M, "film collapse"),
    ] {
        set_inputs(&s, [0.3 * C_M, 0.0, 0.0, 0.0, 250.0]);
        s.set_real(name, value);
        assert_eq!(
            status_name(s.step(0.0, STEP_S)),
            "fmi2Discard",
            "{name} = {value}"
        );
        let discards = s.messages(fmi2Status_fmi2Discard);
        assert!(
            discards.last().is_some_and(|m| m.contains(expected)),
            "{name} = {value}: {discards:?}"
        );
        s.set_state(state);
    }
    for h_s in [0.0, -STEP_S, f64::NAN] {
        assert_eq!(status_name(s.step(0.0, h_s)), "fmi2Error", "h = {h_s}");
        let errors = s.messages(fmi2Status_fmi2Error);
        assert!(
            errors
                .last()
                .is_some_and(|m| m.contains("communicationStepSize")),
            "h = {h_s}: {errors:?}"
        );
        s.set_state(state);
    }
    s.free_state(state);
}

/// A serialized stateful bearing that was cut short or has bytes added is refused with
/// fmi2Error and a message saying it is damaged, never restored as another film.
#[test]
fn a_damaged_serialized_film_is_refused() {
    let s = bearing(CAVITATION_MASS_CONSERVING, 0.8);
    set_inputs(&s, orbit(0.0));
    let bytes = s.serialize();
    for (what, damaged) in [
        ("cut short", bytes[..bytes.len() - 1].to_vec()),
        ("one byte added", [bytes.clone(), vec![0]].concat()),
    ] {
        let fresh = bearing(CAVITATION_MASS_CONSERVING, 0.8);
        let (status, errors) = fresh.restore(&damaged);
        assert_eq!(status_name(status), "fmi2Error", "{what}");
        assert!(
            errors.iter().any(|m| m.contains("damaged")),
            "{what}: {errors:?}"
        );
    }
}
