//! The JournalBearing FMU driven through its real C ABI with the `fmi` importer (0.8).
//!
//! Run by `cargo xtask test` (which packages the FMU first). The state-machine, state and
//! threading tests do not depend on the film models' numbers. The tests named `physics_*`
//! compare the FMU's outputs with `lubejoint::physics` called directly.

mod common;

use common::*;
use fmi::fmi2::instance::{CoSimulation, Common, InstanceCS};
use fmi::fmi2::Fmi2Error;
use fmi::traits::{FmiImport, FmiStatus};
use lubejoint::fmi2::VarType;
use lubejoint::physics::{BearingGeometry, Film, FilmModel, FilmSpec, Kinematics, Quadrature};

fn is_error<T: std::fmt::Debug>(result: Result<T, Fmi2Error>) -> bool {
    matches!(result, Err(Fmi2Error::Error))
}

#[test]
fn calls_in_the_wrong_state_are_errors() {
    let import = import();
    let f_x = vr(&import, "F_x");
    let e_x = vr(&import, "e_x");
    let d = vr(&import, "D");

    let mut fmu = import.instantiate_cs("misuse", false, true).unwrap();
    // FMI 2.0 CS state table: fmi2DoStep only in stepComplete; fmi2GetReal not in instantiated;
    // fmi2Terminate only after initialization.
    assert!(
        is_error(fmu.do_step(0.0, 1e-3, true)),
        "DoStep before initialization"
    );
    Common::reset(&mut fmu).unwrap();
    assert!(
        is_error(get_reals(&mut fmu, &[f_x])),
        "GetReal in Instantiated"
    );
    Common::reset(&mut fmu).unwrap();
    assert!(
        is_error(Common::terminate(&mut fmu)),
        "Terminate in Instantiated"
    );
    Common::reset(&mut fmu).unwrap();
    assert!(
        is_error(Common::exit_initialization_mode(&mut fmu)),
        "ExitInit in Instantiated"
    );

    // After an error only reset (among others) is allowed; a normal run works afterwards.
    assert!(
        is_error(Common::setup_experiment(&mut fmu, None, 0.0, None)),
        "in Error state"
    );
    Common::reset(&mut fmu).unwrap();
    Common::setup_experiment(&mut fmu, None, 0.0, Some(1e-3)).unwrap();
    Common::enter_initialization_mode(&mut fmu).unwrap();
    assert!(
        is_error(Common::set_real(&mut fmu, &[f_x], &[1.0])),
        "outputs cannot be set"
    );
    Common::reset(&mut fmu).unwrap();
    Common::setup_experiment(&mut fmu, None, 0.0, Some(1e-3)).unwrap();
    Common::enter_initialization_mode(&mut fmu).unwrap();
    Common::exit_initialization_mode(&mut fmu).unwrap();
    assert!(
        is_error(Common::set_real(&mut fmu, &[d], &[0.03])),
        "fixed parameter after init"
    );
    Common::reset(&mut fmu).unwrap();
    Common::setup_experiment(&mut fmu, None, 0.0, Some(1e-3)).unwrap();
    Common::enter_initialization_mode(&mut fmu).unwrap();
    Common::exit_initialization_mode(&mut fmu).unwrap();
    Common::set_real(&mut fmu, &[e_x], &[1e-6]).expect("inputs can be set after init");
    assert!(
        is_error(Common::set_real(&mut fmu, &[999], &[0.0])),
        "unknown value reference"
    );
}

#[test]
fn step_arguments_are_checked() {
    let import = import();
    let fresh = |stop: Option<f64>| {
        let mut fmu = import.instantiate_cs("steps", false, true).unwrap();
        Common::setup_experiment(&mut fmu, None, 0.0, stop).unwrap();
        Common::enter_initialization_mode(&mut fmu).unwrap();
        Common::exit_initialization_mode(&mut fmu).unwrap();
        fmu
    };
    assert!(
        is_error(fresh(None).do_step(0.5, 1e-3, true)),
        "time does not match"
    );
    assert!(
        is_error(fresh(None).do_step(0.0, -1e-3, true)),
        "negative step"
    );
    assert!(is_error(fresh(None).do_step(0.0, 0.0, true)), "zero step");
    assert!(
        is_error(fresh(None).do_step(0.0, f64::NAN, true)),
        "NaN step"
    );
    assert!(
        is_error(fresh(Some(1e-3)).do_step(0.0, 2e-3, true)),
        "past stopTime"
    );
    assert!(
        is_error(fresh(None).cancel_step()),
        "no asynchronous step to cancel"
    );
}

