//! Slider–crank equations of motion in the integration states (docs/theory.md section 3).
//!
//! States y = (q, q̇, e_x, e_y, v_x, v_y): the film's e and v are states so that the
//! tolerances act on them directly (e is ~1e-6 of the positions it is the difference of).
//! The rod angle A and slider position X are reconstructed from the exact constraint
//! P = B + l(cos A, sin A), e = P − (X, 0):
//!   sin A = (e_y − r sin q)/l (cos A > 0: l > r keeps the rod on the slider side),
//!   X = r cos q + l cos A − e_x.
//! Accelerations come from the Lagrange equations in (q, A, X) and map to ë exactly.

use super::params::{CrankDrive, InvalidParameter, Parameters};
use crate::physics::{FilmError, Kinematics};
use nalgebra::{Matrix2x6, SMatrix, SVector, Vector2, Vector6};
use serde::{Deserialize, Serialize};

/// Number of integration states.
pub const STATES: usize = 6;
/// Quadratures: [film work ∫F·v dt, drive work ∫τ q̇ dt] [J].
pub const QUADRATURES: usize = 2;

pub type State = SVector<f64, STATES>;

/// Why the mechanism's right-hand side could not be evaluated.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum EvalError {
    #[error(transparent)]
    Film(#[from] FilmError),
    /// |sin A| ≥ 1: the journal is farther from the crank pin than the rod reaches.
    #[error("no rod angle fits the state: sin A = {sin_rod_angle}")]
    Configuration { sin_rod_angle: f64 },
    #[error("the equations of motion produced a non-finite value")]
    NonFinite,
}

/// Positions and velocities of all bodies, reconstructed from a state.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Motion {
    pub q_rad: f64,
    pub q_dot_rad_s: f64,
    pub rod_angle_rad: f64,
    pub rod_angle_dot_rad_s: f64,
    pub slider_x_m: f64,
    pub slider_x_dot_m_s: f64,
    pub e_m: Vector2<f64>,
    pub v_m_s: Vector2<f64>,
}

/// Trigonometry of one configuration, shared by the derivative and its Jacobian.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Configuration {
    sq: f64,
    cq: f64,
    sa: f64,
    ca: f64,
}

/// The validated mechanism.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SliderCrank {
    params: Parameters,
}

/// Accelerations and the crank torque at one state and joint force.
#[derive(Debug, Clone, Copy)]
struct Accelerations {
    q_ddot: f64,
    a_ddot: f64,
    x_ddot: f64,
    crank_torque: f64,
}

impl SliderCrank {
    pub fn new(params: Parameters) -> Result<Self, InvalidParameter> {
        params.validate()?;
        Ok(Self { params })
    }

    pub fn params(&self) -> &Parameters {
        &self.params
    }

    /// Top dead centre, journal centred: q = A = 0, X = r + l, e = 0, Ȧ = −r q̇/l, Ẋ = 0.
    /// With e = 0 and Ȧ = −r q̇/l, v = d/dt(B + l(cos A, sin A)) − Ẋ = (0, r q̇ + l Ȧ) = 0.
    pub fn initial_state(&self) -> State {
        Vector6::new(
            0.0,
            self.params.drive.initial_speed_rad_s(),
            0.0,
            0.0,
            0.0,
            0.0,
        )
    }

    /// q̇: a state for the free crank, the drive speed (exactly) when driven.
    fn crank_speed(&self, y: &State) -> f64 {
        match self.params.drive {
            CrankDrive::Free { .. } => y[1],
            CrankDrive::ConstantSpeed { speed_rad_s } => speed_rad_s,
        }
    }

    fn configuration(&self, y: &State) -> Result<Configuration, EvalError> {
        let (r, l) = (self.params.crank_length_m, self.params.rod_length_m);
        let (sq, cq) = y[0].sin_cos();
        let sa = (y[3] - r * sq) / l;
        if !sa.is_finite() || sa.abs() >= 1.0 {
            return Err(EvalError::Configuration { sin_rod_angle: sa });
        }
        let ca = (1.0 - sa * sa).sqrt();
        Ok(Configuration { sq, cq, sa, ca })
    }

