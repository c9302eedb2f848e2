//! The case file's tables. Keys are the FMUs' variable names (modelDescription/*.xml);
//! an absent key keeps the FMU's default (its start value), listed in docs/cases.md.
//! Integers are read as i64 so that a negative count is a range error naming its key, not a
//! type error.

use std::path::PathBuf;

use serde::{Deserialize, Serialize};

/// A whole run: the bearing, the mechanism and the run control.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CaseFile {
    #[serde(default)]
    pub bearing: BearingTable,
    #[serde(default)]
    pub mechanism: MechanismTable,
    #[serde(default)]
    pub run: RunTable,
}

/// The JournalBearing FMU's parameters.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BearingTable {
    #[serde(skip_serializing_if = "Option::is_none")]
    pub model: Option<FilmModelName>,
    #[serde(rename = "D", skip_serializing_if = "Option::is_none")]
    pub diameter_m: Option<f64>,
    #[serde(rename = "L", skip_serializing_if = "Option::is_none")]
    pub length_m: Option<f64>,
    /// Also the SliderCrank's `clearance` (given once, here).
    #[serde(rename = "c", skip_serializing_if = "Option::is_none")]
    pub clearance_m: Option<f64>,
    #[serde(rename = "mu", skip_serializing_if = "Option::is_none")]
    pub viscosity_pa_s: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub quadrature: Option<QuadratureName>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub quadrature_points: Option<i64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub cavitation: Option<CavitationName>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub mesh: Option<MeshName>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub accuracy: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub n_theta: Option<i64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub n_z: Option<i64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub supply: Option<SupplyName>,
    #[serde(rename = "supply_pressure", skip_serializing_if = "Option::is_none")]
    pub supply_pressure_pa: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub groove_count: Option<i64>,
    #[serde(rename = "groove_angle", skip_serializing_if = "Option::is_none")]
    pub groove_angle_rad: Option<f64>,
    #[serde(rename = "groove_width", skip_serializing_if = "Option::is_none")]
    pub groove_width_rad: Option<f64>,
    #[serde(rename = "ambient_pressure", skip_serializing_if = "Option::is_none")]
    pub ambient_pressure_pa: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub initial_fill: Option<f64>,
}

/// The SliderCrank FMU's parameters (its `clearance` is the bearing's `c`).
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MechanismTable {
    #[serde(rename = "crank_length", skip_serializing_if = "Option::is_none")]
    pub crank_length_m: Option<f64>,
    #[serde(rename = "rod_length", skip_serializing_if = "Option::is_none")]
    pub rod_length_m: Option<f64>,
    #[serde(rename = "rod_com", skip_serializing_if = "Option::is_none")]
    pub rod_com_m: Option<f64>,
    #[serde(rename = "crank_inertia", skip_serializing_if = "Option::is_none")]
    pub crank_inertia_kg_m2: Option<f64>,
    #[serde(rename = "rod_inertia", skip_serializing_if = "Option::is_none")]
    pub rod_inertia_kg_m2: Option<f64>,
    #[serde(rename = "crank_mass", skip_serializing_if = "Option::is_none")]
    pub crank_mass_kg: Option<f64>,
    #[serde(rename = "rod_mass", skip_serializing_if = "Option::is_none")]
    pub rod_mass_kg: Option<f64>,
    #[serde(rename = "slider_mass", skip_serializing_if = "Option::is_none")]
    pub slider_mass_kg: Option<f64>,
    #[serde(rename = "g", skip_serializing_if = "Option::is_none")]
    pub gravity_m_s2: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub gravity_direction: Option<GravityName>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub drive: Option<DriveName>,
    /// Negative: the crank turns clockwise.
    #[serde(rename = "crank_speed_0", skip_serializing_if = "Option::is_none")]
    pub crank_speed_0_rad_s: Option<f64>,
    /// Relative tolerance of the mechanism's integrator.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub tolerance: Option<f64>,
}

/// Run control: length, coupling and its tolerances, sampling, extra outputs.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RunTable {
    /// Crank revolutions (give this or `end_time`).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub revolutions: Option<f64>,
    #[serde(rename = "end_time", skip_serializing_if = "Option::is_none")]
    pub end_time_s: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub coupling: Option<CouplingName>,
    /// Linearized: relative tolerance on the force predicted over a step.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub rtol: Option<f64>,
    /// Linearized: absolute tolerance on that force [N].
    #[serde(rename = "atol", skip_serializing_if = "Option::is_none")]
    pub atol_n: Option<f64>,
    #[serde(rename = "initial_step", skip_serializing_if = "Option::is_none")]
    pub initial_step_s: Option<f64>,
    #[serde(rename = "min_step", skip_serializing_if = "Option::is_none")]
    pub min_step_s: Option<f64>,
    #[serde(rename = "max_step", skip_serializing_if = "Option::is_none")]
    pub max_step_s: Option<f64>,
    /// Zoh: the communication step [s].
    #[serde(rename = "step", skip_serializing_if = "Option::is_none")]
    pub step_s: Option<f64>,
    /// Zoh: run at a `step` above the hold's stability limit anyway (with a warning), e.g. to
    /// compare with another fixed-step master at its step.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub allow_unstable_step: Option<bool>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub samples_per_revolution: Option<i64>,
    /// Extra time-series columns.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub outputs: Option<Vec<OutputName>>,
    /// The FMUs (relative paths from the current directory).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub bearing_fmu: Option<PathBuf>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub crank_fmu: Option<PathBuf>,
}

macro_rules! item_names {
    ($(#[$meta:meta])* $name:ident { $($variant:ident = $text:literal),+ $(,)? }) => {
        $(#[$meta])*
        #[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
        pub enum $name {
            $(#[serde(rename = $text)] $variant),+
        }

        impl $name {
            /// The item's name, as in the FMU's modelDescription.xml.
            pub fn item(self) -> &'static str {
                match self {
                    $($name::$variant => $text),+
                }
            }
        }
    };
}

item_names!(
    /// `bearing.model`
    FilmModelName {
        Sommerfeld = "sommerfeld",
        Gumbel = "gumbel",
        Dynamic = "dynamic",
        Finite = "finite",
    }
);
item_names!(
    /// `bearing.quadrature`
    QuadratureName { Exact = "exact", Rectangle = "rectangle" }
);
item_names!(
    /// `bearing.cavitation`
    CavitationName {
        Reynolds = "reynolds",
        Clip = "clip",
        MassConserving = "mass_conserving",
    }
);
item_names!(
    /// `bearing.mesh`
    MeshName { Adaptive = "adaptive", Uniform = "uniform", Paper = "paper" }
);
item_names!(
    /// `bearing.supply`
    SupplyName {
        None = "none",
        MaxFilmLine = "max_film_line",
        AxialGrooves = "axial_grooves",
    }
);
item_names!(
    /// `mechanism.gravity_direction`
    GravityName { AlongX = "along_x", MinusY = "minus_y", Off = "off" }
);
item_names!(
    /// `mechanism.drive`
    DriveName { Free = "free", ConstantSpeed = "constant_speed" }
);
item_names!(
    /// `run.coupling`
    CouplingName {
        Linearized = "linearized",
        Zoh = "zoh",
        Monolithic = "monolithic",
    }
);
item_names!(
    /// `run.outputs`: extra columns (K_xx … K_yy, C_xx … C_yy)
    OutputName { K = "K", C = "C" }
);
