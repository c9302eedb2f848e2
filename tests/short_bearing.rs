//! Short-bearing models (Sommerfeld, Gümbel, Dynamic) against independent references:
//! numerical integration of the short-bearing pressure written directly from docs/theory.md's
//! Cartesian G(θ) (quadrature crate, double-exponential), Ocvirk's published load formula,
//! central finite differences of the force (for K and C), and input validation.

use lubejoint::physics::{
    BearingGeometry, Dynamic, FilmModel, FilmOutput, Gumbel, Kinematics, Quadrature, Sommerfeld,
};
use std::f64::consts::{PI, TAU};

fn geometry() -> BearingGeometry {
    BearingGeometry::paper(0.5)
}

/// State from ε, attitude φ and line-of-centres rates (ε̇, φ̇) [1/s], omega [rad/s].
fn state(eps: f64, phi: f64, eps_dot: f64, phi_dot: f64, omega: f64) -> Kinematics {
    let c = geometry().clearance_m;
    let (s, co) = phi.sin_cos();
    let u = [co, s];
    let t = [-s, co];
    let e = [c * eps * u[0], c * eps * u[1]];
    let v = [
        c * (eps_dot * u[0] + eps * phi_dot * t[0]),
        c * (eps_dot * u[1] + eps * phi_dot * t[1]),
    ];
    Kinematics::new(e, v, omega)
}

/// Reference pressure terms straight from docs/theory.md section 2 (Cartesian, no line of centres).
struct Reference {
    g: BearingGeometry,
    k: Kinematics,
}

impl Reference {
    fn h(&self, th: f64) -> f64 {
        let e = self.k.eccentricity_m;
        self.g.clearance_m - e.x * th.cos() - e.y * th.sin()
    }
    fn dh_dtheta(&self, th: f64) -> f64 {
        let e = self.k.eccentricity_m;
        e.x * th.sin() - e.y * th.cos()
    }
    /// G(θ) = 6 μ ω ∂θh + 12 μ ∂t h.
    fn big_g(&self, th: f64) -> f64 {
        let v = self.k.velocity_m_s;
        let mu = self.g.viscosity_pa_s;
        6.0 * mu * self.k.omega_rad_s * self.dh_dtheta(th)
            + 12.0 * mu * (-v.x * th.cos() - v.y * th.sin())
    }
    /// ∫ p dz over [−L/2, L/2] = G (−L³/6) / (2h³).
    fn p_axial_integral(&self, th: f64) -> f64 {
        self.big_g(th) * (-self.g.length_m.powi(3) / 6.0) / (2.0 * self.h(th).powi(3))
    }
    /// p(θ, 0) = G (−L²/4) / (2h³).
    fn p_mid(&self, th: f64) -> f64 {
        self.big_g(th) * (-self.g.length_m.powi(2) / 4.0) / (2.0 * self.h(th).powi(3))
    }
    /// The zeros of G = A cosθ + B sinθ, and the minimum film θ = φ, as breakpoints.
    fn breakpoints(&self) -> Vec<f64> {
        let (gc, gs) = (self.big_g(0.0), self.big_g(0.5 * PI));
        let zero = gs.atan2(gc) + 0.5 * PI;
        let e = self.k.eccentricity_m;
        vec![zero, zero + PI, e.y.atan2(e.x)]
    }
    /// F = −∫∫ p n R dθ dz over [t0, t1] with `keep` selecting which pressure counts.
    fn force(&self, t0: f64, t1: f64, positive_only: bool) -> [f64; 2] {
        let r = self.g.radius_m();
        let p = |th: f64| {
            let p = self.p_axial_integral(th);
            if positive_only {
                p.max(0.0)
            } else {
                p
            }
        };
        let bp = self.breakpoints();
        [
            -r * integrate(|th| p(th) * th.cos(), t0, t1, &bp, self.eps()),
            -r * integrate(|th| p(th) * th.sin(), t0, t1, &bp, self.eps()),
        ]
    }
    fn eps(&self) -> f64 {
        self.k.eccentricity_m.norm() / self.g.clearance_m
    }
}