    /// Ȧ from v_y = r cos q q̇ + l cos A Ȧ.
    fn rod_rate(&self, c: &Configuration, q_dot: f64, v_y: f64) -> f64 {
        (v_y - self.params.crank_length_m * c.cq * q_dot) / (self.params.rod_length_m * c.ca)
    }

    /// All positions and velocities at `y`.
    pub fn motion(&self, y: &State) -> Result<Motion, EvalError> {
        let (r, l) = (self.params.crank_length_m, self.params.rod_length_m);
        let c = self.configuration(y)?;
        let q_dot = self.crank_speed(y);
        let a_dot = self.rod_rate(&c, q_dot, y[5]);
        Ok(Motion {
            q_rad: y[0],
            q_dot_rad_s: q_dot,
            rod_angle_rad: c.sa.asin(),
            rod_angle_dot_rad_s: a_dot,
            slider_x_m: r * c.cq + l * c.ca - y[2],
            slider_x_dot_m_s: -r * c.sq * q_dot - l * c.sa * a_dot - y[4],
            e_m: Vector2::new(y[2], y[3]),
            v_m_s: Vector2::new(y[4], y[5]),
        })
    }

    /// What the film sees at `y`: e, v and omega = Ȧ (the slider does not rotate).
    pub fn kinematics(&self, y: &State) -> Result<Kinematics, EvalError> {
        Ok(self.prepare(y)?.1)
    }

    /// The configuration (shared with [`Self::derivative_prepared`] and
    /// [`Self::jacobian_prepared`] so one evaluation computes the trigonometry once) and
    /// the film kinematics.
    pub(crate) fn prepare(&self, y: &State) -> Result<(Configuration, Kinematics), EvalError> {
        let c = self.configuration(y)?;
        let omega = self.rod_rate(&c, self.crank_speed(y), y[5]);
        Ok((c, Kinematics::new([y[2], y[3]], [y[4], y[5]], omega)))
    }

    /// Kinetic plus gravitational potential energy [J] (potential zero at the pivot).
    pub fn mechanical_energy_j(&self, y: &State) -> Result<f64, EvalError> {
        let p = &self.params;
        let (r, a) = (p.crank_length_m, p.rod_com_distance_m);
        let m = self.motion(y)?;
        let Configuration { sq, cq, sa, ca } = self.configuration(y)?;
        let cqa = cq * ca + sq * sa;
        let (qd, ad, xd) = (m.q_dot_rad_s, m.rod_angle_dot_rad_s, m.slider_x_dot_m_s);
        let kinetic = 0.5 * p.crank_inertia_kg_m2 * qd * qd
            + 0.5
                * p.rod_mass_kg
                * (r * r * qd * qd + a * a * ad * ad + 2.0 * r * a * cqa * qd * ad)
            + 0.5 * p.rod_inertia_kg_m2 * ad * ad
            + 0.5 * p.slider_mass_kg * xd * xd;
        let [gx, gy] = p.gravity_vector_m_s2();
        let potential = -p.rod_mass_kg * (gx * (r * cq + a * ca) + gy * (r * sq + a * sa))
            - p.slider_mass_kg * gx * m.slider_x_m;
        Ok(kinetic + potential)
    }

