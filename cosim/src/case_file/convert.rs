//! From a typed case file to a [`Case`], checking every range and combination with the same
//! rules the FMUs apply at initialization (the physics' own validators where they exist), so
//! that nothing the FMUs would refuse starts to run.

use std::f64::consts::TAU;

use lubejoint::mechanism::{CrankDrive, GravityDirection};
use lubejoint::physics::{
    BearingGeometry, Cavitation, FilmError, FiniteMesh, FiniteOptions, Quadrature, Supply,
};

use super::check::CaseError;
use super::schema::*;
use crate::master::Coupling;
use crate::study::{Case, CaseCoupling, ModelChoice};

/// The FMU's limit on `quadrature_points` (one pass over them per evaluation).
const MAX_QUADRATURE_POINTS: i64 = 100_000;
/// More samples per revolution than any plot needs, and a bound on the memory of a long run.
const MAX_SAMPLES_PER_REVOLUTION: i64 = 100_000;

fn finite_positive(key: &str, value: f64) -> Result<f64, CaseError> {
    if value.is_finite() && value > 0.0 {
        Ok(value)
    } else {
        Err(CaseError::range(key, value, "must be finite and > 0"))
    }
}

fn count(key: &str, value: i64, min: i64, max: i64) -> Result<usize, CaseError> {
    if (min..=max).contains(&value) {
        Ok(value as usize)
    } else if max == i64::MAX {
        Err(CaseError::range(key, value, format!("must be >= {min}")))
    } else {
        Err(CaseError::range(
            key,
            value,
            format!("must be in {min}..={max}"),
        ))
    }
}

/// A physics validation error as a case-file one: the physics names its parameters as the
/// FMU does.
fn film_error(table: &str, error: FilmError) -> CaseError {
    match error {
        FilmError::InvalidParameter {
            name,
            value,
            reason,
        } => CaseError::range(&format!("{table}.{name}"), value, reason),
        other => CaseError::Combination(format!("{table}: {other}")),
    }
}

impl CaseFile {
    /// The case this file describes, after checking every value.
    pub fn to_case(&self) -> Result<Case, CaseError> {
        let mut case = Case::paper(ModelChoice::Dynamic, 0.5);
        self.bearing.apply(&mut case)?;
        self.mechanism.apply(&mut case)?;
        self.run.apply(&mut case)?;
        Ok(case)
    }
}

impl BearingTable {
    fn apply(&self, case: &mut Case) -> Result<(), CaseError> {
        let b = self;
        case.model = match b.model.unwrap_or(FilmModelName::Dynamic) {
            FilmModelName::Sommerfeld => ModelChoice::Sommerfeld,
            FilmModelName::Gumbel => ModelChoice::Gumbel,
            FilmModelName::Dynamic => ModelChoice::Dynamic,
            FilmModelName::Finite => ModelChoice::Finite,
        };
        let paper = case.geometry;
        case.geometry = BearingGeometry {
            diameter_m: b.diameter_m.unwrap_or(paper.diameter_m),
            length_m: b.length_m.unwrap_or(paper.length_m),
            clearance_m: b.clearance_m.unwrap_or(paper.clearance_m),
            viscosity_pa_s: b.viscosity_pa_s.unwrap_or(paper.viscosity_pa_s),
        };
        let g = case.geometry;
        let radius_m = g.radius_m();
        let sizes_valid = [g.diameter_m, g.clearance_m]
            .iter()
            .all(|v| v.is_finite() && *v > 0.0);
        if sizes_valid && g.clearance_m >= radius_m {
            return Err(CaseError::range(
                "bearing.c",
                case.geometry.clearance_m,
                format!("must be smaller than the journal radius D/2 = {radius_m}"),
            ));
        }
        case.geometry
            .validate()
            .map_err(|e| film_error("bearing", e))?;
        let points = count(
            "bearing.quadrature_points",
            b.quadrature_points.unwrap_or(100),
            1,
            MAX_QUADRATURE_POINTS,
        )?;
        case.quadrature = match b.quadrature.unwrap_or(QuadratureName::Exact) {
            QuadratureName::Exact => Quadrature::Exact,
            QuadratureName::Rectangle => Quadrature::Rectangle { points },
        };
        let defaults = FiniteOptions::default();
        let n_theta = count("bearing.n_theta", b.n_theta.unwrap_or(30), 4, i64::MAX)?;
        let n_z = count("bearing.n_z", b.n_z.unwrap_or(30), 4, i64::MAX)?;
        let pressure_pa = b.supply_pressure_pa.unwrap_or(0.0);
        // Every supply key is checked as the grooves would use it, whichever supply is chosen
        // (as the FMU does), so a bad value never lies dormant.
        let grooves = Supply::AxialGrooves {
            pressure_pa,
            count: count("bearing.groove_count", b.groove_count.unwrap_or(2), 1, 8)?,
            angle_rad: b.groove_angle_rad.unwrap_or(0.0),
            width_rad: b.groove_width_rad.unwrap_or(20f64.to_radians()),
        };
        let supply = match b.supply.unwrap_or(SupplyName::None) {
            SupplyName::None => Supply::None,
            SupplyName::MaxFilmLine => Supply::MaxFilmLine { pressure_pa },
            SupplyName::AxialGrooves => grooves,
        };
        let cavitation = b.cavitation.unwrap_or(CavitationName::Reynolds);
        case.finite = FiniteOptions {
            n_theta,
            n_z,
            cavitation: match cavitation {
                CavitationName::Clip => Cavitation::Clip,
                CavitationName::Reynolds => Cavitation::Reynolds,
                CavitationName::MassConserving => Cavitation::MassConserving,
            },
            mesh: match b.mesh.unwrap_or(MeshName::Adaptive) {
                MeshName::Adaptive => FiniteMesh::Adaptive,
                MeshName::Uniform => FiniteMesh::Uniform,
                MeshName::Paper => FiniteMesh::Paper,
            },
            accuracy: b.accuracy.unwrap_or(defaults.accuracy),
            supply,
            ..defaults
        };
        for options in [
            FiniteOptions {
                supply: grooves,
                ..case.finite
            },
            case.finite,
        ] {
            options.validate().map_err(|e| film_error("bearing", e))?;
        }
        if let Some(p) = b.ambient_pressure_pa {
            case.finite.ambient_pressure_pa = p;
        }
        if let Some(fill) = b.initial_fill {
            case.finite.initial_fill = fill;
        }
        case.finite
            .validate()
            .map_err(|e| film_error("bearing", e))?;
        // Every finite film holds its ends at ambient_pressure; the short-bearing closed forms
        // hold them at the cavitation pressure (the FMU refuses the combination too).
        let ambient_pa = case.finite.ambient_pressure_pa;
        if ambient_pa != 0.0 && case.model != ModelChoice::Finite {
            return Err(CaseError::range(
                "bearing.ambient_pressure",
                ambient_pa,
                "other than 0 needs model = finite (the short-bearing models hold the ends at \
                 the cavitation pressure)",
            ));
        }
        Ok(())
    }
}

