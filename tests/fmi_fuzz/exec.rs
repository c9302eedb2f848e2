//! Running a sequence: one live instance per slot, each call checked against the reference.

use super::*;

/// One live instance and what the reference knows about it.
pub(crate) struct Instance {
    pub(crate) c: fmi2Component,
    /// The loaded binary that made it (its functions are called).
    pub(crate) binary: usize,
    /// The model its GUID chose.
    pub(crate) which: usize,
    /// None after restoring an FMU state whose bytes were corrupted: from then on only the
    /// status's validity is checked, until a reset or a known state is restored.
    pub(crate) snap: Option<Snap>,
    pub(crate) states: Vec<(fmi2FMUstate, Option<Snap>)>,
    pub(crate) logging: [bool; 6],
    pub(crate) records: Box<Records>,
}

/// A state pointer resolved for one call.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Resolved {
    Null,
    /// Index into this instance's states.
    Own(usize),
    Alien,
}

pub(crate) struct Exec<'w> {
    pub(crate) world: &'w World,
    pub(crate) slots: [Option<Instance>; 2],
    /// Serialized states: the model they belong to, the bytes and what they hold.
    pub(crate) blobs: Vec<(usize, Vec<u8>, Snap)>,
    /// What the "zeroed memory" component points to; checked to stay zero.
    pub(crate) zeroed: Box<[u64; 64]>,
    pub(crate) resources: CString,
}

pub(crate) static STATS: Mutex<Option<Stats>> = Mutex::new(None);

#[derive(Default)]
pub(crate) struct Stats {
    pub(crate) sequences: u64,
    pub(crate) calls: u64,
    pub(crate) statuses: [u64; 6],
    pub(crate) functions: HashMap<&'static str, u64>,
    /// (function, phase before the call) -> calls, for judging how deep the sequences go.
    pub(crate) phases: HashMap<(&'static str, String), u64>,
    /// Deserialization of bit-flipped states: accepted, refused.
    pub(crate) flipped: [u64; 2],
}

/// The call running now, for the watchdog.
pub(crate) static RUNNING: Mutex<Option<(Instant, String)>> = Mutex::new(None);
pub(crate) static TRACE: Mutex<Vec<String>> = Mutex::new(Vec::new());

pub(crate) fn start_watchdog(limit: Duration) {
    static STARTED: OnceLock<()> = OnceLock::new();
    STARTED.get_or_init(|| {
        std::thread::spawn(move || loop {
            std::thread::sleep(Duration::from_millis(100));
            let running = RUNNING.lock().unwrap_or_else(|e| e.into_inner()).clone();
            if let Some((since, what)) = running {
                if since.elapsed() > limit {
                    let trace = TRACE.lock().unwrap_or_else(|e| e.into_inner()).join("\n  ");
                    eprintln!(
                        "fmi_fuzz: HANG: {what} has run for more than {limit:?}; sequence so \
                         far:\n  {trace}"
                    );
                    std::process::exit(3);
                }
            }
        });
    });
}

pub(crate) type Check = Result<(), String>;

pub(crate) fn fail<T>(message: String) -> Result<T, String> {
    Err(message)
}

/// An output argument, or NULL.
pub(crate) fn out<T>(null: bool, value: &mut T) -> *mut T {
    if null {
        std::ptr::null_mut()
    } else {
        value
    }
}

pub(crate) fn same(a: f64, b: f64) -> bool {
    a.to_bits() == b.to_bits() || (a.is_nan() && b.is_nan())
}

impl<'w> Exec<'w> {
    pub(crate) fn new(world: &'w World) -> Self {
        let resources = world.fmus[0].import.canonical_resource_path_string();
        Self {
            world,
            slots: [None, None],
            blobs: Vec::new(),
            zeroed: Box::new([0; 64]),
            resources: CString::new(resources).unwrap(),
        }
    }

