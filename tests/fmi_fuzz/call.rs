//! Making one call through the C ABI and predicting its status.

use super::*;

impl<'w> Exec<'w> {
    /// Makes the call; returns its status and what the reference allows (None for a call
    /// that returns nothing).
    pub(crate) fn call(
        &mut self,
        op: &Op,
        live: bool,
    ) -> Result<Option<(fmi2Status, Allowed)>, String> {
        let slot = op.slot();
        let c = self.component(slot);
        let lib = self.lib(slot);
        let table = self.table(slot);
        let which = if live {
            self.slots[slot].as_ref().unwrap().which
        } else {
            BEARING
        };
        // The reference's view of the phase, for the state-machine gates.
        let phase = self.phase(slot);
        let known = phase.is_some();
        // What a call gated on `phases` must answer when the gate is closed (Some) or open.
        let gate = |phases: &[Phase]| gate(phase, phases);
        let error = Allowed::only(ERROR_STATUS);
        // SAFETY (for every call below): `c` is NULL, zeroed memory, or a live instance of
        // `lib`; every array holds the length passed with it.
        let outcome = unsafe {
            match op {
                Op::Instantiate { .. } | Op::Reinit(_) => unreachable!("handled by `apply`"),
                Op::Free(_) => {
                    lib.fmi2FreeInstance(c);
                    Self::count(None);
                    if live {
                        // States are freed with the instance; then the logger's target.
                        self.slots[slot] = None;
                    }
                    return Ok(None);
                }
                Op::DebugLogging {
                    on,
                    categories,
                    null_array,
                    ..
                } => {
                    let names: Vec<Option<CString>> = categories
                        .iter()
                        .map(|c| {
                            c.map(|i| {
                                CString::new(CATEGORIES.get(i).copied().unwrap_or("logBogus"))
                                    .unwrap()
                            })
                        })
                        .collect();
                    let pointers: Vec<fmi2String> = names
                        .iter()
                        .map(|n| n.as_ref().map_or(std::ptr::null(), |n| n.as_ptr()))
                        .collect();
                    let array = if *null_array {
                        std::ptr::null()
                    } else {
                        pointers.as_ptr()
                    };
                    let status = lib.fmi2SetDebugLogging(c, i32::from(*on), pointers.len(), array);
                    let bad_array = (*null_array && !pointers.is_empty())
                        || categories.iter().any(|c| c.is_none());
                    let unknown = categories.iter().flatten().any(|&i| i >= CATEGORIES.len());
                    let allowed = if bad_array {
                        error
                    } else {
                        gate(NOT_FATAL).unwrap_or(if unknown { error } else { Allowed::only(OK) })
                    };
                    // The switches are the instance's, not part of an FMU state.
                    if status == OK && live && !bad_array && !unknown {
                        let instance = self.slots[slot].as_mut().unwrap();
                        let indices: Vec<usize> = categories.iter().flatten().copied().collect();
                        if indices.is_empty() || indices.contains(&5) {
                            instance.logging = [*on; 6];
                        }
                        for i in indices {
                            instance.logging[i] = *on;
                        }
                    }
                    (status, allowed)
                }
                Op::Setup {
                    tolerance,
                    start,
                    stop,
                    ..
                } => {
                    let status = lib.fmi2SetupExperiment(
                        c,
                        i32::from(tolerance.is_some()),
                        tolerance.unwrap_or(0.0),
                        *start,
                        i32::from(stop.is_some()),
                        stop.unwrap_or(0.0),
                    );
                    let allowed = gate(&[Instantiated]).unwrap_or_else(|| {
                        let bad_stop = stop.is_some_and(|s| s.is_nan() || s < *start);
                        // A defined tolerance must be a relative tolerance in (0, 1).
                        let bad_tolerance =
                            tolerance.is_some_and(|t| !(t.is_finite() && t > 0.0 && t < 1.0));
                        if !start.is_finite() || bad_stop || bad_tolerance {
                            error
                        } else {
                            Allowed::only(OK)
                        }
                    });
                    if status == OK && known {
                        let snap = self.snap(slot);
                        snap.setup = true;
                        snap.time = *start;
                        snap.last_successful = (*start, *start);
                        snap.stop = *stop;
                    }
                    (status, allowed)
                }
                Op::EnterInit(_) => {
                    let status = lib.fmi2EnterInitializationMode(c);
                    let allowed = gate(&[Instantiated]).unwrap_or_else(|| {
                        let setup = self.slots[slot]
                            .as_ref()
                            .unwrap()
                            .snap
                            .as_ref()
                            .unwrap()
                            .setup;
                        Allowed::only(if setup { OK } else { WARNING_STATUS })
                    });
                    if (status == OK || status == WARNING_STATUS) && known {
                        self.snap(slot).phase = Initialization;
                    }
                    (status, allowed)
                }
                Op::ExitInit(_) => {
                    let status = lib.fmi2ExitInitializationMode(c);
                    let allowed = gate(&[Initialization]).unwrap_or_else(|| {
                        let snap = self.slots[slot].as_ref().unwrap().snap.as_ref().unwrap();
                        Allowed::only(if parameters_valid(which, table, snap) {
                            OK
                        } else {
                            ERROR_STATUS
                        })
                    });
                    if status == OK && known {
                        let snap = self.snap(slot);
                        snap.phase = StepComplete;
                        snap.initialized = true;
                        snap.accept_inputs(table);
                    }
                    (status, allowed)
                }
                Op::Terminate(_) => {
                    let status = lib.fmi2Terminate(c);
                    let allowed = gate(&[StepComplete, StepFailed]).unwrap_or(Allowed::only(OK));
                    if status == OK && known {
                        self.snap(slot).phase = Terminated;
                    }
                    (status, allowed)
                }
                Op::Reset(_) => {
                    let status = lib.fmi2Reset(c);
                    let allowed = match phase {
                        None => Allowed::any_valid(),
                        Some(Fatal) => Allowed::of(&[ERROR_STATUS, FATAL_STATUS]),
                        _ => Allowed::only(OK),
                    };
                    if status == OK && live {
                        self.slots[slot].as_mut().unwrap().snap = Some(Snap::fresh(table));
                    }
                    (status, allowed)
                }
                Op::SetReal(_, pairs, arrays) => {
                    let call = |n, vrs, values| lib.fmi2SetReal(c, vrs, n, values);
                    self.set_values(slot, pairs, arrays, call)
                }
                Op::SetInteger(_, pairs, arrays) => {
                    let call = |n, vrs, values| lib.fmi2SetInteger(c, vrs, n, values);
                    self.set_values(slot, pairs, arrays, call)
                }
                Op::SetBoolean(_, pairs, arrays) => {
                    let call = |n, vrs, values| lib.fmi2SetBoolean(c, vrs, n, values);
                    self.set_values(slot, pairs, arrays, call)
                }
                Op::SetString(_, pairs, arrays) => {
                    let vrs = self.resolve_refs(slot, Ty::String, pairs.iter().map(|p| &p.0));
                    let strings: Vec<Option<CString>> = pairs
                        .iter()
                        .map(|(_, s)| s.as_ref().map(|s| CString::new(s.as_str()).unwrap()))
                        .collect();
                    let pointers: Vec<fmi2String> = strings
                        .iter()
                        .map(|s| s.as_ref().map_or(std::ptr::null(), |s| s.as_ptr()))
                        .collect();
                    let call = |n, vrs, values| lib.fmi2SetString(c, vrs, n, values);
                    let (status, allowed) = self.set_call(
                        slot,
                        Ty::String,
                        arrays,
                        &vrs,
                        &pointers,
                        call,
                        |_, _, _| {},
                    );
                    // A NULL string in well-formed arrays is refused before anything else.
                    let null_string = !(arrays.zero || arrays.null_refs || arrays.null_values)
                        && strings.iter().any(Option::is_none);
                    (status, if null_string { error } else { allowed })
                }
                Op::GetReal(_, refs, arrays) => {
                    let vrs = self.resolve_refs(slot, Ty::Real, refs);
                    let call = |n, vrs, out| lib.fmi2GetReal(c, vrs, n, out);
                    let sentinel = f64::from_bits(0x7ff8_dead_beef_0001);
                    let (status, allowed, out) =
                        self.get_call(slot, Ty::Real, arrays, &vrs, sentinel, call);
                    if status == OK && known && !arrays.zero {
                        self.check_reals(slot, &vrs, &out)?;
                    }
                    (status, allowed)
                }
                Op::GetInteger(_, refs, arrays) => {
                    let vrs = self.resolve_refs(slot, Ty::Integer, refs);
                    let call = |n, vrs, out| lib.fmi2GetInteger(c, vrs, n, out);
                    let (status, allowed, out) =
                        self.get_call(slot, Ty::Integer, arrays, &vrs, i32::MIN + 7, call);
                    if status == OK && known && !arrays.zero {
                        let snap = self.slots[slot].as_ref().unwrap().snap.as_ref().unwrap();
                        if let Some((vr, got)) = vrs
                            .iter()
                            .zip(&out)
                            .find(|(vr, got)| snap.ints[vr] != **got)
                        {
                            return fail(format!(
                                "integer {vr} reads {got}, was set to {}",
                                snap.ints[vr]
                            ));
                        }
                    }
                    (status, allowed)
                }
                Op::GetBoolean(_, refs, arrays) => {
                    let vrs = self.resolve_refs(slot, Ty::Boolean, refs);
                    let call = |n, vrs, out| lib.fmi2GetBoolean(c, vrs, n, out);
                    let (status, allowed, _) =
                        self.get_call(slot, Ty::Boolean, arrays, &vrs, 0, call);
                    (status, allowed)
                }
                Op::GetString(_, refs, arrays) => {
                    let vrs = self.resolve_refs(slot, Ty::String, refs);
                    let call = |n, vrs, out| lib.fmi2GetString(c, vrs, n, out);
                    let null: fmi2String = std::ptr::null();
                    let (status, allowed, _) =
                        self.get_call(slot, Ty::String, arrays, &vrs, null, call);
                    (status, allowed)
                }
                Op::DoStep { time, step, .. } => {
                    let current = self
                        .slots
                        .get(slot)
                        .and_then(Option::as_ref)
                        .and_then(|i| i.snap.as_ref())
                        .map_or(0.0, |s| s.time);
                    let t = match *time {
                        Time::Current => current,
                        Time::Plus(dt) => current + dt,
                        Time::Lit(t) => t,
                    };
                    let status = lib.fmi2DoStep(c, t, *step, 1);
                    let allowed = gate(&[StepComplete]).unwrap_or_else(|| {
                        let snap = self.slots[slot].as_ref().unwrap().snap.as_ref().unwrap();
                        let h = *step;
                        let tolerance = (1e-9 * snap.time.abs().max(1.0)).min(0.5 * h);
                        let well_formed = t.is_finite()
                            && h.is_finite()
                            && h > 0.0
                            && (t + h).is_finite()
                            && (t - snap.time).abs() <= tolerance
                            && snap.stop.is_none_or(|stop| t + h <= stop + tolerance);
                        if !well_formed {
                            return error;
                        }
                        match step_completes(which, table, snap, h) {
                            Film::Yes => Allowed::only(OK),
                            Film::No if parameters_valid(which, table, snap) => {
                                Allowed::only(DISCARD_STATUS)
                            }
                            Film::No => error,
                            Film::Maybe => Allowed::of(&[OK, DISCARD_STATUS]),
                        }
                    });
                    if known {
                        let snap = self.snap(slot);
                        if status == OK {
                            snap.time = t + step;
                            snap.last_successful = (snap.time, snap.time);
                            snap.accept_inputs(table);
                        } else if status == DISCARD_STATUS {
                            snap.phase = StepFailed;
                            snap.last_successful = (snap.time, snap.time + step.max(0.0));
                            if which == BEARING {
                                snap.return_to_accepted();
                            }
                        }
                    }
                    (status, allowed)
                }
                Op::CancelStep(_) => {
                    let status = lib.fmi2CancelStep(c);
                    let allowed = match phase {
                        None | Some(Fatal) => Allowed::of(&[ERROR_STATUS, FATAL_STATUS]),
                        _ => error,
                    };
                    (status, allowed)
                }
                Op::Status {
                    function,
                    kind,
                    null_value,
                    ..
                } => self.status_call(
                    slot,
                    c,
                    lib,
                    *function,
                    *kind,
                    *null_value,
                    gate(STATUS_READABLE),
                )?,
                Op::GetState {
                    into, null_pointer, ..
                } => {
                    let (existing, resolved) = self.resolve_state(slot, *into);
                    let mut pointer = existing;
                    let status = lib.fmi2GetFMUstate(c, out(*null_pointer, &mut pointer));
                    let allowed = if *null_pointer {
                        error
                    } else {
                        gate(NOT_FATAL).unwrap_or(match resolved {
                            Resolved::Alien => error,
                            _ => Allowed::only(OK),
                        })
                    };
                    if live && status == OK && allowed.contains(OK) {
                        let snap = self.slots[slot].as_ref().unwrap().snap.clone();
                        let made = (resolved, existing, pointer);
                        self.adopt_state(slot, made, snap, "fmi2GetFMUstate")?;
                    }
                    (status, allowed)
                }
                Op::SetState(_, r) => {
                    let (state, resolved) = self.resolve_state(slot, *r);
                    let status = lib.fmi2SetFMUstate(c, state);
                    let allowed = match resolved {
                        Resolved::Null | Resolved::Alien => error,
                        Resolved::Own(_) => gate(NOT_FATAL).unwrap_or(Allowed::only(OK)),
                    };
                    if let (Resolved::Own(i), true, OK) = (resolved, live, status) {
                        let instance = self.slots[slot].as_mut().unwrap();
                        instance.snap = instance.states[i].1.clone();
                    }
                    (status, allowed)
                }
                Op::FreeState {
                    state,
                    null_pointer,
                    ..
                } => {
                    let (existing, resolved) = self.resolve_state(slot, *state);
                    let mut pointer = existing;
                    let status = lib.fmi2FreeFMUstate(c, out(*null_pointer, &mut pointer));
                    let allowed = match (null_pointer, resolved) {
                        (true, _) => error,
                        (false, Resolved::Null) => Allowed::only(OK),
                        (false, Resolved::Alien) => error,
                        (false, Resolved::Own(_)) => Allowed::only(OK),
                    };
                    if !null_pointer && status != OK && pointer != existing {
                        return fail("a failed fmi2FreeFMUstate changed the pointer".into());
                    }
                    if let (Resolved::Own(i), true, OK) = (resolved, live, status) {
                        if !pointer.is_null() {
                            return fail("fmi2FreeFMUstate did not set the pointer to NULL".into());
                        }
                        self.slots[slot].as_mut().unwrap().states.remove(i);
                    }
                    (status, allowed)
                }
                Op::Serialize { state, buffer, .. } => {
                    self.serialize(slot, c, lib, *state, *buffer, &gate)?
                }
                Op::Deserialize {
                    blob,
                    into,
                    null_pointer,
                    ..
                } => self.deserialize(slot, c, lib, blob, *into, *null_pointer, &gate)?,
                Op::Directional {
                    unknowns,
                    knowns,
                    arrays,
                    ..
                } => {
                    let unknown_vrs: Vec<u32> = unknowns
                        .iter()
                        .map(|r| self.resolve_ref(slot, Ty::Real, *r))
                        .collect();
                    let known_vrs: Vec<u32> = knowns
                        .iter()
                        .map(|(r, _)| self.resolve_ref(slot, Ty::Real, *r))
                        .collect();
                    let seeds: Vec<f64> = knowns.iter().map(|(_, s)| *s).collect();
                    let mut out = vec![f64::NAN; unknown_vrs.len()];
                    let (n_u, p_u, p_out) = arrays.pointers_mut(&unknown_vrs, &mut out);
                    let (n_k, p_k, p_seed) = arrays.pointers(&known_vrs, &seeds);
                    let status =
                        lib.fmi2GetDirectionalDerivative(c, p_u, n_u, p_k, n_k, p_seed, p_out);
                    let null = (n_u > 0 || n_k > 0) && (arrays.null_refs || arrays.null_values);
                    let allowed = if null {
                        error
                    } else {
                        gate(READABLE).unwrap_or_else(|| {
                            let snap = self.slots[slot].as_ref().unwrap().snap.as_ref().unwrap();
                            let u = &unknown_vrs[..n_u];
                            let k = &known_vrs[..n_k];
                            if seeds[..n_k].iter().any(|s| !s.is_finite()) {
                                // A non-finite seed is refused by name (if the call gets
                                // that far: a bad reference is refused first).
                                return error;
                            }
                            directional_expectation(which, table, snap, u, k)
                        })
                    };
                    if status == OK && known {
                        let moderate = seeds.iter().all(|s| s.abs() <= 10.0);
                        if moderate && out[..n_u].iter().any(|x| !x.is_finite()) {
                            return fail(format!("directional derivative {out:?} is not finite"));
                        }
                    }
                    (status, allowed)
                }
                Op::InputDerivatives(_) => {
                    let (vr, order, value) = (0u32, 1, 0.0);
                    let status = lib.fmi2SetRealInputDerivatives(c, &vr, 1, &order, &value);
                    (status, gate(WRITABLE).unwrap_or(error))
                }
                Op::OutputDerivatives(_) => {
                    let (vr, order, mut value) = (0u32, 1, 0.0);
                    let status = lib.fmi2GetRealOutputDerivatives(c, &vr, 1, &order, &mut value);
                    let phases = [StepComplete, StepFailed, Terminated, Error];
                    (status, gate(&phases).unwrap_or(error))
                }
            }
        };
        Ok(Some(outcome))
    }
}