/// eps = |e|/c ≥ 1 or a NaN input: fmi2DoStep returns fmi2Discard, whatever the model (the
/// FMU checks the kinematics itself), and the time does not advance.
#[test]
fn film_collapse_and_nan_inputs_discard_the_step() {
    let import = import();
    let (e_x, v_x, c) = (vr(&import, "e_x"), vr(&import, "v_x"), vr(&import, "c"));
    for (input, value) in [
        (e_x, 2.0 * 20e-6),
        (e_x, 20e-6),
        (v_x, f64::NAN),
        (v_x, f64::INFINITY),
    ] {
        let mut fmu = in_initialization(&import, "collapse");
        Common::set_real(&mut fmu, &[c], &[20e-6]).unwrap();
        Common::exit_initialization_mode(&mut fmu).unwrap();
        Common::set_real(&mut fmu, &[input], &[value]).unwrap();
        assert!(
            matches!(fmu.do_step(0.0, 1e-3, true), Err(Fmi2Error::Discard)),
            "{value}"
        );
        assert_eq!(fmu.last_successful_time().unwrap(), 0.0);
        // The outputs after a discard are those of the last accepted point (here the end of
        // initialization, e = 0: no force), with a warning, not an error.
        let outputs = get_reals(&mut fmu, &[vr(&import, "F_x")]);
        assert!(
            !matches!(outputs, Err(Fmi2Error::Error)),
            "{value}: the outputs after a discard are refused"
        );
        // StepFailed: only terminate/reset/state restore; stepping again is an error.
        assert!(is_error(fmu.do_step(0.0, 1e-3, true)));
    }
}

#[test]
fn bad_parameters_are_rejected_at_exit_initialization() {
    let import = import();
    let cases: [(&str, f64); 4] = [("D", -0.02), ("c", 0.0), ("mu", f64::NAN), ("c", 0.5)];
    for (name, value) in cases {
        let mut fmu = in_initialization(&import, "bad");
        Common::set_real(&mut fmu, &[vr(&import, name)], &[value]).unwrap();
        assert!(
            is_error(Common::exit_initialization_mode(&mut fmu)),
            "{name} = {value}"
        );
    }
    let integer_cases: [(&str, i32); 4] = [
        ("model", 0),
        ("model", 5),
        ("quadrature_points", 0),
        ("n_theta", -3),
    ];
    for (name, value) in integer_cases {
        let mut fmu = in_initialization(&import, "bad");
        Common::set_integer(&mut fmu, &[vr(&import, name)], &[value]).unwrap();
        assert!(
            is_error(Common::exit_initialization_mode(&mut fmu)),
            "{name} = {value}"
        );
    }
}

/// Start values as the importer parsed them from modelDescription.xml.
fn xml_starts(import: &fmi::fmi2::import::Fmi2Import) -> (Vec<u32>, Vec<f64>, Vec<u32>, Vec<i32>) {
    use fmi::schema::fmi2::ScalarVariableElement as E;
    let (mut real_vrs, mut reals, mut int_vrs, mut ints) = (vec![], vec![], vec![], vec![]);
    for v in &import.model_description().model_variables.variables {
        match &v.elem {
            E::Real(r) if r.start.is_some() => {
                real_vrs.push(v.value_reference);
                reals.push(r.start.unwrap());
            }
            E::Integer(i) if i.start.is_some() => {
                int_vrs.push(v.value_reference);
                ints.push(i.start.unwrap());
            }
            _ => {}
        }
    }
    // fmi-schema 0.8 does not parse Enumeration attributes: take those from the code's table
    // (tests/model_description.rs checks that table against the XML).
    for v in lubejoint::fmus::journal_bearing::variables::VARIABLES {
        if let VarType::Enumeration {
            start: Some(start), ..
        } = v.ty
        {
            int_vrs.push(v.vr);
            ints.push(start);
        }
    }
    (real_vrs, reals, int_vrs, ints)
}

