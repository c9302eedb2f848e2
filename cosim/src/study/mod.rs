//! The paper's study: cases, the global error of its Eq. 26, tables, figures and the report.

pub mod bench;
mod case;
pub mod errors;
pub mod fidelity;
pub mod paper;
pub mod plots;
pub mod pressure_map;
mod reproduce;
pub mod summary;
pub mod zoh_stability;

pub use reproduce::{reproduce, StudyOptions};

pub use case::{Case, CaseCoupling, CaseResult, ModelChoice, PIN_FEED};

use std::time::Instant;

use crate::master::{self, MasterError};

/// `field` as a CSV field: quoted (its quotes doubled) when it holds a comma or a quote (the
/// labels of the fed cases do).
pub(crate) fn csv_field(field: &str) -> String {
    if field.contains([',', '"']) {
        format!("\"{}\"", field.replace('"', "\"\""))
    } else {
        field.to_string()
    }
}

/// The bearing of `case` for [`master::operating_points`]: its FMU and the parameters a run sets.
pub fn operating_point_setup(case: &Case) -> master::OperatingPointSetup {
    master::OperatingPointSetup {
        bearing_fmu: case.bearing_fmu.clone(),
        bearing_parameters: case
            .cosimulation_setup(master::Coupling::linearized_default())
            .bearing_parameters,
    }
}

/// Runs one case through the FMUs or monolithically; `progress` gets the simulated time [s].
pub fn run_case(case: &Case, progress: &mut dyn FnMut(f64)) -> Result<CaseResult, MasterError> {
    let start = Instant::now();
    match case.coupling {
        CaseCoupling::Fmi(coupling) => {
            let result = master::run(&case.cosimulation_setup(coupling), progress)?;
            Ok(CaseResult {
                samples: result.samples,
                steps: result.stats.accepted_steps,
                force_evaluations: result.stats.force_evaluations,
                force_reversals: Some(result.stats.force_reversals),
                wall_s: start.elapsed().as_secs_f64(),
            })
        }
        CaseCoupling::Monolithic => monolithic::run(case, progress, start),
    }
}

mod monolithic {
    use super::*;
    use crate::master::EngineeringOutputs;
    use lubejoint::mechanism::{
        simulate, End, EvalError, Sampling, SimulationError, SimulationOptions, Tolerances,
    };
    use lubejoint::physics::{Film, FilmError, FilmModel, Kinematics};
    use nalgebra::Vector2;

    const MONOLITHIC_ADVICE: &str = "it did so with the integrator's smallest step (the film \
         cannot carry this load, or its mesh is too coarse for a film this thin)";

    /// The same case as one ODE with the film model inside (no FMI): the coupling reference.
    pub fn run(
        case: &Case,
        progress: &mut dyn FnMut(f64),
        start: Instant,
    ) -> Result<CaseResult, MasterError> {
        let geometry = case.geometry;
        let invalid = |e: &dyn std::fmt::Display| MasterError::Protocol(e.to_string());
        let mut film = Film::new(geometry, &case.film_spec()).map_err(|e| invalid(&e))?;
        let options = SimulationOptions {
            end: match case.end_time_s {
                Some(t_end_s) => End::Time { t_end_s },
                None => End::Revolutions {
                    count: case.revolutions,
                },
            },
            sampling: Sampling::CrankAngle {
                points_per_revolution: case.points_per_revolution,
            },
            // The SliderCrank FMU's tolerances, so that the monolithic reference integrates
            // the same equations to the same accuracy as the co-simulated mechanism.
            tolerances: Tolerances::for_joint(
                case.integrator_rtol,
                geometry.clearance_m,
                case.mechanism.drive.initial_speed_rad_s(),
            ),
        };
        let series =
            simulate(&mut film, &case.mechanism, &options).map_err(|error| match error {
                // The journal reached the clearance: the same failure as through the FMUs, so that
                // the study and the bench treat a collapse alike whatever the coupling.
                SimulationError::StepTooSmall {
                    t_s,
                    state,
                    last: Some(EvalError::Film(FilmError::FilmCollapse { .. })),
                    ..
                } => MasterError::FilmCollapse {
                    t_s,
                    e_m: state.e_m,
                    v_m_s: state.v_m_s,
                    advice: MONOLITHIC_ADVICE,
                },
                other => invalid(&other),
            })?;
        progress(case.end_time_s());
        // The engineering outputs at each sample, from the same film model at the recorded
        // state (the monolithic run integrates the force only).
        let samples = (0..series.len())
            .map(|i| -> Result<master::CommunicationPoint, MasterError> {
                let kinematics = Kinematics::new(
                    [series.e_x_m[i], series.e_y_m[i]],
                    [series.v_x_m_s[i], series.v_y_m_s[i]],
                    series.rod_angle_dot_rad_s[i],
                );
                let (output, coefficients) = film
                    .evaluate_linearized(&kinematics)
                    .map_err(|e| invalid(&e))?;
                Ok(master::CommunicationPoint {
                    t_s: series.t_s[i],
                    q_rad: series.q_rad[i],
                    q_dot_rad_s: series.q_dot_rad_s[i],
                    e_m: Vector2::new(series.e_x_m[i], series.e_y_m[i]),
                    v_m_s: Vector2::new(series.v_x_m_s[i], series.v_y_m_s[i]),
                    omega_rad_s: series.rod_angle_dot_rad_s[i],
                    force_n: Vector2::new(series.f_x_n[i], series.f_y_n[i]),
                    eps: series.eps[i],
                    h_min_m: series.h_min_m[i],
                    film: EngineeringOutputs {
                        p_max_pa: output.p_max_pa,
                        p_max_angle_rad: Some(
                            output.p_max_angle_rad.rem_euclid(std::f64::consts::TAU),
                        ),
                        friction_torque_n_m: output.friction_torque_n_m,
                        power_loss_w: output.power_loss_w,
                        side_flow_m3_s: output.side_flow_m3_s,
                        supply_flow_m3_s: output.supply_flow_m3_s,
                        film_volume_m3: None,
                        cavitated_area_fraction: None,
                        stiffness_n_m: coefficients.stiffness_n_m,
                        damping_n_s_m: coefficients.damping_n_s_m,
                    },
                })
            })
            .collect::<Result<Vec<_>, _>>()?;
        Ok(CaseResult {
            samples,
            steps: series.stats.accepted_steps as usize,
            force_evaluations: series.stats.force_evaluations as usize,
            force_reversals: None,
            wall_s: start.elapsed().as_secs_f64(),
        })
    }
}

#[cfg(test)]
mod tests {
    use super::csv_field;

    #[test]
    fn csv_fields_with_commas_or_quotes_are_quoted() {
        assert_eq!(csv_field("dynamic"), "dynamic");
        assert_eq!(csv_field("a, b"), "\"a, b\"");
        assert_eq!(csv_field("say \"x\""), "\"say \"\"x\"\"\"");
    }
}
