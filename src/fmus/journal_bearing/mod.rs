//! The JournalBearing FMU: a thin [`CoSimModel`] over [`Film`].
//!
//! Evaluation is lazy: setting an input only marks the outputs stale; the film is evaluated
//! when an output is read, when fmi2DoStep runs (so a collapse is reported as fmi2Discard at
//! the step), or when a directional derivative is asked for. Plain outputs use
//! `FilmModel::evaluate`; K, C and the derivatives use `evaluate_linearized`, so a master that
//! reads only F does not pay for the linearisation.

mod access;
mod derivatives;
pub mod variables;

use super::ParameterError;
use crate::fmi2::{CoSimModel, ValueRef, VarType, Variable};
use crate::physics::{
    BearingGeometry, Cavitation, Film, FilmCoefficients, FilmError, FilmModel, FilmOutput,
    FilmSpec, FiniteMesh, FiniteOptions, Kinematics, Quadrature, Supply,
};
use serde::{Deserialize, Serialize};
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::Arc;
use variables::*;

/// Parameter values as set through the FMI (validated at exit of initialization). Part of the
/// serialized FMU state: a change of these fields needs a new `WIRE_FORMAT` (src/fmi2/state.rs).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
struct Parameters {
    diameter_m: f64,
    length_m: f64,
    clearance_m: f64,
    viscosity_pa_s: f64,
    model: i32,
    quadrature: i32,
    quadrature_points: i32,
    n_theta: i32,
    n_z: i32,
    cavitation: i32,
    mesh: i32,
    accuracy: f64,
    supply: i32,
    supply_pressure_pa: f64,
    groove_count: i32,
    groove_angle_rad: f64,
    groove_width_rad: f64,
    ambient_pressure_pa: f64,
    initial_fill: f64,
}

/// The film evaluated at the current inputs, if it has been since they last changed.
#[derive(Debug, Clone, Default)]
enum Evaluation {
    #[default]
    Stale,
    Output(Result<FilmOutput, String>),
    Linearized(Result<(FilmOutput, FilmCoefficients), String>),
}

/// Why the outputs cannot be computed.
enum Failure {
    /// Bad parameters: not recoverable by other inputs.
    Parameter(ParameterError),
    /// These inputs have no film (collapse, non-finite) or the model failed on them.
    Film(String),
}

impl Failure {
    fn message(self) -> String {
        match self {
            Failure::Parameter(e) => e.to_string(),
            Failure::Film(m) => m,
        }
    }
}

/// The five inputs together, as kept for the last accepted point.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
struct Inputs {
    e_m: [f64; 2],
    v_m_s: [f64; 2],
    omega_rad_s: f64,
}

#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct JournalBearing {
    parameters: Parameters,
    e_m: [f64; 2],
    v_m_s: [f64; 2],
    omega_rad_s: f64,
    /// The inputs of the last accepted point: those the last completed fmi2DoStep evaluated
    /// (the initial inputs until then). A discarded step returns the inputs to them, so that
    /// the outputs a master reads after fmi2Discard are those of a film that exists.
    accepted: Inputs,
    /// Built from the parameters on first use and kept (the Finite model's warm start).
    film: Option<Film>,
    /// Not serialized: recomputed on demand after deserialization.
    #[serde(skip)]
    evaluation: Evaluation,
    /// The warning the last evaluation raised, for the read that asked for it.
    #[serde(skip)]
    warning: Option<String>,
    /// What the instance has warned of cells that miss the pressure peak.
    #[serde(skip)]
    warned_resolution: WarnedResolution,
}

/// The cell count the last warning that the cells miss the pressure peak asked for (0: none
/// yet). A film that keeps thinning is warned again once it needs half as many again (the
/// first count would not do), not on every read. Shared by an instance and its saved FMU
/// states: what the instance has told its logger is not undone by fmi2SetFMUstate (a trial
/// step redone after a restore would repeat the warning). Not serialized: a deserialized
/// state warns again.
#[derive(Debug, Clone, Default)]
pub(super) struct WarnedResolution(Arc<AtomicUsize>);

