//! A full life cycle of each packaged FMU through its C ABI, for a memory checker:
//! `cargo xtask test` runs it under valgrind memcheck (`cargo xtask memcheck` alone).
//!
//! For each `.fmu` given (default: the two in fmu-build/): a refused instantiation (wrong
//! GUID), two live instances, setup and initialization with parameters, outputs read in
//! Initialization Mode, stepping with changing inputs, directional derivatives, FMU states got,
//! updated in place, serialized, deserialized, set and freed (one left for fmi2FreeInstance),
//! a failed step (fmi2Discard) undone by fmi2SetFMUstate, a bad call (fmi2Error) followed by
//! fmi2Reset and a new run, garbage refused by fmi2DeSerializeFMUstate, fmi2Terminate and
//! fmi2FreeInstance. Every status is checked; the process exits with 2 on any surprise, so
//! valgrind's own exit code (errors or leaks) is not masked.

use fmi::fmi2::binding::*;
use fmi::traits::FmiImport;
// The tests' raw C-ABI host, shared with this memory check (which uses part of it).
#[allow(dead_code)]
#[path = "../tests/common/raw.rs"]
mod raw;
use raw::{status_name, RawFmu, Records};
use std::ffi::CStr;
use std::path::PathBuf;

type Check = Result<(), String>;

const OK: fmi2Status = fmi2Status_fmi2OK;
const DISCARD: fmi2Status = fmi2Status_fmi2Discard;
const ERROR: fmi2Status = fmi2Status_fmi2Error;

fn expect(what: &str, got: fmi2Status, want: fmi2Status) -> Check {
    if got == want {
        Ok(())
    } else {
        Err(format!(
            "{what}: {} instead of {}",
            status_name(got),
            status_name(want)
        ))
    }
}

/// One instance of `fmu` and the value references its calls need.
struct Session<'a> {
    fmu: &'a RawFmu,
    c: fmi2Component,
    bearing: bool,
}

