//! Derived outputs shared by the short-bearing models: p_max and its angle, θ1/θ2, friction
//! torque and power loss.
//!
//! Friction (docs/theory.md section 2.4, "The Petroff assumption"): the shear stress of the
//! film on the journal surface is τ = −μRω/h − (h/2R) ∂p/∂θ (Couette plus Poiseuille part;
//! the journal surface moves at Rω, the bearing is still). Its torque about the journal axis,
//! counter-clockwise positive, is the torque of the film on the journal:
//!
//! ```text
//! T = −μ R³ ω L ∫₀^2π dθ/h  +  ½ ∫∫ p ∂θh R dθ dz
//!   = −2π μ R³ L ω / (c √(1 − ε²))  −  ½ (e × F)
//! ```
//!
//! The Couette term is taken over the full film, as if the cavitated zone were full of oil: an
//! assumption, which over-predicts the Couette part by up to 4/3 at high ε (see the theory).
//! The pressure term is −½ e × F for any pressure field, since ∂θh = e_x sin θ − e_y cos θ.
//! Translation of the journal surface (∝ |v|, c/R smaller than Rω) is dropped like the other
//! c/R terms.
//!
//! Power loss = viscous dissipation = Couette part μR³ω²L∫dθ/h plus the axial Poiseuille part
//! ∫∫ h³ (∂z p)²/(12μ) R dθ dz = μRL³/(4c) ∫ (a cosψ + b sinψ)²/(1 + ε cosψ)³ dψ ≥ 0,
//! which equals −v·F + ½ ω (e × F) for these pressure fields; so the total is −T ω − F·v,
//! the mechanical power fed into the film (a conservation check for the tests).

use super::integrals::{positive_zone_start, sommerfeld_angle};
use super::kinematics::{sqrt_one_minus_sq, Frame};
use crate::physics::{BearingGeometry, FilmOutput, Kinematics};
use std::f64::consts::{PI, TAU};

/// Where a model's pressure zone is, for the reported outputs.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Zone {
    /// (cos ψ, sin ψ) of the start and end of the model's pressure zone (θ1, θ2).
    pub start: (f64, f64),
    pub end: (f64, f64),
    /// Sommerfeld-angle range [γ_lo, γ_hi] where the model's pressure is positive.
    pub gamma_lo: f64,
    pub gamma_hi: f64,
}

/// The positive-pressure half circle (ψ1, ψ1 + π) and its γ range (γ_hi may exceed π).
pub(crate) fn positive_zone(frame: &Frame<f64>) -> Zone {
    let (c1, s1) = positive_zone_start(frame.a, frame.b);
    let s = sqrt_one_minus_sq(frame.eps);
    let lo = sommerfeld_angle(frame.eps, s, c1, s1);
    let mut hi = sommerfeld_angle(frame.eps, s, -c1, -s1);
    if hi <= lo {
        hi += TAU;
    }
    Zone {
        start: (c1, s1),
        end: (-c1, -s1),
        gamma_lo: lo,
        gamma_hi: hi,
    }
}

/// Assembles a [`FilmOutput`] from a model's force and zone.
pub(crate) fn assemble(
    geometry: &BearingGeometry,
    kinematics: &Kinematics,
    frame: &Frame<f64>,
    force: [f64; 2],
    zone: &Zone,
    cavitated_area_fraction: f64,
) -> FilmOutput {
    let c = geometry.clearance_m;
    let (mu, r, l) = (
        geometry.viscosity_pa_s,
        geometry.radius_m(),
        geometry.length_m,
    );
    let eps = frame.eps;
    let s = sqrt_one_minus_sq(eps);
    let omega = kinematics.omega_rad_s;
    let (e, v) = (kinematics.eccentricity_m, kinematics.velocity_m_s);

    let ((cg, sg), peak) = pressure_peak(eps, s, frame.a, frame.b, zone.gamma_lo, zone.gamma_hi);
    let s2 = s * s;
    // p(θ, 0) = −G L²/(8h³) = 3μL²/(4c² s⁶) · P(γ) (see `pressure_shape`).
    let p_max_pa = 0.75 * mu * l * l / (c * c * s2 * s2 * s2) * peak;
    let w = 1.0 - eps * cg;
    let p_max_angle_rad = theta_of(frame, (cg - eps) / w, s * sg / w);

    let couette_n_m_s = TAU * mu * r.powi(3) * l / (c * s);
    let e_cross_f = e.x * force[1] - e.y * force[0];
    let poiseuille_w = -(v.x * force[0] + v.y * force[1]) + 0.5 * omega * e_cross_f;
    FilmOutput {
        force_n: nalgebra::Vector2::new(force[0], force[1]),
        eps,
        h_min_m: c * (1.0 - eps),
        p_max_pa,
        p_max_angle_rad,
        theta_1_rad: theta_of(frame, zone.start.0, zone.start.1),
        theta_2_rad: theta_of(frame, zone.end.0, zone.end.1),
        friction_torque_n_m: -couette_n_m_s * omega - 0.5 * e_cross_f,
        // The Poiseuille part is a non-negative integral analytically; max() only removes a
        // rounding-level negative value.
        power_loss_w: couette_n_m_s * omega * omega + poiseuille_w.max(0.0),
        side_flow_m3_s: side_flow(geometry, frame, zone),
        // The short-bearing models have no supply.
        supply_flow_m3_s: 0.0,
        film_volume_m3: TAU * r * l * c,
        cavitated_area_fraction,
    }
}