impl MechanismTable {
    fn apply(&self, case: &mut Case) -> Result<(), CaseError> {
        let m = &mut case.mechanism;
        let set = |target: &mut f64, value: Option<f64>| {
            if let Some(v) = value {
                *target = v;
            }
        };
        set(&mut m.crank_length_m, self.crank_length_m);
        set(&mut m.rod_length_m, self.rod_length_m);
        set(&mut m.rod_com_distance_m, self.rod_com_m);
        set(&mut m.crank_inertia_kg_m2, self.crank_inertia_kg_m2);
        set(&mut m.rod_inertia_kg_m2, self.rod_inertia_kg_m2);
        set(&mut m.crank_mass_kg, self.crank_mass_kg);
        set(&mut m.rod_mass_kg, self.rod_mass_kg);
        set(&mut m.slider_mass_kg, self.slider_mass_kg);
        set(&mut m.gravity_m_s2, self.gravity_m_s2);
        if let Some(direction) = self.gravity_direction {
            m.gravity_direction = match direction {
                GravityName::AlongX => GravityDirection::AlongX,
                GravityName::MinusY => GravityDirection::MinusY,
                GravityName::Off => GravityDirection::Off,
            };
        }
        let speed = self
            .crank_speed_0_rad_s
            .unwrap_or(m.drive.initial_speed_rad_s());
        m.drive = match self.drive.unwrap_or(DriveName::Free) {
            DriveName::Free => CrankDrive::Free {
                initial_speed_rad_s: speed,
            },
            DriveName::ConstantSpeed => CrankDrive::ConstantSpeed { speed_rad_s: speed },
        };
        m.validate().map_err(|e| {
            let key = e.variable_name();
            CaseError::range(&format!("mechanism.{key}"), e.value, e.reason)
        })?;
        // The output is sampled by crank angle, so the crank must turn.
        if speed == 0.0 {
            return Err(CaseError::range(
                "mechanism.crank_speed_0",
                speed,
                "must be nonzero (negative: clockwise)",
            ));
        }
        let tolerance = self.tolerance.unwrap_or(case.integrator_rtol);
        if !(tolerance > 0.0 && tolerance < 1.0) {
            return Err(CaseError::range(
                "mechanism.tolerance",
                tolerance,
                "must be in (0, 1)",
            ));
        }
        case.integrator_rtol = tolerance;
        Ok(())
    }
}

