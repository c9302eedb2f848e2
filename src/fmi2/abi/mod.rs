//! The FMI 2.0 co-simulation C ABI. This module tree is the only place with raw pointers: each
//! function checks its pointers, turns them into references and slices, and calls the safe
//! [`Instance`]. No panic crosses the ABI: every entry runs under `catch_unwind`.
//!
//! Safety contract (the standard's): a non-NULL `fmi2Component` is one returned by
//! fmi2Instantiate and not yet freed, used by one thread at a time; array arguments hold the
//! stated number of elements. A NULL where a pointer is required gives fmi2Error.
#![allow(non_snake_case)] // the exported names are fixed by the standard

pub(crate) mod logger;
mod state;
mod values;

use super::instance::{panic_message, Instance, Status, INSTANCE_MAGIC};
use super::logging::{Level, Logger};
use super::machine::Function;
use super::model::ModelEntry;
use super::resource::parse_resource_location;
use fmi_sys::fmi2::*;
pub use fmi_sys::fmi2::{fmi2Boolean, fmi2CallbackFunctions, fmi2Component, fmi2String, fmi2Type};
use std::ffi::{c_char, CStr, CString};
use std::panic::{catch_unwind, AssertUnwindSafe};

fn to_c(status: Status) -> fmi2Status {
    match status {
        Status::Ok => fmi2Status_fmi2OK,
        Status::Warning => fmi2Status_fmi2Warning,
        Status::Discard => fmi2Status_fmi2Discard,
        Status::Error => fmi2Status_fmi2Error,
        Status::Fatal => fmi2Status_fmi2Fatal,
    }
}

/// Runs `f` on the instance behind `c` if the state table allows `function` now. NULL or a
/// pointer without our magic (freed or foreign) is answered with fmi2Error and nothing logged,
/// since there is no logger to log with. A panic escaping the safe layer means its bookkeeping
/// may be broken: the instance becomes Fatal.
fn with_instance(
    c: fmi2Component,
    function: Function,
    f: impl FnOnce(&mut Instance) -> Status,
) -> fmi2Status {
    let instance = c as *mut Instance;
    // SAFETY: by the contract above `c` is NULL or a live instance; the magic check below is
    // a best-effort guard against stale pointers, not a guarantee.
    if instance.is_null() || unsafe { (*instance).magic } != INSTANCE_MAGIC {
        return fmi2Status_fmi2Error;
    }
    // SAFETY: live instance, exclusively used by this thread for the duration of the call.
    match catch_unwind(AssertUnwindSafe(|| {
        unsafe { &mut *instance }.call(function, f)
    })) {
        Ok(status) => to_c(status),
        Err(payload) => {
            let message = format!("internal panic: {}", panic_message(payload.as_ref()));
            // SAFETY: as above; the closure that held the reference has ended.
            let instance = unsafe { &mut *instance };
            let _ = catch_unwind(AssertUnwindSafe(|| instance.fatal(&message)));
            fmi2Status_fmi2Fatal
        }
    }
}

/// `ptr[..n]`, the empty slice when `n == 0` (NULL allowed then), None for NULL otherwise.
///
/// # Safety
/// A non-NULL `ptr` must point to `n` initialised, aligned elements that stay valid and
/// unaliased for `'a`.
unsafe fn slice<'a, T>(ptr: *const T, n: usize) -> Option<&'a [T]> {
    if n == 0 {
        return Some(&[]);
    }
    if ptr.is_null() || n > isize::MAX as usize / std::mem::size_of::<T>().max(1) {
        return None;
    }
    // SAFETY: the caller's contract.
    Some(unsafe { std::slice::from_raw_parts(ptr, n) })
}

/// Mutable counterpart of [`slice`].
///
/// # Safety
/// As for [`slice`], and nothing else may access the elements during `'a`.
unsafe fn slice_mut<'a, T>(ptr: *mut T, n: usize) -> Option<&'a mut [T]> {
    if n == 0 {
        return Some(&mut []);
    }
    if ptr.is_null() || n > isize::MAX as usize / std::mem::size_of::<T>().max(1) {
        return None;
    }
    // SAFETY: the caller's contract.
    Some(unsafe { std::slice::from_raw_parts_mut(ptr, n) })
}

