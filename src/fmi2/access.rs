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

    /// Shared body of the four fmi2GetXXX. After a discarded step the model answers with the
    /// outputs of its last accepted point (`CoSimModel::do_step`); the call then says so with
    /// fmi2Warning, once per call, since those outputs do not describe the inputs the master
    /// last set. A warning the model raised while reading (`CoSimModel::take_warning`) also
    /// makes the call answer fmi2Warning.
    pub fn get_values<T>(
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
        let mut outputs_read = false;
        for (&vr, slot) in vrs.iter().zip(out.iter_mut()) {
            let variable = match self.check_access(access, vr, false) {
                Ok(variable) => variable,
                Err(status) => return status,
            };
            match self.call_model(|m| get(m, vr)) {
                Ok(Ok(value)) => *slot = value,
                Ok(Err(message)) => return self.fail(&format!("{}: {message}", variable.name)),
                Err(status) => return status,
            }
            outputs_read |= variable.causality == Causality::Output;
        }
        let mut status = Status::Ok;
        match self.call_model(|m| m.take_warning()) {
            Ok(Some(message)) => {
                self.report(Level::Warning, &message);
                status = Status::Warning;
            }
            Ok(None) => {}
            Err(status) => return status,
        }
        if outputs_read && self.phase == StepFailed {
            let message = format!(
                "the last step was discarded (fmi2DoStep answered fmi2Discard): the outputs are \
                 those of the last accepted point, t = {}, not of the inputs set for the \
                 discarded step",
                self.last_successful_time()
            );
            self.report(Level::Warning, &message);
            status = Status::Warning;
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
