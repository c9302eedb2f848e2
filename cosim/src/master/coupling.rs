//! The two coupling algorithms between the JournalBearing (algebraic: F from e, v, omega) and
//! the SliderCrank (all the states) slaves (docs/theory.md section 4).

use nalgebra::{Matrix2, Vector2};

use super::engineering::EngineeringWiring;
use super::slave::{Slave, StepOutcome};
use super::{CommunicationPoint, MasterError};

/// How the master exchanges the film force.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Coupling {
    /// Fixed step, Gauss–Seidel, force held constant over the step (what generic masters do).
    /// Explicit in the squeeze-film damping: stable only for `step_s` ≲ 2 m / C_max.
    ZeroOrderHold { step_s: f64 },
    /// The bearing's F, K, C (and dF/domega) at the step's start go to the mechanism, which
    /// integrates the linearised force implicitly; the step adapts so the linear prediction of
    /// F at the step's end matches the bearing's actual force within `rtol`·|F| + `atol_n`.
    Linearized {
        rtol: f64,
        atol_n: f64,
        initial_step_s: f64,
        min_step_s: f64,
        max_step_s: f64,
    },
}

impl Coupling {
    pub fn linearized_default() -> Self {
        Self::linearized_for(false)
    }

    /// The default linearised coupling for a bearing with or without a film state. A film
    /// state (the mass-conserving film) is advanced once per communication step, first order
    /// in the step, so it needs a tighter step. On the study's fed pin over 5 revolutions, with
    /// the content's drift extrapolated over each step (`run_linearized`), the orbit differs
    /// from the monolithic run by 0.029 %, 0.011 % and 0.020 % RMS in e at L/D 0.2 (360 × 20
    /// cells), 0.5 and 1.0 at rtol 1e-4 (without the drift 0.039 %, 0.018 % and 0.053 %). At
    /// 3e-4 L/D 0.5 and 1.0 stay within 0.03 % in 1.6 times fewer steps, but the thinner L/D 0.2
    /// film is 0.099 % off, its minimum 4 % too thin.
    pub fn linearized_for(film_state: bool) -> Self {
        Coupling::Linearized {
            rtol: if film_state { 1e-4 } else { 1e-3 },
            atol_n: 1e-3,
            initial_step_s: 1e-6,
            min_step_s: 1e-12,
            max_step_s: 1e-3,
        }
    }
}

/// Names of the exchanged variables (the contract of docs/fmus.md).
const KINEMATICS: [&str; 5] = ["e_x", "e_y", "v_x", "v_y", "omega"];
const CRANK_EXTRA: [&str; 2] = ["q", "q_dot"];
const FORCE: [&str; 2] = ["F_x", "F_y"];
const COEFFICIENTS: [&str; 8] = [
    "K_xx", "K_xy", "K_yx", "K_yy", "C_xx", "C_xy", "C_yx", "C_yy",
];
const BEARING_EXTRA: [&str; 2] = ["eps", "h_min"];
const REFERENCES: [&str; 4] = ["e_x_ref", "e_y_ref", "v_x_ref", "v_y_ref"];
const OMEGA_TERMS: [&str; 3] = ["dF_x_domega", "dF_y_domega", "omega_ref"];

const ZOH_ADVICE: &str = "a held force is explicit in the squeeze-film damping: use a smaller \
     step or the linearized coupling";
// A film on cells fixed in the bearing can also give way where its cells are too wide for the
// pressure peak (≈ √(2 h_min/c) rad wide); on the study's fed pin at L/D 0.2 an earlier
// coupling let the journal reach the clearance on 90 cells around.
const LINEARIZED_ADVICE: &str = "it did so even with the smallest communication step \
     (the film cannot carry this load, or its mesh is too coarse for a film this thin: check \
     the bearing parameters, and with a mesh fixed in the bearing try more cells around)";

/// Whether the crank angle `q_rad` has reached `end_q_rad` (signed: a reversed crank's angle
/// decreases toward a negative end).
fn reached(q_rad: f64, end_q_rad: f64) -> bool {
    if end_q_rad.is_sign_negative() {
        q_rad <= end_q_rad
    } else {
        q_rad >= end_q_rad
    }
}

