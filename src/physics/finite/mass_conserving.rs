//! The mass-conserving (JFO, Elrod–Adams) film: one implicit time step of the film content.
//!
//! Every cell carries a pressure p ≥ 0 and a film fraction 0 ≤ θ ≤ 1 with p (1 − θ) = 0. On
//! the mesh fixed in the bearing (cell k is always the same piece of the bearing, so its
//! content never has to be remapped) the balance of cell (k, j), in the units of the Reynolds
//! rows (assemble.rs), is
//!
//!   (A p)_kj − b_end − b_supply + w_j [F_k+1 θ_up(k+1) − F_k θ_up(k)]
//!       + w_j S (θ_kj H_k(e¹) − θ⁰_kj H_k(e⁰)) = 0,
//!
//! with F_f = 6μω Δz h(face f) the Couette flux per unit film fraction, θ_up the fraction of the
//! cell upstream of the face (by the sign of ω; 1 across a supply edge, where the supply fills
//! the film), S = 12μΔz/Δt and H_k(e) = ∫ h dθ over the cell at eccentricity e. With θ ≡ 1 and
//! e¹ = e⁰ + vΔt the Couette and storage terms are exactly the Reynolds source (h is linear in
//! e), so a full film is the Reynolds film. The ends see `ambient_pressure_pa` through the
//! wall conductance (b_end = d_k t_j p_a), the supply through its cut links (supply.rs).
//!
//! The complementarity problem is solved by a primal–dual active set on the mixed unknowns
//! (p in full cells, θ in cavitated ones), warm-started from the last step's set: each
//! iteration solves the linear system of the current set (step_system.rs: separable Reynolds
//! solves and upwind sweeps, or one block-cyclic solve), moves full cells with p < 0 to the
//! cavity and cavitated cells with θ > 1 back to the full film.

use super::assemble::{cell, Frame};
use super::content::FilmContent;
use super::cyclic_block::CyclicBlockTridiagonal;
use super::step_system::{solve_block, solve_split, SplitWorkspace, StepRows};
use super::{Finite, Scratch};
use crate::physics::{FilmError, Kinematics};
use nalgebra::Vector2;
use std::f64::consts::TAU;

/// A cavitated cell whose film fraction exceeds 1 by more than this joins the full film.
const FRACTION_TOLERANCE: f64 = 1e-12;

/// What one mass-conserving step did, for exact bookkeeping of the oil [m³, m³/s].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FilmStep {
    pub step_s: f64,
    /// Oil in the clearance before the step (the stored content at its own eccentricity) and
    /// after it (the new content at e + vΔt).
    pub volume_before_m3: f64,
    pub volume_after_m3: f64,
    /// Net flow out through both ends, and in through the supply, over the step.
    pub side_flow_m3_s: f64,
    pub supply_flow_m3_s: f64,
    /// Linear solves the step took: separable solves of the split method (each about the
    /// cost of one `reynolds` solve), plus one per active set the block solver took.
    pub iterations: usize,
}

/// Which solver takes an active set of the step (step_system.rs).
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
enum SolverChoice {
    /// The cheaper by `StepRows::split_is_cheaper`.
    #[default]
    Cheaper,
    #[cfg(test)]
    Split,
    #[cfg(test)]
    Block,
}

/// Buffers of the mass-conserving step. Only the last step's fractions (the next one's
/// warm start) survive a copy of the model; the rest is rebuilt by every step.
#[derive(Debug, Clone, Default)]
pub(super) struct Workspace {
    /// The rows of the current active set, and the buffers of their two solvers.
    rows: Scratch<StepRows>,
    split: Scratch<SplitWorkspace>,
    system: Scratch<CyclicBlockTridiagonal>,
    /// Which solver takes each active set (the unit tests pin one).
    choice: SolverChoice,
    /// Solution of the linear system: p on full cells, θ on cavitated ones.
    unknown: Scratch<Vec<f64>>,
    /// (sin, cos) of the bearing-frame face angles 2πk/n, k = 0..=n.
    faces: Scratch<Vec<(f64, f64)>>,
    h_before: Scratch<Vec<f64>>,
    h_after: Scratch<Vec<f64>>,
    /// The last step's start and end fractions and its length: a step that continues it
    /// starts the front fractions from their linear extrapolation (only a warm start).
    last_start: Vec<f64>,
    last_end: Vec<f64>,
    last_step_s: f64,
    guess: Scratch<Vec<f64>>,
}

