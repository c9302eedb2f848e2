//! The oil supply through the real JournalBearing FMU (the `fmi` importer): the parameters reach
//! the model, side_flow and supply_flow are readable, and FMU states with a supply round-trip.
//! Run by `cargo xtask test`, which packages the FMU first.

mod common;

use common::*;
use fmi::fmi2::instance::{CoSimulation, Common, InstanceCS};
use fmi::traits::FmiStatus;
use lubejoint::physics::{
    BearingGeometry, Cavitation, FilmModel, Finite, FiniteOptions, Kinematics, Supply,
};

const INPUT: [f64; 5] = [6e-6, -9e-6, 2e-3, -1e-3, 250.0];
const READ: [&str; 6] = ["F_x", "F_y", "K_xy", "C_yy", "side_flow", "supply_flow"];

/// An initialized finite-model bearing with `settings` (integer and real parameters by name).
fn bearing(
    import: &fmi::fmi2::import::Fmi2Import,
    ints: &[(&str, i32)],
    reals: &[(&str, f64)],
) -> InstanceCS {
    let mut fmu = in_initialization(import, "supply");
    Common::set_integer(&mut fmu, &[vr(import, "model")], &[4]).unwrap();
    for &(name, value) in ints {
        Common::set_integer(&mut fmu, &[vr(import, name)], &[value]).unwrap();
    }
    for &(name, value) in reals {
        Common::set_real(&mut fmu, &[vr(import, name)], &[value]).unwrap();
    }
    Common::exit_initialization_mode(&mut fmu).unwrap();
    Common::set_real(&mut fmu, &vrs(import, &INPUTS), &INPUT).unwrap();
    fmu
}

/// The same evaluation by the library: F, K_xy, C_yy and the two flows.
fn library(options: FiniteOptions) -> [f64; 6] {
    let k = Kinematics::new([INPUT[0], INPUT[1]], [INPUT[2], INPUT[3]], INPUT[4]);
    let (o, c) = Finite::new(BearingGeometry::paper(0.5), options)
        .unwrap()
        .evaluate_linearized(&k)
        .unwrap();
    [
        o.force_n.x,
        o.force_n.y,
        c.stiffness_n_m[(0, 1)],
        c.damping_n_s_m[(1, 1)],
        o.side_flow_m3_s,
        o.supply_flow_m3_s,
    ]
}

/// Every supply parameter set through the FMU gives the library's numbers for that supply (and
/// differs from the periodic film, so the parameter did reach the model).
#[test]
fn supply_parameters_reach_the_model() {
    let import = import();
    let read = vrs(&import, &READ);
    let periodic = {
        let mut fmu = bearing(&import, &[], &[]);
        get_reals(&mut fmu, &read).unwrap()
    };
    assert_eq!(periodic[5], 0.0, "no supply, no supply flow");
    assert!(periodic[4] > 0.0, "side flow {}", periodic[4]);
    let cases = [
        (
            vec![("supply", 2)],
            vec![("supply_pressure", 1.5e5)],
            Supply::MaxFilmLine { pressure_pa: 1.5e5 },
        ),
        (
            vec![("supply", 3), ("groove_count", 3), ("cavitation", 2)],
            vec![
                ("supply_pressure", 2e5),
                ("groove_angle", 0.4),
                ("groove_width", 0.25),
            ],
            Supply::AxialGrooves {
                pressure_pa: 2e5,
                count: 3,
                angle_rad: 0.4,
                width_rad: 0.25,
            },
        ),
    ];
    for (ints, reals, supply) in cases {
        let mut fmu = bearing(&import, &ints, &reals);
        let got = get_reals(&mut fmu, &read).unwrap();
        let cavitation = if ints.contains(&("cavitation", 2)) {
            Cavitation::Clip
        } else {
            Cavitation::Reynolds
        };
        let expected = library(FiniteOptions {
            cavitation,
            supply,
            ..FiniteOptions::default()
        });
        println!("{supply:?}: FMU {got:?}");
        assert_eq!(got, expected, "{supply:?}");
        assert!((got[0] - periodic[0]).abs() > 1e-3 * periodic[0].abs());
        assert!(got[5] > 0.0, "{supply:?}: supply flow {}", got[5]);
    }
}

/// An FMU state taken with a groove supply comes back bit-identical: restored in place after
/// other inputs, and serialized into a second instance with the same parameters.
#[test]
fn fmu_state_with_a_supply_round_trips() {
    let import = import();
    let read = vrs(&import, &READ);
    let input_vrs = vrs(&import, &INPUTS);
    let ints = [("supply", 3), ("groove_count", 2)];
    let reals = [("supply_pressure", 3e5), ("groove_angle", 1.0)];
    let mut fmu = bearing(&import, &ints, &reals);
    fmu.do_step(0.0, 1e-4, true).unwrap();
    let before = get_reals(&mut fmu, &read).unwrap();
    let saved = fmu.get_fmu_state().unwrap();
    let bytes = fmu.serialize_fmu_state(&saved).unwrap();
    Common::set_real(&mut fmu, &input_vrs, &[-1e-5, 2e-6, 0.0, 0.0, 100.0]).unwrap();
    let elsewhere = get_reals(&mut fmu, &read).unwrap();
    assert_ne!(elsewhere, before);
    fmu.set_fmu_state(&saved).ok().unwrap();
    assert_eq!(get_reals(&mut fmu, &read).unwrap(), before, "restored");

    let mut other = bearing(&import, &ints, &reals);
    let moved = other.deserialize_fmu_state(&bytes).unwrap();
    other.set_fmu_state(&moved).ok().unwrap();
    assert_eq!(
        get_reals(&mut other, &read).unwrap(),
        before,
        "deserialized"
    );
    let supply_pa = vr(&import, "supply_pressure");
    assert_eq!(get_reals(&mut other, &[supply_pa]).unwrap(), [3e5]);
}
