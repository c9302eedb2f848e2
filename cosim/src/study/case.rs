//! One simulation case of the paper's study, described once and run either through the FMUs
//! (the master) or monolithically (the library's ODE, the reference for the coupling cost).

use std::path::PathBuf;

use crate::master::{self, CoSimulationSetup, Coupling, Parameter};
use lubejoint::mechanism::{CrankDrive, GravityDirection, Parameters};
use lubejoint::physics::{
    BearingGeometry, Cavitation, FilmSpec, FiniteMesh, FiniteOptions, Quadrature, Supply,
};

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

/// The feed of the study's mass-conserving runs: two axial grooves 20° wide across the
/// slider axis (θ = ±90° from +X, away from the load line, along which the gas and inertia
/// loads act), at 1 MPa gauge (at 0.1 and 0.3 MPa the film of the paper's pin starves within three
/// revolutions and the journal reaches the clearance).
pub const PIN_FEED: Supply = Supply::AxialGrooves {
    pressure_pa: 1e6,
    count: 2,
    angle_rad: std::f64::consts::FRAC_PI_2,
    width_rad: 20.0 * std::f64::consts::PI / 180.0,
};

/// Cells of the fed films at `length_to_diameter`, fixed in the bearing (the mass-conserving
/// film's content lives on them). 4° in θ (about 0.5 % in F by the fixed mesh's measured
/// error 40 / n_θ²), and 1° where the mass-conserving film is thinnest, which needs them: the
/// fifth revolution's h_min of the fed pin with 90 / 180 / 360 / 720 cells around is 0.175 /
/// 0.161 / 0.147 / 0.136 µm at L/D 0.3, and 0.053 / 0.056 / 0.050 µm at L/D 0.2, where 90
/// cells take five times as long as 360 (the Reynolds film's: 0.226 / 0.225 / 0.225 and
/// 0.125 / 0.124 / 0.123 µm on 90 / 180 / 360; docs/results.md). 720 cells would cost four
/// times 360 for a minimum still not converged (an observed order of about 0.35).
pub(crate) fn fed_cells(length_to_diameter: f64) -> (usize, usize) {
    if length_to_diameter <= 0.3 + 1e-9 {
        (360, 20)
    } else {
        (90, 20)
    }
}

/// The name the FMU's `cavitation` enumeration (and the CLI) give `cavitation`.
pub(crate) fn cavitation_name(cavitation: Cavitation) -> &'static str {
    match cavitation {
        Cavitation::Reynolds => "reynolds",
        Cavitation::Clip => "clip",
        Cavitation::MassConserving => "mass_conserving",
    }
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
    /// D, L, c and μ.
    pub geometry: BearingGeometry,
    pub quadrature: Quadrature,
    pub finite: FiniteOptions,
    /// Crank revolutions to simulate (ignored when `end_time_s` is set).
    pub revolutions: f64,
    /// End the run at this time [s] instead of after `revolutions`.
    pub end_time_s: Option<f64>,
    pub coupling: CaseCoupling,
    /// Relative tolerance of the mechanism's integrator.
    pub integrator_rtol: f64,
    /// The mechanism (paper's Table 1 by default), its gravity and crank drive.
    pub mechanism: Parameters,
    pub points_per_revolution: usize,
    /// Write the K_xx … K_yy columns into the time series.
    pub output_stiffness: bool,
    /// Write the C_xx … C_yy columns into the time series.
    pub output_damping: bool,
    pub bearing_fmu: PathBuf,
    pub crank_fmu: PathBuf,
}

impl Case {
    /// The paper's case for `model` at `length_to_diameter`, linearised co-simulation.
    pub fn paper(model: ModelChoice, length_to_diameter: f64) -> Self {
        Self {
            model,
            geometry: BearingGeometry::paper(length_to_diameter),
            quadrature: Quadrature::Exact,
            finite: FiniteOptions::default(),
            revolutions: 5.0,
            end_time_s: None,
            coupling: CaseCoupling::Fmi(Coupling::linearized_default()),
            integrator_rtol: 1e-8,
            mechanism: Parameters::default(),
            points_per_revolution: 360,
            output_stiffness: false,
            output_damping: false,
            bearing_fmu: PathBuf::from("fmu-build/JournalBearing.fmu"),
            crank_fmu: PathBuf::from("fmu-build/SliderCrank.fmu"),
        }
    }