    pub(crate) fn run(&mut self, steps: &[Step]) -> Check {
        TRACE.lock().unwrap().clear();
        for (i, (op, recover)) in steps.iter().enumerate() {
            self.run_one(i, op)?;
            let slot = op.slot();
            let in_error = slot < 2
                && self.slots[slot]
                    .as_ref()
                    .and_then(|instance| instance.snap.as_ref())
                    .is_some_and(|snap| snap.phase == Error);
            if *recover && in_error {
                self.run_one(i, &Op::Reinit(slot))?;
            }
        }
        Ok(())
    }

    pub(crate) fn run_one(&mut self, i: usize, op: &Op) -> Check {
        TRACE.lock().unwrap().push(format!("{i}: {op:?}"));
        let phase = match op.slot() {
            slot @ (0 | 1) => match &self.slots[slot] {
                Some(instance) => format!("{:?}", instance.snap.as_ref().map(|s| s.phase)),
                None => "empty".into(),
            },
            _ => "pseudo".into(),
        };
        if let Some(stats) = STATS.lock().unwrap().as_mut() {
            *stats.phases.entry((op.function(), phase)).or_default() += 1;
        }
        *RUNNING.lock().unwrap() = Some((Instant::now(), format!("call {i} {op:?}")));
        let result = self.apply(op);
        *RUNNING.lock().unwrap() = None;
        if let Some(stats) = STATS.lock().unwrap().as_mut() {
            *stats.functions.entry(op.function()).or_default() += 1;
        }
        result.map_err(|m| format!("call {i} {op:?}: {m}"))?;
        if self.zeroed.iter().any(|&word| word != 0) {
            return fail(format!("call {i} {op:?} wrote to a foreign component"));
        }
        Ok(())
    }

    /// Counts one fmi2 call and its status (None: fmi2FreeInstance, which returns nothing).
    pub(crate) fn count(status: Option<fmi2Status>) {
        if let Some(stats) = STATS.lock().unwrap().as_mut() {
            stats.calls += 1;
            if let Some(status) = status {
                stats.statuses[(status as usize).min(5)] += 1;
            }
        }
    }

    /// The component of `slot` and, for a live one, its model's table.
    pub(crate) fn component(&self, slot: Slot) -> fmi2Component {
        match slot {
            0 | 1 => self.slots[slot]
                .as_ref()
                .map_or(std::ptr::null_mut(), |i| i.c),
            NULL_SLOT => std::ptr::null_mut(),
            _ => self.zeroed.as_ptr() as fmi2Component,
        }
    }

    /// The binary to call for `slot` (a dead slot's calls go to the bearing's).
    pub(crate) fn lib(&self, slot: Slot) -> &'w Fmi2Binding {
        let binary = match slot {
            0 | 1 => self.slots[slot].as_ref().map_or(0, |i| i.binary),
            _ => 0,
        };
        &self.world.fmus[binary].lib
    }

