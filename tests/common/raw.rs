//! Raw C-ABI access to a packaged FMU, for what the `fmi` importer's safe API cannot do: a
//! logger callback that records every message with its category and format, NULL and foreign
//! pointers, wrong GUIDs, random call sequences, raw statuses (the safe API turns fmi2Error
//! into a Rust error and fmpy into an exception).
//!
//! The importer only unpacks the archive and loads its binary with libloading
//! (`Fmi2Binding`: the fmi-sys function-pointer types); every call goes straight to the
//! exported fmi2 function. The conformance tests and the memory check of the FMUs (the
//! `fmu_lifecycle` example under valgrind, which includes this file) are its users; it is no
//! part of the co-simulation library.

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
    pub fn load(path: &Path) -> Result<Self, String> {
        let fail = |what: String| format!("{}: {what}", path.display());
        let import: Fmi2Import =
            fmi::import::from_path(path).map_err(|e| fail(format!("cannot import: {e}")))?;
        let description = import.model_description();
        let identifier = description
            .co_simulation
            .as_ref()
            .ok_or_else(|| fail("not a co-simulation FMU".into()))?
            .model_identifier
            .clone();
        let guid = CString::new(description.guid.clone())
            .map_err(|_| fail("the GUID contains a NUL character".into()))?;
        let lib = import
            .binding(&identifier)
            .map_err(|e| fail(format!("cannot load the binary: {e}")))?;
        Ok(Self {
            import,
            lib,
            guid,
            identifier,
        })
    }

    /// A co-simulation instance logging into `records`; NULL if the FMU refuses.
    pub fn instantiate(&self, name: &CStr, records: &Records, logging_on: bool) -> fmi2Component {
        self.instantiate_with(
            name,
            records,
            &self.guid,
            fmi2Type_fmi2CoSimulation,
            None,
            logging_on,
        )
    }

    /// An instance named "raw" of `kind` with `guid` and an optional resource location, logging
    /// on; NULL if the FMU refuses.
    pub fn instantiate_as(
        &self,
        records: &Records,
        guid: &CStr,
        kind: fmi2Type,
        resources: Option<&CStr>,
    ) -> fmi2Component {
        self.instantiate_with(c"raw", records, guid, kind, resources, true)
    }

    fn instantiate_with(
        &self,
        name: &CStr,
        records: &Records,
        guid: &CStr,
        kind: fmi2Type,
        resources: Option<&CStr>,
        logging_on: bool,
    ) -> fmi2Component {
        let functions = callbacks(records);
        // SAFETY: valid strings and callbacks (fmi2Instantiate copies what it keeps);
        // `records` outlives the instance (the caller's duty).
        unsafe {
            self.lib.fmi2Instantiate(
                name.as_ptr(),
                kind,
                guid.as_ptr(),
                resources.map_or(std::ptr::null(), CStr::as_ptr),
                &functions,
                0,
                fmi2Boolean::from(logging_on),
            )
        }
    }

    /// The unpacked modelDescription.xml.
    pub fn model_description_xml(&self) -> Result<String, String> {
        let path = self.import.archive_path().join("modelDescription.xml");
        std::fs::read_to_string(&path).map_err(|e| format!("{}: {e}", path.display()))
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
