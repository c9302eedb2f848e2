//! fmi2Get/Set/FreeFMUstate and the serialization functions.

use super::{null_argument, slice, with_instance};
use crate::fmi2::instance::Status;
use crate::fmi2::machine::Function;
use fmi_sys::fmi2::*;

/// # Safety
/// `FMUstate` is NULL or valid for reading and writing one pointer.
#[no_mangle]
pub unsafe extern "C" fn fmi2GetFMUstate(
    c: fmi2Component,
    FMUstate: *mut fmi2FMUstate,
) -> fmi2Status {
    with_instance(c, Function::GetFMUstate, |instance| {
        if FMUstate.is_null() {
            return null_argument(instance, "FMUstate");
        }
        // SAFETY: non-NULL and valid by the contract above.
        let existing = unsafe { *FMUstate } as usize;
        match instance.get_state(existing) {
            Ok(address) => {
                // SAFETY: as above.
                unsafe { *FMUstate = address as fmi2FMUstate };
                Status::Ok
            }
            Err(status) => status,
        }
    })
}

#[no_mangle]
pub extern "C" fn fmi2SetFMUstate(c: fmi2Component, FMUstate: fmi2FMUstate) -> fmi2Status {
    with_instance(c, Function::SetFMUstate, |instance| {
        if FMUstate.is_null() {
            return null_argument(instance, "FMUstate");
        }
        instance.set_state(FMUstate as usize)
    })
}

/// # Safety
/// `FMUstate` is NULL or valid for reading and writing one pointer.
#[no_mangle]
pub unsafe extern "C" fn fmi2FreeFMUstate(
    c: fmi2Component,
    FMUstate: *mut fmi2FMUstate,
) -> fmi2Status {
    with_instance(c, Function::FreeFMUstate, |instance| {
        if FMUstate.is_null() {
            return null_argument(instance, "FMUstate");
        }
        // SAFETY: non-NULL and valid by the contract above.
        let status = instance.free_state(unsafe { *FMUstate } as usize);
        if status == Status::Ok {
            // SAFETY: as above.
            unsafe { *FMUstate = std::ptr::null_mut() };
        }
        status
    })
}

/// # Safety
/// `size` is NULL or valid for writing.
#[no_mangle]
pub unsafe extern "C" fn fmi2SerializedFMUstateSize(
    c: fmi2Component,
    FMUstate: fmi2FMUstate,
    size: *mut usize,
) -> fmi2Status {
    with_instance(c, Function::SerializedFMUstateSize, |instance| {
        if size.is_null() {
            return null_argument(instance, "size");
        }
        match instance.serialize_state(FMUstate as usize) {
            Ok(bytes) => {
                // SAFETY: non-NULL and valid by the contract above.
                unsafe { *size = bytes.len() };
                Status::Ok
            }
            Err(status) => status,
        }
    })
}

/// # Safety
/// `serializedState` is NULL or valid for writing `size` bytes.
#[no_mangle]
pub unsafe extern "C" fn fmi2SerializeFMUstate(
    c: fmi2Component,
    FMUstate: fmi2FMUstate,
    serializedState: *mut fmi2Byte,
    size: usize,
) -> fmi2Status {
    with_instance(c, Function::SerializeFMUstate, |instance| {
        if serializedState.is_null() {
            return null_argument(instance, "serializedState");
        }
        let bytes = match instance.serialize_state(FMUstate as usize) {
            Ok(bytes) => bytes,
            Err(status) => return status,
        };
        if size < bytes.len() {
            let message = format!(
                "buffer of {size} bytes is too small, {} needed (fmi2SerializedFMUstateSize)",
                bytes.len()
            );
            return instance.fail(&message);
        }
        // SAFETY: non-NULL, `size` >= len writable bytes by the contract above; a fresh Vec
        // cannot overlap the master's buffer.
        unsafe {
            std::ptr::copy_nonoverlapping(bytes.as_ptr(), serializedState as *mut u8, bytes.len())
        };
        Status::Ok
    })
}

/// # Safety
/// `serializedState` holds `size` bytes; `FMUstate` is NULL or valid for reading and writing
/// one pointer.
#[no_mangle]
pub unsafe extern "C" fn fmi2DeSerializeFMUstate(
    c: fmi2Component,
    serializedState: *const fmi2Byte,
    size: usize,
    FMUstate: *mut fmi2FMUstate,
) -> fmi2Status {
    with_instance(c, Function::DeSerializeFMUstate, |instance| {
        // SAFETY: contract above.
        let Some(bytes) = (unsafe { slice(serializedState as *const u8, size) }) else {
            return null_argument(instance, "serializedState");
        };
        if FMUstate.is_null() {
            return null_argument(instance, "FMUstate");
        }
        // SAFETY: non-NULL and valid by the contract above.
        let existing = unsafe { *FMUstate } as usize;
        match instance.deserialize_state(bytes, existing) {
            Ok(address) => {
                // SAFETY: as above.
                unsafe { *FMUstate = address as fmi2FMUstate };
                Status::Ok
            }
            Err(status) => status,
        }
    })
}