    pub(crate) fn table(&self, slot: Slot) -> &'w Table {
        let which = match slot {
            0 | 1 => self.slots[slot].as_ref().map_or(BEARING, |i| i.which),
            _ => BEARING,
        };
        &self.world.tables[which]
    }

    pub(crate) fn resolve_ref(&self, slot: Slot, ty: Ty, r: Ref) -> u32 {
        let table = self.table(slot);
        match r {
            Ref::Input(i) => {
                let inputs: Vec<&Var> = table
                    .of(ty)
                    .filter(|v| v.causality == Causality::Input)
                    .collect();
                if inputs.is_empty() {
                    self.resolve_ref(slot, ty, Ref::Typed(i))
                } else {
                    inputs[i % inputs.len()].vr
                }
            }
            Ref::Typed(i) => {
                let typed: Vec<&Var> = table.of(ty).collect();
                if typed.is_empty() {
                    i as u32
                } else {
                    typed[i % typed.len()].vr
                }
            }
            Ref::Any(i) => table.vars[i % table.vars.len()].vr,
            Ref::Raw(vr) => vr,
        }
    }

    /// The reference's phase of the instance in `slot` (None: no instance, or unknown).
    pub(crate) fn phase(&self, slot: Slot) -> Option<Phase> {
        let instance = self.slots.get(slot)?.as_ref()?;
        instance.snap.as_ref().map(|s| s.phase)
    }

    pub(crate) fn gate(&self, slot: Slot, phases: &[Phase]) -> Option<Allowed> {
        gate(self.phase(slot), phases)
    }

    pub(crate) fn resolve_refs<'r>(
        &self,
        slot: Slot,
        ty: Ty,
        refs: impl IntoIterator<Item = &'r Ref>,
    ) -> Vec<u32> {
        refs.into_iter()
            .map(|&r| self.resolve_ref(slot, ty, r))
            .collect()
    }

    pub(crate) fn resolve_state(&self, slot: Slot, r: StateRef) -> (fmi2FMUstate, Resolved) {
        let own = |s: Slot| self.slots.get(s).and_then(Option::as_ref);
        match r {
            StateRef::Own(i) => match own(slot) {
                Some(instance) if !instance.states.is_empty() => {
                    let i = i % instance.states.len();
                    (instance.states[i].0, Resolved::Own(i))
                }
                _ => (std::ptr::null_mut(), Resolved::Null),
            },
            StateRef::OtherSlot(i) => match own(1 - slot.min(1)) {
                Some(other) if !other.states.is_empty() && slot < 2 => {
                    (other.states[i % other.states.len()].0, Resolved::Alien)
                }
                _ => (std::ptr::null_mut(), Resolved::Null),
            },
            StateRef::Foreign => (self.zeroed[8..].as_ptr() as fmi2FMUstate, Resolved::Alien),
            StateRef::Null => (std::ptr::null_mut(), Resolved::Null),
        }
    }

    /// Records the state `func` made or overwrote: (how its target resolved, the pointer
    /// passed in, the pointer handed back), holding `snap`.
    pub(crate) fn adopt_state(
        &mut self,
        slot: Slot,
        (resolved, existing, pointer): (Resolved, fmi2FMUstate, fmi2FMUstate),
        snap: Option<Snap>,
        func: &str,
    ) -> Check {
        let instance = self.slots[slot].as_mut().unwrap();
        match resolved {
            Resolved::Own(i) if pointer == existing => instance.states[i].1 = snap,
            Resolved::Own(_) => return fail(format!("{func} moved an existing state")),
            _ if pointer.is_null() || instance.states.iter().any(|s| s.0 == pointer) => {
                return fail(format!("{func} returned {pointer:?}"));
            }
            _ => instance.states.push((pointer, snap)),
        }
        Ok(())
    }

    /// Checks a status against what a component that is not a live instance must answer.
    pub(crate) fn check_dead(slot: Slot, status: fmi2Status) -> Check {
        Self::count(Some(status));
        if status == ERROR_STATUS {
            Ok(())
        } else {
            fail(format!(
                "a call on {} returned {}, expected fmi2Error",
                ["", "", "a NULL component", "a foreign component"][slot.min(3)],
                status_name(status)
            ))
        }
    }

    pub(crate) fn apply(&mut self, op: &Op) -> Check {
        match *op {
            Op::Instantiate { .. } => return self.instantiate(op),
            Op::Reinit(slot) => {
                let setup = Op::Setup {
                    slot,
                    tolerance: None,
                    start: 0.0,
                    stop: None,
                };
                for part in [
                    Op::Reset(slot),
                    setup,
                    Op::EnterInit(slot),
                    Op::ExitInit(slot),
                ] {
                    self.apply(&part)
                        .map_err(|m| format!("{} of {op:?}: {m}", part.function()))?;
                }
                return Ok(());
            }
            Op::Deserialize {
                slot,
                then_set: true,
                ..
            } if slot < 2 => {
                let states = |exec: &Self| exec.slots[slot].as_ref().map_or(0, |i| i.states.len());
                let before = states(self);
                self.apply_one(op)?;
                let after = states(self);
                if after > before {
                    return self.apply_one(&Op::SetState(slot, StateRef::Own(after - 1)));
                }
                return Ok(());
            }
            _ => {}
        }
        self.apply_one(op)
    }

    /// One fmi2 call, checked.
    pub(crate) fn apply_one(&mut self, op: &Op) -> Check {
        let slot = op.slot();
        let live = slot < 2 && self.slots[slot].is_some();
        let before = if live {
            self.slots[slot]
                .as_ref()
                .unwrap()
                .records
                .lock()
                .unwrap()
                .len()
        } else {
            0
        };
        let (status, allowed) = match self.call(op, live)? {
            Some(outcome) => outcome,
            None => return Ok(()), // fmi2FreeInstance: nothing returned
        };
        if !live {
            return Self::check_dead(slot, status);
        }
        Self::count(Some(status));
        let instance = self.slots[slot].as_mut().unwrap();
        if !allowed.contains(status) {
            return fail(format!(
                "returned {} (phase {:?}), allowed {:?}",
                status_name(status),
                instance.snap.as_ref().map(|s| s.phase),
                allowed
            ));
        }
        if status == ERROR_STATUS || status == FATAL_STATUS {
            if let Some(snap) = instance.snap.as_mut() {
                if snap.phase != Fatal {
                    snap.phase = if status == FATAL_STATUS { Fatal } else { Error };
                }
            }
        }
        check_log(instance, before, status)
    }
}