    /// The paper's case with the Finite model fed as the study assumes for a mass-conserving
    /// film (see [`PIN_FEED`]), with `cavitation`: the paper's pin has no supply, and without
    /// one a mass-conserving film starves (the oil leaving through the ends never comes back),
    /// so the Reynolds film it is compared with gets the same feed.
    pub fn fed_pin(cavitation: Cavitation, length_to_diameter: f64) -> Self {
        Self::paper(ModelChoice::Finite, length_to_diameter).with_fed_pin(cavitation)
    }

    /// This case with the Finite model fed as the study's fed films are ([`PIN_FEED`], with
    /// `cavitation`); its other Finite options, FMUs, revolutions and tolerances are kept. A
    /// mass-conserving film's linearised coupling becomes `Coupling::linearized_for(true)` (the
    /// tighter default tolerance of a film state); any other coupling is kept.
    fn with_fed_pin(mut self, cavitation: Cavitation) -> Self {
        self.model = ModelChoice::Finite;
        self.finite.supply = PIN_FEED;
        self.finite.cavitation = cavitation;
        if cavitation == Cavitation::MassConserving
            && matches!(
                self.coupling,
                CaseCoupling::Fmi(Coupling::Linearized { .. })
            )
        {
            self.coupling = CaseCoupling::Fmi(Coupling::linearized_for(true));
        }
        self
    }

    /// [`Case::fed_pin`] on the study's cells: the fed film as `cosim reproduce` runs it
    /// (see [`Case::with_fed_pin_on_study_cells`]).
    pub fn fed_pin_on_study_cells(cavitation: Cavitation, length_to_diameter: f64) -> Self {
        Self::paper(ModelChoice::Finite, length_to_diameter).with_fed_pin_on_study_cells(cavitation)
    }

