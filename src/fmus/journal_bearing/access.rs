//! The FMI side of JournalBearing: variable access, initialization, step, derivatives.

use super::variables::*;
use super::{Evaluation, Failure, JournalBearing};
use crate::fmi2::{Access, CoSimModel, Experiment, ModelInfo, StepError, ValueRef};
use crate::physics::{Film, FilmError, FilmModel};

impl CoSimModel for JournalBearing {
    const INFO: &'static ModelInfo = &INFO;

    /// A request that includes K or C is served by one linearised evaluation, F included;
    /// reading F first would otherwise cost a second, plain solve of the film.
    fn prepare_get(&mut self, access: Access, vrs: &[ValueRef]) {
        if access == Access::Real && vrs.iter().any(|vr| (K_XX..=C_YY).contains(vr)) {
            // A failure is cached and reported by the reads that follow.
            let _ = self.linearized();
        }
    }

    fn take_warning(&mut self) -> Option<String> {
        self.warning.take()
    }

    fn get_real(&mut self, vr: ValueRef) -> Result<f64, String> {
        let p = &self.parameters;
        let value = match vr {
            D => p.diameter_m,
            L => p.length_m,
            C => p.clearance_m,
            MU => p.viscosity_pa_s,
            ACCURACY => p.accuracy,
            SUPPLY_PRESSURE => p.supply_pressure_pa,
            GROOVE_ANGLE => p.groove_angle_rad,
            GROOVE_WIDTH => p.groove_width_rad,
            AMBIENT_PRESSURE => p.ambient_pressure_pa,
            INITIAL_FILL => p.initial_fill,
            E_X => self.e_m[0],
            E_Y => self.e_m[1],
            V_X => self.v_m_s[0],
            V_Y => self.v_m_s[1],
            OMEGA => self.omega_rad_s,
            K_XX | K_XY | K_YX | K_YY | C_XX | C_XY | C_YX | C_YY => {
                let (_, coefficients) = self.linearized().map_err(Failure::message)?;
                let (k, c) = (coefficients.stiffness_n_m, coefficients.damping_n_s_m);
                match vr {
                    K_XX => k[(0, 0)],
                    K_XY => k[(0, 1)],
                    K_YX => k[(1, 0)],
                    K_YY => k[(1, 1)],
                    C_XX => c[(0, 0)],
                    C_XY => c[(0, 1)],
                    C_YX => c[(1, 0)],
                    _ => c[(1, 1)],
                }
            }
            _ => {
                let output = self.output().map_err(Failure::message)?;
                match vr {
                    F_X => output.force_n.x,
                    F_Y => output.force_n.y,
                    EPS => output.eps,
                    H_MIN => output.h_min_m,
                    P_MAX => output.p_max_pa,
                    THETA_1 => output.theta_1_rad,
                    THETA_2 => output.theta_2_rad,
                    FRICTION_TORQUE => output.friction_torque_n_m,
                    POWER_LOSS => output.power_loss_w,
                    SIDE_FLOW => output.side_flow_m3_s,
                    SUPPLY_FLOW => output.supply_flow_m3_s,
                    FILM_VOLUME => output.film_volume_m3,
                    CAVITATED_AREA_FRACTION => output.cavitated_area_fraction,
                    P_MAX_ANGLE => output.p_max_angle_rad,
                    _ => return Err(format!("no real variable has value reference {vr}")),
                }
            }
        };
        Ok(value)
    }

    fn set_real(&mut self, vr: ValueRef, value: f64) -> Result<(), String> {
        let p = &mut self.parameters;
        let slot = match vr {
            D => &mut p.diameter_m,
            L => &mut p.length_m,
            C => &mut p.clearance_m,
            MU => &mut p.viscosity_pa_s,
            ACCURACY => &mut p.accuracy,
            SUPPLY_PRESSURE => &mut p.supply_pressure_pa,
            GROOVE_ANGLE => &mut p.groove_angle_rad,
            GROOVE_WIDTH => &mut p.groove_width_rad,
            AMBIENT_PRESSURE => &mut p.ambient_pressure_pa,
            INITIAL_FILL => &mut p.initial_fill,
            E_X => &mut self.e_m[0],
            E_Y => &mut self.e_m[1],
            V_X => &mut self.v_m_s[0],
            V_Y => &mut self.v_m_s[1],
            OMEGA => &mut self.omega_rad_s,
            _ => return Err(format!("real value reference {vr} cannot be set")),
        };
        // Masters set every input at every step; an unchanged value (e.g. after
        // fmi2SetFMUstate, which restores inputs and the evaluation together) keeps the cached
        // evaluation, which for the Finite model is a whole Reynolds solve.
        if slot.to_bits() != value.to_bits() {
            *slot = value;
            self.invalidate(vr);
        }
        Ok(())
    }