/// Value references resolved once, so the step loop works with numbers only.
struct Wiring {
    crank_out: Vec<u32>,
    bearing_in: Vec<u32>,
    bearing_force: Vec<u32>,
    /// F, eps and h_min: what every coupling reads.
    bearing_out: Vec<u32>,
    /// F, eps, h_min, K and C, read in one fmi2GetReal: the FMU serves a request that
    /// includes K or C by one linearised evaluation, where F read first and K, C after would
    /// cost a plain evaluation and then the linearised one. What the linearised coupling
    /// reads, and the zero-order hold only to record.
    bearing_linearized: Vec<u32>,
    bearing_omega: u32,
    crank_force: Vec<u32>,
    crank_linear: Option<Vec<u32>>,
    crank_omega_terms: Option<Vec<u32>>,
    engineering: EngineeringWiring,
}

impl Wiring {
    fn new(bearing: &Slave, crank: &Slave, linearized: bool) -> Result<Self, MasterError> {
        let crank_out: Vec<&str> = KINEMATICS.iter().chain(&CRANK_EXTRA).copied().collect();
        let bearing_out: Vec<&str> = FORCE.iter().chain(&BEARING_EXTRA).copied().collect();
        let bearing_linearized: Vec<&str> =
            bearing_out.iter().chain(&COEFFICIENTS).copied().collect();
        let crank_linear = if linearized {
            let names: Vec<&str> = COEFFICIENTS.iter().chain(&REFERENCES).copied().collect();
            Some(crank.real_refs(&names)?)
        } else {
            None
        };
        // The omega terms are an optional refinement: use them when both sides offer them.
        let crank_omega_terms = if linearized && OMEGA_TERMS.iter().all(|n| crank.has_real(n)) {
            Some(crank.real_refs(&OMEGA_TERMS)?)
        } else {
            None
        };
        Ok(Self {
            crank_out: crank.real_refs(&crank_out)?,
            bearing_in: bearing.real_refs(&KINEMATICS)?,
            bearing_force: bearing.real_refs(&FORCE)?,
            bearing_out: bearing.real_refs(&bearing_out)?,
            bearing_linearized: bearing.real_refs(&bearing_linearized)?,
            bearing_omega: bearing.real_refs(&["omega"])?[0],
            crank_force: crank.real_refs(&FORCE)?,
            crank_linear,
            crank_omega_terms,
            engineering: EngineeringWiring::new(bearing)?,
        })
    }
}

/// The mechanism's outputs at a communication point.
#[derive(Debug, Clone, Copy)]
struct CrankOutputs {
    e: Vector2<f64>,
    v: Vector2<f64>,
    omega: f64,
    q: f64,
    q_dot: f64,
}

/// The bearing's outputs for given inputs (K and C zero when not read).
#[derive(Debug, Clone, Copy)]
struct BearingOutputs {
    force: Vector2<f64>,
    stiffness: Matrix2<f64>,
    damping: Matrix2<f64>,
    eps: f64,
    h_min: f64,
}

/// Statistics of a coupled run.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct CouplingStats {
    pub accepted_steps: usize,
    pub rejected_steps: usize,
    /// Bearing evaluations (fmi2GetReal of the force after new inputs).
    pub force_evaluations: usize,
    pub smallest_step_s: f64,
    pub largest_step_s: f64,
    /// Communication steps whose force increment reverses the previous one
    /// (ΔF_n · ΔF_{n−1} < 0): a smooth solution reverses only at the extrema of F, a coupling
    /// beyond its stability limit at nearly every step while the film is thin.
    pub force_reversals: usize,
    /// Trial steps (linearized) that ended with the journal past the clearance and were redone
    /// smaller.
    pub collapsed_trials: usize,
    /// Trial steps (linearized) at whose end the bearing's outputs failed (a solve that did not
    /// converge, |e|/c rounding to 1, fmi2Discard or fmi2Error from its fmi2GetReal); both FMU
    /// states were restored and the step redone smaller.
    pub failed_trials: usize,
    /// Steps accepted at `min_step_s` although their force prediction failed the error test
    /// (each is also logged as a warning): the coupling error there is not controlled.
    pub forced_steps: usize,
}