/// Double-exponential quadrature on pieces no wider than a fraction of the pressure peak width
/// √(1 − ε) and split at the (mod 2π) breakpoints, so every piece is smooth and resolved.
fn integrate(f: impl Fn(f64) -> f64, a: f64, b: f64, breakpoints: &[f64], eps: f64) -> f64 {
    let mut cuts = vec![a, b];
    for &p in breakpoints {
        for k in -3..=3 {
            let x = p + TAU * k as f64;
            if x > a && x < b {
                cuts.push(x);
            }
        }
    }
    cuts.sort_by(|x, y| x.partial_cmp(y).unwrap());
    let width = 0.25 * (1.0 - eps).sqrt();
    let mut total = 0.0;
    for w in cuts.windows(2) {
        let n = ((w[1] - w[0]) / width).ceil().max(1.0) as usize;
        let step = (w[1] - w[0]) / n as f64;
        for i in 0..n {
            let lo = w[0] + step * i as f64;
            total += quadrature::double_exponential::integrate(&f, lo, lo + step, 1e-30).integral;
        }
    }
    total
}

fn rel_err(a: [f64; 2], b: [f64; 2]) -> f64 {
    let d = ((a[0] - b[0]).powi(2) + (a[1] - b[1]).powi(2)).sqrt();
    let n = (b[0].powi(2) + b[1].powi(2)).sqrt();
    d / n.max(1e-300)
}

fn f(o: &FilmOutput) -> [f64; 2] {
    [o.force_n.x, o.force_n.y]
}

fn attitude(k: &Kinematics) -> f64 {
    k.eccentricity_m.y.atan2(k.eccentricity_m.x)
}

/// (ε, φ, ε̇, φ̇, ω): forward and reverse whirl, pure squeeze (both signs), pure rotation,
/// the paper's piston-pin case ω − 2φ̇ changing sign, and high eccentricity.
const CASES: [(f64, f64, f64, f64, f64); 9] = [
    (0.3, 0.4, 0.0, 0.0, 250.0),
    (0.6, 2.0, 40.0, 80.0, 250.0),
    (0.6, -1.0, -30.0, -120.0, 250.0),
    (0.5, 1.0, 100.0, 0.0, 0.0),
    (0.5, 3.0, -100.0, 0.0, 0.0),
    (0.8, 4.0, 20.0, 300.0, 250.0),
    (0.9, 0.0, -10.0, -50.0, -60.0),
    (0.99, 5.5, 5.0, 20.0, 250.0),
    (0.999, 1.3, -0.3, 40.0, 100.0),
];

#[test]
fn sommerfeld_matches_quadrature_over_full_circle() {
    // Reference: −∫∫ p n R dθ dz over θ ∈ [0, 2π], p from the theory's Cartesian G(θ).
    for &(eps, phi, ed, pd, w) in &CASES {
        let k = state(eps, phi, ed, pd, w);
        let reference = Reference { g: geometry(), k }.force(0.0, TAU, false);
        let out = Sommerfeld::new(geometry()).unwrap().evaluate(&k).unwrap();
        let err = rel_err(f(&out), reference);
        assert!(err < 1e-9, "eps {eps}: rel err {err:e}");
    }
}

#[test]
fn gumbel_matches_quadrature_over_fixed_half() {
    // Reference: the same integral over ψ ∈ [0, π], i.e. θ ∈ [φ + π, φ + 2π], sign kept.
    for &(eps, phi, ed, pd, w) in &CASES {
        let k = state(eps, phi, ed, pd, w);
        let phi = attitude(&k);
        let reference = Reference { g: geometry(), k }.force(phi + PI, phi + TAU, false);
        let out = Gumbel::new(geometry()).unwrap().evaluate(&k).unwrap();
        let err = rel_err(f(&out), reference);
        assert!(err < 1e-9, "eps {eps}: rel err {err:e}");
    }
}

