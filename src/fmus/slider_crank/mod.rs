//! The SliderCrank FMU: a thin [`CoSimModel`] over the mechanism's resumable stiff
//! integrator ([`MechanismIntegrator`]). Over each communication step the joint force is the
//! linearisation the master handed in (or the held force when K = C = 0).

pub mod variables;

use std::borrow::Cow;

use nalgebra::{Matrix2, Vector2};
use serde::{Deserialize, Serialize};

use crate::fmi2::{CoSimModel, ModelInfo, StepError, ValueRef, VarType};
use crate::mechanism::{
    CrankDrive, GravityDirection, LinearizedForce, MechanismIntegrator, Parameters, Tolerances,
};
use variables::*;

/// Parameter values as set through the FMI (validated at exit of initialization).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
struct RawParameters {
    reals: [f64; 11],
    gravity_direction: i32,
    drive: i32,
}

#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct SliderCrank {
    parameters: RawParameters,
    inputs: [f64; INPUT_COUNT],
    /// Built at exit of initialization; holds the whole mechanical state.
    integrator: Option<MechanismIntegrator>,
    crank_torque_n_m: f64,
}

/// Real parameter value references in the order of `RawParameters::reals`.
const REAL_PARAMETERS: [ValueRef; 11] = [
    CRANK_LENGTH,
    ROD_LENGTH,
    ROD_COM,
    CRANK_INERTIA,
    ROD_INERTIA,
    CRANK_MASS,
    ROD_MASS,
    SLIDER_MASS,
    G,
    CRANK_SPEED_0,
    TOLERANCE,
];

/// Most internal steps in one fmi2DoStep. A communication step of the paper's runs needs a few
/// hundred; the limit keeps a huge or runaway step from holding the importer for minutes (at
/// most ~5 s), and with the largest internal step it bounds the communication step.
const MAX_INTERNAL_STEPS: u64 = 100_000;

fn real_slot(vr: ValueRef) -> Option<usize> {
    REAL_PARAMETERS.iter().position(|&p| p == vr)
}

impl Default for SliderCrank {
    /// Every parameter and input at its start value in the variable table.
    fn default() -> Self {
        let mut model = Self {
            parameters: RawParameters {
                reals: [0.0; 11],
                gravity_direction: 0,
                drive: 0,
            },
            inputs: [0.0; INPUT_COUNT],
            integrator: None,
            crank_torque_n_m: 0.0,
        };
        for variable in VARIABLES {
            let written = match variable.ty {
                VarType::Real { start: Some(v), .. } => model.set_real(variable.vr, v),
                VarType::Enumeration { start: Some(v), .. } => model.set_integer(variable.vr, v),
                _ => Ok(()),
            };
            debug_assert!(written.is_ok(), "start value of {}", variable.name);
        }
        model
    }
}

impl RawParameters {
    fn real(&self, vr: ValueRef) -> f64 {
        self.reals[real_slot(vr).expect("real parameter")]
    }

    /// The mechanism these values describe; `Parameters::validate` names any bad value.
    fn mechanism(&self) -> Result<Parameters, String> {
        let gravity_direction = match self.gravity_direction {
            GRAVITY_ALONG_X => GravityDirection::AlongX,
            GRAVITY_MINUS_Y => GravityDirection::MinusY,
            GRAVITY_OFF => GravityDirection::Off,
            other => {
                return Err(format!(
                    "parameter gravity_direction = {other} is invalid: must be 1 = along_x, \
                     2 = minus_y or 3 = off"
                ))
            }
        };
        let speed = self.real(CRANK_SPEED_0);
        let drive = match self.drive {
            DRIVE_FREE => CrankDrive::Free {
                initial_speed_rad_s: speed,
            },
            DRIVE_CONSTANT_SPEED => CrankDrive::ConstantSpeed { speed_rad_s: speed },
            other => {
                return Err(format!(
                    "parameter drive = {other} is invalid: must be 1 = free or 2 = constant_speed"
                ))
            }
        };
        let parameters = Parameters {
            crank_length_m: self.real(CRANK_LENGTH),
            rod_length_m: self.real(ROD_LENGTH),
            rod_com_distance_m: self.real(ROD_COM),
            crank_inertia_kg_m2: self.real(CRANK_INERTIA),
            rod_inertia_kg_m2: self.real(ROD_INERTIA),
            crank_mass_kg: self.real(CRANK_MASS),
            rod_mass_kg: self.real(ROD_MASS),
            slider_mass_kg: self.real(SLIDER_MASS),
            gravity_m_s2: self.real(G),
            gravity_direction,
            drive,
        };
        parameters.validate().map_err(|e| {
            // Name the FMU variable, not the symbol the mechanism's equations use.
            let name = match e.name {
                "r" => "crank_length",
                "l" => "rod_length",
                "a" => "rod_com",
                "J_c" => "crank_inertia",
                "J_r" => "rod_inertia",
                "m_c" => "crank_mass",
                "m_r" => "rod_mass",
                "m_s" => "slider_mass",
                "crank speed" => "crank_speed_0",
                other => other,
            };
            format!(
                "parameter {name} = {} is invalid: {} (symbol {} of the slider-crank equations)",
                e.value, e.reason, e.name
            )
        })?;
        Ok(parameters)
    }

