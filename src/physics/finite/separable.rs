//! The direct solver: axial modes × θ chains, with a capacitance correction for the cavitated
//! cells of partly cavitated columns.
//!
//! With the cavitated set C the free cells solve A_FF p_F = b_F (p = 0 on C). Let B be A with
//! the wholly cavitated θ columns removed (p = 0 there). B is separable like A (modes.rs): in
//! mode l it is the θ chain M_l = G_RR + λ_l D_R over the remaining columns R, tridiagonal
//! (periodic when no column is removed), factored in O(|R|) per mode. The few cavitated cells
//! left in R (the set P, where the cavitation boundary crosses a column: ≈ 3–30 cells at the
//! default mesh) are then held at zero by point sources μ: B p = b + E_P μ with p_P = 0 gives
//! the capacitance system S μ = −(B⁻¹ b)_P, S = E_Pᵀ B⁻¹ E_P (|P| × |P|, symmetric positive
//! definite), and p = B⁻¹ (b + E_P μ) solves A_FF p_F = b_F exactly. μ is then the residual
//! A p − b on P, which the active-set method needs anyway.
//!
//! The cost of one solve is about |R| m (the chains) + |R| m² (back to cells) + |P|² m + |P|³/6
//! operations, against ≈ N m² for a banded Cholesky of the N free cells: several times less at
//! the meshes the adaptive layout picks, with every inner loop running over the modes (SIMD).

use super::assemble::Columns;
use super::modes::AxialModes;
use crate::physics::FilmError;

/// `position` of a removed (wholly cavitated) column.
const REMOVED: usize = usize::MAX;

