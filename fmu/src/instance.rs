//! What an `fmi2Component` points to: a [`Slave`] with the master's callbacks, its logger and
//! the live-object counters the leak tests read.

use std::ffi::{CStr, CString, c_char};
use std::sync::atomic::{AtomicUsize, Ordering};

use crate::ffi_types::{Fmi2CallbackFunctions, Fmi2Status};
use crate::slave::{SavedState, Slave};

static LIVE_INSTANCES: AtomicUsize = AtomicUsize::new(0);
static LIVE_STATES: AtomicUsize = AtomicUsize::new(0);

/// Instances not yet freed, in this process.
pub fn live_instances() -> usize {
    LIVE_INSTANCES.load(Ordering::SeqCst)
}

/// FMUstates not yet freed, in this process.
pub fn live_states() -> usize {
    LIVE_STATES.load(Ordering::SeqCst)
}

/// An FMUstate: a boxed snapshot, counted while alive.
pub struct FmuState(pub SavedState);

impl FmuState {
    pub fn new(saved: SavedState) -> Self {
        LIVE_STATES.fetch_add(1, Ordering::SeqCst);
        Self(saved)
    }
}

impl Drop for FmuState {
    fn drop(&mut self) {
        LIVE_STATES.fetch_sub(1, Ordering::SeqCst);
    }
}

/// One instance.
pub struct Instance {
    pub name: CString,
    callbacks: Fmi2CallbackFunctions,
    pub logging_on: bool,
    /// Set when a call panicked: only fmi2FreeInstance is served afterwards.
    pub fatal: bool,
    pub slave: Slave,
}

/// printf format of a literal message: `%` doubled, NULs dropped.
pub fn printf_literal(message: &str) -> CString {
    let escaped: String = message
        .chars()
        .filter(|&c| c != '\0')
        .flat_map(|c| (c == '%').then_some('%').into_iter().chain([c]))
        .collect();
    CString::new(escaped).unwrap_or_default()
}

impl Instance {
    /// `callbacks.logger` must be set (fmi2Instantiate checks).
    pub fn new(name: &CStr, callbacks: Fmi2CallbackFunctions, logging_on: bool) -> Self {
        LIVE_INSTANCES.fetch_add(1, Ordering::SeqCst);
        Self {
            name: name.to_owned(),
            callbacks,
            logging_on,
            fatal: false,
            slave: Slave::new(),
        }
    }

    /// Sends `message` to the master's logger.
    pub fn log(&self, status: Fmi2Status, category: &str, message: &str) {
        // SAFETY: the instance's own name.
        unsafe {
            log_with(
                &self.callbacks,
                self.name.as_ptr(),
                status,
                category,
                message,
            )
        };
    }

    /// An event, logged only with loggingOn.
    pub fn event(&self, message: &str) {
        if self.logging_on {
            self.log(Fmi2Status::Ok, "logEvents", message);
        }
    }
}

impl Drop for Instance {
    fn drop(&mut self) {
        LIVE_INSTANCES.fetch_sub(1, Ordering::SeqCst);
    }
}

/// Calls the logger of `callbacks` with `message` as a literal.
///
/// # Safety
/// `name` is NULL or a NUL-terminated string that outlives the call.
pub unsafe fn log_with(
    callbacks: &Fmi2CallbackFunctions,
    name: *const c_char,
    status: Fmi2Status,
    category: &str,
    message: &str,
) {
    let Some(logger) = callbacks.logger else {
        return;
    };
    let category = printf_literal(category);
    let message = printf_literal(message);
    // SAFETY: the master's logger with valid NUL-terminated strings; the message has no
    // unescaped conversion, so the variadic part is never read.
    unsafe {
        logger(
            callbacks.component_environment,
            name,
            status as i32,
            category.as_ptr(),
            message.as_ptr(),
        )
    };
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn percent_signs_are_escaped() {
        assert_eq!(printf_literal("50% %s\0x").to_str().unwrap(), "50%% %%sx");
    }
}
