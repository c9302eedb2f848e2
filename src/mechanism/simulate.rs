//! The monolithic simulation: mechanism and film as one stiff ODE (no co-simulation), the
//! reference that measures what a coupling costs.

use super::error::{SimulationError, StateSnapshot};
use super::integrator::{MechanismIntegrator, Tolerances};
use super::model::{EvalError, QUADRATURES, STATES};
use super::params::Parameters;
use super::rosenbrock::{Flow, Segment};
use crate::physics::FilmModel;
use nalgebra::SVector;
use serde::{Deserialize, Serialize};
use std::f64::consts::TAU;

/// When the run ends.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub enum End {
    /// At this time [s].
    Time { t_end_s: f64 },
    /// When the crank angle reaches 2π·count (needs a crank turning forwards).
    Revolutions { count: f64 },
}

/// Which instants become rows of the [`TimeSeries`] (t = 0 is always included when sampled).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub enum Sampling {
    /// At q = 2πk/N, located inside the steps by the dense output (not by shortening steps).
    CrankAngle { points_per_revolution: usize },
    /// At these times [s] (non-decreasing, ≥ 0).
    Times(Vec<f64>),
    /// At t = 0 and the end of every accepted step.
    EveryStep,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SimulationOptions {
    pub end: End,
    pub sampling: Sampling,
    pub tolerances: Tolerances,
}

impl Default for SimulationOptions {
    /// Four revolutions (the paper plots after four), one sample per degree.
    fn default() -> Self {
        Self {
            end: End::Revolutions { count: 4.0 },
            sampling: Sampling::CrankAngle {
                points_per_revolution: 360,
            },
            tolerances: Tolerances::default(),
        }
    }
}

/// Work done by the integrator over a run.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize, Deserialize)]
pub struct RunStats {
    pub accepted_steps: u64,
    pub rejected_steps: u64,
    /// Force-law evaluations by the integrator (with or without coefficients); the one per
    /// sample for the output columns is not counted.
    pub force_evaluations: u64,
    /// Evaluations with coefficients (one Jacobian each).
    pub jacobian_evaluations: u64,
    pub lu_decompositions: u64,
}

/// One column per quantity, one row per sample (SI units as the names say).
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct TimeSeries {
    pub t_s: Vec<f64>,
    pub q_rad: Vec<f64>,
    pub q_dot_rad_s: Vec<f64>,
    pub rod_angle_rad: Vec<f64>,
    pub rod_angle_dot_rad_s: Vec<f64>,
    pub slider_x_m: Vec<f64>,
    pub slider_x_dot_m_s: Vec<f64>,
    pub e_x_m: Vec<f64>,
    pub e_y_m: Vec<f64>,
    pub v_x_m_s: Vec<f64>,
    pub v_y_m_s: Vec<f64>,
    pub f_x_n: Vec<f64>,
    pub f_y_n: Vec<f64>,
    pub eps: Vec<f64>,
    pub h_min_m: Vec<f64>,
    pub crank_torque_n_m: Vec<f64>,
    /// Kinetic + gravitational potential energy [J].
    pub mechanical_energy_j: Vec<f64>,
    /// ∫F·v dt from t = 0 [J] (the film's work on the mechanism).
    pub film_work_j: Vec<f64>,
    /// ∫τ q̇ dt from t = 0 [J].
    pub drive_work_j: Vec<f64>,
    pub stats: RunStats,
}

impl TimeSeries {
    pub fn len(&self) -> usize {
        self.t_s.len()
    }

    pub fn is_empty(&self) -> bool {
        self.t_s.is_empty()
    }
}

type Sample = (f64, SVector<f64, STATES>, SVector<f64, QUADRATURES>);

fn invalid(name: &'static str, value: f64, reason: &'static str) -> SimulationError {
    SimulationError::InvalidOption {
        name,
        value,
        reason,
    }
}