impl<'w> Exec<'w> {
    pub(crate) fn snap(&mut self, slot: Slot) -> &mut Snap {
        self.slots[slot].as_mut().unwrap().snap.as_mut().unwrap()
    }

    /// fmi2SetReal, fmi2SetInteger or fmi2SetBoolean of `pairs` through `call`.
    pub(crate) fn set_values<V: Settable>(
        &mut self,
        slot: Slot,
        pairs: &[(Ref, V)],
        arrays: &Arrays,
        call: impl FnOnce(usize, *const u32, *const V::Raw) -> fmi2Status,
    ) -> (fmi2Status, Allowed) {
        let table = self.table(slot);
        let vrs = self.resolve_refs(slot, V::TY, pairs.iter().map(|p| &p.0));
        let values: Vec<V::Raw> = pairs
            .iter()
            .zip(&vrs)
            .map(|((_, v), &vr)| v.raw(table.start(V::TY, vr)))
            .collect();
        let apply = |snap: &mut Snap, vr, i: usize| V::store(snap, vr, values[i]);
        self.set_call(slot, V::TY, arrays, &vrs, &values, call, apply)
    }

    /// A fmi2SetXXX: `call(n, vrs, values)` with the arrays as `arrays` says, and what the
    /// reference allows (see [`Exec::set_expectation`]).
    #[allow(clippy::too_many_arguments)]
    pub(crate) fn set_call<T>(
        &mut self,
        slot: Slot,
        ty: Ty,
        arrays: &Arrays,
        vrs: &[u32],
        values: &[T],
        call: impl FnOnce(usize, *const u32, *const T) -> fmi2Status,
        apply: impl FnMut(&mut Snap, u32, usize),
    ) -> (fmi2Status, Allowed) {
        let (n, p_vrs, p_values) = arrays.pointers(vrs, values);
        let status = call(n, p_vrs, p_values);
        let closed = self.gate(slot, WRITABLE);
        (
            status,
            self.set_expectation(slot, ty, arrays, vrs, closed, apply),
        )
    }

    /// A fmi2GetXXX into a buffer filled with `fill`: its status, what the reference allows
    /// and the buffer.
    pub(crate) fn get_call<T: Clone>(
        &self,
        slot: Slot,
        ty: Ty,
        arrays: &Arrays,
        vrs: &[u32],
        fill: T,
        call: impl FnOnce(usize, *const u32, *mut T) -> fmi2Status,
    ) -> (fmi2Status, Allowed, Vec<T>) {
        let mut out = vec![fill; vrs.len()];
        let (n, p_vrs, p_out) = arrays.pointers_mut(vrs, &mut out);
        let status = call(n, p_vrs, p_out);
        let closed = self.gate(slot, READABLE);
        (
            status,
            self.get_expectation(slot, ty, arrays, vrs, closed),
            out,
        )
    }

