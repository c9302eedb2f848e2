//! The paper's global error (its Eq. 26): relative RMS of a model's signal against the
//! reference's, over the same samples.

use crate::master::CommunicationPoint;

/// sqrt(Σ(model − reference)²/N) / sqrt(Σ reference²/N), or `None` when the reference is zero
/// or the signals have different lengths.
pub fn relative_rms(model: &[f64], reference: &[f64]) -> Option<f64> {
    if model.len() != reference.len() || model.is_empty() {
        return None;
    }
    let difference: f64 = model
        .iter()
        .zip(reference)
        .map(|(m, r)| (m - r).powi(2))
        .sum();
    let norm: f64 = reference.iter().map(|r| r * r).sum();
    (norm > 0.0).then(|| (difference / norm).sqrt())
}

/// The samples with crank angle in [from, to] [rad] (both ends included, to rounding).
pub fn window(samples: &[CommunicationPoint], (from, to): (f64, f64)) -> Vec<CommunicationPoint> {
    samples
        .iter()
        .filter(|p| p.q_rad >= from - 1e-9 && p.q_rad <= to + 1e-9)
        .copied()
        .collect()
}

/// Global errors [%] of (e_x, e_y, F_x, F_y) between two runs sampled at the same crank
/// angles, over the samples with crank angle in [from_rad, to_rad] (e.g. the 5th revolution).
pub fn global_errors_percent(
    model: &[CommunicationPoint],
    reference: &[CommunicationPoint],
    from_rad: f64,
    to_rad: f64,
) -> Option<[f64; 4]> {
    let (a, b) = (
        window(model, (from_rad, to_rad)),
        window(reference, (from_rad, to_rad)),
    );
    let signal = |run: &[CommunicationPoint], k: usize| -> Vec<f64> {
        run.iter()
            .map(|p| [p.e_m.x, p.e_m.y, p.force_n.x, p.force_n.y][k])
            .collect()
    };
    let mut out = [0.0; 4];
    for (k, slot) in out.iter_mut().enumerate() {
        *slot = 100.0 * relative_rms(&signal(&a, k), &signal(&b, k))?;
    }
    Some(out)
}

/// Relative RMS of the eccentricity vector, sqrt(Σ|e − e_ref|² / Σ|e_ref|²), over the samples
/// with crank angle in `window` [rad]; `None` when the runs do not sample the same angles.
pub fn orbit_relative_rms(
    model: &[CommunicationPoint],
    reference: &[CommunicationPoint],
    window_rad: (f64, f64),
) -> Option<f64> {
    let (a, b) = (window(model, window_rad), window(reference, window_rad));
    let same_angles = a.len() == b.len()
        && !a.is_empty()
        && a.iter()
            .zip(&b)
            .all(|(p, r)| (p.q_rad - r.q_rad).abs() < 1e-6);
    if !same_angles {
        return None;
    }
    let difference: f64 = a
        .iter()
        .zip(&b)
        .map(|(p, r)| (p.e_m - r.e_m).norm_squared())
        .sum();
    let norm: f64 = b.iter().map(|r| r.e_m.norm_squared()).sum();
    (norm > 0.0).then(|| (difference / norm).sqrt())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn relative_rms_of_a_scaled_signal_is_the_scale_error() {
        // model = 1.1 × reference ⇒ the relative RMS is exactly 0.1, whatever the signal.
        let reference: Vec<f64> = (0..100).map(|i| (i as f64 * 0.1).sin()).collect();
        let model: Vec<f64> = reference.iter().map(|r| 1.1 * r).collect();
        assert!((relative_rms(&model, &reference).unwrap() - 0.1).abs() < 1e-12);
        assert_eq!(relative_rms(&model[..3], &reference), None);
        assert_eq!(relative_rms(&[1.0], &[0.0]), None);
    }

    #[test]
    fn orbit_error_of_a_scaled_orbit_is_the_scale_error() {
        // e = 1.05 × e_ref at every angle ⇒ exactly 5 %; a shifted sampling is refused.
        let orbit = |scale: f64, shift: f64| -> Vec<CommunicationPoint> {
            (0..50)
                .map(|i| {
                    let q = 0.1 * i as f64 + shift;
                    CommunicationPoint {
                        t_s: q,
                        q_rad: q,
                        q_dot_rad_s: 1.0,
                        e_m: nalgebra::Vector2::new(q.cos(), 0.5 * q.sin()) * scale,
                        v_m_s: nalgebra::Vector2::zeros(),
                        omega_rad_s: 0.0,
                        force_n: nalgebra::Vector2::zeros(),
                        eps: 0.0,
                        h_min_m: 0.0,
                    }
                })
                .collect()
        };
        let error = orbit_relative_rms(&orbit(1.05, 0.0), &orbit(1.0, 0.0), (0.0, 10.0));
        assert!((error.unwrap() - 0.05).abs() < 1e-12);
        assert_eq!(
            orbit_relative_rms(&orbit(1.0, 0.05), &orbit(1.0, 0.0), (0.0, 10.0)),
            None
        );
    }
}
