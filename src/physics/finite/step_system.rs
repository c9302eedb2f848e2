//! The linear system of one active set of the mass-conserving step, and its two solvers.
//!
//! With the active set fixed the unknowns are p on the full cells and θ on the cavitated ones
//! (mass_conserving.rs has the balance of a cell). The system has a structure worth using:
//!
//! * a **full row** is the Reynolds row of assemble.rs with p = 0 on the cavitated cells and a
//!   known right-hand side, except at a reformation front, where the row's upstream neighbour
//!   is an unfed cavitated cell: the Couette inflow w F_in θ_up then carries that neighbour's
//!   unknown fraction;
//! * a **cavitated row** is the upwind transport equation
//!   w (F_out + S H¹) θ = known + w F_in θ_up + (pressure flow in from its full neighbours),
//!   lower-triangular along each axial row in the direction of the flow.
//!
//! `solve_split` therefore needs only the Reynolds operator's own solver (separable.rs, the one
//! `reynolds` uses) and upwind sweeps: for the fractions x on the interface R (the cavitated
//! cells just upstream of a front) the full rows give p(x) by one separable solve and the
//! sweeps give θ(p), and the fixed point x = θ(p(x))_R is a linear system of |R| unknowns (a
//! few per axial row and front) that GMRES solves in a handful of iterations, each one
//! separable solve: the step costs a few `reynolds` solves where a direct solve of the
//! unsymmetric system costs m³ per column.
//!
//! `solve_block` assembles the whole system into one block-cyclic solve (cyclic_block.rs): the
//! independent reference of the tests, and the fallback should GMRES not reach its tolerance.

use super::assemble::{cell, Columns};
use super::cyclic_block::CyclicBlockTridiagonal;
use super::mesh::AxialMesh;
use super::modes::AxialModes;
use super::separable::{Rhs, Separable};
use super::supply::SupplyCells;
use crate::physics::FilmError;

/// GMRES stops when the fixed-point residual on the interface (film fractions, O(1)) is below
/// this: far below anything physical, near the round-off of the separable solve.
const INTERFACE_TOLERANCE: f64 = 1e-13;
/// The split solution is accepted when its interface fractions agree this well with the
/// sweep's (otherwise the block solve redoes the set).
const INTERFACE_ACCEPT: f64 = 1e-11;
/// No interface index.
const NONE: usize = usize::MAX;

/// The rows of one active set, in the units of the Reynolds rows (assemble.rs).
#[derive(Debug, Clone, Default)]
pub(super) struct StepRows {
    n: usize,
    m: usize,
    /// The film moves toward increasing k (ω ≥ 0).
    forward: bool,
    /// Per cell: cavitated (unknown θ, p = 0) in this active set.
    pub cavitated: Vec<bool>,
    /// Known terms of every row.
    pub rhs: Vec<f64>,
    /// Cavitated rows: the coefficient of their own θ, w (F_out + S H¹).
    pub diag: Vec<f64>,
    /// w F_in where the row couples to its upstream neighbour's unknown θ (that neighbour
    /// cavitated and its film not refilled by a supply on the way), else 0.
    pub inflow: Vec<f64>,
}

/// Buffers of the split solver (sized on first use, then reused).
#[derive(Debug, Clone, Default)]
pub(super) struct SplitWorkspace {
    /// The cavitated cells upstream of a front, and each cell's index among them (or NONE).
    interface: Vec<usize>,
    index: Vec<usize>,
    b: Vec<f64>,
    p: Vec<f64>,
    theta: Vec<f64>,
    /// Krylov basis (|R| each), the pressure of each basis vector in mode space (the
    /// separable solver's `mode_solution`), the Hessenberg matrix (column-major,
    /// (iterations + 1) each), Givens rotations, residuals.
    basis: Vec<Vec<f64>>,
    basis_modes: Vec<Vec<f64>>,
    /// p(x0) in mode space, and a basis vector's pressure on the cells the sweep reads.
    start_modes: Vec<f64>,
    basis_pressure: Vec<f64>,
    hessenberg: Vec<Vec<f64>>,
    rotations: Vec<(f64, f64)>,
    g: Vec<f64>,
    x0: Vec<f64>,
    work: Vec<f64>,
    plan: SweepPlan,
    /// Active sets the split solve handed to the block solve (a count for the tests).
    pub fallbacks: usize,
}

