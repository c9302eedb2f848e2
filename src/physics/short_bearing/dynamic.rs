//! Dynamic (the paper's proposed model, Section 2.3): the short-bearing pressure kept over the
//! half circle where it is positive, ψ ∈ (ψ1, ψ1 + π), ψ1 = atan2(b, a) + π/2.

use super::integrals::{exact_half_circle, positive_zone_start, RectangleRule};
use super::kinematics::{force_scale, Frame};
use super::linearize::GenericForce;
use super::outputs::{positive_zone, Zone};
use super::Scalar;
use crate::physics::{BearingGeometry, FilmError, Quadrature};
use serde::{Deserialize, Serialize};

/// Positive-pressure-zone short bearing. θ1/θ2 bound the positive zone; steady rotation
/// (ε̇ = φ̇ = 0) gives ψ1 = 0, i.e. Gümbel.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct Dynamic {
    geometry: BearingGeometry,
    quadrature: Quadrature,
    /// Precomputed node rotation when `quadrature` is the rectangle rule.
    rule: Option<RectangleRule>,
}

impl Dynamic {
    /// `Quadrature::Exact` uses the closed-form J integrals; `Rectangle { points }` the paper's
    /// rule (paper: 100 points), points ≥ 1.
    pub fn new(geometry: BearingGeometry, quadrature: Quadrature) -> Result<Self, FilmError> {
        geometry.validate()?;
        let rule = match quadrature {
            Quadrature::Exact => None,
            Quadrature::Rectangle { points } if points >= 1 => Some(RectangleRule::new(points)),
            Quadrature::Rectangle { points } => {
                return Err(FilmError::InvalidParameter {
                    name: "points",
                    value: points as f64,
                    reason: "the rectangle rule needs at least 1 point",
                })
            }
        };
        Ok(Self {
            geometry,
            quadrature,
            rule,
        })
    }

    /// Same geometry, quadrature and rectangle rule (see [`crate::physics::Film::same_model`]).
    pub fn same_model(&self, other: &Dynamic) -> bool {
        self.geometry == other.geometry
            && self.quadrature == other.quadrature
            && self.rule == other.rule
    }

    pub fn quadrature(&self) -> Quadrature {
        self.quadrature
    }
}

impl GenericForce for Dynamic {
    const USES_LINE_OF_CENTRES: bool = true;

    fn clearance_m(&self) -> f64 {
        self.geometry.clearance_m
    }

    fn force<T: Scalar>(&self, e: [T; 2], v: [T; 2], omega: T) -> [T; 2] {
        let frame = Frame::new(&self.geometry, e, v, omega);
        let j = match &self.rule {
            None => {
                let (c1, s1) = positive_zone_start(frame.a.re(), frame.b.re());
                exact_half_circle(frame.eps, c1, s1)
            }
            Some(rule) => rule.half_circle(frame.eps, frame.a, frame.b),
        };
        let (f_r, f_t) = j.forces(force_scale(&self.geometry), frame.a, frame.b);
        frame.cartesian(f_r, f_t)
    }
}

impl super::ShortBearing for Dynamic {
    fn geometry(&self) -> &BearingGeometry {
        &self.geometry
    }

    /// The positive zone is half the circle.
    fn cavitated_area_fraction(&self) -> f64 {
        0.5
    }

    fn zone(&self, frame: &Frame<f64>) -> Zone {
        positive_zone(frame)
    }
}
