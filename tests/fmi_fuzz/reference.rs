//! The reference model of the FMI 2.0 co-simulation state machine and of the physics
//! outcomes (what each call may answer).

use super::*;

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Phase {
    Instantiated,
    Initialization,
    StepComplete,
    StepFailed,
    Terminated,
    Error,
    Fatal,
}

pub(crate) use Phase::*;

pub(crate) const NOT_FATAL: &[Phase] = &[
    Instantiated,
    Initialization,
    StepComplete,
    StepFailed,
    Terminated,
    Error,
];
pub(crate) const READABLE: &[Phase] =
    &[Initialization, StepComplete, StepFailed, Terminated, Error];
pub(crate) const WRITABLE: &[Phase] = &[Instantiated, Initialization, StepComplete];
pub(crate) const STATUS_READABLE: &[Phase] = &[StepComplete, StepFailed, Terminated];

/// What an FMU state holds: the phase, the clock and every parameter and input.
#[derive(Debug, Clone)]
pub(crate) struct Snap {
    pub(crate) phase: Phase,
    pub(crate) time: f64,
    pub(crate) stop: Option<f64>,
    pub(crate) setup: bool,
    /// fmi2LastSuccessfulTime lies in this range: one time, except after a discarded
    /// SliderCrank step, which commits its internal steps up to some time within the step.
    pub(crate) last_successful: (f64, f64),
    /// Passed exit of initialization (the SliderCrank has its mechanism then).
    pub(crate) initialized: bool,
    pub(crate) reals: HashMap<u32, f64>,
    pub(crate) ints: HashMap<u32, i32>,
    /// The JournalBearing's inputs at its last accepted point (exit of initialization or the
    /// last completed step): a discarded step puts its inputs back to them.
    pub(crate) accepted_inputs: HashMap<u32, f64>,
}

impl Snap {
    /// Records the current inputs as the last accepted point.
    pub(crate) fn accept_inputs(&mut self, table: &Table) {
        self.accepted_inputs = table
            .vars
            .iter()
            .filter(|v| v.causality == Causality::Input && v.ty == Ty::Real)
            .filter_map(|v| self.reals.get(&v.vr).map(|&x| (v.vr, x)))
            .collect();
    }

    /// Puts the inputs back to the last accepted point (after a discarded bearing step).
    pub(crate) fn return_to_accepted(&mut self) {
        for (vr, x) in &self.accepted_inputs {
            self.reals.insert(*vr, *x);
        }
    }

    pub(crate) fn fresh(table: &Table) -> Self {
        let mut snap = Snap {
            phase: Instantiated,
            time: 0.0,
            stop: None,
            setup: false,
            last_successful: (0.0, 0.0),
            initialized: false,
            reals: HashMap::new(),
            ints: HashMap::new(),
            accepted_inputs: HashMap::new(),
        };
        for var in &table.vars {
            if let Some(start) = var.start {
                match var.ty {
                    Ty::Real => {
                        snap.reals.insert(var.vr, start);
                    }
                    Ty::Integer => {
                        snap.ints.insert(var.vr, start as i32);
                    }
                    _ => {}
                }
            }
        }
        snap
    }

    pub(crate) fn real(&self, table: &Table, name: &str) -> f64 {
        self.reals[&table.vr(name)]
    }

    pub(crate) fn int(&self, table: &Table, name: &str) -> i32 {
        self.ints[&table.vr(name)]
    }
}

/// How the physics answers: certainly, certainly not, or it depends on the numbers.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Film {
    Yes,
    No,
    Maybe,
}

pub(crate) fn positive(x: f64) -> bool {
    x.is_finite() && x > 0.0
}

pub(crate) fn within(x: f64, low: f64, high: f64) -> bool {
    (low..=high).contains(&x)
}