/// Flow out of both ends through the model's pressure zone ψ1 → ψ2. With p = G(z² − L²/4)/(2h³)
/// the end flux −(h³/12μ) ∂z p R dψ at z = ±L/2 is −G L R/(24μ) dψ at each end, and
/// G = 6μc (a cos ψ + b sin ψ), so Q = (R L c/2) ∫ −(a cos ψ + b sin ψ) dψ over the zone
/// (0 for the full Sommerfeld film, whose negative pressures draw in what the rest expels).
fn side_flow(geometry: &BearingGeometry, frame: &Frame<f64>, zone: &Zone) -> f64 {
    let (r, l, c) = (geometry.radius_m(), geometry.length_m, geometry.clearance_m);
    let ((c1, s1), (c2, s2)) = (zone.start, zone.end);
    0.5 * r * l * c * (frame.b * (c2 - c1) - frame.a * (s2 - s1))
}

/// θ ∈ [0, 2π) of the point ψ: θ = ψ + φ + π, i.e. the direction −(cosψ u + sinψ t).
fn theta_of(frame: &Frame<f64>, cos_psi: f64, sin_psi: f64) -> f64 {
    let t = frame.t();
    let x = -(cos_psi * frame.u[0] + sin_psi * t[0]);
    let y = -(cos_psi * frame.u[1] + sin_psi * t[1]);
    let theta = y.atan2(x);
    let wrapped = if theta < 0.0 { theta + TAU } else { theta };
    if wrapped >= TAU {
        0.0
    } else {
        wrapped
    }
}

/// P(γ) = −q w² with q = a(cosγ − ε) + b s sinγ, w = 1 − ε cosγ: the mid-plane pressure
/// −(a cosψ + b sinψ)/(1 + ε cosψ)³ times s⁶, a trigonometric polynomial of degree 3 in the
/// Sommerfeld angle γ. In ψ the peak narrows like √(1 − ε); in γ it stays O(1) wide, which is
/// why the peak search runs in γ.
#[derive(Clone, Copy)]
struct Shape {
    eps: f64,
    a: f64,
    bs: f64,
}

impl Shape {
    fn value(&self, (cg, sg): (f64, f64)) -> f64 {
        let q = self.a * (cg - self.eps) + self.bs * sg;
        let w = 1.0 - self.eps * cg;
        -q * w * w
    }

    /// (h, h') with P' = −w h: P rises where h < 0.
    fn slope(&self, (cg, sg): (f64, f64)) -> (f64, f64) {
        let (a, bs, eps) = (self.a, self.bs, self.eps);
        let q = a * (cg - eps) + bs * sg;
        let dq = -a * sg + bs * cg;
        let ddq = -a * cg - bs * sg;
        let w = 1.0 - eps * cg;
        let dw = eps * sg;
        let h = dq * w + 2.0 * q * dw;
        let dh = ddq * w + 3.0 * dq * dw + 2.0 * q * eps * cg;
        (h, dh)
    }
}

/// (cos, sin) of γ + δ from those of γ; small steps (all Newton steps but the first few) by
/// Taylor series, then renormalised, so the refinement needs no trigonometric calls.
fn rotate((c, s): (f64, f64), delta: f64) -> (f64, f64) {
    let (sd, cd) = if delta.abs() < 1e-2 {
        let d2 = delta * delta;
        (
            delta * (1.0 - d2 / 6.0 * (1.0 - d2 / 20.0 * (1.0 - d2 / 42.0))),
            1.0 - d2 / 2.0 * (1.0 - d2 / 12.0 * (1.0 - d2 / 30.0 * (1.0 - d2 / 56.0))),
        )
    } else {
        delta.sin_cos()
    };
    let (c2, s2) = (c * cd - s * sd, s * cd + c * sd);
    let norm = (c2 * c2 + s2 * s2).sqrt();
    (c2 / norm, s2 / norm)
}

