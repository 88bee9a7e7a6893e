//! The FMI 2.0 logger callback for importers written in Rust.
//!
//! `fmi2CallbackLogger` is C-variadic (printf-style), which stable Rust cannot define, so the
//! callback is C (`c/logger.c`): it formats each message and calls the [`Sink`] at the head of
//! the component environment. An importer makes its environment a `#[repr(C)]` struct whose
//! first field is a [`Target`], passes a pointer to it as `componentEnvironment` and
//! [`logger`] as `logger`; a NULL environment drops the messages.

use std::ffi::{c_char, c_int, c_void};

use fmi_sys::fmi2CallbackLogger;

/// Receives one message, formatted: the component environment it came with, the instance name,
/// the status and the category as the FMU passed them (NUL-terminated or NULL) and the text
/// (NUL-terminated; empty when the FMU passed no message). All are valid during the call only.
pub type Sink = extern "C" fn(
    component_environment: *mut c_void,
    instance_name: *const c_char,
    status: c_int,
    category: *const c_char,
    formatted: *const c_char,
);

/// The first field of every component environment given with [`logger`] (`struct
/// fmi2_log_target` in `c/logger.c`).
#[repr(C)]
#[derive(Debug, Clone, Copy)]
pub struct Target {
    /// Where the formatted messages go.
    pub sink: Sink,
}

extern "C" {
    fn fmi2_c_logger_ptr() -> *mut c_void;
}

/// The C logger as an `fmi2CallbackLogger`.
pub fn logger() -> fmi2CallbackLogger {
    // SAFETY: the address of `fmi2_c_logger`, a C function whose signature is the FMI logger's
    // with `int` for the `fmi2Status` enum (the same ABI as the transparent newtype).
    unsafe { std::mem::transmute::<*mut c_void, fmi2CallbackLogger>(fmi2_c_logger_ptr()) }
}
