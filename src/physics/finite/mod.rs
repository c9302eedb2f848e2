//! The Finite model: a finite-volume solution of the full 2-D Reynolds equation
//! (docs/theory.md section 2.3; paper Section 2.4).
//!
//! * mesh.rs: θ cells fixed to the line of centres (optionally graded toward h_min), z cells
//!   folded about the mid-plane (the solution is even in z).
//! * assemble.rs: the conservative discrete operator A p = b and the force weights.
//! * modes.rs: the axial eigenmodes that make the operator separable.
//! * separable.rs: the direct solver (a θ chain per axial mode, and a small capacitance system
//!   for the cavitated cells of partly cavitated columns).
//! * complementarity.rs: Clip (linear solve, then p⁺) and Reynolds (p ≥ 0, A p − b ≥ 0,
//!   p·(A p − b) = 0 by a primal–dual active-set method, warm-started).
//! * sensitivity.rs: K, C and ∂F/∂ω from the discrete solution.
//! * field.rs: derived outputs and the pressure field.
//! * supply.rs: the oil supply as prescribed cells and cut links of the θ mesh.
//! * flows.rs: side leakage and supply flow from the operator's face fluxes.

mod assemble;
mod complementarity;
mod content;
#[cfg(test)]
mod envelope;
mod field;
mod flows;
mod layout;
mod mesh;
mod modes;
mod sensitivity;
mod separable;
mod supply;

pub use field::PressureField;

use super::{
    BearingGeometry, Cavitation, FilmCoefficients, FilmError, FilmModel, FilmOutput, FiniteOptions,
    Kinematics, Supply, MAX_ACCURACY, MIN_ACCURACY,
};
use assemble::{Columns, Direction, Frame};
use complementarity::Workspace;
use content::FilmContent;
use field::Direction2;
use layout::Layout;
use mesh::{AxialMesh, ThetaMesh};
use modes::AxialModes;
use nalgebra::{Matrix2, Vector2};
use serde::{Deserialize, Serialize};

/// Below this ε the tangential stiffness leaves out the term from the mesh turning with e:
/// that term is a discretisation effect divided by |e| and would grow without bound as e → 0.
pub(crate) const EPS_MESH_FOLLOWS: f64 = 1e-9;

/// Largest mesh accepted: the solver stores about n_theta · m² doubles (m = ⌈n_z/2⌉).
const MAX_STORAGE: usize = 100_000_000;
/// Largest ⌈n_z/2⌉ accepted.
const MAX_FOLDED_AXIAL: usize = 1024;

/// The FVM film model. Keeps the last pressure field and cavitated set as a warm start.
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(try_from = "FiniteState", into = "FiniteState")]
pub struct Finite {
    geometry: BearingGeometry,
    options: FiniteOptions,
    /// Line of centres of the last solution; None before the first or after a failure.
    last: Option<Direction2>,
    /// Linear solves (factorisations) the last evaluation needed.
    last_solves: usize,
    /// Whether the stored cavitated set is a warm start (false before the first success,
    /// after a failure or a reset).
    warm: bool,
    /// `MassConserving`: the film content (None: `initial_fill` everywhere, taken at the
    /// first kinematics the model sees).
    content: Option<FilmContent>,
    /// Meshes, warm start and buffers, boxed so that a `Film` stays small.
    inner: Box<Inner>,
}

#[derive(Debug, Clone)]
struct Inner {
    layout: Layout,
    theta: ThetaMesh,
    axial: AxialMesh,
    modes: AxialModes,
    /// Folded pressure of the last solution [Pa] (cell order k·m + j).
    pressure: Vec<f64>,
    /// Cavitated flags of the last solution (the warm start of the next).
    cavitated: Vec<bool>,
    coef: Columns,
    /// Clip: the unclipped linear solution.
    linear: Vec<f64>,
    ws: Workspace,
    adjoint: sensitivity::Adjoint,
    /// The supply arcs and where they fall on the mesh, for the last solve.
    arcs: supply::Arcs,
    supply: supply::Layout,
}

