//! Simulation failures, each with the time and the state where it happened.

use super::model::{EvalError, State};
use super::params::InvalidParameter;
use serde::{Deserialize, Serialize};
use std::fmt;

/// The integration state at a failure: (q [rad], q̇ [rad/s], e [m], v [m/s]).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct StateSnapshot {
    pub q_rad: f64,
    pub q_dot_rad_s: f64,
    pub e_m: [f64; 2],
    pub v_m_s: [f64; 2],
}

impl From<&State> for StateSnapshot {
    fn from(y: &State) -> Self {
        Self {
            q_rad: y[0],
            q_dot_rad_s: y[1],
            e_m: [y[2], y[3]],
            v_m_s: [y[4], y[5]],
        }
    }
}

impl fmt::Display for StateSnapshot {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "q = {} rad, q_dot = {} rad/s, e = ({:e}, {:e}) m, v = ({:e}, {:e}) m/s",
            self.q_rad, self.q_dot_rad_s, self.e_m[0], self.e_m[1], self.v_m_s[0], self.v_m_s[1]
        )
    }
}

/// Why a simulation or an `advance_to` failed.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum SimulationError {
    #[error(transparent)]
    InvalidParameter(#[from] InvalidParameter),
    #[error("simulation option {name} = {value} is invalid: {reason}")]
    InvalidOption {
        name: &'static str,
        value: f64,
        reason: &'static str,
    },
    #[error("at t = {t_s} s ({state}): {source}")]
    Evaluation {
        t_s: f64,
        state: StateSnapshot,
        source: EvalError,
    },
    #[error("step size {h_s:e} s fell below the minimum at t = {t_s} s ({state}); last stage failure: {}", last.as_ref().map_or("none".to_string(), |e| e.to_string()))]
    StepTooSmall {
        t_s: f64,
        h_s: f64,
        state: StateSnapshot,
        last: Option<EvalError>,
    },
    #[error("{steps} step attempts without reaching the end, at t = {t_s} s ({state})")]
    TooManySteps {
        t_s: f64,
        steps: u64,
        state: StateSnapshot,
    },
    #[error("end time {t_end_s} s is not finite or lies before the current time {t_s} s")]
    BadEndTime { t_s: f64, t_end_s: f64 },
    #[error("crank angle sampling needs q to increase, but q_dot <= 0 at t = {t_s} s ({state})")]
    CrankNotAdvancing { t_s: f64, state: StateSnapshot },
}