impl Default for JournalBearing {
    /// Every parameter and input at its start value in the variable table.
    fn default() -> Self {
        let mut model = Self {
            parameters: Parameters {
                diameter_m: 0.0,
                length_m: 0.0,
                clearance_m: 0.0,
                viscosity_pa_s: 0.0,
                model: 0,
                quadrature: 0,
                quadrature_points: 0,
                n_theta: 0,
                n_z: 0,
                cavitation: 0,
                mesh: 0,
                accuracy: 0.0,
                supply: 0,
                supply_pressure_pa: 0.0,
                groove_count: 0,
                groove_angle_rad: 0.0,
                groove_width_rad: 0.0,
                ambient_pressure_pa: 0.0,
                initial_fill: 0.0,
            },
            e_m: [0.0; 2],
            v_m_s: [0.0; 2],
            omega_rad_s: 0.0,
            accepted: Inputs {
                e_m: [0.0; 2],
                v_m_s: [0.0; 2],
                omega_rad_s: 0.0,
            },
            film: None,
            evaluation: Evaluation::Stale,
            warning: None,
            warned_resolution: WarnedResolution::default(),
        };
        for variable in VARIABLES {
            let written = match variable.ty {
                VarType::Real { start: Some(v), .. } => model.set_real(variable.vr, v),
                VarType::Integer { start: Some(v), .. } => model.set_integer(variable.vr, v),
                VarType::Enumeration { start: Some(v), .. } => model.set_integer(variable.vr, v),
                _ => Ok(()),
            };
            debug_assert!(written.is_ok(), "start value of {}", variable.name);
        }
        model
    }
}

/// An integer parameter as a count in `min..=max`.
fn count(name: &'static str, value: i32, min: usize, max: usize) -> Result<usize, ParameterError> {
    usize::try_from(value)
        .ok()
        .filter(|n| (min..=max).contains(n))
        .ok_or_else(|| {
            let range = if max == usize::MAX {
                format!(">= {min}")
            } else {
                format!("in {min}..={max}")
            };
            ParameterError::new(name, value, format!("must be {range}"))
        })
}

fn enum_item(name: &'static str, vr: ValueRef, value: i32) -> Result<(), ParameterError> {
    let variable = variable(vr);
    match variable.ty {
        VarType::Enumeration { declared, .. } if declared.item(value).is_none() => {
            let items: Vec<_> = declared
                .items
                .iter()
                .map(|i| format!("{} = {}", i.value, i.name))
                .collect();
            let reason = format!("must be one of {}", items.join(", "));
            Err(ParameterError::new(name, value, reason))
        }
        _ => Ok(()),
    }
}

/// A physics parameter error as the FMU's: the physics names its parameters as the variable
/// table does (D, L, c, mu, n_theta, n_z, ...).
fn parameter_error(error: FilmError) -> ParameterError {
    match error {
        FilmError::InvalidParameter {
            name,
            value,
            reason,
        } => ParameterError::new(name, value, reason),
        other => ParameterError::new("?", "?", other.to_string()),
    }
}

fn variable(vr: ValueRef) -> &'static Variable {
    VARIABLES
        .iter()
        .find(|v| v.vr == vr)
        .expect("value reference from the table")
}

impl Parameters {
    fn geometry(&self) -> BearingGeometry {
        BearingGeometry {
            diameter_m: self.diameter_m,
            length_m: self.length_m,
            clearance_m: self.clearance_m,
            viscosity_pa_s: self.viscosity_pa_s,
        }
    }

