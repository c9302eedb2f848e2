//! One packaged FMU instance driven by raw C calls, every status checked exactly (an importer's
//! safe API raises on the first non-OK status, so the warnings and errors a test is about
//! would be lost), with the messages its logger received.

use super::raw::{status_name, RawFmu, Records};
use super::{fmu_path, vr};
use fmi::fmi2::binding::*;

pub struct Session {
    pub fmu: RawFmu,
    pub c: fmi2Component,
    pub records: Box<Records>,
}

impl Session {
    /// A new instance of `fmu-build/<identifier>.fmu` (see [`fmu_path`]: a missing or stale
    /// FMU fails the test).
    pub fn new(identifier: &str) -> Self {
        let fmu = RawFmu::load(&fmu_path(identifier)).expect("the FMU loads");
        let records = Box::new(Records::default());
        let c = fmu.instantiate(c"session", &records, false);
        assert!(!c.is_null());
        Self { fmu, c, records }
    }

    pub fn ok(&self, status: fmi2Status, what: &str) {
        assert_eq!(
            status,
            fmi2Status_fmi2OK,
            "{what}: {} (log: {:?})",
            status_name(status),
            self.records.lock().unwrap()
        );
    }

    pub fn vr(&self, name: &str) -> u32 {
        vr(&self.fmu.import, name)
    }

    pub fn try_set_real(&self, name: &str, value: f64) -> fmi2Status {
        let vr = self.vr(name);
        unsafe { self.fmu.lib.fmi2SetReal(self.c, &vr, 1, &value) }
    }

    pub fn set_real(&self, name: &str, value: f64) {
        self.ok(self.try_set_real(name, value), name);
    }

    pub fn set_integer(&self, name: &str, value: i32) {
        let vr = self.vr(name);
        self.ok(
            unsafe { self.fmu.lib.fmi2SetInteger(self.c, &vr, 1, &value) },
            name,
        );
    }

    /// `names` read in one fmi2GetReal call, with its status.
    pub fn try_reals(&self, names: &[&str]) -> (fmi2Status, Vec<f64>) {
        let vrs: Vec<u32> = names.iter().map(|n| self.vr(n)).collect();
        let mut values = vec![f64::NAN; vrs.len()];
        let status = unsafe {
            self.fmu
                .lib
                .fmi2GetReal(self.c, vrs.as_ptr(), vrs.len(), values.as_mut_ptr())
        };
        (status, values)
    }

    pub fn reals(&self, names: &[&str]) -> Vec<f64> {
        let (status, values) = self.try_reals(names);
        self.ok(status, &format!("fmi2GetReal {names:?}"));
        values
    }

    pub fn real(&self, name: &str) -> f64 {
        self.reals(&[name])[0]
    }

    pub fn integer(&self, name: &str) -> i32 {
        let vr = self.vr(name);
        let mut value = -1;
        self.ok(
            unsafe { self.fmu.lib.fmi2GetInteger(self.c, &vr, 1, &mut value) },
            name,
        );
        value
    }

    /// fmi2SetupExperiment (start 0) and fmi2EnterInitializationMode, then `parameters`.
    pub fn enter_initialization(&self, parameters: impl FnOnce(&Self)) {
        let lib = &self.fmu.lib;
        self.ok(
            unsafe { lib.fmi2SetupExperiment(self.c, 0, 0.0, 0.0, 0, 0.0) },
            "setup",
        );
        self.ok(unsafe { lib.fmi2EnterInitializationMode(self.c) }, "enter");
        parameters(self);
    }

    pub fn try_exit_initialization(&self) -> fmi2Status {
        unsafe { self.fmu.lib.fmi2ExitInitializationMode(self.c) }
    }

    /// Initialization with `parameters` set in it, ending in Step Mode.
    pub fn initialize(&self, parameters: impl FnOnce(&Self)) {
        self.enter_initialization(parameters);
        self.ok(self.try_exit_initialization(), "exit");
    }

    pub fn step(&self, t_s: f64, h_s: f64) -> fmi2Status {
        unsafe { self.fmu.lib.fmi2DoStep(self.c, t_s, h_s, 0) }
    }

    pub fn get_state(&self) -> fmi2FMUstate {
        let mut state: fmi2FMUstate = std::ptr::null_mut();
        self.ok(
            unsafe { self.fmu.lib.fmi2GetFMUstate(self.c, &mut state) },
            "get state",
        );
        state
    }

    pub fn set_state(&self, state: fmi2FMUstate) {
        self.ok(
            unsafe { self.fmu.lib.fmi2SetFMUstate(self.c, state) },
            "set state",
        );
    }

    pub fn free_state(&self, mut state: fmi2FMUstate) {
        self.ok(
            unsafe { self.fmu.lib.fmi2FreeFMUstate(self.c, &mut state) },
            "free state",
        );
    }

    /// The current state, serialized.
    pub fn serialize(&self) -> Vec<u8> {
        let lib = &self.fmu.lib;
        let state = self.get_state();
        let mut size = 0usize;
        self.ok(
            unsafe { lib.fmi2SerializedFMUstateSize(self.c, state, &mut size) },
            "size",
        );
        let mut bytes = vec![0 as fmi2Byte; size];
        self.ok(
            unsafe { lib.fmi2SerializeFMUstate(self.c, state, bytes.as_mut_ptr(), size) },
            "serialize",
        );
        self.free_state(state);
        bytes.into_iter().map(|b| b as u8).collect()
    }

    /// Deserializes `bytes` into a new state and restores it: the status of
    /// fmi2DeSerializeFMUstate and the messages logged at fmi2Error so far.
    pub fn restore(&self, bytes: &[u8]) -> (fmi2Status, Vec<String>) {
        let lib = &self.fmu.lib;
        let mut state: fmi2FMUstate = std::ptr::null_mut();
        let status = unsafe {
            lib.fmi2DeSerializeFMUstate(self.c, bytes.as_ptr().cast(), bytes.len(), &mut state)
        };
        if status == fmi2Status_fmi2OK {
            self.set_state(state);
            self.free_state(state);
        }
        (status, self.messages(fmi2Status_fmi2Error))
    }

    pub fn reset(&self) {
        self.ok(unsafe { self.fmu.lib.fmi2Reset(self.c) }, "reset");
    }

    /// The messages logged with `status`.
    pub fn messages(&self, status: fmi2Status) -> Vec<String> {
        let records = self.records.lock().unwrap();
        records
            .iter()
            .filter(|r| r.status == status)
            .map(|r| r.message.clone())
            .collect()
    }
}

impl Drop for Session {
    fn drop(&mut self) {
        unsafe { self.fmu.lib.fmi2FreeInstance(self.c) };
    }
}
