//! The SliderCrank FMU through its real C ABI (the master's `Slave`, i.e. the `fmi` importer):
//! an FMU state restores to bit-identical continuation, and bad parameters are refused.

mod common;

use lubejoint_cosim::master::{MasterError, Slave, StepOutcome};

fn slave() -> Slave {
    Slave::load(&common::fmu_path(common::CRANK_FMU), "crank").unwrap()
}

/// Steps with a stiff linearised force (a spring-damper about e = 0) and returns the outputs.
fn steps(crank: &mut Slave, t0: f64, n: usize, h: f64) -> Vec<[f64; 5]> {
    let inputs = crank.real_refs(&["K_xx", "K_yy", "C_xx", "C_yy"]).unwrap();
    let outputs = crank.real_refs(&["e_x", "e_y", "v_x", "v_y", "q"]).unwrap();
    crank.set_reals(&inputs, &[1e7, 1e7, 1e4, 1e4]).unwrap();
    (0..n)
        .map(|k| {
            assert_eq!(
                crank.do_step(t0 + k as f64 * h, h).unwrap(),
                StepOutcome::Completed
            );
            let mut y = [0.0; 5];
            crank.get_reals(&outputs, &mut y).unwrap();
            y
        })
        .collect()
}

#[test]
fn restored_state_continues_bit_identically() {
    let mut crank = slave();
    crank.enter_init(0.0, 1.0).unwrap();
    crank.exit_init().unwrap();
    let h = 1e-5;
    steps(&mut crank, 0.0, 50, h);
    crank.save_state().unwrap();
    let first = steps(&mut crank, 50.0 * h, 50, h);
    crank.restore_state().unwrap();
    let again = steps(&mut crank, 50.0 * h, 50, h);
    // The mechanism moved (the test would be empty otherwise) and the repeat is exact.
    assert!(first[49][4] > first[0][4]);
    assert_eq!(first, again);
}

#[test]
fn bad_parameters_are_refused_at_exit_initialization() {
    let mut crank = slave();
    crank.enter_init(0.0, 1.0).unwrap();
    crank.set_real_by_name("rod_length", -0.2).unwrap();
    let error = crank.exit_init().unwrap_err();
    assert!(
        matches!(
            error,
            MasterError::FmiCall {
                call: "fmi2ExitInitializationMode",
                ..
            }
        ),
        "{error}"
    );
}
