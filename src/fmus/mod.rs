//! The FMUs this crate exports, each a thin [`CoSimModel`](crate::fmi2::CoSimModel)
//! declaration over the physics, and the registry fmi2Instantiate searches by GUID.
#![forbid(unsafe_code)]

mod declare;
mod error;
pub mod journal_bearing;
pub mod slider_crank;

use crate::fmi2::{ModelEntry, ModelInfo};

pub use error::ParameterError;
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

#[cfg(test)]
mod tests {
    use super::REGISTRY;

    #[test]
    fn variable_tables_are_sorted_by_value_reference() {
        // ModelInfo::variable looks value references up by binary search.
        for entry in REGISTRY {
            let variables = entry.info.variables;
            for pair in variables.windows(2) {
                assert!(
                    pair[0].vr < pair[1].vr,
                    "{}: {} (vr {}) must come before {} (vr {})",
                    entry.info.model_identifier,
                    pair[1].name,
                    pair[1].vr,
                    pair[0].name,
                    pair[0].vr
                );
            }
        }
    }
}
