//! One FMU instance: the FMI 2.0 co-simulation state machine around a [`ModelObject`].
//!
//! Everything here is safe Rust; `abi` turns C pointers into slices before calling in, through
//! [`Instance::call`], which checks the state table of [`super::machine`] first. Every call
//! that returns fmi2Error logs why and moves the instance to the Error state, as the standard
//! prescribes (afterwards only getters for debugging, fmi2Reset, fmi2SetFMUstate and
//! fmi2FreeInstance are allowed).
#![forbid(unsafe_code)]

use super::logging::{Category, Level, Logger};
use super::machine::{Function, Phase};
use super::model::{Experiment, ModelObject, StepError};
use super::state::SavedState;
use super::variables::ModelInfo;
use serde::{Deserialize, Serialize};
use std::collections::HashMap;
use std::ffi::CString;
use std::panic::{catch_unwind, AssertUnwindSafe};
use std::path::PathBuf;
use Phase::*;

/// Result of an FMI call, converted to fmi2Status at the ABI.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Status {
    Ok,
    Warning,
    Discard,
    Error,
    Fatal,
}

/// The experiment set up by fmi2SetupExperiment and the time reached.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Clock {
    pub time_s: f64,
    pub start_time_s: f64,
    pub stop_time_s: Option<f64>,
    pub tolerance: Option<f64>,
    pub last_successful_time_s: f64,
    pub experiment_set_up: bool,
}

impl Clock {
    fn new() -> Self {
        Self {
            time_s: 0.0,
            start_time_s: 0.0,
            stop_time_s: None,
            tolerance: None,
            last_successful_time_s: 0.0,
            experiment_set_up: false,
        }
    }

    /// How far the master's communication point may be from ours: a few rounding errors of
    /// the time value, but always well below half a step so a skipped or repeated step is
    /// caught.
    fn tolerance_s(&self, step_s: f64) -> f64 {
        (1e-9 * self.time_s.abs().max(1.0)).min(0.5 * step_s)
    }
}

/// Written into every live instance and cleared on free, to catch some stale pointers.
pub const INSTANCE_MAGIC: u64 = 0x4c_75_62_65_4a_6f_69_6e; // "LubeJoin"

#[repr(C)]
pub struct Instance {
    /// First field (repr(C)) so the ABI can check it before trusting the rest.
    pub magic: u64,
    pub(super) model: Box<dyn ModelObject>,
    pub(super) phase: Phase,
    pub(super) clock: Clock,
    pub(super) logger: Logger,
    /// The fmi2 function being served, for the log messages and the state check.
    function: Function,
    resource_dir: Option<PathBuf>,
    /// Backing store for the pointers fmi2GetString hands out (valid until the next call).
    pub(super) strings: Vec<CString>,
    /// The FMU states this instance created and has not freed, by handle (see `state.rs`).
    pub(super) states: HashMap<usize, Box<SavedState>>,
}

impl Instance {
    pub fn new(model: Box<dyn ModelObject>, logger: Logger, resource_dir: Option<PathBuf>) -> Self {
        Self {
            magic: INSTANCE_MAGIC,
            model,
            phase: Instantiated,
            clock: Clock::new(),
            logger,
            function: Function::FreeInstance,
            resource_dir,
            strings: Vec::new(),
            states: HashMap::new(),
        }
    }