impl Workspace {
    fn faces(&mut self, n: usize) -> &[(f64, f64)] {
        if self.faces.len() != n + 1 {
            *self.faces = (0..=n)
                .map(|k| (TAU * k as f64 / n as f64).sin_cos())
                .collect();
            // Exactly periodic.
            self.faces[n] = self.faces[0];
        }
        &self.faces
    }
}

/// ∫ h dθ over each cell of the fixed mesh at eccentricity e (h = c − e_x cos θ − e_y sin θ).
fn cell_integrals(faces: &[(f64, f64)], clearance_m: f64, e: [f64; 2], out: &mut Vec<f64>) {
    let n = faces.len() - 1;
    let width = TAU / n as f64;
    out.clear();
    out.extend(faces.windows(2).map(|w| {
        let ((s0, c0), (s1, c1)) = (w[0], w[1]);
        clearance_m * width - e[0] * (s1 - s0) + e[1] * (c1 - c0)
    }));
}

impl Finite {
    /// The stored content, or `initial_fill` everywhere at eccentricity `e`.
    pub(super) fn content_or_initial(&self, e: Vector2<f64>) -> FilmContent {
        self.content.clone().unwrap_or_else(|| FilmContent {
            fraction: vec![self.options.initial_fill; self.inner.pressure.len()],
            eccentricity_m: [e.x, e.y],
            step_flows_m3_s: None,
            step_s: None,
        })
    }

    /// The film fraction θ of every cell (None before the first step, after a reset and for
    /// every other cavitation option). Cell order k·m + j: k the θ cell spanning
    /// [2πk/n, 2π(k + 1)/n] from +X, j the folded axial row (0 at an end, m = ⌈n_z/2⌉).
    pub fn film_fractions(&self) -> Option<&[f64]> {
        self.content
            .as_ref()
            .map(|content| content.fraction.as_slice())
    }

    /// The bookkeeping of the last successful `advance` (None before the first, after a
    /// failure or a reset).
    pub fn last_film_step(&self) -> Option<FilmStep> {
        self.inner.last_step
    }

    /// Oil volume of a content: 2 R Δz Σ w_j θ_kj H_k(e_content).
    pub(super) fn content_volume(&mut self, content: &FilmContent) -> f64 {
        let n = self.inner.layout.n_theta;
        let m = self.inner.axial.m;
        let c = self.geometry.clearance_m;
        let mc = &mut self.inner.mc;
        mc.faces(n);
        cell_integrals(&mc.faces, c, content.eccentricity_m, &mut mc.h_before);
        let mut volume = 0.0;
        for (k, h) in mc.h_before.iter().enumerate() {
            let column: f64 = (0..m)
                .map(|j| self.inner.axial.weight[j] * content.fraction[cell(k, j, m)])
                .sum();
            volume += h * column;
        }
        2.0 * self.inner.axial.dz * self.geometry.radius_m() * volume
    }

