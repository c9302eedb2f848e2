//! The safe side of the export layer: what a co-simulation model implements.
//!
//! A model is plain Rust (no unsafe, no pointers). The layer guarantees before calling it that
//! the value reference exists with the right type and that the access is allowed in the current
//! state (causality, variability, FMI state machine), so a model only maps value references to
//! its fields and computes.
#![forbid(unsafe_code)]

use super::variables::{Access, ModelInfo, ValueRef};
use serde::{de::DeserializeOwned, Serialize};

/// Why a communication step did not complete.
#[derive(Debug, Clone, PartialEq)]
pub enum StepError {
    /// The step cannot be computed with these inputs (e.g. film collapse), but the instance is
    /// intact: fmi2Discard. The master may restore an earlier FMU state and retry.
    Discard(String),
    /// The instance cannot continue: fmi2Error.
    Error(String),
}

/// What fmi2SetupExperiment set, handed to the model when initialization ends (the default:
/// no fmi2SetupExperiment call, start at 0 with no stop time or tolerance).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Experiment {
    /// Where the first step starts (startTime; 0 when fmi2SetupExperiment was not called).
    pub start_time_s: f64,
    pub stop_time_s: Option<f64>,
    /// The master's relative tolerance when toleranceDefined, else None.
    pub tolerance: Option<f64>,
}

/// A co-simulation model as the export layer sees it.
///
/// Errors are human-readable messages; the layer logs them through the FMI logger and turns
/// them into fmi2Error. `Default` gives the model with every variable at its start value, which
/// is what fmi2Instantiate and fmi2Reset use.
pub trait CoSimModel: Default + Clone + Send + Serialize + DeserializeOwned + 'static {
    /// The static description (variables, units, GUID).
    const INFO: &'static ModelInfo;

    fn get_real(&mut self, vr: ValueRef) -> Result<f64, String>;
    fn set_real(&mut self, vr: ValueRef, value: f64) -> Result<(), String>;

    /// Called once per fmi2GetXXX with every requested reference (already checked), before
    /// they are read one by one: a model whose outputs come from one costly computation can
    /// choose the computation that serves the whole request (e.g. forces together with their
    /// derivatives) instead of discovering the need value by value. Errors surface through
    /// the reads that follow.
    fn prepare_get(&mut self, _access: Access, _vrs: &[ValueRef]) {}

    /// A warning raised by the reads of the last fmi2GetXXX (e.g. outputs computed but of
    /// doubtful accuracy), taken once per call after them: the layer logs it and the call
    /// answers fmi2Warning.
    fn take_warning(&mut self) -> Option<String> {
        None
    }

    /// Integers and enumerations.
    fn get_integer(&mut self, vr: ValueRef) -> Result<i32, String> {
        Err(format!("no integer variable with value reference {vr}"))
    }
    fn set_integer(&mut self, vr: ValueRef, _value: i32) -> Result<(), String> {
        Err(format!("no integer variable with value reference {vr}"))
    }
    fn get_boolean(&mut self, vr: ValueRef) -> Result<bool, String> {
        Err(format!("no boolean variable with value reference {vr}"))
    }
    fn set_boolean(&mut self, vr: ValueRef, _value: bool) -> Result<(), String> {
        Err(format!("no boolean variable with value reference {vr}"))
    }
    fn get_string(&mut self, vr: ValueRef) -> Result<String, String> {
        Err(format!("no string variable with value reference {vr}"))
    }
    fn set_string(&mut self, vr: ValueRef, _value: &str) -> Result<(), String> {
        Err(format!("no string variable with value reference {vr}"))
    }

    /// Called by fmi2EnterInitializationMode.
    fn enter_initialization(&mut self) -> Result<(), String> {
        Ok(())
    }

    /// Called by fmi2ExitInitializationMode: validate the parameters (the message names the bad
    /// one) and build whatever depends on them, starting at the experiment's start time.
    fn exit_initialization(&mut self, experiment: &Experiment) -> Result<(), String>;

    /// Checks a model decoded by fmi2DeSerializeFMUstate, whose bytes may be corrupted: a
    /// decodable but inconsistent model must be refused here, not fail (or loop) later.
    fn validate_state(&self) -> Result<(), String> {
        Ok(())
    }

    /// Advance from `time_s` by `step_s` (> 0, checked by the layer).
    fn do_step(&mut self, time_s: f64, step_s: f64) -> Result<(), StepError>;

    /// After a discarded step: the time up to which the model has committed the step (its
    /// outputs describe that time), for fmi2LastSuccessfulTime. None: nothing of the step was
    /// committed (the outputs are those at the step's start).
    fn committed_time_s(&self) -> Option<f64> {
        None
    }

    /// `out = J · seed` with `J[i][j] = ∂unknowns[i]/∂knowns[j]` at the current point.
    /// The layer has checked the unknowns are outputs and the knowns inputs, and the lengths.
    fn directional_derivative(
        &mut self,
        _unknowns: &[ValueRef],
        _knowns: &[ValueRef],
        _seed: &[f64],
        _out: &mut [f64],
    ) -> Result<(), String> {
        Err("this FMU does not provide directional derivatives".into())
    }
}