/// A C string argument as UTF-8, None for NULL or invalid UTF-8.
///
/// # Safety
/// A non-NULL `ptr` must point to a NUL-terminated string valid for `'a`.
unsafe fn c_str<'a>(ptr: *const c_char) -> Option<&'a str> {
    if ptr.is_null() {
        return None;
    }
    // SAFETY: the caller's contract.
    unsafe { CStr::from_ptr(ptr) }.to_str().ok()
}

fn null_argument(instance: &mut Instance, argument: &str) -> Status {
    instance.fail(&format!(
        "argument {argument} is NULL (or its length is invalid)"
    ))
}

// -------------------------------------------------------------------- inquiry

#[no_mangle]
pub extern "C" fn fmi2GetTypesPlatform() -> *const c_char {
    c"default".as_ptr()
}

#[no_mangle]
pub extern "C" fn fmi2GetVersion() -> *const c_char {
    c"2.0".as_ptr()
}

// -------------------------------------------------------------------- life cycle

/// Defines the exported `fmi2Instantiate` for the FMUs of `$registry` (a `&[ModelEntry]`), so
/// the generic layer never names a concrete FMU: the crate that declares the FMUs invokes it
/// once (`lubejoint::fmus`).
#[macro_export]
macro_rules! export_fmi2 {
    ($registry:expr) => {
        /// # Safety
        /// String arguments are NULL or NUL-terminated; `functions` is NULL or points to a
        /// valid callback struct (copied, so it need not outlive the call).
        #[no_mangle]
        pub unsafe extern "C" fn fmi2Instantiate(
            instance_name: $crate::fmi2::abi::fmi2String,
            fmu_type: $crate::fmi2::abi::fmi2Type,
            fmu_guid: $crate::fmi2::abi::fmi2String,
            fmu_resource_location: $crate::fmi2::abi::fmi2String,
            functions: *const $crate::fmi2::abi::fmi2CallbackFunctions,
            visible: $crate::fmi2::abi::fmi2Boolean,
            logging_on: $crate::fmi2::abi::fmi2Boolean,
        ) -> $crate::fmi2::abi::fmi2Component {
            let registry: &[$crate::fmi2::ModelEntry] = $registry;
            // SAFETY: the caller's contract, passed on unchanged.
            unsafe {
                $crate::fmi2::abi::instantiate(
                    registry,
                    instance_name,
                    fmu_type,
                    fmu_guid,
                    fmu_resource_location,
                    functions,
                    visible,
                    logging_on,
                )
            }
        }
    };
}

/// The body of fmi2Instantiate: picks the model of `registry` by GUID.
///
/// # Safety
/// As for fmi2Instantiate (see [`export_fmi2`]).
#[allow(clippy::too_many_arguments)] // the standard's signature
pub unsafe fn instantiate(
    registry: &[ModelEntry],
    instanceName: fmi2String,
    fmuType: fmi2Type,
    fmuGUID: fmi2String,
    fmuResourceLocation: fmi2String,
    functions: *const fmi2CallbackFunctions,
    _visible: fmi2Boolean,
    loggingOn: fmi2Boolean,
) -> fmi2Component {
    let instantiate = || -> fmi2Component {
        if functions.is_null() {
            return std::ptr::null_mut(); // no logger to say why
        }
        // SAFETY: non-NULL and valid by the contract above; copied, not kept.
        let functions = unsafe { *functions };
        // SAFETY: contract above.
        let name = unsafe { c_str(instanceName) };
        let logger_name = CString::new(name.unwrap_or("?")).unwrap_or_default();
        let logger = Logger::new(
            functions.logger,
            functions.componentEnvironment,
            logger_name,
            loggingOn != 0,
        );
        let fail = |message: &str| {
            logger.log(Level::Error, &format!("fmi2Instantiate: {message}"));
            std::ptr::null_mut()
        };
        if name.is_none() {
            return fail("instanceName is NULL or not UTF-8");
        }
        if fmuType != fmi2Type_fmi2CoSimulation {
            return fail("only fmi2CoSimulation is supported (this FMU has no Model Exchange)");
        }
        // SAFETY: contract above.
        let Some(guid) = (unsafe { c_str(fmuGUID) }) else {
            return fail("fmuGUID is NULL or not UTF-8");
        };
        let Some(entry) = registry.iter().find(|entry| entry.info.guid == guid) else {
            let known: Vec<_> = registry
                .iter()
                .map(|e| format!("{} {}", e.info.model_identifier, e.info.guid))
                .collect();
            return fail(&format!(
                "GUID {guid} does not match this binary's FMUs ({}); was modelDescription.xml \
                 built with a different binary?",
                known.join(", ")
            ));
        };
        // SAFETY: contract above.
        let location = unsafe { c_str(fmuResourceLocation) };
        if location.is_none() && !fmuResourceLocation.is_null() {
            logger.log(
                Level::Warning,
                "fmi2Instantiate: fmuResourceLocation is not UTF-8; ignored",
            );
        }
        let resource_dir = match location.map(parse_resource_location) {
            None => None,
            Some(Ok(dir)) => Some(dir),
            Some(Err(message)) => {
                // The models read no resources, so a location we cannot use is not fatal.
                logger.log(
                    Level::Warning,
                    &format!("fmi2Instantiate: {message}; ignored"),
                );
                None
            }
        };
        let instance = Instance::new((entry.create)(), logger, resource_dir);
        let resources = instance.resource_dir().map(|d| d.display().to_string());
        instance.event(&format!(
            "instantiated {} (resources: {})",
            entry.info.model_identifier,
            resources.as_deref().unwrap_or("none")
        ));
        Box::into_raw(Box::new(instance)) as fmi2Component
    };
    catch_unwind(AssertUnwindSafe(instantiate)).unwrap_or(std::ptr::null_mut())
}

