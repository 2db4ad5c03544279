//! Messages to the host's logger callback, filtered by log category.

use std::ffi::CString;

use fmi_sys::fmi2::{fmi2CallbackLogger, fmi2ComponentEnvironment, fmi2Status};
use crate::variable::LOG_CATEGORIES;

/// Index into [`LOG_CATEGORIES`].
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Category {
    Warning = 0,
    Error = 1,
    Calls = 2,
}

#[derive(Clone)]
pub struct Logger {
    callback: fmi2CallbackLogger,
    environment: fmi2ComponentEnvironment,
    instance_name: CString,
    /// Warnings and errors are on until the host says otherwise; call tracing is off.
    enabled: [bool; 3],
}

// SAFETY: the environment pointer is the host's opaque token, only handed back
// to the host's own logger; the FMI standard makes the host responsible for it.
unsafe impl Send for Logger {}

impl Logger {
    pub fn new(callback: fmi2CallbackLogger, environment: fmi2ComponentEnvironment, instance_name: &str) -> Logger {
        Logger { callback, environment, instance_name: c_string(instance_name), enabled: [true, true, false] }
    }

    /// `fmi2SetDebugLogging`, as [`configure`].
    pub fn configure(&mut self, on: bool, categories: &[String]) -> Result<(), String> {
        configure(&mut self.enabled, on, categories)
    }

    #[inline]
    pub fn enabled(&self, category: Category) -> bool {
        self.enabled[category as usize] && self.callback.is_some()
    }

    pub fn log(&self, status: fmi2Status, category: Category, message: &str) {
        let Some(callback) = self.callback else { return };
        if !self.enabled[category as usize] {
            return;
        }
        let category_name = c_string(LOG_CATEGORIES[category as usize].0);
        let message = c_string(message);
        // SAFETY: the host gave this callback for this instance; every string is
        // NUL-terminated and outlives the call, and "%s" makes the message a
        // plain argument, never a format.
        unsafe {
            callback(self.environment, self.instance_name.as_ptr(), status, category_name.as_ptr(), c"%s".as_ptr(), message.as_ptr());
        }
    }
}

/// `SetDebugLogging` of either edition: with no categories, all on or all off;
/// with categories and `on`, exactly those; with categories and not `on`, those off.
/// `enabled` is indexed by [`Category`]; unchanged if a name is unknown.
pub fn configure(enabled: &mut [bool; 3], on: bool, categories: &[String]) -> Result<(), String> {
    if categories.is_empty() {
        *enabled = [on; 3];
        return Ok(());
    }
    let mut next = if on { [false; 3] } else { *enabled };
    for name in categories {
        let i = LOG_CATEGORIES.iter().position(|(c, _)| c == name).ok_or_else(|| {
            let known: Vec<&str> = LOG_CATEGORIES.iter().map(|(c, _)| *c).collect();
            format!("log category '{name}' is unknown: known categories are {}", known.join(", "))
        })?;
        next[i] = on;
    }
    *enabled = next;
    Ok(())
}

/// A C string with any interior NUL replaced, so no message is ever lost.
pub fn c_string(s: &str) -> CString {
    CString::new(s.replace('\0', "\u{FFFD}")).expect("interior NULs were replaced")
}