#[test]
fn reset_restores_the_start_values_of_the_xml() {
    let import = import();
    let (real_vrs, reals, int_vrs, ints) = xml_starts(&import);
    let mut fmu = in_initialization(&import, "reset");
    assert_eq!(
        get_reals(&mut fmu, &real_vrs).unwrap(),
        reals,
        "start values"
    );
    let changed: Vec<f64> = reals.iter().map(|v| v * 0.5 + 1e-7).collect();
    Common::set_real(&mut fmu, &real_vrs, &changed).unwrap();
    Common::set_integer(&mut fmu, &int_vrs, &vec![2; int_vrs.len()]).unwrap();
    assert_eq!(get_reals(&mut fmu, &real_vrs).unwrap(), changed);
    Common::reset(&mut fmu).unwrap();
    Common::setup_experiment(&mut fmu, None, 0.0, None).unwrap();
    Common::enter_initialization_mode(&mut fmu).unwrap();
    assert_eq!(get_reals(&mut fmu, &real_vrs).unwrap(), reals);
    let mut got = vec![0; int_vrs.len()];
    Common::get_integer(&mut fmu, &int_vrs, &mut got).unwrap();
    assert_eq!(got, ints);
}

fn set_inputs(fmu: &mut InstanceCS, input_vrs: &[u32], values: &[f64; 5]) {
    Common::set_real(fmu, input_vrs, values).unwrap();
}

#[test]
fn fmu_state_get_set_and_serialize_round_trip() {
    let import = import();
    let input_vrs = vrs(&import, &INPUTS);
    let a = [3e-6, -4e-6, 1e-4, 2e-4, 250.0];
    let b = [-1e-6, 5e-6, 0.0, -3e-4, -80.0];
    let mut fmu = initialized(&import, "state");
    set_inputs(&mut fmu, &input_vrs, &a);
    let saved = fmu.get_fmu_state().unwrap();
    set_inputs(&mut fmu, &input_vrs, &b);
    assert_eq!(get_reals(&mut fmu, &input_vrs).unwrap(), b);
    fmu.set_fmu_state(&saved).ok().unwrap();
    assert_eq!(get_reals(&mut fmu, &input_vrs).unwrap(), a, "restored");

    // A state taken in StepFailed (after a collapse) and one restored out of it.
    let bytes = fmu.serialize_fmu_state(&saved).unwrap();
    set_inputs(&mut fmu, &input_vrs, &[1.0, 0.0, 0.0, 0.0, 0.0]);
    assert!(matches!(
        fmu.do_step(0.0, 1e-3, true),
        Err(Fmi2Error::Discard)
    ));
    let restored = fmu.deserialize_fmu_state(&bytes).unwrap();
    fmu.set_fmu_state(&restored).ok().unwrap();
    assert_eq!(get_reals(&mut fmu, &input_vrs).unwrap(), a, "deserialized");
    assert!(
        !is_error(fmu.do_step(0.0, 1e-3, true)),
        "back in stepComplete at t = 0"
    );

    // Serialized on one instance, restored on another.
    let mut other = initialized(&import, "other");
    let moved = other.deserialize_fmu_state(&bytes).unwrap();
    other.set_fmu_state(&moved).ok().unwrap();
    assert_eq!(get_reals(&mut other, &input_vrs).unwrap(), a);

    // Corrupt bytes are rejected with an error, not a crash.
    assert!(other
        .deserialize_fmu_state(&bytes[..bytes.len() / 2])
        .is_err());
    assert!(other.deserialize_fmu_state(b"not a state").is_err());
}

#[test]
fn two_instances_are_independent() {
    let import = import();
    let input_vrs = vrs(&import, &INPUTS);
    let c = vr(&import, "c");
    let mut first = in_initialization(&import, "first");
    let mut second = in_initialization(&import, "second");
    Common::set_real(&mut first, &[c], &[30e-6]).unwrap();
    Common::exit_initialization_mode(&mut first).unwrap();
    Common::exit_initialization_mode(&mut second).unwrap();
    set_inputs(&mut first, &input_vrs, &[1e-6, 2e-6, 3e-6, 4e-6, 5.0]);
    set_inputs(&mut second, &input_vrs, &[-1e-6, -2e-6, -3e-6, -4e-6, -5.0]);
    // An error in one leaves the other untouched.
    assert!(is_error(first.do_step(7.0, 1e-3, true)));
    assert_eq!(get_reals(&mut second, &[c]).unwrap(), [20e-6]);
    assert_eq!(
        get_reals(&mut second, &input_vrs).unwrap(),
        [-1e-6, -2e-6, -3e-6, -4e-6, -5.0]
    );
    assert_eq!(get_reals(&mut first, &[c]).unwrap(), [30e-6]);
}