/// How a trial step of the linearised coupling ended.
enum Trial {
    /// The step's end: kinematics, the bearing's outputs, and the prediction error the step
    /// control judges (`Prediction::error`, of the force at the start's film content when the
    /// bearing has a film state).
    Completed {
        end: CrankOutputs,
        film: BearingOutputs,
        error: f64,
        /// With a film state, the force at the end's inputs and the start's film content.
        start_content_force: Option<Vector2<f64>>,
    },
    /// With a film state: the force at the step's end with the film content of its start
    /// missed the prediction by this error (> 1), so the bearing was not stepped at all.
    Rejected(f64),
    /// The mechanism discarded the step or moved the journal past the clearance.
    Collapsed,
    /// The bearing could not give its outputs at the step's end.
    Failed(MasterError),
}

/// The step's change of length for a prediction error (in units of the tolerance): the
/// prediction error of a linearisation is second order in the step.
fn step_factor(error: f64) -> f64 {
    (0.9 / error.max(1e-12).sqrt()).clamp(0.2, 2.0)
}

/// What the step control compares: the bearing's force at the step's start, its
/// linearisation, and the tolerance.
struct Prediction {
    start: CrankOutputs,
    film: BearingOutputs,
    d_force_d_omega: Vector2<f64>,
    rtol: f64,
    atol_n: f64,
}

impl Prediction {
    /// The error of the linear prediction of `force` at `end`, in units of the tolerance.
    fn error(&self, end: &CrankOutputs, force: Vector2<f64>) -> f64 {
        let (start, film) = (&self.start, &self.film);
        let predicted =
            film.force - film.stiffness * (end.e - start.e) - film.damping * (end.v - start.v)
                + self.d_force_d_omega * (end.omega - start.omega);
        let scale = self.atol_n + self.rtol * force.norm().max(film.force.norm());
        (force - predicted).norm() / scale
    }
}

pub(super) struct Coupler<'a> {
    bearing: &'a mut Slave,
    crank: &'a mut Slave,
    wiring: Wiring,
    /// The bearing's radial clearance, read from the FMU, to tell a collapse from other
    /// failures of the bearing.
    clearance_m: f64,
    last_force_increment: Vector2<f64>,
    /// Whether the zero-order hold reads K and C for the recorded points (the FMU evaluates
    /// them on demand, at a cost the held force does not need).
    pub record_coefficients: bool,
    pub stats: CouplingStats,
    /// Fault injection for the tests: given (t, h) of a trial step, whether the bearing's
    /// outputs at its end fail.
    #[cfg(test)]
    fault: Option<Box<dyn FnMut(f64, f64) -> bool>>,
    /// The bearing carries a film state (see `trial`).
    film_state: bool,
    /// For the tests: the inputs last handed to the bearing, and (t, inputs held) at each of
    /// its fmi2DoStep calls in the linearised coupling.
    #[cfg(test)]
    bearing_inputs: [f64; 5],
    #[cfg(test)]
    bearing_steps: Vec<(f64, [f64; 5])>,
}

impl<'a> Coupler<'a> {
    pub fn new(
        bearing: &'a mut Slave,
        crank: &'a mut Slave,
        coupling: &Coupling,
    ) -> Result<Self, MasterError> {
        let linearized = matches!(coupling, Coupling::Linearized { .. });
        let wiring = Wiring::new(bearing, crank, linearized)?;
        let mut clearance_m = [0.0];
        let c_ref = bearing.real_refs(&["c"])?;
        bearing.get_reals(&c_ref, &mut clearance_m)?;
        Ok(Self {
            bearing,
            crank,
            wiring,
            clearance_m: clearance_m[0],
            last_force_increment: Vector2::zeros(),
            film_state: false,
            record_coefficients: true,
            stats: CouplingStats {
                smallest_step_s: f64::INFINITY,
                ..Default::default()
            },
            #[cfg(test)]
            fault: None,
            #[cfg(test)]
            bearing_inputs: [f64::NAN; 5],
            #[cfg(test)]
            bearing_steps: Vec::new(),
        })
    }

    /// Tells the coupler that the bearing's outputs depend on a film state its steps advance.
    pub fn set_film_state(&mut self, film_state: bool) {
        self.film_state = film_state;
    }

