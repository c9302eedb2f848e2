//! After fmi2DoStep answers fmi2Discard the instance is in the standard's stepFailed state
//! (FMI 2.0 section 4.2.4): it must still answer the getters "for debugging", the status
//! functions, fmi2Terminate, fmi2Reset and fmi2SetFMUstate. Raw C calls, since an importer's
//! safe API raises on the first non-OK status: each call's fmi2Status is checked exactly.
//!
//! The post-discard sequence replays what FMUComplianceChecker (fmi2_cs_simulate) does after a
//! discarded step: read every output, ask fmi2GetRealStatus(fmi2LastSuccessfulTime) and
//! fmi2GetBooleanStatus(fmi2Terminated), terminate, free.

mod common;

use common::raw::{status_name, RawFmu, Records};
use common::*;
use fmi::fmi2::binding::*;

/// One raw instance with its log.
struct Session {
    fmu: RawFmu,
    c: fmi2Component,
    records: Box<Records>,
}

impl Session {
    fn new(identifier: &str, start_s: f64, tolerance: Option<f64>) -> Self {
        let fmu = RawFmu::load(&fmu_path(identifier)).expect("the FMU loads");
        let records = Box::new(Records::default());
        let c = fmu.instantiate(c"discard", &records, false);
        assert!(!c.is_null());
        let session = Self { fmu, c, records };
        let lib = &session.fmu.lib;
        unsafe {
            let defined = fmi2Boolean::from(tolerance.is_some());
            let status =
                lib.fmi2SetupExperiment(c, defined, tolerance.unwrap_or(0.0), start_s, 0, 0.0);
            session.ok(status, "fmi2SetupExperiment");
            session.ok(lib.fmi2EnterInitializationMode(c), "enter init");
        }
        session
    }

    fn exit_init(&self) {
        let status = unsafe { self.fmu.lib.fmi2ExitInitializationMode(self.c) };
        self.ok(status, "exit init");
    }

    fn ok(&self, status: fmi2Status, what: &str) {
        assert_eq!(
            status,
            fmi2Status_fmi2OK,
            "{what}: {} (log: {:?})",
            status_name(status),
            self.records.lock().unwrap()
        );
    }

    fn vr(&self, name: &str) -> u32 {
        vr(&self.fmu.import, name)
    }

    /// Every variable of `causality` in the FMU's own modelDescription.xml.
    fn variables(&self, causality: &str) -> Vec<(String, u32)> {
        let xml = self
            .fmu
            .model_description_xml()
            .expect("modelDescription.xml");
        let document = roxmltree::Document::parse(&xml).expect("modelDescription parses");
        document
            .descendants()
            .filter(|n| n.has_tag_name("ScalarVariable"))
            .filter(|n| n.attribute("causality") == Some(causality))
            .map(|n| {
                let name = n.attribute("name").unwrap().to_owned();
                let vr = n.attribute("valueReference").unwrap().parse().unwrap();
                (name, vr)
            })
            .collect()
    }

    fn set(&self, name: &str, value: f64) {
        let vr = self.vr(name);
        let status = unsafe { self.fmu.lib.fmi2SetReal(self.c, &vr, 1, &value) };
        self.ok(status, name);
    }

    fn get_all(&self, vrs: &[u32]) -> (fmi2Status, Vec<f64>) {
        let mut values = vec![f64::NAN; vrs.len()];
        let status = unsafe {
            self.fmu
                .lib
                .fmi2GetReal(self.c, vrs.as_ptr(), vrs.len(), values.as_mut_ptr())
        };
        (status, values)
    }

    fn step(&self, t_s: f64, h_s: f64) -> fmi2Status {
        unsafe { self.fmu.lib.fmi2DoStep(self.c, t_s, h_s, 0) }
    }

    fn last_successful_time(&self) -> (fmi2Status, f64) {
        let mut t = f64::NAN;
        let status = unsafe {
            self.fmu
                .lib
                .fmi2GetRealStatus(self.c, fmi2StatusKind_fmi2LastSuccessfulTime, &mut t)
        };
        (status, t)
    }

    fn messages(&self, status: fmi2Status) -> Vec<String> {
        let records = self.records.lock().unwrap();
        records
            .iter()
            .filter(|r| r.status == status)
            .map(|r| r.message.clone())
            .collect()
    }

