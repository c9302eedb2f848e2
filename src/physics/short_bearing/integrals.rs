//! The J integrals `J_ab(ψ1, ψ2) = ∫ sin^aψ cos^bψ / (1 + ε cosψ)³ dψ` over a half circle.
//!
//! Exact form: the Sommerfeld substitution 1 + ε cosψ = (1 − ε²)/(1 − ε cosγ), with
//! sinγ = s sinψ/(1 + ε cosψ), cosγ = (cosψ + ε)/(1 + ε cosψ), s = √(1 − ε²), turns the
//! integrands into trigonometric polynomials in γ:
//!
//! ```text
//! J20 = (1/s³) ∫ sin²γ dγ               = [f1(2γ)/4] / s³
//! J02 = (1/s⁵) ∫ (cosγ − ε)² dγ         = [δ²γ − 2δ f1(γ) + 4 S4(γ)] / s⁵,  δ = 1 − ε
//! J11 = ∫ sinψ cosψ/(1 + ε cosψ)³ dψ    = [−cos²ψ / (2 (1 + ε cosψ)²)]
//! ```
//!
//! with f1(x) = x − sin x and S4(x) = ∫₀ˣ sin⁴(g/2) dg. Written this way every antiderivative
//! is finite at ε = 0 (no 1/ε), and each bracket is a sum of non-negative parts, so the thick-film
//! half circle, whose γ range shrinks to ~4√((1−ε)/2), keeps its relative accuracy as ε → 1
//! (the textbook form (½+ε²)γ + ½ sinγ cosγ − 2ε sinγ loses ~1/(1−ε)² there).
//! The γ antiderivatives are continuous in γ; the limits are taken as principal values and the
//! upper one is moved up by 2π when the interval wraps past ±π.

use super::kinematics::sqrt_one_minus_sq;
use super::Scalar;
use std::f64::consts::{PI, TAU};

/// The three J integrals over one interval.
#[derive(Debug, Clone, Copy)]
pub(crate) struct JIntegrals<T> {
    pub j02: T,
    pub j11: T,
    pub j20: T,
}

impl<T: Scalar> JIntegrals<T> {
    /// Line-of-centres force (F_r, F_t) = −k [a J02 + b J11, a J11 + b J20] (docs/theory.md section 2).
    pub fn forces(&self, k: f64, a: T, b: T) -> (T, T) {
        (
            -(a * self.j02 + b * self.j11) * k,
            -(a * self.j11 + b * self.j20) * k,
        )
    }
}

/// Start (cos ψ1, sin ψ1) of the half circle where a cosψ + b sinψ < 0:
/// ψ1 = atan2(b, a) + π/2, taken without trigonometry. With a = b = 0 there is no pressure;
/// ψ1 = 0 (Gümbel's zone) is returned so that the derivatives there stay defined.
pub(crate) fn positive_zone_start(a: f64, b: f64) -> (f64, f64) {
    let r = a.hypot(b);
    if r > 0.0 {
        (-b / r, a / r)
    } else {
        (1.0, 0.0)
    }
}

/// Exact J over (ψ1, ψ1 + π), ψ1 given by its cosine and sine.
///
/// The limits are plain numbers: where this is used (the Dynamic model) the integrand vanishes
/// at both limits, so their motion contributes nothing to the derivatives of the force.
pub(crate) fn exact_half_circle<T: Scalar>(eps: T, cos_psi1: f64, sin_psi1: f64) -> JIntegrals<T> {
    let s = sqrt_one_minus_sq(eps);
    let delta = T::one() - eps;
    let end1 = SommerfeldPoint::new(eps, s, cos_psi1, sin_psi1);
    let mut end2 = SommerfeldPoint::new(eps, s, -cos_psi1, -sin_psi1);
    // The map ψ → γ is increasing, and a half circle in ψ is shorter than 2π in γ.
    if end2.gamma.re() <= end1.gamma.re() {
        end2.gamma += TAU;
    }
    let f02 = |p: &SommerfeldPoint<T>| {
        delta * delta * p.gamma - delta * p.x_minus_sin() * 2.0 + p.sin4_half_integral() * 4.0
    };
    let s2 = s * s;
    let s3 = s2 * s;
    JIntegrals {
        j02: (f02(&end2) - f02(&end1)) / (s3 * s2),
        j11: end2.j11_antiderivative() - end1.j11_antiderivative(),
        j20: (end2.two_x_minus_sin_two() - end1.two_x_minus_sin_two()) / (s3 * 4.0),
    }
}

/// The Sommerfeld angle γ(ψ) ∈ (−π, π] of the point (cos ψ, sin ψ).
pub(crate) fn sommerfeld_angle<T: Scalar>(eps: T, s: T, cos_psi: f64, sin_psi: f64) -> T {
    (s * sin_psi).atan2(eps + cos_psi)
}

