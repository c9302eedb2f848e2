//! PLACEHOLDER (replaced by the FVM work): the Finite (FVM) model.

use super::{
    BearingGeometry, FilmCoefficients, FilmError, FilmModel, FilmOutput, FiniteOptions, Kinematics,
};
use serde::{Deserialize, Serialize};

#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct Finite {
    geometry: BearingGeometry,
}

impl Finite {
    pub fn new(geometry: BearingGeometry, _options: FiniteOptions) -> Result<Self, FilmError> {
        geometry.validate()?;
        Ok(Self { geometry })
    }
}

impl FilmModel for Finite {
    fn geometry(&self) -> &BearingGeometry {
        &self.geometry
    }
    fn evaluate(&mut self, _: &Kinematics) -> Result<FilmOutput, FilmError> {
        Err(FilmError::NotConverged {
            solver: "placeholder",
            iterations: 0,
            residual: f64::NAN,
        })
    }
    fn evaluate_linearized(
        &mut self,
        _: &Kinematics,
    ) -> Result<(FilmOutput, FilmCoefficients), FilmError> {
        Err(FilmError::NotConverged {
            solver: "placeholder",
            iterations: 0,
            residual: f64::NAN,
        })
    }
}