    pub fn info(&self) -> &'static ModelInfo {
        self.model.info()
    }

    /// Serves one fmi2 call: refuses it unless the state table allows it in the current
    /// state, then runs `body`.
    pub fn call(&mut self, function: Function, body: impl FnOnce(&mut Self) -> Status) -> Status {
        self.function = function;
        if function.allows(self.phase) {
            return body(self);
        }
        if self.phase == Fatal {
            // After fmi2Fatal nothing may be called but fmi2FreeInstance; say so, stay Fatal.
            return self.fatal("called after fmi2Fatal; only fmi2FreeInstance is allowed");
        }
        let message = function.refusal(self.phase);
        self.fail(&message)
    }

    pub fn log(&self, level: Level, message: &str) {
        self.logger.log(level, message);
    }

    pub fn event(&self, message: &str) {
        if self.logger.is_enabled(Category::Events) {
            self.logger.log(Level::Info, message);
        }
    }

    /// Logs `message` under the current function's name, at `level`.
    pub fn report(&self, level: Level, message: &str) {
        self.log(level, &format!("{}: {message}", self.function.name()));
    }

    /// Logs `function: message` and enters the Error state (Fatal stays Fatal).
    pub fn fail(&mut self, message: &str) -> Status {
        self.report(Level::Error, message);
        if self.phase != Fatal {
            self.phase = Error;
        }
        Status::Error
    }

    /// Marks the instance unusable after a failure inside the layer itself.
    pub fn fatal(&mut self, message: &str) -> Status {
        self.phase = Fatal;
        self.report(Level::Fatal, message);
        Status::Fatal
    }

    /// Runs model code, turning a panic into fmi2Error: the model may be half-updated, so the
    /// instance goes to Error, from which fmi2Reset or fmi2SetFMUstate replace the model whole.
    pub fn call_model<T>(
        &mut self,
        f: impl FnOnce(&mut dyn ModelObject) -> T,
    ) -> Result<T, Status> {
        match catch_unwind(AssertUnwindSafe(|| f(self.model.as_mut()))) {
            Ok(value) => Ok(value),
            Err(payload) => {
                let message = format!("model panicked: {}", panic_message(payload.as_ref()));
                Err(self.fail(&message))
            }
        }
    }

    /// Model code whose error message fails the call.
    fn run_model(&mut self, f: impl FnOnce(&mut dyn ModelObject) -> Result<(), String>) -> Status {
        match self.call_model(f) {
            Ok(Ok(())) => Status::Ok,
            Ok(Err(message)) => self.fail(&message),
            Err(status) => status,
        }
    }

    // ---------------------------------------------------------------- life cycle

    pub fn set_debug_logging(&mut self, on: bool, names: &[&str]) -> Status {
        let mut categories = Vec::with_capacity(names.len());
        for name in names {
            match Category::from_name(name) {
                Some(category) => categories.push(category),
                None => return self.fail(&format!("unknown log category '{name}'")),
            }
        }
        self.logger.set(on, &categories);
        Status::Ok
    }

    pub fn setup_experiment(
        &mut self,
        tolerance: Option<f64>,
        start_time_s: f64,
        stop_time_s: Option<f64>,
    ) -> Status {
        if !start_time_s.is_finite() {
            return self.fail(&format!("startTime = {start_time_s} is not finite"));
        }
        if let Some(stop) = stop_time_s {
            if stop.is_nan() || stop < start_time_s {
                return self.fail(&format!("stopTime = {stop} < startTime = {start_time_s}"));
            }
        }
        if let Some(tolerance) = tolerance {
            if !(tolerance.is_finite() && tolerance > 0.0 && tolerance < 1.0) {
                return self.fail(&format!(
                    "tolerance = {tolerance} (toleranceDefined = true) must be in (0, 1)"
                ));
            }
        }
        self.clock = Clock {
            time_s: start_time_s,
            start_time_s,
            stop_time_s,
            tolerance,
            last_successful_time_s: start_time_s,
            experiment_set_up: true,
        };
        Status::Ok
    }

    pub fn enter_initialization_mode(&mut self) -> Status {
        let mut status = Status::Ok;
        if !self.clock.experiment_set_up {
            self.report(
                Level::Warning,
                "fmi2SetupExperiment was not called; using startTime = 0 and no stopTime",
            );
            status = Status::Warning;
        }
        if self.run_model(|m| m.enter_initialization()) != Status::Ok {
            return Status::Error;
        }
        self.phase = InitializationMode;
        self.event("entered initialization mode");
        status
    }

    pub fn exit_initialization_mode(&mut self) -> Status {
        let experiment = Experiment {
            start_time_s: self.clock.start_time_s,
            stop_time_s: self.clock.stop_time_s,
            tolerance: self.clock.tolerance,
        };
        if self.run_model(|m| m.exit_initialization(&experiment)) != Status::Ok {
            return Status::Error;
        }
        self.phase = StepComplete;
        self.event("initialization done");
        Status::Ok
    }

    pub fn terminate(&mut self) -> Status {
        self.phase = Terminated;
        self.event("terminated");
        Status::Ok
    }

    /// Back to the state right after fmi2Instantiate: start values, no experiment. The logging
    /// switches are the master's choice and stay as they are; so do the FMU states.
    pub fn reset(&mut self) -> Status {
        match self.call_model(|m| m.fresh()) {
            Ok(fresh) => self.model = fresh,
            Err(status) => return status,
        }
        self.clock = Clock::new();
        self.phase = Instantiated;
        self.strings.clear();
        self.event("reset to the instantiated state with start values");
        Status::Ok
    }

    pub fn resource_dir(&self) -> Option<&PathBuf> {
        self.resource_dir.as_ref()
    }

    // ---------------------------------------------------------------- stepping

    pub fn do_step(&mut self, time_s: f64, step_s: f64) -> Status {
        if !time_s.is_finite() || !step_s.is_finite() || step_s <= 0.0 {
            let message = format!(
                "currentCommunicationPoint = {time_s}, communicationStepSize = {step_s}: \
                 both must be finite and the step > 0"
            );
            return self.fail(&message);
        }
        if !(time_s + step_s).is_finite() {
            let message = format!(
                "currentCommunicationPoint + communicationStepSize = {time_s} + {step_s} \
                 overflows"
            );
            return self.fail(&message);
        }
        let tolerance = self.clock.tolerance_s(step_s);
        if (time_s - self.clock.time_s).abs() > tolerance {
            let message = format!(
                "currentCommunicationPoint = {time_s} does not match the instance's time {}",
                self.clock.time_s
            );
            return self.fail(&message);
        }
        if let Some(stop) = self.clock.stop_time_s {
            if time_s + step_s > stop + tolerance {
                let message = format!(
                    "step to {} goes past stopTime = {stop} (fmi2SetupExperiment)",
                    time_s + step_s
                );
                return self.fail(&message);
            }
        }
        match self.call_model(|m| m.do_step(time_s, step_s)) {
            Ok(Ok(())) => {
                // Adopt the master's clock so rounding differences cannot accumulate.
                self.clock.time_s = time_s + step_s;
                self.clock.last_successful_time_s = self.clock.time_s;
                Status::Ok
            }
            Ok(Err(StepError::Discard(message))) => {
                self.report(Level::Discard, &format!("at t = {time_s}: {message}"));
                // A model that integrates internally may have committed part of the step.
                let committed = self.model.committed_time_s().unwrap_or(time_s);
                self.clock.last_successful_time_s = committed.clamp(time_s, time_s + step_s);
                self.phase = StepFailed;
                Status::Discard
            }
            Ok(Err(StepError::Error(message))) => self.fail(&format!("at t = {time_s}: {message}")),
            Err(status) => status,
        }
    }

    pub fn last_successful_time(&self) -> f64 {
        self.clock.last_successful_time_s
    }
}

pub fn panic_message(payload: &(dyn std::any::Any + Send)) -> String {
    if let Some(s) = payload.downcast_ref::<&str>() {
        (*s).to_owned()
    } else if let Some(s) = payload.downcast_ref::<String>() {
        s.clone()
    } else {
        "unknown panic payload".to_owned()
    }
}
