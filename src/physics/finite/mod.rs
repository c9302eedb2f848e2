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
//! * sensitivity.rs: the adjoint and force derivatives of the discrete solution;
//!   linearize.rs assembles K, C and ∂F/∂ω from them, rest.rs at the centred rest state.
//! * field.rs: derived outputs and the pressure field.
//! * supply.rs: the oil supply as prescribed cells and cut links of the θ mesh.
//! * flows.rs: side leakage and supply flow from the operator's face fluxes.
//! * mesh_layout.rs: the cell counts and gradings the options resolve to.
//! * validate.rs: which options are accepted; saved.rs: the serialized model.
//! * content.rs: the mass-conserving film content (film fractions on the fixed mesh);
//!   mass_conserving.rs: its implicit time step; step_system.rs: the linear system of one
//!   active set, solved by the separable solver and upwind sweeps, or by cyclic_block.rs.
//!
//! This file holds the model and its evaluation.

mod assemble;
mod complementarity;
mod content;
mod cyclic_block;
#[cfg(test)]
mod envelope;
mod field;
mod flows;
mod linearize;
mod mass_conserving;
mod mesh;
mod mesh_layout;
mod modes;
mod rest;
mod saved;
mod sensitivity;
mod separable;
mod step_system;
mod supply;
mod validate;

pub use field::PressureField;
pub use mass_conserving::FilmStep;

use super::{
    BearingGeometry, Cavitation, FilmCoefficients, FilmError, FilmModel, FilmOutput, FiniteOptions,
    Kinematics,
};
use assemble::{Columns, Frame};
use complementarity::Workspace;
use content::FilmContent;
use field::LineOfCentres;
use mesh::{AxialMesh, ThetaMesh};
use mesh_layout::MeshLayout;
use modes::AxialModes;
use saved::FiniteState;
use serde::{Deserialize, Serialize};
use std::f64::consts::TAU;

/// Below this ε the tangential stiffness leaves out the term from the mesh turning with e:
/// that term is a discretisation effect divided by |e| and would grow without bound as e → 0.
pub(crate) const EPS_MESH_FOLLOWS: f64 = 1e-9;

/// The FVM film model. Keeps the last pressure field and cavitated set as a warm start.
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(try_from = "FiniteState", into = "FiniteState")]
pub struct Finite {
    geometry: BearingGeometry,
    options: FiniteOptions,
    /// Line of centres of the last solution; None before the first or after a failure.
    last: Option<LineOfCentres>,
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
    layout: MeshLayout,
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
    /// The evaluation's solver buffers and factors, and the adjoint's: every evaluation
    /// prepares its solver before it reads it (an evaluation reusing the operator refactors
    /// an empty solver), so a copy of the model leaves them out.
    ws: Scratch<Workspace>,
    adjoint: Scratch<sensitivity::Adjoint>,
    /// The supply arcs and where they fall on the mesh, for the last solve.
    arcs: supply::Arcs,
    supply: supply::SupplyCells,
    /// `MassConserving`: cells held cavitated by the film content in an evaluation.
    locked: Vec<bool>,
    mc: mass_conserving::Workspace,
    last_step: Option<FilmStep>,
    /// The inputs the operator (mesh, coefficients, supply cells) and the separable factors
    /// were prepared for by the last successful solve: an evaluation at the same inputs reuses
    /// them (the mass-conserving master reads the film at a step's end inputs before and
    /// after the step; an importer may read F and then K, C in two calls).
    operator_for: Option<Kinematics>,
    /// `MassConserving`: the operator of the step, at e + vΔt, kept apart so that a step
    /// leaves the evaluation's operator as it was (`Finite::swap_step_operator`); every step
    /// prepares and factors it afresh.
    step_operator: Scratch<Option<Box<Operator>>>,
}

/// Working buffers whose contents no later computation reads before it writes them, or
/// caches that their empty default marks invalid (an empty separable solver refactors): a copy
/// of the model (fmi2GetFMUstate, once per communication step) starts with empty ones rather
/// than copying them. So its `clone` (and `clone_from`) give an empty one: copy into the
/// buffer itself, `(*scratch).clone_from(..)`.
#[derive(Debug, Default)]
pub(super) struct Scratch<T: Default>(T);

impl<T: Default> Clone for Scratch<T> {
    fn clone(&self) -> Self {
        Self(T::default())
    }
}

