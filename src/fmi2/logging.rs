//! Logging through the importer's fmi2CallbackLogger, filtered per category.
#![forbid(unsafe_code)]

use fmi_sys::fmi2::{
    fmi2CallbackLogger, fmi2ComponentEnvironment, fmi2Status, fmi2Status_fmi2Discard,
    fmi2Status_fmi2Error, fmi2Status_fmi2Fatal, fmi2Status_fmi2OK, fmi2Status_fmi2Warning,
};
use std::ffi::CString;

/// A log category declared in every modelDescription.xml (`<LogCategories>`).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Category {
    Events,
    StatusWarning,
    StatusDiscard,
    StatusError,
    StatusFatal,
    All,
}

impl Category {
    pub const ALL: [Category; 6] = [
        Category::Events,
        Category::StatusWarning,
        Category::StatusDiscard,
        Category::StatusError,
        Category::StatusFatal,
        Category::All,
    ];

    pub fn name(self) -> &'static str {
        self.c_name().to_str().unwrap_or("logAll")
    }

    /// NUL-terminated name: the logger gets a pointer to static storage, never NULL.
    pub fn c_name(self) -> &'static std::ffi::CStr {
        match self {
            Category::Events => c"logEvents",
            Category::StatusWarning => c"logStatusWarning",
            Category::StatusDiscard => c"logStatusDiscard",
            Category::StatusError => c"logStatusError",
            Category::StatusFatal => c"logStatusFatal",
            Category::All => c"logAll",
        }
    }

    pub fn description(self) -> &'static str {
        match self {
            Category::Events => {
                "Life-cycle events: instantiation, initialization, reset, state save/restore"
            }
            Category::StatusWarning => "Messages of calls that return fmi2Warning",
            Category::StatusDiscard => {
                "Messages of calls that return fmi2Discard (e.g. film collapse in fmi2DoStep)"
            }
            Category::StatusError => {
                "Messages of calls that return fmi2Error (wrong state, bad argument, bad parameter)"
            }
            Category::StatusFatal => "Messages of calls that return fmi2Fatal (internal failure)",
            Category::All => "Switches every category on or off (fmi2SetDebugLogging)",
        }
    }

    pub fn from_name(name: &str) -> Option<Self> {
        Self::ALL.into_iter().find(|c| c.name() == name)
    }

    fn index(self) -> usize {
        self as usize
    }
}

/// Severity of a message, mapped to the fmi2Status passed to the logger.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Level {
    Info,
    Warning,
    Discard,
    Error,
    Fatal,
}

impl Level {
    pub fn category(self) -> Category {
        match self {
            Level::Info => Category::Events,
            Level::Warning => Category::StatusWarning,
            Level::Discard => Category::StatusDiscard,
            Level::Error => Category::StatusError,
            Level::Fatal => Category::StatusFatal,
        }
    }

    fn status(self) -> fmi2Status {
        match self {
            Level::Info => fmi2Status_fmi2OK,
            Level::Warning => fmi2Status_fmi2Warning,
            Level::Discard => fmi2Status_fmi2Discard,
            Level::Error => fmi2Status_fmi2Error,
            Level::Fatal => fmi2Status_fmi2Fatal,
        }
    }
}

/// The importer's logger plus this instance's per-category switches.
pub struct Logger {
    callback: fmi2CallbackLogger,
    environment: fmi2ComponentEnvironment,
    instance_name: CString,
    enabled: [bool; Category::ALL.len()],
}

impl Logger {
    /// Messages that accompany a non-OK status are on by default, so a master that never calls
    /// fmi2SetDebugLogging still learns why a call failed; `logging_on` adds the event chatter.
    pub fn new(
        callback: fmi2CallbackLogger,
        environment: fmi2ComponentEnvironment,
        instance_name: CString,
        logging_on: bool,
    ) -> Self {
        let mut logger = Self {
            callback,
            environment,
            instance_name,
            enabled: [false; Category::ALL.len()],
        };
        for category in Category::ALL {
            let status_category = !matches!(category, Category::Events | Category::All);
            logger.enabled[category.index()] = logging_on || status_category;
        }
        logger
    }

    /// fmi2SetDebugLogging: no categories, or `logAll`, switches every category; otherwise
    /// only the named ones, so a later call can still silence one category.
    pub fn set(&mut self, on: bool, categories: &[Category]) {
        if categories.is_empty() || categories.contains(&Category::All) {
            self.enabled = [on; Category::ALL.len()];
        }
        for &category in categories {
            self.enabled[category.index()] = on;
        }
    }

    pub fn is_enabled(&self, category: Category) -> bool {
        self.enabled[category.index()]
    }

    pub fn instance_name(&self) -> &str {
        self.instance_name.to_str().unwrap_or("?")
    }

    pub fn log(&self, level: Level, message: &str) {
        let category = level.category();
        if !self.is_enabled(category) {
            return;
        }
        if self.callback.is_none() {
            return;
        }
        // Interior NULs would truncate the message; replace them rather than drop it.
        let message = CString::new(message.replace('\0', "\\0")).unwrap_or_default();
        super::abi::logger::call_logger(
            self.callback,
            self.environment,
            &self.instance_name,
            level.status(),
            category.c_name(),
            &message,
        );
    }
}