/// What a serialised Finite model holds: inputs and the warm start, not the scratch buffers.
#[derive(Serialize, Deserialize)]
struct FiniteState {
    geometry: BearingGeometry,
    options: FiniteOptions,
    pressure_pa: Vec<f64>,
    cavitated: Vec<bool>,
    last: Option<Direction2>,
    /// `MassConserving` only; checked on restore (a damaged content is refused).
    film: Option<FilmContent>,
}

impl TryFrom<FiniteState> for Finite {
    type Error = FilmError;
    fn try_from(state: FiniteState) -> Result<Self, FilmError> {
        let mut model = Finite::new(state.geometry, state.options)?;
        if let Some(film) = &state.film {
            if !model.has_film_state() {
                return Err(FilmError::InvalidState {
                    reason: "a film content for a model without one (cavitation is not \
                             mass_conserving)"
                        .to_string(),
                });
            }
            let layout = model.inner.layout;
            film.check(
                layout.n_theta,
                layout.n_z.div_ceil(2),
                model.geometry.clearance_m,
            )?;
        }
        model.content = state.film;
        // A bad warm start is only a slower first solve: it is dropped, not refused.
        if state.pressure_pa.len() == model.inner.pressure.len()
            && state.cavitated.len() == model.inner.cavitated.len()
            && state.pressure_pa.iter().all(|p| p.is_finite())
        {
            model.inner.pressure = state.pressure_pa;
            model.inner.cavitated = state.cavitated;
            model.last = state.last;
            model.warm = state.last.is_some();
        }
        Ok(model)
    }
}

impl From<Finite> for FiniteState {
    fn from(model: Finite) -> Self {
        Self {
            geometry: model.geometry,
            options: model.options,
            pressure_pa: model.inner.pressure,
            cavitated: model.inner.cavitated,
            last: model.last,
            film: model.content,
        }
    }
}

fn invalid(name: &'static str, value: f64, reason: &'static str) -> FilmError {
    FilmError::InvalidParameter {
        name,
        value,
        reason,
    }
}

impl FiniteOptions {
    /// Rejects fewer than 4 cells in either direction, a mesh too large to store, a
    /// non-finite or non-positive tolerance, a grading outside [0, 1), a negative or
    /// non-finite ambient pressure, or an initial fill outside [0, 1].
    pub fn validate(&self) -> Result<(), FilmError> {
        validate_supply(&self.supply)?;
        if self.n_theta < 4 {
            return Err(invalid(
                "n_theta",
                self.n_theta as f64,
                "must be at least 4",
            ));
        }
        if self.n_z < 4 {
            return Err(invalid("n_z", self.n_z as f64, "must be at least 4"));
        }
        let m = self.n_z.div_ceil(2);
        // The axial modes are a dense m × m eigenproblem, solved once.
        if m > MAX_FOLDED_AXIAL {
            return Err(invalid(
                "n_z",
                self.n_z as f64,
                "mesh too large (at most 2048)",
            ));
        }
        let too_big = self
            .n_theta
            .checked_mul(m)
            .and_then(|cells| cells.checked_mul(2 * m + 1))
            .is_none_or(|size| size > MAX_STORAGE);
        if too_big {
            return Err(invalid(
                "n_z",
                self.n_z as f64,
                "mesh too large (n_theta · n_z² must stay below about 2e8)",
            ));
        }
        if !self.tolerance.is_finite() || self.tolerance <= 0.0 {
            return Err(invalid(
                "tolerance",
                self.tolerance,
                "must be finite and > 0",
            ));
        }
        if !(0.0..1.0).contains(&self.theta_grading) {
            return Err(invalid(
                "theta_grading",
                self.theta_grading,
                "must be in [0, 1)",
            ));
        }
        if !(MIN_ACCURACY..=MAX_ACCURACY).contains(&self.accuracy) {
            return Err(invalid("accuracy", self.accuracy, "must be in [1e-4, 0.1]"));
        }
        if !(self.ambient_pressure_pa.is_finite() && self.ambient_pressure_pa >= 0.0) {
            return Err(invalid(
                "ambient_pressure",
                self.ambient_pressure_pa,
                "must be finite and >= 0 (gauge)",
            ));
        }
        if !(0.0..=1.0).contains(&self.initial_fill) {
            return Err(invalid(
                "initial_fill",
                self.initial_fill,
                "must be in [0, 1]",
            ));
        }
        Ok(())
    }
}