    fn crank_outputs(&mut self) -> Result<CrankOutputs, MasterError> {
        let mut y = [0.0; 7];
        self.crank.get_reals(&self.wiring.crank_out, &mut y)?;
        Ok(CrankOutputs {
            e: Vector2::new(y[0], y[1]),
            v: Vector2::new(y[2], y[3]),
            omega: y[4],
            q: y[5],
            q_dot: y[6],
        })
    }

    /// Hands the kinematics to the bearing and reads its outputs (direct feed-through); K and
    /// C only `with_coefficients`.
    fn bearing_outputs(
        &mut self,
        kin: &CrankOutputs,
        with_coefficients: bool,
    ) -> Result<BearingOutputs, MasterError> {
        let inputs = [kin.e.x, kin.e.y, kin.v.x, kin.v.y, kin.omega];
        self.bearing.set_reals(&self.wiring.bearing_in, &inputs)?;
        #[cfg(test)]
        {
            self.bearing_inputs = inputs;
        }
        // F_x, F_y, eps, h_min, then K and C (left 0 when not read).
        let mut y = [0.0; 12];
        if with_coefficients {
            self.bearing
                .get_reals(&self.wiring.bearing_linearized, &mut y)?;
        } else {
            self.bearing
                .get_reals(&self.wiring.bearing_out, &mut y[..4])?;
        }
        let (y, k_c) = y.split_at(4);
        self.stats.force_evaluations += 1;
        if y.iter().chain(k_c).any(|v| !v.is_finite()) {
            return Err(MasterError::Protocol(format!(
                "{} returned a non-finite output (F, eps, h_min {y:?}, K, C {k_c:?})",
                self.bearing.path().display()
            )));
        }
        Ok(BearingOutputs {
            force: Vector2::new(y[0], y[1]),
            stiffness: Matrix2::new(k_c[0], k_c[1], k_c[2], k_c[3]),
            damping: Matrix2::new(k_c[4], k_c[5], k_c[6], k_c[7]),
            eps: y[2],
            h_min: y[3],
        })
    }

    /// Hands the kinematics to the bearing.
    fn hand_inputs(&mut self, kin: &CrankOutputs) -> Result<(), MasterError> {
        let inputs = [kin.e.x, kin.e.y, kin.v.x, kin.v.y, kin.omega];
        #[cfg(test)]
        {
            self.bearing_inputs = inputs;
        }
        self.bearing.set_reals(&self.wiring.bearing_in, &inputs)
    }

    /// Hands the kinematics to the bearing and reads its force only.
    fn bearing_force_at(&mut self, kin: &CrankOutputs) -> Result<Vector2<f64>, MasterError> {
        self.hand_inputs(kin)?;
        let mut f = [0.0; 2];
        self.bearing.get_reals(&self.wiring.bearing_force, &mut f)?;
        self.stats.force_evaluations += 1;
        if f.iter().any(|v| !v.is_finite()) {
            return Err(MasterError::Protocol(format!(
                "{} returned a non-finite force {f:?}",
                self.bearing.path().display()
            )));
        }
        Ok(Vector2::new(f[0], f[1]))
    }

    /// The point to record; the bearing holds the inputs `kin`.
    fn point(
        &mut self,
        t_s: f64,
        kin: &CrankOutputs,
        film: &BearingOutputs,
    ) -> Result<CommunicationPoint, MasterError> {
        Ok(CommunicationPoint {
            t_s,
            q_rad: kin.q,
            q_dot_rad_s: kin.q_dot,
            e_m: kin.e,
            v_m_s: kin.v,
            omega_rad_s: kin.omega,
            force_n: film.force,
            eps: film.eps,
            h_min_m: film.h_min,
            film: self
                .wiring
                .engineering
                .read(self.bearing, film.stiffness, film.damping)?,
        })
    }

    fn collapse(&self, t_s: f64, kin: &CrankOutputs, advice: &'static str) -> MasterError {
        MasterError::FilmCollapse {
            t_s,
            e_m: [kin.e.x, kin.e.y],
            v_m_s: [kin.v.x, kin.v.y],
            advice,
        }
    }