fn validate(options: &SimulationOptions, params: &Parameters) -> Result<(), SimulationError> {
    options.tolerances.validate()?;
    match options.end {
        End::Time { t_end_s } if !t_end_s.is_finite() || t_end_s <= 0.0 => {
            return Err(invalid("t_end_s", t_end_s, "must be finite and > 0"));
        }
        End::Revolutions { count } if !count.is_finite() || count <= 0.0 => {
            return Err(invalid("revolutions", count, "must be finite and > 0"));
        }
        _ => {}
    }
    let needs_forward = matches!(options.end, End::Revolutions { .. })
        || matches!(options.sampling, Sampling::CrankAngle { .. });
    let speed = params.drive.initial_speed_rad_s();
    if needs_forward && speed <= 0.0 {
        return Err(invalid(
            "crank speed",
            speed,
            "must be > 0 to end by revolutions or sample by crank angle",
        ));
    }
    match &options.sampling {
        Sampling::CrankAngle {
            points_per_revolution: 0,
        } => return Err(invalid("points_per_revolution", 0.0, "must be >= 1")),
        Sampling::Times(times) => {
            let mut previous = 0.0;
            for &t in times {
                if !t.is_finite() || t < previous {
                    return Err(invalid(
                        "sample time",
                        t,
                        "must be finite, >= 0, non-decreasing",
                    ));
                }
                if let End::Time { t_end_s } = options.end {
                    if t > t_end_s {
                        return Err(invalid("sample time", t, "must not exceed the end time"));
                    }
                }
                previous = t;
            }
        }
        _ => {}
    }
    Ok(())
}

/// The time in the step where the crank angle reaches `target` (q0 < target ≤ q1):
/// safeguarded Newton on the cubic Hermite interpolant of q.
fn crossing_time(segment: &Segment<STATES, QUADRATURES>, target: f64) -> f64 {
    let (q0, q1) = (segment.y0[0], segment.y1[0]);
    if target >= q1 {
        return segment.t1;
    }
    let (mut lo, mut hi) = (segment.t0, segment.t1);
    let mut t = lo + (target - q0) / (q1 - q0) * (hi - lo);
    for _ in 0..100 {
        let (q, q_dot) = segment.component_at(0, t);
        let residual = q - target;
        if residual.abs() <= 4.0 * f64::EPSILON * target.abs().max(1.0) {
            break;
        }
        if residual < 0.0 {
            lo = t;
        } else {
            hi = t;
        }
        let newton = t - residual / q_dot;
        t = if newton > lo && newton < hi {
            newton
        } else {
            0.5 * (lo + hi)
        };
        if hi - lo <= 2.0 * f64::EPSILON * hi.abs() {
            break;
        }
    }
    t
}