/// Deterministic pseudo-random numbers (xorshift) so the "random" states are reproducible.
struct Rng(u64);
impl Rng {
    fn next(&mut self) -> f64 {
        self.0 ^= self.0 << 13;
        self.0 ^= self.0 >> 7;
        self.0 ^= self.0 << 17;
        (self.0 >> 11) as f64 / (1u64 << 53) as f64
    }
    fn range(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * self.next()
    }
}

#[test]
fn dynamic_exact_matches_quadrature_of_positive_pressure() {
    // Reference: −∫∫ max(p, 0) n R dθ dz over the full circle, split at G's zero crossings.
    // The random attitudes and rates put the zone ends anywhere, so many intervals wrap past ±π.
    let mut rng = Rng(0x9e3779b97f4a7c15);
    let mut model = Dynamic::new(geometry(), Quadrature::Exact).unwrap();
    let mut worst: f64 = 0.0;
    for i in 0..60 {
        let eps = match i % 6 {
            0 => 0.99,
            1 => 0.999,
            _ => rng.range(0.0, 0.95),
        };
        let k = state(
            eps,
            rng.range(-PI, PI),
            rng.range(-200.0, 200.0),
            rng.range(-300.0, 300.0),
            rng.range(-300.0, 300.0),
        );
        let reference = Reference { g: geometry(), k }.force(0.0, TAU, true);
        let err = rel_err(f(&model.evaluate(&k).unwrap()), reference);
        worst = worst.max(err);
        assert!(err < 1e-10, "state {i}, eps {eps}: rel err {err:e}");
    }
    eprintln!("worst relative error {worst:e}");
}

#[test]
fn dynamic_equals_gumbel_in_steady_rotation() {
    // ε̇ = φ̇ = 0 with ω > 0 puts the positive zone at ψ ∈ (0, π), Gümbel's fixed zone.
    for eps in [0.0, 0.2, 0.7, 0.95, 0.999] {
        let k = state(eps, 2.3, 0.0, 0.0, 300.0);
        let d = Dynamic::new(geometry(), Quadrature::Exact)
            .unwrap()
            .evaluate(&k)
            .unwrap();
        let g = Gumbel::new(geometry()).unwrap().evaluate(&k).unwrap();
        if eps == 0.0 {
            assert!(d.force_n.norm() == 0.0 && g.force_n.norm() == 0.0);
        } else {
            assert!(rel_err(f(&d), f(&g)) < 1e-12, "eps {eps}");
        }
        assert!((d.p_max_pa - g.p_max_pa).abs() <= 1e-12 * g.p_max_pa);
    }
}

#[test]
fn gumbel_keeps_the_fixed_half_under_reversed_rotation() {
    // Gümbel integrates ψ ∈ [0, π] whatever the sign of ω − 2φ̇ (the paper's Eqs. 10–11,
    // docs/theory.md section 2.2). Steady rotation (ε̇ = φ̇ = 0) then has the closed form
    // F_r = −2kε²ω/(1 − ε²)², F_t = kπεω/(2(1 − ε²)^(3/2)), k = μRL³/(2c²): for ω < 0 the
    // radial force points out of the centre, toward the wall. The Dynamic model keeps the half
    // where the pressure is positive, ψ ∈ [π, 2π] for ω < 0, whose J11 has the other sign and
    // the same J20: the same tangential force and the opposite, restoring, radial one.
    let g = geometry();
    let k_ns = g.viscosity_pa_s * g.radius_m() * g.length_m.powi(3) / (2.0 * g.clearance_m.powi(2));
    for eps in [0.1, 0.5, 0.9] {
        for phi in [0.3, 2.5, -1.7] {
            let omega = -250.0;
            let k = state(eps, phi, 0.0, 0.0, omega);
            let (e_r, e_t) = ([phi.cos(), phi.sin()], [-phi.sin(), phi.cos()]);
            let along = |f: [f64; 2], u: [f64; 2]| f[0] * u[0] + f[1] * u[1];
            let s2 = 1.0 - eps * eps;
            let f_r = -2.0 * k_ns * eps * eps * omega / (s2 * s2);
            let f_t = k_ns * PI * eps * omega / (2.0 * s2.powf(1.5));
            let gumbel = f(&Gumbel::new(g).unwrap().evaluate(&k).unwrap());
            assert!(
                along(gumbel, e_r) > 0.0,
                "eps {eps}: pulled toward the wall"
            );
            let expected = [f_r * e_r[0] + f_t * e_t[0], f_r * e_r[1] + f_t * e_t[1]];
            assert!(
                rel_err(gumbel, expected) < 1e-12,
                "eps {eps}: {gumbel:?} vs {expected:?}"
            );
            let dynamic = f(&Dynamic::new(g, Quadrature::Exact)
                .unwrap()
                .evaluate(&k)
                .unwrap());
            let mirror = [-f_r * e_r[0] + f_t * e_t[0], -f_r * e_r[1] + f_t * e_t[1]];
            assert!(
                rel_err(dynamic, mirror) < 1e-12,
                "eps {eps}: {dynamic:?} vs {mirror:?}"
            );
        }
    }
}

