//! The bearing's static operating point: where the journal settles under a steady load at a
//! steady speed, found through the JournalBearing FMU alone (fmi2SetReal of e, v = 0 and
//! omega, fmi2GetReal of F, K, C and the engineering outputs).
//!
//! The film's force balances the load W when r(e) = F(e) + W = 0. Since K = −∂F/∂e is one of
//! the FMU's outputs, Newton's step is Δe = K⁻¹ r; a step is cut back while it does not reduce
//! |r|, and it may close at most half the remaining gap to ε = [`EPS_MAX`], so that no trial
//! reaches the wall.

use std::f64::consts::TAU;
use std::path::PathBuf;

use nalgebra::{Matrix2, Vector2};

use super::engineering::{EngineeringOutputs, EngineeringWiring};
use super::slave::Slave;
use super::{MasterError, Parameter};

/// The largest eccentricity ratio searched: beyond it the film is thinner than any bearing's
/// surface finish, and the solution is a contact, not an operating point.
pub const EPS_MAX: f64 = 0.999;
/// Converged when the unbalanced force is below this fraction of the load.
const FORCE_TOLERANCE: f64 = 1e-9;
/// Converged when Newton's step is below this fraction of the clearance, or when no step
/// reduces the unbalanced force any more, provided that force is below [`FORCE_RESOLUTION`].
const STEP_TOLERANCE: f64 = 1e-12;
/// The unbalanced force, as a fraction of the load, below which a stalled iteration has reached
/// what the film's force resolves (its solvers converge well below this) rather than failed.
const FORCE_RESOLUTION: f64 = 1e-6;
const MAX_ITERATIONS: usize = 100;
/// Halvings of a step that does not reduce |r| before it is taken anyway.
const MAX_HALVINGS: usize = 30;

/// Why an operating point cannot be found.
#[derive(Debug, thiserror::Error)]
pub enum OperatingPointError {
    #[error(transparent)]
    Master(#[from] MasterError),
    #[error("--load {fx},{fy}: {reason}")]
    Load { fx: f64, fy: f64, reason: String },
    #[error("--speed {speed_rad_s}: {reason}")]
    Speed { speed_rad_s: f64, reason: String },
    #[error("{0}")]
    Unsupported(String),
    #[error(
        "at speed {speed_rad_s} rad/s the film cannot carry the load |W| = {load_n:.6e} N: at \
         the largest eccentricity ratio searched, eps = {EPS_MAX}, it carries {carried_n:.6e} N \
         (raise the speed, the viscosity or the bearing length, or lower the clearance)"
    )]
    Unreachable {
        speed_rad_s: f64,
        load_n: f64,
        carried_n: f64,
    },
    #[error(
        "at speed {speed_rad_s} rad/s Newton's iteration did not converge in {iterations} \
         iterations: eps = {eps:.6}, unbalanced force {residual_n:.3e} N of a load of {load_n:.3e} N"
    )]
    NoConvergence {
        speed_rad_s: f64,
        iterations: usize,
        eps: f64,
        residual_n: f64,
        load_n: f64,
    },
    #[error(
        "at speed {speed_rad_s} rad/s and eps = {eps:.6}, the bearing's stiffness K is singular \
         (det K = {determinant:e} N²/m²): Newton's step is undefined"
    )]
    SingularStiffness {
        speed_rad_s: f64,
        eps: f64,
        determinant: f64,
    },
}

/// The bearing to solve: its FMU and the parameters to set by name before initialisation.
#[derive(Debug, Clone)]
pub struct OperatingPointSetup {
    pub bearing_fmu: PathBuf,
    pub bearing_parameters: Vec<(String, Parameter)>,
}

