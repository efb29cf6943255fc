//! The importer's logger: the standard categories of FMI 2.0, which of them an instance
//! has enabled, and the `Log` a model call writes to.

use crate::ffi::*;
use std::ffi::{CStr, CString};
use std::fmt;

/// The standard log categories of FMI 2.0 (section 2.2.4), in the model description's order.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Category {
    Events,
    Warning,
    Discard,
    Error,
    Fatal,
    Pending,
    All,
}

/// Category, name and description; the model describes its own events.
pub(crate) const CATEGORIES: [(Category, &CStr, &str); 7] = [
    (Category::Events, c"logEvents", ""),
    (Category::Warning, c"logStatusWarning", "Log messages with status fmi2Warning"),
    (Category::Discard, c"logStatusDiscard", "Log messages with status fmi2Discard"),
    (Category::Error, c"logStatusError", "Log messages with status fmi2Error"),
    (Category::Fatal, c"logStatusFatal", "Log messages with status fmi2Fatal"),
    (Category::Pending, c"logStatusPending", "Log messages with status fmi2Pending"),
    (Category::All, c"logAll", "Log all messages"),
];

/// The importer's logger with this instance's name and enabled categories.
pub(crate) struct Emitter {
    name: CString,
    callbacks: fmi2CallbackFunctions,
    /// Enabled categories, indexed as CATEGORIES.
    enabled: [bool; 7],
}

impl Emitter {
    /// Without debug logging (`logging_on` false) every non-OK status is still reported.
    pub fn new(name: CString, callbacks: fmi2CallbackFunctions, logging_on: bool) -> Emitter {
        let mut enabled = [true; 7];
        if !logging_on {
            enabled[Category::Events as usize] = false;
            enabled[Category::All as usize] = false;
        }
        Emitter { name, callbacks, enabled }
    }

    /// fmi2SetDebugLogging: the named categories, or all if none is named, on or off.
    pub fn enable(&mut self, on: bool, categories: &[&str]) -> Result<(), String> {
        if categories.is_empty() {
            self.enabled = [on; 7];
        }
        for name in categories {
            let i = CATEGORIES
                .iter()
                .position(|(_, c, _)| c.to_str() == Ok(*name))
                .ok_or_else(|| format!("unknown log category '{name}'"))?;
            self.enabled[i] = on;
        }
        Ok(())
    }

    fn status(category: Category) -> fmi2Status {
        match category {
            Category::Events | Category::All => fmi2OK,
            Category::Warning => fmi2Warning,
            Category::Discard => fmi2Discard,
            Category::Error => fmi2Error,
            Category::Fatal => fmi2Fatal,
            Category::Pending => fmi2Pending,
        }
    }

    /// Errors and fatal errors always go out: they are the only account of why a call failed.
    fn on(&self, category: Category) -> bool {
        self.callbacks.logger.is_some()
            && (self.enabled[category as usize]
                || self.enabled[Category::All as usize]
                || Self::status(category) >= fmi2Error)
    }

    /// Passes a message to the importer's logger; it is formatted only if its category is on.
    pub fn emit(&self, category: Category, message: fmt::Arguments) {
        let Some(logger) = self.callbacks.logger.filter(|_| self.on(category)) else { return };
        let text = CString::new(message.to_string().replace('\0', " ")).unwrap_or_default();
        let name = CATEGORIES[category as usize].1;
        // SAFETY: the importer supplied the logger with this environment; "%s" with one
        // NUL-terminated string argument matches the variadic call it expects, and every
        // pointer passed lives until the call returns.
        unsafe {
            logger(
                self.callbacks.componentEnvironment,
                self.name.as_ptr(),
                Self::status(category),
                name.as_ptr(),
                c"%s".as_ptr(),
                text.as_ptr(),
            )
        };
    }
}

/// What a model logs during a call, passed straight to the importer.
pub struct Log<'a> {
    emitter: &'a Emitter,
    warned: bool,
}

impl<'a> Log<'a> {
    pub(crate) fn new(emitter: &'a Emitter) -> Log<'a> {
        Log { emitter, warned: false }
    }
    /// The model warned: its call returns fmi2Warning.
    pub(crate) fn warned(&self) -> bool {
        self.warned
    }
    /// An event worth knowing (logEvents, status OK); formatted only if logEvents is on.
    pub fn event(&mut self, message: fmt::Arguments) {
        self.emitter.emit(Category::Events, message);
    }
    /// Something the user should look at; the call returns fmi2Warning.
    pub fn warning(&mut self, message: fmt::Arguments) {
        self.warned = true;
        self.emitter.emit(Category::Warning, message);
    }
}
