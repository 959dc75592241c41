//! What the black-box tests share, over the native master (`master`: also its FMI 3.0
//! and Model Exchange closed loops) and the `fmi` importer: a raw host on the importer's
//! C bindings (`host`, for NULLs, wrong states and stale pointers) with a capture of what
//! the FMUs log, the standards' state tables (`standard`) and the seeded fuzzer, generic
//! over both standards (`fuzz`).

pub mod fuzz;
pub mod host;
pub mod standard;
