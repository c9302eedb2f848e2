//! fmi2Get/SetReal/Integer/Boolean/String, directional and input/output derivatives.

use super::{c_str, null_argument, slice, slice_mut, with_instance};
use crate::fmi2::instance::{Instance, Status};
use crate::fmi2::machine::Function;
use crate::fmi2::variables::Access;
use fmi_sys::fmi2::*;
use std::ffi::CString;

/// # Safety
/// `vr` and `value` hold `nvr` elements.
#[no_mangle]
pub unsafe extern "C" fn fmi2GetReal(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *mut fmi2Real,
) -> fmi2Status {
    with_instance(c, Function::GetReal, |instance| {
        // SAFETY: contract above.
        let (Some(vrs), Some(out)) = (unsafe { slice(vr, nvr) }, unsafe { slice_mut(value, nvr) })
        else {
            return null_argument(instance, "vr or value");
        };
        instance.get_values(Access::Real, vrs, out, |m, vr| m.get_real(vr))
    })
}

/// # Safety
/// `vr` and `value` hold `nvr` elements.
#[no_mangle]
pub unsafe extern "C" fn fmi2GetInteger(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *mut fmi2Integer,
) -> fmi2Status {
    with_instance(c, Function::GetInteger, |instance| {
        // SAFETY: contract above.
        let (Some(vrs), Some(out)) = (unsafe { slice(vr, nvr) }, unsafe { slice_mut(value, nvr) })
        else {
            return null_argument(instance, "vr or value");
        };
        instance.get_values(Access::Integer, vrs, out, |m, vr| m.get_integer(vr))
    })
}

/// # Safety
/// `vr` and `value` hold `nvr` elements.
#[no_mangle]
pub unsafe extern "C" fn fmi2GetBoolean(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *mut fmi2Boolean,
) -> fmi2Status {
    with_instance(c, Function::GetBoolean, |instance| {
        // SAFETY: contract above.
        let (Some(vrs), Some(out)) = (unsafe { slice(vr, nvr) }, unsafe { slice_mut(value, nvr) })
        else {
            return null_argument(instance, "vr or value");
        };
        instance.get_values(Access::Boolean, vrs, out, |m, vr| {
            m.get_boolean(vr).map(fmi2Boolean::from)
        })
    })
}

/// The strings stay valid until the next fmi2GetString on this instance (they live in it).
///
/// # Safety
/// `vr` and `value` hold `nvr` elements.
#[no_mangle]
pub unsafe extern "C" fn fmi2GetString(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *mut fmi2String,
) -> fmi2Status {
    with_instance(c, Function::GetString, |instance| {
        // SAFETY: contract above.
        let (Some(vrs), Some(out)) = (unsafe { slice(vr, nvr) }, unsafe { slice_mut(value, nvr) })
        else {
            return null_argument(instance, "vr or value");
        };
        let mut strings = vec![String::new(); vrs.len()];
        let status =
            instance.get_values(Access::String, vrs, &mut strings, |m, vr| m.get_string(vr));
        if status != Status::Ok {
            return status;
        }
        instance.strings = strings
            .into_iter()
            .map(|s| CString::new(s.replace('\0', "")).unwrap_or_default())
            .collect();
        for (slot, string) in out.iter_mut().zip(&instance.strings) {
            *slot = string.as_ptr();
        }
        Status::Ok
    })
}

/// # Safety
/// `vr` and `value` hold `nvr` elements.
#[no_mangle]
pub unsafe extern "C" fn fmi2SetReal(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *const fmi2Real,
) -> fmi2Status {
    with_instance(c, Function::SetReal, |instance| {
        // SAFETY: contract above.
        let (Some(vrs), Some(values)) = (unsafe { slice(vr, nvr) }, unsafe { slice(value, nvr) })
        else {
            return null_argument(instance, "vr or value");
        };
        instance.set_values(Access::Real, vrs, values, |m, vr, v| m.set_real(vr, v))
    })
}

