//! Gümbel: the short-bearing pressure kept over the fixed half ψ ∈ [0, π] from the maximum to
//! the minimum film, whatever its sign (docs/theory.md section 2.2, model 2; paper Eqs. 10–11).

use super::integrals::JIntegrals;
use super::kinematics::{force_scale, sqrt_one_minus_sq, Frame};
use super::linearize::GenericForce;
use super::outputs::{gumbel_zone, Zone};
use super::Scalar;
use crate::physics::{BearingGeometry, FilmError};
use serde::{Deserialize, Serialize};
use std::f64::consts::PI;

/// Half-Sommerfeld (Gümbel) short bearing. θ1 = max film (ψ = 0), θ2 = min film (ψ = π);
/// p_max is the largest positive pressure inside that zone (0 if there is none).
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct Gumbel {
    geometry: BearingGeometry,
}

impl Gumbel {
    pub fn new(geometry: BearingGeometry) -> Result<Self, FilmError> {
        geometry.validate()?;
        Ok(Self { geometry })
    }
}

/// J over ψ ∈ [0, π]: J02 = π(1 + 2ε²)/(2s⁵), J11 = −2ε/s⁴, J20 = π/(2s³).
pub(crate) fn fixed_half_integrals<T: Scalar>(eps: T) -> JIntegrals<T> {
    let s = sqrt_one_minus_sq(eps);
    let s2 = s * s;
    let s4 = s2 * s2;
    JIntegrals {
        j02: (eps * eps * 2.0 + 1.0) * (0.5 * PI) / (s4 * s),
        j11: -eps * 2.0 / s4,
        j20: (s2 * s * 2.0).recip() * PI,
    }
}

impl GenericForce for Gumbel {
    const USES_LINE_OF_CENTRES: bool = true;

    fn clearance_m(&self) -> f64 {
        self.geometry.clearance_m
    }

    fn force<T: Scalar>(&self, e: [T; 2], v: [T; 2], omega: T) -> [T; 2] {
        let frame = Frame::new(&self.geometry, e, v, omega);
        let (f_r, f_t) =
            fixed_half_integrals(frame.eps).forces(force_scale(&self.geometry), frame.a, frame.b);
        frame.cartesian(f_r, f_t)
    }
}

impl super::ShortBearing for Gumbel {
    fn geometry(&self) -> &BearingGeometry {
        &self.geometry
    }

    /// Only the fixed half ψ ∈ [0, π] carries pressure (the paper's definition).
    fn cavitated_area_fraction(&self) -> f64 {
        0.5
    }

    fn zone(&self, frame: &Frame<f64>) -> Zone {
        gumbel_zone(frame)
    }
}
