//! The line-of-centres basis and the squeeze/whirl velocities, in Cartesian form.
//!
//! ε̇ = v·u/c and εφ̇ = v·t/c (u = e/|e|, t = u turned +90°) never divide by ε, so nothing is
//! 0/0 at e = 0, where the line of centres is +X by convention (docs/theory.md section 2).

use super::Scalar;
use crate::physics::BearingGeometry;

/// Line-of-centres quantities at one state.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Frame<T> {
    /// ε = |e|/c.
    pub eps: T,
    /// u = e/|e| (the minimum-film direction), +X at e = 0.
    pub u: [T; 2],
    /// a = 2ε̇ [1/s].
    pub a: T,
    /// b = ε(2φ̇ − ω) [1/s].
    pub b: T,
}

impl<T: Scalar> Frame<T> {
    pub fn new(geometry: &BearingGeometry, e: [T; 2], v: [T; 2], omega: T) -> Self {
        let c = geometry.clearance_m;
        let norm2 = e[0] * e[0] + e[1] * e[1];
        let (eps, u) = if norm2.re() > 0.0 {
            let norm = norm2.sqrt();
            (norm / c, [e[0] / norm, e[1] / norm])
        } else {
            (T::zero(), [T::one(), T::zero()])
        };
        let t = [-u[1], u[0]];
        let eps_dot = (v[0] * u[0] + v[1] * u[1]) / c;
        let eps_phi_dot = (v[0] * t[0] + v[1] * t[1]) / c;
        Self {
            eps,
            u,
            a: eps_dot * 2.0,
            b: eps_phi_dot * 2.0 - eps * omega,
        }
    }

    /// t = u turned +90°.
    pub fn t(&self) -> [T; 2] {
        [-self.u[1], self.u[0]]
    }

    /// The Cartesian force from its line-of-centres components F = F_r u + F_t t.
    pub fn cartesian(&self, f_r: T, f_t: T) -> [T; 2] {
        let t = self.t();
        [f_r * self.u[0] + f_t * t[0], f_r * self.u[1] + f_t * t[1]]
    }
}

/// k = μ R L³ / (2 c²) [N·s], the factor in front of the J integrals (docs/theory.md section 2).
pub(crate) fn force_scale(geometry: &BearingGeometry) -> f64 {
    let c = geometry.clearance_m;
    geometry.viscosity_pa_s * geometry.radius_m() * geometry.length_m.powi(3) / (2.0 * c * c)
}

/// s = √(1 − ε²) written as √((1 − ε)(1 + ε)) so it keeps its digits near ε = 1.
pub(crate) fn sqrt_one_minus_sq<T: Scalar>(eps: T) -> T {
    ((T::one() - eps) * (T::one() + eps)).sqrt()
}
