//! ROS34PW2: a 4-stage, order-3 Rosenbrock-W method with an embedded order-2 estimate,
//! stiffly accurate and L-stable (J. Rang, L. Angermann, "New Rosenbrock W-methods of order 3
//! for partial differential algebraic equations of index 1", BIT 45 (2005) 761–787, Table 4.2).
//!
//! Why a W-method: its order holds for any matrix in place of the Jacobian, so the mechanism
//! can assemble J from the film's analytic K, C and a cheap finite-difference mechanical part
//! without losing accuracy; only stability depends on J capturing the stiff film terms.
//!
//! The system is split into stiff states y (with J) and quadratures z' = g(y) (no feedback;
//! J's z-rows are zero so their stages are explicit). Everything is fixed-size (no
//! allocation in a step) and the state is plain data, so a clone or a serde round trip
//! continues bit for bit.

use nalgebra::{Const, DimMin, SMatrix, SVector};
use serde::{Deserialize, Serialize};

pub use super::dense::Segment;

const GAMMA: f64 = 4.358_665_215_084_59e-1;
/// α_ij (stage abscissae couplings), strictly lower triangular.
const ALPHA: [[f64; 3]; 4] = [
    [0.0, 0.0, 0.0],
    [8.717_330_430_169_18e-1, 0.0, 0.0],
    [8.445_706_001_536_942e-1, -1.129_906_423_648_418_5e-1, 0.0],
    [0.0, 0.0, 1.0],
];
/// γ_ij off the diagonal (the diagonal is GAMMA).
const GAMMA_OFF: [[f64; 3]; 4] = [
    [0.0, 0.0, 0.0],
    [-8.717_330_430_169_18e-1, 0.0, 0.0],
    [-9.033_805_701_304_408e-1, 5.418_067_238_809_533e-2, 0.0],
    [
        2.421_238_070_609_535e-1,
        -1.223_250_583_904_514_7,
        5.452_602_553_351_021e-1,
    ],
];
const B: [f64; 4] = [
    2.421_238_070_609_535e-1,
    -1.223_250_583_904_514_7,
    1.545_260_255_335_102,
    4.358_665_215_084_59e-1,
];
const B_HAT: [f64; 4] = [
    3.781_090_314_581_937e-1,
    -9.604_229_221_242_318e-2,
    5.0e-1,
    2.179_332_607_542_295e-1,
];
/// Order of the embedded solution + 1: the error scales like h^3.
const ERROR_EXPONENT: f64 = 1.0 / 3.0;

/// Right-hand side of y' = f(y) together with the quadrature rates z' = g(y).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Rates<const N: usize, const M: usize> {
    pub dy: SVector<f64, N>,
    pub dz: SVector<f64, M>,
}

/// An autonomous ODE with quadratures, as the integrator sees it.
pub trait OdeSystem<const N: usize, const M: usize> {
    type Error: Clone;
    /// f(y) and g(y).
    fn rates(&mut self, y: &SVector<f64, N>) -> Result<Rates<N, M>, Self::Error>;
    /// f(y), g(y) and an approximation of ∂f/∂y.
    fn rates_and_jacobian(
        &mut self,
        y: &SVector<f64, N>,
    ) -> Result<(Rates<N, M>, SMatrix<f64, N, N>), Self::Error>;

    /// Called once per accepted step, from `y0` over `h`, after its end point was evaluated:
    /// a system with a state of its own outside y (the mass-conserving film, which the rates
    /// hold fixed within a step) advances it here. Returns whether the rates changed, so that
    /// the integrator evaluates the end point again.
    fn accept(&mut self, _y0: &SVector<f64, N>, _h: f64) -> Result<bool, Self::Error> {
        Ok(false)
    }
}

/// Error-control and step-size settings.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct StepControl<const N: usize> {
    /// Relative tolerance on every y component.
    pub rtol: f64,
    /// Absolute tolerance per y component (same units as y).
    pub atol: SVector<f64, N>,
    /// Smallest step accepted before giving up [s] (also bounded by rounding of t).
    pub h_min: f64,
    /// Largest step [s].
    pub h_max: f64,
    /// First step [s]; `None` guesses it from ‖y‖ / ‖f(y)‖.
    pub h_initial: Option<f64>,
    /// Most step attempts (accepted or rejected) in one `advance` call.
    pub max_steps: u64,
}

/// Work counters.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize, Deserialize)]
pub struct StepStats {
    pub accepted: u64,
    pub rejected: u64,
    /// Evaluations of f without the Jacobian.
    pub rhs_evaluations: u64,
    /// Evaluations of f with the Jacobian.
    pub jacobian_evaluations: u64,
    pub lu_decompositions: u64,
}

/// What stopped an `advance` call that did not fail.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Flow {
    Continue,
    Stop,
}