    /// Fixed-step Gauss–Seidel with the force held over the step.
    pub fn run_zero_order_hold(
        &mut self,
        end_s: f64,
        end_q_rad: f64,
        step_s: f64,
        record: &mut dyn FnMut(CommunicationPoint),
    ) -> Result<(), MasterError> {
        let mut t = 0.0;
        let with_coefficients = self.record_coefficients;
        let mut kin = self.crank_outputs()?;
        let mut film = self.bearing_outputs(&kin, with_coefficients)?;
        record(self.point(t, &kin, &film)?);
        let steps = (end_s / step_s).ceil() as usize;
        for n in 0..steps {
            if reached(kin.q, end_q_rad) {
                break;
            }
            let h = (end_s - t).min(step_s);
            let force = [film.force.x, film.force.y];
            self.crank.set_reals(&self.wiring.crank_force, &force)?;
            if self.crank.do_step(t, h)? == StepOutcome::Discarded {
                return Err(self.collapse(t, &kin, ZOH_ADVICE));
            }
            if self.bearing.do_step(t, h)? == StepOutcome::Discarded {
                return Err(self.collapse(t, &kin, ZOH_ADVICE));
            }
            t = if n + 1 == steps { end_s } else { t + h };
            kin = self.crank_outputs()?;
            // No film past the clearance: say so here rather than have the bearing log an error.
            if kin.e.norm() >= self.clearance_m {
                return Err(self.collapse(t, &kin, ZOH_ADVICE));
            }
            let next_film = self.bearing_outputs(&kin, with_coefficients)?;
            self.note_step(h, &film, &next_film);
            film = next_film;
            record(self.point(t, &kin, &film)?);
        }
        Ok(())
    }

    fn note_step(&mut self, h: f64, previous: &BearingOutputs, next: &BearingOutputs) {
        let increment = next.force - previous.force;
        if increment.dot(&self.last_force_increment) < 0.0 {
            self.stats.force_reversals += 1;
        }
        self.last_force_increment = increment;
        self.stats.accepted_steps += 1;
        self.stats.smallest_step_s = self.stats.smallest_step_s.min(h);
        self.stats.largest_step_s = self.stats.largest_step_s.max(h);
    }

