//! The discrete Reynolds operator in the line-of-centres frame.
//!
//! Integrating docs/theory.md's equation over cell (k, j) (θ width Δψ_k, height Δz) and changing the
//! sign gives the symmetric M-matrix system A p = b with
//!
//!   (A p)_kj = w_j [g_k (p_kj − p_k+1,j) + g_k−1 (p_kj − p_k−1,j)] + d_k (T p_k·)_j,
//!   g_k = Δz h³(ψ_k+1) / (R² Δψ between centres k and k + 1)   (θ flux, face value of h³),
//!   d_k = Δψ_k h³(ψ_centre k)                                   (z flux: h depends on θ only),
//!   b_kj = w_j β_k + d_k t_j p_a,  β_k = −Δz [6μω (h(ψ_k+1) − h(ψ_k)) + 12μ ∫_cell ∂t h dψ],
//!
//! with T the folded axial operator, w_j its weights and t_j its row sums (mesh.rs: zero but
//! for the end row, whose wall conductance reaches the end z = ±L/2). The ends are held at the
//! ambient pressure p_a (gauge, above the cavitation pressure), which enters the end row as the
//! source d_k t_j p_a; with p_a = 0 the ends are at the cavitation pressure. The Couette term
//! is the exact difference of face values and the squeeze term the exact cell integral, so the
//! scheme conserves mass cell by cell. In the line-of-centres frame h = c + e_r cos ψ + e_t sin ψ
//! (e_t = 0 at the evaluation point) and ∂t h = v_r cos ψ + v_t sin ψ.

use super::mesh::{AxialMesh, ThetaMesh};

/// Per-θ-column coefficients of A and b (or their derivatives along one direction), and the
/// force weights: F_loc = Σ_kj 2 w_j p_kj (force_r_k, force_t_k).
///
/// An oil supply (supply.rs) adds a conductance `supply_k` from each cell of column k to the
/// supply pressure: (A p)_kj gains w_j supply_k p_kj and b_kj gains w_j supply_k p_supply.
/// The ends add b_kj += d_k t_j p_a (`ambient_pa`; for derivative coefficients, dd_k t_j p_a).
#[derive(Debug, Clone, Default)]
pub(super) struct Columns {
    pub g: Vec<f64>,
    pub d: Vec<f64>,
    pub beta: Vec<f64>,
    pub supply: Vec<f64>,
    pub supply_pressure_pa: f64,
    /// Gauge pressure p_a at both ends [Pa].
    pub ambient_pa: f64,
    pub force_r: Vec<f64>,
    pub force_t: Vec<f64>,
}

/// The state the coefficients depend on, in the line-of-centres frame.
#[derive(Debug, Clone, Copy)]
pub(super) struct Frame {
    pub radius_m: f64,
    pub clearance_m: f64,
    pub viscosity_pa_s: f64,
    /// |e| [m].
    pub e_r: f64,
    pub v_r: f64,
    pub v_t: f64,
    pub omega: f64,
    pub circumferential_flow: bool,
    /// Gauge pressure at both ends z = ±L/2 [Pa] (0: the cavitation pressure).
    pub ambient_pa: f64,
}

/// A direction of differentiation of the coefficients.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(super) enum Perturbation {
    /// e_r, including the motion of a graded mesh with ε.
    Radial,
    /// e_t with the mesh held fixed (used only at e = 0, where the mesh direction is +X).
    TangentialFixedMesh,
    RadialVelocity,
    TangentialVelocity,
    Omega,
    /// The supply arcs moving by +1 rad in ψ, everything else fixed (supply.rs: grooves fixed
    /// in the bearing move through a mesh that turns with the line of centres).
    SupplyShift,
}

impl Columns {
    fn resize(&mut self, n: usize) {
        for v in [
            &mut self.g,
            &mut self.d,
            &mut self.beta,
            &mut self.supply,
            &mut self.force_r,
            &mut self.force_t,
        ] {
            v.resize(n, 0.0);
        }
    }