/// The library's answer for the FMU's default bearing with `model`.
fn library_film(spec: FilmSpec) -> Film {
    Film::new(BearingGeometry::paper(0.5), &spec).expect("valid paper bearing")
}

/// Each thread runs its own instance through a journal orbit that ends in a collapse, and
/// checks every step against the library: OK with the same force where the library has one,
/// fmi2Discard where it fails (and then restores the last good state).
#[test]
fn many_instances_stepped_from_several_threads() {
    let import = import();
    let input_vrs = vrs(&import, &INPUTS);
    let force_vrs = vrs(&import, &["F_x", "F_y"]);
    let (model, d, l) = (vr(&import, "model"), vr(&import, "D"), vr(&import, "L"));
    let specs = [
        (1, FilmSpec::Sommerfeld),
        (2, FilmSpec::Gumbel),
        (
            3,
            FilmSpec::Dynamic {
                quadrature: Quadrature::Exact,
            },
        ),
    ];
    std::thread::scope(|scope| {
        for thread in 0..6 {
            let (import, input_vrs, force_vrs) = (&import, &input_vrs, &force_vrs);
            let (model_value, spec) = specs[thread % specs.len()];
            scope.spawn(move || {
                let mut fmu = in_initialization(import, &format!("thread{thread}"));
                Common::set_integer(&mut fmu, &[model], &[model_value]).unwrap();
                Common::set_real(&mut fmu, &[d, l], &[0.020, 0.010]).unwrap();
                Common::exit_initialization_mode(&mut fmu).unwrap();
                let mut film = library_film(spec);
                let (mut t, h) = (0.0, 1e-4);
                let mut good = fmu.get_fmu_state().unwrap();
                for k in 0..60 {
                    // Orbit of growing radius: eps from 0 to 1.18, so it ends in collapse.
                    let angle = 0.3 * k as f64 + thread as f64;
                    let r = 20e-6 * 0.02 * k as f64;
                    let e = [r * angle.cos(), r * angle.sin()];
                    let inputs = [e[0], e[1], -1e-3 * e[1], 1e-3 * e[0], 100.0 + thread as f64];
                    set_inputs(&mut fmu, input_vrs, &inputs);
                    let kinematics = Kinematics::new(e, [inputs[2], inputs[3]], inputs[4]);
                    let expected = kinematics
                        .validate(film.geometry())
                        .and_then(|_| film.evaluate(&kinematics));
                    match (expected, fmu.do_step(t, h, true)) {
                        (Ok(out), Ok(_)) => {
                            let force = get_reals(&mut fmu, force_vrs).unwrap();
                            for (got, want) in force.iter().zip([out.force_n.x, out.force_n.y]) {
                                assert!((got - want).abs() <= 1e-12 * want.abs().max(1e-9));
                            }
                            t += h;
                            fmu.update_fmu_state(&good).ok().unwrap();
                        }
                        (Err(_), Err(Fmi2Error::Discard)) => {
                            fmu.set_fmu_state(&good).ok().unwrap();
                        }
                        (expected, got) => {
                            panic!("thread {thread} step {k}: {expected:?} vs {got:?}")
                        }
                    }
                }
                // Keep `good` alive until here: it belongs to this instance.
                let _ = &mut good;
            });
        }
    });
}

// ------------------------------------------------------------------ physics-dependent

/// Inputs where every model has a film: eps = 0.5 at 30°, squeeze and whirl, omega = 250.
const POINT: [f64; 5] = [8.660254037844387e-6, 5e-6, 1e-4, -2e-4, 250.0];

fn specs_and_enums() -> Vec<(i32, i32, i32, FilmSpec)> {
    use lubejoint::physics::{Cavitation, FiniteOptions};
    vec![
        (1, 1, 100, FilmSpec::Sommerfeld),
        (2, 1, 100, FilmSpec::Gumbel),
        (
            3,
            1,
            100,
            FilmSpec::Dynamic {
                quadrature: Quadrature::Exact,
            },
        ),
        (
            3,
            2,
            100,
            FilmSpec::Dynamic {
                quadrature: Quadrature::Rectangle { points: 100 },
            },
        ),
        (
            4,
            1,
            100,
            FilmSpec::Finite(FiniteOptions {
                cavitation: Cavitation::Reynolds,
                ..FiniteOptions::default()
            }),
        ),
    ]
}