    /// Adaptive linearised coupling with step rejection through FMU state save/restore.
    #[allow(clippy::too_many_arguments)]
    pub fn run_linearized(
        &mut self,
        end_s: f64,
        end_q_rad: f64,
        rtol: f64,
        atol_n: f64,
        initial_step_s: f64,
        min_step_s: f64,
        max_step_s: f64,
        record: &mut dyn FnMut(CommunicationPoint),
    ) -> Result<(), MasterError> {
        let linear_refs = self.wiring.crank_linear.clone().expect("linearized wiring");
        let omega_refs = self.wiring.crank_omega_terms.clone();
        let mut t = 0.0;
        let mut h = initial_step_s.min(max_step_s);
        let mut kin = self.crank_outputs()?;
        let mut film = self.bearing_outputs(&kin, true)?;
        record(self.point(t, &kin, &film)?);
        // With a film state: how fast the force changed at fixed inputs over the last accepted
        // step, from its content's change [N/s] (see below).
        let mut content_drift = Vector2::zeros();
        while t < end_s && !reached(kin.q, end_q_rad) {
            h = h.min(end_s - t);
            let d_force_d_omega = self.force_per_omega(&omega_refs)?;
            self.crank.save_state()?;
            self.bearing.save_state()?;
            let mut linear = [0.0; 12];
            linear[..4].copy_from_slice(film.stiffness.transpose().as_slice());
            linear[4..8].copy_from_slice(film.damping.transpose().as_slice());
            linear[8..].copy_from_slice(&[kin.e.x, kin.e.y, kin.v.x, kin.v.y]);
            // The mechanism holds the force of the start's content over the step, while the
            // content (and so the force) moves on: a lag of half the content's change per step,
            // first order in the step. The last step's rate of that change, extrapolated over
            // this one at its mean, takes most of it out.
            let held = film.force + content_drift * (0.5 * h);
            self.crank
                .set_reals(&self.wiring.crank_force, &[held.x, held.y])?;
            self.crank.set_reals(&linear_refs, &linear)?;
            if let (Some(refs), Some(d)) = (&omega_refs, d_force_d_omega) {
                self.crank.set_reals(refs, &[d.x, d.y, kin.omega])?;
            }
            let prediction = Prediction {
                start: kin,
                film,
                d_force_d_omega: d_force_d_omega.unwrap_or_default(),
                rtol,
                atol_n,
            };
            let (next_kin, next_film, error, start_content_force) =
                match self.trial(&prediction, t, h, h > min_step_s)? {
                    Trial::Completed {
                        end,
                        film,
                        error,
                        start_content_force,
                    } => (end, film, error, start_content_force),
                    Trial::Rejected(error) => {
                        self.reject(&kin)?;
                        h = (h * step_factor(error)).max(min_step_s);
                        continue;
                    }
                    Trial::Collapsed => {
                        h = self.retry_smaller(&kin, t, h, min_step_s, None)?;
                        continue;
                    }
                    Trial::Failed(failure) => {
                        self.stats.failed_trials += 1;
                        log::warn!(
                        "t = {t:e} s: the bearing's outputs failed at the end of a trial step of \
                         {h:e} s ({failure}); redoing it with a smaller step"
                    );
                        h = self.retry_smaller(&kin, t, h, min_step_s, Some(failure))?;
                        continue;
                    }
                };
            let factor = step_factor(error);
            if error > 1.0 {
                if h > min_step_s {
                    self.reject(&kin)?;
                    h = (h * factor).max(min_step_s);
                    continue;
                }
                self.stats.forced_steps += 1;
                log::warn!(
                    "t = {t:e} s: accepted a step of {h:e} s (the smallest allowed) whose force \
                     prediction misses the tolerance {error:.3e} times"
                );
            }
            self.note_step(h, &film, &next_film);
            if let Some(start_content_force) = start_content_force {
                content_drift = (next_film.force - start_content_force) / h;
            }
            t = if end_s - (t + h) < 1e-12 * end_s {
                end_s
            } else {
                t + h
            };
            kin = next_kin;
            film = next_film;
            record(self.point(t, &kin, &film)?);
            // Never below min_step_s: a forced step's large error would otherwise shrink the
            // next ones without bound (tests: 12 million steps down to 5e-11 s).
            h = (h * factor).clamp(min_step_s, max_step_s);
        }
        Ok(())
    }

    /// dF/domega from the bearing's directional derivative, when the crank can use it.
    fn force_per_omega(
        &mut self,
        omega_refs: &Option<Vec<u32>>,
    ) -> Result<Option<Vector2<f64>>, MasterError> {
        if omega_refs.is_none() {
            return Ok(None);
        }
        let mut d = [0.0; 2];
        let (force, omega) = (self.wiring.bearing_force.clone(), self.wiring.bearing_omega);
        self.bearing.directional_derivative(&force, omega, &mut d)?;
        Ok(Some(Vector2::new(d[0], d[1])))
    }