    /// The mechanism at its initial state (top dead centre, journal centred).
    fn integrator(&self) -> Result<MechanismIntegrator, String> {
        MechanismIntegrator::new(self.mechanism()?, self.tolerances()?).map_err(|e| e.to_string())
    }

    fn tolerances(&self) -> Result<Tolerances, String> {
        let rtol = self.real(TOLERANCE);
        if !(rtol.is_finite() && rtol > 0.0 && rtol < 1.0) {
            return Err(format!(
                "parameter tolerance = {rtol} is invalid: must be in (0, 1)"
            ));
        }
        Ok(Tolerances {
            rtol,
            max_steps: MAX_INTERNAL_STEPS,
            ..Tolerances::default()
        })
    }
}

impl SliderCrank {
    fn input(&self, vr: ValueRef) -> f64 {
        self.inputs[(vr - FIRST_INPUT) as usize]
    }

    /// The force law of the coming step, from the inputs.
    fn force_law(&self) -> Result<LinearizedForce, String> {
        for variable in VARIABLES
            .iter()
            .filter(|v| v.vr >= FIRST_INPUT && v.vr < E_X)
        {
            let value = self.input(variable.vr);
            if !value.is_finite() {
                return Err(format!("input {} = {value} is not finite", variable.name));
            }
        }
        let i = |vr| self.input(vr);
        Ok(LinearizedForce {
            f0_n: Vector2::new(i(F_X), i(F_Y)),
            stiffness_n_m: Matrix2::new(i(K_XX), i(K_XY), i(K_YX), i(K_YY)),
            damping_n_s_m: Matrix2::new(i(C_XX), i(C_XY), i(C_YX), i(C_YY)),
            force_per_omega_n_s: Vector2::new(i(DF_X_DOMEGA), i(DF_Y_DOMEGA)),
            e_ref_m: Vector2::new(i(E_X_REF), i(E_Y_REF)),
            v_ref_m_s: Vector2::new(i(V_X_REF), i(V_Y_REF)),
            omega_ref_rad_s: i(OMEGA_REF),
        })
    }

    /// The mechanism now; before exit of initialization, at its initial state for the
    /// parameters as they are (outputs may be read in Initialization Mode).
    fn integrator(&self) -> Result<Cow<'_, MechanismIntegrator>, String> {
        match &self.integrator {
            Some(integrator) => Ok(Cow::Borrowed(integrator)),
            None => self.parameters.integrator().map(Cow::Owned),
        }
    }

    fn state_output(&self, vr: ValueRef) -> Result<f64, String> {
        let integrator = self.integrator()?;
        let motion = integrator.motion().map_err(|e| e.to_string())?;
        Ok(match vr {
            E_X => motion.e_m.x,
            E_Y => motion.e_m.y,
            V_X => motion.v_m_s.x,
            V_Y => motion.v_m_s.y,
            OMEGA | A_DOT => motion.rod_angle_dot_rad_s,
            Q => motion.q_rad,
            Q_DOT => motion.q_dot_rad_s,
            A => motion.rod_angle_rad,
            X => motion.slider_x_m,
            X_DOT => motion.slider_x_dot_m_s,
            CRANK_TORQUE => self.crank_torque_n_m,
            MECHANICAL_ENERGY => integrator
                .mechanical_energy_j()
                .map_err(|e| e.to_string())?,
            FILM_WORK => integrator.film_work_j(),
            _ => return Err(format!("no real variable has value reference {vr}")),
        })
    }
}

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
    /// centre, journal centred).
    fn exit_initialization(&mut self) -> Result<(), String> {
        self.integrator = Some(self.parameters.integrator()?);
        Ok(())
    }

    /// A deserialized mechanism must be the one its parameters give, in a finite state.
    fn validate_state(&self) -> Result<(), String> {
        let Some(integrator) = &self.integrator else {
            return Ok(());
        };
        if integrator.same_setup(&self.parameters.integrator()?) {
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
}