impl RunTable {
    fn apply(&self, case: &mut Case) -> Result<(), CaseError> {
        match (self.revolutions, self.end_time_s) {
            (Some(_), Some(_)) => {
                return Err(CaseError::Combination(
                    "run.revolutions and run.end_time are both given: give exactly one".into(),
                ))
            }
            (None, None) => {
                return Err(CaseError::Combination(
                    "neither run.revolutions nor run.end_time is given: give exactly one".into(),
                ))
            }
            (Some(revolutions), None) => {
                case.revolutions = finite_positive("run.revolutions", revolutions)?;
                case.end_time_s = None;
            }
            (None, Some(end)) => {
                case.end_time_s = Some(finite_positive("run.end_time", end)?);
                // The revolutions the run would make at its initial speed, for the windows
                // of the summary and the figures.
                case.revolutions = end * case.mechanism.drive.initial_speed_rad_s().abs() / TAU;
            }
        }
        let coupling = self.coupling.unwrap_or(CouplingName::Linearized);
        let only = |key: &str, given: bool, coupling_name: &str| {
            if given {
                Err(CaseError::Combination(format!(
                    "run.{key} applies to coupling = \"{coupling_name}\" only, and this case's \
                     coupling is \"{}\"",
                    coupling.item()
                )))
            } else {
                Ok(())
            }
        };
        let linearized_keys = [
            ("rtol", self.rtol.is_some()),
            ("atol", self.atol_n.is_some()),
            ("initial_step", self.initial_step_s.is_some()),
            ("min_step", self.min_step_s.is_some()),
            ("max_step", self.max_step_s.is_some()),
        ];
        case.coupling = match coupling {
            CouplingName::Linearized => {
                only("step", self.step_s.is_some(), "zoh")?;
                only(
                    "allow_unstable_step",
                    self.allow_unstable_step.is_some(),
                    "zoh",
                )?;
                let Coupling::Linearized {
                    rtol,
                    atol_n,
                    initial_step_s,
                    min_step_s,
                    max_step_s,
                } = Coupling::linearized_for(
                    case.model == ModelChoice::Finite
                        && case.finite.cavitation == Cavitation::MassConserving,
                )
                else {
                    unreachable!("the default linearized coupling")
                };
                let rtol = self.rtol.unwrap_or(rtol);
                if !(rtol > 0.0 && rtol < 1.0) {
                    return Err(CaseError::range("run.rtol", rtol, "must be in (0, 1)"));
                }
                let atol_n = self.atol_n.unwrap_or(atol_n);
                if !(atol_n.is_finite() && atol_n >= 0.0) {
                    return Err(CaseError::range(
                        "run.atol",
                        atol_n,
                        "must be finite and >= 0",
                    ));
                }
                let min_step_s =
                    finite_positive("run.min_step", self.min_step_s.unwrap_or(min_step_s))?;
                let max_step_s =
                    finite_positive("run.max_step", self.max_step_s.unwrap_or(max_step_s))?;
                let initial_step_s = finite_positive(
                    "run.initial_step",
                    self.initial_step_s.unwrap_or(initial_step_s),
                )?;
                if min_step_s > max_step_s {
                    return Err(CaseError::range(
                        "run.min_step",
                        min_step_s,
                        format!("must be <= run.max_step = {max_step_s}"),
                    ));
                }
                if !(min_step_s..=max_step_s).contains(&initial_step_s) {
                    return Err(CaseError::range(
                        "run.initial_step",
                        initial_step_s,
                        format!("must be in [run.min_step, run.max_step] = [{min_step_s}, {max_step_s}]"),
                    ));
                }
                CaseCoupling::Fmi(Coupling::Linearized {
                    rtol,
                    atol_n,
                    initial_step_s,
                    min_step_s,
                    max_step_s,
                })
            }
            CouplingName::Zoh => {
                for (key, given) in linearized_keys {
                    only(key, given, "linearized")?;
                }
                let step_s = finite_positive("run.step", self.step_s.unwrap_or(1e-7))?;
                let steps = case.end_time_s() / step_s;
                if steps > 1e10 {
                    return Err(CaseError::range(
                        "run.step",
                        step_s,
                        format!(
                            "gives {steps:.1e} steps over {:.3e} s: at most 1e10",
                            case.end_time_s()
                        ),
                    ));
                }
                CaseCoupling::Fmi(Coupling::ZeroOrderHold { step_s })
            }
            CouplingName::Monolithic => {
                only("step", self.step_s.is_some(), "zoh")?;
                only(
                    "allow_unstable_step",
                    self.allow_unstable_step.is_some(),
                    "zoh",
                )?;
                for (key, given) in linearized_keys {
                    only(key, given, "linearized")?;
                }
                let speed = case.mechanism.drive.initial_speed_rad_s();
                if speed < 0.0 {
                    return Err(CaseError::range(
                        "mechanism.crank_speed_0",
                        speed,
                        "must be > 0 with coupling = \"monolithic\" (the library's simulation \
                         samples a crank turning counter-clockwise)",
                    ));
                }
                CaseCoupling::Monolithic
            }
        };
        case.points_per_revolution = count(
            "run.samples_per_revolution",
            self.samples_per_revolution.unwrap_or(360),
            1,
            MAX_SAMPLES_PER_REVOLUTION,
        )?;
        let outputs = self.outputs.as_deref().unwrap_or_default();
        case.output_stiffness = outputs.contains(&OutputName::K);
        case.output_damping = outputs.contains(&OutputName::C);
        if let Some(path) = &self.bearing_fmu {
            case.bearing_fmu = path.clone();
        }
        if let Some(path) = &self.crank_fmu {
            case.crank_fmu = path.clone();
        }
        Ok(())
    }
}