    /// One implicit Euler step of the film content from the inputs at t to t + `step_s`.
    pub(super) fn advance_film(
        &mut self,
        kinematics: &Kinematics,
        step_s: f64,
    ) -> Result<(), FilmError> {
        self.inner.last_step = None;
        if !(step_s.is_finite() && step_s > 0.0) {
            return Err(FilmError::InvalidParameter {
                name: "step",
                value: step_s,
                reason: "the communication step must be finite and > 0",
            });
        }
        kinematics.validate(&self.geometry)?;
        let before = self.content_or_initial(kinematics.eccentricity_m);
        // The content sits where the last step's inputs said the journal would be (e + vΔt);
        // the input now differs by the master's extrapolation error, O(Δt²). Closing that gap
        // within this step would make it a squeeze at gap/Δt: harmless at Δt ≈ Δt_last,
        // a rupture of the whole film over a tiny step after a full one (an importer's
        // off-grid last step). So a step closes the gap at the rate of the step that left
        // it, the share Δt/Δt_last (≤ 1), and carries the rest; oil stays exactly conserved.
        let content_e = Vector2::from(before.eccentricity_m);
        let share = before.step_s.map_or(1.0, |last| (step_s / last).min(1.0));
        let after_e = content_e
            + (kinematics.eccentricity_m - content_e) * share
            + kinematics.velocity_m_s * step_s;
        let target = Kinematics {
            eccentricity_m: after_e,
            ..*kinematics
        };
        // e + vΔt must stay inside the clearance too.
        let (dir, frame) = self.frame_of(&target)?;
        self.swap_step_operator();
        self.prepare_operator(dir, &frame);
        let volume_before = self.content_volume(&before);
        let result = self.solve_step(&frame, &before, [after_e.x, after_e.y], step_s);
        self.swap_step_operator();
        let (fractions, flows, iterations) = match result {
            Ok(r) => r,
            Err(error) => {
                self.reset_warm_start();
                self.last = None;
                return Err(error);
            }
        };
        let after = FilmContent {
            fraction: fractions,
            eccentricity_m: [after_e.x, after_e.y],
            step_flows_m3_s: Some(flows),
            step_s: Some(step_s),
        };
        let volume_after = self.content_volume(&after);
        self.content = Some(after);
        self.inner.last_step = Some(FilmStep {
            step_s,
            volume_before_m3: volume_before,
            volume_after_m3: volume_after,
            side_flow_m3_s: flows[0],
            supply_flow_m3_s: flows[1],
            iterations,
        });
        Ok(())
    }