fn configured(
    import: &fmi::fmi2::import::Fmi2Import,
    model: i32,
    quadrature: i32,
    points: i32,
) -> InstanceCS {
    let mut fmu = in_initialization(import, "physics");
    let ints = vrs(import, &["model", "quadrature", "quadrature_points"]);
    Common::set_integer(&mut fmu, &ints, &[model, quadrature, points]).unwrap();
    Common::exit_initialization_mode(&mut fmu).unwrap();
    fmu
}

/// Every output equals the library's evaluate_linearized at the same inputs.
#[test]
fn physics_outputs_equal_the_library() {
    let import = import();
    let input_vrs = vrs(&import, &INPUTS);
    let output_vrs = vrs(&import, &OUTPUTS);
    for (model, quadrature, points, spec) in specs_and_enums() {
        let mut fmu = configured(&import, model, quadrature, points);
        set_inputs(&mut fmu, &input_vrs, &POINT);
        let kinematics = Kinematics::new([POINT[0], POINT[1]], [POINT[2], POINT[3]], POINT[4]);
        let (o, k) = library_film(spec)
            .evaluate_linearized(&kinematics)
            .unwrap_or_else(|e| panic!("{spec:?} needs the real film models: {e}"));
        let s = k.stiffness_n_m;
        let c = k.damping_n_s_m;
        let want = [
            o.force_n.x,
            o.force_n.y,
            o.eps,
            o.h_min_m,
            o.p_max_pa,
            o.theta_1_rad,
            o.theta_2_rad,
            s[(0, 0)],
            s[(0, 1)],
            s[(1, 0)],
            s[(1, 1)],
            c[(0, 0)],
            c[(0, 1)],
            c[(1, 0)],
            c[(1, 1)],
            o.friction_torque_n_m,
            o.power_loss_w,
        ];
        let got = get_reals(&mut fmu, &output_vrs).unwrap();
        for ((name, got), want) in OUTPUTS.iter().zip(got).zip(want) {
            assert!(
                (got - want).abs() <= 1e-9 * want.abs().max(1e-12),
                "{spec:?} {name}: {got} vs {want}"
            );
        }
    }
}

/// fmi2GetDirectionalDerivative against central differences of the FMU's own outputs.
/// Steps are 1e-4 of each input's scale; the tolerance allows the
/// O(h²) truncation error.
#[test]
fn physics_directional_derivatives_match_finite_differences() {
    let import = import();
    let input_vrs = vrs(&import, &INPUTS);
    let unknowns = vrs(&import, &["F_x", "F_y"]);
    let scales = [20e-6, 20e-6, 1e-3, 1e-3, 250.0];
    for (model, quadrature, points, spec) in specs_and_enums().into_iter().take(4) {
        let mut fmu = configured(&import, model, quadrature, points);
        for j in 0..5 {
            set_inputs(&mut fmu, &input_vrs, &POINT);
            // The importer wants as many knowns as unknowns: seed the second one with 0.
            let knowns = [input_vrs[j], input_vrs[(j + 1) % 5]];
            let mut analytic = [0.0; 2];
            fmu.get_directional_derivative(&unknowns, &knowns, &[1.0, 0.0], &mut analytic)
                .unwrap_or_else(|e| panic!("{spec:?} needs the real film models: {e:?}"));
            let h = 1e-4 * scales[j];
            let mut at = |delta: f64| {
                let mut x = POINT;
                x[j] += delta;
                set_inputs(&mut fmu, &input_vrs, &x);
                get_reals(&mut fmu, &unknowns).unwrap()
            };
            let (plus, minus) = (at(h), at(-h));
            for i in 0..2 {
                let numeric = (plus[i] - minus[i]) / (2.0 * h);
                let scale = numeric.abs().max(analytic[i].abs()).max(1e-9);
                assert!(
                    (analytic[i] - numeric).abs() <= 1e-5 * scale,
                    "{spec:?} dF{i}/d{}: {} vs {numeric}",
                    INPUTS[j],
                    analytic[i]
                );
            }
        }
    }
}
