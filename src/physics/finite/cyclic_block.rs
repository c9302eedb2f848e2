//! A direct solver for block-cyclic-tridiagonal systems with dense m × m diagonal blocks and
//! diagonal off-diagonal blocks: the θ chain of the mass-conserving film (one block per θ
//! column, m the folded axial cells).
//!
//! Row block k couples to k − 1 and k + 1 (periodic) through diagonal matrices. Gaussian
//! elimination in the natural order confines the fill to the band, the last block column and
//! the last block row, so one solve costs about 8 m³ operations per block. It does not pivot:
//! the mass-conserving matrix is a Z-matrix whose columns are diagonally dominant (a column
//! sums to the conductances to the supply and the ends, or to the storage term), and Gaussian
//! elimination keeps that property, so every pivot is positive and the growth is bounded.

/// The system and its elimination buffers (sized on first use, then reused).
#[derive(Debug, Clone, Default)]
pub(super) struct CyclicBlockTridiagonal {
    n: usize,
    m: usize,
    /// Diagonal blocks, row-major, block k at k·m².
    pub diag: Vec<f64>,
    /// Coupling of row (k, j) to (k − 1, j) and to (k + 1, j), at k·m + j (periodic in k).
    pub lower: Vec<f64>,
    pub upper: Vec<f64>,
    /// Per block k < n − 1: P_k⁻¹ diag(U_k) and P_k⁻¹ V_k (V_k: coupling of row k to the last
    /// block column after elimination), m² each.
    next: Vec<f64>,
    last: Vec<f64>,
    /// Current coupling of the last block row to block column k (m²), and a scratch block.
    bottom: Vec<f64>,
    scratch: Vec<f64>,
}

impl CyclicBlockTridiagonal {
    /// Sizes the system for `n` ≥ 3 blocks of `m` and zeroes it.
    pub fn reset(&mut self, n: usize, m: usize) {
        assert!(n >= 3 && m >= 1, "cyclic block system needs n >= 3 blocks");
        self.n = n;
        self.m = m;
        for (v, len) in [
            (&mut self.diag, n * m * m),
            (&mut self.lower, n * m),
            (&mut self.upper, n * m),
        ] {
            v.clear();
            v.resize(len, 0.0);
        }
        for (v, len) in [
            (&mut self.next, n * m * m),
            (&mut self.last, n * m * m),
            (&mut self.bottom, m * m),
            (&mut self.scratch, m * m),
        ] {
            v.resize(len, 0.0);
        }
    }