impl SplitWorkspace {
    /// The size of the last interface (cavitated cells just upstream of a front).
    #[cfg(test)]
    pub fn interface_len(&self) -> usize {
        self.interface.len()
    }
}

/// What the split solve found, for the caller's bookkeeping.
#[derive(Debug, Clone, Copy)]
pub(super) struct SplitOutcome {
    /// Separable solves used.
    pub solves: usize,
    /// Whether the solution met the interface tolerance (if not, `unknown` is not written).
    pub accepted: bool,
}

/// The cavitated rows in the order the sweep solves them, planned once per active set: the
/// sweep runs a few times per set (once per GMRES iteration), and most cavitated cells have no
/// full neighbour to take a pressure flow from.
#[derive(Debug, Clone, Default)]
struct SweepPlan {
    /// Per cavitated cell of an axial row that has a start, in sweep order: the cell, the
    /// upstream cell whose θ flows into it (NONE: none), and the end of its couplings.
    order: Vec<(usize, usize, usize)>,
    /// (full neighbour, coefficient) of the pressure flows into each cell, consecutive.
    couplings: Vec<(usize, f64)>,
    /// Axial rows that are one cavity all round, fed only by itself (solved in closed form).
    rings: Vec<usize>,
    /// The θ columns of the full cells the sweep reads p on (ascending): the GMRES iterations
    /// transform their pressures back to cells there only. `read`: per column, whether it is one.
    pressure_columns: Vec<usize>,
    read: Vec<bool>,
}

impl StepRows {
    pub fn reset(&mut self, n: usize, m: usize, forward: bool) {
        self.n = n;
        self.m = m;
        self.forward = forward;
        for v in [&mut self.rhs, &mut self.diag, &mut self.inflow] {
            v.clear();
            v.resize(n * m, 0.0);
        }
        self.cavitated.resize(n * m, false);
    }

    /// Whether the split solve of this active set should cost less than the block solve.
    /// The split solve's price is the capacitance system of the cavitated cells in partly
    /// cavitated columns (|P|³/6 to factor, |P|² m to form) and about eight separable solves
    /// (2 n m² + 2 |P|² each, GMRES taking about six iterations at a contraction near 0.03);
    /// the block solve's about 3 n m³ in the same units (both calibrated on the bench's
    /// orbits). A cavity closed off from both ends (ambient_pressure > 0 refills the end rows)
    /// makes |P| the whole cavity and the block solve the cheaper one.
    pub fn split_is_cheaper(&self) -> bool {
        let (n, m) = (self.n as f64, self.m);
        let partial: usize = self
            .cavitated
            .chunks_exact(m)
            .map(|column| column.iter().filter(|&&c| c).count())
            .filter(|&count| count < m)
            .sum();
        let (p, m) = (partial as f64, m as f64);
        let split = p * p * p / 6.0 + p * p * m + 8.0 * (2.0 * n * m * m + 2.0 * p * p);
        split < 3.0 * n * m * m * m
    }

    fn prev(&self, k: usize) -> usize {
        if k == 0 {
            self.n - 1
        } else {
            k - 1
        }
    }

    fn next(&self, k: usize) -> usize {
        if k + 1 == self.n {
            0
        } else {
            k + 1
        }
    }

    /// The θ column the film comes from into column k.
    pub fn upstream(&self, k: usize) -> usize {
        if self.forward {
            self.prev(k)
        } else {
            self.next(k)
        }
    }

    /// The column k reached `t` columns downstream of column `start`.
    fn downstream(&self, start: usize, t: usize) -> usize {
        if self.forward {
            (start + t) % self.n
        } else {
            (start + self.n - t % self.n) % self.n
        }
    }

