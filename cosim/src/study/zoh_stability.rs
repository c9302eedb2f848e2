//! The zero-order hold's stability limit for one case (docs/theory.md section 4).
//!
//! Holding the film force over a communication step H is explicit Euler in the squeeze-film
//! damping: with the mechanism's mobility at the pin G = ∂ë/∂F and the film's damping
//! C = −∂F/∂v, a velocity error δv grows as (I − H G C) δv from step to step, so the hold is
//! stable only while |1 − H μ| ≤ 1 for every eigenvalue μ of G C, i.e. H ≤ 2 Re μ / |μ|²
//! (2 m / C for a mass m on a damper C). C grows without bound as the film thins, so the limit
//! is that of the thinnest film the case reaches: it is found on a linearised run of the same
//! case, whose coupling has no such limit.

use lubejoint::mechanism::{SliderCrank, State};
use nalgebra::{Matrix2, Vector2};

use super::{run_case, Case, CaseCoupling};
use crate::master::{CommunicationPoint, Coupling};

/// The fraction of the limit a zero-order-hold case without `run.step` steps at: at half the
/// limit H μ = 1 for the stiffest real mode, which the hold then damps in one step.
pub const DEFAULT_FRACTION_OF_LIMIT: f64 = 0.5;

/// Samples per revolution of the linearised run the limit is taken over: enough to resolve the
/// film's thinnest instants (about 1° of crank angle each).
const SAMPLES_PER_REVOLUTION: usize = 3600;

/// Where and how tightly the zero-order hold is limited.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ZohLimit {
    /// The largest stable communication step [s].
    pub step_limit_s: f64,
    pub t_s: f64,
    pub q_rad: f64,
    pub eps: f64,
    /// The largest eigenvalue of the film's damping (its symmetric part) there [N·s/m].
    pub damping_n_s_m: f64,
}

/// G = ∂ë/∂F of the mechanism at `point` (exact: the accelerations are affine in F).
fn mobility(crank: &SliderCrank, point: &CommunicationPoint) -> Result<Matrix2<f64>, String> {
    let y = State::from([
        point.q_rad,
        point.q_dot_rad_s,
        point.e_m.x,
        point.e_m.y,
        point.v_m_s.x,
        point.v_m_s.y,
    ]);
    let acceleration = |force: Vector2<f64>| -> Result<Vector2<f64>, String> {
        let (dy, _, _) = crank.derivative(&y, &force).map_err(|e| e.to_string())?;
        Ok(Vector2::new(dy[4], dy[5]))
    };
    let free = acceleration(Vector2::zeros())?;
    let along_x = acceleration(Vector2::x())? - free;
    let along_y = acceleration(Vector2::y())? - free;
    Ok(Matrix2::from_columns(&[along_x, along_y]))
}

/// The largest stable H for the hold on `gc` = G C: min over the eigenvalues μ with Re μ > 0 of
/// 2 Re μ / |μ|² (∞ when none damps).
fn step_limit_s(gc: &Matrix2<f64>) -> f64 {
    let half_trace = 0.5 * gc.trace();
    let discriminant = half_trace * half_trace - gc.determinant();
    let eigenvalues: [(f64, f64); 2] = if discriminant >= 0.0 {
        let root = discriminant.sqrt();
        [(half_trace + root, 0.0), (half_trace - root, 0.0)]
    } else {
        let root = (-discriminant).sqrt();
        [(half_trace, root), (half_trace, -root)]
    };
    eigenvalues
        .iter()
        .filter(|(re, _)| *re > 0.0)
        .map(|(re, im)| 2.0 * re / (re * re + im * im))
        .fold(f64::INFINITY, f64::min)
}

