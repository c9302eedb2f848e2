//! The axial eigenmodes that make the discrete Reynolds operator separable.
//!
//! h depends on θ only, so the folded operator is a sum of two Kronecker products,
//! A = G ⊗ W + D ⊗ T: G the θ couplings (n × n, tridiagonal and periodic, plus any supply
//! conductance on its diagonal), D = diag(d_k) the columns' axial factors, W = diag(w_j) and T
//! the folded axial weights and operator (mesh.rs). The generalised eigenvectors of T φ = λ W φ,
//! normalised so that Φᵀ W Φ = I and Φᵀ T Φ = Λ, turn it into m independent θ problems:
//! p_k· = Φ q_k·, and mode l solves (G + λ_l D) q_·l = Φᵀ b (separable.rs). The axial mesh is
//! fixed for the model's life, so the modes are computed once, when it is built.

use super::mesh::AxialMesh;
use nalgebra::{DMatrix, SymmetricEigen};

#[derive(Debug, Clone, Default)]
pub(super) struct AxialModes {
    pub m: usize,
    /// Φ, row-major by axial cell: `shape[j * m + l]` = φ_l(z_j).
    pub shape: Vec<f64>,
    /// Φᵀ: `mode_shape[l * m + j]` = φ_l(z_j) (for sums over modes, cell by cell).
    pub mode_shape: Vec<f64>,
    /// λ_l (≥ 0, ascending) [1/m²].
    pub eigenvalue: Vec<f64>,
    /// φ_lᵀ W 1: the weight of mode l in a right-hand side or force weight w_j · (column value).
    pub load: Vec<f64>,
    /// φ_lᵀ t, t the row sums of the folded axial operator: the weight of mode l in the end
    /// source t_j · (column value).
    pub end_load: Vec<f64>,
}

impl AxialModes {
    pub fn new(axial: &AxialMesh) -> Self {
        let m = axial.m;
        // W^{-1/2} T W^{-1/2} is symmetric; its eigenvectors ψ give φ = W^{-1/2} ψ.
        let scale: Vec<f64> = axial.weight.iter().map(|w| 1.0 / w.sqrt()).collect();
        let mut t = DMatrix::zeros(m, m);
        for j in 0..m {
            t[(j, j)] = axial.diag[j] * scale[j] * scale[j];
            if j + 1 < m {
                let v = axial.off[j] * scale[j] * scale[j + 1];
                t[(j, j + 1)] = v;
                t[(j + 1, j)] = v;
            }
        }
        let eigen = SymmetricEigen::new(t);
        let mut order: Vec<usize> = (0..m).collect();
        order.sort_by(|&a, &b| eigen.eigenvalues[a].total_cmp(&eigen.eigenvalues[b]));
        let mut shape = vec![0.0; m * m];
        let mut mode_shape = vec![0.0; m * m];
        let mut eigenvalue = vec![0.0; m];
        let mut load = vec![0.0; m];
        let mut end_load = vec![0.0; m];
        for (l, &source) in order.iter().enumerate() {
            eigenvalue[l] = eigen.eigenvalues[source];
            for j in 0..m {
                let phi = eigen.eigenvectors[(j, source)] * scale[j];
                shape[j * m + l] = phi;
                mode_shape[l * m + j] = phi;
                load[l] += phi * axial.weight[j];
                end_load[l] += phi * axial.row_sum[j];
            }
        }
        Self {
            m,
            shape,
            mode_shape,
            eigenvalue,
            load,
            end_load,
        }
    }

    /// φ_·(z_j): row j of Φ.
    #[inline]
    pub fn row(&self, j: usize) -> &[f64] {
        &self.shape[j * self.m..(j + 1) * self.m]
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Φᵀ W Φ = I and T Φ = W Φ Λ, on uniform and graded, odd and even meshes.
    #[test]
    fn modes_diagonalise_the_folded_axial_operator() {
        for (n_z, grading, wall) in [(8, 0.0, true), (9, 0.5, false), (25, 0.9, true)] {
            let axial = AxialMesh::new(n_z, 0.02, grading, wall);
            let modes = AxialModes::new(&axial);
            let m = axial.m;
            let t = |a: usize, b: usize| {
                if a == b {
                    axial.diag[a]
                } else if a + 1 == b {
                    axial.off[a]
                } else if b + 1 == a {
                    axial.off[b]
                } else {
                    0.0
                }
            };
            let scale = modes.eigenvalue[m - 1];
            for l in 0..m {
                assert!(modes.eigenvalue[l] > 0.0);
                for q in 0..m {
                    let gram: f64 = (0..m)
                        .map(|j| modes.row(j)[l] * axial.weight[j] * modes.row(j)[q])
                        .sum();
                    let expected = if l == q { 1.0 } else { 0.0 };
                    assert!((gram - expected).abs() < 1e-12, "gram {l} {q}: {gram}");
                }
                for a in 0..m {
                    let tphi: f64 = (0..m).map(|b| t(a, b) * modes.row(b)[l]).sum();
                    let wphil = axial.weight[a] * modes.row(a)[l] * modes.eigenvalue[l];
                    assert!((tphi - wphil).abs() < 1e-10 * scale, "eigen {l} at {a}");
                }
            }
        }
    }
}
