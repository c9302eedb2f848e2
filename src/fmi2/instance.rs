//! One FMU instance: the FMI 2.0 co-simulation state machine around a [`ModelObject`].
//!
//! Everything here is safe Rust; `abi` turns C pointers into slices before calling in. Every
//! call that returns fmi2Error logs why and moves the instance to the Error state, as the
//! standard prescribes (afterwards only getters for debugging, fmi2Reset, fmi2SetFMUstate and
//! fmi2FreeInstance are allowed).

use super::logging::{Category, Level, Logger};
use super::model::{ModelObject, StepError};
use super::variables::ModelInfo;
use serde::{Deserialize, Serialize};
use std::collections::HashSet;
use std::ffi::CString;
use std::panic::{catch_unwind, AssertUnwindSafe};
use std::path::PathBuf;

/// The states of FMI 2.0 section 4.2.4 that a synchronous slave can be in (it never returns
/// fmi2Pending, so stepInProgress and stepCanceled do not occur).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum Phase {
    Instantiated,
    InitializationMode,
    StepComplete,
    StepFailed,
    Terminated,
    Error,
    Fatal,
}

use Phase::*;

/// Every state but Fatal (the functions the standard allows "always but after fmi2Fatal").
pub const NOT_FATAL: &[Phase] = &[
    Instantiated,
    InitializationMode,
    StepComplete,
    StepFailed,
    Terminated,
    Error,
];
/// Where fmi2GetXXX and fmi2GetDirectionalDerivative may be called (Error: for debugging).
pub const READABLE: &[Phase] = &[
    InitializationMode,
    StepComplete,
    StepFailed,
    Terminated,
    Error,
];
/// Where fmi2SetXXX may be called at all (which variables: see `may_set`).
pub const WRITABLE: &[Phase] = &[Instantiated, InitializationMode, StepComplete];
/// Where the fmi2GetXXXStatus functions may be called.
pub const STATUS_READABLE: &[Phase] = &[StepComplete, StepFailed, Terminated];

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
    resource_dir: Option<PathBuf>,
    /// Backing store for the pointers fmi2GetString hands out (valid until the next call).
    pub(super) strings: Vec<CString>,
    /// Addresses of the FMU states this instance created and has not freed, so a foreign or
    /// stale pointer is rejected instead of dereferenced.
    pub(super) states: HashSet<usize>,
}

impl Instance {
    pub fn new(model: Box<dyn ModelObject>, logger: Logger, resource_dir: Option<PathBuf>) -> Self {
        Self {
            magic: INSTANCE_MAGIC,
            model,
            phase: Instantiated,
            clock: Clock::new(),
            logger,
            resource_dir,
            strings: Vec::new(),
            states: HashSet::new(),
        }
    }