/// The zero-order hold's limit for `case`, from a linearised run of it (its mechanism, bearing
/// and length; K and C recorded at 3600 samples per revolution).
pub fn zoh_step_limit(case: &Case) -> Result<ZohLimit, String> {
    let reference = Case {
        coupling: CaseCoupling::Fmi(Coupling::linearized_default()),
        points_per_revolution: SAMPLES_PER_REVOLUTION,
        output_damping: true,
        ..case.clone()
    };
    let run = run_case(&reference, &mut |_| {}).map_err(|e| {
        format!("the linearized run that finds the zero-order hold's stability limit failed: {e}")
    })?;
    let crank = SliderCrank::new(case.mechanism).map_err(|e| e.to_string())?;
    let mut tightest: Option<ZohLimit> = None;
    for point in &run.samples {
        let damping = point.film.damping_n_s_m;
        let limit = step_limit_s(&(mobility(&crank, point)? * damping));
        if tightest.is_none_or(|t| limit < t.step_limit_s) {
            let symmetric = 0.5 * (damping + damping.transpose());
            tightest = Some(ZohLimit {
                step_limit_s: limit,
                t_s: point.t_s,
                q_rad: point.q_rad,
                eps: point.eps,
                damping_n_s_m: symmetric.symmetric_eigenvalues().max(),
            });
        }
    }
    tightest.ok_or_else(|| "the linearized run gave no samples".to_string())
}

/// Settles the communication step of a zero-order-hold `case`: `given_step_s` when it is
/// within the case's stability limit or `allow_unstable`, else an error saying why; without
/// one, [`DEFAULT_FRACTION_OF_LIMIT`] of the limit. Returns the limit; None for other couplings.
pub fn settle_zoh_step(
    case: &mut Case,
    given_step_s: Option<f64>,
    allow_unstable: bool,
) -> Result<Option<ZohLimit>, String> {
    if !matches!(
        case.coupling,
        CaseCoupling::Fmi(Coupling::ZeroOrderHold { .. })
    ) {
        return Ok(None);
    }
    let limit = zoh_step_limit(case)?;
    let step_s = match given_step_s {
        None => DEFAULT_FRACTION_OF_LIMIT * limit.step_limit_s,
        Some(given) if given <= limit.step_limit_s || allow_unstable => given,
        Some(given) => return Err(above_limit(given, &limit)),
    };
    case.coupling = CaseCoupling::Fmi(Coupling::ZeroOrderHold { step_s });
    Ok(Some(limit))
}

/// Why `given` is unstable, and what to do instead.
pub fn above_limit(given: f64, limit: &ZohLimit) -> String {
    format!(
        "run.step = {given:e} s is above the zero-order hold's stability limit for this case, \
         {:.3e} s: holding the film force over a step is explicit Euler in the squeeze-film \
         damping, stable only for steps below 2 Re(mu)/|mu|^2 over the eigenvalues mu of G C \
         (G the mechanism's mobility at the pin, C the film's damping, 2 m/C for a mass m; \
         docs/theory.md section 4). The limit is tightest at t = {:.6} s, crank angle \
         {:.1} deg, eps = {:.4}, where C reaches {:.3e} N.s/m (from a linearized run of the \
         same case). Use run.step <= {:.3e}, leave run.step out (half the limit is used), or \
         coupling = \"linearized\" (or set run.allow_unstable_step = true to run it anyway)",
        limit.step_limit_s,
        limit.t_s,
        limit.q_rad.to_degrees(),
        limit.eps,
        limit.damping_n_s_m,
        limit.step_limit_s,
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_mass_on_a_damper_is_stable_up_to_two_m_over_c() {
        // Explicit Euler on m v' = −c v: v_{n+1} = (1 − H c/m) v_n, stable for H ≤ 2 m / c.
        let (m, c) = (0.5, 1e6);
        let gc = Matrix2::identity() / m * c;
        assert!((step_limit_s(&gc) - 2.0 * m / c).abs() < 1e-20);
        // Two modes: the stiffer one limits.
        let gc = Matrix2::new(4.0, 0.0, 0.0, 1.0);
        assert_eq!(step_limit_s(&gc), 0.5);
    }

    #[test]
    fn a_rotating_mode_is_limited_by_its_complex_eigenvalues() {
        // μ = a ± i b: |1 − H μ|² = (1 − H a)² + (H b)² ≤ 1 ⇔ H ≤ 2 a / (a² + b²).
        let (a, b) = (3.0, 4.0);
        let gc = Matrix2::new(a, -b, b, a);
        assert!((step_limit_s(&gc) - 2.0 * a / 25.0).abs() < 1e-15);
        let h = step_limit_s(&gc);
        let growth = |h: f64| ((1.0 - h * a).powi(2) + (h * b).powi(2)).sqrt();
        assert!(growth(0.99 * h) < 1.0 && growth(1.01 * h) > 1.0);
        // A film that feeds energy in everywhere limits nothing.
        assert_eq!(step_limit_s(&(-Matrix2::identity())), f64::INFINITY);
    }
}