impl<T: Default> std::ops::Deref for Scratch<T> {
    type Target = T;
    fn deref(&self) -> &T {
        &self.0
    }
}

impl<T: Default> std::ops::DerefMut for Scratch<T> {
    fn deref_mut(&mut self) -> &mut T {
        &mut self.0
    }
}

/// The parts of `Inner` that `prepare_operator` builds for one set of inputs, with the
/// separable solver's factors of that operator.
#[derive(Debug, Clone)]
struct Operator {
    theta: ThetaMesh,
    coef: Columns,
    arcs: supply::Arcs,
    supply: supply::SupplyCells,
    solver: separable::Separable,
}

/// θ cells too wide for the pressure peak ([`Finite::under_resolved_peak`]).
#[derive(Debug, Clone, PartialEq)]
pub struct UnderResolvedPeak {
    /// The uniform cells around that would resolve the peak.
    pub needed_n_theta: usize,
    /// What to tell the user.
    pub message: String,
}

impl Finite {
    /// Builds the model, rejecting bad geometry or options ([`FiniteOptions::validate`]).
    pub fn new(geometry: BearingGeometry, options: FiniteOptions) -> Result<Self, FilmError> {
        geometry.validate()?;
        options.validate()?;
        let layout = MeshLayout::new(&options, &geometry);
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
                ws: Scratch::default(),
                adjoint: Scratch::default(),
                arcs: supply::Arcs::default(),
                supply: supply::SupplyCells::default(),
                locked: Vec::new(),
                mc: mass_conserving::Workspace::default(),
                last_step: None,
                operator_for: None,
                step_operator: Scratch::default(),
            }),
        })
    }

    /// A warning when θ cells not graded toward h_min (the `paper` mesh, an ungraded `uniform`
    /// one, and every mass-conserving mesh) are too wide for the pressure peak at `eps`:
    /// h ≈ c (1 − ε + ε ψ²/2) doubles within ψ = √(2 (1 − ε)/ε) of h_min, and cells wider than
    /// half that miss the peak (on the fed piston pin at ε 0.997, 90 uniform cells around carry
    /// the load in five times the run time of 360; docs/theory.md). None on a graded mesh.
    pub fn under_resolved_peak(&self, eps: f64) -> Option<UnderResolvedPeak> {
        let layout = &self.inner.layout;
        if layout.theta_grading > 0.0 || !(eps > 0.0 && eps < 1.0) {
            return None;
        }
        let peak_rad = (2.0 * (1.0 - eps) / eps).sqrt();
        let cell_rad = TAU / layout.n_theta as f64;
        if cell_rad <= 0.5 * peak_rad {
            return None;
        }
        let needed = (TAU / (0.5 * peak_rad)).ceil();
        let other = if self.options.cavitation == Cavitation::MassConserving {
            ""
        } else {
            ", or mesh = adaptive (graded toward h_min)"
        };
        let message = format!(
            "the {} uniform θ cells ({:.2}° each) are wider than half the pressure peak at \
             eps = {eps:.4} (about {:.2}° wide): the force is under-resolved and may be far \
             too small; use n_theta >= {needed} (mesh = paper or uniform){other}",
            layout.n_theta,
            cell_rad.to_degrees(),
            peak_rad.to_degrees()
        );
        Some(UnderResolvedPeak {
            needed_n_theta: needed as usize,
            message,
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

    /// Forgets the warm start: the next Reynolds solve starts from the short-bearing guess.
    pub fn reset_warm_start(&mut self) {
        self.warm = false;
        self.inner.operator_for = None;
    }

    /// `MassConserving`: puts the film back to `initial_fill` in every cell (what an FMU
    /// reset does); also forgets the warm start.
    pub fn reset_film(&mut self) {
        self.content = None;
        self.inner.last_step = None;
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

    fn frame_of(&self, kinematics: &Kinematics) -> Result<(LineOfCentres, Frame), FilmError> {
        kinematics.validate(&self.geometry)?;
        let e = kinematics.eccentricity_m;
        let e_r = e.norm();
        // At e = 0 the line of centres is +X by convention (atan2(±0, −0) would give ±π).
        let dir = if e_r > 0.0 {
            LineOfCentres {
                cos_phi: e.x / e_r,
                sin_phi: e.y / e_r,
            }
        } else {
            LineOfCentres {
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
            ambient_pa: self.options.ambient_pressure_pa,
        };
        Ok((dir, frame))
    }

    /// Solves for the pressure at `kinematics`; leaves the factorisation of the final free
    /// system in the workspace for the sensitivities.
    fn solve(
        &mut self,
        kinematics: &Kinematics,
    ) -> Result<(LineOfCentres, Frame, FilmOutput), FilmError> {
        let (dir, frame) = self.frame_of(kinematics)?;
        let operator_unchanged = self.inner.operator_for == Some(*kinematics);
        if !operator_unchanged {
            self.prepare_operator(dir, &frame);
        }
        self.inner.operator_for = None;
        let m = self.inner.axial.m;
        let mass_conserving = self.has_film_state();
        if !self.warm && self.options.cavitation != Cavitation::Clip {
            short_bearing_guess(
                &self.inner.coef,
                &self.inner.modes,
                &mut self.inner.cavitated,
            );
        }
        // The last evaluation's cavity less what its content held: where the content has
        // filled since (a step), the film is more likely full than at p = 0.
        if self.inner.locked.len() == self.inner.cavitated.len() {
            for (flag, &was_locked) in self.inner.cavitated.iter_mut().zip(&self.inner.locked) {
                *flag &= !was_locked;
            }
        }
        self.inner.locked.clear();
        let content = mass_conserving.then(|| self.content_or_initial(kinematics.eccentricity_m));
        if let Some(content) = &content {
            // The film content holds the cells with θ < 1 cavitated (a supplied cell is
            // full whatever it held).
            let supply = &self.inner.supply;
            self.inner.locked.extend(
                content
                    .fraction
                    .iter()
                    .enumerate()
                    .map(|(c, &theta)| theta < 1.0 && !supply.is_prescribed(c / m)),
            );
        }
        free_supplied_cells(&self.inner.supply, m, &mut self.inner.cavitated);
        let result = match self.options.cavitation {
            Cavitation::Reynolds | Cavitation::MassConserving => complementarity::solve_reynolds(
                &mut self.inner.ws,
                &self.inner.coef,
                &self.inner.axial,
                &self.inner.modes,
                self.options.tolerance,
                &self.inner.locked,
                !operator_unchanged,
                &mut self.inner.cavitated,
                &mut self.inner.pressure,
            )
            .map(|_| ()),
            Cavitation::Clip => {
                self.inner.cavitated.fill(false);
                complementarity::solve_free(
                    &mut self.inner.ws,
                    &self.inner.coef,
                    &self.inner.modes,
                    &self.inner.cavitated,
                    !operator_unchanged,
                    &mut self.inner.linear,
                )
                .map(|()| {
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
        self.inner.operator_for = Some(*kinematics);
        let state = field::State {
            geometry: &self.geometry,
            mesh: &self.inner.theta,
            axial: &self.inner.axial,
            coef: &self.inner.coef,
            supply: &self.inner.supply,
            frame: dir,
            e: kinematics.eccentricity_m,
            omega: kinematics.omega_rad_s,
            solves_free_system: self.options.cavitation != Cavitation::Clip,
        };
        let mut output = field::outputs(&state, &self.inner.pressure, &mut self.inner.ws.ax);
        // A stepped film content reports the flows of its last step (what its volume's change
        // is the balance of); any other film those of its pressure now.
        let step_flows = content.as_ref().and_then(|content| content.step_flows());
        let [side, supply] = step_flows.unwrap_or_else(|| {
            let flows = flows::flows(
                &self.inner.coef,
                &self.inner.axial,
                &self.inner.theta,
                &frame,
                &self.inner.supply,
                &self.inner.pressure,
                &mut self.inner.ws.ax,
            );
            [flows.side_m3_s, flows.supply_m3_s]
        });
        output.side_flow_m3_s = side;
        output.supply_flow_m3_s = supply;
        if let Some(content) = &content {
            // The oil the content holds, at its own eccentricity.
            output.film_volume_m3 = self.content_volume(content);
            let cavitated: f64 = (0..self.inner.theta.n)
                .map(|k| {
                    (0..m)
                        .filter(|&j| content.fraction[k * m + j] < 1.0)
                        .map(|j| self.inner.axial.weight[j])
                        .sum::<f64>()
                })
                .sum();
            let weights: f64 = self.inner.axial.weight.iter().sum();
            output.cavitated_area_fraction = cavitated / (self.inner.theta.n as f64 * weights);
        } else {
            // Reynolds and Clip keep no cavity content: a cell with p > 0 (or supplied) is
            // full, one with p = 0 empty.
            let (pressure, supply) = (&self.inner.pressure, &self.inner.supply);
            let measures = field::film_measures(&state, |c| {
                f64::from(u8::from(pressure[c] > 0.0 || supply.is_prescribed(c / m)))
            });
            output.film_volume_m3 = measures.volume_m3;
            output.cavitated_area_fraction = measures.cavitated_area_fraction;
        }
        check_finite(&output)?;
        Ok((dir, frame, output))
    }

    /// Exchanges the operator with the step's own (`Inner::step_operator`, a copy of the
    /// evaluation's the first time): called around a mass-conserving step, so that the step
    /// prepares and factors its operator at e + vΔt in its own buffers.
    pub(super) fn swap_step_operator(&mut self) {
        let inner = &mut *self.inner;
        let step = inner.step_operator.0.get_or_insert_with(|| {
            Box::new(Operator {
                theta: inner.theta.clone(),
                coef: inner.coef.clone(),
                arcs: inner.arcs.clone(),
                supply: inner.supply.clone(),
                solver: separable::Separable::default(),
            })
        });
        std::mem::swap(&mut inner.theta, &mut step.theta);
        std::mem::swap(&mut inner.coef, &mut step.coef);
        std::mem::swap(&mut inner.arcs, &mut step.arcs);
        std::mem::swap(&mut inner.supply, &mut step.supply);
        std::mem::swap(&mut inner.ws.solver, &mut step.solver);
    }

    /// Rebuilds the mesh (when it moves with e) and fills the operator and the supply terms at
    /// `frame`.
    fn prepare_operator(&mut self, dir: LineOfCentres, frame: &Frame) {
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
            .fill(&self.inner.theta, &self.inner.axial, frame);
        self.inner.arcs.rebuild(&self.options.supply, dir);
        supply::impose(
            &mut self.inner.supply,
            &self.inner.arcs,
            &self.inner.theta,
            self.inner.axial.dz,
            &mut self.inner.coef,
        );
    }
}

/// The cold start of the active-set method: the short-bearing cavitated set, far closer than
/// the unconstrained solution's, so fewer steps. Without θ flow column k solves
/// d_k T p = w β_k + d_k t p_a, i.e. p = p_a + (β_k/d_k) T⁻¹w (T 1 = t), and T⁻¹w =
/// Σ_l φ_l (φ_lᵀ w)/λ_l ≥ 0: the cells where that is ≤ 0. With the ends at 0 these are the
/// columns with no converging source (β ≤ 0); with p_a > 0 the cavity guessed stays clear of
/// the ends, which would otherwise all reopen at the first step.
fn short_bearing_guess(coef: &Columns, modes: &AxialModes, cavitated: &mut [bool]) {
    let m = modes.m;
    if coef.ambient_pa == 0.0 {
        for (c, flag) in cavitated.iter_mut().enumerate() {
            *flag = coef.beta[c / m] <= 0.0;
        }
        return;
    }
    let profile: Vec<f64> = (0..m)
        .map(|j| {
            let row = modes.row(j);
            (0..m)
                .map(|l| row[l] * modes.load[l] / modes.eigenvalue[l])
                .sum()
        })
        .collect();
    for (k, column) in cavitated.chunks_exact_mut(m).enumerate() {
        let (beta, d) = (coef.beta[k], coef.d[k]);
        for (flag, u) in column.iter_mut().zip(&profile) {
            *flag = d > 0.0 && coef.ambient_pa * d + beta * u <= 0.0;
        }
    }
}

/// A supplied cell is never cavitated (p = p_supply ≥ 0 there).
fn free_supplied_cells(supply: &supply::SupplyCells, m: usize, cavitated: &mut [bool]) {
    if supply.active {
        for (c, flag) in cavitated.iter_mut().enumerate() {
            *flag &= !supply.is_prescribed(c / m);
        }
    }
}

pub(super) fn not_finite() -> FilmError {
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
        self.advance_film(kinematics, step_s)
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