    /// This case fed as [`Case::fed_pin`] is, on the study's cells at its L/D (`fed_cells`,
    /// fixed in the bearing).
    pub fn with_fed_pin_on_study_cells(self, cavitation: Cavitation) -> Self {
        let mut case = self.with_fed_pin(cavitation);
        case.finite.mesh = FiniteMesh::Paper;
        (case.finite.n_theta, case.finite.n_z) = fed_cells(case.length_to_diameter());
        case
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

    /// L/D.
    pub fn length_to_diameter(&self) -> f64 {
        self.geometry.length_m / self.geometry.diameter_m
    }

    /// The simulated time: `end_time_s`, or the requested revolutions at the initial crank
    /// speed [s].
    pub fn end_time_s(&self) -> f64 {
        self.end_time_s.unwrap_or_else(|| {
            self.revolutions * std::f64::consts::TAU
                / self.mechanism.drive.initial_speed_rad_s().abs()
        })
    }

    /// The crank angle at which the run ends [rad]: signed like the crank speed, ±∞ when the
    /// run ends on time.
    pub fn end_crank_angle_rad(&self) -> f64 {
        let sense = self.mechanism.drive.initial_speed_rad_s().signum();
        match self.end_time_s {
            Some(_) => sense * f64::INFINITY,
            None => sense * self.revolutions * std::f64::consts::TAU,
        }
    }

    /// The master's setup: FMU paths and parameters set by name (docs/fmus.md).
    pub fn cosimulation_setup(&self, coupling: Coupling) -> CoSimulationSetup {
        let geometry = self.geometry;
        // Enumerations are set by item name: the FMUs' modelDescription.xml gives their values.
        let (quadrature, points) = match self.quadrature {
            Quadrature::Exact => ("exact", 100),
            Quadrature::Rectangle { points } => ("rectangle", points as i32),
        };
        let cavitation = cavitation_name(self.finite.cavitation);
        let mesh = match self.finite.mesh {
            FiniteMesh::Adaptive => "adaptive",
            FiniteMesh::Uniform => "uniform",
            FiniteMesh::Paper => "paper",
        };
        let real = |name: &str, value: f64| (name.to_string(), Parameter::Real(value));
        let integer = |name: &str, value: i32| (name.to_string(), Parameter::Integer(value));
        let item = |name: &str, item: &str| (name.to_string(), Parameter::Enumeration(item.into()));
        let mut bearing = vec![
            real("D", geometry.diameter_m),
            real("L", geometry.length_m),
            real("c", geometry.clearance_m),
            real("mu", geometry.viscosity_pa_s),
            item("model", self.model.name()),
            item("quadrature", quadrature),
            integer("quadrature_points", points),
            integer("n_theta", self.finite.n_theta as i32),
            integer("n_z", self.finite.n_z as i32),
            item("cavitation", cavitation),
            item("mesh", mesh),
            real("accuracy", self.finite.accuracy),
        ];
        // Only when it matters, so that older FMUs without these variables still run the
        // other cases.
        let mass_conserving = self.finite.cavitation == Cavitation::MassConserving;
        if mass_conserving || self.finite.ambient_pressure_pa != 0.0 {
            bearing.push(real("ambient_pressure", self.finite.ambient_pressure_pa));
        }
        if mass_conserving {
            bearing.push(real("initial_fill", self.finite.initial_fill));
        }
        // The oil supply, so that a co-simulated case sees the film a monolithic one does.
        match self.finite.supply {
            Supply::None => bearing.push(item("supply", "none")),
            Supply::MaxFilmLine { pressure_pa } => {
                bearing.push(item("supply", "max_film_line"));
                bearing.push(real("supply_pressure", pressure_pa));
            }
            Supply::AxialGrooves {
                pressure_pa,
                count,
                angle_rad,
                width_rad,
            } => bearing.extend([
                item("supply", "axial_grooves"),
                real("supply_pressure", pressure_pa),
                integer("groove_count", count as i32),
                real("groove_angle", angle_rad),
                real("groove_width", width_rad),
            ]),
        }
        let m = &self.mechanism;
        let (drive, speed) = match m.drive {
            CrankDrive::Free {
                initial_speed_rad_s,
            } => ("free", initial_speed_rad_s),
            CrankDrive::ConstantSpeed { speed_rad_s } => ("constant_speed", speed_rad_s),
        };
        let gravity = match m.gravity_direction {
            GravityDirection::AlongX => "along_x",
            GravityDirection::MinusY => "minus_y",
            GravityDirection::Off => "off",
        };
        let crank = vec![
            real("crank_length", m.crank_length_m),
            real("rod_length", m.rod_length_m),
            real("rod_com", m.rod_com_distance_m),
            real("crank_inertia", m.crank_inertia_kg_m2),
            real("rod_inertia", m.rod_inertia_kg_m2),
            real("crank_mass", m.crank_mass_kg),
            real("rod_mass", m.rod_mass_kg),
            real("slider_mass", m.slider_mass_kg),
            real("g", m.gravity_m_s2),
            item("gravity_direction", gravity),
            item("drive", drive),
            real("crank_speed_0", speed),
            real("tolerance", self.integrator_rtol),
            // The scale of the crank's absolute tolerances on e and v: the bearing's clearance.
            real("clearance", geometry.clearance_m),
        ];
        // A free crank slows down under load: stop on the crank angle, with time as a bound.
        let end_time_s = match self.end_time_s {
            Some(t) => t,
            None => 2.0 * self.end_time_s(),
        };
        CoSimulationSetup {
            bearing_fmu: self.bearing_fmu.clone(),
            crank_fmu: self.crank_fmu.clone(),
            bearing_parameters: bearing,
            crank_parameters: crank,
            coupling,
            end_time_s,
            end_crank_angle_rad: self.end_crank_angle_rad(),
            points_per_revolution: self.points_per_revolution,
            record_coefficients: self.output_stiffness || self.output_damping,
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
    /// Force reversals between communication steps (co-simulation only; see
    /// [`crate::master::CouplingStats::force_reversals`]).
    pub force_reversals: Option<usize>,
    pub wall_s: f64,
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_study_cells_are_the_fed_pin_on_a_fixed_mesh() {
        for (ld, cells) in [(0.2, (360, 20)), (0.3, (360, 20)), (0.5, (90, 20))] {
            for cavitation in [Cavitation::Reynolds, Cavitation::MassConserving] {
                let fed = Case::fed_pin(cavitation, ld);
                let on_cells = Case::fed_pin_on_study_cells(cavitation, ld);
                let mut expected = fed.finite;
                expected.mesh = FiniteMesh::Paper;
                (expected.n_theta, expected.n_z) = cells;
                assert_eq!(on_cells.finite, expected, "L/D {ld}");
                assert_eq!(on_cells.coupling, fed.coupling, "L/D {ld}");
                assert_eq!(on_cells.model, ModelChoice::Finite);
            }
        }
    }
}