/// Object-safe view of a [`CoSimModel`], so one cdylib can hold any registered model.
/// Implemented for every `CoSimModel`; models never implement it themselves.
pub trait ModelObject: Send {
    fn info(&self) -> &'static ModelInfo;
    fn prepare_get(&mut self, access: Access, vrs: &[ValueRef]);
    fn get_real(&mut self, vr: ValueRef) -> Result<f64, String>;
    fn set_real(&mut self, vr: ValueRef, value: f64) -> Result<(), String>;
    fn take_warning(&mut self) -> Option<String>;
    fn get_integer(&mut self, vr: ValueRef) -> Result<i32, String>;
    fn set_integer(&mut self, vr: ValueRef, value: i32) -> Result<(), String>;
    fn get_boolean(&mut self, vr: ValueRef) -> Result<bool, String>;
    fn set_boolean(&mut self, vr: ValueRef, value: bool) -> Result<(), String>;
    fn get_string(&mut self, vr: ValueRef) -> Result<String, String>;
    fn set_string(&mut self, vr: ValueRef, value: &str) -> Result<(), String>;
    fn enter_initialization(&mut self) -> Result<(), String>;
    fn exit_initialization(&mut self, experiment: &Experiment) -> Result<(), String>;
    fn do_step(&mut self, time_s: f64, step_s: f64) -> Result<(), StepError>;
    fn committed_time_s(&self) -> Option<f64>;
    fn directional_derivative(
        &mut self,
        unknowns: &[ValueRef],
        knowns: &[ValueRef],
        seed: &[f64],
        out: &mut [f64],
    ) -> Result<(), String>;
    /// A model with every variable at its start value (fmi2Reset).
    fn fresh(&self) -> Box<dyn ModelObject>;
    /// Deep copy (fmi2GetFMUstate).
    fn clone_box(&self) -> Box<dyn ModelObject>;
    /// Compact byte form of the whole model (fmi2SerializeFMUstate).
    fn to_bytes(&self) -> Result<Vec<u8>, String>;
    /// Inverse of `to_bytes`: a model of the same type as `self` (fmi2DeSerializeFMUstate).
    fn decode_same_type(&self, bytes: &[u8]) -> Result<Box<dyn ModelObject>, String>;
}

/// postcard: serde-native, compact (varint integers, raw little-endian f64), a documented
/// stable wire format since 1.0, no_std-capable and actively maintained (bincode's future is
/// uncertain). The bytes never leave the process family that wrote them, so a non
/// self-describing format is fine; a version header guards the layout (see `state.rs`).
fn encode<T: Serialize>(value: &T) -> Result<Vec<u8>, String> {
    postcard::to_stdvec(value).map_err(|e| format!("cannot serialize the model state: {e}"))
}

