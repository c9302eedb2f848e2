//! Derivatives of the discrete force, by the adjoint of the discrete solution.
//!
//! With the cavitated set held fixed the free cells satisfy A p = b (b including the ends'
//! source d_k t_j p_a, which moves with d_k), so along any direction x
//! dp/dx = A⁻¹ (db/dx − dA/dx · p) on the free cells (0 on the cavitated ones). The force is
//! F_i = g_iᵀ p, with weights g_i that move only with a graded mesh, and A is symmetric, so
//!
//!   dF_i/dx = λ_iᵀ (db/dx − dA/dx · p) + (dg_i/dx)ᵀ p,   A_FF λ_i = g_i on the free cells,
//!
//! and the two adjoint solves (i = r, t) serve every direction. For Clip, p = max(0, p_lin):
//! dp = mask · dp_lin on the whole (uncavitated) system, so the adjoint's right-hand side is
//! the weights masked where p_lin ≤ 0.
//!
//! The set is fixed because the force is differentiable except where a cell changes state; the
//! result is the one-sided derivative on the current set.

use super::assemble::{apply, force, Columns, Frame, Perturbation};
use super::complementarity::Workspace;
use super::mesh::{AxialMesh, ThetaMesh};
use super::modes::AxialModes;
use super::separable::Rhs;
use super::supply::{self, SupplyCells};

/// The adjoint fields and buffers for the derivatives.
#[derive(Debug, Clone, Default)]
pub(super) struct Adjoint {
    /// λ_r, λ_t in cell order (0 on cavitated cells).
    lambda: [Vec<f64>; 2],
    dcoef: Columns,
    ax: Vec<f64>,
    weights: Vec<f64>,
}

/// The solution being differentiated.
pub(super) struct Solution<'a> {
    pub coef: &'a Columns,
    /// Solution of the linear system that was solved (p itself for Reynolds, p_lin for Clip).
    pub linear: &'a [f64],
    /// The returned pressure (what the force sums).
    pub pressure: &'a [f64],
    /// Clip only: zero dp where the linear solution was clipped.
    pub clipped: bool,
    /// The supply's prescribed cells and cut links (held fixed, like the cavitated set).
    pub supply: &'a SupplyCells,
}

impl Adjoint {
    /// Solves for λ_r and λ_t with the solver `ws` left prepared by the last pressure solve.
    pub fn solve(
        &mut self,
        ws: &mut Workspace,
        modes: &AxialModes,
        axial: &AxialMesh,
        solution: &Solution,
    ) {
        let cells = solution.linear.len();
        let m = axial.m;
        for (lambda, column) in self
            .lambda
            .iter_mut()
            .zip([&solution.coef.force_r, &solution.coef.force_t])
        {
            lambda.resize(cells, 0.0);
            // g_kj = 2 w_j force_k: F_loc = Σ 2 w_j p_kj force_k (assemble::force).
            self.weights.clear();
            if solution.clipped {
                self.weights.extend((0..cells).map(|c| {
                    if solution.linear[c] > 0.0 {
                        2.0 * axial.weight[c % m] * column[c / m]
                    } else {
                        0.0
                    }
                }));
                ws.solver.solve(modes, Rhs::Cells(&self.weights), lambda);
            } else {
                self.weights.extend(column.iter().map(|f| 2.0 * f));
                ws.solver
                    .solve(modes, Rhs::Separable(&self.weights), lambda);
            }
        }
    }

    /// dF_loc/dx (line-of-centres components) along `direction`; needs `solve` first.
    pub fn force_derivative(
        &mut self,
        mesh: &ThetaMesh,
        axial: &AxialMesh,
        frame: &Frame,
        solution: &Solution,
        direction: Perturbation,
    ) -> [f64; 2] {
        let cells = solution.linear.len();
        self.dcoef.fill_derivative(mesh, axial, frame, direction);
        supply::impose_derivative(solution.supply, mesh, direction, &mut self.dcoef);
        self.ax.resize(cells, 0.0);
        apply(&self.dcoef, axial, solution.linear, &mut self.ax);
        let mut d = force(&self.dcoef, axial, solution.pressure);
        let m = axial.m;
        let dcoef = &self.dcoef;
        for (k, ((ax, radial), tangential)) in self
            .ax
            .chunks_exact(m)
            .zip(self.lambda[0].chunks_exact(m))
            .zip(self.lambda[1].chunks_exact(m))
            .enumerate()
        {
            // db − dA p on column k (assemble::source, column by column; the ends' source
            // d_k t_j p_a moves with d_k, i.e. with h³ at the cell centre).
            let (db, db_end) = (dcoef.column_source(k), dcoef.end_source(k));
            for j in 0..m {
                let rhs = axial.weight[j] * db + axial.row_sum[j] * db_end - ax[j];
                d[0] += radial[j] * rhs;
                d[1] += tangential[j] * rhs;
            }
        }
        d
    }
}
