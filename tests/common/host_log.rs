//! Captures what reaches the `log` crate: the `fmi` importer forwards every FMU log message
//! there, with the instance name as the target (and fmi2Discard at trace level).

use std::sync::{Mutex, OnceLock};

/// One log record: level, target (the instance name for FMU messages), text.
pub type Entry = (log::Level, String, String);

struct Capture(Mutex<Vec<Entry>>);

impl log::Log for Capture {
    fn enabled(&self, _: &log::Metadata) -> bool {
        true
    }
    fn log(&self, record: &log::Record) {
        let entry = (
            record.level(),
            record.target().to_owned(),
            record.args().to_string(),
        );
        self.0.lock().unwrap_or_else(|e| e.into_inner()).push(entry);
    }
    fn flush(&self) {}
}

fn capture() -> &'static Capture {
    static CAPTURE: OnceLock<&'static Capture> = OnceLock::new();
    CAPTURE.get_or_init(|| {
        let capture: &'static Capture = Box::leak(Box::new(Capture(Mutex::new(Vec::new()))));
        log::set_logger(capture).expect("the only logger of this test binary");
        log::set_max_level(log::LevelFilter::Trace);
        capture
    })
}

/// Starts capturing (idempotent); call before the FMUs are instantiated.
pub fn install() {
    capture();
}

/// Everything logged so far under `target`.
pub fn records_of(target: &str) -> Vec<Entry> {
    let records = capture().0.lock().unwrap_or_else(|e| e.into_inner());
    records.iter().filter(|r| r.1 == target).cloned().collect()
}