/// # Safety
/// `c` is NULL or a live instance; it must not be used afterwards.
#[no_mangle]
pub unsafe extern "C" fn fmi2FreeInstance(c: fmi2Component) {
    let instance = c as *mut Instance;
    // SAFETY: see `with_instance`.
    if instance.is_null() || unsafe { (*instance).magic } != INSTANCE_MAGIC {
        return;
    }
    let _ = catch_unwind(AssertUnwindSafe(|| {
        // SAFETY: created by Box::into_raw in fmi2Instantiate; the caller gives it up now.
        let mut instance = unsafe { Box::from_raw(instance) };
        // The box is freed right after this store, so the compiler may drop a plain store as
        // dead; the cleared magic is what makes a later call with the stale pointer refused.
        // SAFETY: `magic` is a field of the live box, aligned and writable.
        unsafe { std::ptr::write_volatile(&mut instance.magic, 0) };
    }));
}

/// # Safety
/// `categories` holds `nCategories` NUL-terminated strings.
#[no_mangle]
pub unsafe extern "C" fn fmi2SetDebugLogging(
    c: fmi2Component,
    loggingOn: fmi2Boolean,
    nCategories: usize,
    categories: *const fmi2String,
) -> fmi2Status {
    with_instance(c, Function::SetDebugLogging, |instance| {
        // SAFETY: contract above.
        let Some(pointers) = (unsafe { slice(categories, nCategories) }) else {
            return null_argument(instance, "categories");
        };
        let mut names = Vec::with_capacity(pointers.len());
        for &pointer in pointers {
            // SAFETY: contract above.
            match unsafe { c_str(pointer) } {
                Some(name) => names.push(name),
                None => return instance.fail("a category is NULL or not UTF-8"),
            }
        }
        instance.set_debug_logging(loggingOn != 0, &names)
    })
}

#[no_mangle]
pub extern "C" fn fmi2SetupExperiment(
    c: fmi2Component,
    toleranceDefined: fmi2Boolean,
    tolerance: fmi2Real,
    startTime: fmi2Real,
    stopTimeDefined: fmi2Boolean,
    stopTime: fmi2Real,
) -> fmi2Status {
    with_instance(c, Function::SetupExperiment, |instance| {
        instance.setup_experiment(
            (toleranceDefined != 0).then_some(tolerance),
            startTime,
            (stopTimeDefined != 0).then_some(stopTime),
        )
    })
}

#[no_mangle]
pub extern "C" fn fmi2EnterInitializationMode(c: fmi2Component) -> fmi2Status {
    with_instance(
        c,
        Function::EnterInitializationMode,
        Instance::enter_initialization_mode,
    )
}

#[no_mangle]
pub extern "C" fn fmi2ExitInitializationMode(c: fmi2Component) -> fmi2Status {
    with_instance(
        c,
        Function::ExitInitializationMode,
        Instance::exit_initialization_mode,
    )
}

