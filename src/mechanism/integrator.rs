//! The slider–crank as a stiff ODE: the adapter to the Rosenbrock-W core and a resumable,
//! serialisable integrator (the back end of the SliderCrank FMU and of [`super::simulate`]).

use super::error::{SimulationError, StateSnapshot};
use super::joint::JointForce;
use super::model::{EvalError, Motion, SliderCrank, State, QUADRATURES, STATES};
use super::params::Parameters;
use super::rosenbrock::{
    Flow, IntegrationError, OdeSystem, Rates, Rosenbrock, Segment, StepControl, StepStats,
};
use crate::physics::Kinematics;
use nalgebra::{SMatrix, Vector6};
use serde::{Deserialize, Serialize};

/// Integration tolerances and limits.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Tolerances {
    /// Relative tolerance on every state.
    pub rtol: f64,
    /// Absolute tolerance on e [m]; the crank angle gets atol_e/r [rad].
    pub atol_e_m: f64,
    /// Absolute tolerance on v [m/s]; the crank speed gets atol_v/r [rad/s].
    pub atol_v_m_s: f64,
    /// Largest step [s].
    pub h_max_s: f64,
    /// Smallest step before giving up [s].
    pub h_min_s: f64,
    /// Most step attempts in one `advance_to` call (or one whole `simulate`).
    pub max_steps: u64,
}

impl Default for Tolerances {
    fn default() -> Self {
        Self {
            rtol: 1e-6,
            atol_e_m: 1e-10,
            atol_v_m_s: 1e-7,
            h_max_s: 1e-3,
            h_min_s: 1e-14,
            max_steps: 10_000_000,
        }
    }
}

impl Tolerances {
    /// Tolerances on the scale of a joint with radial clearance `clearance_m` in a mechanism
    /// turning at about `speed_rad_s`: e to `rtol`·c and v to `rtol`·c·ω (at least 1 rad/s),
    /// the scales on which the film force changes (h_min ≤ c), so the accuracy near contact
    /// follows the clearance instead of a fixed number of metres.
    pub fn for_joint(rtol: f64, clearance_m: f64, speed_rad_s: f64) -> Self {
        Self {
            rtol,
            atol_e_m: rtol * clearance_m,
            atol_v_m_s: rtol * clearance_m * speed_rad_s.abs().max(1.0),
            ..Self::default()
        }
    }

    pub fn validate(&self) -> Result<(), SimulationError> {
        let checks = [
            ("rtol", self.rtol),
            ("atol_e_m", self.atol_e_m),
            ("atol_v_m_s", self.atol_v_m_s),
            ("h_max_s", self.h_max_s),
            ("h_min_s", self.h_min_s),
        ];
        for (name, value) in checks {
            if !value.is_finite() || value <= 0.0 {
                return Err(SimulationError::InvalidOption {
                    name,
                    value,
                    reason: "must be finite and > 0",
                });
            }
        }
        if self.h_min_s > self.h_max_s {
            return Err(SimulationError::InvalidOption {
                name: "h_min_s",
                value: self.h_min_s,
                reason: "must not exceed h_max_s",
            });
        }
        if self.max_steps == 0 {
            return Err(SimulationError::InvalidOption {
                name: "max_steps",
                value: 0.0,
                reason: "must be >= 1",
            });
        }
        Ok(())
    }

    fn step_control(&self, crank_length_m: f64) -> StepControl<STATES> {
        let r = crank_length_m;
        StepControl {
            rtol: self.rtol,
            atol: Vector6::new(
                self.atol_e_m / r,
                self.atol_v_m_s / r,
                self.atol_e_m,
                self.atol_e_m,
                self.atol_v_m_s,
                self.atol_v_m_s,
            ),
            h_min: self.h_min_s,
            h_max: self.h_max_s,
            h_initial: None,
            max_steps: self.max_steps,
        }
    }
}

/// The mechanism with one joint force law, as the integrator's ODE system.
pub(crate) struct MechanismOde<'a, J: JointForce> {
    pub model: &'a SliderCrank,
    pub force: &'a mut J,
}

impl<J: JointForce> OdeSystem<STATES, QUADRATURES> for MechanismOde<'_, J> {
    type Error = EvalError;

    fn rates(&mut self, y: &State) -> Result<Rates<STATES, QUADRATURES>, EvalError> {
        let (c, kinematics) = self.model.prepare(y)?;
        let force = self.force.force(&kinematics)?;
        let (dy, power, _) = self.model.derivative_prepared(y, &c, &force)?;
        Ok(Rates {
            dy,
            dz: power.into(),
        })
    }

    fn rates_and_jacobian(
        &mut self,
        y: &State,
    ) -> Result<(Rates<STATES, QUADRATURES>, SMatrix<f64, STATES, STATES>), EvalError> {
        let (c, kinematics) = self.model.prepare(y)?;
        let (force, k) = self.force.force_and_coefficients(&kinematics)?;
        let (dy, power, _) = self.model.derivative_prepared(y, &c, &force)?;
        let jac = self.model.jacobian_prepared(
            y,
            &c,
            &force,
            &k.stiffness_n_m,
            &k.damping_n_s_m,
            &k.force_per_omega_n_s,
        )?;
        Ok((
            Rates {
                dy,
                dz: power.into(),
            },
            jac,
        ))
    }

    fn accept(&mut self, y0: &State, h: f64) -> Result<bool, EvalError> {
        let (_, kinematics) = self.model.prepare(y0)?;
        self.force
            .advance_state(&kinematics, h)
            .map_err(EvalError::Film)
    }
}

