//! The FMI side of SliderCrank: variable access, initialization, step.

use super::variables::*;
use super::{real_slot, SliderCrank, MAX_INTERNAL_STEPS};
use crate::fmi2::{CoSimModel, Experiment, ModelInfo, StepError, ValueRef};
use crate::mechanism::{MechanismIntegrator, Tolerances};

impl CoSimModel for SliderCrank {
    const INFO: &'static ModelInfo = &INFO;

    fn get_real(&mut self, vr: ValueRef) -> Result<f64, String> {
        if let Some(slot) = real_slot(vr) {
            return Ok(self.parameters.reals[slot]);
        }
        if (FIRST_INPUT..E_X).contains(&vr) {
            return Ok(self.input(vr));
        }
        let value = self.state_output(vr)?;
        if !value.is_finite() {
            // e.g. the energy of a mechanism with a rod of 1e308 m: never hand out Inf or NaN.
            let name = VARIABLES
                .iter()
                .find(|v| v.vr == vr)
                .map_or("?", |v| v.name);
            return Err(format!(
                "output {name} = {value} is not finite (parameters or state out of range)"
            ));
        }
        Ok(value)
    }

    fn set_real(&mut self, vr: ValueRef, value: f64) -> Result<(), String> {
        if let Some(slot) = real_slot(vr) {
            self.parameters.reals[slot] = value;
            return Ok(());
        }
        if (FIRST_INPUT..E_X).contains(&vr) {
            self.inputs[(vr - FIRST_INPUT) as usize] = value;
            return Ok(());
        }
        Err(format!("real value reference {vr} cannot be set"))
    }

    fn get_integer(&mut self, vr: ValueRef) -> Result<i32, String> {
        match vr {
            GRAVITY_DIRECTION => Ok(self.parameters.gravity_direction),
            DRIVE => Ok(self.parameters.drive),
            _ => Err(format!("no integer variable has value reference {vr}")),
        }
    }

    fn set_integer(&mut self, vr: ValueRef, value: i32) -> Result<(), String> {
        match vr {
            GRAVITY_DIRECTION => self.parameters.gravity_direction = value,
            DRIVE => self.parameters.drive = value,
            _ => return Err(format!("integer value reference {vr} cannot be set")),
        }
        Ok(())
    }

    /// Validates every parameter and puts the mechanism at its initial state (top dead
    /// centre, journal centred) at the experiment's start time. A tolerance the master
    /// defined wins over the `tolerance` parameter: the master sets the accuracy of its run.
    fn exit_initialization(&mut self, experiment: &Experiment) -> Result<(), String> {
        self.experiment_tolerance = experiment.tolerance;
        let integrator = self
            .parameters
            .integrator(experiment.start_time_s, experiment.tolerance)?;
        self.integrator = Some(integrator);
        Ok(())
    }

    /// A deserialized mechanism must be the one its parameters give, in a finite state.
    fn validate_state(&self) -> Result<(), String> {
        let Some(integrator) = &self.integrator else {
            return Ok(());
        };
        let fresh = self
            .parameters
            .integrator(integrator.time_s(), self.experiment_tolerance)?;
        if integrator.same_setup(&fresh) {
            Ok(())
        } else {
            Err(
                "the mechanism or its step control differs from the one its parameters \
                 give, or its state is not finite"
                    .into(),
            )
        }
    }

    fn do_step(&mut self, time_s: f64, step_s: f64) -> Result<(), StepError> {
        let longest_s = MAX_INTERNAL_STEPS as f64 * Tolerances::default().h_max_s;
        if step_s > longest_s {
            return Err(StepError::Discard(format!(
                "communication step {step_s} s is longer than this FMU takes in one \
                 fmi2DoStep ({longest_s} s: {MAX_INTERNAL_STEPS} internal steps of at most \
                 {} s); use smaller steps",
                Tolerances::default().h_max_s
            )));
        }
        let mut force = self.force_law().map_err(StepError::Discard)?;
        let integrator = self
            .integrator
            .as_mut()
            .ok_or_else(|| StepError::Error("the mechanism is not initialised".into()))?;
        // On failure the integrator may be part-way; the master restores a saved FMU state.
        integrator
            .advance_to(&mut force, time_s + step_s)
            .map_err(|e| StepError::Discard(format!("step from t = {time_s} s failed: {e}")))?;
        self.crank_torque_n_m = integrator
            .crank_torque_n_m(&mut force)
            .map_err(|e| StepError::Discard(e.to_string()))?;
        Ok(())
    }

    /// A failed advance keeps the internal steps it accepted: the outputs are at that time.
    fn committed_time_s(&self) -> Option<f64> {
        self.integrator.as_ref().map(MechanismIntegrator::time_s)
    }
}