/// Runs the slider–crank with `film` in the piston-pin joint from docs/theory.md's initial state.
pub fn simulate<M: FilmModel>(
    film: &mut M,
    params: &Parameters,
    options: &SimulationOptions,
) -> Result<TimeSeries, SimulationError> {
    validate(options, params)?;
    let mut integrator = MechanismIntegrator::new(*params, options.tolerances)?;
    let q_stop = match options.end {
        End::Revolutions { count } => Some(TAU * count),
        End::Time { .. } => None,
    };
    let t_end = match options.end {
        End::Time { t_end_s } => t_end_s,
        // Ends by the observer; the step limit bounds the run.
        End::Revolutions { .. } => f64::MAX,
    };
    let needs_forward = q_stop.is_some() || matches!(options.sampling, Sampling::CrankAngle { .. });

    let mut samples: Vec<Sample> = Vec::new();
    let (t0, y0, z0) = (integrator.time_s(), *integrator.state(), SVector::zeros());
    let mut next_angle = 1usize;
    let mut next_time = 0usize;
    match &options.sampling {
        Sampling::Times(times) => {
            while next_time < times.len() && times[next_time] <= t0 {
                samples.push((times[next_time], y0, z0));
                next_time += 1;
            }
        }
        _ => samples.push((t0, y0, z0)),
    }
    let mut stalled: Option<(f64, StateSnapshot)> = None;
    let mut observer = |segment: &Segment<STATES, QUADRATURES>| -> Flow {
        let q_end = segment.y1[0];
        let reached_stop = q_stop.is_some_and(|q| q_end >= q);
        match &options.sampling {
            Sampling::CrankAngle {
                points_per_revolution,
            } => {
                let n = *points_per_revolution as f64;
                loop {
                    let target = TAU * next_angle as f64 / n;
                    if target > q_end || q_stop.is_some_and(|q| target > q * (1.0 + 1e-15)) {
                        break;
                    }
                    let t = crossing_time(segment, target);
                    let (mut y, z) = segment.state_at(t);
                    y[0] = target;
                    samples.push((t, y, z));
                    next_angle += 1;
                }
            }
            Sampling::Times(times) => {
                let limit = q_stop.map(|q| crossing_time(segment, q));
                while next_time < times.len() && times[next_time] <= segment.t1 {
                    let t = times[next_time];
                    if limit.is_some_and(|t_stop| reached_stop && t > t_stop) {
                        break;
                    }
                    let (y, z) = segment.state_at(t);
                    samples.push((t, y, z));
                    next_time += 1;
                }
            }
            Sampling::EveryStep => {
                if reached_stop {
                    let q = q_stop.unwrap_or(q_end);
                    let t = crossing_time(segment, q);
                    let (mut y, z) = segment.state_at(t);
                    y[0] = q;
                    samples.push((t, y, z));
                } else {
                    samples.push((segment.t1, *segment.y1, *segment.z1));
                }
            }
        }
        if reached_stop {
            return Flow::Stop;
        }
        if needs_forward && segment.y1[1] <= 0.0 {
            stalled = Some((segment.t1, StateSnapshot::from(segment.y1)));
            return Flow::Stop;
        }
        Flow::Continue
    };
    integrator.advance_observed(film, t_end, &mut observer)?;
    if let Some((t_s, state)) = stalled {
        return Err(SimulationError::CrankNotAdvancing { t_s, state });
    }
    let stats = integrator.stats();
    let mut series = tabulate(&integrator, film, &samples)?;
    series.stats = RunStats {
        accepted_steps: stats.accepted,
        rejected_steps: stats.rejected,
        force_evaluations: stats.rhs_evaluations + stats.jacobian_evaluations,
        jacobian_evaluations: stats.jacobian_evaluations,
        lu_decompositions: stats.lu_decompositions,
    };
    Ok(series)
}

/// Evaluates the film and the derived quantities at every sampled state.
fn tabulate<M: FilmModel>(
    integrator: &MechanismIntegrator,
    film: &mut M,
    samples: &[Sample],
) -> Result<TimeSeries, SimulationError> {
    let model = integrator.model();
    let mut s = TimeSeries::default();
    for (t, y, z) in samples {
        let at = |source: EvalError| SimulationError::Evaluation {
            t_s: *t,
            state: StateSnapshot::from(y),
            source,
        };
        let motion = model.motion(y).map_err(at)?;
        let kinematics = model.kinematics(y).map_err(at)?;
        let output = film
            .evaluate(&kinematics)
            .map_err(|e| at(EvalError::Film(e)))?;
        let (_, _, torque) = model.derivative(y, &output.force_n).map_err(at)?;
        let energy = model.mechanical_energy_j(y).map_err(at)?;
        s.t_s.push(*t);
        s.q_rad.push(motion.q_rad);
        s.q_dot_rad_s.push(motion.q_dot_rad_s);
        s.rod_angle_rad.push(motion.rod_angle_rad);
        s.rod_angle_dot_rad_s.push(motion.rod_angle_dot_rad_s);
        s.slider_x_m.push(motion.slider_x_m);
        s.slider_x_dot_m_s.push(motion.slider_x_dot_m_s);
        s.e_x_m.push(y[2]);
        s.e_y_m.push(y[3]);
        s.v_x_m_s.push(y[4]);
        s.v_y_m_s.push(y[5]);
        s.f_x_n.push(output.force_n.x);
        s.f_y_n.push(output.force_n.y);
        s.eps.push(output.eps);
        s.h_min_m.push(output.h_min_m);
        s.crank_torque_n_m.push(torque);
        s.mechanical_energy_j.push(energy);
        s.film_work_j.push(z[0]);
        s.drive_work_j.push(z[1]);
    }
    Ok(s)
}