/// Why the integration could not go on. `y` is the last accepted state, at `t`.
#[derive(Debug, Clone, PartialEq)]
pub enum IntegrationError<E, const N: usize> {
    /// The system failed at an accepted state (not a trial stage).
    System {
        t: f64,
        y: SVector<f64, N>,
        source: E,
    },
    /// Repeated rejections drove the step below `h_min`; `last` is the last stage failure.
    StepTooSmall {
        t: f64,
        h: f64,
        y: SVector<f64, N>,
        last: Option<E>,
    },
    TooManySteps {
        t: f64,
        steps: u64,
        y: SVector<f64, N>,
    },
    /// The end time is before the current time or not finite.
    BadEndTime { t: f64, t_end: f64 },
}

/// The integrator's complete state: current point, next step proposal, counters, settings.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Rosenbrock<const N: usize, const M: usize> {
    pub t: f64,
    pub y: SVector<f64, N>,
    pub z: SVector<f64, M>,
    /// Step proposed by the controller for the next attempt.
    pub h_next: Option<f64>,
    pub stats: StepStats,
    pub control: StepControl<N>,
}

struct Trial<const N: usize, const M: usize> {
    y1: SVector<f64, N>,
    z1: SVector<f64, M>,
    error_norm: f64,
}

enum Attempt<E, const N: usize, const M: usize> {
    Done(Trial<N, M>),
    /// A stage evaluation failed or W was singular: retry with a smaller step.
    Failed(Option<E>),
}

type Observer<'o, const N: usize, const M: usize> = &'o mut dyn FnMut(&Segment<N, M>) -> Flow;