    /// The active-set solve of one step on the operator prepared at e¹ = `after_e`.
    /// Returns the new fractions, [side, supply] flows [m³/s] and the number of solves.
    fn solve_step(
        &mut self,
        frame: &Frame,
        before: &FilmContent,
        after_e: [f64; 2],
        step_s: f64,
    ) -> Result<(Vec<f64>, [f64; 2], usize), FilmError> {
        let inner = &mut *self.inner;
        let (n, m) = (inner.theta.n, inner.axial.m);
        let cells = n * m;
        let c = self.geometry.clearance_m;
        let mu = frame.viscosity_pa_s;
        let dz = inner.axial.dz;
        let ambient = self.options.ambient_pressure_pa;
        let tolerance = self.options.tolerance;
        let mc = &mut inner.mc;
        mc.faces(n);
        cell_integrals(&mc.faces, c, before.eccentricity_m, &mut mc.h_before);
        cell_integrals(&mc.faces, c, after_e, &mut mc.h_after);
        let coef = &inner.coef;
        let axial = &inner.axial;
        let mesh = &inner.theta;
        let supply = &inner.supply;
        let storage = 12.0 * mu * dz / step_s;
        let couette_scale = 6.0 * mu * frame.omega * dz;
        let forward = frame.omega >= 0.0;
        // Couette flux per unit fraction through face f: 6μωΔz (c + e_r cos ψ_f).
        let flux = |f: usize| couette_scale * (c + frame.e_r * mesh.cos_face[f]);
        let prev = |k: usize| if k == 0 { n - 1 } else { k - 1 };
        let next = |k: usize| if k + 1 == n { 0 } else { k + 1 };
        // The film reaching column k through its inflow face is refilled by the supply (a cut
        // link or a prescribed neighbour lies across it); likewise what leaves through its
        // outflow face goes into the supply.
        let fed_inflow = |k: usize| {
            if forward {
                supply.is_cut(prev(k)) || supply.is_prescribed(prev(k))
            } else {
                supply.is_cut(k) || supply.is_prescribed(next(k))
            }
        };
        let fed_outflow = |k: usize| {
            if forward {
                supply.is_cut(k) || supply.is_prescribed(next(k))
            } else {
                supply.is_cut(prev(k)) || supply.is_prescribed(prev(k))
            }
        };
        let rows = &mut mc.rows;
        rows.reset(n, m, forward);
        // The first active set: the cavity the content holds, and where the last evaluation
        // (a warm start, at this content and the inputs of a moment ago) found the full film
        // at p = 0, which is where it ruptures next. Only a start: the active set moves cells
        // either way until the step's own conditions hold.
        let ruptures = (self.warm && inner.cavitated.len() == cells).then_some(&inner.cavitated);
        for (cl, flag) in rows.cavitated.iter_mut().enumerate() {
            let rupture = ruptures.is_some_and(|cavitated| cavitated[cl]);
            *flag = !supply.is_prescribed(cl / m) && (before.fraction[cl] < 1.0 || rupture);
        }
        mc.unknown.resize(cells, 0.0);
        (*mc.guess).clone_from(&before.fraction);
        if mc.last_end == before.fraction && mc.last_start.len() == cells {
            // The last step's trend, carried over this one: the warm start of the front
            // fractions, and a cell that it fills starts full (half the steps otherwise spend
            // an active set on reopening the cells they fill).
            let ratio = step_s / mc.last_step_s;
            let trend = mc.guess.iter_mut().zip(&mc.last_end).zip(&mc.last_start);
            for (((guess, &end), &start), flag) in trend.zip(rows.cavitated.iter_mut()) {
                let extrapolated = end + ratio * (end - start);
                if end < 1.0 && extrapolated >= 1.0 {
                    *flag = false;
                }
                *guess = extrapolated.clamp(0.0, 1.0);
            }
        }
        let solver = &mut inner.ws.solver;
        let modes = &inner.modes;
        let max_solves = cells + 10;
        let mut linear_solves = 0;
        let mut separable_fresh = false;
        for solve in 1..=max_solves {
            let rows = &mut mc.rows;
            for k in 0..n {
                let s = coef.supply[k];
                if supply.is_prescribed(k) {
                    for j in 0..m {
                        rows.rhs[cell(k, j, m)] = axial.weight[j] * s * coef.supply_pressure_pa;
                    }
                    continue;
                }
                let d = coef.d[k];
                let inflow_fed = fed_inflow(k);
                let (outflow_face, inflow_face) = if forward { (k + 1, k) } else { (k, k + 1) };
                let (f_out, f_in) = (flux(outflow_face).abs(), flux(inflow_face).abs());
                let upstream = rows.upstream(k);
                for j in 0..m {
                    let here = cell(k, j, m);
                    let w = axial.weight[j];
                    let cavitated = rows.cavitated[here];
                    let mut b = w * s * coef.supply_pressure_pa + d * axial.row_sum[j] * ambient;
                    // θ of the cell and of its upstream neighbour: known (1 in full cells and
                    // across a supply edge) or unknown (cavitated).
                    let own_known = if cavitated { 0.0 } else { 1.0 };
                    let up_cavitated = !inflow_fed && rows.cavitated[cell(upstream, j, m)];
                    let up_known = if up_cavitated { 0.0 } else { 1.0 };
                    // Couette net outflow of the known fractions, written as the Reynolds
                    // source is (no cancellation against c when both are full).
                    let (a, bb) = if forward {
                        (own_known, up_known)
                    } else {
                        (up_known, own_known)
                    };
                    let couette_known = couette_scale
                        * (c * (a - bb)
                            + frame.e_r * (mesh.cos_face[k + 1] * a - mesh.cos_face[k] * bb));
                    b -= w * couette_known;
                    b += w * storage * before.fraction[here] * mc.h_before[k];
                    if cavitated {
                        rows.diag[here] = w * (f_out + storage * mc.h_after[k]);
                    } else {
                        b -= w * storage * mc.h_after[k];
                    }
                    rows.inflow[here] = if up_cavitated { w * f_in } else { 0.0 };
                    rows.rhs[here] = b;
                }
            }
            // The split solve on the Reynolds operator's own solver; the block solve where it
            // cannot (a solver failure, or the interface tolerance not met).
            let use_split = match mc.choice {
                SolverChoice::Cheaper => rows.split_is_cheaper(),
                #[cfg(test)]
                SolverChoice::Split => true,
                #[cfg(test)]
                SolverChoice::Block => false,
            };
            let mut split = None;
            if use_split {
                // The operator is new to the separable solver until its first prepare of this
                // step (an earlier set may have gone to the block solve).
                separable_fresh = solver
                    .prepare(coef, modes, &rows.cavitated, !separable_fresh)
                    .is_ok();
                if separable_fresh {
                    split = Some(solve_split(
                        rows,
                        coef,
                        axial,
                        modes,
                        solver,
                        &mut mc.split,
                        &mc.guess,
                        &mut mc.unknown,
                    ));
                }
            }
            linear_solves += split.map_or(0, |outcome| outcome.solves);
            if !split.is_some_and(|outcome| outcome.accepted) {
                mc.split.fallbacks += usize::from(split.is_some());
                linear_solves += 1;
                if let Err(error) =
                    solve_block(rows, coef, axial, supply, &mut mc.system, &mut mc.unknown)
                {
                    return Err(match error {
                        FilmError::NotConverged {
                            solver, residual, ..
                        } => FilmError::NotConverged {
                            solver,
                            iterations: solve,
                            residual,
                        },
                        other => other,
                    });
                }
            }
            // Branch-free, so that it vectorises.
            let p_scale = mc
                .unknown
                .iter()
                .zip(&mc.rows.cavitated)
                .fold(0.0_f64, |a, (x, &cavitated)| {
                    a.max(if cavitated { 0.0 } else { x.abs() })
                });
            let mut changed = false;
            let free_columns = (0..n).filter(|&k| !supply.is_prescribed(k));
            for cl in free_columns.flat_map(|k| k * m..(k + 1) * m) {
                let x = mc.unknown[cl];
                if mc.rows.cavitated[cl] && x > 1.0 + FRACTION_TOLERANCE {
                    mc.rows.cavitated[cl] = false;
                    changed = true;
                } else if !mc.rows.cavitated[cl] && x < -tolerance * p_scale {
                    mc.rows.cavitated[cl] = true;
                    changed = true;
                }
            }
            if changed {
                continue;
            }
            // Converged: the pressure (0 in the cavity) and the new fractions.
            let mut fraction = vec![1.0; cells];
            for (((&x, &cavitated), p), theta) in mc
                .unknown
                .iter()
                .zip(&mc.rows.cavitated)
                .zip(inner.pressure.iter_mut())
                .zip(fraction.iter_mut())
            {
                if cavitated {
                    *p = 0.0;
                    *theta = x.clamp(0.0, 1.0);
                } else {
                    *p = x;
                }
            }
            let p = &mc.unknown;
            let pressure_of = |cl: usize| if mc.rows.cavitated[cl] { 0.0 } else { p[cl] };
            // Flows in the units of the rows, then m³/s (folded half → whole film).
            let (mut side, mut fed) = (0.0, 0.0);
            for k in 0..n {
                let prescribed = supply.is_prescribed(k);
                let (outflow_face, inflow_face) = if forward { (k + 1, k) } else { (k, k + 1) };
                for j in 0..m {
                    let here = cell(k, j, m);
                    let w = axial.weight[j];
                    if prescribed {
                        // The supply keeps a prescribed cell full as its h changes.
                        fed +=
                            w * storage * (mc.h_after[k] - before.fraction[here] * mc.h_before[k]);
                        continue;
                    }
                    side += coef.d[k] * axial.row_sum[j] * (pressure_of(here) - ambient);
                    fed += w * coef.supply[k] * (coef.supply_pressure_pa - pressure_of(here));
                    if fed_inflow(k) {
                        fed += w * flux(inflow_face).abs();
                    }
                    if fed_outflow(k) {
                        let own = if mc.rows.cavitated[here] {
                            p[here]
                        } else {
                            1.0
                        };
                        fed -= w * flux(outflow_face).abs() * own;
                    }
                }
            }
            let scale = 2.0 * frame.radius_m / (12.0 * mu);
            mc.last_start.clone_from(&before.fraction);
            mc.last_end.clone_from(&fraction);
            mc.last_step_s = step_s;
            return Ok((fraction, [scale * side, scale * fed], linear_solves));
        }
        Err(FilmError::NotConverged {
            solver: "primal-dual active set (mass-conserving film)",
            iterations: max_solves,
            residual: f64::NAN,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::physics::{BearingGeometry, Cavitation, FiniteMesh, FiniteOptions, Supply};

    /// A whirling, squeezing orbit: ε = 0.5 + 0.35 sin(1.7 ω_w t) at the angle ω_w t.
    fn orbit(g: &BearingGeometry, whirl: f64, t: f64, omega: f64) -> Kinematics {
        let c = g.clearance_m;
        let a = 1.7 * whirl;
        let eps = 0.5 + 0.35 * (a * t).sin();
        let deps = 0.35 * a * (a * t).cos();
        let (s, co) = (whirl * t).sin_cos();
        Kinematics::new(
            [eps * c * co, eps * c * s],
            [
                c * (deps * co - eps * whirl * s),
                c * (deps * s + eps * whirl * co),
            ],
            omega,
        )
    }

    /// The split solve (separable solves, upwind sweeps, GMRES on the front fractions) against
    /// the direct block-cyclic solve of the same steps (an independent method on the same
    /// equations): fractions and pressures agree to round-off along whirling, squeezing
    /// orbits with each supply, both senses of rotation and open or closed ends, and the split
    /// path is the one taken (no fallback).
    #[test]
    fn split_solve_matches_the_block_solve() {
        let g = BearingGeometry::paper(0.5);
        let grooves = Supply::AxialGrooves {
            pressure_pa: 3e5,
            count: 2,
            angle_rad: 0.4,
            width_rad: 0.35,
        };
        let cases = [
            (Supply::None, 1e5, 300.0),
            (Supply::MaxFilmLine { pressure_pa: 2e5 }, 0.0, 300.0),
            (grooves, 0.0, -300.0),
            (grooves, 1e5, 40.0),
        ];
        for (supply, ambient, omega) in cases {
            let options = FiniteOptions {
                n_theta: 48,
                n_z: 12,
                mesh: FiniteMesh::Uniform,
                cavitation: Cavitation::MassConserving,
                supply,
                ambient_pressure_pa: ambient,
                initial_fill: 0.7,
                ..FiniteOptions::default()
            };
            let mut split = Finite::new(g, options).unwrap();
            let mut block = Finite::new(g, options).unwrap();
            split.inner.mc.choice = SolverChoice::Split;
            block.inner.mc.choice = SolverChoice::Block;
            let whirl = 100.0;
            let step = 2e-4;
            let (mut worst_fraction, mut worst_pressure, mut fronts) = (0.0_f64, 0.0_f64, 0);
            for i in 0..150 {
                let k = orbit(&g, whirl, i as f64 * step, omega);
                split.advance_film(&k, step).unwrap();
                block.advance_film(&k, step).unwrap();
                let (a, b) = (
                    split.film_fractions().unwrap(),
                    block.film_fractions().unwrap(),
                );
                worst_fraction = a
                    .iter()
                    .zip(b)
                    .fold(worst_fraction, |w, (x, y)| w.max((x - y).abs()));
                let p_max = block
                    .inner
                    .pressure
                    .iter()
                    .fold(1.0_f64, |w, p| w.max(p.abs()));
                worst_pressure = split
                    .inner
                    .pressure
                    .iter()
                    .zip(&block.inner.pressure)
                    .fold(worst_pressure, |w, (x, y)| w.max((x - y).abs() / p_max));
                fronts += split.inner.mc.split.interface_len();
            }
            println!("{supply:?} {ambient} {omega}: fractions {worst_fraction:e}, pressures {worst_pressure:e}, interface cells {fronts}");
            assert!(
                split.inner.mc.split.fallbacks == 0,
                "{supply:?}: {} fallbacks",
                split.inner.mc.split.fallbacks
            );
            assert!(fronts > 0, "{supply:?}: no reformation front was crossed");
            assert!(
                worst_fraction < 1e-10,
                "{supply:?}: fractions differ by {worst_fraction:e}"
            );
            assert!(
                worst_pressure < 1e-10,
                "{supply:?}: pressures differ by {worst_pressure:e}"
            );
        }
    }
}
