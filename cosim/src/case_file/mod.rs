//! The case file: one TOML file describing a whole run, with the FMUs' own variable names as
//! keys (docs/cases.md).
//!
//! Reading goes text → [`toml::Table`] → overrides (`--set table.key=value`) → key check with
//! a did-you-mean → typed [`CaseFile`] (each type error names its key) → range checks →
//! [`Case`]. Every check runs before anything is simulated.

mod check;
mod convert;
mod schema;
mod template;

use std::path::Path;

pub use check::CaseError;
pub use schema::*;
pub use template::paper_case_text;

use crate::study::Case;

/// Reads `path`, applies `overrides` (`table.key=value`, in order) and validates everything.
pub fn load(path: &Path, overrides: &[String]) -> Result<(CaseFile, Case), CaseError> {
    let text = std::fs::read_to_string(path).map_err(|e| CaseError::Read {
        path: path.to_path_buf(),
        reason: e.to_string(),
    })?;
    parse(&text, overrides)
}

/// [`load`] on the file's text.
pub fn parse(text: &str, overrides: &[String]) -> Result<(CaseFile, Case), CaseError> {
    let mut table: toml::Table = text
        .parse()
        .map_err(|e: toml::de::Error| CaseError::Syntax(check::one_line(&e.to_string())))?;
    for assignment in overrides {
        check::apply_override(&mut table, assignment)?;
    }
    let file = check::typed(table)?;
    let case = file.to_case()?;
    Ok((file, case))
}

/// The file as TOML text (every key given is written; absent ones keep the FMU defaults).
pub fn to_toml(file: &CaseFile) -> String {
    toml::to_string(file).expect("a case file is plain tables of numbers, strings and lists")
}
