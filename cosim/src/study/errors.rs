//! The paper's global error (its Eq. 26) of a model's signal against the reference's.
//!
//! Eq. 26 as printed is ambiguous: its square root may enclose the whole sums (the ratio of
//! the RMS values, [`Reading::RmsRatio`]) or each term (Σ|Δ| / Σ|ref|,
//! [`Reading::AbsoluteSum`]). And the paper sums over "NP points in time", while a free crank
//! that slows under load reaches the same crank angle at different times in different models:
//! the error can be taken at the same instants ([`Basis::Time`]) or at the same crank angles
//! ([`Basis::CrankAngle`]). The study computes all four.

use crate::master::CommunicationPoint;

/// How Eq. 26's square root is read.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Reading {
    /// sqrt(Σ(model − reference)²) / sqrt(Σ reference²).
    RmsRatio,
    /// Σ|model − reference| / Σ|reference|.
    AbsoluteSum,
}

/// Where the two runs are compared.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Basis {
    /// At the same instants: uniform times over the reference's compared window.
    Time,
    /// At the same crank angles (the runs' own uniform crank-angle samples).
    CrankAngle,
}

impl Reading {
    pub const ALL: [Reading; 2] = [Reading::RmsRatio, Reading::AbsoluteSum];
    pub fn name(self) -> &'static str {
        match self {
            Reading::RmsRatio => "rms_ratio",
            Reading::AbsoluteSum => "abs_sum",
        }
    }
}

impl Basis {
    pub const ALL: [Basis; 2] = [Basis::Time, Basis::CrankAngle];
    pub fn name(self) -> &'static str {
        match self {
            Basis::Time => "time",
            Basis::CrankAngle => "crank_angle",
        }
    }
}

/// Eq. 26 under `reading`; `None` when the reference is zero or the lengths differ.
pub fn relative_error(model: &[f64], reference: &[f64], reading: Reading) -> Option<f64> {
    if model.len() != reference.len() || model.is_empty() {
        return None;
    }
    let pairs = model.iter().zip(reference);
    let (difference, norm): (f64, f64) = match reading {
        Reading::RmsRatio => pairs.fold((0.0, 0.0), |(d, n), (m, r)| {
            (d + (m - r).powi(2), n + r * r)
        }),
        Reading::AbsoluteSum => pairs.fold((0.0, 0.0), |(d, n), (m, r)| {
            (d + (m - r).abs(), n + r.abs())
        }),
    };
    (norm > 0.0).then(|| match reading {
        Reading::RmsRatio => (difference / norm).sqrt(),
        Reading::AbsoluteSum => difference / norm,
    })
}

/// sqrt(Σ(model − reference)²/N) / sqrt(Σ reference²/N), or `None` when the reference is zero
/// or the signals have different lengths.
pub fn relative_rms(model: &[f64], reference: &[f64]) -> Option<f64> {
    relative_error(model, reference, Reading::RmsRatio)
}

/// The samples with crank angle in [from, to] [rad] (both ends included, to rounding).
pub fn window(samples: &[CommunicationPoint], (from, to): (f64, f64)) -> Vec<CommunicationPoint> {
    samples
        .iter()
        .filter(|p| p.q_rad >= from - 1e-9 && p.q_rad <= to + 1e-9)
        .copied()
        .collect()
}

/// The compared signals of a sample: (e_x, e_y, F_x, F_y).
fn signals(p: &CommunicationPoint) -> [f64; 4] {
    [p.e_m.x, p.e_m.y, p.force_n.x, p.force_n.y]
}

/// The run's signals linearly interpolated at time `t_s` (samples in increasing time); `None`
/// outside the run.
fn at_time(run: &[CommunicationPoint], t_s: f64) -> Option<[f64; 4]> {
    let after = run.partition_point(|p| p.t_s < t_s);
    let (a, b) = match after {
        0 => (run.first()?, run.first()?),
        n if n == run.len() => return None,
        n => (&run[n - 1], &run[n]),
    };
    if t_s < a.t_s - 1e-15 {
        return None;
    }
    let w = if b.t_s > a.t_s {
        (t_s - a.t_s) / (b.t_s - a.t_s)
    } else {
        0.0
    };
    let (sa, sb) = (signals(a), signals(b));
    Some(std::array::from_fn(|k| sa[k] + w * (sb[k] - sa[k])))
}

/// (e_x, e_y, F_x, F_y) at each compared point (`signals`).
type Signals = Vec<[f64; 4]>;

