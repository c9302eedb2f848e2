//! Cavitation: the linear solve (Clip) and the complementarity problem (Reynolds).
//!
//! Reynolds: find p with p ≥ 0, r = A p − b ≥ 0, p·r = 0 (cell by cell; b includes the ends'
//! source d_k t_j p_a, assemble.rs), the discrete Swift–Stieber condition (the variational
//! form of Christopherson's p ≥ 0 problem). A is a symmetric M-matrix, so the primal–dual
//! active-set method (Hintermüller, Ito & Kunisch, SIAM J. Optim. 13 (2002) 865–888, which is
//! a semi-smooth Newton method on min(p, r) = 0) converges
//! in finitely many steps from any start and monotonically after the first. Each step solves the
//! free cells' system exactly (separable.rs), p = 0 on the cavitated cells, and moves to the
//! cavitated set the free cells with p < 0 and back the cavitated cells with r < 0. Warm-started
//! from the previous call's cavitated set, a slowly moving trajectory needs one or two steps.

use super::assemble::{apply, cell, source, Columns};
use super::mesh::AxialMesh;
use super::modes::AxialModes;
use super::separable::{Rhs, Separable};
use crate::physics::FilmError;

/// Scratch buffers of the solver (sized on first use, then reused).
#[derive(Debug, Clone, Default)]
pub(super) struct Workspace {
    pub solver: Separable,
    /// A·p in cell order.
    pub ax: Vec<f64>,
    /// Per column: β_k + supply_k p_supply (the source is w_j times this) and d_k p_a (the
    /// ends' source is t_j times this; empty when p_a = 0).
    pub source: Vec<f64>,
    pub ends: Vec<f64>,
    /// Cells leaving the cavitated set in this active-set step.
    reopened: Vec<usize>,
}

impl Workspace {
    /// The per-column source of `coef` (see `Columns::column_source` and `end_source`).
    fn fill_source(&mut self, coef: &Columns) {
        let n = coef.beta.len();
        self.source.clear();
        self.source.extend((0..n).map(|k| coef.column_source(k)));
        self.ends.clear();
        if coef.ambient_pa != 0.0 {
            self.ends.extend((0..n).map(|k| coef.end_source(k)));
        }
    }

    /// Solves A p = b (the source of `fill_source`) on the free cells, p = 0 on the cavitated
    /// ones, leaving the solver prepared for further solves on the same set.
    /// `new_coefficients`: `coef` changed since the last call.
    fn solve_on_set(
        &mut self,
        coef: &Columns,
        modes: &AxialModes,
        cavitated: &[bool],
        new_coefficients: bool,
        p: &mut [f64],
    ) -> Result<(), FilmError> {
        self.solver
            .prepare(coef, modes, cavitated, new_coefficients)?;
        let rhs = Rhs::Source {
            weighted: &self.source,
            ends: &self.ends,
        };
        self.solver.solve(modes, rhs, p);
        Ok(())
    }
}

/// Solves A p = b on the free cells (`cavitated[c] == false`) of `coef` (`new_coefficients`:
/// not those the solver was last prepared for), p = 0 on the cavitated ones, leaving the
/// solver prepared for further solves on the set.
pub(super) fn solve_free(
    ws: &mut Workspace,
    coef: &Columns,
    modes: &AxialModes,
    cavitated: &[bool],
    new_coefficients: bool,
    p: &mut [f64],
) -> Result<(), FilmError> {
    ws.fill_source(coef);
    ws.solve_on_set(coef, modes, cavitated, new_coefficients, p)
}

/// Largest violation of the complementarity conditions, relative to the scales of p and b:
/// max over cells of (−p)/max|p|, (−r)/max|b| and |p·r|/(max|p|·max|b|).
pub(super) fn complementarity_violation(
    ws: &mut Workspace,
    coef: &Columns,
    axial: &AxialMesh,
    p: &[f64],
) -> f64 {
    ws.ax.resize(p.len(), 0.0);
    apply(coef, axial, p, &mut ws.ax);
    let p_scale = p.iter().fold(0.0_f64, |a, v| a.max(v.abs()));
    let b_scale = (0..p.len()).fold(0.0_f64, |a, c| a.max(source(coef, axial, c).abs()));
    let mut worst = 0.0_f64;
    for (c, &pc) in p.iter().enumerate() {
        let r = ws.ax[c] - source(coef, axial, c);
        if p_scale > 0.0 {
            worst = worst.max(-pc / p_scale);
        }
        if b_scale > 0.0 {
            worst = worst.max(-r / b_scale);
            if p_scale > 0.0 {
                worst = worst.max((pc * r).abs() / (p_scale * b_scale));
            }
        }
    }
    worst
}