/// Rejects a negative or non-finite supply pressure, a groove count outside 1..=8, a
/// non-finite groove angle, and grooves of width ≤ 0 or so wide that they touch.
fn validate_supply(supply: &Supply) -> Result<(), FilmError> {
    if let Supply::AxialGrooves {
        count,
        angle_rad,
        width_rad,
        ..
    } = *supply
    {
        if !(1..=8).contains(&count) {
            return Err(invalid("groove_count", count as f64, "must be in 1..=8"));
        }
        if !angle_rad.is_finite() {
            return Err(invalid("groove_angle", angle_rad, "must be finite"));
        }
        // Equally spaced: they overlap (or leave no land) once w ≥ 2π/count.
        if !(width_rad > 0.0 && width_rad < std::f64::consts::TAU / count as f64) {
            return Err(invalid(
                "groove_width",
                width_rad,
                "must be > 0 and less than 2π/groove_count (grooves may not overlap)",
            ));
        }
    }
    let pressure = supply.pressure_pa();
    if !(pressure.is_finite() && pressure >= 0.0) {
        return Err(invalid(
            "supply_pressure",
            pressure,
            "must be finite and >= 0 (gauge)",
        ));
    }
    Ok(())
}

impl Finite {
    /// Builds the model, rejecting bad geometry or options ([`FiniteOptions::validate`]).
    pub fn new(geometry: BearingGeometry, options: FiniteOptions) -> Result<Self, FilmError> {
        geometry.validate()?;
        options.validate()?;
        let layout = Layout::new(&options, &geometry);
        let mut theta = ThetaMesh::default();
        theta.rebuild(layout.n_theta, 0.0, 0.0, geometry.clearance_m, 0.0);
        let axial = AxialMesh::new(
            layout.n_z,
            geometry.length_m,
            layout.end_grading,
            layout.parabolic_wall,
        );
        let cells = layout.n_theta * layout.n_z.div_ceil(2);
        let modes = AxialModes::new(&axial);
        Ok(Self {
            geometry,
            options,
            last: None,
            last_solves: 0,
            warm: false,
            content: None,
            inner: Box::new(Inner {
                layout,
                theta,
                axial,
                modes,
                pressure: vec![0.0; cells],
                cavitated: vec![false; cells],
                coef: Columns::default(),
                linear: vec![0.0; cells],
                ws: Workspace::default(),
                adjoint: sensitivity::Adjoint::default(),
                arcs: supply::Arcs::default(),
                supply: supply::Layout::default(),
            }),
        })
    }

    pub fn options(&self) -> &FiniteOptions {
        &self.options
    }

    /// The last solved pressure field (None before the first successful evaluation).
    pub fn pressure_field(&self) -> Option<PressureField> {
        self.last.map(|frame| {
            field::pressure_field(
                &self.inner.theta,
                &self.inner.axial,
                frame,
                &self.inner.pressure,
            )
        })
    }

    /// Number of linear solves (factorisations) the last evaluation needed: 1 for Clip; for
    /// Reynolds, the active-set iterations (1 when the warm-started cavitated set was right).
    pub fn last_linear_solves(&self) -> usize {
        self.last_solves
    }

    /// Forgets the warm start: the next Reynolds solve starts from the short-bearing guess.
    pub fn reset_warm_start(&mut self) {
        self.warm = false;
    }

    /// `MassConserving`: puts the film back to `initial_fill` in every cell (what an FMU
    /// reset does); also forgets the warm start.
    pub fn reset_film(&mut self) {
        self.content = None;
        self.reset_warm_start();
    }

    /// Largest relative violation of the complementarity conditions by the last solution
    /// (see `complementarity::complementarity_violation`); None before the first evaluation.
    pub fn complementarity_violation(&mut self) -> Option<f64> {
        self.last?;
        Some(complementarity::complementarity_violation(
            &mut self.inner.ws,
            &self.inner.coef,
            &self.inner.axial,
            &self.inner.pressure,
        ))
    }