impl<const N: usize, const M: usize> Rosenbrock<N, M>
where
    // nalgebra's LU on fixed sizes needs this (it holds for every N).
    Const<N>: DimMin<Const<N>, Output = Const<N>>,
{
    pub fn new(t: f64, y: SVector<f64, N>, z: SVector<f64, M>, control: StepControl<N>) -> Self {
        Self {
            t,
            y,
            z,
            h_next: control.h_initial,
            stats: StepStats::default(),
            control,
        }
    }

    /// Integrates to exactly `t_end` (the last step is shortened to land on it), or until the
    /// observer, shown every accepted step, returns [`Flow::Stop`]. Without an observer the
    /// end point is not evaluated (the next call evaluates it anyway).
    pub fn advance<S: OdeSystem<N, M>>(
        &mut self,
        system: &mut S,
        t_end: f64,
        mut observer: Option<Observer<'_, N, M>>,
    ) -> Result<Flow, IntegrationError<S::Error, N>> {
        if !t_end.is_finite() || t_end < self.t {
            return Err(IntegrationError::BadEndTime { t: self.t, t_end });
        }
        if t_end == self.t {
            return Ok(Flow::Continue);
        }
        let (mut f0, mut jac) =
            system
                .rates_and_jacobian(&self.y)
                .map_err(|source| IntegrationError::System {
                    t: self.t,
                    y: self.y,
                    source,
                })?;
        self.stats.jacobian_evaluations += 1;
        let mut h = match self.h_next {
            Some(h) => h,
            None => self.initial_step(&f0),
        };
        let mut attempts = 0u64;
        let mut rejected_since_accept = false;
        let mut last_failure = None;
        loop {
            let remaining = t_end - self.t;
            let last = h * 1.01 >= remaining;
            let h_try = if last { remaining } else { h };
            let h_floor = self.control.h_min.max(4.0 * f64::EPSILON * self.t.abs());
            if h_try < h_floor && !last {
                return Err(IntegrationError::StepTooSmall {
                    t: self.t,
                    h: h_try,
                    y: self.y,
                    last: last_failure,
                });
            }
            if attempts >= self.control.max_steps {
                return Err(IntegrationError::TooManySteps {
                    t: self.t,
                    steps: attempts,
                    y: self.y,
                });
            }
            attempts += 1;
            let trial = match self.attempt(system, &f0, &jac, h_try) {
                Attempt::Done(trial) if trial.error_norm <= 1.0 => trial,
                Attempt::Done(trial) => {
                    self.stats.rejected += 1;
                    rejected_since_accept = true;
                    let factor = if trial.error_norm.is_finite() {
                        (0.9 * trial.error_norm.powf(-ERROR_EXPONENT)).max(0.2)
                    } else {
                        0.25
                    };
                    h = h_try * factor;
                    continue;
                }
                Attempt::Failed(error) => {
                    self.stats.rejected += 1;
                    rejected_since_accept = true;
                    last_failure = error;
                    h = h_try * 0.25;
                    continue;
                }
            };
            let t1 = if last { t_end } else { self.t + h_try };
            let growth_cap = if rejected_since_accept { 1.0 } else { 5.0 };
            let factor =
                (0.9 * trial.error_norm.max(1e-10).powf(-ERROR_EXPONENT)).clamp(0.2, growth_cap);
            let mut h_new = (h_try * factor).min(self.control.h_max);
            if last {
                // A step shortened to hit t_end says nothing against the longer proposal.
                h_new = h_new.max(h.min(self.control.h_max));
            }
            let need_end_point = observer.is_some() || !last;
            if need_end_point {
                let (mut f1, mut jac1) = match system.rates_and_jacobian(&trial.y1) {
                    Ok(v) => v,
                    Err(error) => {
                        // The error estimate passed but the end point itself is invalid.
                        self.stats.rejected += 1;
                        rejected_since_accept = true;
                        last_failure = Some(error);
                        h = h_try * 0.25;
                        continue;
                    }
                };
                self.stats.jacobian_evaluations += 1;
                if self.accept_step(system, t1)? {
                    (f1, jac1) = system.rates_and_jacobian(&trial.y1).map_err(|source| {
                        IntegrationError::System {
                            t: t1,
                            y: trial.y1,
                            source,
                        }
                    })?;
                    self.stats.jacobian_evaluations += 1;
                }
                let flow = match observer.as_mut() {
                    Some(observe) => observe(&Segment {
                        t0: self.t,
                        t1,
                        y0: &self.y,
                        y1: &trial.y1,
                        z0: &self.z,
                        z1: &trial.z1,
                        f0: &f0,
                        f1: &f1,
                    }),
                    None => Flow::Continue,
                };
                f0 = f1;
                jac = jac1;
                self.commit(t1, trial, h_new);
                rejected_since_accept = false;
                last_failure = None;
                h = h_new;
                if flow == Flow::Stop {
                    return Ok(Flow::Stop);
                }
            } else {
                self.accept_step(system, t1)?;
                self.commit(t1, trial, h_new);
            }
            if last {
                return Ok(Flow::Continue);
            }
        }
    }

    /// [`OdeSystem::accept`] for the step from the current point to `t1`.
    fn accept_step<S: OdeSystem<N, M>>(
        &self,
        system: &mut S,
        t1: f64,
    ) -> Result<bool, IntegrationError<S::Error, N>> {
        system
            .accept(&self.y, t1 - self.t)
            .map_err(|source| IntegrationError::System {
                t: self.t,
                y: self.y,
                source,
            })
    }

    fn commit(&mut self, t1: f64, trial: Trial<N, M>, h_new: f64) {
        self.t = t1;
        self.y = trial.y1;
        self.z = trial.z1;
        self.h_next = Some(h_new);
        self.stats.accepted += 1;
    }

    /// Hairer–Wanner's first guess 0.01 ‖y‖/‖f‖ in the error norm, within [h_min, h_max].
    fn initial_step(&self, f0: &Rates<N, M>) -> f64 {
        let d0 = self.weighted_rms(&self.y, &self.y, &self.y);
        let d1 = self.weighted_rms(&f0.dy, &self.y, &self.y);
        let h = if d0 < 1e-5 || d1 < 1e-5 {
            1e-6
        } else {
            0.01 * d0 / d1
        };
        h.clamp(self.control.h_min, self.control.h_max)
    }

    fn weighted_rms(&self, v: &SVector<f64, N>, y0: &SVector<f64, N>, y1: &SVector<f64, N>) -> f64 {
        let mut sum = 0.0;
        for i in 0..N {
            let scale = self.control.atol[i] + self.control.rtol * y0[i].abs().max(y1[i].abs());
            sum += (v[i] / scale).powi(2);
        }
        (sum / N as f64).sqrt()
    }

    fn attempt<S: OdeSystem<N, M>>(
        &mut self,
        system: &mut S,
        f0: &Rates<N, M>,
        jac: &SMatrix<f64, N, N>,
        h: f64,
    ) -> Attempt<S::Error, N, M> {
        let w = SMatrix::<f64, N, N>::identity() - jac * (h * GAMMA);
        let lu = w.lu();
        self.stats.lu_decompositions += 1;
        let mut k = [SVector::<f64, N>::zeros(); 4];
        let mut kz = [SVector::<f64, M>::zeros(); 4];
        for i in 0..4 {
            let rates = if i == 0 {
                *f0
            } else {
                let mut stage = self.y;
                for (j, kj) in k.iter().enumerate().take(i) {
                    stage += kj * ALPHA[i][j];
                }
                self.stats.rhs_evaluations += 1;
                match system.rates(&stage) {
                    Ok(r) => r,
                    Err(e) => return Attempt::Failed(Some(e)),
                }
            };
            let mut rhs = rates.dy * h;
            if i > 0 {
                let mut coupled = SVector::<f64, N>::zeros();
                for (j, kj) in k.iter().enumerate().take(i) {
                    coupled += kj * GAMMA_OFF[i][j];
                }
                rhs += jac * coupled * h;
            }
            match lu.solve(&rhs) {
                Some(ki) => k[i] = ki,
                None => return Attempt::Failed(None),
            }
            kz[i] = rates.dz * h;
        }
        let mut y1 = self.y;
        let mut z1 = self.z;
        let mut err = SVector::<f64, N>::zeros();
        for i in 0..4 {
            y1 += k[i] * B[i];
            z1 += kz[i] * B[i];
            err += k[i] * (B[i] - B_HAT[i]);
        }
        let finite = y1.iter().chain(z1.iter()).all(|v| v.is_finite());
        let error_norm = if finite {
            self.weighted_rms(&err, &self.y, &y1)
        } else {
            f64::INFINITY
        };
        Attempt::Done(Trial { y1, z1, error_norm })
    }
}