    /// The statuses of a fmi2SetXXX on a live instance; applies what the FMU applies (in
    /// order, up to the first bad reference) to the reference's values.
    pub(crate) fn set_expectation(
        &mut self,
        slot: Slot,
        ty: Ty,
        arrays: &Arrays,
        vrs: &[u32],
        closed: Option<Allowed>,
        mut apply: impl FnMut(&mut Snap, u32, usize),
    ) -> Allowed {
        let n = if arrays.zero { 0 } else { vrs.len() };
        if n > 0 && (arrays.null_refs || arrays.null_values) {
            return Allowed::only(ERROR_STATUS);
        }
        if let Some(closed) = closed {
            return closed;
        }
        let table = self.table(slot);
        let snap = self.snap(slot);
        for (i, &vr) in vrs[..n].iter().enumerate() {
            match table.find(ty, vr) {
                Some(var) if may_set(var, snap.phase) => apply(snap, vr, i),
                _ => return Allowed::only(ERROR_STATUS),
            }
        }
        Allowed::only(OK)
    }

    /// The statuses of a fmi2GetXXX on a live instance.
    pub(crate) fn get_expectation(
        &self,
        slot: Slot,
        ty: Ty,
        arrays: &Arrays,
        vrs: &[u32],
        closed: Option<Allowed>,
    ) -> Allowed {
        let n = if arrays.zero { 0 } else { vrs.len() };
        if n > 0 && (arrays.null_refs || arrays.null_values) {
            return Allowed::only(ERROR_STATUS);
        }
        if let Some(closed) = closed {
            return closed;
        }
        let instance = self.slots[slot].as_ref().unwrap();
        let (table, snap) = (self.table(slot), instance.snap.as_ref().unwrap());
        let mut allowed = Allowed::NONE;
        for &vr in &vrs[..n] {
            match table.find(ty, vr) {
                None => return allowed.with(ERROR_STATUS),
                Some(var) if var.causality == Causality::Output => {
                    match output_readable(instance.which, table, snap) {
                        // After a discarded step the outputs are those of the last accepted
                        // point, answered with fmi2Warning (the SliderCrank's: at the time its
                        // committed internal steps reached), or fmi2Error where even they
                        // cannot be computed.
                        _ if snap.phase == StepFailed => {
                            allowed = allowed.with(WARNING_STATUS).with(ERROR_STATUS)
                        }
                        Film::Yes => {}
                        Film::No => return allowed.with(ERROR_STATUS),
                        Film::Maybe => allowed = allowed.with(ERROR_STATUS),
                    }
                }
                Some(_) => {}
            }
        }
        allowed.with(OK)
    }

    /// Values read with fmi2GetReal: parameters and inputs as set, outputs finite.
    pub(crate) fn check_reals(&self, slot: Slot, vrs: &[u32], out: &[f64]) -> Check {
        let table = self.table(slot);
        let snap = self.slots[slot].as_ref().unwrap().snap.as_ref().unwrap();
        for (vr, &got) in vrs.iter().zip(out) {
            let var = table.find(Ty::Real, *vr).unwrap();
            if var.causality == Causality::Output {
                if !got.is_finite() {
                    return fail(format!("output {} = {got} returned with fmi2OK", var.name));
                }
            } else if !same(snap.reals[vr], got) {
                return fail(format!(
                    "{} reads {got:e}, was set to {:e}",
                    var.name, snap.reals[vr]
                ));
            }
        }
        Ok(())
    }