pub(crate) fn map_error(error: IntegrationError<EvalError, STATES>) -> SimulationError {
    match error {
        IntegrationError::System { t, y, source } => SimulationError::Evaluation {
            t_s: t,
            state: StateSnapshot::from(&y),
            source,
        },
        IntegrationError::StepTooSmall { t, h, y, last } => SimulationError::StepTooSmall {
            t_s: t,
            h_s: h,
            state: StateSnapshot::from(&y),
            last,
        },
        IntegrationError::TooManySteps { t, steps, y } => SimulationError::TooManySteps {
            t_s: t,
            steps,
            state: StateSnapshot::from(&y),
        },
        IntegrationError::BadEndTime { t, t_end } => SimulationError::BadEndTime {
            t_s: t,
            t_end_s: t_end,
        },
    }
}

/// A resumable slider–crank integration: parameters, current state, film and drive work
/// so far, the step-size controller's state and the work counters. Clone or serialise it to
/// save the state; continuing from a restored copy reproduces the same results bit for bit
/// (given the same force law in the same state).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct MechanismIntegrator {
    model: SliderCrank,
    solver: Rosenbrock<STATES, QUADRATURES>,
}

impl MechanismIntegrator {
    /// Starts at t = 0 from docs/theory.md's initial state (top dead centre, journal centred).
    pub fn new(params: Parameters, tolerances: Tolerances) -> Result<Self, SimulationError> {
        Self::starting_at(params, tolerances, 0.0)
    }

    /// Like [`Self::new`], with the initial state at `start_s` (the equations are autonomous,
    /// so only the clock differs).
    pub fn starting_at(
        params: Parameters,
        tolerances: Tolerances,
        start_s: f64,
    ) -> Result<Self, SimulationError> {
        tolerances.validate()?;
        if !start_s.is_finite() {
            return Err(SimulationError::InvalidOption {
                name: "start_s",
                value: start_s,
                reason: "must be finite",
            });
        }
        let model = SliderCrank::new(params)?;
        let y0 = model.initial_state();
        let control = tolerances.step_control(params.crank_length_m);
        Ok(Self {
            solver: Rosenbrock::new(start_s, y0, Default::default(), control),
            model,
        })
    }

    pub fn model(&self) -> &SliderCrank {
        &self.model
    }

    /// Whether `self` integrates the mechanism of `other` with its step control, from a finite
    /// state: what an FMU checks a deserialized integrator against (the one its parameters
    /// build), so corrupted bytes cannot bring a bad step bound or a NaN state.
    pub fn same_setup(&self, other: &Self) -> bool {
        let s = &self.solver;
        self.model == other.model
            && s.control == other.solver.control
            && s.t.is_finite()
            && s.y.iter().chain(s.z.iter()).all(|v| v.is_finite())
            && s.h_next.is_none_or(|h| h.is_finite() && h > 0.0)
    }

    /// Current time [s].
    pub fn time_s(&self) -> f64 {
        self.solver.t
    }

    /// Current integration state (q, q̇, e_x, e_y, v_x, v_y).
    pub fn state(&self) -> &State {
        &self.solver.y
    }

    /// Film work ∫F·v dt done on the mechanism so far [J] (≤ 0 for a dissipative film).
    pub fn film_work_j(&self) -> f64 {
        self.solver.z[0]
    }

    /// Crank drive work ∫τ q̇ dt so far [J] (0 for the free crank).
    pub fn drive_work_j(&self) -> f64 {
        self.solver.z[1]
    }

    pub fn stats(&self) -> StepStats {
        self.solver.stats
    }

    /// All body positions and velocities now.
    pub fn motion(&self) -> Result<Motion, SimulationError> {
        self.model.motion(&self.solver.y).map_err(|e| self.here(e))
    }

    /// What the film sees now (e, v, omega = Ȧ).
    pub fn kinematics(&self) -> Result<Kinematics, SimulationError> {
        self.model
            .kinematics(&self.solver.y)
            .map_err(|e| self.here(e))
    }

    /// Kinetic plus gravitational energy now [J].
    pub fn mechanical_energy_j(&self) -> Result<f64, SimulationError> {
        self.model
            .mechanical_energy_j(&self.solver.y)
            .map_err(|e| self.here(e))
    }

    /// Crank torque needed now under `force` [N·m] (0 for the free crank).
    pub fn crank_torque_n_m<J: JointForce>(&self, force: &mut J) -> Result<f64, SimulationError> {
        let y = &self.solver.y;
        let kinematics = self.model.kinematics(y).map_err(|e| self.here(e))?;
        let f = force
            .force(&kinematics)
            .map_err(|e| self.here(EvalError::Film(e)))?;
        let (_, _, torque) = self.model.derivative(y, &f).map_err(|e| self.here(e))?;
        Ok(torque)
    }

    fn here(&self, source: EvalError) -> SimulationError {
        SimulationError::Evaluation {
            t_s: self.solver.t,
            state: StateSnapshot::from(&self.solver.y),
            source,
        }
    }

    /// Integrates to exactly `t_end_s` under `force`.
    pub fn advance_to<J: JointForce>(
        &mut self,
        force: &mut J,
        t_end_s: f64,
    ) -> Result<(), SimulationError> {
        let mut system = MechanismOde {
            model: &self.model,
            force,
        };
        self.solver
            .advance(&mut system, t_end_s, None)
            .map(|_| ())
            .map_err(map_error)
    }

    /// Like [`Self::advance_to`], showing each accepted step to `observer` (which may stop
    /// the run early).
    pub(crate) fn advance_observed<J: JointForce>(
        &mut self,
        force: &mut J,
        t_end_s: f64,
        observer: &mut dyn FnMut(&Segment<STATES, QUADRATURES>) -> Flow,
    ) -> Result<Flow, SimulationError> {
        let mut system = MechanismOde {
            model: &self.model,
            force,
        };
        self.solver
            .advance(&mut system, t_end_s, Some(observer))
            .map_err(map_error)
    }
}