    fn frame_of(&self, kinematics: &Kinematics) -> Result<(Direction2, Frame), FilmError> {
        kinematics.validate(&self.geometry)?;
        let e = kinematics.eccentricity_m;
        let e_r = e.norm();
        // At e = 0 the line of centres is +X by convention (atan2(±0, −0) would give ±π).
        let dir = if e_r > 0.0 {
            Direction2 {
                cos_phi: e.x / e_r,
                sin_phi: e.y / e_r,
            }
        } else {
            Direction2 {
                cos_phi: 1.0,
                sin_phi: 0.0,
            }
        };
        let v = kinematics.velocity_m_s;
        let frame = Frame {
            radius_m: self.geometry.radius_m(),
            clearance_m: self.geometry.clearance_m,
            viscosity_pa_s: self.geometry.viscosity_pa_s,
            e_r,
            v_r: dir.cos_phi * v.x + dir.sin_phi * v.y,
            v_t: -dir.sin_phi * v.x + dir.cos_phi * v.y,
            omega: kinematics.omega_rad_s,
            circumferential_flow: self.options.circumferential_flow,
        };
        Ok((dir, frame))
    }

    /// Solves for the pressure at `kinematics`; leaves the factorisation of the final free
    /// system in the workspace for the sensitivities.
    fn solve(
        &mut self,
        kinematics: &Kinematics,
    ) -> Result<(Direction2, Frame, FilmOutput), FilmError> {
        let (dir, frame) = self.frame_of(kinematics)?;
        if self.has_film_state() {
            return Err(not_implemented());
        }
        let layout = self.inner.layout;
        if layout.fixed_in_bearing {
            // ψ = θ − φ − π: the faces θ = 2πk/n seen from the current line of centres.
            let phi = dir.sin_phi.atan2(dir.cos_phi);
            let offset = -phi - mesh::ThetaMesh::psi_min_film();
            self.inner
                .theta
                .rebuild(layout.n_theta, 0.0, 0.0, self.geometry.clearance_m, offset);
        } else if layout.theta_grading > 0.0 {
            self.inner.theta.rebuild(
                layout.n_theta,
                layout.theta_grading,
                frame.e_r / self.geometry.clearance_m,
                self.geometry.clearance_m,
                0.0,
            );
        }
        self.inner
            .coef
            .fill(&self.inner.theta, &self.inner.axial, &frame);
        self.inner.arcs.rebuild(&self.options.supply, dir);
        supply::impose(
            &mut self.inner.supply,
            &self.inner.arcs,
            &self.inner.theta,
            self.inner.axial.dz,
            &mut self.inner.coef,
        );
        let m = self.inner.axial.m;
        if !self.warm && self.options.cavitation == Cavitation::Reynolds {
            short_bearing_guess(&self.inner.coef, m, &mut self.inner.cavitated);
        }
        free_supplied_cells(&self.inner.supply, m, &mut self.inner.cavitated);
        let result = match self.options.cavitation {
            Cavitation::Reynolds => complementarity::solve_reynolds(
                &mut self.inner.ws,
                &self.inner.coef,
                &self.inner.axial,
                &self.inner.modes,
                self.options.tolerance,
                &mut self.inner.cavitated,
                &mut self.inner.pressure,
            )
            .map(|solves| self.last_solves = solves),
            Cavitation::Clip | Cavitation::MassConserving => {
                self.inner.cavitated.fill(false);
                complementarity::solve_free(
                    &mut self.inner.ws,
                    &self.inner.coef,
                    &self.inner.modes,
                    &self.inner.cavitated,
                    &mut self.inner.linear,
                )
                .map(|()| {
                    self.last_solves = 1;
                    for (p, lin) in self.inner.pressure.iter_mut().zip(&self.inner.linear) {
                        *p = lin.max(0.0);
                    }
                })
            }
        };
        if let Err(error) = result {
            self.reset_warm_start();
            self.last = None;
            return Err(error);
        }
        self.last = Some(dir);
        self.warm = true;
        let state = field::State {
            geometry: &self.geometry,
            mesh: &self.inner.theta,
            axial: &self.inner.axial,
            coef: &self.inner.coef,
            supply: &self.inner.supply,
            frame: dir,
            e: kinematics.eccentricity_m,
            omega: kinematics.omega_rad_s,
            solves_free_system: self.options.cavitation == Cavitation::Reynolds,
        };
        let mut output = field::outputs(&state, &self.inner.pressure, &mut self.inner.ws.ax);
        let flows = flows::flows(
            &self.inner.coef,
            &self.inner.axial,
            &self.inner.theta,
            &frame,
            &self.inner.supply,
            &self.inner.pressure,
            &mut self.inner.ws.ax,
        );
        output.side_flow_m3_s = flows.side_m3_s;
        output.supply_flow_m3_s = flows.supply_m3_s;
        // Reynolds and Clip keep no cavity content: a cell with p > 0 (or supplied) is full,
        // one with p = 0 empty.
        let (pressure, supply) = (&self.inner.pressure, &self.inner.supply);
        let measures = field::film_measures(&state, |c| {
            f64::from(u8::from(pressure[c] > 0.0 || supply.is_prescribed(c / m)))
        });
        output.film_volume_m3 = measures.volume_m3;
        output.cavitated_area_fraction = measures.cavitated_area_fraction;
        check_finite(&output)?;
        Ok((dir, frame, output))
    }