    #[allow(clippy::too_many_arguments)]
    pub(crate) unsafe fn status_call(
        &mut self,
        slot: Slot,
        c: fmi2Component,
        lib: &Fmi2Binding,
        function: u8,
        kind: fmi2StatusKind,
        null_value: bool,
        closed: Option<Allowed>,
    ) -> Result<(fmi2Status, Allowed), String> {
        let error = Allowed::only(ERROR_STATUS);
        let mut status_value = 77;
        let mut real = f64::NAN;
        let mut integer = -77;
        let mut boolean = -77;
        let mut string: fmi2String = std::ptr::null();
        let n = null_value;
        let status = unsafe {
            match function {
                0 => lib.fmi2GetStatus(c, kind, out(n, &mut status_value)),
                1 => lib.fmi2GetRealStatus(c, kind, out(n, &mut real)),
                2 => lib.fmi2GetIntegerStatus(c, kind, out(n, &mut integer)),
                3 => lib.fmi2GetBooleanStatus(c, kind, out(n, &mut boolean)),
                _ => lib.fmi2GetStringStatus(c, kind, out(n, &mut string)),
            }
        };
        let supported = match function {
            1 => kind == fmi2StatusKind_fmi2LastSuccessfulTime,
            3 => kind == fmi2StatusKind_fmi2Terminated,
            _ => false,
        };
        // A status the slave cannot give is fmi2Discard (FMI 2.0 section 2.1.3), not an error.
        let allowed = if let Some(closed) = closed {
            closed
        } else if supported && null_value {
            error
        } else if supported {
            Allowed::only(OK)
        } else {
            Allowed::only(DISCARD_STATUS)
        };
        if status == OK && supported && slot < 2 {
            if let Some(snap) = self.slots[slot].as_ref().and_then(|i| i.snap.as_ref()) {
                let (first, last) = snap.last_successful;
                if function == 1 && !(same(real, first) || (first..=last).contains(&real)) {
                    return fail(format!(
                        "last successful time {real} is not in [{first}, {last}]"
                    ));
                }
                if function == 3 && boolean != 0 {
                    return fail(format!("terminated = {boolean}"));
                }
            }
        }
        Ok((status, allowed))
    }

    pub(crate) unsafe fn serialize(
        &mut self,
        slot: Slot,
        c: fmi2Component,
        lib: &Fmi2Binding,
        state: StateRef,
        buffer: Buffer,
        gate: &dyn Fn(&[Phase]) -> Option<Allowed>,
    ) -> Result<(fmi2Status, Allowed), String> {
        let error = Allowed::only(ERROR_STATUS);
        let (pointer, resolved) = self.resolve_state(slot, state);
        let live = slot < 2 && self.slots[slot].is_some();
        let mut size = 0usize;
        let size_argument = if let Buffer::NullSize = buffer {
            std::ptr::null_mut()
        } else {
            &mut size as *mut usize
        };
        let status = unsafe { lib.fmi2SerializedFMUstateSize(c, pointer, size_argument) };
        let allowed = if let Buffer::NullSize = buffer {
            error
        } else {
            gate(NOT_FATAL).unwrap_or(match resolved {
                Resolved::Own(_) => Allowed::only(OK),
                _ => error,
            })
        };
        if status != OK || !live || !allowed.contains(OK) {
            return Ok((status, allowed));
        }
        if size == 0 {
            return fail("fmi2SerializedFMUstateSize gave 0 bytes".into());
        }
        let length = match buffer {
            Buffer::Short => size - 1,
            Buffer::Long => size + 16,
            _ => size,
        };
        let mut bytes = vec![0 as fmi2Byte; length];
        let data = if let Buffer::Null = buffer {
            std::ptr::null_mut()
        } else {
            bytes.as_mut_ptr()
        };
        let status = unsafe { lib.fmi2SerializeFMUstate(c, pointer, data, length) };
        let allowed = match buffer {
            Buffer::Null | Buffer::Short => error,
            _ => Allowed::only(OK),
        };
        if status == OK && allowed.contains(OK) {
            let instance = self.slots[slot].as_ref().unwrap();
            if let (Resolved::Own(i), Some(_)) = (resolved, &instance.snap) {
                if let Some(snap) = instance.states[i].1.clone() {
                    let bytes: Vec<u8> = bytes[..size].iter().map(|&b| b as u8).collect();
                    if self.blobs.len() >= 8 {
                        self.blobs.remove(0);
                    }
                    self.blobs.push((instance.which, bytes, snap));
                }
            }
        }
        Ok((status, allowed))
    }