    /// The film spec these parameters select; every integer parameter is checked, whether the
    /// selected model uses it or not, so a bad value never lies dormant.
    fn spec(&self) -> Result<FilmSpec, ParameterError> {
        enum_item("model", MODEL, self.model)?;
        enum_item("quadrature", QUADRATURE, self.quadrature)?;
        enum_item("cavitation", CAVITATION, self.cavitation)?;
        enum_item("mesh", MESH, self.mesh)?;
        enum_item("supply", SUPPLY, self.supply)?;
        let points = count(
            "quadrature_points",
            self.quadrature_points,
            1,
            MAX_QUADRATURE_POINTS as usize,
        )?;
        // The mesh size limits are the Finite model's (FiniteOptions::validate below).
        let n_theta = count("n_theta", self.n_theta, MIN_CELLS as usize, usize::MAX)?;
        let n_z = count("n_z", self.n_z, MIN_CELLS as usize, usize::MAX)?;
        let quadrature = match self.quadrature {
            QUADRATURE_RECTANGLE => Quadrature::Rectangle { points },
            _ => Quadrature::Exact,
        };
        let cavitation = match self.cavitation {
            CAVITATION_CLIP => Cavitation::Clip,
            CAVITATION_MASS_CONSERVING => Cavitation::MassConserving,
            _ => Cavitation::Reynolds,
        };
        // The short-bearing closed forms have no cells to carry a film content in: silently
        // running them algebraic would hand out a film history that does not exist.
        if cavitation == Cavitation::MassConserving && self.model != MODEL_FINITE {
            return Err(ParameterError::new(
                "cavitation",
                self.cavitation,
                "mass_conserving needs model = finite (the short-bearing models have no film \
                 content to carry)",
            ));
        }
        let mesh = match self.mesh {
            MESH_UNIFORM => FiniteMesh::Uniform,
            MESH_PAPER => FiniteMesh::Paper,
            _ => FiniteMesh::Adaptive,
        };
        let finite = FiniteOptions {
            n_theta,
            n_z,
            cavitation,
            mesh,
            accuracy: self.accuracy,
            supply: self.supply()?,
            ambient_pressure_pa: self.ambient_pressure_pa,
            initial_fill: self.initial_fill,
            ..FiniteOptions::default()
        };
        finite.validate().map_err(parameter_error)?;
        // Every cavitation option of the finite model holds the ends at ambient_pressure; the
        // short-bearing closed forms hold them at the cavitation pressure, so a nonzero value
        // there would be ignored, not modelled.
        if self.ambient_pressure_pa != 0.0 && self.model != MODEL_FINITE {
            return Err(ParameterError::new(
                "ambient_pressure",
                self.ambient_pressure_pa,
                "other than 0 needs model = finite (the short-bearing models hold the ends at \
                 the cavitation pressure)",
            ));
        }
        Ok(match self.model {
            MODEL_SOMMERFELD => FilmSpec::Sommerfeld,
            MODEL_GUMBEL => FilmSpec::Gumbel,
            MODEL_FINITE => FilmSpec::Finite(finite),
            _ => FilmSpec::Dynamic { quadrature },
        })
    }

    /// The selected supply. Every supply parameter is checked (as the grooves would use it),
    /// whichever supply is selected.
    fn supply(&self) -> Result<Supply, ParameterError> {
        let grooves = Supply::AxialGrooves {
            pressure_pa: self.supply_pressure_pa,
            count: count("groove_count", self.groove_count, 1, MAX_GROOVES as usize)?,
            angle_rad: self.groove_angle_rad,
            width_rad: self.groove_width_rad,
        };
        FiniteOptions {
            supply: grooves,
            ..FiniteOptions::default()
        }
        .validate()
        .map_err(parameter_error)?;
        Ok(match self.supply {
            SUPPLY_MAX_FILM_LINE => Supply::MaxFilmLine {
                pressure_pa: self.supply_pressure_pa,
            },
            SUPPLY_AXIAL_GROOVES => grooves,
            _ => Supply::None,
        })
    }
}

/// Fails on any non-finite number, naming it (a model must never hand out NaN silently).
fn check_finite(values: &[(&str, f64)]) -> Result<(), String> {
    match values.iter().find(|(_, value)| !value.is_finite()) {
        Some((name, value)) => Err(format!("the film model returned {name} = {value}")),
        None => Ok(()),
    }
}

impl JournalBearing {
    fn inputs(&self) -> Inputs {
        Inputs {
            e_m: self.e_m,
            v_m_s: self.v_m_s,
            omega_rad_s: self.omega_rad_s,
        }
    }

    /// Back to the inputs of the last accepted point (after a discarded step).
    fn return_to_accepted(&mut self) {
        let accepted = self.accepted;
        if accepted != self.inputs() {
            self.e_m = accepted.e_m;
            self.v_m_s = accepted.v_m_s;
            self.omega_rad_s = accepted.omega_rad_s;
            self.evaluation = Evaluation::Stale;
        }
    }

    fn kinematics(&self) -> Kinematics {
        Kinematics::new(self.e_m, self.v_m_s, self.omega_rad_s)
    }

    fn film(&mut self) -> Result<&mut Film, Failure> {
        if self.film.is_none() {
            let spec = self.parameters.spec().map_err(Failure::Parameter)?;
            let film = Film::new(self.parameters.geometry(), &spec)
                .map_err(|e| Failure::Parameter(parameter_error(e)))?;
            self.film = Some(film);
        }
        Ok(self.film.as_mut().expect("just built"))
    }

