//! The slider–crank mechanism with a lubricated piston-pin joint (docs/theory.md section 3).
//!
//! * [`Parameters`]: the paper's mechanism, gravity and crank drive options.
//! * [`JointForce`]: the joint's force law — any [`crate::physics::FilmModel`],
//!   a [`LinearizedForce`] or a [`HeldForce`] (co-simulation stand-ins).
//! * [`MechanismIntegrator`]: a resumable, serialisable stiff integration (Rosenbrock-W
//!   ROS34PW2) that stops exactly at requested times — the SliderCrank FMU's back end.
//! * [`simulate`]: the monolithic run (mechanism and film in one ODE), sampled by crank
//!   angle or time.
#![forbid(unsafe_code)]

mod dense;
mod error;
mod integrator;
mod joint;
mod model;
mod params;
pub mod rosenbrock;
mod simulate;

pub use error::{SimulationError, StateSnapshot};
pub use integrator::{MechanismIntegrator, Tolerances};
pub use joint::{HeldForce, JointForce, LinearizedForce};
pub use model::{EvalError, Motion, SliderCrank, State, QUADRATURES, STATES};
pub use params::{CrankDrive, GravityDirection, InvalidParameter, Parameters};
pub use simulate::{simulate, End, RunStats, Sampling, SimulationOptions, TimeSeries};
