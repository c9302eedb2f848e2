//! Dense output of one accepted step: the cubic Hermite interpolant through both ends and
//! their derivatives (order 3, matching ROS34PW2; the derivatives at the step ends are the
//! evaluations the integrator makes anyway).

use super::rosenbrock::Rates;
use nalgebra::SVector;

/// One accepted step, for dense output (cubic Hermite: order 3, matching the method).
pub struct Segment<'a, const N: usize, const M: usize> {
    pub t0: f64,
    pub t1: f64,
    pub y0: &'a SVector<f64, N>,
    pub y1: &'a SVector<f64, N>,
    pub z0: &'a SVector<f64, M>,
    pub z1: &'a SVector<f64, M>,
    pub f0: &'a Rates<N, M>,
    pub f1: &'a Rates<N, M>,
}

impl<const N: usize, const M: usize> Segment<'_, N, M> {
    /// y and z at `t` in [t0, t1].
    pub fn state_at(&self, t: f64) -> (SVector<f64, N>, SVector<f64, M>) {
        let h = self.t1 - self.t0;
        let s = if h > 0.0 { (t - self.t0) / h } else { 1.0 };
        let (h00, h10, h01, h11) = hermite_basis(s);
        let y = self.y0 * h00 + self.f0.dy * (h10 * h) + self.y1 * h01 + self.f1.dy * (h11 * h);
        let z = self.z0 * h00 + self.f0.dz * (h10 * h) + self.z1 * h01 + self.f1.dz * (h11 * h);
        (y, z)
    }

    /// Component `i` of y at `t` and its time derivative.
    pub fn component_at(&self, i: usize, t: f64) -> (f64, f64) {
        let h = self.t1 - self.t0;
        let s = (t - self.t0) / h;
        let (h00, h10, h01, h11) = hermite_basis(s);
        let (d00, d10, d01, d11) = (
            6.0 * s * (s - 1.0),
            (1.0 - s) * (1.0 - 3.0 * s),
            6.0 * s * (1.0 - s),
            s * (3.0 * s - 2.0),
        );
        let (a, b, fa, fb) = (self.y0[i], self.y1[i], self.f0.dy[i], self.f1.dy[i]);
        (
            h00 * a + h10 * h * fa + h01 * b + h11 * h * fb,
            (d00 * a + d01 * b) / h + d10 * fa + d11 * fb,
        )
    }
}

fn hermite_basis(s: f64) -> (f64, f64, f64, f64) {
    let s2 = s * s;
    let s3 = s2 * s;
    (
        2.0 * s3 - 3.0 * s2 + 1.0,
        s3 - 2.0 * s2 + s,
        3.0 * s2 - 2.0 * s3,
        s3 - s2,
    )
}
