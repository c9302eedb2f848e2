//! The error both FMUs give for a bad parameter: typed, and naming the FMU variable (the name
//! the user set in their tool), not a symbol of the equations.

use thiserror::Error;

#[derive(Debug, Clone, PartialEq, Error)]
#[error("parameter {variable} = {value} is invalid: {reason}")]
pub struct ParameterError {
    /// The variable's name in modelDescription.xml.
    pub variable: &'static str,
    /// The value as set (a number or an enumeration value).
    pub value: String,
    pub reason: String,
}

impl ParameterError {
    pub fn new(variable: &'static str, value: impl ToString, reason: impl Into<String>) -> Self {
        Self {
            variable,
            value: value.to_string(),
            reason: reason.into(),
        }
    }
}