/// One limit: γ with its sine and cosine, which are algebraic in ψ (no trigonometric calls).
struct SommerfeldPoint<T> {
    gamma: T,
    sin: T,
    cos: T,
    /// 1 + ε cos ψ.
    d: T,
    cos_psi: f64,
}

impl<T: Scalar> SommerfeldPoint<T> {
    fn new(eps: T, s: T, cos_psi: f64, sin_psi: f64) -> Self {
        let d = eps * cos_psi + 1.0;
        let inv_d = d.recip();
        Self {
            gamma: sommerfeld_angle(eps, s, cos_psi, sin_psi),
            sin: s * sin_psi * inv_d,
            cos: (eps + cos_psi) * inv_d,
            d,
            cos_psi,
        }
    }

    /// γ − sin γ (series for small |γ|, see [`x_minus_sin`]).
    fn x_minus_sin(&self) -> T {
        if self.gamma.re().abs() < 1.0 {
            x_minus_sin(self.gamma)
        } else {
            self.gamma - self.sin
        }
    }

    /// 2γ − sin 2γ.
    fn two_x_minus_sin_two(&self) -> T {
        if self.gamma.re().abs() < 0.5 {
            x_minus_sin(self.gamma * 2.0)
        } else {
            (self.gamma - self.sin * self.cos) * 2.0
        }
    }

    /// S4(γ) (series for small |γ|, see [`sin4_half_integral`]).
    fn sin4_half_integral(&self) -> T {
        if self.gamma.re().abs() < 1.0 {
            sin4_half_integral(self.gamma)
        } else {
            self.gamma * 0.375 - self.sin * 0.5 + self.sin * self.cos * 0.125
        }
    }

    /// −cos²ψ / (2 (1 + ε cos ψ)²).
    fn j11_antiderivative(&self) -> T {
        -(self.d * self.d).recip() * (0.5 * self.cos_psi * self.cos_psi)
    }
}

/// Precomputed rotation of the rectangle rule (points ≥ 1).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub(crate) struct RectangleRule {
    pub points: usize,
    /// Node spacing Δ = π/points and cos/sin of Δ and Δ/2.
    pub step: f64,
    pub cos_step: f64,
    pub sin_step: f64,
    pub cos_half: f64,
    pub sin_half: f64,
}

impl RectangleRule {
    pub fn new(points: usize) -> Self {
        let step = PI / points as f64;
        let (sin_step, cos_step) = step.sin_cos();
        let (sin_half, cos_half) = (0.5 * step).sin_cos();
        Self {
            points,
            step,
            cos_step,
            sin_step,
            cos_half,
            sin_half,
        }
    }

    /// The paper's rectangle rule over the positive half circle of a cosψ + b sinψ, as a
    /// midpoint rule (the paper does not say which point of each strip; the midpoint is the
    /// symmetric choice). Unlike the exact form, the nodes move with (a, b), and that motion is
    /// part of the discrete model, so ψ1 carries derivatives here.
    pub fn half_circle<T: Scalar>(&self, eps: T, a: T, b: T) -> JIntegrals<T> {
        let r2 = a * a + b * b;
        let (c1, s1) = if r2.re() > 0.0 {
            let r = r2.sqrt();
            (-b / r, a / r)
        } else {
            (T::one(), T::zero())
        };
        // Node i sits at ψ1 + (i + ½)Δ; successive nodes by rotation, no trigonometry per node.
        let mut c = c1 * self.cos_half - s1 * self.sin_half;
        let mut s = s1 * self.cos_half + c1 * self.sin_half;
        let (mut j02, mut j11, mut j20) = (T::zero(), T::zero(), T::zero());
        for _ in 0..self.points {
            let d = eps * c + 1.0;
            let w = (d * d * d).recip();
            j02 += c * c * w;
            j11 += s * c * w;
            j20 += s * s * w;
            let next_c = c * self.cos_step - s * self.sin_step;
            s = s * self.cos_step + c * self.sin_step;
            c = next_c;
        }
        JIntegrals {
            j02: j02 * self.step,
            j11: j11 * self.step,
            j20: j20 * self.step,
        }
    }
}

/// f1(x) = x − sin x without cancellation for small |x| (Taylor series, error < 1e-17 relative
/// for |x| < 1).
pub(crate) fn x_minus_sin<T: Scalar>(x: T) -> T {
    const C: [f64; 9] = [
        1.0 / 6.0,
        -1.0 / 120.0,
        1.0 / 5040.0,
        -1.0 / 362880.0,
        1.0 / 39916800.0,
        -1.0 / 6227020800.0,
        1.0 / 1307674368000.0,
        -1.0 / 355687428096000.0,
        1.0 / 121645100408832000.0,
    ];
    if x.re().abs() < 1.0 {
        x * x * x * horner(x * x, &C)
    } else {
        x - x.sin()
    }
}