#[test]
fn rectangle_rule_converges_to_exact() {
    // The midpoint rule's error must fall as N grows (≈ N⁻²) towards the closed form.
    for &(eps, phi, ed, pd, w) in &CASES[1..8] {
        let k = state(eps, phi, ed, pd, w);
        let exact = f(&Dynamic::new(geometry(), Quadrature::Exact)
            .unwrap()
            .evaluate(&k)
            .unwrap());
        let errors: Vec<f64> = [100, 1000, 10000]
            .iter()
            .map(|&points| {
                let mut m = Dynamic::new(geometry(), Quadrature::Rectangle { points }).unwrap();
                rel_err(f(&m.evaluate(&k).unwrap()), exact)
            })
            .collect();
        // Decreasing until the sum reaches its rounding floor (~1e-12 for 10 000 terms).
        assert!(errors[1] < errors[0], "eps {eps}: {errors:?}");
        assert!(
            errors[2] < errors[1] || errors[2] < 1e-11,
            "eps {eps}: {errors:?}"
        );
        assert!(errors[2] < 1e-5, "eps {eps}: {errors:?}");
    }
}

#[test]
fn gumbel_reproduces_ocvirk_load_and_attitude() {
    // Ocvirk's steady short-bearing load W = μωRL³ε√(16ε² + π²(1−ε²)) / (4c²(1−ε²)²) and
    // attitude tan φ = π√(1−ε²)/(4ε) between the load (−F) and the line of centres.
    let g = geometry();
    let omega = 250.0;
    for eps in [0.1, 0.4, 0.7, 0.9, 0.99] {
        let k = state(eps, 0.8, 0.0, 0.0, omega);
        let out = Gumbel::new(g).unwrap().evaluate(&k).unwrap();
        let s2 = 1.0 - eps * eps;
        let w = g.viscosity_pa_s
            * omega
            * g.radius_m()
            * g.length_m.powi(3)
            * eps
            * (16.0 * eps * eps + PI * PI * s2).sqrt()
            / (4.0 * g.clearance_m.powi(2) * s2 * s2);
        assert!((out.force_n.norm() / w - 1.0).abs() < 1e-12, "eps {eps}");
        let u = k.eccentricity_m / k.eccentricity_m.norm();
        let load = -out.force_n;
        let along = load.dot(&u);
        let across = (load - u * along).norm();
        let expected = (PI * s2.sqrt() / (4.0 * eps)).atan();
        assert!(along > 0.0, "the load pushes the journal outwards along e");
        assert!((across.atan2(along) - expected).abs() < 1e-12, "eps {eps}");
    }
}