    pub fn info(&self) -> &'static ModelInfo {
        self.model.info()
    }

    pub fn log(&self, level: Level, message: &str) {
        self.logger.log(level, message);
    }

    pub fn event(&self, message: &str) {
        if self.logger.is_enabled(Category::Events) {
            self.logger.log(Level::Info, message);
        }
    }

    /// Logs `func: message` and enters the Error state (Fatal stays Fatal).
    pub fn fail(&mut self, func: &str, message: &str) -> Status {
        self.log(Level::Error, &format!("{func}: {message}"));
        if self.phase != Fatal {
            self.phase = Error;
        }
        Status::Error
    }

    /// Marks the instance unusable after a failure inside the layer itself.
    pub fn fatal(&mut self, func: &str, message: &str) -> Status {
        self.phase = Fatal;
        self.log(Level::Fatal, &format!("{func}: {message}"));
        Status::Fatal
    }

    /// Fails unless the instance is in one of `allowed`.
    pub fn require(&mut self, func: &str, allowed: &[Phase]) -> Result<(), Status> {
        if allowed.contains(&self.phase) {
            return Ok(());
        }
        if self.phase == Fatal {
            // After fmi2Fatal nothing may be called but fmi2FreeInstance; say so, stay Fatal.
            return Err(self.fatal(
                func,
                "called after fmi2Fatal; only fmi2FreeInstance is allowed",
            ));
        }
        let message = format!(
            "not allowed in state {:?} (allowed in {allowed:?})",
            self.phase
        );
        Err(self.fail(func, &message))
    }

    /// Runs model code, turning a panic into fmi2Error: the model may be half-updated, so the
    /// instance goes to Error, from which fmi2Reset or fmi2SetFMUstate replace the model whole.
    pub fn call_model<T>(
        &mut self,
        func: &str,
        f: impl FnOnce(&mut dyn ModelObject) -> T,
    ) -> Result<T, Status> {
        match catch_unwind(AssertUnwindSafe(|| f(self.model.as_mut()))) {
            Ok(value) => Ok(value),
            Err(payload) => {
                let message = format!("model panicked: {}", panic_message(payload.as_ref()));
                Err(self.fail(func, &message))
            }
        }
    }

    // ---------------------------------------------------------------- life cycle

    pub fn set_debug_logging(&mut self, on: bool, names: &[&str]) -> Status {
        const F: &str = "fmi2SetDebugLogging";
        if let Err(status) = self.require(F, NOT_FATAL) {
            return status;
        }
        let mut categories = Vec::with_capacity(names.len());
        for name in names {
            match Category::from_name(name) {
                Some(category) => categories.push(category),
                None => return self.fail(F, &format!("unknown log category '{name}'")),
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
        const F: &str = "fmi2SetupExperiment";
        if let Err(status) = self.require(F, &[Instantiated]) {
            return status;
        }
        if !start_time_s.is_finite() {
            return self.fail(F, &format!("startTime = {start_time_s} is not finite"));
        }
        if let Some(stop) = stop_time_s {
            if stop.is_nan() || stop < start_time_s {
                return self.fail(
                    F,
                    &format!("stopTime = {stop} < startTime = {start_time_s}"),
                );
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
        const F: &str = "fmi2EnterInitializationMode";
        if let Err(status) = self.require(F, &[Instantiated]) {
            return status;
        }
        let mut status = Status::Ok;
        if !self.clock.experiment_set_up {
            self.log(
                Level::Warning,
                &format!(
                    "{F}: fmi2SetupExperiment was not called; using startTime = 0 and no stopTime"
                ),
            );
            status = Status::Warning;
        }
        match self.call_model(F, |m| m.enter_initialization()) {
            Ok(Ok(())) => {}
            Ok(Err(message)) => return self.fail(F, &message),
            Err(status) => return status,
        }
        self.phase = InitializationMode;
        self.event("entered initialization mode");
        status
    }

    pub fn exit_initialization_mode(&mut self) -> Status {
        const F: &str = "fmi2ExitInitializationMode";
        if let Err(status) = self.require(F, &[InitializationMode]) {
            return status;
        }
        match self.call_model(F, |m| m.exit_initialization()) {
            Ok(Ok(())) => {}
            Ok(Err(message)) => return self.fail(F, &message),
            Err(status) => return status,
        }
        self.phase = StepComplete;
        self.event("initialization done");
        Status::Ok
    }

    pub fn terminate(&mut self) -> Status {
        const F: &str = "fmi2Terminate";
        if let Err(status) = self.require(F, &[StepComplete, StepFailed]) {
            return status;
        }
        self.phase = Terminated;
        self.event("terminated");
        Status::Ok
    }

    /// Back to the state right after fmi2Instantiate: start values, no experiment. The logging
    /// switches are the master's choice and stay as they are; so do the FMU states.
    pub fn reset(&mut self) -> Status {
        const F: &str = "fmi2Reset";
        if let Err(status) = self.require(F, NOT_FATAL) {
            return status;
        }
        match self.call_model(F, |m| m.fresh()) {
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
        const F: &str = "fmi2DoStep";
        if let Err(status) = self.require(F, &[StepComplete]) {
            return status;
        }
        if !time_s.is_finite() || !step_s.is_finite() || step_s <= 0.0 {
            let message = format!(
                "currentCommunicationPoint = {time_s}, communicationStepSize = {step_s}: \
                 both must be finite and the step > 0"
            );
            return self.fail(F, &message);
        }
        if !(time_s + step_s).is_finite() {
            let message = format!(
                "currentCommunicationPoint + communicationStepSize = {time_s} + {step_s} \
                 overflows"
            );
            return self.fail(F, &message);
        }
        let tolerance = self.clock.tolerance_s(step_s);
        if (time_s - self.clock.time_s).abs() > tolerance {
            let message = format!(
                "currentCommunicationPoint = {time_s} does not match the instance's time {}",
                self.clock.time_s
            );
            return self.fail(F, &message);
        }
        if let Some(stop) = self.clock.stop_time_s {
            if time_s + step_s > stop + tolerance {
                let message = format!(
                    "step to {} goes past stopTime = {stop} (fmi2SetupExperiment)",
                    time_s + step_s
                );
                return self.fail(F, &message);
            }
        }
        match self.call_model(F, |m| m.do_step(time_s, step_s)) {
            Ok(Ok(())) => {
                // Adopt the master's clock so rounding differences cannot accumulate.
                self.clock.time_s = time_s + step_s;
                self.clock.last_successful_time_s = self.clock.time_s;
                Status::Ok
            }
            Ok(Err(StepError::Discard(message))) => {
                self.log(Level::Discard, &format!("{F} at t = {time_s}: {message}"));
                self.clock.last_successful_time_s = self.clock.time_s;
                self.phase = StepFailed;
                Status::Discard
            }
            Ok(Err(StepError::Error(message))) => {
                self.fail(F, &format!("at t = {time_s}: {message}"))
            }
            Err(status) => status,
        }
    }

    pub fn last_successful_time(&mut self, func: &str) -> Result<f64, Status> {
        self.require(func, STATUS_READABLE)?;
        Ok(self.clock.last_successful_time_s)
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
