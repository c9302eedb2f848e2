//! Both FMUs refuse out-of-range parameters at fmi2ExitInitializationMode with fmi2Error and a
//! logged reason that names the parameter and its value, and the refused instance is usable
//! again after fmi2Reset. Driven through the raw C ABI with our own logger callback.

mod common;

use common::raw::{RawFmu, Records};
use common::*;
use fmi::fmi2::binding::*;

#[derive(Debug, Clone, Copy)]
enum Value {
    Real(f64),
    Int(i32),
}

impl std::fmt::Display for Value {
    fn fmt(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
        match self {
            Value::Real(x) => write!(f, "{x}"),
            Value::Int(n) => write!(f, "{n}"),
        }
    }
}

/// Sets `settings` in Initialization Mode and returns the status of
/// fmi2ExitInitializationMode with what was logged at error level meanwhile; then checks
/// that fmi2Reset makes the instance initializable again with the defaults.
fn exit_with(fmu: &RawFmu, settings: &[(&str, Value)]) -> (fmi2Status, Vec<String>) {
    let records = Records::default();
    let c = fmu.instantiate(c"bad-parameters", &records, false);
    assert!(!c.is_null());
    let lib = &fmu.lib;
    // SAFETY: a live instance; one-element arrays.
    let (status, errors) = unsafe {
        assert_eq!(lib.fmi2SetupExperiment(c, 0, 0.0, 0.0, 0, 0.0), 0);
        assert_eq!(lib.fmi2EnterInitializationMode(c), 0);
        for &(name, value) in settings {
            let vr = vr(&fmu.import, name);
            let status = match value {
                Value::Real(x) => lib.fmi2SetReal(c, &vr, 1, &x),
                Value::Int(n) => lib.fmi2SetInteger(c, &vr, 1, &n),
            };
            assert_eq!(status, fmi2Status_fmi2OK, "setting {name} = {value}");
        }
        let before = records.lock().unwrap().len();
        let status = lib.fmi2ExitInitializationMode(c);
        let errors = records.lock().unwrap()[before..]
            .iter()
            .filter(|r| r.status == fmi2Status_fmi2Error)
            .inspect(|r| assert_eq!(r.category.as_deref(), Some("logStatusError")))
            .map(|r| r.message.clone())
            .collect();
        assert_eq!(lib.fmi2Reset(c), fmi2Status_fmi2OK);
        assert_eq!(lib.fmi2SetupExperiment(c, 0, 0.0, 0.0, 0, 0.0), 0);
        assert_eq!(lib.fmi2EnterInitializationMode(c), 0);
        assert_eq!(lib.fmi2ExitInitializationMode(c), 0, "defaults after reset");
        lib.fmi2FreeInstance(c);
        (status, errors)
    };
    (status, errors)
}

/// `settings` must be refused, the log naming the last one (`name = value`) and `reason`.
fn assert_refused(fmu: &RawFmu, settings: &[(&str, Value)], reason: &str) {
    let (status, errors) = exit_with(fmu, settings);
    let (name, value) = settings.last().unwrap();
    assert_eq!(
        status, fmi2Status_fmi2Error,
        "{} accepted {settings:?}",
        fmu.identifier
    );
    let expected = format!("{name} = {value}");
    assert!(
        errors
            .iter()
            .any(|m| m.contains("fmi2ExitInitializationMode")
                && m.contains(&expected)
                && m.contains(reason)),
        "{}: no error naming '{expected}' and '{reason}' in {errors:?}",
        fmu.identifier
    );
}

fn assert_accepted(fmu: &RawFmu, settings: &[(&str, Value)]) {
    let (status, errors) = exit_with(fmu, settings);
    assert_eq!(status, fmi2Status_fmi2OK, "{settings:?}: {errors:?}");
}

use Value::{Int, Real};

const MUST_BE_POSITIVE: &str = "must be finite and > 0";

#[test]
fn journal_bearing_refuses_out_of_range_parameters() {
    let [bearing, _] = raw_fmus();
    for name in ["D", "L", "c", "mu"] {
        for value in [0.0, -0.01, f64::NAN, f64::INFINITY] {
            assert_refused(&bearing, &[(name, Real(value))], MUST_BE_POSITIVE);
        }
    }
    assert_refused(
        &bearing,
        &[("c", Real(0.011))],
        "must be smaller than the journal radius",
    );
    // The mesh is checked whatever film model is selected, so a bad value never lies dormant.
    for model in 1..=4 {
        let model = ("model", Int(model));
        for name in ["n_theta", "n_z"] {
            for n in [3, 0, -5] {
                assert_refused(&bearing, &[model, (name, Int(n))], "must be >= 4");
            }
        }
        assert_refused(
            &bearing,
            &[model, ("n_theta", Int(1 << 20)), ("n_z", Int(1 << 12))],
            "mesh too large",
        );
        assert_refused(
            &bearing,
            &[model, ("quadrature_points", Int(100_001))],
            "must be in 1..=100000",
        );
        for accuracy in [0.0, 9e-5, 0.11, -0.01, f64::NAN, f64::INFINITY] {
            assert_refused(
                &bearing,
                &[model, ("accuracy", Real(accuracy))],
                "must be in [1e-4, 0.1]",
            );
        }
    }
    for (name, values) in [
        ("model", [0, 5, -1]),
        ("quadrature", [0, 3, i32::MAX]),
        ("cavitation", [0, 4, i32::MIN]),
        ("mesh", [0, 4, -1]),
    ] {
        for value in values {
            assert_refused(&bearing, &[(name, Int(value))], "must be one of");
        }
    }
    // The boundaries themselves are fine.
    assert_accepted(
        &bearing,
        &[("model", Int(4)), ("n_theta", Int(4)), ("n_z", Int(4))],
    );
    assert_accepted(
        &bearing,
        &[("quadrature", Int(2)), ("quadrature_points", Int(100_000))],
    );
    for mesh in 1..=3 {
        for accuracy in [1e-4, 0.1] {
            assert_accepted(
                &bearing,
                &[
                    ("model", Int(4)),
                    ("mesh", Int(mesh)),
                    ("accuracy", Real(accuracy)),
                ],
            );
        }
    }
}