    /// F and the derived outputs at the current inputs (cached).
    fn output(&mut self) -> Result<FilmOutput, Failure> {
        let kinematics = self.kinematics();
        let result = match &self.evaluation {
            Evaluation::Output(result) => result.clone(),
            Evaluation::Linearized(result) => result.clone().map(|(output, _)| output),
            Evaluation::Stale => {
                let film = self.film()?;
                let result = evaluate(film, &kinematics);
                if let Ok(output) = &result {
                    self.check_resolution(output.eps);
                }
                self.evaluation = Evaluation::Output(result.clone());
                result
            }
        };
        result.map_err(Failure::Film)
    }

    /// Raises the warning of a film whose cells miss its pressure peak: the first time, and
    /// again each time the count the film needs has grown by half since the last warning.
    fn check_resolution(&mut self, eps: f64) {
        let Some(film) = &self.film else { return };
        let Some(peak) = film.under_resolved_peak(eps) else {
            return;
        };
        let last = &self.warned_resolution.0;
        let told = last.load(Ordering::Relaxed);
        if told != 0 && 2 * peak.needed_n_theta < 3 * told {
            return;
        }
        last.store(peak.needed_n_theta, Ordering::Relaxed);
        self.warning = Some(peak.message);
    }

    /// Outputs and the linearisation at the current inputs (cached).
    fn linearized(&mut self) -> Result<(FilmOutput, FilmCoefficients), Failure> {
        let kinematics = self.kinematics();
        let result = match &self.evaluation {
            Evaluation::Linearized(result) => result.clone(),
            _ => {
                let film = self.film()?;
                let result = evaluate_linearized(film, &kinematics);
                if let Ok((output, _)) = &result {
                    self.check_resolution(output.eps);
                }
                self.evaluation = Evaluation::Linearized(result.clone());
                result
            }
        };
        result.map_err(Failure::Film)
    }
}

/// The inputs are checked here, before the model, so a collapse or a NaN is reported the same
/// way by every model.
fn evaluate(film: &mut Film, kinematics: &Kinematics) -> Result<FilmOutput, String> {
    let text = |e: FilmError| e.to_string();
    kinematics.validate(film.geometry()).map_err(text)?;
    let output = film.evaluate(kinematics).map_err(text)?;
    check_output(&output)?;
    Ok(output)
}

fn evaluate_linearized(
    film: &mut Film,
    kinematics: &Kinematics,
) -> Result<(FilmOutput, FilmCoefficients), String> {
    let text = |e: FilmError| e.to_string();
    kinematics.validate(film.geometry()).map_err(text)?;
    let (output, coefficients) = film.evaluate_linearized(kinematics).map_err(text)?;
    check_output(&output)?;
    let k = coefficients.stiffness_n_m;
    let c = coefficients.damping_n_s_m;
    let w = coefficients.force_per_omega_n_s;
    check_finite(&[
        ("K_xx", k[(0, 0)]),
        ("K_xy", k[(0, 1)]),
        ("K_yx", k[(1, 0)]),
        ("K_yy", k[(1, 1)]),
        ("C_xx", c[(0, 0)]),
        ("C_xy", c[(0, 1)]),
        ("C_yx", c[(1, 0)]),
        ("C_yy", c[(1, 1)]),
        ("dF_x/domega", w.x),
        ("dF_y/domega", w.y),
    ])?;
    Ok((output, coefficients))
}

fn check_output(o: &FilmOutput) -> Result<(), String> {
    check_finite(&[
        ("F_x", o.force_n.x),
        ("F_y", o.force_n.y),
        ("eps", o.eps),
        ("h_min", o.h_min_m),
        ("p_max", o.p_max_pa),
        ("theta_1", o.theta_1_rad),
        ("theta_2", o.theta_2_rad),
        ("friction_torque", o.friction_torque_n_m),
        ("power_loss", o.power_loss_w),
        ("side_flow", o.side_flow_m3_s),
        ("supply_flow", o.supply_flow_m3_s),
        ("film_volume", o.film_volume_m3),
        ("cavitated_area_fraction", o.cavitated_area_fraction),
        ("p_max_angle", o.p_max_angle_rad),
    ])
}