/// The two runs' signals at the compared points: the reference's samples with crank angle in
/// `window_rad`, and the model at the same crank angles (its own samples, which must be at
/// the same angles) or at the same instants (interpolated in time).
fn compared_signals(
    model: &[CommunicationPoint],
    reference: &[CommunicationPoint],
    window_rad: (f64, f64),
    basis: Basis,
) -> Option<(Signals, Signals)> {
    let reference = window(reference, window_rad);
    if reference.is_empty() {
        return None;
    }
    let ours: Vec<[f64; 4]> = match basis {
        Basis::CrankAngle => {
            let ours = window(model, window_rad);
            let same_angles = ours.len() == reference.len()
                && ours
                    .iter()
                    .zip(&reference)
                    .all(|(p, r)| (p.q_rad - r.q_rad).abs() < 1e-6);
            if !same_angles {
                return None;
            }
            ours.iter().map(signals).collect()
        }
        Basis::Time => {
            // Uniform instants over the reference's window, as many as it has samples. A
            // faster crank ends its run (at the last crank angle) sooner: compare over the
            // part of the window both runs cover.
            let t0 = reference[0].t_s;
            let t1 = reference[reference.len() - 1].t_s.min(model.last()?.t_s);
            if t1 <= t0 {
                return None;
            }
            let n = reference.len();
            let instant = |i: usize| t0 + (t1 - t0) * i as f64 / (n - 1).max(1) as f64;
            let mut pairs = Vec::with_capacity(n);
            for i in 0..n {
                pairs.push(at_time(model, instant(i))?);
            }
            let reference_at: Option<Vec<[f64; 4]>> =
                (0..n).map(|i| at_time(&reference, instant(i))).collect();
            return Some((pairs, reference_at?));
        }
    };
    Some((ours, reference.iter().map(signals).collect()))
}

/// Global errors [%] of (e_x, e_y, F_x, F_y) of `model` against `reference` over the crank
/// angles `window_rad` (e.g. the 5th revolution), under one reading of Eq. 26 and one basis.
pub fn global_errors_percent(
    model: &[CommunicationPoint],
    reference: &[CommunicationPoint],
    window_rad: (f64, f64),
    reading: Reading,
    basis: Basis,
) -> Option<[f64; 4]> {
    let (ours, theirs) = compared_signals(model, reference, window_rad, basis)?;
    let column = |rows: &[[f64; 4]], k: usize| -> Vec<f64> { rows.iter().map(|r| r[k]).collect() };
    let mut out = [0.0; 4];
    for (k, slot) in out.iter_mut().enumerate() {
        *slot = 100.0 * relative_error(&column(&ours, k), &column(&theirs, k), reading)?;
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
    fn the_two_readings_of_eq_26_differ_as_computed_by_hand() {
        // reference (1, 1, 1, 1), model (1, 1, 1, 3): one difference of 2.
        // RMS ratio: sqrt(4 / 4) = 1; absolute sum: 2 / 4 = 0.5.
        let reference = [1.0; 4];
        let model = [1.0, 1.0, 1.0, 3.0];
        let rms = relative_error(&model, &reference, Reading::RmsRatio).unwrap();
        let abs = relative_error(&model, &reference, Reading::AbsoluteSum).unwrap();
        assert!((rms - 1.0).abs() < 1e-15 && (abs - 0.5).abs() < 1e-15);
        // A uniformly scaled signal gives the scale error under both readings.
        let scaled: Vec<f64> = [1.0, -2.0, 0.5].iter().map(|r| 1.2 * r).collect();
        for reading in Reading::ALL {
            let e = relative_error(&scaled, &[1.0, -2.0, 0.5], reading).unwrap();
            assert!((e - 0.2).abs() < 1e-12, "{reading:?}: {e}");
        }
    }

    /// Samples of an orbit at uniform crank angle, q = ω t with constant ω [rad/s].
    fn orbit_at_speed(scale: f64, omega: f64) -> Vec<CommunicationPoint> {
        (0..=600)
            .map(|i| {
                let q = std::f64::consts::TAU * i as f64 / 200.0;
                let e = nalgebra::Vector2::new(q.cos(), 0.5 * q.sin()) * scale;
                CommunicationPoint {
                    t_s: q / omega,
                    q_rad: q,
                    q_dot_rad_s: omega,
                    e_m: e,
                    v_m_s: nalgebra::Vector2::zeros(),
                    omega_rad_s: 0.0,
                    force_n: e * 1e3,
                    eps: 0.0,
                    h_min_m: 0.0,
                    film: Default::default(),
                }
            })
            .collect()
    }

    #[test]
    fn time_and_crank_angle_bases_agree_at_equal_speed_and_differ_when_it_differs() {
        let window = (std::f64::consts::TAU, 2.0 * std::f64::consts::TAU);
        let reference = orbit_at_speed(1.0, 100.0);
        // Same speed, 5 % larger orbit: 5 % on both bases (interpolation in time hits the
        // reference's own instants).
        for basis in Basis::ALL {
            let e = global_errors_percent(
                &orbit_at_speed(1.05, 100.0),
                &reference,
                window,
                Reading::RmsRatio,
                basis,
            )
            .unwrap();
            assert!(e.iter().all(|x| (x - 5.0).abs() < 1e-9), "{basis:?}: {e:?}");
        }
        // The same orbit at another speed: zero by crank angle, not by time.
        let faster = orbit_at_speed(1.0, 101.0);
        let by_angle = global_errors_percent(
            &faster,
            &reference,
            window,
            Reading::RmsRatio,
            Basis::CrankAngle,
        )
        .unwrap();
        let by_time =
            global_errors_percent(&faster, &reference, window, Reading::RmsRatio, Basis::Time)
                .unwrap();
        assert!(by_angle.iter().all(|x| x.abs() < 1e-12));
        assert!(by_time.iter().all(|x| *x > 1.0), "{by_time:?}");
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
                        film: Default::default(),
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
