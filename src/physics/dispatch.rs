//! [`Film`]: the closed set of film models, one chosen at run time from a [`FilmSpec`] and
//! every call dispatched to it.

use super::{
    BearingGeometry, Dynamic, FilmCoefficients, FilmError, FilmModel, FilmOutput, FilmSpec, Finite,
    Gumbel, Kinematics, Sommerfeld,
};
use serde::{Deserialize, Serialize};

/// One film model of any kind. An enum rather than a trait object so that a model, with its
/// warm start, can be cloned and serialised (FMU state save/restore).
#[derive(Debug, Clone, Serialize, Deserialize)]
pub enum Film {
    Sommerfeld(Sommerfeld),
    Gumbel(Gumbel),
    Dynamic(Dynamic),
    Finite(Finite),
}

impl Film {
    /// Builds the model `spec` names for `geometry`, rejecting bad parameters.
    pub fn new(geometry: BearingGeometry, spec: &FilmSpec) -> Result<Self, FilmError> {
        Ok(match *spec {
            FilmSpec::Sommerfeld => Film::Sommerfeld(Sommerfeld::new(geometry)?),
            FilmSpec::Gumbel => Film::Gumbel(Gumbel::new(geometry)?),
            FilmSpec::Dynamic { quadrature } => Film::Dynamic(Dynamic::new(geometry, quadrature)?),
            FilmSpec::Finite(options) => Film::Finite(Finite::new(geometry, options)?),
        })
    }

    /// Whether `self` is the model `other` is, warm starts aside: what an FMU checks a
    /// deserialized film against (the one its parameters build).
    pub fn same_model(&self, other: &Film) -> bool {
        match (self, other) {
            (Film::Sommerfeld(a), Film::Sommerfeld(b)) => a.geometry() == b.geometry(),
            (Film::Gumbel(a), Film::Gumbel(b)) => a.geometry() == b.geometry(),
            (Film::Dynamic(a), Film::Dynamic(b)) => a.same_model(b),
            (Film::Finite(a), Film::Finite(b)) => {
                a.geometry() == b.geometry() && a.options() == b.options()
            }
            _ => false,
        }
    }

    /// See [`Finite::under_resolved_peak`]; None for the closed-form models.
    pub fn under_resolved_peak(&self, eps: f64) -> Option<super::UnderResolvedPeak> {
        match self {
            Film::Finite(m) => m.under_resolved_peak(eps),
            _ => None,
        }
    }

    fn inner(&mut self) -> &mut dyn FilmModel {
        match self {
            Film::Sommerfeld(m) => m,
            Film::Gumbel(m) => m,
            Film::Dynamic(m) => m,
            Film::Finite(m) => m,
        }
    }
}

impl FilmModel for Film {
    fn geometry(&self) -> &BearingGeometry {
        match self {
            Film::Sommerfeld(m) => m.geometry(),
            Film::Gumbel(m) => m.geometry(),
            Film::Dynamic(m) => m.geometry(),
            Film::Finite(m) => m.geometry(),
        }
    }

    fn evaluate(&mut self, kinematics: &Kinematics) -> Result<FilmOutput, FilmError> {
        self.inner().evaluate(kinematics)
    }

    fn evaluate_linearized(
        &mut self,
        kinematics: &Kinematics,
    ) -> Result<(FilmOutput, FilmCoefficients), FilmError> {
        self.inner().evaluate_linearized(kinematics)
    }

    fn has_film_state(&self) -> bool {
        match self {
            Film::Finite(m) => m.has_film_state(),
            _ => false,
        }
    }

    fn advance(&mut self, kinematics: &Kinematics, step_s: f64) -> Result<(), FilmError> {
        self.inner().advance(kinematics, step_s)
    }
}
