//! The FMU's C ABI called directly (raw bindings of the packaged binary), for what the `fmi`
//! importer cannot do: our own logger callback, NULL pointers, a wrong GUID or fmuType, odd
//! resource locations, foreign FMU-state pointers.

mod common;

use common::raw::{callbacks, RawFmu, Record, Records};
use common::*;
use fmi::fmi2::binding::*;
use fmi::traits::FmiImport;
use std::ffi::CStr;

/// The JournalBearing FMU, loaded for raw calls.
type Raw = RawFmu;

fn raw() -> Raw {
    RawFmu::load(&fmu_path(FMU)).expect("JournalBearing.fmu loads")
}

/// A logging co-simulation instance that must be created.
fn cs(raw: &Raw, records: &Records) -> fmi2Component {
    let c = raw.instantiate_as(records, &raw.guid, fmi2Type_fmi2CoSimulation, None);
    assert!(!c.is_null());
    c
}

fn declared_categories(raw: &Raw) -> Vec<String> {
    let md = raw.import.model_description();
    md.log_categories
        .as_ref()
        .unwrap()
        .categories
        .iter()
        .map(|c| c.name.clone())
        .collect()
}

#[test]
fn log_messages_use_declared_categories_and_a_percent_s_format() {
    let raw = raw();
    let records = Records::default();
    let c = cs(&raw, &records);
    let d = vr(&raw.import, "D");
    unsafe {
        assert_eq!(raw.lib.fmi2DoStep(c, 0.0, 1e-3, 1), fmi2Status_fmi2Error);
        assert_eq!(raw.lib.fmi2Reset(c), fmi2Status_fmi2OK);
        // A '%' in a message must arrive verbatim, never be interpreted as a format.
        let weird = [c"log%s%n%d".as_ptr()];
        assert_eq!(
            raw.lib.fmi2SetDebugLogging(c, 1, 1, weird.as_ptr()),
            fmi2Status_fmi2Error
        );
        assert_eq!(raw.lib.fmi2Reset(c), fmi2Status_fmi2OK);
        assert_eq!(
            raw.lib.fmi2SetupExperiment(c, 0, 0.0, 0.0, 0, 0.0),
            fmi2Status_fmi2OK
        );
        assert_eq!(raw.lib.fmi2EnterInitializationMode(c), fmi2Status_fmi2OK);
        assert_eq!(raw.lib.fmi2SetReal(c, &d, 1, &-1.0), fmi2Status_fmi2OK);
        assert_eq!(raw.lib.fmi2ExitInitializationMode(c), fmi2Status_fmi2Error);
        raw.lib.fmi2FreeInstance(c);
    }
    let records = records.into_inner().unwrap();
    let declared = declared_categories(&raw);
    for record in &records {
        let category = record.category.as_ref().expect("category is never NULL");
        assert!(
            declared.contains(category),
            "{category} not declared in the XML"
        );
        assert_eq!(record.format, "%s");
    }
    let errors: Vec<&Record> = records
        .iter()
        .filter(|r| r.status == fmi2Status_fmi2Error)
        .collect();
    let has = |text: &str| errors.iter().any(|r| r.message.contains(text));
    assert!(has("fmi2DoStep") && has("not allowed"), "{errors:?}");
    assert!(has("'log%s%n%d'"), "{errors:?}");
    assert!(
        has("fmi2ExitInitializationMode") && has("D = -1"),
        "{errors:?}"
    );
    assert!(errors
        .iter()
        .all(|r| r.category.as_deref() == Some("logStatusError")));
    assert!(
        records
            .iter()
            .any(|r| r.category.as_deref() == Some("logEvents")),
        "loggingOn = true"
    );
}

#[test]
fn debug_logging_is_switched_per_category() {
    let raw = raw();
    let records = Records::default();
    let c = cs(&raw, &records);
    unsafe {
        let off = [c"logStatusError".as_ptr(), c"logEvents".as_ptr()];
        assert_eq!(
            raw.lib.fmi2SetDebugLogging(c, 0, 2, off.as_ptr()),
            fmi2Status_fmi2OK
        );
        let before = records.lock().unwrap().len();
        assert_eq!(raw.lib.fmi2DoStep(c, 0.0, 1e-3, 1), fmi2Status_fmi2Error);
        assert_eq!(raw.lib.fmi2Reset(c), fmi2Status_fmi2OK);
        assert_eq!(
            records.lock().unwrap().len(),
            before,
            "both categories are off"
        );
        assert_eq!(
            raw.lib.fmi2SetDebugLogging(c, 1, 0, std::ptr::null()),
            fmi2Status_fmi2OK
        );
        assert_eq!(raw.lib.fmi2DoStep(c, 0.0, 1e-3, 1), fmi2Status_fmi2Error);
        raw.lib.fmi2FreeInstance(c);
    }
    let records = records.into_inner().unwrap();
    assert!(
        records
            .iter()
            .any(|r| r.category.as_deref() == Some("logStatusError")),
        "all on again"
    );
}