/// A right-hand side of the free system.
#[derive(Debug, Clone, Copy)]
pub(super) enum Rhs<'a> {
    /// b_kj = w_j · column[k] (the Reynolds source and the force weights have this form).
    Separable(&'a [f64]),
    /// b_kj = w_j · weighted[k] + t_j · ends[k] (t the axial row sums, nonzero only in the
    /// end row: the Reynolds and supply source plus the ends' ambient pressure; `ends` empty
    /// for none), the same on every call until the chains are refactored (the source during
    /// one active-set solve): its chain solution B⁻¹ b is kept and reused. Both parts are
    /// separable, so in mode space the load is Φᵀw · weighted[k] + Φᵀt · ends[k].
    Source {
        weighted: &'a [f64],
        ends: &'a [f64],
    },
    /// Any b, given on every cell (values on cavitated cells are ignored).
    Cells(&'a [f64]),
}

#[derive(Debug, Clone, Default)]
pub(super) struct Separable {
    m: usize,
    /// Remaining columns in elimination order (starting just after a removed column).
    order: Vec<usize>,
    /// position[k] = index of column k in `order`, or REMOVED.
    position: Vec<usize>,
    /// No column removed: the chain closes on itself through the link order[N−1] → order[0].
    periodic: bool,
    /// Per position u: the mode-independent diagonal (θ conductances, to removed neighbours
    /// too, which hold p = 0, and the supply), the axial factor d_k, and the θ coupling with
    /// position u + 1 (−g between neighbours, 0 across removed columns).
    base: Vec<f64>,
    axial_factor: Vec<f64>,
    link: Vec<f64>,
    /// Per position u and mode l, at u·m + l: 1/pivot, L[u+1][u], and (periodic) L[N−1][u].
    inv_pivot: Vec<f64>,
    lower: Vec<f64>,
    corner: Vec<f64>,
    /// Wholly cavitated columns of the current `prepare`, and of the last factorisation
    /// (`factored`: whether that one is still valid for the current coefficients).
    removed: Vec<bool>,
    factored_for: Vec<bool>,
    factored: bool,
    /// Cavitated cells per column, of the current `prepare`.
    cavitated_in_column: Vec<usize>,
    /// The cavitated cells of the remaining columns (the set P), and which of `partial_columns`
    /// each lies in.
    partial: Vec<usize>,
    slot: Vec<usize>,
    /// (position u, axial row j) of each partial cell.
    partial_at: Vec<(usize, usize)>,
    partial_columns: Vec<usize>,
    /// (M_l⁻¹)[u_s][u_t] between partial columns s, t, at (s·slots + t)·m + l.
    inverse: Vec<f64>,
    /// The partial columns `inverse` holds, if `inverse_valid` (for the current chains).
    inverse_for: Vec<usize>,
    inverse_valid: bool,
    /// Pivots of the chains eliminated from their end (for the diagonal of M⁻¹).
    back_pivot: Vec<f64>,
    back_pivots_valid: bool,
    product: Vec<f64>,
    scratch: Vec<f64>,
    /// Cholesky factor of S, row-major lower triangle (|P| × |P|), and the P it was formed
    /// for, if `capacitance_valid` (for the current chains).
    capacitance: Vec<f64>,
    /// 1 / the factor's diagonal: the factorisation and the solves multiply by it (a division
    /// per entry was the factorisation's critical path).
    capacitance_inverse_diagonal: Vec<f64>,
    capacitance_for: Vec<usize>,
    capacitance_valid: bool,
    /// Mode coefficients of the current solve, at u·m + l.
    q: Vec<f64>,
    /// B⁻¹ b of the `Rhs::Source` solved since the chains were last factored, if
    /// `source_kept`.
    source_solution: Vec<f64>,
    source_kept: bool,
    mu: Vec<f64>,
}

fn not_positive(solver: &'static str, pivot: f64) -> FilmError {
    FilmError::NotConverged {
        solver,
        iterations: 0,
        residual: pivot,
    }
}

impl Separable {
    /// Prepares solves with p = 0 on `cavitated`. The θ chains are refactored when
    /// `new_coefficients` (the operator changed) or the set of wholly cavitated columns did.
    pub fn prepare(
        &mut self,
        coef: &Columns,
        modes: &AxialModes,
        cavitated: &[bool],
        new_coefficients: bool,
    ) -> Result<(), FilmError> {
        let m = modes.m;
        // One pass over the cells (a count vectorises; `all`/`any` would stop early, cell by cell).
        self.cavitated_in_column.clear();
        self.cavitated_in_column.extend(
            cavitated
                .chunks_exact(m)
                .map(|column| column.iter().map(|&c| usize::from(c)).sum::<usize>()),
        );
        self.removed.clear();
        self.removed
            .extend(self.cavitated_in_column.iter().map(|&count| count == m));
        if new_coefficients || !self.factored || self.factored_for != self.removed {
            self.factored = false;
            self.factor_chains(coef, modes)?;
            self.factored_for.clone_from(&self.removed);
            self.factored = true;
        }
        self.factor_capacitance(modes, cavitated)
    }

    /// Factors the chains of the columns not in `self.removed`.
    fn factor_chains(&mut self, coef: &Columns, modes: &AxialModes) -> Result<(), FilmError> {
        let (n, m) = (coef.g.len(), modes.m);
        self.m = m;
        let removed = &self.removed;
        let start = match removed.iter().position(|&r| r) {
            Some(first) => (first..first + n)
                .map(|k| k % n)
                .find(|&k| !removed[k])
                .unwrap_or(first),
            None => 0,
        };
        self.periodic = !removed.iter().any(|&r| r);
        self.order.clear();
        self.position.clear();
        self.position.resize(n, REMOVED);
        for step in 0..n {
            let k = (start + step) % n;
            if !removed[k] {
                self.position[k] = self.order.len();
                self.order.push(k);
            }
        }
        let len = self.order.len();
        self.source_kept = false;
        self.back_pivots_valid = false;
        self.inverse_valid = false;
        self.capacitance_valid = false;
        for v in [&mut self.inv_pivot, &mut self.lower, &mut self.corner] {
            v.resize(len * m, 0.0);
        }
        self.base.clear();
        self.axial_factor.clear();
        self.link.clear();
        for (u, &k) in self.order.iter().enumerate() {
            let prev = if k == 0 { n - 1 } else { k - 1 };
            self.base.push(coef.g[k] + coef.g[prev] + coef.supply[k]);
            self.axial_factor.push(coef.d[k]);
            let next = self.order[(u + 1) % len];
            let adjacent = next == if k + 1 == n { 0 } else { k + 1 };
            self.link.push(if adjacent { -coef.g[k] } else { 0.0 });
        }
        if len == 0 {
            return Ok(());
        }
        let last = len - 1;
        // A periodic chain eliminates positions 0..N−2 along the chain and keeps the border
        // row N−1 (its links to 0 and N−2) as a filled-in last row.
        let body = if self.periodic { last } else { len };
        let eigenvalue = &modes.eigenvalue;
        let mut worst = f64::INFINITY;
        for u in 0..body {
            let (base, d) = (self.base[u], self.axial_factor[u]);
            let (done, rest) = self.lower.split_at_mut(u * m);
            let lower = &mut rest[..m];
            let inv_pivot = &mut self.inv_pivot[u * m..(u + 1) * m];
            let next_link = if u + 1 < body { self.link[u] } else { 0.0 };
            if u == 0 {
                for l in 0..m {
                    let pivot = base + eigenvalue[l] * d;
                    worst = worst.min(pivot);
                    inv_pivot[l] = 1.0 / pivot;
                    lower[l] = next_link * inv_pivot[l];
                }
            } else {
                let a = self.link[u - 1];
                let previous = &done[(u - 1) * m..];
                for l in 0..m {
                    let pivot = base + eigenvalue[l] * d - a * previous[l];
                    worst = worst.min(pivot);
                    inv_pivot[l] = 1.0 / pivot;
                    lower[l] = next_link * inv_pivot[l];
                }
            }
            if self.periodic {
                // L[N−1][u] = (A[N−1][u] − L[N−1][u−1] · pivot_{u−1} · L[u][u−1]) / pivot_u.
                let mut border = if u == 0 { self.link[last] } else { 0.0 };
                if u + 1 == last {
                    border += self.link[u];
                }
                let (done, rest) = self.corner.split_at_mut(u * m);
                let corner = &mut rest[..m];
                if u == 0 {
                    for l in 0..m {
                        corner[l] = border * inv_pivot[l];
                    }
                } else {
                    let a = self.link[u - 1];
                    let previous = &done[(u - 1) * m..];
                    for l in 0..m {
                        corner[l] = (border - previous[l] * a) * inv_pivot[l];
                    }
                }
            }
        }
        if self.periodic {
            let (base, d) = (self.base[last], self.axial_factor[last]);
            for (l, lambda) in eigenvalue.iter().enumerate() {
                let mut pivot = base + lambda * d;
                for u in 0..last {
                    let c = self.corner[u * m + l];
                    pivot -= c * c / self.inv_pivot[u * m + l];
                }
                worst = worst.min(pivot);
                self.inv_pivot[last * m + l] = 1.0 / pivot;
            }
        }
        // NaN fails the comparison as well.
        if !(worst > 0.0 && worst.is_finite()) {
            return Err(not_positive(
                "separable θ chain (non-positive pivot)",
                worst,
            ));
        }
        Ok(())
    }

    /// Solves M_l x = y for every mode at once, in place (x, y at u·m + l).
    fn solve_chains(&self, x: &mut [f64]) {
        let (m, len) = (self.m, self.order.len());
        if len == 0 {
            return;
        }
        let last = len - 1;
        let body = if self.periodic { last } else { len };
        for u in 1..body {
            let (done, rest) = x.split_at_mut(u * m);
            let prev = &done[(u - 1) * m..];
            let lower = &self.lower[(u - 1) * m..u * m];
            for ((xu, xp), l) in rest[..m].iter_mut().zip(prev).zip(lower) {
                *xu -= l * xp;
            }
        }
        if self.periodic {
            let (head, border) = x.split_at_mut(last * m);
            for (u, row) in head.chunks_exact(m).enumerate() {
                let corner = &self.corner[u * m..(u + 1) * m];
                for ((b, xu), c) in border.iter_mut().zip(row).zip(corner) {
                    *b -= c * xu;
                }
            }
        }
        for (xu, d) in x.iter_mut().zip(&self.inv_pivot) {
            *xu *= d;
        }
        if self.periodic {
            let (head, border) = x.split_at_mut(last * m);
            for (u, row) in head.chunks_exact_mut(m).enumerate() {
                let corner = &self.corner[u * m..(u + 1) * m];
                for ((xu, b), c) in row.iter_mut().zip(border.iter()).zip(corner) {
                    *xu -= c * b;
                }
            }
        }
        for u in (0..body.saturating_sub(1)).rev() {
            let (head, tail) = x.split_at_mut((u + 1) * m);
            let lower = &self.lower[u * m..(u + 1) * m];
            for ((xu, xn), l) in head[u * m..].iter_mut().zip(&tail[..m]).zip(lower) {
                *xu -= l * xn;
            }
        }
    }

    /// Finds P, the entries of M_l⁻¹ between its columns, and the factor of S.
    fn factor_capacitance(
        &mut self,
        modes: &AxialModes,
        cavitated: &[bool],
    ) -> Result<(), FilmError> {
        let m = self.m;
        self.partial.clear();
        self.slot.clear();
        self.partial_columns.clear();
        self.partial_at.clear();
        for (u, &k) in self.order.iter().enumerate() {
            if self.cavitated_in_column[k] == 0 {
                continue;
            }
            let column = &cavitated[k * m..(k + 1) * m];
            for (j, _) in column.iter().enumerate().filter(|(_, &c)| c) {
                self.partial.push(k * m + j);
                self.partial_at.push((u, j));
                self.slot.push(self.partial_columns.len());
            }
            self.partial_columns.push(k);
        }
        let slots = self.partial_columns.len();
        self.inverse.resize(slots * slots * m, 0.0);
        if slots == 0 {
            self.capacitance.clear();
            self.capacitance_valid = false;
            return Ok(());
        }
        // S depends on the chains and P only: an active-set step that changes no cell of P (a
        // fifth of them in a co-simulation) keeps its factor.
        if self.capacitance_valid && self.capacitance_for == self.partial {
            return Ok(());
        }
        self.capacitance_valid = false;
        // The entries depend on the chains and the partial columns only, not on which of
        // their cells are cavitated: an active-set step that moves cells within the same
        // columns keeps them.
        if !(self.inverse_valid && self.inverse_for == self.partial_columns) {
            if self.periodic {
                self.periodic_inverse_entries();
            } else {
                self.chain_inverse_entries(modes);
            }
            self.inverse_for.clone_from(&self.partial_columns);
            self.inverse_valid = true;
        }
        // S_pq = Σ_l φ_l(j_p) φ_l(j_q) (M_l⁻¹)[u_p][u_q], then S = L Lᵀ in place. P is ordered
        // by column, so φ(j_p) ⊙ (M⁻¹)[u_p][u_q] is formed once per column of q.
        let size = self.partial.len();
        self.capacitance.resize(size * size, 0.0);
        self.product.resize(m, 0.0);
        for p in 0..size {
            let (slot_p, row_p) = (self.slot[p], modes.row(self.partial_at[p].1));
            let row = &mut self.capacitance[p * size..p * size + p + 1];
            let mut formed = usize::MAX;
            for (q, entry) in row.iter_mut().enumerate() {
                let slot_q = self.slot[q];
                if slot_q != formed {
                    let at = (slot_p * slots + slot_q) * m;
                    for ((x, e), a) in self
                        .product
                        .iter_mut()
                        .zip(&self.inverse[at..at + m])
                        .zip(row_p)
                    {
                        *x = e * a;
                    }
                    formed = slot_q;
                }
                *entry = dot(&self.product, modes.row(self.partial_at[q].1));
            }
        }
        cholesky_in_place(
            &mut self.capacitance,
            size,
            &mut self.capacitance_inverse_diagonal,
        )?;
        self.capacitance_for.clone_from(&self.partial);
        self.capacitance_valid = true;
        Ok(())
    }

    /// (M_l⁻¹)[a][b] between the partial columns of an open chain, in O(span · m): with the
    /// forward factor L D Lᵀ, column b of M⁻¹ above b is x_a = x_b Π_{c=a}^{b−1} (−L[c+1][c]),
    /// and its diagonal is 1/(pivot_b − link_b²/pivot'_b+1), pivot' the pivots of the same
    /// elimination run from the other end.
    fn chain_inverse_entries(&mut self, modes: &AxialModes) {
        let (m, len) = (self.m, self.order.len());
        let slots = self.partial_columns.len();
        if !self.back_pivots_valid {
            self.back_pivots(modes);
        }
        for s in 0..slots {
            let a = self.position[self.partial_columns[s]];
            let diag_at = (s * slots + s) * m;
            for l in 0..m {
                let pivot = 1.0 / self.inv_pivot[a * m + l];
                let rest = if a + 1 < len {
                    let link = self.link[a];
                    link * link / self.back_pivot[(a + 1) * m + l]
                } else {
                    0.0
                };
                self.inverse[diag_at + l] = 1.0 / (pivot - rest);
            }
        }
        // Off-diagonal entries: x_a = x_b Π (−lower) over [a, b), once the diagonals exist.
        self.product.resize(m, 0.0);
        for s in 0..slots {
            let a = self.position[self.partial_columns[s]];
            self.product.fill(1.0);
            let mut c = a;
            for t in s + 1..slots {
                let b = self.position[self.partial_columns[t]];
                while c < b {
                    for (x, lower) in self.product.iter_mut().zip(&self.lower[c * m..(c + 1) * m]) {
                        *x *= -lower;
                    }
                    c += 1;
                }
                let diag_b = (t * slots + t) * m;
                for l in 0..m {
                    let value = self.inverse[diag_b + l] * self.product[l];
                    self.inverse[(s * slots + t) * m + l] = value;
                    self.inverse[(t * slots + s) * m + l] = value;
                }
            }
        }
    }

    /// The pivots of every open chain eliminated from its end (they depend on the chains
    /// only, so they serve every partial set of one factorisation).
    fn back_pivots(&mut self, modes: &AxialModes) {
        let (m, len) = (self.m, self.order.len());
        self.back_pivot.resize(len * m, 0.0);
        for u in (0..len).rev() {
            let (base, d) = (self.base[u], self.axial_factor[u]);
            let (head, tail) = self.back_pivot.split_at_mut((u + 1) * m);
            let pivot = &mut head[u * m..];
            if u + 1 == len {
                for (l, x) in pivot.iter_mut().enumerate() {
                    *x = base + modes.eigenvalue[l] * d;
                }
            } else {
                let a = self.link[u];
                for (l, (x, next)) in pivot.iter_mut().zip(&tail[..m]).enumerate() {
                    *x = base + modes.eigenvalue[l] * d - a * a / next;
                }
            }
        }
        self.back_pivots_valid = true;
    }

    /// (M_l⁻¹)[a][b] between the partial columns of a periodic chain, from its responses to a
    /// unit load in each (O(N · m) per partial column; a periodic chain with cavitated cells is
    /// rare: no column is then wholly cavitated).
    fn periodic_inverse_entries(&mut self) {
        let (m, len) = (self.m, self.order.len());
        let slots = self.partial_columns.len();
        let mut x = std::mem::take(&mut self.scratch);
        for t in 0..slots {
            let b = self.position[self.partial_columns[t]];
            x.clear();
            x.resize(len * m, 0.0);
            x[b * m..(b + 1) * m].fill(1.0);
            self.solve_chains(&mut x);
            for s in 0..slots {
                let a = self.position[self.partial_columns[s]];
                self.inverse[(s * slots + t) * m..][..m].copy_from_slice(&x[a * m..(a + 1) * m]);
            }
        }
        self.scratch = x;
    }

    /// Solves A_FF p_F = b_F with p = 0 on the cavitated cells (every cell of `p` is written);
    /// `residuals` then holds A p − b on the partial cells.
    pub fn solve(&mut self, modes: &AxialModes, rhs: Rhs, p: &mut [f64]) {
        self.solve_modes(modes, rhs);
        let q = std::mem::take(&mut self.q);
        self.to_cells(modes, &q, None, p);
        self.q = q;
    }

    /// The solution of the last `solve_modes` in mode space (per remaining column, in
    /// elimination order, m coefficients each): solutions combine linearly there, and one
    /// `to_cells` of the combination costs what one back transform does.
    pub fn mode_solution(&self) -> &[f64] {
        &self.q
    }

    /// `solve` up to the mode coefficients (`mode_solution`), the capacitance correction
    /// included, without the transform back to cells: |R| m² of a solve's ≈ |R| m² + 4 |R| m.
    pub fn solve_modes(&mut self, modes: &AxialModes, rhs: Rhs) {
        let (m, len) = (self.m, self.order.len());
        let mut q = std::mem::take(&mut self.q);
        q.resize(len * m, 0.0);
        match (rhs, self.source_kept) {
            (Rhs::Source { .. }, true) => q.copy_from_slice(&self.source_solution),
            (Rhs::Separable(weighted), _) | (Rhs::Source { weighted, .. }, false) => {
                let ends = match rhs {
                    Rhs::Source { ends, .. } => ends,
                    _ => &[],
                };
                for (row, &k) in q.chunks_exact_mut(m).zip(&self.order) {
                    for (x, load) in row.iter_mut().zip(&modes.load) {
                        *x = load * weighted[k];
                    }
                    if let Some(&end) = ends.get(k).filter(|&&end| end != 0.0) {
                        for (x, load) in row.iter_mut().zip(&modes.end_load) {
                            *x += load * end;
                        }
                    }
                }
                self.solve_chains(&mut q);
                if let Rhs::Source { .. } = rhs {
                    self.source_solution.clone_from(&q);
                    self.source_kept = true;
                }
            }
            (Rhs::Cells(b), _) => {
                q.fill(0.0);
                for (row, &k) in q.chunks_exact_mut(m).zip(&self.order) {
                    // A load on a few cells (the mass-conserving step's fronts) skips the rest.
                    for (j, &bj) in b[k * m..(k + 1) * m].iter().enumerate() {
                        if bj == 0.0 {
                            continue;
                        }
                        for (x, phi) in row.iter_mut().zip(modes.row(j)) {
                            *x += phi * bj;
                        }
                    }
                }
                self.solve_chains(&mut q);
            }
        }
        let size = self.partial.len();
        self.mu.clear();
        if size > 0 {
            // μ = −S⁻¹ (B⁻¹ b)_P, by the two triangular solves of the factor.
            for &(u, j) in &self.partial_at {
                let coeffs = &q[u * m..(u + 1) * m];
                self.mu.push(-dot(coeffs, modes.row(j)));
            }
            let (s, inverse_diagonal) = (&self.capacitance, &self.capacitance_inverse_diagonal);
            for p in 0..size {
                let v = self.mu[p] - dot(&s[p * size..p * size + p], &self.mu[..p]);
                self.mu[p] = v * inverse_diagonal[p];
            }
            for p in (0..size).rev() {
                let mut v = self.mu[p];
                for r in p + 1..size {
                    v -= s[r * size + p] * self.mu[r];
                }
                self.mu[p] = v * inverse_diagonal[p];
            }
            // q += M⁻¹ (E_P μ): the loads μ in mode space, at the partial columns.
            let mut x = std::mem::take(&mut self.scratch);
            x.clear();
            x.resize(len * m, 0.0);
            for (&(u, j), &mu) in self.partial_at.iter().zip(&self.mu) {
                for (a, phi) in x[u * m..(u + 1) * m].iter_mut().zip(modes.row(j)) {
                    *a += phi * mu;
                }
            }
            self.solve_chains(&mut x);
            for (a, b) in q.iter_mut().zip(&x) {
                *a += b;
            }
            self.scratch = x;
        }
        self.q = q;
    }

    /// p on the cells from mode coefficients `q` (a `mode_solution`, or a linear combination
    /// of them): on every column, or only on `columns` (ascending; the rest of `p` left as it
    /// was).
    /// 0 on the removed columns and the partial cells.
    pub fn to_cells(
        &self,
        modes: &AxialModes,
        q: &[f64],
        columns: Option<&[usize]>,
        p: &mut [f64],
    ) {
        let m = self.m;
        let column_to_cells = |k: usize, column: &mut [f64]| {
            let u = self.position[k];
            if u == REMOVED {
                column.fill(0.0);
                return;
            }
            // p_k· = Φ q_k·, as a sum of mode shapes (contiguous, vectorised).
            let coeffs = &q[u * m..(u + 1) * m];
            let mut shapes = modes.mode_shape.chunks_exact(m).zip(coeffs);
            if let Some((shape, &coefficient)) = shapes.next() {
                for (x, phi) in column.iter_mut().zip(shape) {
                    *x = coefficient * phi;
                }
            }
            for (shape, &coefficient) in shapes {
                for (x, phi) in column.iter_mut().zip(shape) {
                    *x += coefficient * phi;
                }
            }
        };
        match columns {
            None => (0..p.len() / m).for_each(|k| column_to_cells(k, &mut p[k * m..(k + 1) * m])),
            Some(columns) => columns
                .iter()
                .for_each(|&k| column_to_cells(k, &mut p[k * m..(k + 1) * m])),
        }
        for &c in &self.partial {
            if columns.is_none_or(|columns| columns.binary_search(&(c / m)).is_ok()) {
                p[c] = 0.0;
            }
        }
    }

    /// The cavitated cells of the columns that are not wholly cavitated (the set P).
    pub fn partial_cells(&self) -> &[usize] {
        &self.partial
    }

    /// A p − b of the last solve on `partial_cells`, in their order (meaningful for the
    /// right-hand side b = A p on the free cells that was solved, i.e. for the source).
    pub fn residuals(&self) -> &[f64] {
        &self.mu
    }

    /// Whether column k is wholly cavitated (removed from the chains).
    pub fn is_removed(&self, k: usize) -> bool {
        self.position[k] == REMOVED
    }
}

/// S = L Lᵀ in place (row-major, lower triangle), every inner loop a contiguous dot product;
/// `inverse_diagonal` gets 1 / L_pp.
fn cholesky_in_place(
    s: &mut [f64],
    size: usize,
    inverse_diagonal: &mut Vec<f64>,
) -> Result<(), FilmError> {
    inverse_diagonal.clear();
    for p in 0..size {
        let (done, rest) = s.split_at_mut(p * size);
        let row = &mut rest[..p + 1];
        for q in 0..p {
            let row_q = &done[q * size..q * size + q];
            let value = (row[q] - dot(&row[..q], row_q)) * inverse_diagonal[q];
            row[q] = value;
        }
        let pivot = row[p] - dot(&row[..p], &row[..p]);
        if !(pivot > 0.0 && pivot.is_finite()) {
            return Err(not_positive(
                "capacitance Cholesky (non-positive pivot)",
                pivot,
            ));
        }
        row[p] = pivot.sqrt();
        inverse_diagonal.push(1.0 / row[p]);
    }
    Ok(())
}

/// Dot product with four independent sums (lets the compiler keep several FMAs in flight).
#[inline]
pub(super) fn dot(a: &[f64], b: &[f64]) -> f64 {
    let n = a.len().min(b.len());
    let (a, b) = (&a[..n], &b[..n]);
    let mut s = [0.0; 4];
    let mut ca = a.chunks_exact(4);
    let mut cb = b.chunks_exact(4);
    for (x, y) in (&mut ca).zip(&mut cb) {
        s[0] += x[0] * y[0];
        s[1] += x[1] * y[1];
        s[2] += x[2] * y[2];
        s[3] += x[3] * y[3];
    }
    let mut tail = 0.0;
    for (x, y) in ca.remainder().iter().zip(cb.remainder()) {
        tail += x * y;
    }
    (s[0] + s[1]) + (s[2] + s[3]) + tail
}

#[cfg(test)]
mod tests {
    use super::super::assemble::{apply, source, Frame};
    use super::super::envelope::reference_solve;
    use super::super::field::LineOfCentres;
    use super::super::mesh::{AxialMesh, ThetaMesh};
    use super::super::supply;
    use super::*;
    use crate::physics::Supply;

    /// The operator of a graded mesh at ε = 0.8 with rotation and squeeze, optionally grooved.
    fn system(n: usize, n_z: usize, grooves: bool) -> (Columns, AxialMesh) {
        let c = 1e-4;
        let mut theta = ThetaMesh::default();
        theta.rebuild(n, 0.9, 0.8, c, 0.0);
        let axial = AxialMesh::new(n_z, 0.02, 0.4, true);
        let frame = Frame {
            radius_m: 0.01,
            clearance_m: c,
            viscosity_pa_s: 0.01,
            e_r: 0.8 * c,
            v_r: 0.02,
            v_t: -0.01,
            omega: 300.0,
            circumferential_flow: true,
            ambient_pa: 0.0,
        };
        let mut coef = Columns::default();
        coef.fill(&theta, &axial, &frame);
        if grooves {
            let mut arcs = supply::Arcs::default();
            let supply = Supply::AxialGrooves {
                pressure_pa: 1e5,
                count: 2,
                angle_rad: 0.3,
                width_rad: 0.35,
            };
            let dir = LineOfCentres {
                cos_phi: 0.6,
                sin_phi: 0.8,
            };
            arcs.rebuild(&supply, dir);
            let mut layout = supply::SupplyCells::default();
            supply::impose(&mut layout, &arcs, &theta, axial.dz, &mut coef);
        }
        (coef, axial)
    }

    /// A deterministic scatter of cavitated sets: none (the periodic chain), whole columns,
    /// partial columns, and cells scattered anywhere.
    fn cavitated_sets(n: usize, m: usize) -> Vec<Vec<bool>> {
        let mut sets = vec![vec![false; n * m]];
        let whole: Vec<bool> = (0..n * m).map(|c| (c / m) * 3 > 2 * n).collect();
        sets.push(whole.clone());
        let mut partial = whole.clone();
        for (c, flag) in partial.iter_mut().enumerate() {
            let (k, j) = (c / m, c % m);
            if (k * 3 + 2) / 2 >= n && j < m / 2 {
                *flag = true;
            }
            if k == n / 3 && j + 2 < m {
                *flag = true;
            }
        }
        // The same wholly and partly cavitated columns with other cells: a solver prepared
        // for `partial` keeps its chains and its entries of M⁻¹ for this one.
        let mut moved = partial.clone();
        for (c, flag) in moved.iter_mut().enumerate() {
            let (k, j) = (c / m, c % m);
            if k == n / 3 {
                *flag = j >= 1 && j + 1 < m;
            }
        }
        // The same wholly cavitated columns, another partly cavitated one: the chains stay,
        // the entries of M⁻¹ do not.
        let mut shifted = partial.clone();
        for (c, flag) in shifted.iter_mut().enumerate() {
            let (k, j) = (c / m, c % m);
            if k == n / 3 {
                *flag = false;
            } else if k == n / 3 + 1 && j + 2 < m {
                *flag = true;
            }
        }
        sets.push(partial);
        sets.push(moved);
        sets.push(shifted);
        let mut state = 12345_u64;
        let scattered: Vec<bool> = (0..n * m)
            .map(|_| {
                state = state
                    .wrapping_mul(6364136223846793005)
                    .wrapping_add(1442695040888963407);
                (state >> 33).is_multiple_of(5)
            })
            .collect();
        sets.push(scattered);
        sets
    }

    /// The source with the ends at p_a (b = w_j column_k + t_j d_k p_a, `Rhs::Source`)
    /// against the envelope Cholesky of the assembled free system with that b cell by cell,
    /// on every kind of cavitated set, its residuals A p − b on the partial cells included.
    #[test]
    fn the_ends_source_matches_the_assembled_cholesky() {
        for (n, n_z, grooves) in [(16, 8, false), (40, 17, true)] {
            let (mut coef, axial) = system(n, n_z, grooves);
            coef.ambient_pa = 1e5;
            let modes = AxialModes::new(&axial);
            let m = axial.m;
            let weighted: Vec<f64> = (0..n).map(|k| coef.column_source(k)).collect();
            let ends: Vec<f64> = (0..n).map(|k| coef.end_source(k)).collect();
            let b: Vec<f64> = (0..n * m).map(|c| source(&coef, &axial, c)).collect();
            let b_scale = b.iter().fold(0.0_f64, |a, v| a.max(v.abs()));
            let mut solver = Separable::default();
            for (i, cavitated) in cavitated_sets(n, m).iter().enumerate() {
                solver.prepare(&coef, &modes, cavitated, i == 0).unwrap();
                let expected = reference_solve(&coef, &axial, cavitated, &b);
                let scale = expected.iter().fold(0.0_f64, |a, v| a.max(v.abs()));
                let mut p = vec![f64::NAN; n * m];
                let rhs = Rhs::Source {
                    weighted: &weighted,
                    ends: &ends,
                };
                solver.solve(&modes, rhs, &mut p);
                for c in 0..n * m {
                    assert!(
                        (p[c] - expected[c]).abs() <= 1e-10 * scale,
                        "n {n} set {i} cell {c}: {} vs {}",
                        p[c],
                        expected[c]
                    );
                }
                let mut ap = vec![0.0; n * m];
                apply(&coef, &axial, &p, &mut ap);
                for (r, &c) in solver.residuals().iter().zip(solver.partial_cells()) {
                    assert!((r - (ap[c] - b[c])).abs() <= 1e-8 * b_scale);
                }
            }
        }
    }

    /// Against a second method (envelope Cholesky of the assembled free system): the same p
    /// to rounding, and the returned residuals are A p − b on the partial cells, also where
    /// the solver reuses its factorisation from the set before.
    #[test]
    fn matches_the_assembled_cholesky_on_every_kind_of_cavitated_set() {
        for (n, n_z, grooves) in [(16, 8, false), (52, 25, false), (40, 17, true)] {
            let (coef, axial) = system(n, n_z, grooves);
            let modes = AxialModes::new(&axial);
            let m = axial.m;
            let other: Vec<f64> = (0..n * m).map(|c| ((c * 7919) % 13) as f64 - 6.0).collect();
            // A second operator (other θ conductances) on the same sets: a refactored solver
            // must not keep what it had for the partial columns of the first.
            let mut other_coef = coef.clone();
            for (k, g) in other_coef.g.iter_mut().enumerate() {
                *g *= 1.0 + 0.25 * (k % 3) as f64;
            }
            let sets = cavitated_sets(n, m);
            let mut solver = Separable::default();
            // In this order, with the solver kept, each step after the first may reuse what
            // depends only on the operator, and on the removed and partial columns; each set
            // comes twice (an active-set step that changes nothing keeps the capacitance
            // factor), and the second operator starts on the set the first ended on (its
            // factor must not be kept).
            let steps = (0..sets.len())
                .flat_map(|i| [(&coef, i, i == 0), (&coef, i, false)])
                .chain(
                    (3..sets.len())
                        .rev()
                        .enumerate()
                        .map(|(step, i)| (&other_coef, i, step == 0)),
                );
            for (coef, i, new_coefficients) in steps {
                let cavitated = &sets[i];
                solver
                    .prepare(coef, &modes, cavitated, new_coefficients)
                    .unwrap();
                let column: Vec<f64> = (0..n)
                    .map(|k| coef.beta[k] + coef.supply[k] * coef.supply_pressure_pa)
                    .collect();
                let b: Vec<f64> = (0..n * m).map(|c| source(coef, &axial, c)).collect();
                for (rhs, cells) in [(Rhs::Separable(&column), &b), (Rhs::Cells(&other), &other)] {
                    let expected = reference_solve(coef, &axial, cavitated, cells);
                    let scale = expected.iter().fold(0.0_f64, |a, v| a.max(v.abs()));
                    let mut p = vec![f64::NAN; n * m];
                    solver.solve(&modes, rhs, &mut p);
                    let residual = solver.residuals().to_vec();
                    for c in 0..n * m {
                        assert!(
                            (p[c] - expected[c]).abs() <= 1e-10 * scale,
                            "n {n} n_z {n_z} cell {c}: {} vs {}",
                            p[c],
                            expected[c]
                        );
                    }
                    if let Rhs::Separable(_) = rhs {
                        let mut ap = vec![0.0; n * m];
                        apply(coef, &axial, &p, &mut ap);
                        let b_scale = b.iter().fold(0.0_f64, |a, v| a.max(v.abs()));
                        for (r, &c) in residual.iter().zip(solver.partial_cells()) {
                            assert!((r - (ap[c] - b[c])).abs() <= 1e-8 * b_scale);
                        }
                    }
                }
            }
        }
    }

    /// Solutions combined in mode space and transformed back on some columns only (what the
    /// mass-conserving step's GMRES does) against the same combination of the assembled
    /// Cholesky's solutions; the other columns are left as they were.
    #[test]
    fn mode_solutions_combine_and_transform_back_on_chosen_columns() {
        let (n, n_z) = (40, 17);
        let (coef, axial) = system(n, n_z, true);
        let modes = AxialModes::new(&axial);
        let m = axial.m;
        let first: Vec<f64> = (0..n * m).map(|c| ((c * 7919) % 13) as f64 - 6.0).collect();
        let second: Vec<f64> = (0..n * m).map(|c| source(&coef, &axial, c)).collect();
        let (a, b) = (0.7, -1.9);
        let mut solver = Separable::default();
        for (i, cavitated) in cavitated_sets(n, m).iter().enumerate() {
            solver.prepare(&coef, &modes, cavitated, i == 0).unwrap();
            solver.solve_modes(&modes, Rhs::Cells(&first));
            let q_first = solver.mode_solution().to_vec();
            solver.solve_modes(&modes, Rhs::Cells(&second));
            let q: Vec<f64> = q_first
                .iter()
                .zip(solver.mode_solution())
                .map(|(x, y)| a * x + b * y)
                .collect();
            let columns: Vec<usize> = (0..n).filter(|k| k % 3 == 1).collect();
            let mut p = vec![f64::NAN; n * m];
            solver.to_cells(&modes, &q, Some(&columns), &mut p);
            let (x, y) = (
                reference_solve(&coef, &axial, cavitated, &first),
                reference_solve(&coef, &axial, cavitated, &second),
            );
            let expected: Vec<f64> = x.iter().zip(&y).map(|(x, y)| a * x + b * y).collect();
            let scale = expected.iter().fold(0.0_f64, |acc, v| acc.max(v.abs()));
            for c in 0..n * m {
                if columns.contains(&(c / m)) {
                    assert!(
                        (p[c] - expected[c]).abs() <= 1e-10 * scale,
                        "set {i} cell {c}: {} vs {}",
                        p[c],
                        expected[c]
                    );
                } else {
                    assert!(
                        p[c].is_nan(),
                        "set {i} cell {c} outside the columns was written"
                    );
                }
            }
        }
    }
}