/// S4(x) = ∫₀ˣ sin⁴(g/2) dg = 3x/8 − sin x/2 + sin 2x/16, by its Taylor series for |x| < 1
/// (the closed form cancels to ~x⁵/80 there).
pub(crate) fn sin4_half_integral<T: Scalar>(x: T) -> T {
    // Coefficient m of x^(5+2m): (−1)^m (2^(2m+1) − 1/2) / (2m + 5)!.
    const D: [f64; 11] = [
        0.0125,
        -0.001488095238095238,
        8.680555555555556e-05,
        -3.1941438191438193e-06,
        8.214200922534256e-08,
        -1.5657567740901075e-09,
        2.3030052098971334e-11,
        -2.6936966544376273e-13,
        2.5654547445902876e-15,
        -2.0280332683345346e-17,
        1.3520231459322324e-19,
    ];
    if x.re().abs() < 1.0 {
        let x2 = x * x;
        x2 * x2 * x * horner(x2, &D)
    } else {
        x * 0.375 - x.sin() * 0.5 + (x * 2.0).sin() * 0.0625
    }
}

fn horner<T: Scalar>(y: T, coefficients: &[f64]) -> T {
    coefficients
        .iter()
        .rev()
        .fold(T::zero(), |acc, &c| acc * y + c)
}

#[cfg(test)]
mod tests {
    use super::*;

    // Expected values: the closed forms 3x/8 − sin x/2 + sin 2x/16 and x − sin x at |x| near 1,
    // where both they and the series are accurate, and Simpson's rule of sin⁴(g/2) at small x.
    #[test]
    fn series_match_closed_forms() {
        for x in [0.999_f64, -0.7, 0.3, 1.0, 1.2] {
            let closed = 0.375 * x - 0.5 * x.sin() + 0.0625 * (2.0 * x).sin();
            assert!((sin4_half_integral(x) - closed).abs() < 1e-15);
            assert!((x_minus_sin(x) - (x - x.sin())).abs() < 1e-15);
        }
        let x = 0.01_f64;
        let n = 2000;
        let h = x / n as f64;
        let f = |g: f64| (0.5 * g).sin().powi(4);
        let mut simpson = f(0.0) + f(x);
        for i in 1..n {
            simpson += if i % 2 == 1 { 4.0 } else { 2.0 } * f(i as f64 * h);
        }
        simpson *= h / 3.0;
        assert!((sin4_half_integral(x) / simpson - 1.0).abs() < 1e-10);
    }

    /// Double-exponential quadrature of one J integrand over (ψ1, ψ1 + π), split into pieces
    /// narrower than the √(1 − ε) peak of 1/(1 + ε cos ψ)³.
    fn reference(eps: f64, psi1: f64, integrand: impl Fn(f64) -> f64) -> f64 {
        let f = |psi: f64| integrand(psi) / (1.0 + eps * psi.cos()).powi(3);
        let n = (PI / (0.2 * (1.0 - eps).sqrt())).ceil() as usize;
        let h = PI / n as f64;
        (0..n)
            .map(|i| {
                let a = psi1 + h * i as f64;
                quadrature::double_exponential::integrate(f, a, a + h, 1e-30).integral
            })
            .sum()
    }

    // Expected values: quadrature of the integrands as defined in docs/theory.md section 2, for
    // intervals starting anywhere (so many wrap past ±π), including the exact ends ±π, 0.
    #[test]
    fn exact_integrals_match_quadrature() {
        let starts = [
            -PI,
            -3.0,
            -2.0,
            -PI / 2.0,
            -0.3,
            0.0,
            0.4,
            PI / 2.0,
            2.5,
            3.1,
            PI,
        ];
        for eps in [0.0, 1e-7, 0.3, 0.8, 0.99, 0.999] {
            for &psi1 in &starts {
                let j = exact_half_circle(eps, psi1.cos(), psi1.sin());
                let r02 = reference(eps, psi1, |p| p.cos() * p.cos());
                let r11 = reference(eps, psi1, |p| p.sin() * p.cos());
                let r20 = reference(eps, psi1, |p| p.sin() * p.sin());
                // J11 can vanish by symmetry: judge it on the scale of J02 + J20.
                let scale = r02 + r20;
                assert!(
                    (j.j02 - r02).abs() < 1e-12 * r02,
                    "eps {eps} psi1 {psi1}: J02"
                );
                assert!(
                    (j.j20 - r20).abs() < 1e-12 * r20,
                    "eps {eps} psi1 {psi1}: J20"
                );
                assert!(
                    (j.j11 - r11).abs() < 1e-12 * scale,
                    "eps {eps} psi1 {psi1}: J11"
                );
            }
        }
    }
}
