//! The SliderCrank FMU: a thin [`CoSimModel`] over the mechanism's resumable stiff
//! integrator ([`MechanismIntegrator`]). Over each communication step the joint force is the
//! linearisation the master handed in (or the held force when K = C = 0).

mod access;
pub mod variables;

use std::borrow::Cow;

use nalgebra::{Matrix2, Vector2};
use serde::{Deserialize, Serialize};

use super::ParameterError;
use crate::fmi2::{CoSimModel, ValueRef, VarType};
use crate::mechanism::{
    CrankDrive, GravityDirection, LinearizedForce, MechanismIntegrator, Parameters, Tolerances,
};
use variables::*;

/// Parameter values as set through the FMI (validated at exit of initialization).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
struct RawParameters {
    reals: [f64; REAL_PARAMETERS.len()],
    gravity_direction: i32,
    drive: i32,
}

#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct SliderCrank {
    parameters: RawParameters,
    inputs: [f64; INPUT_COUNT],
    /// Built at exit of initialization; holds the whole mechanical state.
    integrator: Option<MechanismIntegrator>,
    /// fmi2SetupExperiment's tolerance, if defined: it replaces the `tolerance` parameter.
    experiment_tolerance: Option<f64>,
    crank_torque_n_m: f64,
}

/// Real parameter value references in the order of `RawParameters::reals`.
const REAL_PARAMETERS: [ValueRef; 12] = [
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
    CLEARANCE,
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
                reals: [0.0; REAL_PARAMETERS.len()],
                gravity_direction: 0,
                drive: 0,
            },
            inputs: [0.0; INPUT_COUNT],
            integrator: None,
            experiment_tolerance: None,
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
    fn mechanism(&self) -> Result<Parameters, ParameterError> {
        let gravity_direction = match self.gravity_direction {
            GRAVITY_ALONG_X => GravityDirection::AlongX,
            GRAVITY_MINUS_Y => GravityDirection::MinusY,
            GRAVITY_OFF => GravityDirection::Off,
            other => {
                return Err(ParameterError::new(
                    "gravity_direction",
                    other,
                    "must be 1 = along_x, 2 = minus_y or 3 = off",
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
                return Err(ParameterError::new(
                    "drive",
                    other,
                    "must be 1 = free or 2 = constant_speed",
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
            let variable = e.variable_name();
            let reason = format!(
                "{} (symbol {} of the slider-crank equations)",
                e.reason, e.name
            );
            ParameterError::new(variable, e.value, reason)
        })?;
        Ok(parameters)
    }

    /// The mechanism at its initial state (top dead centre, journal centred) at `start_s`,
    /// integrated to `tolerance` (the `tolerance` parameter when None).
    fn integrator(
        &self,
        start_s: f64,
        tolerance: Option<f64>,
    ) -> Result<MechanismIntegrator, String> {
        let text = |e: ParameterError| e.to_string();
        let tolerances = self.tolerances(tolerance).map_err(text)?;
        MechanismIntegrator::starting_at(self.mechanism().map_err(text)?, tolerances, start_s)
            .map_err(|e| e.to_string())
    }

    fn tolerances(&self, tolerance: Option<f64>) -> Result<Tolerances, ParameterError> {
        let rtol = self.real(TOLERANCE);
        if !(rtol.is_finite() && rtol > 0.0 && rtol < 1.0) {
            return Err(ParameterError::new("tolerance", rtol, "must be in (0, 1)"));
        }
        let clearance_m = self.real(CLEARANCE);
        if !(clearance_m.is_finite() && clearance_m > 0.0) {
            return Err(ParameterError::new(
                "clearance",
                clearance_m,
                "must be finite and > 0",
            ));
        }
        // The layer has checked a master's tolerance is in (0, 1).
        let rtol = tolerance.unwrap_or(rtol);
        Ok(Tolerances {
            max_steps: MAX_INTERNAL_STEPS,
            ..Tolerances::for_joint(rtol, clearance_m, self.real(CRANK_SPEED_0))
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
            None => self.parameters.integrator(0.0, None).map(Cow::Owned),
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