    /// β_k + supply_k p_supply: the source of column k is w_j times this.
    #[inline]
    pub fn column_source(&self, k: usize) -> f64 {
        self.beta[k] + self.supply[k] * self.supply_pressure_pa
    }

    /// d_k p_a: the end source of column k is t_j times this (t_j the axial row sums).
    #[inline]
    pub fn end_source(&self, k: usize) -> f64 {
        self.d[k] * self.ambient_pa
    }

    /// Coefficients at `frame` on `mesh`.
    pub fn fill(&mut self, mesh: &ThetaMesh, axial: &AxialMesh, frame: &Frame) {
        let n = mesh.n;
        self.resize(n);
        self.supply.fill(0.0);
        self.supply_pressure_pa = 0.0;
        self.ambient_pa = frame.ambient_pa;
        let (c, x, dz) = (frame.clearance_m, frame.e_r, axial.dz);
        let (mu, r) = (frame.viscosity_pa_s, frame.radius_m);
        for k in 0..n {
            let (c0, c1) = (mesh.cos_face[k], mesh.cos_face[k + 1]);
            let (s0, s1) = (mesh.sin_face[k], mesh.sin_face[k + 1]);
            self.g[k] = if frame.circumferential_flow {
                let h_face = c + x * c1;
                dz * h_face.powi(3) / (r * r * mesh.gap(k))
            } else {
                0.0
            };
            let h_centre = c + x * mesh.cos_centre[k];
            self.d[k] = (mesh.face[k + 1] - mesh.face[k]) * h_centre.powi(3);
            // h(ψ_k+1) − h(ψ_k) = e_r (cos ψ_k+1 − cos ψ_k): no cancellation against c.
            let couette = 6.0 * mu * frame.omega * x * (c1 - c0);
            let squeeze = 12.0 * mu * (frame.v_r * (s1 - s0) - frame.v_t * (c1 - c0));
            self.beta[k] = -dz * (couette + squeeze);
            // F = −∫∫ p n R dθ dz with n_r = −cos ψ, n_t = −sin ψ (exact cell integrals).
            self.force_r[k] = r * dz * (s1 - s0);
            self.force_t[k] = -r * dz * (c1 - c0);
        }
    }

    /// Derivatives of the coefficients of `fill` along `direction`.
    pub fn fill_derivative(
        &mut self,
        mesh: &ThetaMesh,
        axial: &AxialMesh,
        frame: &Frame,
        direction: Perturbation,
    ) {
        let n = mesh.n;
        self.resize(n);
        self.supply.fill(0.0);
        self.supply_pressure_pa = 0.0;
        // p_a does not move: the end source's derivative is dd_k t_j p_a.
        self.ambient_pa = frame.ambient_pa;
        let (c, x, dz) = (frame.clearance_m, frame.e_r, axial.dz);
        let (mu, r) = (frame.viscosity_pa_s, frame.radius_m);
        let moving = direction == Perturbation::Radial;
        for k in 0..n {
            let (c0, c1) = (mesh.cos_face[k], mesh.cos_face[k + 1]);
            let (s0, s1) = (mesh.sin_face[k], mesh.sin_face[k + 1]);
            // Node rates dψ/dx (a graded mesh moves with e_r only).
            let (r0, r1, rc) = if moving {
                (
                    mesh.face_rate[k],
                    mesh.face_rate[k + 1],
                    mesh.centre_rate[k],
                )
            } else {
                (0.0, 0.0, 0.0)
            };
            // dh/dx at a node of angle ψ moving at rate ψ': explicit part + x·(−sin ψ)·ψ'.
            let dh = |cos: f64, sin: f64, rate: f64| match direction {
                Perturbation::Radial => cos - x * sin * rate,
                Perturbation::TangentialFixedMesh => sin,
                _ => 0.0,
            };
            let h_face = c + x * c1;
            let dh_face = dh(c1, s1, r1);
            self.g[k] = if frame.circumferential_flow {
                let gap = mesh.gap(k);
                let dgap = if moving { mesh.gap_rate(k) } else { 0.0 };
                dz / (r * r)
                    * (3.0 * h_face * h_face * dh_face / gap - h_face.powi(3) * dgap / (gap * gap))
            } else {
                0.0
            };
            let h_centre = c + x * mesh.cos_centre[k];
            let dh_centre = dh(mesh.cos_centre[k], mesh.sin_centre[k], rc);
            let width = mesh.face[k + 1] - mesh.face[k];
            self.d[k] =
                (r1 - r0) * h_centre.powi(3) + width * 3.0 * h_centre * h_centre * dh_centre;
            // Rates of the face trigonometry.
            let (dc0, dc1) = (-s0 * r0, -s1 * r1);
            let (ds0, ds1) = (c0 * r0, c1 * r1);
            let (couette, squeeze) = match direction {
                Perturbation::Radial => (
                    6.0 * mu * frame.omega * ((c1 - c0) + x * (dc1 - dc0)),
                    12.0 * mu * (frame.v_r * (ds1 - ds0) - frame.v_t * (dc1 - dc0)),
                ),
                Perturbation::TangentialFixedMesh => (6.0 * mu * frame.omega * (s1 - s0), 0.0),
                Perturbation::RadialVelocity => (0.0, 12.0 * mu * (s1 - s0)),
                Perturbation::TangentialVelocity => (0.0, -12.0 * mu * (c1 - c0)),
                Perturbation::Omega => (6.0 * mu * x * (c1 - c0), 0.0),
                Perturbation::SupplyShift => (0.0, 0.0),
            };
            self.beta[k] = -dz * (couette + squeeze);
            self.force_r[k] = r * dz * (ds1 - ds0);
            self.force_t[k] = -r * dz * (dc1 - dc0);
        }
    }
}

