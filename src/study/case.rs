//! One simulation case of the paper's study, described once and run either through the FMUs
//! (the master) or monolithically (the library's ODE, the reference for the coupling cost).

use std::path::PathBuf;

use crate::master::{self, CoSimulationSetup, Coupling, Parameter};
use crate::physics::{Cavitation, FilmSpec, FiniteOptions, Quadrature};

/// Which film model, as the CLI and the FMU's `model` enumeration name them.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum ModelChoice {
    Sommerfeld,
    Gumbel,
    Dynamic,
    Finite,
}

impl ModelChoice {
    pub const ALL: [ModelChoice; 4] = [
        ModelChoice::Sommerfeld,
        ModelChoice::Gumbel,
        ModelChoice::Dynamic,
        ModelChoice::Finite,
    ];

    pub fn name(self) -> &'static str {
        match self {
            ModelChoice::Sommerfeld => "sommerfeld",
            ModelChoice::Gumbel => "gumbel",
            ModelChoice::Dynamic => "dynamic",
            ModelChoice::Finite => "finite",
        }
    }
}

/// How the crank is driven.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Drive {
    /// τ = 0, the crank starts at `crank_speed_rad_s` and runs free (the paper).
    Free,
    /// The crank turns at `crank_speed_rad_s` whatever the load.
    ConstantSpeed,
}

/// Direction of gravity.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Gravity {
    /// Along +X, the slider axis (the paper's Eq. 25).
    AlongX,
    MinusY,
    Off,
}

/// How the two models are coupled.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum CaseCoupling {
    Fmi(Coupling),
    /// One ODE with the film model inside, no FMI.
    Monolithic,
}

/// One case: bearing, mechanism, coupling and output sampling.
#[derive(Debug, Clone)]
pub struct Case {
    pub model: ModelChoice,
    pub length_to_diameter: f64,
    pub quadrature: Quadrature,
    pub finite: FiniteOptions,
    pub revolutions: f64,
    pub coupling: CaseCoupling,
    /// Relative tolerance of the mechanism's integrator.
    pub integrator_rtol: f64,
    pub drive: Drive,
    pub crank_speed_rad_s: f64,
    pub gravity: Gravity,
    pub points_per_revolution: usize,
    pub bearing_fmu: PathBuf,
    pub crank_fmu: PathBuf,
}

impl Case {
    /// The paper's case for `model` at `length_to_diameter`, linearised co-simulation.
    pub fn paper(model: ModelChoice, length_to_diameter: f64) -> Self {
        Self {
            model,
            length_to_diameter,
            quadrature: Quadrature::Exact,
            finite: FiniteOptions::default(),
            revolutions: 5.0,
            coupling: CaseCoupling::Fmi(Coupling::linearized_default()),
            integrator_rtol: 1e-6,
            drive: Drive::Free,
            crank_speed_rad_s: 250.0,
            gravity: Gravity::AlongX,
            points_per_revolution: 360,
            bearing_fmu: PathBuf::from("fmu-build/JournalBearing.fmu"),
            crank_fmu: PathBuf::from("fmu-build/SliderCrank.fmu"),
        }
    }

    /// The film model this case names.
    pub fn film_spec(&self) -> FilmSpec {
        match self.model {
            ModelChoice::Sommerfeld => FilmSpec::Sommerfeld,
            ModelChoice::Gumbel => FilmSpec::Gumbel,
            ModelChoice::Dynamic => FilmSpec::Dynamic {
                quadrature: self.quadrature,
            },
            ModelChoice::Finite => FilmSpec::Finite(self.finite),
        }
    }

    /// Simulated time for the requested revolutions at the nominal crank speed [s].
    pub fn end_time_s(&self) -> f64 {
        self.revolutions * std::f64::consts::TAU / self.crank_speed_rad_s
    }

    /// The master's setup: FMU paths and parameters set by name (DESIGN.md section 4).
    pub fn cosimulation_setup(&self, coupling: Coupling) -> CoSimulationSetup {
        let geometry = crate::physics::BearingGeometry::paper(self.length_to_diameter);
        let (quadrature, points) = match self.quadrature {
            Quadrature::Exact => (1, 100),
            Quadrature::Rectangle { points } => (2, points as i32),
        };
        let cavitation = match self.finite.cavitation {
            Cavitation::Reynolds => 1,
            Cavitation::Clip => 2,
        };
        let model = ModelChoice::ALL
            .iter()
            .position(|m| *m == self.model)
            .unwrap() as i32
            + 1;
        let bearing = vec![
            ("L".to_string(), Parameter::Real(geometry.length_m)),
            ("model".to_string(), Parameter::Integer(model)),
            ("quadrature".to_string(), Parameter::Integer(quadrature)),
            ("quadrature_points".to_string(), Parameter::Integer(points)),
            (
                "n_theta".to_string(),
                Parameter::Integer(self.finite.n_theta as i32),
            ),
            (
                "n_z".to_string(),
                Parameter::Integer(self.finite.n_z as i32),
            ),
            ("cavitation".to_string(), Parameter::Integer(cavitation)),
        ];
        let drive = match self.drive {
            Drive::Free => 1,
            Drive::ConstantSpeed => 2,
        };
        let gravity = match self.gravity {
            Gravity::AlongX => 1,
            Gravity::MinusY => 2,
            Gravity::Off => 3,
        };
        let crank = vec![
            ("drive".to_string(), Parameter::Integer(drive)),
            ("gravity_direction".to_string(), Parameter::Integer(gravity)),
            (
                "crank_speed_0".to_string(),
                Parameter::Real(self.crank_speed_rad_s),
            ),
            (
                "tolerance".to_string(),
                Parameter::Real(self.integrator_rtol),
            ),
        ];
        CoSimulationSetup {
            bearing_fmu: self.bearing_fmu.clone(),
            crank_fmu: self.crank_fmu.clone(),
            bearing_parameters: bearing,
            crank_parameters: crank,
            coupling,
            end_time_s: self.end_time_s(),
            points_per_revolution: self.points_per_revolution,
        }
    }
}

/// What one run returns, whichever way it ran.
#[derive(Debug, Clone)]
pub struct CaseResult {
    pub samples: Vec<master::CommunicationPoint>,
    /// Communication steps (co-simulation) or integrator steps (monolithic).
    pub steps: usize,
    pub force_evaluations: usize,
    pub wall_s: f64,
}