#[test]
fn p_max_and_zone_match_direct_scan() {
    // Reference: p(θ, 0) from the theory's G(θ) scanned on 400 001 points over the positive zone
    // (θ where G < 0), max over the scan; θ1/θ2 = the zeros of G. The extra cases separate
    // the journal at ε > 1/2, where the thick-film pressure has two nearly equal peaks.
    let extra = [
        (0.8, 1.0, -100.0, 5.0, 0.0),
        (0.95, -2.0, -50.0, -3.0, 10.0),
    ];
    for &(eps, phi, ed, pd, w) in CASES.iter().chain(&extra) {
        let k = state(eps, phi, ed, pd, w);
        let r = Reference { g: geometry(), k };
        let bp = r.breakpoints();
        let (mut t1, mut t2) = (bp[0], bp[1]);
        if r.big_g(0.5 * (t1 + t2)) > 0.0 {
            (t1, t2) = (t2, t1 + TAU);
        }
        let n = 400_000;
        let (mut best, mut best_th) = (0.0, 0.0);
        for i in 0..=n {
            let th = t1 + (t2 - t1) * i as f64 / n as f64;
            let p = r.p_mid(th);
            if p > best {
                best = p;
                best_th = th;
            }
        }
        let out = Dynamic::new(geometry(), Quadrature::Exact)
            .unwrap()
            .evaluate(&k)
            .unwrap();
        assert!(
            out.p_max_pa >= best * (1.0 - 1e-12),
            "eps {eps}: below the scan"
        );
        assert!(
            out.p_max_pa <= best * (1.0 + 1e-6),
            "eps {eps}: {} vs {best}",
            out.p_max_pa
        );
        let angle = |a: f64, b: f64| ((a - b + PI).rem_euclid(TAU) - PI).abs();
        let width = (1.0 - eps).sqrt();
        assert!(
            angle(out.p_max_angle_rad, best_th) < 1e-3 * width,
            "eps {eps}: angle"
        );
        assert!(angle(out.theta_1_rad, t1) < 1e-9 && angle(out.theta_2_rad, t2) < 1e-9);
        // The full-film model's pressure field has the same positive part.
        let s = Sommerfeld::new(geometry()).unwrap().evaluate(&k).unwrap();
        assert!((s.p_max_pa - out.p_max_pa).abs() <= 1e-12 * out.p_max_pa);
        // Gümbel: the largest positive pressure on its fixed zone θ ∈ [φ + π, φ + 2π].
        let phi = attitude(&k);
        let gumbel_scan = (0..=n)
            .map(|i| r.p_mid(phi + PI + PI * i as f64 / n as f64))
            .fold(0.0, f64::max);
        let g = Gumbel::new(geometry()).unwrap().evaluate(&k).unwrap();
        assert!(
            g.p_max_pa >= gumbel_scan * (1.0 - 1e-12),
            "eps {eps}: Gümbel below scan"
        );
        assert!(
            g.p_max_pa <= gumbel_scan * (1.0 + 1e-6) + 1e-300,
            "eps {eps}: Gümbel"
        );
        assert!(angle(g.theta_1_rad, phi + PI) < 1e-12 && angle(g.theta_2_rad, phi) < 1e-12);
    }
}

