//! Raw C-ABI access to a packaged FMU, for what the `fmi` importer's safe API cannot do: our
//! own logger callback, NULL and foreign pointers, wrong GUIDs, random call sequences.
//!
//! The importer only unpacks the archive and loads its binary with libloading
//! (`Fmi2Binding`: the fmi-sys function-pointer types); every call goes straight to the
//! exported fmi2 function. Also used by `examples/fmu_lifecycle.rs` (the valgrind run), so it
//! depends on nothing else in `tests/common`.
#![allow(dead_code)] // each user needs a different subset

use fmi::fmi2::binding::*;
use fmi::fmi2::import::Fmi2Import;
use fmi::traits::FmiImport;
use std::ffi::{c_char, CStr, CString};
use std::path::Path;
use std::sync::Mutex;

/// One call of the logger callback.
#[derive(Debug, Clone)]
pub struct Record {
    pub status: fmi2Status,
    pub category: Option<String>,
    pub format: String,
    pub message: String,
}

/// What one instance logged; the instance's componentEnvironment points here.
pub type Records = Mutex<Vec<Record>>;

/// Receives the logger call. The FMU calls the logger as `logger(env, name, status, category,
/// "%s", message)`; on the x86-64 SysV and AArch64 Linux ABIs a variadic call with pointer
/// arguments passes them exactly as to this non-variadic function (stable Rust cannot define
/// a variadic one).
unsafe extern "C" fn capture(
    env: fmi2ComponentEnvironment,
    _instance: fmi2String,
    status: fmi2Status,
    category: fmi2String,
    format: fmi2String,
    argument: *const c_char,
) {
    let text = |p: *const c_char| unsafe { CStr::from_ptr(p) }.to_string_lossy().into_owned();
    let format = text(format);
    let message = if format == "%s" {
        text(argument)
    } else {
        format.clone()
    };
    let record = Record {
        status,
        category: (!category.is_null()).then(|| text(category)),
        format,
        message,
    };
    if let Ok(mut records) = unsafe { &*(env as *const Records) }.lock() {
        records.push(record);
    }
}

/// Callbacks that log into `records` (which must outlive every instance made with them).
pub fn callbacks(records: &Records) -> fmi2CallbackFunctions {
    type Plain = unsafe extern "C" fn(
        fmi2ComponentEnvironment,
        fmi2String,
        fmi2Status,
        fmi2String,
        fmi2String,
        *const c_char,
    );
    type Variadic = unsafe extern "C" fn(
        fmi2ComponentEnvironment,
        fmi2String,
        fmi2Status,
        fmi2String,
        fmi2String,
        ...
    );
    // SAFETY: see `capture`; both are plain C function pointers of the same size.
    let logger = unsafe { std::mem::transmute::<Plain, Variadic>(capture) };
    fmi2CallbackFunctions {
        logger: Some(logger),
        allocateMemory: None,
        freeMemory: None,
        stepFinished: None,
        componentEnvironment: records as *const Records as *mut _,
    }
}

/// A packaged FMU with its binary loaded.
pub struct RawFmu {
    /// Keeps the unpacked archive (and so the loaded binary's file) alive.
    pub import: Fmi2Import,
    pub lib: Fmi2Binding,
    pub guid: CString,
    pub identifier: String,
}

impl RawFmu {
    /// Unpacks `path` and loads the binary of its CoSimulation model identifier.
    pub fn load(path: &Path) -> Self {
        let import: Fmi2Import = fmi::import::from_path(path)
            .unwrap_or_else(|e| panic!("{} imports: {e}", path.display()));
        let description = import.model_description();
        let identifier = description
            .co_simulation
            .as_ref()
            .expect("a CoSimulation FMU")
            .model_identifier
            .clone();
        let guid = CString::new(description.guid.clone()).expect("GUID without NUL");
        let lib = import.binding(&identifier).expect("loads the binary");
        Self {
            import,
            lib,
            guid,
            identifier,
        }
    }

    /// A co-simulation instance logging into `records`; NULL if the FMU refuses.
    pub fn instantiate(&self, name: &CStr, records: &Records, logging_on: bool) -> fmi2Component {
        let functions = callbacks(records);
        // SAFETY: valid strings and callbacks; `records` outlives the instance (caller).
        unsafe {
            self.lib.fmi2Instantiate(
                name.as_ptr(),
                fmi2Type_fmi2CoSimulation,
                self.guid.as_ptr(),
                std::ptr::null(),
                &functions,
                0,
                fmi2Boolean::from(logging_on),
            )
        }
    }

    /// The unpacked modelDescription.xml.
    pub fn model_description_xml(&self) -> String {
        let path = self.import.archive_path().join("modelDescription.xml");
        std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
    }
}

/// A status as its fmi2Status name, for messages.
pub fn status_name(status: fmi2Status) -> &'static str {
    const NAMES: [&str; 6] = [
        "fmi2OK",
        "fmi2Warning",
        "fmi2Discard",
        "fmi2Error",
        "fmi2Fatal",
        "fmi2Pending",
    ];
    NAMES
        .get(status as usize)
        .copied()
        .unwrap_or("not an fmi2Status")
}