    /// Solves the system for `rhs` (in place: on return it holds the solution). Destroys the
    /// matrix. Returns false if a pivot is not positive and finite (never for the matrices
    /// described in the module comment).
    pub fn solve(&mut self, rhs: &mut [f64]) -> bool {
        let (n, m) = (self.n, self.m);
        let mm = m * m;
        let last_block = n - 1;
        // V_k (the last-column coupling) lives in `last` until it is overwritten by P⁻¹ V_k.
        self.last.fill(0.0);
        for j in 0..m {
            // Row 0 couples to block n − 1 through its lower (periodic) entry.
            self.last[j * m + j] = self.lower[j];
            // Row n − 2 couples to block n − 1 through its upper entry.
            self.last[(n - 2) * mm + j * m + j] += self.upper[(n - 2) * m + j];
        }
        // The last row couples to block 0 through its upper (periodic) entry.
        self.bottom.fill(0.0);
        for j in 0..m {
            self.bottom[j * m + j] = self.upper[last_block * m + j];
        }
        for k in 0..last_block {
            if k == n - 2 {
                // Row n − 1 also couples to block n − 2 through its own lower entry.
                for j in 0..m {
                    self.bottom[j * m + j] += self.lower[last_block * m + j];
                }
            }
            let pivot = &mut self.diag[k * mm..(k + 1) * mm];
            if !lu_in_place(pivot, m) {
                return false;
            }
            // X_next = P⁻¹ diag(U_k) (only while block k + 1 is not the last one).
            let has_next = k + 1 < last_block;
            let next = &mut self.next[k * mm..(k + 1) * mm];
            if has_next {
                next.fill(0.0);
                for j in 0..m {
                    next[j * m + j] = self.upper[k * m + j];
                }
                lu_solve_columns(pivot, m, next);
            }
            let last = &mut self.last[k * mm..(k + 1) * mm];
            lu_solve_columns(pivot, m, last);
            let y = &mut rhs[k * m..(k + 1) * m];
            lu_solve_vector(pivot, m, y);
            let (done, rest) = rhs.split_at_mut((k + 1) * m);
            let y_k = &done[k * m..];
            if has_next {
                // Row k + 1: D −= diag(L) X_next, V −= diag(L) X_last, y −= L y_k.
                let d_next = &mut self.diag[(k + 1) * mm..(k + 2) * mm];
                let (last_head, last_tail) = self.last.split_at_mut((k + 1) * mm);
                let x_last = &last_head[k * mm..];
                let v_next = &mut last_tail[..mm];
                let x_next = &self.next[k * mm..(k + 1) * mm];
                for r in 0..m {
                    let l = self.lower[(k + 1) * m + r];
                    if l != 0.0 {
                        for c in 0..m {
                            d_next[r * m + c] -= l * x_next[r * m + c];
                            v_next[r * m + c] -= l * x_last[r * m + c];
                        }
                        rest[r] -= l * y_k[r];
                    }
                }
            }
            // Last row: D_last −= W X_last, y_last −= W y_k, W ← −W X_next.
            let x_last = &self.last[k * mm..(k + 1) * mm];
            let diag_last = &mut self.diag[last_block * mm..];
            let y_last_offset = (last_block - k - 1) * m;
            for r in 0..m {
                let w_row = &self.bottom[r * m..(r + 1) * m];
                let mut y_sub = 0.0;
                for (t, &w) in w_row.iter().enumerate() {
                    if w != 0.0 {
                        y_sub += w * y_k[t];
                        let x_row = &x_last[t * m..(t + 1) * m];
                        for (d, x) in diag_last[r * m..(r + 1) * m].iter_mut().zip(x_row) {
                            *d -= w * x;
                        }
                    }
                }
                rest[y_last_offset + r] -= y_sub;
            }
            if has_next {
                let x_next = &self.next[k * mm..(k + 1) * mm];
                self.scratch.fill(0.0);
                for r in 0..m {
                    for t in 0..m {
                        let w = self.bottom[r * m + t];
                        if w != 0.0 {
                            for c in 0..m {
                                self.scratch[r * m + c] -= w * x_next[t * m + c];
                            }
                        }
                    }
                }
                std::mem::swap(&mut self.bottom, &mut self.scratch);
            }
        }
        let pivot = &mut self.diag[last_block * mm..];
        if !lu_in_place(pivot, m) {
            return false;
        }
        lu_solve_vector(pivot, m, &mut rhs[last_block * m..]);
        // Back substitution: x_k = y_k − X_next x_{k+1} − X_last x_{n−1}.
        let (head, x_end) = rhs.split_at_mut(last_block * m);
        for k in (0..last_block).rev() {
            let (before, after) = head.split_at_mut((k + 1) * m);
            let x_k = &mut before[k * m..];
            let x_last = &self.last[k * mm..(k + 1) * mm];
            for r in 0..m {
                let mut s = 0.0;
                for c in 0..m {
                    s += x_last[r * m + c] * x_end[c];
                }
                x_k[r] -= s;
            }
            if k + 1 < last_block {
                let x_next = &self.next[k * mm..(k + 1) * mm];
                let x_following = &after[..m];
                for r in 0..m {
                    let mut s = 0.0;
                    for c in 0..m {
                        s += x_next[r * m + c] * x_following[c];
                    }
                    x_k[r] -= s;
                }
            }
        }
        rhs.iter().all(|v| v.is_finite())
    }
}