    /// FMUComplianceChecker's calls after a discarded step, up to (not including) free:
    /// every output read, both status queries, fmi2GetStatus, terminate. Returns the outputs.
    fn checker_post_discard(&self, expected_last_time_s: f64) -> Vec<f64> {
        let outputs: Vec<u32> = self.variables("output").iter().map(|v| v.1).collect();
        let (status, values) = self.get_all(&outputs);
        assert!(
            status == fmi2Status_fmi2OK || status == fmi2Status_fmi2Warning,
            "outputs after a discard: {} (log {:?})",
            status_name(status),
            self.records.lock().unwrap()
        );
        assert!(values.iter().all(|v| v.is_finite()), "{values:?}");
        // One by one as well, as some importers read them.
        for &vr in &outputs {
            let (status, _) = self.get_all(&[vr]);
            assert!(
                status == fmi2Status_fmi2OK || status == fmi2Status_fmi2Warning,
                "output {vr}: {}",
                status_name(status)
            );
        }
        let (status, t) = self.last_successful_time();
        self.ok(status, "fmi2GetRealStatus(fmi2LastSuccessfulTime)");
        assert_eq!(t, expected_last_time_s, "fmi2LastSuccessfulTime");
        let mut terminated = 7;
        let status = unsafe {
            self.fmu.lib.fmi2GetBooleanStatus(
                self.c,
                fmi2StatusKind_fmi2Terminated,
                &mut terminated,
            )
        };
        self.ok(status, "fmi2GetBooleanStatus(fmi2Terminated)");
        assert_eq!(terminated, 0, "the slave never asks to end the run");
        // A synchronous slave has no fmi2DoStepStatus to give: section 2.1.3 prescribes
        // fmi2Discard for status information the slave cannot return (not an error).
        let mut step_status = 99;
        let status = unsafe {
            self.fmu
                .lib
                .fmi2GetStatus(self.c, fmi2StatusKind_fmi2DoStepStatus, &mut step_status)
        };
        assert_eq!(status_name(status), "fmi2Discard");
        values
    }
}

impl Drop for Session {
    fn drop(&mut self) {
        unsafe { self.fmu.lib.fmi2FreeInstance(self.c) };
    }
}

/// A bearing stepped once at a valid point (outputs read, as every master does), then with
/// its journal pushed past the clearance: the film collapses and the step is discarded.
fn discarded_bearing() -> (Session, Vec<f64>) {
    let s = Session::new(FMU, 0.0, None);
    s.exit_init();
    let c_m = 20e-6; // the default clearance
    s.set("e_x", 0.5 * c_m);
    s.set("omega", 100.0);
    assert_eq!(s.step(0.0, 1e-4), fmi2Status_fmi2OK);
    let outputs: Vec<u32> = s.variables("output").iter().map(|v| v.1).collect();
    let (status, valid) = s.get_all(&outputs);
    s.ok(status, "outputs at the valid point");
    s.set("e_x", 1.5 * c_m);
    let status = s.step(1e-4, 1e-4);
    assert_eq!(status_name(status), "fmi2Discard", "film collapse");
    (s, valid)
}

#[test]
fn bearing_outputs_stay_readable_after_a_discard_with_their_last_valid_values() {
    let (s, valid) = discarded_bearing();
    // The discarded step started at 1e-4 s and commits nothing: that is the last good time.
    let after = s.checker_post_discard(1e-4);
    assert_eq!(after, valid, "the last valid values, bit for bit");
    assert_warned_last_accepted(&s);
    let status = unsafe { s.fmu.lib.fmi2Terminate(s.c) };
    s.ok(status, "fmi2Terminate after a discard");
    assert!(s.messages(fmi2Status_fmi2Error).is_empty());
}

/// The reads after a discard said why their values are not those of the inputs last set.
fn assert_warned_last_accepted(s: &Session) {
    let warnings = s.messages(fmi2Status_fmi2Warning);
    assert!(
        warnings
            .iter()
            .any(|m| m.contains("fmi2GetReal") && m.contains("last accepted point")),
        "the substituted outputs are explained in a warning: {warnings:?}"
    );
}

/// Gümbel's closed form (the paper's Eqs. 10–11 with ε̇ = φ̇ = 0), which the dynamic model
/// reduces to in steady rotation: F_r = −k 2ε²ω/(1 − ε²)², F_t = k π ε ω/(2 (1 − ε²)^{3/2}),
/// k = μ R L³/(2 c²). With e along +X the line of centres is +X, so (F_x, F_y) = (F_r, F_t).
fn gumbel_force_n(eps: f64, omega_rad_s: f64) -> [f64; 2] {
    // The FMU's default bearing (docs/fmus.md): D = 20 mm, L = 10 mm, c = 20 µm, μ = 0.0117.
    let (radius_m, length_m, clearance_m, mu_pa_s): (f64, f64, f64, f64) =
        (0.010, 0.010, 20e-6, 0.0117);
    let k = mu_pa_s * radius_m * length_m.powi(3) / (2.0 * clearance_m * clearance_m);
    let s = 1.0 - eps * eps;
    [
        -k * 2.0 * eps * eps * omega_rad_s / (s * s),
        k * std::f64::consts::PI * eps * omega_rad_s / (2.0 * s.powf(1.5)),
    ]
}

