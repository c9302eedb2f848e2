//! What a saved Finite model holds (FMU state, serialization), and the checks on restore.

use super::content::FilmContent;
use super::field::LineOfCentres;
use super::Finite;
use crate::physics::{BearingGeometry, FilmError, FilmModel, FiniteOptions};
use serde::{Deserialize, Serialize};

/// What a serialised Finite model holds: inputs and the warm start, not the scratch buffers.
#[derive(Serialize, Deserialize)]
pub(super) struct FiniteState {
    geometry: BearingGeometry,
    options: FiniteOptions,
    pressure_pa: Vec<f64>,
    cavitated: Vec<bool>,
    last: Option<LineOfCentres>,
    /// `MassConserving` only; checked on restore (a damaged content is refused).
    film: Option<FilmContent>,
}

impl TryFrom<FiniteState> for Finite {
    type Error = FilmError;
    fn try_from(state: FiniteState) -> Result<Self, FilmError> {
        let mut model = Finite::new(state.geometry, state.options)?;
        if let Some(film) = &state.film {
            if !model.has_film_state() {
                return Err(FilmError::InvalidState {
                    reason: "a film content for a model without one (cavitation is not \
                             mass_conserving)"
                        .to_string(),
                });
            }
            let layout = model.inner.layout;
            film.check(
                layout.n_theta,
                layout.n_z.div_ceil(2),
                model.geometry.clearance_m,
            )?;
        }
        model.content = state.film;
        // A bad warm start is only a slower first solve: it is dropped, not refused.
        if state.pressure_pa.len() == model.inner.pressure.len()
            && state.cavitated.len() == model.inner.cavitated.len()
            && state.pressure_pa.iter().all(|p| p.is_finite())
        {
            model.inner.pressure = state.pressure_pa;
            model.inner.cavitated = state.cavitated;
            model.last = state.last;
            model.warm = state.last.is_some();
        }
        Ok(model)
    }
}

impl From<Finite> for FiniteState {
    fn from(model: Finite) -> Self {
        Self {
            geometry: model.geometry,
            options: model.options,
            pressure_pa: model.inner.pressure,
            cavitated: model.inner.cavitated,
            last: model.last,
            film: model.content,
        }
    }
}
