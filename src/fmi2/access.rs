//! fmi2Get/SetXXX and fmi2GetDirectionalDerivative on an [`Instance`]: which variable may be
//! read or written in which state (FMI 2.0 CS state table and its footnotes).
#![forbid(unsafe_code)]

use super::instance::{Instance, Status};
use super::logging::Level;
use super::machine::Phase;
use super::model::ModelObject;
use super::variables::{Access, Causality, ValueRef, Variability, Variable};
use Phase::*;

impl Instance {
    /// The variable `vr` of family `access`, if this call may read (or write) it now.
    fn check_access(
        &mut self,
        access: Access,
        vr: ValueRef,
        write: bool,
    ) -> Result<&'static Variable, Status> {
        let Some(variable) = self.info().variable(access, vr) else {
            return Err(self.fail(&format!("no {access:?} variable has value reference {vr}")));
        };
        if write && !may_set(variable, self.phase) {
            let message = format!(
                "{} ({:?}, {:?}) cannot be set in state {:?}",
                variable.name, variable.causality, variable.variability, self.phase
            );
            return Err(self.fail(&message));
        }
        Ok(variable)
    }

    /// Shared body of the four fmi2GetXXX. `T: Recorded` keeps the Real values handed out, so
    /// that after a discarded step a variable the model cannot compute at the failed inputs
    /// is answered with fmi2Warning and its last value instead of an error.
    pub fn get_values<T: Recorded>(
        &mut self,
        access: Access,
        vrs: &[ValueRef],
        out: &mut [T],
        get: impl Fn(&mut dyn ModelObject, ValueRef) -> Result<T, String>,
    ) -> Status {
        // Every reference is checked before the model prepares for them (no allocation on
        // this per-step path: the lookups are repeated below, a binary search each).
        for &vr in vrs {
            if let Err(status) = self.check_access(access, vr, false) {
                return status;
            }
        }
        if let Err(status) = self.call_model(|m| m.prepare_get(access, vrs)) {
            return status;
        }
        let mut status = Status::Ok;
        for (&vr, slot) in vrs.iter().zip(out.iter_mut()) {
            let variable = match self.check_access(access, vr, false) {
                Ok(variable) => variable,
                Err(status) => return status,
            };
            let index = self.info().index_of(access, vr).expect("checked") - 1;
            match self.call_model(|m| get(m, vr)) {
                Ok(Ok(value)) => {
                    value.record(&mut self.last_reals[index]);
                    *slot = value;
                }
                Ok(Err(message)) => {
                    let last = T::recall(self.last_reals[index]);
                    match last {
                        Some(value) if self.phase() == Phase::StepFailed => {
                            self.report(
                                Level::Warning,
                                &format!(
                                    "{}: {message}; after the discarded step this is its last valid value, {}",
                                    variable.name,
                                    value.describe()
                                ),
                            );
                            *slot = value;
                            status = Status::Warning;
                        }
                        _ => return self.fail(&format!("{}: {message}", variable.name)),
                    }
                }
                Err(status) => return status,
            }
        }
        status
    }

    /// Shared body of the four fmi2SetXXX.
    pub fn set_values<T: Copy>(
        &mut self,
        access: Access,
        vrs: &[ValueRef],
        values: &[T],
        set: impl Fn(&mut dyn ModelObject, ValueRef, T) -> Result<(), String>,
    ) -> Status {
        for (&vr, &value) in vrs.iter().zip(values) {
            let variable = match self.check_access(access, vr, true) {
                Ok(variable) => variable,
                Err(status) => return status,
            };
            match self.call_model(|m| set(m, vr, value)) {
                Ok(Ok(())) => {}
                Ok(Err(message)) => return self.fail(&format!("{}: {message}", variable.name)),
                Err(status) => return status,
            }
        }
        Status::Ok
    }

    pub fn directional_derivative(
        &mut self,
        unknowns: &[ValueRef],
        knowns: &[ValueRef],
        seed: &[f64],
        out: &mut [f64],
    ) -> Status {
        if !self.info().provides_directional_derivative {
            return self.fail("not provided (providesDirectionalDerivative = false)");
        }
        for (&vr, wanted) in unknowns
            .iter()
            .map(|vr| (vr, Causality::Output))
            .chain(knowns.iter().map(|vr| (vr, Causality::Input)))
        {
            match self.info().variable(Access::Real, vr) {
                Some(v) if v.causality == wanted => {}
                _ => {
                    let message = format!("value reference {vr} is not a Real {wanted:?}");
                    return self.fail(&message);
                }
            }
        }
        match self.call_model(|m| m.directional_derivative(unknowns, knowns, seed, out)) {
            Ok(Ok(())) => Status::Ok,
            Ok(Err(message)) => self.fail(&message),
            Err(status) => status,
        }
    }
}

/// FMI 2.0 CS state table, footnotes on fmi2SetXXX: before and during initialization anything
/// with a start value to set (parameters, inputs); after it, inputs and tunable parameters.
fn may_set(variable: &Variable, phase: Phase) -> bool {
    match (variable.causality, phase) {
        (Causality::Output, _) => false,
        (Causality::Input, Instantiated | InitializationMode | StepComplete) => true,
        (Causality::Parameter, Instantiated | InitializationMode) => true,
        (Causality::Parameter, StepComplete) => variable.variability == Variability::Tunable,
        _ => false,
    }
}

/// A value type of fmi2GetXXX, as far as the last-value record is concerned: only Reals are
/// computed (the other types are parameters, which never fail to read).
pub trait Recorded: Sized {
    fn record(&self, _slot: &mut Option<f64>) {}
    fn recall(_slot: Option<f64>) -> Option<Self> {
        None
    }
    fn describe(&self) -> String {
        String::new()
    }
}

impl Recorded for f64 {
    fn record(&self, slot: &mut Option<f64>) {
        *slot = Some(*self);
    }
    fn recall(slot: Option<f64>) -> Option<Self> {
        slot
    }
    fn describe(&self) -> String {
        format!("{self:e}")
    }
}

impl Recorded for i32 {}
impl Recorded for String {}
