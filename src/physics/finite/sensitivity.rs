//! Derivatives of the discrete force, by differentiating the discrete solution.
//!
//! With the cavitated set held fixed the free cells satisfy A p = b, so along any direction x
//! dp/dx = A⁻¹ (db/dx − dA/dx · p) on the free cells (0 on the cavitated ones), solved with the
//! factorisation the last solve left behind. (For Clip, p = max(0, p_lin): the linear solution is
//! differentiated and masked where it is clipped.) The force is linear in p with weights that
//! move only with a graded mesh: dF = Σ f_c dp_c + Σ (df_c/dx) p_c.
//!
//! The set is fixed because the force is differentiable except where a cell changes state; the
//! result is the one-sided derivative on the current set.

use super::assemble::{apply, force, source, Columns, Direction, Frame};
use super::complementarity::Workspace;
use super::mesh::{AxialMesh, ThetaMesh};
use super::supply::{self, Layout};

/// Buffers for the sensitivity solves.
#[derive(Debug, Clone, Default)]
pub(super) struct Scratch {
    pub dcoef: Columns,
    pub dp: Vec<f64>,
}

/// The solution being differentiated.
pub(super) struct Solution<'a> {
    pub coef: &'a Columns,
    /// Solution of the factored linear system (p itself for Reynolds, p_lin for Clip).
    pub linear: &'a [f64],
    /// The returned pressure (what the force sums).
    pub pressure: &'a [f64],
    /// Clip only: zero dp where the linear solution was clipped.
    pub clipped: bool,
    /// The supply's prescribed cells and cut links (held fixed, like the cavitated set).
    pub supply: &'a Layout,
}

/// dF_loc/dx (line-of-centres components) along `direction`.
pub(super) fn force_derivative(
    ws: &mut Workspace,
    scratch: &mut Scratch,
    mesh: &ThetaMesh,
    axial: &AxialMesh,
    frame: &Frame,
    solution: &Solution,
    direction: Direction,
) -> [f64; 2] {
    let cells = solution.linear.len();
    scratch.dcoef.fill_derivative(mesh, axial, frame, direction);
    supply::impose_derivative(solution.supply, mesh, direction, &mut scratch.dcoef);
    ws.ax.resize(cells, 0.0);
    apply(&scratch.dcoef, axial, solution.linear, &mut ws.ax);
    let len = ws.env.len();
    ws.x.resize(len, 0.0);
    for u in 0..len {
        let c = ws.env.order[u];
        ws.x[u] = source(&scratch.dcoef, axial, c) - ws.ax[c];
    }
    ws.env.solve(&mut ws.x);
    scratch.dp.clear();
    scratch.dp.resize(cells, 0.0);
    for u in 0..len {
        let c = ws.env.order[u];
        if !solution.clipped || solution.linear[c] > 0.0 {
            scratch.dp[c] = ws.x[u];
        }
    }
    let a = force(solution.coef, axial, &scratch.dp);
    let b = force(&scratch.dcoef, axial, solution.pressure);
    [a[0] + b[0], a[1] + b[1]]
}
