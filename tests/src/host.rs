//! A raw host: an FMU's C functions as `fmi-sys` binds them (the `fmi` crate's own
//! binding, no wrapper), for tests that must pass what a careless or hostile importer
//! passes — NULLs, wrong states, stale pointers — and a capture of everything the FMUs
//! log through the `fmi` crate's C logger (which forwards to the `log` crate with the
//! instance name as target).

use fmi::fmi2::binding::{self, Fmi2Binding, fmi2Component, fmi2Status};
use fmi::fmi2::import::Fmi2Import;
use fmi::traits::FmiImport;
use std::ffi::CString;
use std::path::Path;
use std::sync::Mutex;

/// `fmi2OK`.
pub const OK: fmi2Status = binding::fmi2Status_fmi2OK;
/// `fmi2Discard`.
pub const DISCARD: fmi2Status = binding::fmi2Status_fmi2Discard;
/// `fmi2Error`.
pub const ERROR: fmi2Status = binding::fmi2Status_fmi2Error;

/// Values a hostile host sends: non-finite, denormal, zero, huge, and angles past ±π.
pub const HOSTILE: [f64; 14] = [
    f64::NAN,
    f64::INFINITY,
    f64::NEG_INFINITY,
    5e-324,
    -2.2e-308,
    0.0,
    1e9,
    -1e9,
    4.0,
    -7.0,
    1e6,
    1e300,
    f64::MAX,
    f64::MIN,
];

/// One loaded FMU library, as a host sees it.
pub struct Host {
    /// The imported FMU (its extracted archive lives as long as this).
    pub fmu: Fmi2Import,
    /// The C functions.
    pub lib: Fmi2Binding,
    /// The callbacks handed to every instance (they must outlive the instances).
    pub callbacks: Box<fmi::fmi2::CallbackFunctions>,
    /// The GUID of the model description.
    pub guid: CString,
}

impl std::fmt::Debug for Host {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Host").field("guid", &self.guid).finish()
    }
}

impl Host {
    /// Loads the packaged FMU `target/fmu/<id>.fmu`.
    pub fn new(id: &str) -> Self {
        Self::load(master::import(id), id)
    }

    /// Loads the test-only `target/fmu-test/fmu_panic.fmu` (see `tests/fmu-panic`).
    pub fn panic_fmu() -> Self {
        let path = master::fmu_dir().join("../fmu-test/fmu_panic.fmu");
        let host = Self::from_path(&path, "fmu_panic");
        master::assert_current(&path, "fmu_panic");
        host
    }

    /// Loads the FMU at `path`.
    pub fn from_path(path: &Path, id: &str) -> Self {
        assert!(
            path.exists(),
            "{} is missing: run scripts/package.sh first",
            path.display()
        );
        Self::load(fmi::import::from_path(path).expect("import"), id)
    }

    fn load(fmu: Fmi2Import, id: &str) -> Self {
        capture_logs();
        let lib = fmu.binding(id).expect("load the library");
        let guid = CString::new(fmu.model_description().guid.clone()).unwrap();
        Self {
            fmu,
            lib,
            callbacks: Box::default(),
            guid,
        }
    }

    /// `fmi2Instantiate` as Co-Simulation with logging on; NULL on refusal.
    pub fn instantiate(&self, name: &str) -> fmi2Component {
        let name = CString::new(name).unwrap();
        // SAFETY: every pointer is valid for the call; the callbacks outlive the instance.
        unsafe {
            self.lib.fmi2Instantiate(
                name.as_ptr(),
                binding::fmi2Type_fmi2CoSimulation,
                self.guid.as_ptr(),
                c"".as_ptr(),
                &*self.callbacks as *const _ as _,
                0,
                1,
            )
        }
    }

    /// Value reference of variable `name`.
    pub fn vr(&self, name: &str) -> u32 {
        master::vr(&self.fmu, name)
    }
}

/// Every message the FMUs logged, as `(instance name, message)`.
static LOG: Mutex<Vec<(String, String)>> = Mutex::new(Vec::new());

struct Capture;

impl log::Log for Capture {
    fn enabled(&self, _: &log::Metadata) -> bool {
        true
    }
    fn log(&self, record: &log::Record) {
        // The fmi crate's C logger logs from its `logger` module; keep only those.
        if record.module_path() == Some("logger") {
            LOG.lock()
                .unwrap_or_else(std::sync::PoisonError::into_inner)
                .push((record.target().to_string(), record.args().to_string()));
        }
    }
    fn flush(&self) {}
}

static CAPTURE: Capture = Capture;

/// Installs the capture (idempotent).
pub fn capture_logs() {
    let _ = log::set_logger(&CAPTURE);
    log::set_max_level(log::LevelFilter::Trace);
}

/// The messages logged by instance `name` so far.
pub fn logged(name: &str) -> Vec<String> {
    LOG.lock()
        .unwrap_or_else(std::sync::PoisonError::into_inner)
        .iter()
        .filter(|(n, _)| n == name)
        .map(|(_, m)| m.clone())
        .collect()
}

/// Forgets what instance `name` logged (long runs reuse names).
pub fn forget_logs(name: &str) {
    LOG.lock()
        .unwrap_or_else(std::sync::PoisonError::into_inner)
        .retain(|(n, _)| n != name);
}
