//! The co-simulation master: couples JournalBearing.fmu to SliderCrank.fmu through FMI 2.0
//! only (the `fmi` crate's importer), with the couplings of docs/theory.md section 4.

mod coupling;
mod engineering;
mod operating_point;
mod output;
mod sampling;
mod slave;

use std::path::{Path, PathBuf};

use nalgebra::Vector2;

pub use coupling::{Coupling, CouplingStats};
pub use engineering::EngineeringOutputs;
pub use operating_point::{
    operating_points, operating_points_csv, operating_points_table, OperatingPoint,
    OperatingPointError, OperatingPointSetup, EPS_MAX,
};
pub use output::{attitude_rad, csv_header, write_atomically, write_csv, CsvColumns};
pub use sampling::CrankAngleSampler;
pub use slave::{Slave, StepOutcome};

/// Why a co-simulation could not run or finish.
#[derive(Debug, thiserror::Error)]
pub enum MasterError {
    #[error("cannot load FMU {path}: {reason}")]
    FmuLoad { path: PathBuf, reason: String },
    #[error("FMU {fmu} has no variable named '{name}'")]
    UnknownVariable { fmu: PathBuf, name: String },
    #[error("{call} on {fmu} returned {status} (see the FMU's log above)")]
    FmiCall {
        fmu: PathBuf,
        call: &'static str,
        status: String,
    },
    #[error(
        "film collapse near t = {t_s:.9} s (state e = ({:.4e}, {:.4e}) m, \
         v = ({:.4e}, {:.4e}) m/s): the journal reached the clearance; {advice}",
        e_m[0], e_m[1], v_m_s[0], v_m_s[1]
    )]
    FilmCollapse {
        t_s: f64,
        e_m: [f64; 2],
        v_m_s: [f64; 2],
        /// What the user can change: it depends on the coupling that failed.
        advice: &'static str,
    },
    #[error(
        "the bearing's outputs failed at the end of every trial step from t = {t_s:.9} s down to \
         the smallest communication step min_step_s = {min_step_s:e} s; the last failure: {reason}"
    )]
    TrialFailed {
        t_s: f64,
        min_step_s: f64,
        reason: String,
    },
    #[error("invalid setting {name} = {value}: {reason}")]
    InvalidSetting {
        name: &'static str,
        value: String,
        reason: &'static str,
    },
    #[error("{0}")]
    Protocol(String),
    #[error("cannot write {path}: {source}")]
    Output {
        path: PathBuf,
        source: std::io::Error,
    },
}

/// The exchanged quantities at one communication point (or a resampled instant).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CommunicationPoint {
    pub t_s: f64,
    pub q_rad: f64,
    pub q_dot_rad_s: f64,
    pub e_m: Vector2<f64>,
    pub v_m_s: Vector2<f64>,
    pub omega_rad_s: f64,
    pub force_n: Vector2<f64>,
    pub eps: f64,
    pub h_min_m: f64,
    pub film: EngineeringOutputs,
}

/// A parameter value to set by name before initialisation.
#[derive(Debug, Clone, PartialEq)]
pub enum Parameter {
    Real(f64),
    /// Integer, or an enumeration by its value.
    Integer(i32),
    /// An enumeration by the name of its item, looked up in the FMU's modelDescription.xml.
    Enumeration(String),
}

/// Everything a coupled run needs.
#[derive(Debug, Clone)]
pub struct CoSimulationSetup {
    pub bearing_fmu: PathBuf,
    pub crank_fmu: PathBuf,
    pub bearing_parameters: Vec<(String, Parameter)>,
    pub crank_parameters: Vec<(String, Parameter)>,
    pub coupling: Coupling,
    /// The run ends at this time [s] or when the crank angle reaches `end_crank_angle_rad`,
    /// whichever comes first.
    pub end_time_s: f64,
    /// Signed: negative for a crank turning clockwise (the angle decreases from 0); ±∞ to end
    /// on time alone. Its sign also sets the direction of the crank-angle sampling.
    pub end_crank_angle_rad: f64,
    pub points_per_revolution: usize,
    /// Record K and C at the samples even when the coupling does not need them (the
    /// zero-order hold); the linearised coupling reads them anyway.
    pub record_coefficients: bool,
}