/// One static operating point (SI; the film's outputs as the FMU gives them there).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct OperatingPoint {
    /// Journal speed relative to the bearing, counter-clockwise positive [rad/s].
    pub speed_rad_s: f64,
    /// The steady load on the journal [N].
    pub load_n: Vector2<f64>,
    pub e_m: Vector2<f64>,
    pub eps: f64,
    /// From the load line to the line of centres, counter-clockwise positive [rad].
    pub attitude_rad: f64,
    pub h_min_m: f64,
    /// The film's force there (−load to the solver's tolerance) [N].
    pub force_n: Vector2<f64>,
    pub film: EngineeringOutputs,
    /// S = (R/c)² μ N L D / |W|, N = |speed| / 2π in rev/s (the finite-bearing tables' load
    /// number).
    pub sommerfeld: f64,
    /// K c / |W|.
    pub stiffness_bar: Matrix2<f64>,
    /// C c |ω| / |W|.
    pub damping_bar: Matrix2<f64>,
    pub iterations: usize,
}

/// The bearing's D, L, c and μ as its FMU holds them after initialisation.
#[derive(Debug, Clone, Copy)]
struct Geometry {
    diameter_m: f64,
    length_m: f64,
    clearance_m: f64,
    viscosity_pa_s: f64,
}

/// The film at one journal position.
struct Film {
    force: Vector2<f64>,
    stiffness: Matrix2<f64>,
    damping: Matrix2<f64>,
    eps: f64,
    h_min: f64,
}

struct Bearing {
    slave: Slave,
    inputs: Vec<u32>,
    outputs: Vec<u32>,
    engineering: EngineeringWiring,
    geometry: Geometry,
}

const INPUTS: [&str; 5] = ["e_x", "e_y", "v_x", "v_y", "omega"];
const OUTPUTS: [&str; 12] = [
    "F_x", "F_y", "K_xx", "K_xy", "K_yx", "K_yy", "C_xx", "C_xy", "C_yx", "C_yy", "eps", "h_min",
];

impl Bearing {
    fn load(setup: &OperatingPointSetup) -> Result<Self, MasterError> {
        // No time passes: the film is evaluated, never stepped.
        let mut slave = super::load(
            &setup.bearing_fmu,
            "bearing",
            &setup.bearing_parameters,
            1.0,
        )?;
        let mut g = [0.0; 4];
        let refs = slave.real_refs(&["D", "L", "c", "mu"])?;
        slave.get_reals(&refs, &mut g)?;
        Ok(Self {
            inputs: slave.real_refs(&INPUTS)?,
            outputs: slave.real_refs(&OUTPUTS)?,
            engineering: EngineeringWiring::new(&slave)?,
            geometry: Geometry {
                diameter_m: g[0],
                length_m: g[1],
                clearance_m: g[2],
                viscosity_pa_s: g[3],
            },
            slave,
        })
    }

    fn film(&mut self, e: Vector2<f64>, speed_rad_s: f64) -> Result<Film, MasterError> {
        self.slave
            .set_reals(&self.inputs, &[e.x, e.y, 0.0, 0.0, speed_rad_s])?;
        let mut y = [0.0; OUTPUTS.len()];
        self.slave.get_reals(&self.outputs, &mut y)?;
        if let Some(bad) = y.iter().position(|v| !v.is_finite()) {
            return Err(MasterError::Protocol(format!(
                "{} returned {} = {} at e = ({:e}, {:e}) m, omega = {speed_rad_s} rad/s",
                self.slave.path().display(),
                OUTPUTS[bad],
                y[bad],
                e.x,
                e.y
            )));
        }
        Ok(Film {
            force: Vector2::new(y[0], y[1]),
            stiffness: Matrix2::new(y[2], y[3], y[4], y[5]),
            damping: Matrix2::new(y[6], y[7], y[8], y[9]),
            eps: y[10],
            h_min: y[11],
        })
    }
}

/// Checks the load before any FMU is loaded.
fn check_load(load_n: Vector2<f64>) -> Result<(), OperatingPointError> {
    let fail = |reason: &str| OperatingPointError::Load {
        fx: load_n.x,
        fy: load_n.y,
        reason: reason.into(),
    };
    if !(load_n.x.is_finite() && load_n.y.is_finite()) {
        return Err(fail("both components must be finite numbers [N]"));
    }
    if load_n.norm() == 0.0 {
        return Err(fail(
            "must be nonzero: an unloaded journal sits at the centre",
        ));
    }
    Ok(())
}

