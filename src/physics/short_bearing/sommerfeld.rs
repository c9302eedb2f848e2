//! Sommerfeld: the short-bearing pressure kept over the full circle, negative part included
//! (docs/theory.md section 2.2, model 1; paper Eqs. 8–9).

use super::kinematics::{force_scale, Frame};
use super::linearize::GenericForce;
use super::outputs::{positive_zone, Zone};
use super::Scalar;
use crate::physics::{BearingGeometry, FilmError};
use serde::{Deserialize, Serialize};
use std::f64::consts::PI;

/// Full-film (Sommerfeld) short bearing. θ1 = θ2 = the maximum film thickness (full circle);
/// p_max is the largest pressure of the field (on its positive half).
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct Sommerfeld {
    geometry: BearingGeometry,
}

impl Sommerfeld {
    pub fn new(geometry: BearingGeometry) -> Result<Self, FilmError> {
        geometry.validate()?;
        Ok(Self { geometry })
    }
}

impl GenericForce for Sommerfeld {
    const USES_LINE_OF_CENTRES: bool = false;

    fn clearance_m(&self) -> f64 {
        self.geometry.clearance_m
    }

    /// F = −k S V with V = (2v − ω J e)/c (J = +90° rotation), the line-of-centres vector
    /// a u + b t, and S = R diag(J02, J20) Rᵀ over the full circle written without the angle φ:
    /// S = m I + (3π / 2s⁵) [[qx² − qy², 2qx qy], [2qx qy, qy² − qx²]], q = e/c,
    /// m = π(2 + ε²)/(2s⁵). Polynomial in e apart from s, hence smooth at e = 0.
    fn force<T: Scalar>(&self, e: [T; 2], v: [T; 2], omega: T) -> [T; 2] {
        let c = self.geometry.clearance_m;
        let k = force_scale(&self.geometry);
        let q = [e[0] / c, e[1] / c];
        let eps2 = q[0] * q[0] + q[1] * q[1];
        let s2 = T::one() - eps2;
        let s5 = s2 * s2 * s2.sqrt();
        let m = (eps2 + 2.0) * (PI * 0.5) / s5;
        let aniso = s5.recip() * (1.5 * PI);
        let exx = (q[0] * q[0] - q[1] * q[1]) * aniso;
        let exy = q[0] * q[1] * 2.0 * aniso;
        let vv = [
            (v[0] * 2.0 + omega * e[1]) / c,
            (v[1] * 2.0 - omega * e[0]) / c,
        ];
        [
            -((m + exx) * vv[0] + exy * vv[1]) * k,
            -(exy * vv[0] + (m - exx) * vv[1]) * k,
        ]
    }
}

impl super::ShortBearing for Sommerfeld {
    fn geometry(&self) -> &BearingGeometry {
        &self.geometry
    }

    /// Full film: the zone is the whole circle, reported from the maximum film thickness.
    /// The full film: no pressure is dropped.
    fn cavitated_area_fraction(&self) -> f64 {
        0.0
    }

    fn zone(&self, frame: &Frame<f64>) -> Zone {
        let mut zone = positive_zone(frame);
        zone.start = (1.0, 0.0);
        zone.end = (1.0, 0.0);
        zone
    }
}
