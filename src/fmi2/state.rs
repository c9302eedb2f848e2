//! FMU states: fmi2GetFMUstate/SetFMUstate/FreeFMUstate and their serialized form.
//!
//! A state is a deep copy of the model (so a Finite model's warm start travels with it) plus
//! the instance's clock and state-machine phase, so restoring a state taken before an error is
//! the recovery the standard describes. States are owned by the instance that made them, kept
//! by handle; any other pointer is rejected, and none is ever dereferenced (no unsafe here).
#![forbid(unsafe_code)]

use super::instance::{Clock, Instance, Status};
use super::machine::Phase;
use super::model::ModelObject;
use serde::{Deserialize, Serialize};

pub struct SavedState {
    model: Box<dyn ModelObject>,
    phase: Phase,
    clock: Clock,
}

/// Byte layout of a serialized state (postcard). postcard is not self-describing: it decodes
/// a struct by the reader's field list, so bytes written by another layout are misread rather
/// than refused (and `#[serde(default)]` never applies). `WIRE_FORMAT` therefore changes
/// whenever this struct or any serialized field of a model (its parameters, inputs, film)
/// changes, and the header (`magic`, `format`) is read and checked on its own before the rest.
/// tests/fmi_state_format.rs keeps a state of the current format as a fixture and fails when
/// the bytes change without a bump.
#[derive(Serialize, Deserialize)]
struct Wire {
    magic: [u8; 4],
    format: u16,
    guid: String,
    phase: Phase,
    clock: Clock,
    model: Vec<u8>,
}

const WIRE_MAGIC: [u8; 4] = *b"LJst";
const WIRE_FORMAT: u16 = 4;

/// The first fields of [`Wire`], whose layout never changes, so any state can be told apart.
#[derive(Deserialize)]
struct Header {
    magic: [u8; 4],
    format: u16,
}

impl Instance {
    fn snapshot(&self) -> SavedState {
        SavedState {
            model: self.model.clone_box(),
            phase: self.phase,
            clock: self.clock,
        }
    }

    /// Registers a new state and returns its handle, which the ABI hands to the master as the
    /// opaque fmi2FMUstate. The handle is the address of the boxed state: unique in the process
    /// while the state lives (so another instance's state is recognised as foreign), never
    /// dereferenced (a handle is only a key of `states`).
    fn adopt(&mut self, state: SavedState) -> usize {
        let state = Box::new(state);
        let handle = &*state as *const SavedState as usize;
        self.states.insert(handle, state);
        handle
    }

    /// The state with `handle`, if this instance created it and has not freed it.
    fn state_mut(&mut self, handle: usize) -> Result<&mut SavedState, Status> {
        if !self.states.contains_key(&handle) {
            let message = format!(
                "FMU state {handle:#x} was not created by this instance (or was already freed)"
            );
            return Err(self.fail(&message));
        }
        Ok(self.states.get_mut(&handle).expect("checked above"))
    }

    /// fmi2GetFMUstate: `existing` = 0 asks for a new state, else the state to overwrite.
    pub fn get_state(&mut self, existing: usize) -> Result<usize, Status> {
        let snapshot = self.snapshot();
        if existing == 0 {
            return Ok(self.adopt(snapshot));
        }
        *self.state_mut(existing)? = snapshot;
        Ok(existing)
    }

    pub fn set_state(&mut self, handle: usize) -> Status {
        let (model, phase, clock) = match self.state_mut(handle) {
            Ok(state) => (state.model.clone_box(), state.phase, state.clock),
            Err(status) => return status,
        };
        self.model = model;
        self.phase = phase;
        self.clock = clock;
        self.event(&format!("restored FMU state (t = {})", clock.time_s));
        Status::Ok
    }

    pub fn free_state(&mut self, handle: usize) -> Status {
        if handle == 0 {
            return Status::Ok; // freeing NULL is a no-op, as with free()
        }
        match self.states.remove(&handle) {
            Some(_) => Status::Ok,
            None => self.state_mut(handle).err().unwrap_or(Status::Error),
        }
    }

    pub fn serialize_state(&mut self, handle: usize) -> Result<Vec<u8>, Status> {
        let guid = self.info().guid.to_owned();
        let state = self.state_mut(handle)?;
        let wire = state.model.to_bytes().map(|model| Wire {
            magic: WIRE_MAGIC,
            format: WIRE_FORMAT,
            guid,
            phase: state.phase,
            clock: state.clock,
            model,
        });
        match wire.and_then(|w| postcard::to_stdvec(&w).map_err(|e| e.to_string())) {
            Ok(bytes) => Ok(bytes),
            Err(message) => Err(self.fail(&message)),
        }
    }

    /// fmi2DeSerializeFMUstate: `existing` as in [`Instance::get_state`].
    pub fn deserialize_state(&mut self, bytes: &[u8], existing: usize) -> Result<usize, Status> {
        let state = match self.decode(bytes) {
            Ok(state) => state,
            Err(message) => return Err(self.fail(&message)),
        };
        if existing == 0 {
            return Ok(self.adopt(state));
        }
        *self.state_mut(existing)? = state;
        Ok(existing)
    }

    fn decode(&self, bytes: &[u8]) -> Result<SavedState, String> {
        let header: Header = postcard::from_bytes(bytes)
            .map_err(|e| format!("not a serialized FMU state of this FMU: {e}"))?;
        if header.magic != WIRE_MAGIC {
            return Err(format!(
                "not a serialized FMU state of this FMU: it starts with {:?}, expected {:?}",
                header.magic, WIRE_MAGIC
            ));
        }
        if header.format != WIRE_FORMAT {
            return Err(format!(
                "serialized FMU state version mismatch: format {}, expected {WIRE_FORMAT} \
                 (written by another release of this FMU, whose layout this one cannot read)",
                header.format
            ));
        }
        let damaged =
            |e: String| format!("serialized FMU state (format {WIRE_FORMAT}) is damaged: {e}");
        let (wire, rest): (Wire, _) =
            postcard::take_from_bytes(bytes).map_err(|e| damaged(e.to_string()))?;
        if !rest.is_empty() {
            return Err(damaged(format!("{} bytes after its end", rest.len())));
        }
        if wire.guid != self.info().guid {
            return Err(format!(
                "serialized FMU state belongs to GUID {}, this instance is {}",
                wire.guid,
                self.info().guid
            ));
        }
        if wire.phase == Phase::Fatal {
            return Err("serialized FMU state is in state Fatal".into());
        }
        Ok(SavedState {
            model: self.model.decode_same_type(&wire.model)?,
            phase: wire.phase,
            clock: wire.clock,
        })
    }
}