/// No output read before the discard: the outputs afterwards are still those of the last
/// accepted point (e_x = 0.5 c, omega = 250), not of the collapsed inputs, with fmi2Warning;
/// the status queries and fmi2Terminate answer fmi2OK.
#[test]
fn bearing_outputs_after_a_discard_are_those_of_the_last_accepted_point_unread_before() {
    let s = Session::new(FMU, 0.0, None);
    s.exit_init();
    let c_m = 20e-6;
    s.set("e_x", 0.5 * c_m);
    s.set("omega", 250.0);
    assert_eq!(s.step(0.0, 1e-4), fmi2Status_fmi2OK);
    s.set("e_x", 1.05 * c_m);
    assert_eq!(status_name(s.step(1e-4, 1e-4)), "fmi2Discard");

    let after = s.checker_post_discard(1e-4);
    assert_warned_last_accepted(&s);
    let names = s.variables("output");
    let output = |name: &str| after[names.iter().position(|v| v.0 == name).unwrap()];
    let [f_x, f_y] = gumbel_force_n(0.5, 250.0);
    // The closed form and the model's exact integrals agree to round-off.
    assert!(
        (output("F_x") - f_x).abs() < 1e-9 * f_x.abs(),
        "F_x {} vs {f_x}",
        output("F_x")
    );
    assert!(
        (output("F_y") - f_y).abs() < 1e-9 * f_y.abs(),
        "F_y {} vs {f_y}",
        output("F_y")
    );
    assert_eq!(output("eps"), 0.5);
    // The inputs read back are the accepted ones too.
    let (_, e_x) = s.get_all(&[s.vr("e_x")]);
    assert_eq!(e_x[0], 0.5 * c_m);

    // Every output equals that of a second instance evaluated at the accepted point.
    let reference = Session::new(FMU, 0.0, None);
    reference.exit_init();
    reference.set("e_x", 0.5 * c_m);
    reference.set("omega", 250.0);
    let vrs: Vec<u32> = names.iter().map(|v| v.1).collect();
    let (status, expected) = reference.get_all(&vrs);
    reference.ok(status, "reference outputs");
    assert_eq!(after, expected, "bit for bit");

    s.ok(unsafe { s.fmu.lib.fmi2Terminate(s.c) }, "fmi2Terminate");
    assert!(
        s.messages(fmi2Status_fmi2Error).is_empty(),
        "no call answered fmi2Error: {:?}",
        s.messages(fmi2Status_fmi2Error)
    );
}

#[test]
fn a_discarded_bearing_refuses_steps_but_resets_and_restores() {
    let (s, _) = discarded_bearing();
    // In stepFailed, fmi2DoStep is not allowed (the master must restore or reset first).
    assert_eq!(status_name(s.step(1e-4, 1e-4)), "fmi2Error");
    // From Error too, fmi2Reset brings it back; then a fresh run works.
    let status = unsafe { s.fmu.lib.fmi2Reset(s.c) };
    s.ok(status, "fmi2Reset");

    let (s, _) = discarded_bearing();
    let status = unsafe { s.fmu.lib.fmi2Reset(s.c) };
    s.ok(status, "fmi2Reset straight from stepFailed");

    // fmi2SetFMUstate from stepFailed: take a state at a good point, collapse, restore, step.
    let s = Session::new(FMU, 0.0, None);
    s.exit_init();
    s.set("e_x", 10e-6);
    s.set("omega", 100.0);
    let mut state: fmi2FMUstate = std::ptr::null_mut();
    s.ok(
        unsafe { s.fmu.lib.fmi2GetFMUstate(s.c, &mut state) },
        "get state",
    );
    s.set("e_x", 30e-6);
    assert_eq!(status_name(s.step(0.0, 1e-4)), "fmi2Discard");
    s.ok(
        unsafe { s.fmu.lib.fmi2SetFMUstate(s.c, state) },
        "fmi2SetFMUstate from stepFailed",
    );
    assert_eq!(
        s.step(0.0, 1e-4),
        fmi2Status_fmi2OK,
        "the restored e is valid"
    );
    s.ok(
        unsafe { s.fmu.lib.fmi2FreeFMUstate(s.c, &mut state) },
        "free state",
    );
}

/// A mechanism pushed sideways by a huge held force: the rod cannot reach the pin any more
/// (|e_y - r sin q| > l) within the step, after the integrator has accepted internal steps.
fn discarded_crank() -> (Session, f64) {
    let s = Session::new(CRANK_FMU, 0.0, None);
    s.exit_init();
    assert_eq!(s.step(0.0, 1e-4), fmi2Status_fmi2OK);
    s.set("F_y", 1e6);
    let status = s.step(1e-4, 1e-2);
    assert_eq!(status_name(status), "fmi2Discard");
    let (status, t) = s.last_successful_time();
    s.ok(status, "fmi2LastSuccessfulTime");
    (s, t)
}