#[test]
fn friction_torque_and_power_match_shear_integrals() {
    // Reference: T = −μR³ωL∫dθ/h + (R/2)∫(∫p dz) ∂θh dθ over the model's pressure zone, and
    // dissipation = μR³ω²L∫dθ/h + R L³/(144μ) ∫ G²/h³ dθ (axial Poiseuille flow), by quadrature.
    for &(eps, phi, ed, pd, w) in &CASES {
        let k = state(eps, phi, ed, pd, w);
        let r = Reference { g: geometry(), k };
        let g = geometry();
        let (mu, rr, l) = (g.viscosity_pa_s, g.radius_m(), g.length_m);
        let bp = r.breakpoints();
        let inv_h = integrate(|th| 1.0 / r.h(th), 0.0, TAU, &bp, eps);
        let couette_t = -mu * rr.powi(3) * w * l * inv_h;
        let couette_p = mu * rr.powi(3) * w * w * l * inv_h;
        let pressure_torque = |keep: &dyn Fn(f64) -> bool| {
            0.5 * rr
                * integrate(
                    |th| {
                        if keep(th) {
                            r.p_axial_integral(th) * r.dh_dtheta(th)
                        } else {
                            0.0
                        }
                    },
                    0.0,
                    TAU,
                    &bp,
                    eps,
                )
        };
        let dissipation = |keep: &dyn Fn(f64) -> bool| {
            rr * l.powi(3) / (144.0 * mu)
                * integrate(
                    |th| {
                        if keep(th) {
                            r.big_g(th).powi(2) / r.h(th).powi(3)
                        } else {
                            0.0
                        }
                    },
                    0.0,
                    TAU,
                    &bp,
                    eps,
                )
        };
        let positive = |th: f64| r.big_g(th) < 0.0;
        let all = |_: f64| true;
        let d = Dynamic::new(g, Quadrature::Exact)
            .unwrap()
            .evaluate(&k)
            .unwrap();
        let s = Sommerfeld::new(g).unwrap().evaluate(&k).unwrap();
        for (out, keep) in [(&d, &positive as &dyn Fn(f64) -> bool), (&s, &all)] {
            let t_ref = couette_t + pressure_torque(keep);
            let p_ref = couette_p + dissipation(keep);
            // e × F/2 bounds the pressure part; pure squeeze has none, so include |e||F|/2.
            let e_f = 0.5 * k.eccentricity_m.norm() * out.force_n.norm();
            let scale = (couette_t.abs() + e_f).max(1e-30);
            assert!(
                (out.friction_torque_n_m - t_ref).abs() < 1e-9 * scale,
                "eps {eps}: torque"
            );
            assert!(
                (out.power_loss_w - p_ref).abs() < 1e-9 * p_ref.max(1e-30),
                "eps {eps}: power"
            );
            assert!(out.power_loss_w >= 0.0);
        }
    }
}

/// Side flow of the short-bearing models. Gümbel in steady rotation: the half film ψ ∈ [0, π]
/// with G = −6μcεω sin ψ leaks Q = R L/(12μ) ∫₀^π −G dψ = R L c ε ω (the classic short-bearing
/// side leakage ε U c L, U = Rω). Sommerfeld: the full film's net end flow is 0. Dynamic, with
/// squeeze: the finite-volume model without its circumferential flow term solves the same
/// short-bearing equation with p ≥ 0 column by column, and its side flow (from its own face
/// fluxes) must agree.
#[test]
fn side_flow_of_the_short_bearing_models() {
    use lubejoint::physics::{Cavitation, Finite, FiniteMesh, FiniteOptions};
    let g = geometry();
    let (r, l, c) = (g.radius_m(), g.length_m, g.clearance_m);
    let (eps, omega) = (0.6, 250.0);
    let steady = state(eps, 0.3, 0.0, 0.0, omega);
    let gumbel = Gumbel::new(g).unwrap().evaluate(&steady).unwrap();
    let expected = r * l * c * eps * omega;
    assert!(
        (gumbel.side_flow_m3_s / expected - 1.0).abs() < 1e-12,
        "Gümbel {} vs {expected}",
        gumbel.side_flow_m3_s
    );
    let sommerfeld = Sommerfeld::new(g).unwrap().evaluate(&steady).unwrap();
    assert!(sommerfeld.side_flow_m3_s.abs() < 1e-12 * expected);

    let moving = state(0.5, 2.0, 40.0, -30.0, omega);
    let dynamic = Dynamic::new(g, Quadrature::Exact)
        .unwrap()
        .evaluate(&moving)
        .unwrap();
    let options = FiniteOptions {
        n_theta: 2000,
        n_z: 8,
        cavitation: Cavitation::Reynolds,
        circumferential_flow: false,
        mesh: FiniteMesh::Uniform,
        ..FiniteOptions::default()
    };
    let fvm = Finite::new(g, options).unwrap().evaluate(&moving).unwrap();
    let relative = fvm.side_flow_m3_s / dynamic.side_flow_m3_s - 1.0;
    println!(
        "Dynamic {:.6e}, FVM {:.6e}: {relative:.1e}",
        dynamic.side_flow_m3_s, fvm.side_flow_m3_s
    );
    assert!(relative.abs() < 1e-5, "{relative}");
}