#[test]
fn slider_crank_refuses_out_of_range_parameters() {
    let [_, crank] = raw_fmus();
    for name in CRANK_POSITIVE {
        for value in [0.0, -1.0, f64::NAN] {
            assert_refused(&crank, &[(name, Real(value))], MUST_BE_POSITIVE);
        }
    }
    assert_refused(
        &crank,
        &[("rod_length", Real(0.04))],
        "must be longer than the crank",
    );
    assert_refused(&crank, &[("rod_com", Real(0.3))], "within the rod");
    assert_refused(&crank, &[("g", Real(-9.81))], "must be finite and >= 0");
    assert_refused(
        &crank,
        &[("crank_speed_0", Real(f64::NAN))],
        "must be finite",
    );
    for value in [0.0, 1.0, 1.5, f64::NAN] {
        assert_refused(&crank, &[("tolerance", Real(value))], "must be in (0, 1)");
    }
    for (name, values) in [("gravity_direction", [0, 4]), ("drive", [0, 3])] {
        for value in values {
            assert_refused(&crank, &[(name, Int(value))], "is invalid: must be 1 =");
        }
    }
    assert_accepted(
        &crank,
        &[
            ("gravity_direction", Int(3)),
            ("drive", Int(2)),
            ("g", Real(0.0)),
        ],
    );
}

/// The oil supply's parameters are checked whatever supply and model are selected (so a bad
/// value never lies dormant): pressure ≥ 0 and finite, 1..=8 grooves, a finite angle, and a
/// width > 0 that leaves land between equally spaced grooves.
#[test]
fn journal_bearing_refuses_bad_supply_parameters() {
    let [bearing, _] = raw_fmus();
    for supply in 1..=3 {
        let supply = ("supply", Int(supply));
        for value in [-1.0, f64::NAN, f64::INFINITY] {
            assert_refused(
                &bearing,
                &[supply, ("supply_pressure", Real(value))],
                "must be finite and >= 0",
            );
        }
        for value in [0, 9, -2] {
            assert_refused(
                &bearing,
                &[supply, ("groove_count", Int(value))],
                "must be in 1..=8",
            );
        }
        assert_refused(
            &bearing,
            &[supply, ("groove_angle", Real(f64::NAN))],
            "must be finite",
        );
        for value in [0.0, -0.1, f64::NAN, std::f64::consts::PI] {
            // π with the default two grooves: they would touch.
            assert_refused(
                &bearing,
                &[supply, ("groove_width", Real(value))],
                "grooves may not overlap",
            );
        }
        assert_refused(
            &bearing,
            &[
                supply,
                ("groove_count", Int(8)),
                ("groove_width", Real(std::f64::consts::TAU / 8.0)),
            ],
            "grooves may not overlap",
        );
    }
    for value in [0, 4, -1] {
        assert_refused(&bearing, &[("supply", Int(value))], "must be one of");
    }
    assert_accepted(
        &bearing,
        &[
            ("model", Int(4)),
            ("supply", Int(3)),
            ("supply_pressure", Real(2e5)),
            ("groove_count", Int(8)),
            ("groove_width", Real(0.7)),
            ("groove_angle", Real(-12.0)),
        ],
    );
}

/// The mass-conserving options: ambient_pressure >= 0 and finite, initial_fill in [0, 1]
/// (checked whatever model is selected), and cavitation = mass_conserving only with the
/// finite model, whose cells carry the film content the short-bearing closed forms have not;
/// ambient_pressure other than 0 with every finite cavitation option, not with the others.
#[test]
fn journal_bearing_refuses_bad_mass_conserving_parameters() {
    let [bearing, _] = raw_fmus();
    for model in 1..=4 {
        let model = ("model", Int(model));
        for value in [-1.0, -1e-300, f64::NAN, f64::INFINITY] {
            assert_refused(
                &bearing,
                &[model, ("ambient_pressure", Real(value))],
                "must be finite and >= 0",
            );
        }
        for value in [-0.01, 1.0 + 1e-12, 2.0, f64::NAN, f64::INFINITY] {
            assert_refused(
                &bearing,
                &[model, ("initial_fill", Real(value))],
                "must be in [0, 1]",
            );
        }
    }
    for model in 1..=3 {
        assert_refused(
            &bearing,
            &[("model", Int(model)), ("cavitation", Int(3))],
            "mass_conserving needs model = finite",
        );
    }
    for fill in [0.0, 1.0] {
        assert_accepted(
            &bearing,
            &[
                ("model", Int(4)),
                ("cavitation", Int(3)),
                ("ambient_pressure", Real(1e5)),
                ("initial_fill", Real(fill)),
            ],
        );
    }
    // Every cavitation option of the finite model holds the ends at ambient_pressure; the
    // short-bearing models hold them at the cavitation pressure and refuse another value.
    for cavitation in 1..=3 {
        assert_accepted(
            &bearing,
            &[
                ("model", Int(4)),
                ("cavitation", Int(cavitation)),
                ("ambient_pressure", Real(1e5)),
            ],
        );
    }
    for model in 1..=3 {
        assert_refused(
            &bearing,
            &[("model", Int(model)), ("ambient_pressure", Real(1e5))],
            "other than 0 needs model = finite",
        );
    }
}
