//! The safe layer with a model that misbehaves: a panic inside the model must come back as
//! fmi2Error (instance in Error, recoverable by fmi2Reset), never unwind further.

use super::instance::{Instance, Status};
use super::logging::Logger;
use super::machine::{Function, Phase};
use super::model::{CoSimModel, Experiment, StepError};
use super::variables::*;
use serde::{Deserialize, Serialize};
use std::ffi::CString;

const INFO: ModelInfo = ModelInfo {
    model_name: "Panicky",
    model_identifier: "Panicky",
    guid: "{test}",
    description: "panics when x is set to a negative value and stepped",
    units: &[],
    enum_types: &[],
    variables: &[Variable {
        name: "x",
        vr: 0,
        description: "",
        causality: Causality::Input,
        variability: Variability::Continuous,
        ty: VarType::Real {
            unit: None,
            start: Some(1.0),
            min: None,
            max: None,
            nominal: None,
        },
        depends_on: &[],
    }],
    default_experiment: DefaultExperiment {
        start_time: 0.0,
        stop_time: 1.0,
        tolerance: 1e-6,
        step_size: 0.1,
    },
    provides_directional_derivative: false,
    documentation_html: "",
};

#[derive(Clone, Serialize, Deserialize)]
struct Panicky {
    x: f64,
}

impl Default for Panicky {
    fn default() -> Self {
        Self { x: 1.0 }
    }
}

impl CoSimModel for Panicky {
    const INFO: &'static ModelInfo = &INFO;
    fn get_real(&mut self, _: ValueRef) -> Result<f64, String> {
        Ok(self.x)
    }
    fn set_real(&mut self, _: ValueRef, value: f64) -> Result<(), String> {
        self.x = value;
        Ok(())
    }
    fn exit_initialization(&mut self, _: &Experiment) -> Result<(), String> {
        Ok(())
    }
    fn do_step(&mut self, _: f64, _: f64) -> Result<(), StepError> {
        assert!(self.x >= 0.0, "x is negative");
        Ok(())
    }
}

fn initialized() -> Instance {
    let logger = Logger::new(None, std::ptr::null_mut(), CString::new("t").unwrap(), true);
    let mut instance = Instance::new(Box::new(Panicky::default()), logger, None);
    assert_eq!(instance.setup_experiment(None, 0.0, None), Status::Ok);
    assert_eq!(instance.enter_initialization_mode(), Status::Ok);
    assert_eq!(instance.exit_initialization_mode(), Status::Ok);
    instance
}

#[test]
fn a_model_panic_becomes_an_error_and_reset_recovers() {
    let mut instance = initialized();
    let set = |i: &mut Instance, v: f64| {
        i.call(Function::SetReal, |i| {
            i.set_values(Access::Real, &[0], &[v], |m, vr, v| m.set_real(vr, v))
        })
    };
    assert_eq!(set(&mut instance, -1.0), Status::Ok);
    assert_eq!(
        instance.call(Function::DoStep, |i| i.do_step(0.0, 0.1)),
        Status::Error
    );
    assert_eq!(instance.phase, Phase::Error);
    assert_eq!(
        instance.call(Function::DoStep, |i| i.do_step(0.0, 0.1)),
        Status::Error,
        "Error state refuses steps"
    );
    assert_eq!(instance.reset(), Status::Ok);
    assert_eq!(instance.phase, Phase::Instantiated);
    let mut x = [0.0];
    assert_eq!(instance.setup_experiment(None, 0.0, None), Status::Ok);
    assert_eq!(instance.enter_initialization_mode(), Status::Ok);
    let get = instance.call(Function::GetReal, |i| {
        i.get_values(Access::Real, &[0], &mut x, |m, vr| m.get_real(vr))
    });
    assert_eq!((get, x[0]), (Status::Ok, 1.0), "start value restored");
}

#[test]
fn a_state_saved_before_the_panic_restores_step_complete() {
    let mut instance = initialized();
    let saved = instance.get_state(0).unwrap();
    let set = |i: &mut Instance, v: f64| {
        i.call(Function::SetReal, |i| {
            i.set_values(Access::Real, &[0], &[v], |m, vr, v| m.set_real(vr, v))
        })
    };
    assert_eq!(set(&mut instance, -1.0), Status::Ok);
    assert_eq!(
        instance.call(Function::DoStep, |i| i.do_step(0.0, 0.1)),
        Status::Error
    );
    assert_eq!(instance.set_state(saved), Status::Ok);
    assert_eq!(
        instance.call(Function::DoStep, |i| i.do_step(0.0, 0.1)),
        Status::Ok
    );
    assert_eq!(instance.free_state(saved), Status::Ok);
}