#[test]
fn crank_reports_the_time_of_its_last_committed_internal_step() {
    let (s, t) = discarded_crank();
    // The failure comes part-way: by then internal steps were committed, and the outputs
    // (the integrator's state) describe that time, not the step's start.
    assert!(t > 1e-4 && t < 1e-4 + 1e-2, "last successful time {t}");
    let outputs = s.checker_post_discard(t);
    // The outputs are at t, not at the step's start, where the free crank (q(0) = 0,
    // 250 rad/s) had turned only 250 · 1e-4 = 0.025 rad; the force has accelerated it since.
    let names = s.variables("output");
    let q = outputs[names.iter().position(|v| v.0 == "q").unwrap()];
    assert!(q > 0.025 + 250.0 * (t - 1e-4) * 0.5, "q = {q} at t = {t}");
    s.ok(unsafe { s.fmu.lib.fmi2Terminate(s.c) }, "fmi2Terminate");
}

/// The crank angle after one step of `h_s` from `start_s`, and the last successful time.
fn crank_after_one_step(start_s: f64, h_s: f64) -> (f64, f64) {
    let s = Session::new(CRANK_FMU, start_s, None);
    s.exit_init();
    assert_eq!(s.step(start_s, h_s), fmi2Status_fmi2OK);
    let (_, q) = s.get_all(&[s.vr("q")]);
    let (_, t) = s.last_successful_time();
    (q[0], t)
}

#[test]
fn crank_starts_at_the_experiments_start_time() {
    // Closed form over one short step: the free crank starts at q = 0 with q̇ = 250 rad/s and
    // barely slows in 1e-4 s, so q ≈ 250 · 1e-4 = 0.025 rad whatever the start time (a
    // mechanism integrated from t = 0 to startTime + h would give 2.5 rad for startTime 0.01).
    let (q, t) = crank_after_one_step(0.01, 1e-4);
    assert!((q - 0.025).abs() < 1e-4, "q = {q}");
    assert_eq!(t, 0.01 + 1e-4);
    // The equations are autonomous: the same step from t = 0 gives the same angle (up to
    // the rounding of the clock in the step-size control).
    let (q0, _) = crank_after_one_step(0.0, 1e-4);
    assert!((q - q0).abs() < 1e-12, "{q} vs {q0}");
}

/// e_x after 2 ms under a stiff linearised film, with the experiment's tolerance and the
/// `tolerance` parameter as given.
fn crank_e_x(experiment_tolerance: Option<f64>, parameter_tolerance: f64) -> f64 {
    let s = Session::new(CRANK_FMU, 0.0, experiment_tolerance);
    s.set("tolerance", parameter_tolerance);
    s.exit_init();
    stiff_film(&s);
    s.ok(s.step(0.0, 2e-3), "fmi2DoStep");
    s.get_all(&[s.vr("e_x")]).1[0]
}

/// A film-like spring and damper on the pin (F = -K e - C v about e = v = 0), stiff enough to
/// keep e within about the 20 µm clearance.
fn stiff_film(s: &Session) {
    for (name, value) in [("K_xx", 1e9), ("K_yy", 1e9), ("C_xx", 1e4), ("C_yy", 1e4)] {
        s.set(name, value);
    }
}

#[test]
fn a_tolerance_the_master_defines_replaces_the_parameter() {
    let defined = crank_e_x(Some(1e-4), 1e-10);
    let parameter = crank_e_x(None, 1e-4);
    assert_eq!(
        defined, parameter,
        "toleranceDefined 1e-4 acts as the parameter 1e-4"
    );
    let tight = crank_e_x(None, 1e-10);
    assert_ne!(defined, tight, "and the two tolerances give different runs");
}

#[test]
fn e_is_as_accurate_as_the_tolerance_on_the_clearance_scale() {
    // A second run as the reference: the same step at a tolerance 1e4 times tighter. The error
    // in e must scale with tolerance · clearance. Measured: |Δe|/c = 0.04 and 0.07 times the
    // tolerance; fixed absolute tolerances (1e-10 m, 1e-7 m/s; emulated by clearance =
    // 1e-10 m / tolerance) would stall it at 1.7e-7 c, 1.7 times the tolerance 1e-7.
    let reference = crank_e_x(None, 1e-11);
    let c_m = 20e-6;
    assert!(
        reference.abs() > 0.01 * c_m,
        "e moves on the clearance scale: {reference}"
    );
    for tolerance in [1e-5, 1e-7] {
        let e = crank_e_x(None, tolerance);
        let error = (e - reference).abs() / c_m;
        assert!(
            error < 0.5 * tolerance,
            "tolerance {tolerance}: |Δe|/c = {error:e}"
        );
    }
}