    fn coefficients(
        &mut self,
        dir: Direction2,
        frame: &Frame,
        output: &FilmOutput,
        kinematics: &Kinematics,
    ) -> Result<FilmCoefficients, FilmError> {
        if self.at_rest() {
            return self.coefficients_at_rest(dir, frame);
        }
        let clipped = self.options.cavitation == Cavitation::Clip;
        let solution = sensitivity::Solution {
            coef: &self.inner.coef,
            linear: if clipped {
                &self.inner.linear
            } else {
                &self.inner.pressure
            },
            pressure: &self.inner.pressure,
            clipped,
            supply: &self.inner.supply,
        };
        self.inner.adjoint.solve(
            &mut self.inner.ws,
            &self.inner.modes,
            &self.inner.axial,
            &solution,
        );
        let mut d = |direction| {
            self.inner.adjoint.force_derivative(
                &self.inner.theta,
                &self.inner.axial,
                frame,
                &solution,
                direction,
            )
        };
        let d_er = d(Direction::Radial);
        let d_vr = d(Direction::RadialVelocity);
        let d_vt = d(Direction::TangentialVelocity);
        let d_omega = d(Direction::Omega);
        let rot = Matrix2::new(dir.cos_phi, -dir.sin_phi, dir.sin_phi, dir.cos_phi);
        let dfdv_local = Matrix2::new(d_vr[0], d_vt[0], d_vr[1], d_vt[1]);
        let dfdv = rot * dfdv_local * rot.transpose();
        let dfde_r = rot * Vector2::new(d_er[0], d_er[1]);
        let eps = frame.e_r / self.geometry.clearance_m;
        let dfde_t = if eps > EPS_MESH_FOLLOWS && !self.inner.layout.fixed_in_bearing {
            // F(Q e, Q v) = Q F(e, v) for every rotation Q (the mesh turns with e), so along
            // e_t: |e| ∂F/∂e_t = J F − (∂F/∂v) J v, J the 90° rotation. This includes the mesh
            // turning, so it is the exact derivative of what `evaluate` returns.
            // Grooves fixed in the bearing break that symmetry: turning e by dφ also moves
            // them through the mesh, which adds (dψ_arc/dφ) ∂F/∂(shift).
            let f = output.force_n;
            let v = kinematics.velocity_m_s;
            let jf = Vector2::new(-f.y, f.x);
            let jv = Vector2::new(-v.y, v.x);
            let shift_per_turn = self.inner.arcs.shift_per_turn;
            let shift = if shift_per_turn != 0.0 {
                let d_shift = d(Direction::SupplyShift);
                rot * Vector2::new(d_shift[0], d_shift[1]) * shift_per_turn
            } else {
                Vector2::zeros()
            };
            (jf - dfdv * jv + shift) / frame.e_r
        } else {
            // A mesh fixed in the bearing does not move when e turns (nor, by convention, the
            // +X line of centres at e = 0). On it the grooves stay put and the max-film line
            // slides through the cells instead: dψ_arc/dφ is one more than on a turning mesh.
            let d_et = d(Direction::TangentialFixedMesh);
            let mut dfde_t = rot * Vector2::new(d_et[0], d_et[1]);
            let shift_per_turn = self.inner.arcs.shift_per_turn + 1.0;
            let supplied = self.options.supply != Supply::None;
            if self.inner.layout.fixed_in_bearing && eps > EPS_MESH_FOLLOWS && supplied {
                let d_shift = d(Direction::SupplyShift);
                dfde_t += rot * Vector2::new(d_shift[0], d_shift[1]) * shift_per_turn / frame.e_r;
            }
            dfde_t
        };
        let mut dfde_local = Matrix2::zeros();
        dfde_local.set_column(0, &dfde_r);
        dfde_local.set_column(1, &dfde_t);
        let dfde = dfde_local * rot.transpose();
        finite_coefficients(FilmCoefficients {
            stiffness_n_m: -dfde,
            damping_n_s_m: -dfdv,
            force_per_omega_n_s: rot * Vector2::new(d_omega[0], d_omega[1]),
        })
    }