impl Session<'_> {
    fn vr(&self, name: &str) -> u32 {
        self.fmu
            .import
            .model_description()
            .model_variable_by_name(name)
            .unwrap_or_else(|_| panic!("{name} declared"))
            .value_reference
    }

    fn set_reals(&self, names: &[&str], values: &[f64]) -> Check {
        let vrs: Vec<u32> = names.iter().map(|n| self.vr(n)).collect();
        // SAFETY: a live instance; arrays of the length passed.
        let status = unsafe {
            self.fmu
                .lib
                .fmi2SetReal(self.c, vrs.as_ptr(), vrs.len(), values.as_ptr())
        };
        expect(&format!("fmi2SetReal {names:?}"), status, OK)
    }

    fn get_reals(&self, names: &[&str]) -> Result<Vec<f64>, String> {
        let vrs: Vec<u32> = names.iter().map(|n| self.vr(n)).collect();
        let mut values = vec![0.0; vrs.len()];
        // SAFETY: as above.
        let status = unsafe {
            self.fmu
                .lib
                .fmi2GetReal(self.c, vrs.as_ptr(), vrs.len(), values.as_mut_ptr())
        };
        expect(&format!("fmi2GetReal {names:?}"), status, OK)?;
        match values.iter().find(|v| !v.is_finite()) {
            Some(v) => Err(format!("fmi2GetReal {names:?} gave {v}")),
            None => Ok(values),
        }
    }

    fn outputs(&self) -> &'static [&'static str] {
        if self.bearing {
            &["F_x", "F_y", "eps", "p_max", "K_xx", "C_yy", "power_loss"]
        } else {
            &["e_x", "e_y", "q", "q_dot", "mechanical_energy"]
        }
    }

    /// Inputs for step `k`: an orbit inside the clearance, or a stiff spring-damper joint.
    fn inputs(&self, k: usize) -> Check {
        if self.bearing {
            let angle = 0.05 * k as f64;
            let r = 20e-6 * (0.2 + 0.6 * (0.01 * k as f64).sin().abs());
            let e = [r * angle.cos(), r * angle.sin()];
            let names = ["e_x", "e_y", "v_x", "v_y", "omega"];
            self.set_reals(&names, &[e[0], e[1], -0.05 * e[1], 0.05 * e[0], 200.0])
        } else {
            let k = 1e6 * (1.0 + 0.001 * k as f64);
            self.set_reals(&["K_xx", "K_yy", "C_xx", "C_yy"], &[k, k, 1e3, 1e3])
        }
    }

    fn initialize(&self) -> Check {
        let lib = &self.fmu.lib;
        // SAFETY: a live instance.
        unsafe {
            expect(
                "fmi2SetupExperiment",
                lib.fmi2SetupExperiment(self.c, 1, 1e-6, 0.0, 1, 1.0),
                OK,
            )?;
            expect(
                "fmi2EnterInitializationMode",
                lib.fmi2EnterInitializationMode(self.c),
                OK,
            )?;
        }
        if self.bearing {
            // The finite model: its pressure field is the warm start that FMU states carry.
            let names = [self.vr("model"), self.vr("n_theta"), self.vr("n_z")];
            let values = [4, 16, 6];
            // SAFETY: arrays of three.
            let status = unsafe { lib.fmi2SetInteger(self.c, names.as_ptr(), 3, values.as_ptr()) };
            expect("fmi2SetInteger", status, OK)?;
            self.set_reals(&["L"], &[0.006])?;
        } else {
            self.set_reals(&["crank_speed_0"], &[220.0])?;
        }
        self.inputs(0)?;
        self.get_reals(self.outputs())?;
        // SAFETY: a live instance.
        let status = unsafe { lib.fmi2ExitInitializationMode(self.c) };
        expect("fmi2ExitInitializationMode", status, OK)
    }

    fn steps(&self, range: std::ops::Range<usize>, h: f64) -> Check {
        for k in range {
            self.inputs(k)?;
            // SAFETY: a live instance.
            let status = unsafe { self.fmu.lib.fmi2DoStep(self.c, k as f64 * h, h, 1) };
            expect(&format!("fmi2DoStep {k}"), status, OK)?;
            self.get_reals(self.outputs())?;
            if self.bearing {
                self.directional()?;
            }
        }
        Ok(())
    }

    fn directional(&self) -> Check {
        let unknowns = [self.vr("F_x"), self.vr("F_y")];
        let knowns = [self.vr("e_x"), self.vr("v_y")];
        let seed = [1.0, 0.0];
        let mut out = [0.0; 2];
        // SAFETY: arrays of two.
        let status = unsafe {
            self.fmu.lib.fmi2GetDirectionalDerivative(
                self.c,
                unknowns.as_ptr(),
                2,
                knowns.as_ptr(),
                2,
                seed.as_ptr(),
                out.as_mut_ptr(),
            )
        };
        expect("fmi2GetDirectionalDerivative", status, OK)
    }

    fn get_state(&self, state: &mut fmi2FMUstate) -> Check {
        // SAFETY: a live instance; `state` NULL or one of its states.
        let status = unsafe { self.fmu.lib.fmi2GetFMUstate(self.c, state) };
        expect("fmi2GetFMUstate", status, OK)
    }

    fn set_state(&self, state: fmi2FMUstate) -> Check {
        // SAFETY: one of its states.
        let status = unsafe { self.fmu.lib.fmi2SetFMUstate(self.c, state) };
        expect("fmi2SetFMUstate", status, OK)
    }

    fn serialize(&self, state: fmi2FMUstate) -> Result<Vec<fmi2Byte>, String> {
        let lib = &self.fmu.lib;
        let mut size = 0;
        // SAFETY: one of its states; a buffer of `size` bytes.
        unsafe {
            expect(
                "fmi2SerializedFMUstateSize",
                lib.fmi2SerializedFMUstateSize(self.c, state, &mut size),
                OK,
            )?;
            let mut bytes = vec![0; size];
            let status = lib.fmi2SerializeFMUstate(self.c, state, bytes.as_mut_ptr(), size);
            expect("fmi2SerializeFMUstate", status, OK)?;
            Ok(bytes)
        }
    }

    fn deserialize(&self, bytes: &[fmi2Byte], state: &mut fmi2FMUstate) -> fmi2Status {
        // SAFETY: `bytes.len()` bytes; `state` NULL or one of its states.
        unsafe {
            self.fmu
                .lib
                .fmi2DeSerializeFMUstate(self.c, bytes.as_ptr(), bytes.len(), state)
        }
    }

    fn reinitialize(&self) -> Check {
        // SAFETY: a live instance.
        let status = unsafe { self.fmu.lib.fmi2Reset(self.c) };
        expect("fmi2Reset", status, OK)?;
        self.initialize()
    }
}