/// # Safety
/// `vr` and `value` hold `nvr` elements.
#[no_mangle]
pub unsafe extern "C" fn fmi2SetInteger(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *const fmi2Integer,
) -> fmi2Status {
    with_instance(c, Function::SetInteger, |instance| {
        // SAFETY: contract above.
        let (Some(vrs), Some(values)) = (unsafe { slice(vr, nvr) }, unsafe { slice(value, nvr) })
        else {
            return null_argument(instance, "vr or value");
        };
        instance.set_values(Access::Integer, vrs, values, |m, vr, v| {
            m.set_integer(vr, v)
        })
    })
}

/// # Safety
/// `vr` and `value` hold `nvr` elements.
#[no_mangle]
pub unsafe extern "C" fn fmi2SetBoolean(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *const fmi2Boolean,
) -> fmi2Status {
    with_instance(c, Function::SetBoolean, |instance| {
        // SAFETY: contract above.
        let (Some(vrs), Some(values)) = (unsafe { slice(vr, nvr) }, unsafe { slice(value, nvr) })
        else {
            return null_argument(instance, "vr or value");
        };
        instance.set_values(Access::Boolean, vrs, values, |m, vr, v| {
            m.set_boolean(vr, v != 0)
        })
    })
}

/// # Safety
/// `vr` and `value` hold `nvr` elements; each string is NUL-terminated.
#[no_mangle]
pub unsafe extern "C" fn fmi2SetString(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *const fmi2String,
) -> fmi2Status {
    with_instance(c, Function::SetString, |instance| {
        // SAFETY: contract above.
        let (Some(vrs), Some(pointers)) = (unsafe { slice(vr, nvr) }, unsafe { slice(value, nvr) })
        else {
            return null_argument(instance, "vr or value");
        };
        let mut strings = Vec::with_capacity(pointers.len());
        for &pointer in pointers {
            // SAFETY: contract above.
            match unsafe { c_str(pointer) } {
                Some(s) => strings.push(s),
                None => return instance.fail("a value is NULL or not UTF-8"),
            }
        }
        instance.set_values(Access::String, vrs, &strings, |m, vr, v| {
            m.set_string(vr, v)
        })
    })
}

/// # Safety
/// The reference arrays and `dvKnown`/`dvUnknown` hold `nKnown`/`nUnknown` elements.
#[no_mangle]
pub unsafe extern "C" fn fmi2GetDirectionalDerivative(
    c: fmi2Component,
    vUnknown_ref: *const fmi2ValueReference,
    nUnknown: usize,
    vKnown_ref: *const fmi2ValueReference,
    nKnown: usize,
    dvKnown: *const fmi2Real,
    dvUnknown: *mut fmi2Real,
) -> fmi2Status {
    with_instance(c, Function::GetDirectionalDerivative, |instance| {
        // SAFETY: contract above.
        let arguments = unsafe {
            (
                slice(vUnknown_ref, nUnknown),
                slice(vKnown_ref, nKnown),
                slice(dvKnown, nKnown),
                slice_mut(dvUnknown, nUnknown),
            )
        };
        let (Some(unknowns), Some(knowns), Some(seed), Some(out)) = arguments else {
            return null_argument(instance, "vUnknown_ref, vKnown_ref, dvKnown or dvUnknown");
        };
        instance.directional_derivative(unknowns, knowns, seed, out)
    })
}

/// Not supported (canInterpolateInputs = false).
#[no_mangle]
pub extern "C" fn fmi2SetRealInputDerivatives(
    c: fmi2Component,
    _vr: *const fmi2ValueReference,
    _nvr: usize,
    _order: *const fmi2Integer,
    _value: *const fmi2Real,
) -> fmi2Status {
    with_instance(
        c,
        Function::SetRealInputDerivatives,
        |instance: &mut Instance| instance.fail("not supported (canInterpolateInputs = false)"),
    )
}

/// Not supported (maxOutputDerivativeOrder = 0).
#[no_mangle]
pub extern "C" fn fmi2GetRealOutputDerivatives(
    c: fmi2Component,
    _vr: *const fmi2ValueReference,
    _nvr: usize,
    _order: *const fmi2Integer,
    _value: *mut fmi2Real,
) -> fmi2Status {
    with_instance(
        c,
        Function::GetRealOutputDerivatives,
        |instance: &mut Instance| instance.fail("not supported (maxOutputDerivativeOrder = 0)"),
    )
}