    /// The pressure flow into cavitated cell (k, j) from its full neighbours (p = 0 on the
    /// cavitated ones): `couple(neighbour, coefficient)` for each, the flow being
    /// Σ coefficient · p[neighbour].
    fn full_neighbours(
        &self,
        coef: &Columns,
        axial: &AxialMesh,
        k: usize,
        j: usize,
        mut couple: impl FnMut(usize, f64),
    ) {
        let m = self.m;
        let (prev, next) = (self.prev(k), self.next(k));
        let (w, d) = (axial.weight[j], coef.d[k]);
        let mut full = |neighbour: usize, coefficient: f64| {
            if !self.cavitated[neighbour] {
                couple(neighbour, coefficient);
            }
        };
        full(cell(next, j, m), w * coef.g[k]);
        full(cell(prev, j, m), w * coef.g[prev]);
        if j + 1 < m {
            full(cell(k, j + 1, m), -d * axial.off[j]);
        }
        if j > 0 {
            full(cell(k, j - 1, m), -d * axial.off[j - 1]);
        }
    }

    /// Σ coefficient · p over `full_neighbours`.
    fn pressure_inflow(
        &self,
        coef: &Columns,
        axial: &AxialMesh,
        p: &[f64],
        k: usize,
        j: usize,
    ) -> f64 {
        let mut q = 0.0;
        self.full_neighbours(coef, axial, k, j, |neighbour, g| q += g * p[neighbour]);
        q
    }

    /// Plans `sweep` for the current active set.
    fn plan_sweep(&self, coef: &Columns, axial: &AxialMesh, plan: &mut SweepPlan) {
        let (n, m) = (self.n, self.m);
        plan.order.clear();
        plan.couplings.clear();
        plan.rings.clear();
        let read = &mut plan.read;
        read.clear();
        read.resize(n, false);
        let full = |c: usize| !self.cavitated[c];
        for j in 0..m {
            // A start: a cell whose θ does not wait on its upstream neighbour's.
            let start = (0..n).find(|&k| {
                let c = cell(k, j, m);
                !self.cavitated[c] || self.inflow[c] == 0.0
            });
            let Some(start) = start else {
                plan.rings.push(j);
                for k in 0..n {
                    self.full_neighbours(coef, axial, k, j, |neighbour, _| {
                        read[neighbour / m] = true
                    });
                }
                continue;
            };
            for t in 0..n {
                let k = self.downstream(start, t);
                let c = cell(k, j, m);
                if full(c) {
                    continue;
                }
                self.full_neighbours(coef, axial, k, j, |neighbour, coefficient| {
                    read[neighbour / m] = true;
                    plan.couplings.push((neighbour, coefficient))
                });
                let upstream = if self.inflow[c] != 0.0 {
                    cell(self.upstream(k), j, m)
                } else {
                    NONE
                };
                plan.order.push((c, upstream, plan.couplings.len()));
            }
        }
        plan.pressure_columns.clear();
        plan.pressure_columns
            .extend((0..n).filter(|&k| plan.read[k]));
    }