    fn get_integer(&mut self, vr: ValueRef) -> Result<i32, String> {
        let p = &self.parameters;
        Ok(match vr {
            MODEL => p.model,
            QUADRATURE => p.quadrature,
            QUADRATURE_POINTS => p.quadrature_points,
            N_THETA => p.n_theta,
            N_Z => p.n_z,
            CAVITATION => p.cavitation,
            MESH => p.mesh,
            SUPPLY => p.supply,
            GROOVE_COUNT => p.groove_count,
            _ => return Err(format!("no integer variable has value reference {vr}")),
        })
    }

    fn set_integer(&mut self, vr: ValueRef, value: i32) -> Result<(), String> {
        let p = &mut self.parameters;
        let slot = match vr {
            MODEL => &mut p.model,
            QUADRATURE => &mut p.quadrature,
            QUADRATURE_POINTS => &mut p.quadrature_points,
            N_THETA => &mut p.n_theta,
            N_Z => &mut p.n_z,
            CAVITATION => &mut p.cavitation,
            MESH => &mut p.mesh,
            SUPPLY => &mut p.supply,
            GROOVE_COUNT => &mut p.groove_count,
            _ => return Err(format!("integer value reference {vr} cannot be set")),
        };
        *slot = value;
        self.invalidate(vr);
        Ok(())
    }

    /// Builds the film model, which validates every parameter. The initial inputs are the
    /// first accepted point.
    fn exit_initialization(&mut self, _: &Experiment) -> Result<(), String> {
        self.accepted = self.inputs();
        self.film().map(|_| ()).map_err(Failure::message)
    }

    /// A deserialized film must be the one the parameters build (the finite model's warm
    /// start is checked by the model itself).
    fn validate_state(&self) -> Result<(), String> {
        let Some(film) = &self.film else {
            return Ok(());
        };
        let spec = self.parameters.spec().map_err(|e| e.to_string())?;
        let fresh = Film::new(self.parameters.geometry(), &spec).map_err(|e| e.to_string())?;
        if film.same_model(&fresh) {
            Ok(())
        } else {
            Err("its film model differs from the one its parameters give".into())
        }
    }

    /// Algebraic options: nothing to integrate; evaluating at the step's inputs reports a
    /// film collapse or a bad input here, as fmi2Discard, rather than at the next read.
    /// `mass_conserving`: the film content is advanced over the step from the inputs set
    /// before the call (those at `time_s`); the outputs read afterwards are those of the new
    /// content with whatever inputs are set then. Either way a discarded step leaves the
    /// inputs, the film content and so the outputs at the last accepted point.
    fn do_step(&mut self, _time_s: f64, step_s: f64) -> Result<(), StepError> {
        let stateful = match self.film() {
            Ok(film) => film.has_film_state(),
            Err(failure) => return Err(StepError::Error(failure.message())),
        };
        let result = if stateful {
            self.advance_film(step_s)
        } else {
            self.output().map(|_| ())
        };
        match result {
            Ok(()) => {
                self.accepted = self.inputs();
                Ok(())
            }
            Err(Failure::Film(message)) => {
                self.return_to_accepted();
                Err(StepError::Discard(format!(
                    "{message}; the inputs, the film and the outputs stay those of the last \
                     accepted point"
                )))
            }
            Err(Failure::Parameter(error)) => Err(StepError::Error(error.to_string())),
        }
    }

    /// Every output/input pair: exact or a central difference quotient (derivatives.rs).
    fn directional_derivative(
        &mut self,
        unknowns: &[ValueRef],
        knowns: &[ValueRef],
        seed: &[f64],
        out: &mut [f64],
    ) -> Result<(), String> {
        let dx = super::derivatives::input_change(knowns, seed)?;
        self.directional(unknowns, &dx, out)
    }
}

impl JournalBearing {
    /// Moves the film content over `step_s` from the current inputs. On failure the content
    /// is the one before the step (`FilmModel::advance` commits a step only when it succeeds),
    /// so the outputs cached for it still hold.
    fn advance_film(&mut self, step_s: f64) -> Result<(), Failure> {
        let kinematics = self.kinematics();
        let film = self.film()?;
        kinematics
            .validate(film.geometry())
            .and_then(|_| film.advance(&kinematics, step_s))
            .map_err(|error| match error {
                FilmError::InvalidParameter { .. } => {
                    Failure::Parameter(super::parameter_error(error))
                }
                other => Failure::Film(other.to_string()),
            })?;
        // The cached outputs were those of the old content.
        self.evaluation = Evaluation::Stale;
        Ok(())
    }

    /// A parameter change rebuilds the film; an input change only re-evaluates it.
    fn invalidate(&mut self, vr: ValueRef) {
        if !INPUTS.contains(&vr) {
            self.film = None;
        }
        self.evaluation = Evaluation::Stale;
    }
}