fn check_speed(speed_rad_s: f64) -> Result<(), OperatingPointError> {
    if speed_rad_s.is_finite() && speed_rad_s != 0.0 {
        Ok(())
    } else {
        Err(OperatingPointError::Speed {
            speed_rad_s,
            reason: "must be a finite nonzero number [rad/s] (a journal at rest carries no \
                     steady load; negative: clockwise)"
                .into(),
        })
    }
}

/// The operating point under `load_n` at each of `speeds_rad_s`, through the FMU of `setup`.
pub fn operating_points(
    setup: &OperatingPointSetup,
    load_n: Vector2<f64>,
    speeds_rad_s: &[f64],
) -> Result<Vec<OperatingPoint>, OperatingPointError> {
    check_load(load_n)?;
    let mass_conserving = Parameter::Enumeration("mass_conserving".into());
    if setup
        .bearing_parameters
        .contains(&("cavitation".to_string(), mass_conserving))
    {
        return Err(OperatingPointError::Unsupported(
            "bearing.cavitation = \"mass_conserving\": its film content is a state that only \
             time steps advance, so a static operating point is not defined by e and omega \
             alone; use cavitation = \"reynolds\" (the steady film it tends to) or \"clip\""
                .into(),
        ));
    }
    for &speed in speeds_rad_s {
        check_speed(speed)?;
    }
    let mut bearing = Bearing::load(setup)?;
    let points = speeds_rad_s
        .iter()
        .map(|&speed| solve(&mut bearing, load_n, speed))
        .collect();
    bearing.slave.terminate()?;
    points
}

/// `e` pulled back so that it closes at most half the gap from `eps_now` to [`EPS_MAX`] (all
/// of it once that gap is below 1e-6).
fn within_reach(e: Vector2<f64>, eps_now: f64, clearance_m: f64) -> Vector2<f64> {
    let gap = EPS_MAX - eps_now;
    let reach = if gap < 1e-6 {
        EPS_MAX
    } else {
        eps_now + 0.5 * gap
    };
    let eps = e.norm() / clearance_m;
    if eps > reach {
        e * (reach / eps)
    } else {
        e
    }
}

fn solve(
    bearing: &mut Bearing,
    load_n: Vector2<f64>,
    speed_rad_s: f64,
) -> Result<OperatingPoint, OperatingPointError> {
    let g = bearing.geometry;
    let c = g.clearance_m;
    let w = load_n.norm();
    // Start at half the clearance, turned from the load by 45° in the direction of rotation
    // (where a loaded journal moves: the attitude of a lightly loaded one is 90°, of a heavily
    // loaded one 0°).
    let start_angle = load_n.y.atan2(load_n.x) + speed_rad_s.signum() * TAU / 8.0;
    let mut e = Vector2::new(start_angle.cos(), start_angle.sin()) * 0.5 * c;
    let mut film = bearing.film(e, speed_rad_s)?;
    let mut residual = film.force + load_n;
    for iteration in 1..=MAX_ITERATIONS {
        let eps_now = e.norm() / c;
        let determinant = film.stiffness.determinant();
        let inverse =
            film.stiffness
                .try_inverse()
                .ok_or(OperatingPointError::SingularStiffness {
                    speed_rad_s,
                    eps: eps_now,
                    determinant,
                })?;
        let step = inverse * residual;
        let wanted = e + step;
        // At the wall and still pushed outward: the film cannot carry the load.
        if eps_now >= EPS_MAX * (1.0 - 1e-12) && wanted.norm() > e.norm() {
            return Err(OperatingPointError::Unreachable {
                speed_rad_s,
                load_n: w,
                carried_n: film.force.norm(),
            });
        }
        let mut lambda = 1.0;
        let mut reduced = None;
        for _ in 0..=MAX_HALVINGS {
            let trial_e = within_reach(e + step * lambda, eps_now, c);
            let trial = bearing.film(trial_e, speed_rad_s)?;
            if (trial.force + load_n).norm() < residual.norm() {
                reduced = Some((trial_e, trial));
                break;
            }
            lambda *= 0.5;
        }
        let stalled = match reduced {
            Some((trial_e, trial)) => {
                let moved = (trial_e - e).norm();
                e = trial_e;
                film = trial;
                residual = film.force + load_n;
                moved <= STEP_TOLERANCE * c
            }
            None => true,
        };
        let converged = residual.norm() <= FORCE_TOLERANCE * w
            || (stalled && residual.norm() <= FORCE_RESOLUTION * w);
        if converged {
            // The bearing must hold the inputs of `e` for the engineering outputs.
            let film = bearing.film(e, speed_rad_s)?;
            return finish(bearing, e, film, load_n, speed_rad_s, iteration);
        }
        if stalled {
            return Err(no_convergence(speed_rad_s, iteration, e, c, residual, w));
        }
    }
    Err(no_convergence(
        speed_rad_s,
        MAX_ITERATIONS,
        e,
        c,
        residual,
        w,
    ))
}

