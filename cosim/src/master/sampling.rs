//! Resampling of communication points at uniform crank angle (the paper plots against the
//! crank angle), done on the fly so a long run keeps only its samples.

use std::f64::consts::TAU;

use super::CommunicationPoint;

/// Emits one sample each time the crank angle passes q0 + 2πk/N (q0 − 2πk/N for a crank
/// turning clockwise).
pub struct CrankAngleSampler {
    points_per_revolution: usize,
    /// +1 or −1: the sense in which the crank angle advances.
    direction: f64,
    next_index: u64,
    origin_rad: Option<f64>,
    previous: Option<CommunicationPoint>,
    pub samples: Vec<CommunicationPoint>,
}

impl CrankAngleSampler {
    pub fn new(points_per_revolution: usize, clockwise: bool) -> Self {
        Self {
            points_per_revolution: points_per_revolution.max(1),
            direction: if clockwise { -1.0 } else { 1.0 },
            next_index: 0,
            origin_rad: None,
            previous: None,
            samples: Vec::new(),
        }
    }

    fn angle(&self, index: u64) -> f64 {
        self.origin_rad.unwrap_or(0.0)
            + self.direction * TAU * index as f64 / self.points_per_revolution as f64
    }

    /// Feeds the next communication point (in time order).
    pub fn push(&mut self, point: CommunicationPoint) {
        let Some(previous) = self.previous.replace(point) else {
            self.origin_rad = Some(point.q_rad);
            self.samples.push(point);
            self.next_index = 1;
            return;
        };
        let d = self.direction;
        while d * self.angle(self.next_index) <= d * point.q_rad
            && d * point.q_rad > d * previous.q_rad
        {
            let target = self.angle(self.next_index);
            self.samples.push(interpolate(&previous, &point, target));
            self.next_index += 1;
        }
    }
}

/// Cubic Hermite basis on s ∈ [0, 1] for values and scaled slopes.
fn hermite(s: f64, y0: f64, y1: f64, m0: f64, m1: f64) -> f64 {
    let s2 = s * s;
    let s3 = s2 * s;
    (2.0 * s3 - 3.0 * s2 + 1.0) * y0
        + (s3 - 2.0 * s2 + s) * m0
        + (-2.0 * s3 + 3.0 * s2) * y1
        + (s3 - s2) * m1
}

/// The state where q = `target`, between two points that bracket it.
///
/// The crossing time comes from Hermite interpolation of q with its rate q̇ (a few Newton
/// steps on the cubic); e uses Hermite with v = de/dt; the rest is linear in time.
fn interpolate(a: &CommunicationPoint, b: &CommunicationPoint, target: f64) -> CommunicationPoint {
    let dt = b.t_s - a.t_s;
    let q_at = |s: f64| hermite(s, a.q_rad, b.q_rad, a.q_dot_rad_s * dt, b.q_dot_rad_s * dt);
    let mut s = ((target - a.q_rad) / (b.q_rad - a.q_rad)).clamp(0.0, 1.0);
    for _ in 0..4 {
        let h = 1e-7;
        let slope = (q_at(s + h) - q_at(s - h)) / (2.0 * h);
        if slope.abs() < 1e-300 {
            break;
        }
        s = (s - (q_at(s) - target) / slope).clamp(0.0, 1.0);
    }
    let lerp = |x: f64, y: f64| x + s * (y - x);
    let mut out = *a;
    out.t_s = a.t_s + s * dt;
    out.q_rad = target;
    out.q_dot_rad_s = lerp(a.q_dot_rad_s, b.q_dot_rad_s);
    for i in 0..2 {
        out.e_m[i] = hermite(s, a.e_m[i], b.e_m[i], a.v_m_s[i] * dt, b.v_m_s[i] * dt);
        out.v_m_s[i] = lerp(a.v_m_s[i], b.v_m_s[i]);
        out.force_n[i] = lerp(a.force_n[i], b.force_n[i]);
    }
    out.omega_rad_s = lerp(a.omega_rad_s, b.omega_rad_s);
    out.eps = lerp(a.eps, b.eps);
    out.h_min_m = lerp(a.h_min_m, b.h_min_m);
    out.film = a.film.interpolate(&b.film, s);
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::Vector2;

    fn point(t: f64, q: f64, q_dot: f64) -> CommunicationPoint {
        CommunicationPoint {
            t_s: t,
            q_rad: q,
            q_dot_rad_s: q_dot,
            e_m: Vector2::new(t.sin(), 0.0),
            v_m_s: Vector2::new(t.cos(), 0.0),
            omega_rad_s: 0.0,
            force_n: Vector2::zeros(),
            eps: 0.0,
            h_min_m: 0.0,
            film: Default::default(),
        }
    }

    #[test]
    fn samples_a_uniformly_accelerating_crank_at_exact_angles() {
        // q(t) = t + t²/2 is a cubic's special case, so Hermite interpolation is exact: the
        // crossing time of q = θ solves t² + 2t − 2θ = 0, t = −1 + √(1 + 2θ).
        let mut sampler = CrankAngleSampler::new(8, false);
        let dt = 0.05;
        for n in 0..=400 {
            let t = n as f64 * dt;
            sampler.push(point(t, t + 0.5 * t * t, 1.0 + t));
        }
        assert!(sampler.samples.len() > 16);
        for (k, sample) in sampler.samples.iter().enumerate() {
            let theta = TAU * k as f64 / 8.0;
            assert!((sample.q_rad - theta).abs() < 1e-12);
            let t_exact = -1.0 + (1.0 + 2.0 * theta).sqrt();
            assert!((sample.t_s - t_exact).abs() < 1e-9, "k = {k}");
            // e = sin t interpolated by Hermite over dt = 0.05: error ~ dt⁴/384.
            assert!((sample.e_m.x - t_exact.sin()).abs() < 1e-7);
        }
    }
}
