//! Shared by the Finite model's tests: its coefficients by central differences.

use lubejoint::physics::{FilmCoefficients, Kinematics};
use nalgebra::{Matrix2, Vector2};

/// K = −∂F/∂e, C = −∂F/∂v and ∂F/∂ω of `force` at `k` by central differences (steps 1e-7 of
/// `clearance_m` and of |v|, 1e-6 of ω). Pass a force that builds a fresh model per call, so
/// that no warm start plays a part.
pub fn central_differences(
    force: impl Fn(&Kinematics) -> Vector2<f64>,
    k: &Kinematics,
    clearance_m: f64,
) -> FilmCoefficients {
    let he = 1e-7 * clearance_m;
    let hv = 1e-7 * k.velocity_m_s.norm();
    let mut stiffness = Matrix2::zeros();
    let mut damping = Matrix2::zeros();
    for j in 0..2 {
        let (mut kp, mut km) = (*k, *k);
        kp.eccentricity_m[j] += he;
        km.eccentricity_m[j] -= he;
        stiffness.set_column(j, &(-(force(&kp) - force(&km)) / (2.0 * he)));
        let (mut kp, mut km) = (*k, *k);
        kp.velocity_m_s[j] += hv;
        km.velocity_m_s[j] -= hv;
        damping.set_column(j, &(-(force(&kp) - force(&km)) / (2.0 * hv)));
    }
    let hw = 1e-6 * k.omega_rad_s;
    let (mut kp, mut km) = (*k, *k);
    kp.omega_rad_s += hw;
    km.omega_rad_s -= hw;
    FilmCoefficients {
        stiffness_n_m: stiffness,
        damping_n_s_m: damping,
        force_per_omega_n_s: (force(&kp) - force(&km)) / (2.0 * hw),
    }
}
