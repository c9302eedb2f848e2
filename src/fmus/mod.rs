//! The FMUs this crate exports, each a thin [`CoSimModel`](crate::fmi2::CoSimModel)
//! declaration over the physics, and the registry fmi2Instantiate searches by GUID.

mod declare;
pub mod journal_bearing;
pub mod slider_crank;

use crate::fmi2::{ModelEntry, ModelInfo};

pub use journal_bearing::JournalBearing;
pub use slider_crank::SliderCrank;

/// Every FMU served by this library (constant: no global mutable state).
pub const REGISTRY: &[ModelEntry] = &[
    ModelEntry::of::<JournalBearing>(),
    ModelEntry::of::<SliderCrank>(),
];

/// The registered model with `model_identifier`.
pub fn find_by_identifier(model_identifier: &str) -> Option<&'static ModelInfo> {
    REGISTRY
        .iter()
        .map(|entry| entry.info)
        .find(|info| info.model_identifier == model_identifier)
}