    /// θ on every cavitated cell from the pressure `p` (0 on them), by the transport rows
    /// swept along each axial row with the flow (`plan` from `plan_sweep` for this set);
    /// `homogeneous` leaves out the known terms (the linear part of the map). Other cells of
    /// `theta` are left alone.
    fn sweep(
        &self,
        plan: &SweepPlan,
        coef: &Columns,
        axial: &AxialMesh,
        p: &[f64],
        homogeneous: bool,
        theta: &mut [f64],
    ) {
        let (n, m) = (self.n, self.m);
        let known = |c: usize| if homogeneous { 0.0 } else { self.rhs[c] };
        let mut from = 0;
        for &(c, upstream, to) in &plan.order {
            let mut value = known(c);
            for &(neighbour, coefficient) in &plan.couplings[from..to] {
                value += coefficient * p[neighbour];
            }
            from = to;
            if upstream != NONE {
                value += self.inflow[c] * theta[upstream];
            }
            theta[c] = value / self.diag[c];
        }
        for &j in &plan.rings {
            // The whole axial row is one cavity fed only by itself: θ_k = a_k θ_up + r_k
            // around the ring. With θ_k = α_k θ_last + β_k from the column after `last` on,
            // θ_last = β/(1 − α) (α < 1: the storage term takes a share of every cell's
            // inflow).
            let last = self.downstream(0, n - 1);
            let (mut alpha, mut beta) = (1.0, 0.0);
            for t in 0..n {
                let k = self.downstream(0, t);
                let c = cell(k, j, m);
                let a = self.inflow[c] / self.diag[c];
                let r = (known(c) + self.pressure_inflow(coef, axial, p, k, j)) / self.diag[c];
                (alpha, beta) = (a * alpha, a * beta + r);
            }
            theta[cell(last, j, m)] = beta / (1.0 - alpha);
            for t in 0..n - 1 {
                let k = self.downstream(0, t);
                let c = cell(k, j, m);
                let up = theta[cell(self.upstream(k), j, m)];
                let r = known(c) + self.pressure_inflow(coef, axial, p, k, j);
                theta[c] = (r + self.inflow[c] * up) / self.diag[c];
            }
        }
    }

    /// Right-hand side of the full rows for interface fractions `x` (on top of the known
    /// terms unless `homogeneous`); 0 on cavitated cells.
    fn full_rhs(&self, ws: &SplitWorkspace, x: &[f64], homogeneous: bool, b: &mut Vec<f64>) {
        let m = self.m;
        b.clear();
        b.resize(self.n * m, 0.0);
        for (c, value) in b.iter_mut().enumerate() {
            if self.cavitated[c] {
                continue;
            }
            *value = if homogeneous { 0.0 } else { self.rhs[c] };
            if self.inflow[c] != 0.0 {
                let up = cell(self.upstream(c / m), c % m, m);
                *value += self.inflow[c] * x[ws.index[up]];
            }
        }
    }
}

