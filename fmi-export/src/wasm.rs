//! The module side of the source-code FMU (`sources/` in every `.fmu`): what this layer
//! does differently when it is built for `wasm32-unknown-unknown` and translated to C
//! by `wasm2c` (`scripts/build-sources.sh`; the C runtime and the FMI shim that wrap
//! the module are in `modelDescription/sources/` and `modelDescription/src/sources/`).
//!
//! One FMI instance is one module instance with its own linear memory, so the shim
//! knows, for every call into the module, which host instance it serves. Three things
//! cross the module's boundary that a native library reaches directly:
//!
//! - **the logger**: a host's C function pointer means nothing inside the module. The
//!   shim hands the module a non-NULL placeholder where the host gave a logger, and the
//!   module logs through its import `crane.log(status, category, message)`; the shim
//!   forwards each message to the host's logger with the instance's name and
//!   environment (FMI 2.0: with the format `"%s"`);
//! - **panics**: the module is built with `panic = "abort"`, so a panic traps (wasm's
//!   `unreachable`) instead of unwinding to [`crate::ffi::guard`]. The panic hook hands
//!   the message to the shim first (import `crane.panic`); the shim turns the trap into
//!   `…Error` and one log line with the call's name and the message, and the trapped
//!   instance refuses every call but being freed;
//! - **arguments**: the shim copies value arrays, strings and FMU states into a scratch
//!   buffer in the module's memory ([`crane_scratch`]) and the results back out.

use std::ffi::{CStr, c_char};

use crate::ffi::{Logger, Status};

#[link(wasm_import_module = "crane")]
unsafe extern "C" {
    /// The shim's logger: forwards `message` (NUL-terminated, in this module's memory)
    /// to the host's logger of this instance, under `category`.
    #[link_name = "log"]
    fn host_log(status: Status, category: *const c_char, message: *const c_char);
    /// The shim's record of a panic: `message` (NUL-terminated, in this module's memory)
    /// goes into the one log line of the trap that follows.
    #[link_name = "panic"]
    fn host_panic(message: *const c_char);
}

/// The logger of this module instance: every message goes to the shim's import (the
/// instance's name is the shim's). The first one also installs the panic hook.
pub fn logger() -> Logger {
    static ONCE: std::sync::Once = std::sync::Once::new();
    ONCE.call_once(report_panics);
    Logger::new(|_name, status, category, message| emit(status, category, message))
}

fn emit(status: Status, category: &CStr, message: &CStr) {
    // SAFETY: both are NUL-terminated strings in this module's memory, alive for the
    // call; the shim reads them before it returns.
    unsafe { host_log(status, category.as_ptr(), message.as_ptr()) };
}

/// The panic hook of the module: the message to the shim, which logs it with the call's
/// name when the trap that `panic = "abort"` makes lands (as the native guard logs
/// `…: internal error (panic): …`).
fn report_panics() {
    std::panic::set_hook(Box::new(|info| {
        let message = info
            .payload()
            .downcast_ref::<&str>()
            .map(|s| s.to_string())
            .or_else(|| info.payload().downcast_ref::<String>().cloned())
            .unwrap_or_else(|| "unknown panic".into());
        if let Ok(message) = std::ffi::CString::new(message.replace('\0', " ")) {
            // SAFETY: a NUL-terminated string in this module's memory, alive for the call.
            unsafe { host_panic(message.as_ptr()) };
        }
    }));
}

/// The scratch buffer the shim copies a call's arguments into: at least `bytes` bytes,
/// 8-aligned, valid until the next call of this function. It grows to the largest call
/// an importer makes and then stays, so stepping allocates nothing.
#[unsafe(no_mangle)]
pub extern "C" fn crane_scratch(bytes: u32) -> *mut u8 {
    thread_local! {
        static SCRATCH: std::cell::RefCell<Vec<u64>> = const { std::cell::RefCell::new(Vec::new()) };
    }
    SCRATCH.with(|s| {
        let mut s = s.borrow_mut();
        let words = (bytes as usize).div_ceil(8).max(1);
        if s.len() < words {
            s.resize(words, 0);
        }
        s.as_mut_ptr().cast()
    })
}
