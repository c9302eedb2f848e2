//! FMI 2.0 co-simulation export layer: turns a safe [`CoSimModel`] into the FMI 2.0 C ABI.
//!
//! * [`variables`]: the static table of an FMU (variables, units, enumerations, GUID).
//! * [`model`]: the trait a model implements (no unsafe in models).
//! * `instance`, `state`: the FMI state machine and FMU-state handling, in safe Rust.
//! * `abi`: the `#[no_mangle] extern "C"` fmi2 functions; all raw-pointer handling is there.
//! * [`xml`]: generates modelDescription.xml and documentation/index.html from the table.
//!
//! One cdylib serves every FMU of a registry handed to [`export_fmi2!`](crate::export_fmi2)
//! (the layer never names a concrete FMU): fmi2Instantiate picks the model by GUID. There is no global mutable state; every instance owns its model, clock, logger
//! and FMU states, so instances may be used from different threads (one thread at a time per
//! instance, as FMI requires).

#[doc(hidden)] // public only for the export_fmi2! macro
pub mod abi;
mod access;
mod instance;
pub mod logging;
mod machine;
pub mod model;
mod resource;
mod state;
pub mod variables;
pub mod xml;

#[cfg(test)]
mod tests;

pub use machine::{Function, Phase};
pub use model::{CoSimModel, Experiment, ModelEntry, ModelObject, StepError};
pub use resource::parse_resource_location;
pub use variables::*;