/// Solves the rows by separable solves on the full cells and upwind sweeps on the cavitated
/// ones, the interface fractions by GMRES (module comment). `solver` must be prepared for
/// `rows.cavitated` on `coef`. `guess` (per cell) starts the interface fractions. On
/// acceptance `unknown` holds p on the full cells and θ on the cavitated ones.
#[allow(clippy::too_many_arguments)]
pub(super) fn solve_split(
    rows: &StepRows,
    coef: &Columns,
    axial: &AxialMesh,
    modes: &AxialModes,
    solver: &mut Separable,
    ws: &mut SplitWorkspace,
    guess: &[f64],
    unknown: &mut [f64],
) -> SplitOutcome {
    let (n, m) = (rows.n, rows.m);
    let cells = n * m;
    ws.index.clear();
    ws.index.resize(cells, NONE);
    ws.interface.clear();
    for c in 0..cells {
        if !rows.cavitated[c] && rows.inflow[c] != 0.0 {
            let up = cell(rows.upstream(c / m), c % m, m);
            if ws.index[up] == NONE {
                ws.index[up] = ws.interface.len();
                ws.interface.push(up);
            }
        }
    }
    let r = ws.interface.len();
    ws.x0.clear();
    ws.x0
        .extend(ws.interface.iter().map(|&c| guess[c].clamp(0.0, 1.0)));
    ws.theta.clear();
    ws.theta.resize(cells, 0.0);
    ws.p.resize(cells, 0.0);
    // p(x0), θ(p(x0)) and the fixed-point residual θ_R − x0.
    let mut b = std::mem::take(&mut ws.b);
    let x0 = std::mem::take(&mut ws.x0);
    rows.plan_sweep(coef, axial, &mut ws.plan);
    rows.full_rhs(ws, &x0, false, &mut b);
    solver.solve(modes, Rhs::Cells(&b), &mut ws.p);
    rows.sweep(&ws.plan, coef, axial, &ws.p, false, &mut ws.theta);
    let mut solves = 1;
    let residual: Vec<f64> = ws
        .interface
        .iter()
        .zip(&x0)
        .map(|(&c, x)| ws.theta[c] - x)
        .collect();
    let beta = norm(&residual);
    let mut x = x0.clone();
    if r > 0 && beta > INTERFACE_TOLERANCE {
        // GMRES on (I − M) δ = residual, M v = θ(p(v))_R the linear part of the map.
        let max_iterations = r;
        ws.basis.resize_with(max_iterations + 1, Vec::new);
        ws.basis_modes.resize_with(max_iterations, Vec::new);
        ws.hessenberg.resize_with(max_iterations, Vec::new);
        ws.rotations.clear();
        ws.g.clear();
        ws.g.resize(max_iterations + 1, 0.0);
        ws.g[0] = beta;
        ws.start_modes.clear();
        ws.start_modes.extend_from_slice(solver.mode_solution());
        ws.basis[0].clear();
        ws.basis[0].extend(residual.iter().map(|v| v / beta));
        let mut iterations = 0;
        for k in 0..max_iterations {
            // w = v_k − M v_k. The sweep reads the pressure of v_k on a few columns only; its
            // mode coefficients are kept to build p(x) at the end.
            let v = std::mem::take(&mut ws.basis[k]);
            rows.full_rhs(ws, &v, true, &mut b);
            solver.solve_modes(modes, Rhs::Cells(&b));
            solves += 1;
            ws.basis_modes[k].clear();
            ws.basis_modes[k].extend_from_slice(solver.mode_solution());
            let mut pk = std::mem::take(&mut ws.basis_pressure);
            pk.resize(cells, 0.0);
            solver.to_cells(
                modes,
                solver.mode_solution(),
                Some(&ws.plan.pressure_columns),
                &mut pk,
            );
            ws.work.clear();
            ws.work.resize(cells, 0.0);
            let mut theta_lin = std::mem::take(&mut ws.work);
            rows.sweep(&ws.plan, coef, axial, &pk, true, &mut theta_lin);
            let mut w: Vec<f64> = ws
                .interface
                .iter()
                .zip(&v)
                .map(|(&c, vi)| vi - theta_lin[c])
                .collect();
            ws.work = theta_lin;
            ws.basis_pressure = pk;
            ws.basis[k] = v;
            // Modified Gram–Schmidt.
            let mut h = vec![0.0; k + 2];
            for (i, hi) in h.iter_mut().enumerate().take(k + 1) {
                let dot: f64 = w.iter().zip(&ws.basis[i]).map(|(a, b)| a * b).sum();
                *hi = dot;
                for (a, b) in w.iter_mut().zip(&ws.basis[i]) {
                    *a -= dot * b;
                }
            }
            let w_norm = norm(&w);
            h[k + 1] = w_norm;
            // Apply the earlier rotations, then one that zeroes h[k + 1].
            for (i, &(cs, sn)) in ws.rotations.iter().enumerate() {
                let (a, b) = (h[i], h[i + 1]);
                h[i] = cs * a + sn * b;
                h[i + 1] = -sn * a + cs * b;
            }
            let (a, b) = (h[k], h[k + 1]);
            let radius = a.hypot(b);
            let (cs, sn) = if radius > 0.0 {
                (a / radius, b / radius)
            } else {
                (1.0, 0.0)
            };
            ws.rotations.push((cs, sn));
            h[k] = radius;
            h[k + 1] = 0.0;
            let gk = ws.g[k];
            ws.g[k] = cs * gk;
            ws.g[k + 1] = -sn * gk;
            ws.hessenberg[k] = h;
            iterations = k + 1;
            if ws.g[k + 1].abs() <= INTERFACE_TOLERANCE || w_norm == 0.0 {
                break;
            }
            ws.basis[k + 1].clear();
            ws.basis[k + 1].extend(w.iter().map(|v| v / w_norm));
        }
        // y from the triangle, then x = x0 + V y and p = p(x0) + Σ y_i p(v_i), summed in mode
        // space and transformed back to cells once.
        let mut y = ws.g[..iterations].to_vec();
        for i in (0..iterations).rev() {
            let mut s = y[i];
            for (column, yt) in ws.hessenberg[i + 1..iterations].iter().zip(&y[i + 1..]) {
                s -= column[i] * yt;
            }
            let diagonal = ws.hessenberg[i][i];
            y[i] = if diagonal != 0.0 { s / diagonal } else { 0.0 };
        }
        let mut q = std::mem::take(&mut ws.start_modes);
        for (i, &yi) in y.iter().enumerate() {
            for (xa, v) in x.iter_mut().zip(&ws.basis[i]) {
                *xa += yi * v;
            }
            for (qa, qi) in q.iter_mut().zip(&ws.basis_modes[i]) {
                *qa += yi * qi;
            }
        }
        solver.to_cells(modes, &q, None, &mut ws.p);
        ws.start_modes = q;
        rows.sweep(&ws.plan, coef, axial, &ws.p, false, &mut ws.theta);
    }
    let worst = ws
        .interface
        .iter()
        .zip(&x)
        .fold(0.0_f64, |a, (&c, xi)| a.max((ws.theta[c] - xi).abs()));
    ws.b = b;
    ws.x0 = x0;
    let accepted = worst <= INTERFACE_ACCEPT && ws.p.iter().all(|v| v.is_finite());
    if accepted {
        for (c, x) in unknown.iter_mut().enumerate() {
            *x = if rows.cavitated[c] {
                ws.theta[c]
            } else {
                ws.p[c]
            };
        }
    }
    SplitOutcome { solves, accepted }
}