/// Cell index of (θ column k, folded z row j).
#[inline]
pub(super) fn cell(k: usize, j: usize, m: usize) -> usize {
    k * m + j
}

/// y = A x over all cells (x given on every cell); `coef` may hold derivative coefficients,
/// which gives dA/dx · x.
pub(super) fn apply(coef: &Columns, axial: &AxialMesh, x: &[f64], y: &mut [f64]) {
    let n = coef.g.len();
    let m = axial.m;
    let column = |k: usize| &x[k * m..(k + 1) * m];
    for (k, out) in y[..n * m].chunks_exact_mut(m).enumerate() {
        let prev = if k == 0 { n - 1 } else { k - 1 };
        let next = if k + 1 == n { 0 } else { k + 1 };
        let (g_next, g_prev, d) = (coef.g[k], coef.g[prev], coef.d[k]);
        let own = g_next + g_prev + coef.supply[k];
        let (here, before, after) = (column(k), column(prev), column(next));
        for j in 0..m {
            let theta = own * here[j] - g_next * after[j] - g_prev * before[j];
            out[j] = axial.weight[j] * theta + d * axial.diag[j] * here[j];
        }
        for j in 0..m - 1 {
            let coupling = d * axial.off[j];
            out[j] += coupling * here[j + 1];
            out[j + 1] += coupling * here[j];
        }
    }
}

/// b_kj = w_j (β_k + supply_k p_supply) + t_j d_k p_a.
#[inline]
pub(super) fn source(coef: &Columns, axial: &AxialMesh, c: usize) -> f64 {
    let (k, j) = (c / axial.m, c % axial.m);
    axial.weight[j] * coef.column_source(k) + axial.row_sum[j] * coef.end_source(k)
}

/// F_loc = Σ 2 w_j p_kj (force_r_k, force_t_k).
pub(super) fn force(coef: &Columns, axial: &AxialMesh, p: &[f64]) -> [f64; 2] {
    let m = axial.m;
    let mut f = [0.0; 2];
    for (k, column) in p.chunks_exact(m).enumerate() {
        let s: f64 = column
            .iter()
            .zip(&axial.weight)
            .map(|(p, w)| 2.0 * w * p)
            .sum();
        f[0] += s * coef.force_r[k];
        f[1] += s * coef.force_t[k];
    }
    f
}