#[no_mangle]
pub extern "C" fn fmi2Terminate(c: fmi2Component) -> fmi2Status {
    with_instance(c, Function::Terminate, Instance::terminate)
}

#[no_mangle]
pub extern "C" fn fmi2Reset(c: fmi2Component) -> fmi2Status {
    with_instance(c, Function::Reset, Instance::reset)
}

// -------------------------------------------------------------------- stepping and status

#[no_mangle]
pub extern "C" fn fmi2DoStep(
    c: fmi2Component,
    currentCommunicationPoint: fmi2Real,
    communicationStepSize: fmi2Real,
    _noSetFMUStatePriorToCurrentPoint: fmi2Boolean,
) -> fmi2Status {
    with_instance(c, Function::DoStep, |instance| {
        instance.do_step(currentCommunicationPoint, communicationStepSize)
    })
}

/// The state table allows it in no state this FMU can be in, so the call is always refused
/// (with the reason logged) before the body runs.
#[no_mangle]
pub extern "C" fn fmi2CancelStep(c: fmi2Component) -> fmi2Status {
    with_instance(c, Function::CancelStep, |_| Status::Ok)
}

/// A status this synchronous slave cannot give (fmi2DoStepStatus, fmi2PendingStatus, ...):
/// fmi2Discard, which FMI 2.0 section 2.1.3 prescribes when "the slave is not able to return the
/// required status information", so asking leaves the instance as it was.
fn unavailable_status(instance: &mut Instance, kind: fmi2StatusKind) -> Status {
    let message = format!(
        "status kind {kind} is not available (this FMU steps synchronously: no pending status, \
         no asynchronous step)"
    );
    instance.report(Level::Discard, &message);
    Status::Discard
}

/// # Safety
/// `value` is NULL or valid for writing.
#[no_mangle]
pub unsafe extern "C" fn fmi2GetStatus(
    c: fmi2Component,
    s: fmi2StatusKind,
    _value: *mut fmi2Status,
) -> fmi2Status {
    with_instance(c, Function::GetStatus, |instance| {
        unavailable_status(instance, s)
    })
}

/// # Safety
/// `value` is NULL or valid for writing.
#[no_mangle]
pub unsafe extern "C" fn fmi2GetRealStatus(
    c: fmi2Component,
    s: fmi2StatusKind,
    value: *mut fmi2Real,
) -> fmi2Status {
    with_instance(c, Function::GetRealStatus, |instance| {
        if s != fmi2StatusKind_fmi2LastSuccessfulTime {
            return unavailable_status(instance, s);
        }
        if value.is_null() {
            return null_argument(instance, "value");
        }
        // SAFETY: non-NULL, valid for writing by the contract above.
        unsafe { *value = instance.last_successful_time() };
        Status::Ok
    })
}

/// # Safety
/// `value` is NULL or valid for writing.
#[no_mangle]
pub unsafe extern "C" fn fmi2GetIntegerStatus(
    c: fmi2Component,
    s: fmi2StatusKind,
    _value: *mut fmi2Integer,
) -> fmi2Status {
    with_instance(c, Function::GetIntegerStatus, |instance| {
        unavailable_status(instance, s)
    })
}

/// # Safety
/// `value` is NULL or valid for writing.
#[no_mangle]
pub unsafe extern "C" fn fmi2GetBooleanStatus(
    c: fmi2Component,
    s: fmi2StatusKind,
    value: *mut fmi2Boolean,
) -> fmi2Status {
    with_instance(c, Function::GetBooleanStatus, |instance| {
        if s != fmi2StatusKind_fmi2Terminated {
            return unavailable_status(instance, s);
        }
        if value.is_null() {
            return null_argument(instance, "value");
        }
        // The slave never asks to end the simulation.
        // SAFETY: non-NULL, valid for writing by the contract above.
        unsafe { *value = 0 };
        Status::Ok
    })
}

/// # Safety
/// `value` is NULL or valid for writing.
#[no_mangle]
pub unsafe extern "C" fn fmi2GetStringStatus(
    c: fmi2Component,
    s: fmi2StatusKind,
    _value: *mut fmi2String,
) -> fmi2Status {
    with_instance(c, Function::GetStringStatus, |instance| {
        unavailable_status(instance, s)
    })
}
