//! The Rosenbrock-W core (ROS34PW2) on ODEs with closed-form solutions.

use lubejoint::mechanism::rosenbrock::{OdeSystem, Rates, Rosenbrock, StepControl};
use nalgebra::{Matrix2, SMatrix, SVector, Vector1, Vector2};

/// y' = −y², y(0) = 1: y = 1/(1 + t); quadrature z' = y: z = ln(1 + t).
struct Riccati {
    /// Use the true Jacobian −2y, or J = 0 (a W-method keeps its order for any J).
    exact_jacobian: bool,
}

impl OdeSystem<1, 1> for Riccati {
    type Error = ();
    fn rates(&mut self, y: &SVector<f64, 1>) -> Result<Rates<1, 1>, ()> {
        Ok(Rates {
            dy: Vector1::new(-y[0] * y[0]),
            dz: Vector1::new(y[0]),
        })
    }
    fn rates_and_jacobian(
        &mut self,
        y: &SVector<f64, 1>,
    ) -> Result<(Rates<1, 1>, SMatrix<f64, 1, 1>), ()> {
        let j = if self.exact_jacobian {
            -2.0 * y[0]
        } else {
            0.0
        };
        Ok((self.rates(y)?, SMatrix::<f64, 1, 1>::new(j)))
    }
}

/// Fixed steps of `h`: tolerances so loose every step is accepted, h_max = h.
fn fixed(h: f64, atol: SVector<f64, 1>) -> StepControl<1> {
    StepControl {
        rtol: 1e3,
        atol,
        h_min: 1e-14,
        h_max: h,
        h_initial: Some(h),
        max_steps: 1_000_000,
    }
}

fn riccati_errors(exact_jacobian: bool, h: f64) -> (f64, f64) {
    let mut solver = Rosenbrock::new(
        0.0,
        Vector1::new(1.0),
        Vector1::new(0.0),
        fixed(h, Vector1::new(1e3)),
    );
    let mut system = Riccati { exact_jacobian };
    solver.advance(&mut system, 2.0, None).unwrap();
    assert_eq!(solver.t, 2.0, "must stop exactly at the end time");
    assert_eq!(solver.stats.rejected, 0);
    (
        (solver.y[0] - 1.0 / 3.0).abs(),
        (solver.z[0] - 3f64.ln()).abs(),
    )
}

fn observed_orders(errors: &[(f64, f64)]) -> Vec<(f64, f64)> {
    errors
        .windows(2)
        .map(|w| ((w[0].0 / w[1].0).log2(), (w[0].1 / w[1].1).log2()))
        .collect()
}

#[test]
fn order_three_with_exact_and_with_zero_jacobian() {
    // Expected order 3 (Rang & Angermann 2005: ROS34PW2 has order 3 as a W-method, i.e. for
    // any Jacobian approximation); closed form y = 1/(1+t), z = ln(1+t).
    for exact_jacobian in [true, false] {
        let errors: Vec<_> = [0.2, 0.1, 0.05, 0.025]
            .iter()
            .map(|&h| riccati_errors(exact_jacobian, h))
            .collect();
        for (p_y, p_z) in observed_orders(&errors) {
            assert!(
                (2.7..3.4).contains(&p_y) && (2.7..3.4).contains(&p_z),
                "exact J {exact_jacobian}: observed orders {p_y}, {p_z}; errors {errors:?}"
            );
        }
    }
}

/// y' = A y with A = P diag(−1, −1e6) P⁻¹, P = [[1, 1], [1, −1]]: y(0) = (2, 0) gives
/// y = e^{−t} (1, 1) + e^{−1e6 t} (1, −1) (closed form by diagonalisation).
struct StiffLinear;

impl StiffLinear {
    fn matrix() -> Matrix2<f64> {
        let p = Matrix2::new(1.0, 1.0, 1.0, -1.0);
        let d = Matrix2::new(-1.0, 0.0, 0.0, -1e6);
        p * d * p.try_inverse().unwrap()
    }
    fn exact(t: f64) -> Vector2<f64> {
        Vector2::new(1.0, 1.0) * (-t).exp() + Vector2::new(1.0, -1.0) * (-1e6 * t).exp()
    }
}

impl OdeSystem<2, 1> for StiffLinear {
    type Error = ();
    fn rates(&mut self, y: &Vector2<f64>) -> Result<Rates<2, 1>, ()> {
        Ok(Rates {
            dy: Self::matrix() * y,
            dz: Vector1::new(0.0),
        })
    }
    fn rates_and_jacobian(&mut self, y: &Vector2<f64>) -> Result<(Rates<2, 1>, Matrix2<f64>), ()> {
        Ok((self.rates(y)?, Self::matrix()))
    }
}

#[test]
fn stiff_linear_problem_is_stable_with_huge_steps() {
    // Fixed h = 0.1 is 1e5 times the explicit stability limit 2/1e6; L-stability (R(∞) = 0)
    // must damp the fast mode and the slow mode must still be third-order accurate:
    // local error ~ h⁴/24·… ≈ 1e-5, so 1e-3 at t = 5 is a generous bound that still fails
    // for any unstable or first-order behaviour.
    let control = StepControl {
        rtol: 1e3,
        atol: Vector2::new(1e3, 1e3),
        h_min: 1e-14,
        h_max: 0.1,
        h_initial: Some(0.1),
        max_steps: 1000,
    };
    let mut solver = Rosenbrock::new(0.0, Vector2::new(2.0, 0.0), Vector1::new(0.0), control);
    solver.advance(&mut StiffLinear, 5.0, None).unwrap();
    let error = (solver.y - StiffLinear::exact(5.0)).amax();
    assert!(error < 1e-3, "error {error}, y {:?}", solver.y);
    assert_eq!(solver.stats.accepted, 50);
}

#[test]
fn stiff_linear_problem_adaptive_is_accurate_and_cheap() {
    // Adaptive run to t = 10: an explicit method would need ≥ 5e6 steps; an L-stable method
    // resolves the initial layer (~1e-6 s) and then grows the step (order 3 at rtol 1e-6 needs
    // a few hundred steps for e^{-t} on [0, 10]; 2000 is far below the explicit 5e6). Accuracy against the
    // closed form at the tolerance level (rtol 1e-6, atol 1e-9; global error a few times that).
    let control = StepControl {
        rtol: 1e-6,
        atol: Vector2::new(1e-9, 1e-9),
        h_min: 1e-14,
        h_max: 1.0,
        h_initial: None,
        max_steps: 100_000,
    };
    let mut solver = Rosenbrock::new(0.0, Vector2::new(2.0, 0.0), Vector1::new(0.0), control);
    for t in [1e-6, 1e-3, 1.0, 10.0] {
        solver.advance(&mut StiffLinear, t, None).unwrap();
        assert_eq!(solver.t, t);
        let exact = StiffLinear::exact(t);
        let error = (solver.y - exact).amax();
        assert!(error < 1e-5 * exact.amax() + 1e-8, "t {t}: error {error}");
    }
    assert!(
        solver.stats.accepted < 2000,
        "too many steps: {:?}",
        solver.stats
    );
}