    #[allow(clippy::too_many_arguments)]
    pub(crate) unsafe fn deserialize(
        &mut self,
        slot: Slot,
        c: fmi2Component,
        lib: &Fmi2Binding,
        blob: &Blob,
        into: StateRef,
        null_pointer: bool,
        gate: &dyn Fn(&[Phase]) -> Option<Allowed>,
    ) -> Result<(fmi2Status, Allowed), String> {
        let error = Allowed::only(ERROR_STATUS);
        let live = slot < 2 && self.slots[slot].is_some();
        let which = self
            .slots
            .get(slot)
            .and_then(Option::as_ref)
            .map(|i| i.which);
        let stored = |i: usize| (!self.blobs.is_empty()).then(|| &self.blobs[i % self.blobs.len()]);
        // The bytes, and what decoding them must give: Some(Some(snap)) a known state,
        // Some(None) a state of unknown content (OK or Error), None an error.
        let (bytes, expect): (Option<Vec<u8>>, Option<Option<Snap>>) = match blob {
            Blob::Stored(i) => match stored(*i) {
                Some((w, b, s)) => (
                    Some(b.clone()),
                    (Some(*w) == which).then(|| Some(s.clone())),
                ),
                None => (Some(vec![]), None),
            },
            Blob::Truncated(i, n) => match stored(*i) {
                Some((_, b, _)) => (Some(b[..n % b.len()].to_vec()), None),
                None => (Some(vec![]), None),
            },
            Blob::Flipped(i, at, bit) => match stored(*i) {
                Some((w, b, _)) => {
                    let mut b = b.clone();
                    let at = at % b.len();
                    b[at] ^= 1 << bit;
                    (Some(b), (Some(*w) == which).then_some(None))
                }
                None => (Some(vec![]), None),
            },
            Blob::Garbage(g) => {
                let maybe = g.starts_with(b"LJst");
                (Some(g.clone()), maybe.then_some(None))
            }
            Blob::Empty => (Some(vec![]), None),
            Blob::NullBytes => (None, None),
        };
        let (existing, resolved) = self.resolve_state(slot, into);
        let mut pointer = existing;
        let argument = out(null_pointer, &mut pointer);
        let (data, size) = match &bytes {
            Some(b) => (b.as_ptr() as *const fmi2Byte, b.len()),
            None => (std::ptr::null(), 16),
        };
        let status = unsafe { lib.fmi2DeSerializeFMUstate(c, data, size, argument) };
        if let (Blob::Flipped(..), Some(stats)) = (blob, STATS.lock().unwrap().as_mut()) {
            stats.flipped[usize::from(status != OK)] += 1;
        }
        let allowed = if bytes.is_none() || null_pointer {
            error
        } else if let Some(closed) = gate(NOT_FATAL) {
            closed
        } else {
            match (&expect, resolved) {
                (None, _) | (_, Resolved::Alien) => error,
                (Some(Some(_)), _) => Allowed::only(OK),
                (Some(None), _) => Allowed::of(&[OK, ERROR_STATUS]),
            }
        };
        if live && status == OK && allowed.contains(OK) {
            let made = (resolved, existing, pointer);
            self.adopt_state(slot, made, expect.flatten(), "fmi2DeSerializeFMUstate")?;
        }
        Ok((status, allowed))
    }