#[test]
fn instantiate_checks_guid_type_and_arguments() {
    let raw = raw();
    let records = Records::default();
    let wrong = c"{00000000-0000-0000-0000-000000000000}";
    assert!(raw
        .instantiate_as(&records, wrong, fmi2Type_fmi2CoSimulation, None)
        .is_null());
    assert!(records
        .lock()
        .unwrap()
        .iter()
        .any(|r| r.message.contains("GUID")));
    assert!(raw
        .instantiate_as(&records, &raw.guid, fmi2Type_fmi2ModelExchange, None)
        .is_null());
    let functions = callbacks(&records);
    unsafe {
        let lib = &raw.lib;
        let guid = raw.guid.as_ptr();
        let kind = fmi2Type_fmi2CoSimulation;
        assert!(lib
            .fmi2Instantiate(
                c"x".as_ptr(),
                kind,
                guid,
                std::ptr::null(),
                std::ptr::null(),
                0,
                0
            )
            .is_null());
        assert!(lib
            .fmi2Instantiate(
                c"x".as_ptr(),
                kind,
                std::ptr::null(),
                std::ptr::null(),
                &functions,
                0,
                0
            )
            .is_null());
        assert!(lib
            .fmi2Instantiate(
                std::ptr::null(),
                kind,
                guid,
                std::ptr::null(),
                &functions,
                0,
                0
            )
            .is_null());
        assert_eq!(CStr::from_ptr(lib.fmi2GetTypesPlatform()), c"default");
        assert_eq!(CStr::from_ptr(lib.fmi2GetVersion()), c"2.0");
    }
}

/// Every spelling of a local resource location reaches the FMU as the same directory, with no
/// warning; the directory's name has a space and non-ASCII letters, written raw and %-escaped.
/// The expected path is the one the URI names by RFC 8089 (empty authority or `localhost` is
/// this machine; `file:////p` is `file:///` + `/p`, the spelling OMSimulator passes) and RFC
/// 3986 section 2.1 (%XX is the byte 0xXX; `é` is UTF-8 C3 A9). The FMU reports the directory
/// it took in its "instantiated" event; a remote host or another scheme is the only warning.
#[test]
fn resource_locations_in_every_local_spelling_are_accepted() {
    let raw = raw();
    let dir = tempfile::tempdir().unwrap();
    let resources = dir.path().join("my fmü").join("résources");
    std::fs::create_dir_all(&resources).unwrap();
    let plain = resources.to_str().unwrap().to_owned();
    let escaped = plain
        .replace(' ', "%20")
        .replace('ü', "%C3%BC")
        .replace('é', "%c3%a9");
    let local = [
        format!("file://{escaped}"),
        format!("file:{escaped}"),
        format!("file:///{escaped}"),
        format!("file://localhost{escaped}"),
        format!("file://{plain}"),
        format!("file:{plain}"),
        format!("file:///{plain}"),
    ];
    for location in &local {
        let records = instantiate_and_free(&raw, Some(location));
        let said = |status| messages(&records, status);
        assert_eq!(
            said(fmi2Status_fmi2Warning),
            Vec::<String>::new(),
            "{location}"
        );
        let event = format!("instantiated JournalBearing (resources: {plain})");
        assert_eq!(said(fmi2Status_fmi2OK), vec![event], "{location}");
    }
    // The models read no resources, so an unusable location is a warning, not a failure.
    for (location, says) in [
        (
            "file://fileserver/share/resources",
            "names the remote host 'fileserver'",
        ),
        ("http://host/x", "is not a file: URI"),
        ("file:///tmp/bad%zz", "invalid %-escape '%zz'"),
    ] {
        let records = instantiate_and_free(&raw, Some(location));
        let warnings = messages(&records, fmi2Status_fmi2Warning);
        assert_eq!(warnings.len(), 1, "{location}: {warnings:?}");
        assert!(
            warnings[0].contains(location) && warnings[0].contains(says),
            "{warnings:?}"
        );
        let event = "instantiated JournalBearing (resources: none)".to_string();
        assert_eq!(messages(&records, fmi2Status_fmi2OK), vec![event]);
    }
    let records = instantiate_and_free(&raw, None);
    assert!(messages(&records, fmi2Status_fmi2Warning).is_empty());
}

fn instantiate_and_free(raw: &Raw, location: Option<&str>) -> Records {
    let records = Records::default();
    let location = location.map(|l| std::ffi::CString::new(l).unwrap());
    let c = raw.instantiate_as(
        &records,
        &raw.guid,
        fmi2Type_fmi2CoSimulation,
        location.as_deref(),
    );
    assert!(!c.is_null(), "{location:?}");
    unsafe { raw.lib.fmi2FreeInstance(c) };
    records
}

fn messages(records: &Records, status: fmi2Status) -> Vec<String> {
    let records = records.lock().unwrap();
    records
        .iter()
        .filter(|r| r.status == status)
        .map(|r| r.message.clone())
        .collect()
}

