//! The bearing's engineering outputs (pressure peak, friction, flows, coefficients) read at
//! the accepted communication points only: the coupling itself needs none of them.

use nalgebra::Matrix2;

use super::slave::Slave;
use super::MasterError;

/// Outputs every JournalBearing FMU declares (K and C come with the coupling's own read).
const REQUIRED: [&str; 5] = [
    "p_max",
    "friction_torque",
    "power_loss",
    "side_flow",
    "supply_flow",
];

/// Outputs of newer FMUs, read when the FMU declares them.
const OPTIONAL: [&str; 3] = ["p_max_angle", "film_volume", "cavitated_area_fraction"];

/// The film's engineering outputs at one instant (SI; see the FMU's variables).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EngineeringOutputs {
    pub p_max_pa: f64,
    /// Where the pressure peaks, counter-clockwise from +X, in [0, 2π) (None: not declared by
    /// the FMU).
    pub p_max_angle_rad: Option<f64>,
    pub friction_torque_n_m: f64,
    pub power_loss_w: f64,
    pub side_flow_m3_s: f64,
    pub supply_flow_m3_s: f64,
    pub film_volume_m3: Option<f64>,
    pub cavitated_area_fraction: Option<f64>,
    /// K = −∂F/∂e [N/m], rows x, y.
    pub stiffness_n_m: Matrix2<f64>,
    /// C = −∂F/∂v [N·s/m], rows x, y.
    pub damping_n_s_m: Matrix2<f64>,
}

impl Default for EngineeringOutputs {
    fn default() -> Self {
        Self {
            p_max_pa: 0.0,
            p_max_angle_rad: None,
            friction_torque_n_m: 0.0,
            power_loss_w: 0.0,
            side_flow_m3_s: 0.0,
            supply_flow_m3_s: 0.0,
            film_volume_m3: None,
            cavitated_area_fraction: None,
            stiffness_n_m: Matrix2::zeros(),
            damping_n_s_m: Matrix2::zeros(),
        }
    }
}

impl EngineeringOutputs {
    /// The outputs a fraction `s` ∈ [0, 1] of the way from `self` to `other`: linear, the
    /// peak's angle along the shorter arc.
    pub fn interpolate(&self, other: &Self, s: f64) -> Self {
        let lerp = |a: f64, b: f64| a + s * (b - a);
        let lerp_option = |a: Option<f64>, b: Option<f64>| Some(lerp(a?, b?));
        let angle = match (self.p_max_angle_rad, other.p_max_angle_rad) {
            (Some(a), Some(b)) => {
                let arc = (b - a + std::f64::consts::PI).rem_euclid(std::f64::consts::TAU)
                    - std::f64::consts::PI;
                Some((a + s * arc).rem_euclid(std::f64::consts::TAU))
            }
            _ => None,
        };
        Self {
            p_max_pa: lerp(self.p_max_pa, other.p_max_pa),
            p_max_angle_rad: angle,
            friction_torque_n_m: lerp(self.friction_torque_n_m, other.friction_torque_n_m),
            power_loss_w: lerp(self.power_loss_w, other.power_loss_w),
            side_flow_m3_s: lerp(self.side_flow_m3_s, other.side_flow_m3_s),
            supply_flow_m3_s: lerp(self.supply_flow_m3_s, other.supply_flow_m3_s),
            film_volume_m3: lerp_option(self.film_volume_m3, other.film_volume_m3),
            cavitated_area_fraction: lerp_option(
                self.cavitated_area_fraction,
                other.cavitated_area_fraction,
            ),
            stiffness_n_m: self.stiffness_n_m + (other.stiffness_n_m - self.stiffness_n_m) * s,
            damping_n_s_m: self.damping_n_s_m + (other.damping_n_s_m - self.damping_n_s_m) * s,
        }
    }
}

/// Value references of the engineering outputs, resolved once.
pub(super) struct EngineeringWiring {
    names: Vec<&'static str>,
    refs: Vec<u32>,
    /// Which of [`OPTIONAL`] the FMU declares, in order.
    optional: [bool; OPTIONAL.len()],
}

impl EngineeringWiring {
    pub fn new(bearing: &Slave) -> Result<Self, MasterError> {
        let optional = OPTIONAL.map(|name| bearing.has_real(name));
        let names: Vec<&'static str> = REQUIRED
            .iter()
            .chain(
                OPTIONAL
                    .iter()
                    .zip(optional)
                    .filter(|(_, d)| *d)
                    .map(|(n, _)| n),
            )
            .copied()
            .collect();
        Ok(Self {
            refs: bearing.real_refs(&names)?,
            names,
            optional,
        })
    }

    /// The bearing's outputs for the inputs it holds, with the K and C the coupling read.
    pub fn read(
        &self,
        bearing: &mut Slave,
        stiffness_n_m: Matrix2<f64>,
        damping_n_s_m: Matrix2<f64>,
    ) -> Result<EngineeringOutputs, MasterError> {
        let mut y = vec![0.0; self.refs.len()];
        bearing.get_reals(&self.refs, &mut y)?;
        if let Some(bad) = y.iter().position(|v| !v.is_finite()) {
            return Err(MasterError::Protocol(format!(
                "{} returned a non-finite engineering output ({} = {})",
                bearing.path().display(),
                self.names[bad],
                y[bad]
            )));
        }
        let mut optional = y[REQUIRED.len()..].iter().copied();
        let mut next = |declared: bool| if declared { optional.next() } else { None };
        let p_max_angle_rad = next(self.optional[0]);
        let film_volume_m3 = next(self.optional[1]);
        let cavitated_area_fraction = next(self.optional[2]);
        Ok(EngineeringOutputs {
            p_max_pa: y[0],
            p_max_angle_rad: p_max_angle_rad.map(|a| a.rem_euclid(std::f64::consts::TAU)),
            friction_torque_n_m: y[1],
            power_loss_w: y[2],
            side_flow_m3_s: y[3],
            supply_flow_m3_s: y[4],
            film_volume_m3,
            cavitated_area_fraction,
            stiffness_n_m,
            damping_n_s_m,
        })
    }
}
