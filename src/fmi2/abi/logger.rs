//! The one call into the importer's logger callback.

use fmi_sys::fmi2::{fmi2CallbackLogger, fmi2ComponentEnvironment, fmi2Status};
use std::ffi::CStr;

/// Calls the importer's printf-style `callback` with `message` as the argument of a constant
/// "%s" format, so a '%' in the message is never interpreted.
pub(crate) fn call_logger(
    callback: fmi2CallbackLogger,
    environment: fmi2ComponentEnvironment,
    instance_name: &CStr,
    status: fmi2Status,
    category: &'static CStr,
    message: &CStr,
) {
    let Some(callback) = callback else {
        return;
    };
    // SAFETY: the callback was supplied by the importer at fmi2Instantiate with its
    // environment pointer, which the standard requires to stay valid for the instance's
    // lifetime. All strings are NUL-terminated and outlive the call.
    unsafe {
        callback(
            environment,
            instance_name.as_ptr(),
            status,
            category.as_ptr(),
            c"%s".as_ptr(),
            message.as_ptr(),
        );
    }
}