/// max |v| (0 for none), in four independent lanes: a single running maximum would chain every
/// comparison on the one before.
fn max_abs(values: &[f64]) -> f64 {
    let mut lanes = [0.0_f64; 4];
    let mut chunks = values.chunks_exact(4);
    for chunk in &mut chunks {
        for (lane, v) in lanes.iter_mut().zip(chunk) {
            *lane = lane.max(v.abs());
        }
    }
    let tail = chunks
        .remainder()
        .iter()
        .fold(0.0_f64, |a, v| a.max(v.abs()));
    lanes.iter().fold(tail, |a, &v| a.max(v))
}

/// Primal–dual active-set solve of the complementarity problem, starting from `cavitated`
/// (updated in place). The cells flagged in `locked` (empty: none) stay cavitated whatever
/// their residual (the mass-conserving film's cavity, whose content is not full). Returns the
/// number of linear solves.
#[allow(clippy::too_many_arguments)]
pub(super) fn solve_reynolds(
    ws: &mut Workspace,
    coef: &Columns,
    axial: &AxialMesh,
    modes: &AxialModes,
    tolerance: f64,
    locked: &[bool],
    new_coefficients: bool,
    cavitated: &mut [bool],
    p: &mut [f64],
) -> Result<usize, FilmError> {
    let cells = p.len();
    let is_locked = |c: usize| locked.get(c).copied().unwrap_or(false);
    for (c, flag) in cavitated.iter_mut().enumerate() {
        *flag |= is_locked(c);
    }
    let n = coef.g.len();
    let m = axial.m;
    // Monotone convergence bounds the count by the number of cells; the margin covers a first
    // step from a poor warm start.
    let max_solves = cells + 10;
    ws.fill_source(coef);
    // max |b| over cells.
    let b_scale = (0..n * m).fold(0.0_f64, |a, c| a.max(source(coef, axial, c).abs()));
    let mut worst = f64::INFINITY;
    for solve in 1..=max_solves {
        ws.solve_on_set(coef, modes, cavitated, solve == 1 && new_coefficients, p)?;
        let p_scale = max_abs(p);
        let mut changed = false;
        worst = 0.0;
        // Cavitated cells come back where r = A p − b < 0: on the partly cavitated columns r is
        // the solver's capacitance load; on a wholly cavitated column (p = 0 in it) only the θ
        // neighbours and the source contribute,
        // r_kj = −w_j (g_k p_k+1,j + g_k−1 p_k−1,j + source_k) − t_j d_k p_a.
        let partial = ws.solver.partial_cells();
        let residuals = ws.solver.residuals();
        let threshold = -tolerance * b_scale;
        ws.reopened.clear();
        for (&c, &r) in partial.iter().zip(residuals) {
            if r < threshold && !is_locked(c) {
                worst = worst.max(-r / b_scale);
                ws.reopened.push(c);
            }
        }
        for k in (0..n).filter(|&k| ws.solver.is_removed(k)) {
            let prev = if k == 0 { n - 1 } else { k - 1 };
            let next = if k + 1 == n { 0 } else { k + 1 };
            let (g_next, g_prev, source) = (coef.g[k], coef.g[prev], ws.source[k]);
            let end = ws.ends.get(k).copied().unwrap_or(0.0);
            let (p_next, p_prev) = (&p[next * m..(next + 1) * m], &p[prev * m..(prev + 1) * m]);
            for (j, ((w, pn), pp)) in axial.weight.iter().zip(p_next).zip(p_prev).enumerate() {
                let r = -w * (g_next * pn + g_prev * pp + source) - axial.row_sum[j] * end;
                if r < threshold && !is_locked(cell(k, j, m)) {
                    worst = worst.max(-r / b_scale);
                    ws.reopened.push(cell(k, j, m));
                }
            }
        }
        for (flag, &pc) in cavitated.iter_mut().zip(p.iter()) {
            if !*flag && pc < -tolerance * p_scale {
                *flag = true;
                changed = true;
                worst = worst.max(-pc / p_scale);
            }
        }
        for &c in &ws.reopened {
            cavitated[c] = false;
            changed = true;
        }
        if !changed {
            // What is left negative is within the tolerance: report p ≥ 0 exactly.
            for v in p.iter_mut() {
                *v = v.max(0.0);
            }
            return Ok(solve);
        }
    }
    Err(FilmError::NotConverged {
        solver: "primal-dual active set (Reynolds cavitation)",
        iterations: max_solves,
        residual: worst,
    })
}