#[test]
fn null_and_foreign_pointers_are_errors_not_crashes() {
    let raw = raw();
    let records = Records::default();
    let lib = &raw.lib;
    let f_x = vr(&raw.import, "F_x");
    let null_c: fmi2Component = std::ptr::null_mut();
    unsafe {
        assert_eq!(lib.fmi2DoStep(null_c, 0.0, 1e-3, 1), fmi2Status_fmi2Error);
        assert_eq!(lib.fmi2Reset(null_c), fmi2Status_fmi2Error);
        lib.fmi2FreeInstance(null_c);

        let c = cs(&raw, &records);
        let mut value = 0.0;
        assert_eq!(
            lib.fmi2SetupExperiment(c, 0, 0.0, 0.0, 0, 0.0),
            fmi2Status_fmi2OK
        );
        assert_eq!(lib.fmi2EnterInitializationMode(c), fmi2Status_fmi2OK);
        // Zero-length arrays may be NULL; non-empty ones may not.
        assert_eq!(
            lib.fmi2GetReal(c, std::ptr::null(), 0, std::ptr::null_mut()),
            fmi2Status_fmi2OK
        );
        assert_eq!(
            lib.fmi2GetReal(c, std::ptr::null(), 1, &mut value),
            fmi2Status_fmi2Error
        );
        assert_eq!(lib.fmi2Reset(c), fmi2Status_fmi2OK);
        assert_eq!(
            lib.fmi2SetupExperiment(c, 0, 0.0, 0.0, 0, 0.0),
            fmi2Status_fmi2OK
        );
        assert_eq!(lib.fmi2EnterInitializationMode(c), fmi2Status_fmi2OK);
        assert_eq!(
            lib.fmi2GetReal(c, &f_x, 1, std::ptr::null_mut()),
            fmi2Status_fmi2Error
        );
        assert_eq!(lib.fmi2Reset(c), fmi2Status_fmi2OK);
        assert_eq!(
            lib.fmi2GetFMUstate(c, std::ptr::null_mut()),
            fmi2Status_fmi2Error
        );
        assert_eq!(lib.fmi2Reset(c), fmi2Status_fmi2OK);

        // A pointer this instance never handed out is rejected without being dereferenced.
        let mut not_a_state = 0u64;
        let foreign = &mut not_a_state as *mut u64 as fmi2FMUstate;
        assert_eq!(lib.fmi2SetFMUstate(c, foreign), fmi2Status_fmi2Error);
        assert_eq!(lib.fmi2Reset(c), fmi2Status_fmi2OK);

        // Freed states are forgotten: a stale copy of the pointer is rejected.
        let mut state: fmi2FMUstate = std::ptr::null_mut();
        assert_eq!(lib.fmi2GetFMUstate(c, &mut state), fmi2Status_fmi2OK);
        let mut stale = state;
        let mut size = 0usize;
        assert_eq!(
            lib.fmi2SerializedFMUstateSize(c, state, &mut size),
            fmi2Status_fmi2OK
        );
        let mut small = vec![0 as fmi2Byte; size - 1];
        assert_eq!(
            lib.fmi2SerializeFMUstate(c, state, small.as_mut_ptr(), small.len()),
            fmi2Status_fmi2Error
        );
        assert_eq!(lib.fmi2Reset(c), fmi2Status_fmi2OK);
        assert_eq!(lib.fmi2FreeFMUstate(c, &mut state), fmi2Status_fmi2OK);
        assert!(state.is_null());
        assert_eq!(
            lib.fmi2FreeFMUstate(c, &mut state),
            fmi2Status_fmi2OK,
            "NULL: no-op"
        );
        assert_eq!(lib.fmi2FreeFMUstate(c, &mut stale), fmi2Status_fmi2Error);
        assert_eq!(lib.fmi2Reset(c), fmi2Status_fmi2OK);

        // Unsupported functions answer fmi2Error.
        let order = 1;
        assert_eq!(
            lib.fmi2SetRealInputDerivatives(c, &f_x, 1, &order, &value),
            fmi2Status_fmi2Error
        );
        assert_eq!(lib.fmi2Reset(c), fmi2Status_fmi2OK);
        let mut status = fmi2Status_fmi2OK;
        assert_eq!(
            lib.fmi2GetStatus(c, fmi2StatusKind_fmi2DoStepStatus, &mut status),
            fmi2Status_fmi2Error
        );

        // A state left allocated is freed with the instance (checked by sanitizers/valgrind).
        assert_eq!(lib.fmi2Reset(c), fmi2Status_fmi2OK);
        let mut kept: fmi2FMUstate = std::ptr::null_mut();
        assert_eq!(lib.fmi2GetFMUstate(c, &mut kept), fmi2Status_fmi2OK);
        lib.fmi2FreeInstance(c);
    }
    let errors = records
        .lock()
        .unwrap()
        .iter()
        .filter(|r| r.status == fmi2Status_fmi2Error)
        .count();
    assert!(errors >= 8, "every error was logged ({errors})");
}
