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

use super::assemble::{apply, Columns, Frame, Perturbation};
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
    /// Per θ column k, for λ_r and λ_t: Σ_j w_j λ_kj and Σ_j t_j λ_kj (t_j the axial row
    /// sums), so the source's part of every direction costs n, not n·m.
    lambda_columns: [Vec<[f64; 2]>; 2],
    /// Per θ column k: Σ_j 2 w_j p_kj, the pressure's share in F (assemble::force).
    pressure_columns: Vec<f64>,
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
        self.pressure_columns.clear();
        self.pressure_columns
            .extend(solution.pressure.chunks_exact(m).map(|column| {
                column
                    .iter()
                    .zip(&axial.weight)
                    .map(|(p, w)| 2.0 * w * p)
                    .sum::<f64>()
            }));
        for (sums, lambda) in self.lambda_columns.iter_mut().zip(&self.lambda) {
            sums.clear();
            sums.extend(lambda.chunks_exact(m).map(|column| {
                column
                    .iter()
                    .zip(axial.weight.iter().zip(&axial.row_sum))
                    .fold([0.0; 2], |[w, t], (l, (wj, tj))| [w + wj * l, t + tj * l])
            }));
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
        self.dcoef.fill_derivative(mesh, axial, frame, direction);
        supply::impose_derivative(solution.supply, mesh, direction, &mut self.dcoef);
        let dcoef = &self.dcoef;
        // dg: the force weights move with a graded mesh.
        let mut d = self
            .pressure_columns
            .iter()
            .enumerate()
            .fold([0.0; 2], |[r, t], (k, p)| {
                [r + p * dcoef.force_r[k], t + p * dcoef.force_t[k]]
            });
        // db: per column, w_j db_k + t_j db_end_k (assemble::source; the ends' source
        // d_k t_j p_a moves with d_k, i.e. with h³ at the cell centre).
        for (i, sums) in self.lambda_columns.iter().enumerate() {
            d[i] += sums.iter().enumerate().fold(0.0, |a, (k, [w, t])| {
                a + w * dcoef.column_source(k) + t * dcoef.end_source(k)
            });
        }
        // − dA p: the velocities and ω move only the source, so their pass over the cells is
        // skipped.
        let operator_moves = [&dcoef.g, &dcoef.d, &dcoef.supply]
            .iter()
            .any(|column| column.iter().any(|&v| v != 0.0));
        if operator_moves {
            self.ax.resize(solution.linear.len(), 0.0);
            apply(dcoef, axial, solution.linear, &mut self.ax);
            for (i, lambda) in self.lambda.iter().enumerate() {
                d[i] -= lambda
                    .iter()
                    .zip(&self.ax)
                    .map(|(l, ax)| l * ax)
                    .sum::<f64>();
            }
        }
        d
    }
}