    pub(crate) fn instantiate(&mut self, op: &Op) -> Check {
        let Op::Instantiate {
            slot,
            binary,
            guid,
            name,
            kind,
            null_functions,
            resources,
            logging,
        } = *op
        else {
            unreachable!()
        };
        let slot = slot.min(1);
        if let Some(old) = self.slots[slot].take() {
            // SAFETY: a live instance of that binary.
            unsafe { self.world.fmus[old.binary].lib.fmi2FreeInstance(old.c) };
        }
        let world = self.world;
        let which = match guid {
            Guid::Own => Some(binary),
            Guid::Other => Some(1 - binary),
            _ => None,
        };
        let guid_text = match guid {
            Guid::Own | Guid::Other => {
                Some(CString::new(world.tables[which.unwrap()].guid.clone()).unwrap())
            }
            Guid::Garbage => Some(CString::new("{not-a-guid}").unwrap()),
            Guid::Null => None,
        };
        let not_utf8 = [0xffu8, 0xfe, 0];
        let text = |t: Text, good: &CString| -> *const c_char {
            match t {
                Text::Good => good.as_ptr(),
                Text::Null => std::ptr::null(),
                Text::NotUtf8 => not_utf8.as_ptr() as *const c_char,
            }
        };
        let instance_name = CString::new(format!("fuzz{slot}")).unwrap();
        let foreign = CString::new("http://example.com/resources").unwrap();
        let location = match resources {
            Resources::Null => std::ptr::null(),
            Resources::FileUri => self.resources.as_ptr(),
            Resources::Foreign => foreign.as_ptr(),
            Resources::NotUtf8 => not_utf8.as_ptr() as *const c_char,
        };
        let records = Box::<Records>::default();
        let functions = callbacks(&records);
        // SAFETY: valid or deliberately NULL arguments; `records` outlives the instance.
        let c = unsafe {
            world.fmus[binary].lib.fmi2Instantiate(
                text(name, &instance_name),
                kind,
                guid_text.as_ref().map_or(std::ptr::null(), |g| g.as_ptr()),
                location,
                if null_functions {
                    std::ptr::null()
                } else {
                    &functions
                },
                0,
                i32::from(logging),
            )
        };
        let good = !null_functions
            && matches!(name, Text::Good)
            && kind == fmi2Type_fmi2CoSimulation
            && which.is_some();
        let logged = records.lock().unwrap().clone();
        // fmi2Instantiate's "status": refused (as Error) or not.
        Self::count(Some(if c.is_null() { ERROR_STATUS } else { OK }));
        for record in &logged {
            check_record(record)?;
        }
        if !good {
            if !c.is_null() {
                // SAFETY: just made.
                unsafe { world.fmus[binary].lib.fmi2FreeInstance(c) };
                return fail("fmi2Instantiate accepted bad arguments".into());
            }
            let reported = logged.iter().any(|r| r.status == ERROR_STATUS);
            if !null_functions && !reported {
                return fail("a refused fmi2Instantiate logged no reason".into());
            }
            return Ok(());
        }
        if c.is_null() {
            return fail(format!(
                "fmi2Instantiate refused good arguments: {logged:?}"
            ));
        }
        let warned = logged.iter().any(|r| r.status == WARNING_STATUS);
        let odd_location = matches!(resources, Resources::Foreign | Resources::NotUtf8);
        if warned != odd_location {
            return fail(format!(
                "resource location {resources:?}: warning logged = {warned}"
            ));
        }
        let which = which.unwrap();
        let mut switches = [true; 6];
        switches[0] = logging;
        switches[5] = logging;
        self.slots[slot] = Some(Instance {
            c,
            binary,
            which,
            snap: Some(Snap::fresh(&world.tables[which])),
            states: Vec::new(),
            logging: switches,
            records,
        });
        Ok(())
    }
}

impl Drop for Exec<'_> {
    fn drop(&mut self) {
        for instance in self.slots.iter_mut().filter_map(Option::take) {
            // SAFETY: a live instance of that binary; its records are dropped after this.
            unsafe {
                self.world.fmus[instance.binary]
                    .lib
                    .fmi2FreeInstance(instance.c)
            };
        }
    }
}

impl Arrays {
    /// (n, vr pointer, value pointer) for a fmi2SetXXX.
    pub(crate) fn pointers<T>(&self, vrs: &[u32], values: &[T]) -> (usize, *const u32, *const T) {
        let n = if self.zero { 0 } else { vrs.len() };
        let p_vr = if self.null_refs {
            std::ptr::null()
        } else {
            vrs.as_ptr()
        };
        let p_values = if self.null_values {
            std::ptr::null()
        } else {
            values.as_ptr()
        };
        (n, p_vr, p_values)
    }

    /// (n, vr pointer, value pointer) for a fmi2GetXXX.
    pub(crate) fn pointers_mut<T>(
        &self,
        vrs: &[u32],
        values: &mut [T],
    ) -> (usize, *const u32, *mut T) {
        let (n, p_vr, _) = self.pointers(vrs, values);
        let p_values = if self.null_values {
            std::ptr::null_mut()
        } else {
            values.as_mut_ptr()
        };
        (n, p_vr, p_values)
    }
}