impl<M: CoSimModel> ModelObject for M {
    fn info(&self) -> &'static ModelInfo {
        M::INFO
    }
    fn prepare_get(&mut self, access: Access, vrs: &[ValueRef]) {
        CoSimModel::prepare_get(self, access, vrs)
    }
    fn get_real(&mut self, vr: ValueRef) -> Result<f64, String> {
        CoSimModel::get_real(self, vr)
    }
    fn set_real(&mut self, vr: ValueRef, value: f64) -> Result<(), String> {
        CoSimModel::set_real(self, vr, value)
    }
    fn take_warning(&mut self) -> Option<String> {
        CoSimModel::take_warning(self)
    }
    fn get_integer(&mut self, vr: ValueRef) -> Result<i32, String> {
        CoSimModel::get_integer(self, vr)
    }
    fn set_integer(&mut self, vr: ValueRef, value: i32) -> Result<(), String> {
        CoSimModel::set_integer(self, vr, value)
    }
    fn get_boolean(&mut self, vr: ValueRef) -> Result<bool, String> {
        CoSimModel::get_boolean(self, vr)
    }
    fn set_boolean(&mut self, vr: ValueRef, value: bool) -> Result<(), String> {
        CoSimModel::set_boolean(self, vr, value)
    }
    fn get_string(&mut self, vr: ValueRef) -> Result<String, String> {
        CoSimModel::get_string(self, vr)
    }
    fn set_string(&mut self, vr: ValueRef, value: &str) -> Result<(), String> {
        CoSimModel::set_string(self, vr, value)
    }
    fn enter_initialization(&mut self) -> Result<(), String> {
        CoSimModel::enter_initialization(self)
    }
    fn exit_initialization(&mut self, experiment: &Experiment) -> Result<(), String> {
        CoSimModel::exit_initialization(self, experiment)
    }
    fn do_step(&mut self, time_s: f64, step_s: f64) -> Result<(), StepError> {
        CoSimModel::do_step(self, time_s, step_s)
    }
    fn committed_time_s(&self) -> Option<f64> {
        CoSimModel::committed_time_s(self)
    }
    fn directional_derivative(
        &mut self,
        unknowns: &[ValueRef],
        knowns: &[ValueRef],
        seed: &[f64],
        out: &mut [f64],
    ) -> Result<(), String> {
        CoSimModel::directional_derivative(self, unknowns, knowns, seed, out)
    }
    fn fresh(&self) -> Box<dyn ModelObject> {
        Box::new(M::default())
    }
    fn clone_box(&self) -> Box<dyn ModelObject> {
        Box::new(self.clone())
    }
    fn to_bytes(&self) -> Result<Vec<u8>, String> {
        encode(self)
    }
    fn decode_same_type(&self, bytes: &[u8]) -> Result<Box<dyn ModelObject>, String> {
        let (model, rest): (M, _) = postcard::take_from_bytes(bytes)
            .map_err(|e| format!("cannot deserialize the model state: {e}"))?;
        if !rest.is_empty() {
            // Bytes left over: written by a longer layout than this model's.
            return Err(format!(
                "cannot deserialize the model state: {} bytes after its end",
                rest.len()
            ));
        }
        model
            .validate_state()
            .map_err(|e| format!("the serialized model state is inconsistent: {e}"))?;
        Ok(Box::new(model))
    }
}

/// One entry of the constant registry that fmi2Instantiate searches by GUID.
#[derive(Clone, Copy)]
pub struct ModelEntry {
    pub info: &'static ModelInfo,
    pub create: fn() -> Box<dyn ModelObject>,
}

impl ModelEntry {
    /// The entry for model type `M`.
    pub const fn of<M: CoSimModel>() -> Self {
        fn create<M: CoSimModel>() -> Box<dyn ModelObject> {
            Box::new(M::default())
        }
        Self {
            info: M::INFO,
            create: create::<M>,
        }
    }
}