    /// No load at all: the source is zero (e = 0, v = 0 and no supply pressure), so p ≡ 0 and
    /// every cell is on the edge of cavitating. F is then positively homogeneous to first
    /// order: along a direction x, F(δx) = δ F₁(x) + O(δ²), F₁ the force of the same
    /// cavitation problem with A unchanged and b = db/dx. K, C and ∂F/∂ω are these one-sided
    /// slopes (the adjoint's, on the all-cavitated set, would be zero).
    fn at_rest(&self) -> bool {
        (0..self.inner.coef.beta.len()).all(|k| self.inner.coef.column_source(k) == 0.0)
    }

    fn coefficients_at_rest(
        &mut self,
        dir: Direction2,
        frame: &Frame,
    ) -> Result<FilmCoefficients, FilmError> {
        let d_er = self.response_at_rest(frame, Direction::Radial)?;
        let d_vr = self.response_at_rest(frame, Direction::RadialVelocity)?;
        let d_vt = self.response_at_rest(frame, Direction::TangentialVelocity)?;
        let d_omega = self.response_at_rest(frame, Direction::Omega)?;
        // At e = 0 the line of centres is +X by convention, so e along +Y turns a mesh that
        // follows e by 90°: F(J δ) = J F(δ) unless grooves fixed in the bearing or a fixed mesh
        // break that symmetry, where the tangential response is taken on the mesh as it is.
        let symmetric =
            !self.inner.layout.fixed_in_bearing && self.inner.arcs.shift_per_turn == 0.0;
        let d_et = if symmetric {
            [-d_er[1], d_er[0]]
        } else {
            self.response_at_rest(frame, Direction::TangentialFixedMesh)?
        };
        let rot = Matrix2::new(dir.cos_phi, -dir.sin_phi, dir.sin_phi, dir.cos_phi);
        let dfde = rot * Matrix2::new(d_er[0], d_et[0], d_er[1], d_et[1]) * rot.transpose();
        let dfdv = rot * Matrix2::new(d_vr[0], d_vt[0], d_vr[1], d_vt[1]) * rot.transpose();
        finite_coefficients(FilmCoefficients {
            stiffness_n_m: -dfde,
            damping_n_s_m: -dfdv,
            force_per_omega_n_s: rot * Vector2::new(d_omega[0], d_omega[1]),
        })
    }

