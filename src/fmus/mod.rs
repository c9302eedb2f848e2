//! The FMUs this crate exports, each a thin [`CoSimModel`](crate::fmi2::CoSimModel)
//! declaration over the physics, and the registry fmi2Instantiate searches by GUID.

pub mod journal_bearing;

use crate::fmi2::{ModelEntry, ModelInfo};

pub use journal_bearing::JournalBearing;

/// Every FMU served by this library (constant: no global mutable state).
pub const REGISTRY: &[ModelEntry] = &[ModelEntry::of::<JournalBearing>()];

/// The registered model with `model_identifier`.
pub fn find_by_identifier(model_identifier: &str) -> Option<&'static ModelInfo> {
    REGISTRY
        .iter()
        .map(|entry| entry.info)
        .find(|info| info.model_identifier == model_identifier)
}