    /// The trial step from `t_s` by `h_s`: the mechanism under the linearised force already
    /// handed to it, then the bearing, and the bearing's outputs at the step's end.
    ///
    /// The bearing steps while it still holds the inputs of `t_s`, and gets the inputs of the
    /// step's end only after its fmi2DoStep: a bearing with a state (the mass-conserving film)
    /// advances that state over [t, t + h] from the inputs at t, so handing it the end's inputs
    /// first would advance it from the wrong point. For an algebraic bearing the order makes no
    /// difference. A rejected trial restores both FMUs (`reject`).
    ///
    /// With a film state the step is controlled on what the linearisation predicts, the force
    /// at the start's film content: the content's own change over the step comes in cell by
    /// cell (a cell that fills or ruptures is a jump no step makes small), and is taken after
    /// the step as the monolithic reference takes it after each of its integrator steps. That
    /// force is known before the bearing steps, so a step it rejects (`may_reject`) costs the
    /// bearing one evaluation, not its step and a linearised evaluation besides.
    fn trial(
        &mut self,
        prediction: &Prediction,
        t_s: f64,
        h_s: f64,
        may_reject: bool,
    ) -> Result<Trial, MasterError> {
        if self.crank.do_step(t_s, h_s)? == StepOutcome::Discarded {
            return Ok(Trial::Collapsed);
        }
        let next_kin = self.crank_outputs()?;
        // The trial step ran the journal into the wall (no film to ask the bearing about): a
        // smaller step may not.
        if next_kin.e.norm() >= self.clearance_m {
            self.stats.collapsed_trials += 1;
            return Ok(Trial::Collapsed);
        }
        let start_content = if self.film_state {
            // The FMU's outputs follow the inputs set, at its current content; then the
            // start's inputs go back for the step.
            let force = match self.bearing_force_at(&next_kin) {
                Ok(force) => force,
                Err(failure) => return Ok(Trial::Failed(failure)),
            };
            let error = prediction.error(&next_kin, force);
            if error > 1.0 && may_reject {
                return Ok(Trial::Rejected(error));
            }
            self.hand_inputs(&prediction.start)?;
            Some((force, error))
        } else {
            None
        };
        #[cfg(test)]
        self.bearing_steps.push((t_s, self.bearing_inputs));
        if self.bearing.do_step(t_s, h_s)? == StepOutcome::Discarded {
            // fmi2Discard is the standard's request to redo the step smaller.
            return Ok(Trial::Collapsed);
        }
        #[cfg(test)]
        let next_kin_for_bearing = self.injected(t_s, h_s, next_kin);
        #[cfg(not(test))]
        let next_kin_for_bearing = next_kin;
        // Whatever the bearing answers here concerns a trial that can be undone.
        Ok(match self.bearing_outputs(&next_kin_for_bearing, true) {
            Ok(film) => {
                let error = start_content.map_or_else(
                    || prediction.error(&next_kin, film.force),
                    |(_, error)| error,
                );
                Trial::Completed {
                    end: next_kin,
                    film,
                    error,
                    start_content_force: start_content.map(|(force, _)| force),
                }
            }
            Err(failure) => Trial::Failed(failure),
        })
    }

    /// Fault injection: the journal handed to the bearing sits at the clearance (1e-12 beyond
    /// it, so that |e|/c >= 1 whatever the rounding), and the real bearing FMU refuses its
    /// outputs as when |e|/c rounds to 1.
    #[cfg(test)]
    fn injected(&mut self, t_s: f64, h_s: f64, kin: CrankOutputs) -> CrankOutputs {
        let Some(fault) = self.fault.as_mut() else {
            return kin;
        };
        if !fault(t_s, h_s) {
            return kin;
        }
        let direction = kin.e.try_normalize(0.0).unwrap_or(Vector2::x());
        CrankOutputs {
            e: direction * self.clearance_m * (1.0 + 1e-12),
            ..kin
        }
    }

    /// Undoes a failed trial step; the step to try next (4× shorter, at least `min_step_s`),
    /// or, when the failed step was already `min_step_s`, the reason to give up: the bearing's
    /// last `failure`, or a film collapse.
    fn retry_smaller(
        &mut self,
        kin: &CrankOutputs,
        t_s: f64,
        h_s: f64,
        min_step_s: f64,
        failure: Option<MasterError>,
    ) -> Result<f64, MasterError> {
        self.reject(kin)?;
        if h_s <= min_step_s {
            return Err(match failure {
                Some(failure) => MasterError::TrialFailed {
                    t_s,
                    min_step_s,
                    reason: failure.to_string(),
                },
                None => self.collapse(t_s, kin, LINEARIZED_ADVICE),
            });
        }
        Ok((0.25 * h_s).max(min_step_s))
    }

    /// Restores both FMUs to the step's start (also out of fmi2Error: FMI 2.0 allows
    /// fmi2SetFMUstate there) and gives the bearing the start's inputs again.
    fn reject(&mut self, kin: &CrankOutputs) -> Result<(), MasterError> {
        self.stats.rejected_steps += 1;
        self.crank.restore_state()?;
        self.bearing.restore_state()?;
        // The bearing's inputs were moved to the trial point; put them back.
        let inputs = [kin.e.x, kin.e.y, kin.v.x, kin.v.y, kin.omega];
        #[cfg(test)]
        {
            self.bearing_inputs = inputs;
        }
        self.bearing.set_reals(&self.wiring.bearing_in, &inputs)
    }
}

#[cfg(test)]
#[path = "coupling_tests.rs"]
mod tests;