fn no_convergence(
    speed_rad_s: f64,
    iterations: usize,
    e: Vector2<f64>,
    clearance_m: f64,
    residual: Vector2<f64>,
    load_n: f64,
) -> OperatingPointError {
    OperatingPointError::NoConvergence {
        speed_rad_s,
        iterations,
        eps: e.norm() / clearance_m,
        residual_n: residual.norm(),
        load_n,
    }
}

/// The operating point at the converged `e`, with the engineering outputs read there.
fn finish(
    bearing: &mut Bearing,
    e: Vector2<f64>,
    film: Film,
    load_n: Vector2<f64>,
    speed_rad_s: f64,
    iterations: usize,
) -> Result<OperatingPoint, OperatingPointError> {
    let g = bearing.geometry;
    let w = load_n.norm();
    let outputs = bearing
        .engineering
        .read(&mut bearing.slave, film.stiffness, film.damping)?;
    let radius_m = 0.5 * g.diameter_m;
    let n_rev_s = speed_rad_s.abs() / TAU;
    let sommerfeld =
        (radius_m / g.clearance_m).powi(2) * g.viscosity_pa_s * n_rev_s * g.length_m * g.diameter_m
            / w;
    let attitude_rad = (load_n.x * e.y - load_n.y * e.x).atan2(load_n.dot(&e));
    Ok(OperatingPoint {
        speed_rad_s,
        load_n,
        e_m: e,
        eps: film.eps,
        attitude_rad,
        h_min_m: film.h_min,
        force_n: film.force,
        film: outputs,
        sommerfeld,
        stiffness_bar: film.stiffness * g.clearance_m / w,
        damping_bar: film.damping * g.clearance_m * speed_rad_s.abs() / w,
        iterations,
    })
}

/// A column of the operating-point CSV: name, unit, value.
type Column = (&'static str, &'static str, fn(&OperatingPoint) -> f64);

const COLUMNS: [Column; 33] = [
    ("speed", "rad/s", |p| p.speed_rad_s),
    ("e_x", "m", |p| p.e_m.x),
    ("e_y", "m", |p| p.e_m.y),
    ("eps", "1", |p| p.eps),
    ("attitude", "deg", |p| p.attitude_rad.to_degrees()),
    ("h_min", "m", |p| p.h_min_m),
    ("p_max", "Pa", |p| p.film.p_max_pa),
    ("friction_torque", "N.m", |p| p.film.friction_torque_n_m),
    ("power_loss", "W", |p| p.film.power_loss_w),
    ("side_flow", "m3/s", |p| p.film.side_flow_m3_s),
    ("supply_flow", "m3/s", |p| p.film.supply_flow_m3_s),
    ("K_xx", "N/m", |p| p.film.stiffness_n_m[(0, 0)]),
    ("K_xy", "N/m", |p| p.film.stiffness_n_m[(0, 1)]),
    ("K_yx", "N/m", |p| p.film.stiffness_n_m[(1, 0)]),
    ("K_yy", "N/m", |p| p.film.stiffness_n_m[(1, 1)]),
    ("C_xx", "N.s/m", |p| p.film.damping_n_s_m[(0, 0)]),
    ("C_xy", "N.s/m", |p| p.film.damping_n_s_m[(0, 1)]),
    ("C_yx", "N.s/m", |p| p.film.damping_n_s_m[(1, 0)]),
    ("C_yy", "N.s/m", |p| p.film.damping_n_s_m[(1, 1)]),
    ("S", "1", |p| p.sommerfeld),
    ("K_xx_bar", "1", |p| p.stiffness_bar[(0, 0)]),
    ("K_xy_bar", "1", |p| p.stiffness_bar[(0, 1)]),
    ("K_yx_bar", "1", |p| p.stiffness_bar[(1, 0)]),
    ("K_yy_bar", "1", |p| p.stiffness_bar[(1, 1)]),
    ("C_xx_bar", "1", |p| p.damping_bar[(0, 0)]),
    ("C_xy_bar", "1", |p| p.damping_bar[(0, 1)]),
    ("C_yx_bar", "1", |p| p.damping_bar[(1, 0)]),
    ("C_yy_bar", "1", |p| p.damping_bar[(1, 1)]),
    ("F_x", "N", |p| p.force_n.x),
    ("F_y", "N", |p| p.force_n.y),
    ("load_x", "N", |p| p.load_n.x),
    ("load_y", "N", |p| p.load_n.y),
    ("p_max_angle", "rad", |p| {
        p.film.p_max_angle_rad.unwrap_or(f64::NAN)
    }),
];