/// Largest P over [lo, hi] as ((cos γ, sin γ), P): 12 samples (by rotation) locate the peak,
/// a safeguarded Newton iteration on P' = 0 refines it to rounding level. P has at most two
/// local maxima on a half circle (P' is a degree-2 trigonometric polynomial), so the samples
/// bracket the right one.
fn pressure_peak(eps: f64, s: f64, a: f64, b: f64, lo: f64, hi: f64) -> ((f64, f64), f64) {
    const SAMPLES: usize = 12;
    let shape = Shape { eps, a, bs: b * s };
    let (s_lo, c_lo) = lo.sin_cos();
    if hi <= lo {
        return ((c_lo, s_lo), shape.value((c_lo, s_lo)).max(0.0));
    }
    let step = (hi - lo) / (SAMPLES - 1) as f64;
    let (s_step, c_step) = step.sin_cos();
    let mut nodes = [(0.0, 0.0); SAMPLES];
    let (mut best, mut best_value) = (0, f64::NEG_INFINITY);
    let mut point = (c_lo, s_lo);
    for (i, node) in nodes.iter_mut().enumerate() {
        *node = point;
        let p = shape.value(point);
        if p > best_value {
            best = i;
            best_value = p;
        }
        point = (
            point.0 * c_step - point.1 * s_step,
            point.1 * c_step + point.0 * s_step,
        );
    }
    let (h_best, _) = shape.slope(nodes[best]);
    // The peak lies on the rising side of the best sample; offsets x are relative to it.
    let bracket = if h_best < 0.0 && best + 1 < SAMPLES {
        Some((0.0, step, nodes[best + 1]))
    } else if h_best > 0.0 && best > 0 {
        Some((-step, 0.0, nodes[best - 1]))
    } else {
        None
    };
    let mut result = (nodes[best], best_value);
    if let Some((x_lo, x_hi, other)) = bracket {
        let (h_other, _) = shape.slope(other);
        // A sign change of h means a maximum inside; otherwise the best sample stands.
        if (h_best < 0.0) == (h_other > 0.0) {
            let point = rising_root(&shape, nodes[best], x_lo, x_hi);
            let p = shape.value(point);
            if p > result.1 {
                result = (point, p);
            }
        }
    }
    (result.0, result.1.max(0.0))
}

/// Root of h in the offset bracket [lo, hi] (h(lo) < 0 < h(hi)) around the point at offset 0:
/// Newton steps, bisection whenever Newton leaves the bracket.
fn rising_root(shape: &Shape, start: (f64, f64), mut lo: f64, mut hi: f64) -> (f64, f64) {
    let mut x = 0.0;
    let mut point = start;
    for _ in 0..60 {
        let (h, dh) = shape.slope(point);
        if h < 0.0 {
            lo = x;
        } else {
            hi = x;
        }
        let newton = x - h / dh;
        let next = if newton > lo && newton < hi {
            newton
        } else {
            0.5 * (lo + hi)
        };
        let delta = next - x;
        point = rotate(point, delta);
        x = next;
        // Newton converges quadratically: after a Newton step of 1e-8 the error is ~1e-16.
        if (delta.abs() < 1e-8 && next == newton) || hi - lo <= 1e-15 {
            break;
        }
    }
    point
}

/// γ range of the intersection of the positive half circle with Gümbel's fixed zone [0, π]
/// (the map ψ → γ fixes 0 and π). Empty ranges collapse to one point.
pub(crate) fn gumbel_zone(frame: &Frame<f64>) -> Zone {
    let (c1, s1) = positive_zone_start(frame.a, frame.b);
    let s = sqrt_one_minus_sq(frame.eps);
    // ψ1 ∈ [0, π]: the overlap is (ψ1, π); otherwise it is (0, ψ1 − π).
    let (gamma_lo, gamma_hi) = if s1 >= 0.0 {
        let g = sommerfeld_angle(frame.eps, s, c1, s1.abs());
        (g, PI)
    } else {
        let g = sommerfeld_angle(frame.eps, s, -c1, -s1);
        (0.0, g)
    };
    Zone {
        start: (1.0, 0.0),
        end: (-1.0, 0.0),
        gamma_lo,
        gamma_hi: gamma_hi.max(gamma_lo),
    }
}
