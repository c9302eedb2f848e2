//! Every check of a case file, in the order it is read: syntax, overrides, keys (with a
//! did-you-mean), types, then ranges and combinations. Each error is one line naming the key,
//! the value and what is accepted.

use std::path::PathBuf;

use serde_aux::serde_introspection::serde_introspect;

use super::schema::{BearingTable, CaseFile, MechanismTable, RunTable};

/// Why a case file cannot run.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum CaseError {
    #[error("cannot read the case file {path}: {reason}")]
    Read { path: PathBuf, reason: String },
    #[error("the case file is not valid TOML: {0}")]
    Syntax(String),
    #[error("--set {assignment}: {reason}")]
    Override { assignment: String, reason: String },
    #[error("unknown key {key}{}; accepted: {accepted}", suggestion.as_ref().map_or(String::new(), |s| format!(" (did you mean {s}?)")))]
    UnknownKey {
        key: String,
        suggestion: Option<String>,
        accepted: String,
    },
    #[error("{key}: {reason}")]
    Type { key: String, reason: String },
    #[error("{key} = {value}: {accepted}")]
    Range {
        key: String,
        value: String,
        accepted: String,
    },
    #[error("{0}")]
    Combination(String),
}

impl CaseError {
    pub(super) fn range(key: &str, value: impl ToString, accepted: impl ToString) -> Self {
        CaseError::Range {
            key: key.to_string(),
            value: value.to_string(),
            accepted: accepted.to_string(),
        }
    }
}

/// A multi-line parser message as one line.
pub(super) fn one_line(message: &str) -> String {
    message
        .lines()
        .map(str::trim)
        .filter(|l| !l.is_empty() && !l.chars().all(|c| matches!(c, '|' | '^' | ' ')))
        .collect::<Vec<_>>()
        .join("; ")
}

/// The tables and, for each, its keys (from the serde definitions, so they cannot drift).
fn tables() -> [(&'static str, &'static [&'static str]); 3] {
    [
        ("bearing", serde_introspect::<BearingTable>()),
        ("mechanism", serde_introspect::<MechanismTable>()),
        ("run", serde_introspect::<RunTable>()),
    ]
}

/// Applies `table.key=value`; the value is read as TOML (`20e-6`, `"finite"`, `["K", "C"]`),
/// or as a plain string when it is not TOML (`finite`). Setting `run.revolutions` removes
/// `run.end_time` and the other way round.
pub(super) fn apply_override(table: &mut toml::Table, assignment: &str) -> Result<(), CaseError> {
    let fail = |reason: &str| CaseError::Override {
        assignment: assignment.to_string(),
        reason: reason.to_string(),
    };
    let (path, text) = assignment
        .split_once('=')
        .ok_or_else(|| fail("expected TABLE.KEY=VALUE, e.g. bearing.c=10e-6"))?;
    let (name, key) = path.trim().split_once('.').ok_or_else(|| {
        fail("expected TABLE.KEY=VALUE with TABLE one of bearing, mechanism, run")
    })?;
    let text = text.trim();
    let value = format!("value = {text}")
        .parse::<toml::Table>()
        .ok()
        .and_then(|mut t| t.remove("value"))
        .unwrap_or_else(|| toml::Value::String(text.to_string()));
    let entry = table
        .entry(name.to_string())
        .or_insert_with(|| toml::Value::Table(toml::Table::new()));
    let toml::Value::Table(inner) = entry else {
        return Err(fail(&format!("{name} is not a table in the case file")));
    };
    // The run's length is given one way: an override of one replaces the other.
    match (name, key) {
        ("run", "revolutions") => inner.remove("end_time"),
        ("run", "end_time") => inner.remove("revolutions"),
        _ => None,
    };
    inner.insert(key.to_string(), value);
    Ok(())
}

/// The closest accepted key to an unknown one, searched in every table.
fn suggestion(table: &str, key: &str) -> Option<String> {
    if table == "mechanism" && key == "clearance" {
        return Some(
            "bearing.c (the SliderCrank's clearance is the bearing's c, given once)".into(),
        );
    }
    // Words people write for the FMU's short names.
    const ALIASES: [(&str, &str, &str); 8] = [
        ("diameter", "bearing", "D"),
        ("length", "bearing", "L"),
        ("clearance", "bearing", "c"),
        ("viscosity", "bearing", "mu"),
        ("crank_speed", "mechanism", "crank_speed_0"),
        ("speed", "mechanism", "crank_speed_0"),
        ("gravity", "mechanism", "gravity_direction"),
        ("samples", "run", "samples_per_revolution"),
    ];
    let lower = key.to_lowercase();
    let mut best: Option<(f64, String)> = None;
    for (alias, name, candidate) in ALIASES {
        let score = strsim::jaro_winkler(&lower, alias);
        if score >= 0.85 && best.as_ref().is_none_or(|(s, _)| score > *s) {
            best = Some((score, format!("{name}.{candidate}")));
        }
    }
    for (name, keys) in tables() {
        for candidate in keys {
            let score = if candidate.eq_ignore_ascii_case(key) {
                1.0
            } else {
                strsim::jaro_winkler(&lower, &candidate.to_lowercase())
            };
            // Same-table candidates win ties.
            let score = score + if name == table { 1e-3 } else { 0.0 };
            if score >= 0.8 && best.as_ref().is_none_or(|(s, _)| score > *s) {
                best = Some((score, format!("{name}.{candidate}")));
            }
        }
    }
    best.map(|(_, key)| key)
}

/// Refuses unknown tables and keys, then reads the typed file; a type error names its key.
pub(super) fn typed(table: toml::Table) -> Result<CaseFile, CaseError> {
    let known = tables();
    for (name, value) in &table {
        let Some((_, keys)) = known.iter().find(|(n, _)| n == name) else {
            return Err(CaseError::UnknownKey {
                key: format!("[{name}]"),
                suggestion: known
                    .iter()
                    .find(|(n, _)| strsim::jaro_winkler(n, name) >= 0.8)
                    .map(|(n, _)| format!("[{n}]")),
                accepted: "the tables [bearing], [mechanism] and [run]".into(),
            });
        };
        let toml::Value::Table(inner) = value else {
            return Err(CaseError::Type {
                key: name.clone(),
                reason: format!("must be a table [{name}], found a {}", value.type_str()),
            });
        };
        for key in inner.keys() {
            if !keys.contains(&key.as_str()) {
                return Err(CaseError::UnknownKey {
                    key: format!("{name}.{key}"),
                    suggestion: suggestion(name, key),
                    accepted: format!("{name}.{{{}}}", keys.join(", ")),
                });
            }
        }
    }
    serde_path_to_error::deserialize(toml::Value::Table(table)).map_err(|e| {
        let key = e.path().to_string();
        let message = one_line(&e.into_inner().to_string());
        // The parser repeats the key at the end; it leads the message already.
        let message = match message.rfind("; in `") {
            Some(at) => message[..at].to_string(),
            None => message,
        };
        let reason = message
            .replace("expected f64", "expected a number")
            .replace("expected i64", "expected a whole number");
        CaseError::Type { key, reason }
    })
}