    /// Lagrange equations in (q, A, X) with the joint force F on the rod at P and −F on the
    /// slider; gravity g acts on the rod CoM and the slider (the crank CoM is at the pivot).
    fn accelerations(
        &self,
        c: &Configuration,
        q_dot: f64,
        a_dot: f64,
        force: &Vector2<f64>,
    ) -> Accelerations {
        let p = &self.params;
        let (r, l, a) = (p.crank_length_m, p.rod_length_m, p.rod_com_distance_m);
        let [gx, gy] = p.gravity_vector_m_s2();
        let (fx, fy) = (force.x, force.y);
        let s_qa = c.sq * c.ca - c.cq * c.sa;
        let c_qa = c.cq * c.ca + c.sq * c.sa;
        let m11 = p.crank_inertia_kg_m2 + p.rod_mass_kg * r * r;
        let m12 = p.rod_mass_kg * r * a * c_qa;
        let m22 = p.rod_mass_kg * a * a + p.rod_inertia_kg_m2;
        let q_q = r * (-fx * c.sq + fy * c.cq) + p.rod_mass_kg * r * (-gx * c.sq + gy * c.cq);
        let q_a = l * (-fx * c.sa + fy * c.ca) + p.rod_mass_kg * a * (-gx * c.sa + gy * c.ca);
        let q_x = -fx + p.slider_mass_kg * gx;
        let b1 = q_q - p.rod_mass_kg * r * a * s_qa * a_dot * a_dot;
        let b2 = q_a + p.rod_mass_kg * r * a * s_qa * q_dot * q_dot;
        let (q_ddot, a_ddot, crank_torque) = match p.drive {
            CrankDrive::Free { .. } => {
                let det = m11 * m22 - m12 * m12;
                (
                    (m22 * b1 - m12 * b2) / det,
                    (m11 * b2 - m12 * b1) / det,
                    0.0,
                )
            }
            // q̈ = 0: the rod row alone gives Ä; the crank row then gives the torque needed.
            CrankDrive::ConstantSpeed { .. } => {
                let a_ddot = b2 / m22;
                (0.0, a_ddot, m12 * a_ddot - b1)
            }
        };
        Accelerations {
            q_ddot,
            a_ddot,
            x_ddot: q_x / p.slider_mass_kg,
            crank_torque,
        }
    }

    /// ẏ and [film power F·v, drive power τ q̇] at `y` for the joint force `force`.
    fn derivative_at(
        &self,
        y: &State,
        c: &Configuration,
        force: &Vector2<f64>,
    ) -> (State, [f64; 2], f64) {
        let (r, l) = (self.params.crank_length_m, self.params.rod_length_m);
        let q_dot = self.crank_speed(y);
        let a_dot = self.rod_rate(c, q_dot, y[5]);
        let acc = self.accelerations(c, q_dot, a_dot, force);
        // ë = d²/dt² [B + l(cos A, sin A) − (X, 0)], exactly.
        let ax = -r * (c.sq * acc.q_ddot + c.cq * q_dot * q_dot)
            - l * (c.sa * acc.a_ddot + c.ca * a_dot * a_dot)
            - acc.x_ddot;
        let ay = r * (c.cq * acc.q_ddot - c.sq * q_dot * q_dot)
            + l * (c.ca * acc.a_ddot - c.sa * a_dot * a_dot);
        let dy = Vector6::new(q_dot, acc.q_ddot, y[4], y[5], ax, ay);
        let power = [force.x * y[4] + force.y * y[5], acc.crank_torque * q_dot];
        (dy, power, acc.crank_torque)
    }

    /// ẏ, the quadrature rates and the crank torque at `y` under the joint force `force`.
    pub fn derivative(
        &self,
        y: &State,
        force: &Vector2<f64>,
    ) -> Result<(State, [f64; 2], f64), EvalError> {
        let c = self.configuration(y)?;
        self.derivative_prepared(y, &c, force)
    }

    /// [`Self::derivative`] with the configuration of `y` from [`Self::prepare`].
    pub(crate) fn derivative_prepared(
        &self,
        y: &State,
        c: &Configuration,
        force: &Vector2<f64>,
    ) -> Result<(State, [f64; 2], f64), EvalError> {
        let out = self.derivative_at(y, c, force);
        if out.0.iter().chain(out.1.iter()).all(|v| v.is_finite()) {
            Ok(out)
        } else {
            Err(EvalError::NonFinite)
        }
    }

    /// ∂ẏ/∂y for the force law F(e, v, Ȧ(y)) with K = −∂F/∂e, C = −∂F/∂v and ∂F/∂Ȧ.
    ///
    /// J = J_mech (F frozen; forward differences, accurate enough for a W-method and cheap)
    ///   + G · dF/dy, where G = ∂ẏ/∂F is exact because the accelerations are affine in F.
    pub fn jacobian(
        &self,
        y: &State,
        force: &Vector2<f64>,
        stiffness: &nalgebra::Matrix2<f64>,
        damping: &nalgebra::Matrix2<f64>,
        force_per_omega: &Vector2<f64>,
    ) -> Result<SMatrix<f64, STATES, STATES>, EvalError> {
        let c = self.configuration(y)?;
        self.jacobian_prepared(y, &c, force, stiffness, damping, force_per_omega)
    }