/// LU without pivoting, in place (unit lower factor below the diagonal).
fn lu_in_place(a: &mut [f64], m: usize) -> bool {
    for p in 0..m {
        let pivot = a[p * m + p];
        if !(pivot > 0.0 && pivot.is_finite()) {
            return false;
        }
        for r in p + 1..m {
            let factor = a[r * m + p] / pivot;
            if factor != 0.0 {
                a[r * m + p] = factor;
                for c in p + 1..m {
                    a[r * m + c] -= factor * a[p * m + c];
                }
            } else {
                a[r * m + p] = 0.0;
            }
        }
    }
    true
}

fn lu_solve_vector(lu: &[f64], m: usize, y: &mut [f64]) {
    for r in 1..m {
        let mut s = y[r];
        for c in 0..r {
            s -= lu[r * m + c] * y[c];
        }
        y[r] = s;
    }
    for r in (0..m).rev() {
        let mut s = y[r];
        for c in r + 1..m {
            s -= lu[r * m + c] * y[c];
        }
        y[r] = s / lu[r * m + r];
    }
}

/// X ← LU⁻¹ X for a row-major m × m X.
fn lu_solve_columns(lu: &[f64], m: usize, x: &mut [f64]) {
    for r in 1..m {
        for c in 0..r {
            let f = lu[r * m + c];
            if f != 0.0 {
                for col in 0..m {
                    x[r * m + col] -= f * x[c * m + col];
                }
            }
        }
    }
    for r in (0..m).rev() {
        for c in r + 1..m {
            let f = lu[r * m + c];
            if f != 0.0 {
                for col in 0..m {
                    x[r * m + col] -= f * x[c * m + col];
                }
            }
        }
        let inv = 1.0 / lu[r * m + r];
        for col in 0..m {
            x[r * m + col] *= inv;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A random column-diagonally-dominant Z-matrix system against a dense Gaussian
    /// elimination of the same matrix (the independent method).
    #[test]
    fn matches_dense_elimination() {
        for (n, m) in [(3, 1), (4, 3), (7, 5)] {
            let size = n * m;
            let mut dense = vec![0.0; size * size];
            let mut system = CyclicBlockTridiagonal::default();
            system.reset(n, m);
            let mut seed = 12345_u64 + (n * m) as u64;
            let mut rand = || {
                seed = seed
                    .wrapping_mul(6364136223846793005)
                    .wrapping_add(1442695040888963407);
                ((seed >> 11) as f64) / ((1u64 << 53) as f64)
            };
            for k in 0..n {
                for j in 0..m {
                    let row = k * m + j;
                    let lower = -rand();
                    let upper = -rand();
                    system.lower[row] = lower;
                    system.upper[row] = upper;
                    dense[row * size + ((k + n - 1) % n) * m + j] += lower;
                    dense[row * size + ((k + 1) % n) * m + j] += upper;
                    for c in 0..m {
                        if c != j && c.abs_diff(j) == 1 {
                            let v = -rand();
                            system.diag[k * m * m + j * m + c] = v;
                            dense[row * size + k * m + c] = v;
                        }
                    }
                }
            }
            // Diagonal: the column sums of the off-diagonal magnitudes plus a margin.
            for col in 0..size {
                let off: f64 = (0..size)
                    .filter(|&r| r != col)
                    .map(|r| dense[r * size + col].abs())
                    .sum();
                let d = off + 0.1 + rand();
                dense[col * size + col] = d;
                let (k, j) = (col / m, col % m);
                system.diag[k * m * m + j * m + j] = d;
            }
            let b: Vec<f64> = (0..size).map(|_| rand() - 0.5).collect();
            let mut x = b.clone();
            assert!(system.solve(&mut x));
            // Residual of the dense matrix.
            for r in 0..size {
                let ax: f64 = (0..size).map(|c| dense[r * size + c] * x[c]).sum();
                assert!(
                    (ax - b[r]).abs() < 1e-12,
                    "n {n} m {m} row {r}: {ax} vs {}",
                    b[r]
                );
            }
        }
    }
}
