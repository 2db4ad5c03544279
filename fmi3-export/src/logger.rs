//! Messages to the host's `fmi3LogMessageCallback`, filtered by the log
//! categories both editions declare (`fmi2_export::LOG_CATEGORIES`).

use fmi_sys::fmi3::{fmi3InstanceEnvironment, fmi3LogMessageCallback, fmi3Status};
use fmi2_export::logger::{c_string, configure, Category};
use fmi2_export::LOG_CATEGORIES;

#[derive(Clone)]
pub struct Logger {
    callback: fmi3LogMessageCallback,
    environment: fmi3InstanceEnvironment,
    /// Warnings and errors are on until the host says otherwise; call tracing is off.
    enabled: [bool; 3],
}

// SAFETY: the environment pointer is the host's opaque token, only handed back
// to the host's own callback; the FMI standard makes the host responsible for it.
unsafe impl Send for Logger {}

impl Logger {
    /// `callback` may be NULL (FMI 3.0 allows it): then nothing is logged.
    pub fn new(callback: fmi3LogMessageCallback, environment: fmi3InstanceEnvironment) -> Logger {
        Logger { callback, environment, enabled: [true, true, false] }
    }

    /// `fmi3SetDebugLogging`.
    pub fn configure(&mut self, on: bool, categories: &[String]) -> Result<(), String> {
        configure(&mut self.enabled, on, categories)
    }

    pub fn enabled(&self, category: Category) -> bool {
        self.enabled[category as usize] && self.callback.is_some()
    }

    pub fn log(&self, status: fmi3Status, category: Category, message: &str) {
        let Some(callback) = self.callback else { return };
        if !self.enabled[category as usize] {
            return;
        }
        let category_name = c_string(LOG_CATEGORIES[category as usize].0);
        let message = c_string(message);
        // SAFETY: the host gave this callback for this instance; both strings
        // are NUL-terminated and outlive the call (FMI 3.0 passes the message
        // as text, never as a format).
        unsafe { callback(self.environment, status, category_name.as_ptr(), message.as_ptr()) }
    }
}