/// The bearing's parameters: None if one is invalid, else whether they are tame (a bearing
/// whose evaluation certainly succeeds at tame inputs, quickly).
pub(crate) fn bearing_parameters(t: &Table, s: &Snap) -> Option<bool> {
    let (d, l, c, mu) = (
        s.real(t, "D"),
        s.real(t, "L"),
        s.real(t, "c"),
        s.real(t, "mu"),
    );
    let model = s.int(t, "model");
    let rule = s.int(t, "quadrature");
    let points = s.int(t, "quadrature_points");
    let (n_theta, n_z) = (s.int(t, "n_theta"), s.int(t, "n_z"));
    let cavitation = s.int(t, "cavitation");
    let (mesh, accuracy) = (s.int(t, "mesh"), s.real(t, "accuracy"));
    let supply = s.int(t, "supply");
    let supply_pa = s.real(t, "supply_pressure");
    let grooves = s.int(t, "groove_count");
    let (groove_angle, groove_width) = (s.real(t, "groove_angle"), s.real(t, "groove_width"));
    let (ambient_pa, initial_fill) = (s.real(t, "ambient_pressure"), s.real(t, "initial_fill"));
    // The mass-conserving film (cavitation 3) needs the finite model; only it takes an ambient
    // pressure other than 0 (with every cavitation option); the initial fill is checked
    // whatever the options.
    let film_valid = within(cavitation as f64, 1.0, 3.0)
        && (cavitation != 3 || model == 4)
        && ambient_pa.is_finite()
        && ambient_pa >= 0.0
        && (ambient_pa == 0.0 || model == 4)
        && within(initial_fill, 0.0, 1.0);
    // Every supply parameter is checked whichever supply is selected.
    let supply_valid = within(supply as f64, 1.0, 3.0)
        && supply_pa.is_finite()
        && supply_pa >= 0.0
        && within(grooves as f64, 1.0, 8.0)
        && groove_angle.is_finite()
        && groove_width > 0.0
        && groove_width < std::f64::consts::TAU / grooves as f64;
    let valid = supply_valid
        && [d, l, c, mu].into_iter().all(positive)
        && c < 0.5 * d
        && within(model as f64, 1.0, 4.0)
        && within(rule as f64, 1.0, 2.0)
        && film_valid
        && within(mesh as f64, 1.0, 3.0)
        && within(accuracy, 1e-4, 0.1)
        && within(points as f64, 1.0, 100_000.0)
        && n_theta >= 4
        && n_z >= 4
        && {
            let m = (n_z as u64).div_ceil(2);
            (n_theta as u64) * m * (2 * m + 1) <= 100_000_000
        };
    valid.then(|| {
        within(d, 1e-3, 1.0)
            && within(l, 1e-4, 1.0)
            && within(c, 1e-7, 1e-3)
            && c <= 0.1 * d
            && within(mu, 1e-4, 10.0)
            // The adaptive mesh (mesh 1) takes its cells from the accuracy: at 0.005 and
            // above it has at most about 2 600.
            && (model != 4 || if mesh == 1 { accuracy >= 0.005 } else { n_theta * n_z <= 4096 })
            && supply_pa <= 1e9
            // A mass-conserving step may also be discarded where e + v h leaves the clearance.
            && cavitation != 3
    })
}

/// Whether the bearing has a film at the current inputs.
pub(crate) fn bearing_film(t: &Table, s: &Snap) -> Film {
    let Some(tame) = bearing_parameters(t, s) else {
        return Film::No;
    };
    let [e_x, e_y, v_x, v_y, omega] =
        ["e_x", "e_y", "v_x", "v_y", "omega"].map(|name| s.real(t, name));
    if ![e_x, e_y, v_x, v_y, omega].iter().all(|x| x.is_finite()) {
        return Film::No;
    }
    let eps = e_x.hypot(e_y) / s.real(t, "c");
    if eps >= 1.0 + 1e-9 {
        return Film::No;
    }
    if tame && eps <= 0.95 && v_x.abs() <= 10.0 && v_y.abs() <= 10.0 && omega.abs() <= 1e4 {
        Film::Yes
    } else {
        Film::Maybe
    }
}

pub(crate) fn crank_parameters_valid(t: &Table, s: &Snap) -> bool {
    let r = |name| s.real(t, name);
    let (crank, rod, com) = (r("crank_length"), r("rod_length"), r("rod_com"));
    common::CRANK_POSITIVE
        .into_iter()
        .all(|name| positive(r(name)))
        && rod > crank
        && com.is_finite()
        && (0.0..=rod).contains(&com)
        && r("g").is_finite()
        && r("g") >= 0.0
        && r("crank_speed_0").is_finite()
        && positive(r("tolerance"))
        && r("tolerance") < 1.0
        && within(s.int(t, "gravity_direction") as f64, 1.0, 3.0)
        && within(s.int(t, "drive") as f64, 1.0, 2.0)
}