    /// [`Self::jacobian`] with the configuration of `y` from [`Self::prepare`].
    pub(crate) fn jacobian_prepared(
        &self,
        y: &State,
        c: &Configuration,
        force: &Vector2<f64>,
        stiffness: &nalgebra::Matrix2<f64>,
        damping: &nalgebra::Matrix2<f64>,
        force_per_omega: &Vector2<f64>,
    ) -> Result<SMatrix<f64, STATES, STATES>, EvalError> {
        let (r, l) = (self.params.crank_length_m, self.params.rod_length_m);
        let c = *c;
        let (f_base, _, _) = self.derivative_at(y, &c, force);
        let mut jac = SMatrix::<f64, STATES, STATES>::zeros();
        let q_dot = self.crank_speed(y);
        // Columns with mechanical dependence: q, q̇, e_y (through A), v_y (through Ȧ).
        // e_x only shifts X, which no force depends on; v_x only feeds ė_x.
        let root_eps = f64::EPSILON.sqrt();
        let scales = [
            (0usize, 1.0),
            (1, 1.0),
            (3, r),
            (5, (r * q_dot.abs()).max(1e-3)),
        ];
        for (j, scale) in scales {
            if j == 1 && matches!(self.params.drive, CrankDrive::ConstantSpeed { .. }) {
                continue;
            }
            let delta = root_eps * y[j].abs().max(scale);
            let mut yp = *y;
            yp[j] += delta;
            let cp = if j == 0 {
                self.configuration(&yp)?
            } else if j == 3 {
                // Only sin A moves with e_y; sin q, cos q stay.
                let sa = (yp[3] - r * c.sq) / l;
                if sa.abs() >= 1.0 {
                    return Err(EvalError::Configuration { sin_rod_angle: sa });
                }
                Configuration {
                    sa,
                    ca: (1.0 - sa * sa).sqrt(),
                    ..c
                }
            } else {
                c
            };
            let (fp, _, _) = self.derivative_at(&yp, &cp, force);
            jac.set_column(j, &((fp - f_base) / delta));
        }
        jac[(2, 4)] = 1.0;

        // G: the response to unit forces minus the response to none (affine in F).
        let (f_zero, _, _) = self.derivative_at(y, &c, &Vector2::zeros());
        let (f_unit_x, _, _) = self.derivative_at(y, &c, &Vector2::x());
        let (f_unit_y, _, _) = self.derivative_at(y, &c, &Vector2::y());
        let mut g = SMatrix::<f64, STATES, 2>::zeros();
        g.set_column(0, &(f_unit_x - f_zero));
        g.set_column(1, &(f_unit_y - f_zero));

        // dF/dy: −K on e, −C on v, and ∂F/∂Ȧ · ∂Ȧ/∂y (Ȧ = (v_y − r cos q q̇)/(l cos A)).
        let u = l * c.ca;
        let a_dot = self.rod_rate(&c, q_dot, y[5]);
        let tan_a = c.sa / c.ca;
        let mut da_dy = [0.0; STATES];
        da_dy[0] = (r * c.sq * q_dot - a_dot * r * c.cq * tan_a) / u;
        if matches!(self.params.drive, CrankDrive::Free { .. }) {
            da_dy[1] = -r * c.cq / u;
        }
        da_dy[3] = a_dot * tan_a / u;
        da_dy[5] = 1.0 / u;
        let mut df_dy = Matrix2x6::<f64>::zeros();
        for (j, da) in da_dy.iter().enumerate() {
            df_dy.set_column(j, &(force_per_omega * *da));
        }
        for i in 0..2 {
            for j in 0..2 {
                df_dy[(i, 2 + j)] -= stiffness[(i, j)];
                df_dy[(i, 4 + j)] -= damping[(i, j)];
            }
        }
        jac += g * df_dy;
        if jac.iter().all(|v| v.is_finite()) {
            Ok(jac)
        } else {
            Err(EvalError::NonFinite)
        }
    }
}
