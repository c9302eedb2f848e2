//! Cavitation: the linear solve (Clip) and the complementarity problem (Reynolds).
//!
//! Reynolds: find p with p ≥ 0, r = A p − b ≥ 0, p·r = 0 (cell by cell), the discrete
//! Swift–Stieber condition (the variational form of Christopherson's p ≥ 0 problem). A is a
//! symmetric M-matrix, so the primal–dual active-set method (Hintermüller, Ito & Kunisch, SIAM
//! J. Optim. 13 (2002) 865–888, which is a semi-smooth Newton method on min(p, r) = 0) converges
//! in finitely many steps from any start and monotonically after the first. Each step solves the
//! free cells' system exactly (envelope.rs), p = 0 on the cavitated cells, and moves to the
//! cavitated set the free cells with p < 0 and back the cavitated cells with r < 0. Warm-started
//! from the previous call's cavitated set, a slowly moving trajectory needs one or two steps.

use super::assemble::{apply, cell, source, Columns};
use super::envelope::{for_each_neighbour, Envelope, NOT_FREE};
use super::mesh::AxialMesh;
use crate::physics::FilmError;

/// Scratch buffers of the solver (sized on first use, then reused).
#[derive(Debug, Clone, Default)]
pub(super) struct Workspace {
    pub env: Envelope,
    /// Right-hand side / solution in unknown order.
    pub x: Vec<f64>,
    /// A·p in cell order.
    pub ax: Vec<f64>,
}

/// Assembles A restricted to the free cells into `env` (already built) and factors it.
fn assemble_and_factor(
    env: &mut Envelope,
    coef: &Columns,
    axial: &AxialMesh,
) -> Result<(), FilmError> {
    let n = coef.g.len();
    let m = axial.m;
    for u in 0..env.len() {
        let c = env.order[u];
        let (k, j) = (c / m, c % m);
        let prev = if k == 0 { n - 1 } else { k - 1 };
        let w = axial.weight[j];
        env.add(
            u,
            u,
            w * (coef.g[k] + coef.g[prev] + coef.supply[k]) + coef.d[k] * axial.diag[j],
        );
        for_each_neighbour(c, n, m, |nb| {
            let v = env.index[nb];
            if v == NOT_FREE || v >= u {
                return;
            }
            let (kb, jb) = (nb / m, nb % m);
            let value = if kb == k {
                coef.d[k] * axial.off[j.min(jb)]
            } else if kb == prev {
                -w * coef.g[prev]
            } else {
                -w * coef.g[k]
            };
            env.add(u, v, value);
        });
    }
    env.factor().map_err(|e| FilmError::NotConverged {
        solver: "envelope Cholesky (non-positive pivot)",
        iterations: 0,
        residual: e.pivot,
    })
}

/// Factors A on the free cells (`cavitated[c] == false`) and solves A p = b there; p = 0 on the
/// cavitated cells.
pub(super) fn solve_free(
    ws: &mut Workspace,
    coef: &Columns,
    axial: &AxialMesh,
    cavitated: &[bool],
    p: &mut [f64],
) -> Result<(), FilmError> {
    let n = coef.g.len();
    ws.env.build(n, axial.m, cavitated);
    assemble_and_factor(&mut ws.env, coef, axial)?;
    let len = ws.env.len();
    ws.x.resize(len, 0.0);
    for u in 0..len {
        ws.x[u] = source(coef, axial, ws.env.order[u]);
    }
    ws.env.solve(&mut ws.x);
    p.fill(0.0);
    for u in 0..len {
        p[ws.env.order[u]] = ws.x[u];
    }
    Ok(())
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

/// Primal–dual active-set solve of the complementarity problem, starting from `cavitated`
/// (updated in place). Returns the number of linear solves.
pub(super) fn solve_reynolds(
    ws: &mut Workspace,
    coef: &Columns,
    axial: &AxialMesh,
    tolerance: f64,
    cavitated: &mut [bool],
    p: &mut [f64],
) -> Result<usize, FilmError> {
    let cells = p.len();
    let n = coef.g.len();
    let m = axial.m;
    // Monotone convergence bounds the count by the number of cells; the margin covers a first
    // step from a poor warm start.
    let max_solves = cells + 10;
    let b_scale = (0..cells).fold(0.0_f64, |a, c| a.max(source(coef, axial, c).abs()));
    let mut worst = f64::INFINITY;
    for solve in 1..=max_solves {
        solve_free(ws, coef, axial, cavitated, p)?;
        ws.ax.resize(cells, 0.0);
        apply(coef, axial, p, &mut ws.ax);
        let p_scale = p.iter().fold(0.0_f64, |a, v| a.max(v.abs()));
        let mut changed = false;
        worst = 0.0;
        for k in 0..n {
            for j in 0..m {
                let c = cell(k, j, m);
                if cavitated[c] {
                    let r = ws.ax[c] - source(coef, axial, c);
                    if r < -tolerance * b_scale {
                        cavitated[c] = false;
                        changed = true;
                        worst = worst.max(-r / b_scale);
                    }
                } else if p[c] < -tolerance * p_scale {
                    cavitated[c] = true;
                    changed = true;
                    worst = worst.max(-p[c] / p_scale);
                }
            }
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