pub(crate) fn parameters_valid(which: usize, t: &Table, s: &Snap) -> bool {
    match which {
        BEARING => bearing_parameters(t, s).is_some(),
        _ => crank_parameters_valid(t, s),
    }
}

/// Can an output be read now?
pub(crate) fn output_readable(which: usize, t: &Table, s: &Snap) -> Film {
    match which {
        BEARING => bearing_film(t, s),
        // Before initialization the mechanism is at its initial state, which exists for
        // valid parameters and has finite outputs for tame ones; later it may have run out of
        // reach.
        _ if !s.initialized => {
            let tame = t
                .vars
                .iter()
                .filter(|v| v.causality == Causality::Parameter && v.ty == Ty::Real)
                .all(|v| s.reals[&v.vr].abs() <= 1e3);
            match (crank_parameters_valid(t, s), tame) {
                (false, _) => Film::No,
                (true, true) => Film::Yes,
                (true, false) => Film::Maybe,
            }
        }
        _ => Film::Maybe,
    }
}

/// The SliderCrank does at most this many internal steps in one fmi2DoStep, of at most
/// 1 ms each.
pub(crate) const CRANK_MAX_STEP_S: f64 = 100_000.0 * 1e-3;

/// Does a well-formed fmi2DoStep complete (Yes), discard (No) or either?
pub(crate) fn step_completes(which: usize, t: &Table, s: &Snap, step: f64) -> Film {
    match which {
        BEARING => bearing_film(t, s),
        _ => {
            let inputs_finite = t
                .vars
                .iter()
                .filter(|v| v.causality == Causality::Input)
                .all(|v| s.reals[&v.vr].is_finite());
            if !inputs_finite || step > CRANK_MAX_STEP_S {
                Film::No
            } else {
                Film::Maybe
            }
        }
    }
}

/// fmi2SetXXX: which variables may be set in which phase (all parameters are fixed).
pub(crate) fn may_set(var: &Var, phase: Phase) -> bool {
    match var.causality {
        Causality::Input => WRITABLE.contains(&phase),
        Causality::Parameter => matches!(phase, Instantiated | Initialization),
        _ => false,
    }
}

/// What a call allowed only in `phases` must answer when the gate is closed (Some), for an
/// instance in `phase` (None: unknown); None when it is open.
pub(crate) fn gate(phase: Option<Phase>, phases: &[Phase]) -> Option<Allowed> {
    match phase {
        None => Some(Allowed::any_valid()),
        Some(Fatal) => Some(Allowed::of(&[ERROR_STATUS, FATAL_STATUS])),
        Some(p) if !phases.contains(&p) => Some(Allowed::only(ERROR_STATUS)),
        Some(_) => None,
    }
}

/// The statuses a call may return.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) struct Allowed(u8);

impl Allowed {
    pub(crate) const NONE: Allowed = Allowed(0);
    pub(crate) fn of(statuses: &[fmi2Status]) -> Self {
        Allowed(statuses.iter().fold(0, |bits, &s| bits | 1 << s))
    }
    pub(crate) fn only(status: fmi2Status) -> Self {
        Self::of(&[status])
    }
    pub(crate) fn with(self, status: fmi2Status) -> Self {
        Allowed(self.0 | 1 << status)
    }
    pub(crate) fn contains(self, status: fmi2Status) -> bool {
        status < 8 && self.0 & (1 << status) != 0
    }
    pub(crate) fn any_valid() -> Self {
        Self::of(&[
            fmi2Status_fmi2OK,
            fmi2Status_fmi2Warning,
            fmi2Status_fmi2Discard,
            fmi2Status_fmi2Error,
        ])
    }
}

pub(crate) const OK: fmi2Status = fmi2Status_fmi2OK;
pub(crate) const WARNING_STATUS: fmi2Status = fmi2Status_fmi2Warning;
pub(crate) const DISCARD_STATUS: fmi2Status = fmi2Status_fmi2Discard;
pub(crate) const ERROR_STATUS: fmi2Status = fmi2Status_fmi2Error;
pub(crate) const FATAL_STATUS: fmi2Status = fmi2Status_fmi2Fatal;
