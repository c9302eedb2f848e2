//! The FMI 2.0 co-simulation state machine (standard section 4.2.4) as one table: each fmi2
//! function that takes an instance has one row listing the states in which it may be called.
//! The ABI checks the row before any function body runs (`Instance::call`), so no entry point
//! carries its own list, and the function's name in every log message comes from here too.
#![forbid(unsafe_code)]

use serde::{Deserialize, Serialize};

/// The states of section 4.2.4 that a synchronous slave can be in (it never returns
/// fmi2Pending, so stepInProgress and stepCanceled do not occur).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum Phase {
    Instantiated,
    InitializationMode,
    StepComplete,
    /// After fmi2DoStep answered fmi2Discard ("stepFailed" in the standard's diagram).
    StepFailed,
    Terminated,
    Error,
    Fatal,
}

use Phase::*;

/// Every state but Fatal: "always, but after fmi2Fatal".
const NOT_FATAL: &[Phase] = &[
    Instantiated,
    InitializationMode,
    StepComplete,
    StepFailed,
    Terminated,
    Error,
];
/// The getters (in Error and StepFailed "for debugging", which is why a discarded step keeps
/// its outputs readable).
const READABLE: &[Phase] = &[
    InitializationMode,
    StepComplete,
    StepFailed,
    Terminated,
    Error,
];
/// The setters; which variables in which state is `access::may_set`.
const WRITABLE: &[Phase] = &[Instantiated, InitializationMode, StepComplete];
/// The fmi2GetXXXStatus functions.
const STATUS: &[Phase] = &[StepComplete, StepFailed, Terminated];

macro_rules! functions {
    ($($variant:ident => $allowed:expr),* $(,)?) => {
        /// An fmi2 function that operates on an instance.
        #[derive(Debug, Clone, Copy, PartialEq, Eq)]
        pub enum Function {
            $($variant),*
        }

        impl Function {
            pub const ALL: &'static [Function] = &[$(Function::$variant),*];

            /// The exported C name, e.g. `fmi2DoStep`.
            pub fn name(self) -> &'static str {
                match self {
                    $(Function::$variant => concat!("fmi2", stringify!($variant))),*
                }
            }

            /// The states in which the standard allows the call.
            pub fn allowed(self) -> &'static [Phase] {
                match self {
                    $(Function::$variant => $allowed),*
                }
            }
        }
    };
}

// The table. fmi2FreeInstance is also accepted in Fatal (the only call the standard leaves
// after fmi2Fatal); the ABI handles it without the table for that reason.
functions! {
    FreeInstance => NOT_FATAL,
    SetDebugLogging => NOT_FATAL,
    SetupExperiment => &[Instantiated],
    EnterInitializationMode => &[Instantiated],
    ExitInitializationMode => &[InitializationMode],
    Terminate => &[StepComplete, StepFailed],
    Reset => NOT_FATAL,
    GetReal => READABLE,
    GetInteger => READABLE,
    GetBoolean => READABLE,
    GetString => READABLE,
    SetReal => WRITABLE,
    SetInteger => WRITABLE,
    SetBoolean => WRITABLE,
    SetString => WRITABLE,
    GetFMUstate => NOT_FATAL,
    SetFMUstate => NOT_FATAL,
    FreeFMUstate => NOT_FATAL,
    SerializedFMUstateSize => NOT_FATAL,
    SerializeFMUstate => NOT_FATAL,
    DeSerializeFMUstate => NOT_FATAL,
    GetDirectionalDerivative => READABLE,
    SetRealInputDerivatives => WRITABLE,
    GetRealOutputDerivatives => &[StepComplete, StepFailed, Terminated, Error],
    DoStep => &[StepComplete],
    // Allowed only in stepInProgress, which a slave that never returns fmi2Pending never enters.
    CancelStep => &[],
    GetStatus => STATUS,
    GetRealStatus => STATUS,
    GetIntegerStatus => STATUS,
    GetBooleanStatus => STATUS,
    GetStringStatus => STATUS,
}

impl Function {
    pub fn allows(self, phase: Phase) -> bool {
        self.allowed().contains(&phase)
    }

    /// Why the call is refused in `phase` (for the log).
    pub fn refusal(self, phase: Phase) -> String {
        match self.allowed() {
            [] => format!(
                "not allowed in state {phase:?}: only allowed while a step is in progress, and \
                 this FMU steps synchronously (it never returns fmi2Pending)"
            ),
            allowed => format!("not allowed in state {phase:?} (allowed in {allowed:?})"),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_are_the_exported_symbols() {
        assert_eq!(Function::DoStep.name(), "fmi2DoStep");
        assert_eq!(
            Function::DeSerializeFMUstate.name(),
            "fmi2DeSerializeFMUstate"
        );
        assert_eq!(Function::ALL.len(), 31);
    }

    #[test]
    fn a_discarded_step_can_report_terminate_reset_and_restore() {
        // FMI 2.0 section 4.2.4: from stepFailed the master may read outputs and status,
        // terminate, reset or restore a state, but not step or set inputs.
        for f in [
            Function::GetReal,
            Function::GetRealStatus,
            Function::GetBooleanStatus,
            Function::GetStatus,
            Function::Terminate,
            Function::Reset,
            Function::SetFMUstate,
        ] {
            assert!(f.allows(StepFailed), "{}", f.name());
        }
        for f in [Function::DoStep, Function::SetReal] {
            assert!(!f.allows(StepFailed), "{}", f.name());
        }
    }
}