/// The CSV text of `points`: a header of names, a `#` line of units, one row per speed. An
/// output the FMU does not declare (NaN at every point) is left out.
pub fn operating_points_csv(points: &[OperatingPoint]) -> String {
    let present: Vec<&Column> = COLUMNS
        .iter()
        .filter(|(_, _, value)| points.iter().all(|p| !value(p).is_nan()))
        .collect();
    let join =
        |f: &dyn Fn(&Column) -> String| present.iter().map(|c| f(c)).collect::<Vec<_>>().join(",");
    let mut text = join(&|(name, _, _)| name.to_string()) + "\n";
    text += &format!("# {}\n", join(&|(_, unit, _)| unit.to_string()));
    for p in points {
        text += &join(&|(_, _, value)| format!("{:.12e}", value(p)));
        text.push('\n');
    }
    text
}

/// `points` as a plain-text table in engineering units (µm, MPa, mm³/s).
pub fn operating_points_table(points: &[OperatingPoint]) -> String {
    let mut out = format!(
        "{:>9} {:>7} {:>8} {:>10} {:>9} {:>9} {:>9} {:>10} {:>10} {:>9} {:>8} {:>8} {:>8} {:>8} {:>8} {:>8} {:>8} {:>8}\n",
        "ω [rad/s]",
        "eps",
        "att. °",
        "h_min [µm]",
        "p_max MPa",
        "T [N.m]",
        "P [W]",
        "Qs mm³/s",
        "Qf mm³/s",
        "S",
        "Kxx c/W",
        "Kxy c/W",
        "Kyx c/W",
        "Kyy c/W",
        "Cxx cω/W",
        "Cxy cω/W",
        "Cyx cω/W",
        "Cyy cω/W",
    );
    for p in points {
        let (k, b) = (p.stiffness_bar, p.damping_bar);
        out += &format!(
            "{:>9.2} {:>7.4} {:>8.2} {:>10.4} {:>9.4} {:>9.3e} {:>9.4} {:>10.3} {:>10.3} {:>9.4} {:>8.3} {:>8.3} {:>8.3} {:>8.3} {:>8.3} {:>8.3} {:>8.3} {:>8.3}\n",
            p.speed_rad_s,
            p.eps,
            p.attitude_rad.to_degrees(),
            p.h_min_m * 1e6,
            p.film.p_max_pa * 1e-6,
            p.film.friction_torque_n_m,
            p.film.power_loss_w,
            p.film.side_flow_m3_s * 1e9,
            p.film.supply_flow_m3_s * 1e9,
            p.sommerfeld,
            k[(0, 0)],
            k[(0, 1)],
            k[(1, 0)],
            k[(1, 1)],
            b[(0, 0)],
            b[(0, 1)],
            b[(1, 0)],
            b[(1, 1)],
        );
    }
    out
}
