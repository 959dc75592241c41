//! What the black-box tests share, over the native master (`master`: also its FMI 3.0
//! and Model Exchange closed loops) and the `fmi` importer: a raw host on the importer's
//! C bindings (`host`, for NULLs, wrong states and stale pointers) with a capture of what
//! the FMUs log, the standards' state tables (`standard`) and the seeded fuzzers of both
//! standards (`fuzz`, `fuzz3`).

pub mod fuzz;
pub mod fuzz3;
pub mod host;
pub mod standard;
