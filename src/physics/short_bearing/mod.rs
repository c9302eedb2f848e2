//! PLACEHOLDER (replaced by the short-bearing work): Sommerfeld, Gümbel and Dynamic models.

use super::{
    BearingGeometry, FilmCoefficients, FilmError, FilmModel, FilmOutput, Kinematics, Quadrature,
};
use serde::{Deserialize, Serialize};

macro_rules! placeholder {
    ($name:ident) => {
        #[derive(Debug, Clone, Serialize, Deserialize)]
        pub struct $name {
            geometry: BearingGeometry,
        }
        impl FilmModel for $name {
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
    };
}
placeholder!(Sommerfeld);
placeholder!(Gumbel);
placeholder!(Dynamic);

impl Sommerfeld {
    pub fn new(geometry: BearingGeometry) -> Result<Self, FilmError> {
        geometry.validate()?;
        Ok(Self { geometry })
    }
}
impl Gumbel {
    pub fn new(geometry: BearingGeometry) -> Result<Self, FilmError> {
        geometry.validate()?;
        Ok(Self { geometry })
    }
}
impl Dynamic {
    pub fn new(geometry: BearingGeometry, _quadrature: Quadrature) -> Result<Self, FilmError> {
        geometry.validate()?;
        Ok(Self { geometry })
    }
}