fn lifecycle(fmu: &RawFmu) -> Check {
    let records = Records::default();
    let lib = &fmu.lib;
    let bearing = fmu.identifier == "JournalBearing";
    let functions = raw::callbacks(&records);
    // SAFETY: valid strings and callbacks, `records` outlives every instance.
    let refused = unsafe {
        lib.fmi2Instantiate(
            c"refused".as_ptr(),
            fmi2Type_fmi2CoSimulation,
            c"{not-this-fmu}".as_ptr(),
            std::ptr::null(),
            &functions,
            0,
            1,
        )
    };
    if !refused.is_null() {
        return Err("a wrong GUID was accepted".into());
    }
    let instances: Vec<Session> = [c"first", c"second"]
        .iter()
        .map(|name: &&CStr| Session {
            fmu,
            c: fmu.instantiate(name, &records, true),
            bearing,
        })
        .collect();
    if instances.iter().any(|s| s.c.is_null()) {
        return Err("fmi2Instantiate refused the FMU's own GUID".into());
    }
    let result = instances.iter().try_for_each(run);
    for session in &instances {
        // SAFETY: live instances, freed once.
        unsafe { lib.fmi2FreeInstance(session.c) };
    }
    result?;
    let logged = records.lock().unwrap().len();
    if logged == 0 {
        return Err("nothing was logged".into());
    }
    eprintln!(
        "fmu_lifecycle: {}: life cycle complete, {logged} log messages",
        fmu.identifier
    );
    Ok(())
}

fn run(s: &Session) -> Check {
    let h = 1e-5;
    let lib = &s.fmu.lib;
    let all = [c"logAll".as_ptr()];
    // SAFETY: a live instance; one category.
    let status = unsafe { lib.fmi2SetDebugLogging(s.c, 1, 1, all.as_ptr()) };
    expect("fmi2SetDebugLogging", status, OK)?;
    s.initialize()?;
    s.steps(0..40, h)?;

    // States: get, serialize, deserialize into a new one, set it, update the first in place.
    let mut saved: fmi2FMUstate = std::ptr::null_mut();
    s.get_state(&mut saved)?;
    let bytes = s.serialize(saved)?;
    let mut copy: fmi2FMUstate = std::ptr::null_mut();
    expect(
        "fmi2DeSerializeFMUstate",
        s.deserialize(&bytes, &mut copy),
        OK,
    )?;
    s.set_state(copy)?;
    s.steps(40..60, h)?;
    s.get_state(&mut saved)?;
    // Into an existing state, too.
    expect(
        "fmi2DeSerializeFMUstate",
        s.deserialize(&bytes, &mut copy),
        OK,
    )?;

    // A failed step: the journal past the clearance, or a force that is not a number.
    if s.bearing {
        s.set_reals(&["e_x", "e_y"], &[30e-6, 0.0])?;
    } else {
        s.set_reals(&["F_x"], &[f64::NAN])?;
    }
    // SAFETY: a live instance.
    let status = unsafe { lib.fmi2DoStep(s.c, 60.0 * h, h, 1) };
    expect("fmi2DoStep into a failure", status, DISCARD)?;
    let mut last = 0.0;
    // SAFETY: one real.
    let status =
        unsafe { lib.fmi2GetRealStatus(s.c, fmi2StatusKind_fmi2LastSuccessfulTime, &mut last) };
    expect("fmi2GetRealStatus", status, OK)?;
    s.set_state(saved)?;
    s.steps(60..80, h)?;

    // A bad call: a step at the wrong time is fmi2Error; reset and run again.
    // SAFETY: a live instance.
    let status = unsafe { lib.fmi2DoStep(s.c, 1.0, h, 1) };
    expect("fmi2DoStep at the wrong time", status, ERROR)?;
    s.get_reals(s.outputs())?;
    s.reinitialize()?;
    s.steps(0..20, h)?;

    // Garbage is refused and leaves nothing behind.
    let garbage = [0x4c_i8, 0x4a, 0x73, 0x74, 1, 2, 3];
    let mut none: fmi2FMUstate = std::ptr::null_mut();
    expect(
        "fmi2DeSerializeFMUstate of garbage",
        s.deserialize(&garbage, &mut none),
        ERROR,
    )?;
    s.reinitialize()?;
    s.steps(0..10, h)?;

    // Free one state; `saved` is left to fmi2FreeInstance.
    // SAFETY: one of its states.
    let status = unsafe { lib.fmi2FreeFMUstate(s.c, &mut copy) };
    expect("fmi2FreeFMUstate", status, OK)?;
    // SAFETY: a live instance.
    let status = unsafe { lib.fmi2Terminate(s.c) };
    expect("fmi2Terminate", status, OK)
}

fn main() {
    let root = PathBuf::from(env!("CARGO_MANIFEST_DIR"));
    let mut paths: Vec<PathBuf> = std::env::args_os().skip(1).map(PathBuf::from).collect();
    if paths.is_empty() {
        paths = ["JournalBearing", "SliderCrank"]
            .iter()
            .map(|id| root.join(format!("fmu-build/{id}.fmu")))
            .collect();
    }
    for path in &paths {
        if let Err(message) = RawFmu::load(path).and_then(|fmu| lifecycle(&fmu)) {
            eprintln!("fmu_lifecycle: {}: {message}", path.display());
            std::process::exit(2);
        }
    }
}