    /// F₁ along `direction` at rest (see `at_rest`), in the line-of-centres frame.
    fn response_at_rest(
        &mut self,
        frame: &Frame,
        direction: Direction,
    ) -> Result<[f64; 2], FilmError> {
        let inner = &mut *self.inner;
        let mut slope = Columns::default();
        slope.fill_derivative(&inner.theta, &inner.axial, frame, direction);
        supply::impose_derivative(&inner.supply, &inner.theta, direction, &mut slope);
        // The operator at rest with the source's slope as its source.
        let mut problem = inner.coef.clone();
        for (k, beta) in problem.beta.iter_mut().enumerate() {
            *beta = slope.column_source(k);
        }
        problem.supply_pressure_pa = 0.0;
        let m = inner.axial.m;
        let mut cavitated = vec![false; inner.pressure.len()];
        short_bearing_guess(&problem, m, &mut cavitated);
        free_supplied_cells(&inner.supply, m, &mut cavitated);
        let mut p = vec![0.0; inner.pressure.len()];
        match self.options.cavitation {
            Cavitation::Reynolds => {
                complementarity::solve_reynolds(
                    &mut inner.ws,
                    &problem,
                    &inner.axial,
                    &inner.modes,
                    self.options.tolerance,
                    &mut cavitated,
                    &mut p,
                )?;
            }
            Cavitation::Clip | Cavitation::MassConserving => {
                cavitated.fill(false);
                complementarity::solve_free(
                    &mut inner.ws,
                    &problem,
                    &inner.modes,
                    &cavitated,
                    &mut p,
                )?;
                p.iter_mut().for_each(|v| *v = v.max(0.0));
            }
        }
        Ok(assemble::force(&problem, &inner.axial, &p))
    }
}

/// The cold start of the active-set method: the short-bearing cavitated set, the columns with
/// no converging source (β ≤ 0); far closer than the unconstrained solution's, so fewer steps.
fn short_bearing_guess(coef: &Columns, m: usize, cavitated: &mut [bool]) {
    for (c, flag) in cavitated.iter_mut().enumerate() {
        *flag = coef.beta[c / m] <= 0.0;
    }
}

/// A supplied cell is never cavitated (p = p_supply ≥ 0 there).
fn free_supplied_cells(supply: &supply::Layout, m: usize, cavitated: &mut [bool]) {
    if supply.active {
        for (c, flag) in cavitated.iter_mut().enumerate() {
            *flag &= !supply.is_prescribed(c / m);
        }
    }
}

fn finite_coefficients(coefficients: FilmCoefficients) -> Result<FilmCoefficients, FilmError> {
    let finite = coefficients.stiffness_n_m.iter().all(|x| x.is_finite())
        && coefficients.damping_n_s_m.iter().all(|x| x.is_finite())
        && coefficients
            .force_per_omega_n_s
            .iter()
            .all(|x| x.is_finite());
    if finite {
        Ok(coefficients)
    } else {
        Err(not_finite())
    }
}

fn not_implemented() -> FilmError {
    FilmError::InvalidParameter {
        name: "cavitation",
        value: 2.0,
        reason: "mass_conserving: not implemented yet",
    }
}

fn not_finite() -> FilmError {
    FilmError::NotConverged {
        solver: "finite-volume outputs (non-finite value)",
        iterations: 0,
        residual: f64::INFINITY,
    }
}

fn check_finite(o: &FilmOutput) -> Result<(), FilmError> {
    let values = [
        o.force_n.x,
        o.force_n.y,
        o.p_max_pa,
        o.p_max_angle_rad,
        o.theta_1_rad,
        o.theta_2_rad,
        o.friction_torque_n_m,
        o.power_loss_w,
    ];
    if values.iter().all(|v| v.is_finite()) {
        Ok(())
    } else {
        Err(not_finite())
    }
}

impl FilmModel for Finite {
    fn geometry(&self) -> &BearingGeometry {
        &self.geometry
    }

    fn evaluate(&mut self, kinematics: &Kinematics) -> Result<FilmOutput, FilmError> {
        self.solve(kinematics).map(|(_, _, output)| output)
    }

    fn has_film_state(&self) -> bool {
        self.options.cavitation == Cavitation::MassConserving
    }

    fn advance(&mut self, kinematics: &Kinematics, step_s: f64) -> Result<(), FilmError> {
        if !self.has_film_state() {
            return Ok(());
        }
        let _ = (kinematics, step_s);
        Err(not_implemented())
    }

    fn evaluate_linearized(
        &mut self,
        kinematics: &Kinematics,
    ) -> Result<(FilmOutput, FilmCoefficients), FilmError> {
        let (dir, frame, output) = self.solve(kinematics)?;
        let coefficients = self.coefficients(dir, &frame, &output, kinematics)?;
        Ok((output, coefficients))
    }
}
