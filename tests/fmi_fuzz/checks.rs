//! Expectations and log checks shared by the calls.

use super::*;

/// What fmi2GetDirectionalDerivative must answer for well-formed arrays in a readable phase.
pub(crate) fn directional_expectation(
    which: usize,
    table: &Table,
    snap: &Snap,
    unknowns: &[u32],
    knowns: &[u32],
) -> Allowed {
    let error = Allowed::only(ERROR_STATUS);
    if !table.directional {
        return error;
    }
    let is = |vr: u32, causality| {
        table
            .find(Ty::Real, vr)
            .is_some_and(|v| v.causality == causality)
    };
    if !unknowns.iter().all(|&vr| is(vr, Causality::Output))
        || !knowns.iter().all(|&vr| is(vr, Causality::Input))
    {
        return error;
    }
    debug_assert_eq!(which, BEARING);
    let film = bearing_film(table, snap);
    if film == Film::No {
        return error;
    }
    // Every output/input pair is answered wherever the film exists (docs/fmus.md).
    match film {
        Film::Yes => Allowed::only(OK),
        _ => Allowed::of(&[OK, ERROR_STATUS]),
    }
}

/// A log record must be well-formed, and never report a panic: the layer turns a panic into
/// fmi2Error, but a model that panics has missed a check.
pub(crate) fn check_record(record: &common::raw::Record) -> Check {
    let category = record.category.as_deref().unwrap_or("(NULL)");
    if !CATEGORIES.contains(&category) || record.format != "%s" || record.status > FATAL_STATUS {
        return fail(format!("bad log record {record:?}"));
    }
    if record.message.contains("panicked") || record.message.contains("internal panic") {
        return fail(format!("a panic was caught: {}", record.message));
    }
    Ok(())
}

/// The log since `before`: well-formed, and saying why whenever the status is not OK.
pub(crate) fn check_log(instance: &Instance, before: usize, status: fmi2Status) -> Check {
    let records = instance.records.lock().unwrap();
    let new = &records[before..];
    for record in new {
        check_record(record)?;
    }
    let has = |s: fmi2Status| new.iter().any(|r| r.status == s);
    let needs =
        |category: usize, s: fmi2Status| status == s && instance.logging[category] && !has(s);
    if needs(ERROR, ERROR_STATUS)
        || needs(FATAL, FATAL_STATUS)
        || needs(DISCARD, DISCARD_STATUS)
        || needs(WARNING, WARNING_STATUS)
    {
        return fail(format!(
            "{} without a log message (category switches {:?})",
            status_name(status),
            instance.logging
        ));
    }
    if status != ERROR_STATUS && status != FATAL_STATUS && (has(ERROR_STATUS) || has(FATAL_STATUS))
    {
        return fail(format!(
            "{} but an error was logged: {new:?}",
            status_name(status)
        ));
    }
    Ok(())
}