fn norm(v: &[f64]) -> f64 {
    v.iter().map(|a| a * a).sum::<f64>().sqrt()
}

/// Solves the rows as one block-cyclic system (the reference and fallback); `unknown` then
/// holds p on the full cells and θ on the cavitated ones.
pub(super) fn solve_block(
    rows: &StepRows,
    coef: &Columns,
    axial: &AxialMesh,
    supply: &SupplyCells,
    system: &mut CyclicBlockTridiagonal,
    unknown: &mut [f64],
) -> Result<(), FilmError> {
    let (n, m) = (rows.n, rows.m);
    let cav = &rows.cavitated;
    system.reset(n, m);
    for k in 0..n {
        let (prev, next) = (rows.prev(k), rows.next(k));
        let (g_next, g_prev) = (coef.g[k], coef.g[prev]);
        let (s, d) = (coef.supply[k], coef.d[k]);
        let upstream = rows.upstream(k);
        let block = &mut system.diag[k * m * m..(k + 1) * m * m];
        for j in 0..m {
            let here = cell(k, j, m);
            let w = axial.weight[j];
            unknown[here] = rows.rhs[here];
            if supply.is_prescribed(k) {
                block[j * m + j] = w * s;
                continue;
            }
            // A θ neighbour's p if it is full, its θ if it is the upstream unknown, else 0.
            let coupling = |neighbour: usize, g: f64| {
                if !cav[cell(neighbour, j, m)] {
                    -w * g
                } else if neighbour == upstream {
                    -rows.inflow[here]
                } else {
                    0.0
                }
            };
            system.lower[here] = coupling(prev, g_prev);
            system.upper[here] = coupling(next, g_next);
            block[j * m + j] = if cav[here] {
                rows.diag[here]
            } else {
                w * (g_next + g_prev + s) + d * axial.diag[j]
            };
            if j + 1 < m && !cav[cell(k, j + 1, m)] {
                block[j * m + j + 1] = d * axial.off[j];
            }
            if j > 0 && !cav[cell(k, j - 1, m)] {
                block[j * m + j - 1] = d * axial.off[j - 1];
            }
        }
    }
    if system.solve(unknown) {
        Ok(())
    } else {
        Err(FilmError::NotConverged {
            solver: "mass-conserving film (singular or non-finite step system)",
            iterations: 1,
            residual: f64::INFINITY,
        })
    }
}