impl CoSimulationSetup {
    /// Whether the bearing was set up with a film of its own state (cavitation =
    /// mass_conserving): the master knows it from the parameters it set, and then controls
    /// its step on the force at fixed film content (see `coupling::Coupler::trial`).
    pub fn bearing_has_film_state(&self) -> bool {
        self.bearing_parameters.iter().any(|(name, value)| {
            name == "cavitation" && *value == Parameter::Enumeration("mass_conserving".into())
        })
    }
}

/// Result of a coupled run: samples at uniform crank angle plus statistics.
#[derive(Debug, Clone)]
pub struct CoSimulationResult {
    pub samples: Vec<CommunicationPoint>,
    pub stats: CouplingStats,
}

fn apply(slave: &mut Slave, parameters: &[(String, Parameter)]) -> Result<(), MasterError> {
    for (name, value) in parameters {
        match *value {
            Parameter::Real(v) => slave.set_real_by_name(name, v)?,
            Parameter::Integer(v) => slave.set_integer_by_name(name, v)?,
            Parameter::Enumeration(ref item) => slave.set_enumeration_by_name(name, item)?,
        }
    }
    Ok(())
}

fn load(
    path: &Path,
    name: &str,
    parameters: &[(String, Parameter)],
    end_s: f64,
) -> Result<Slave, MasterError> {
    let mut slave = Slave::load(path, name)?;
    slave.enter_init(0.0, end_s)?;
    apply(&mut slave, parameters)?;
    slave.exit_init()?;
    Ok(slave)
}

/// Runs the coupled co-simulation; `progress` receives the simulated time.
pub fn run(
    setup: &CoSimulationSetup,
    progress: &mut dyn FnMut(f64),
) -> Result<CoSimulationResult, MasterError> {
    if !(setup.end_time_s.is_finite() && setup.end_time_s > 0.0) {
        return Err(MasterError::InvalidSetting {
            name: "end time",
            value: setup.end_time_s.to_string(),
            reason: "must be finite and > 0",
        });
    }
    let end_s = setup.end_time_s;
    let mut crank = load(&setup.crank_fmu, "crank", &setup.crank_parameters, end_s)?;
    let mut bearing = load(
        &setup.bearing_fmu,
        "bearing",
        &setup.bearing_parameters,
        end_s,
    )?;
    let mut sampler = CrankAngleSampler::new(
        setup.points_per_revolution,
        setup.end_crank_angle_rad.is_sign_negative(),
    );
    let mut record = |point: CommunicationPoint| {
        progress(point.t_s);
        sampler.push(point);
    };
    let stats = {
        let mut coupler = coupling::Coupler::new(&mut bearing, &mut crank, &setup.coupling)?;
        coupler.set_film_state(setup.bearing_has_film_state());
        coupler.record_coefficients = setup.record_coefficients;
        match setup.coupling {
            Coupling::ZeroOrderHold { step_s } => {
                check_step("step", step_s)?;
                coupler.run_zero_order_hold(
                    end_s,
                    setup.end_crank_angle_rad,
                    step_s,
                    &mut record,
                )?
            }
            Coupling::Linearized {
                rtol,
                atol_n,
                initial_step_s,
                min_step_s,
                max_step_s,
            } => {
                check_step("rtol", rtol)?;
                check_step("initial step", initial_step_s)?;
                check_step("min step", min_step_s)?;
                check_step("max step", max_step_s)?;
                coupler.run_linearized(
                    end_s,
                    setup.end_crank_angle_rad,
                    rtol,
                    atol_n.max(0.0),
                    initial_step_s,
                    min_step_s,
                    max_step_s,
                    &mut record,
                )?
            }
        }
        coupler.stats
    };
    crank.terminate()?;
    bearing.terminate()?;
    let mut samples = sampler.samples;
    // The last communication step may overshoot the end angle; keep the samples before it.
    let end = setup.end_crank_angle_rad;
    samples.retain(|p| p.q_rad * end.signum() <= end.abs() * (1.0 + 1e-12));
    Ok(CoSimulationResult { samples, stats })
}

fn check_step(name: &'static str, value: f64) -> Result<(), MasterError> {
    if value.is_finite() && value > 0.0 {
        Ok(())
    } else {
        Err(MasterError::InvalidSetting {
            name,
            value: value.to_string(),
            reason: "must be finite and > 0",
        })
    }
}
