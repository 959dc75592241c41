//! What the black-box tests share, over the native master (`master`) and the `fmi`
//! importer: a raw host on the importer's C bindings (`host`, for NULLs, wrong states and
//! stale pointers) with a capture of what the FMUs log, the standards' state tables
//! (`standard`), the seeded fuzzers of both standards (`fuzz`, `fuzz3`), the FMI 3.0 and
//! Model Exchange closed loops (`fmi3`, `model_exchange`) and the C floor of the plant
//! step (`c_floor`).

pub mod c_floor;
pub mod fmi3;
pub mod fuzz;
pub mod fuzz3;
pub mod host;
pub mod model_exchange;
pub mod standard;
