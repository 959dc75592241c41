//! The studies of the crane library (`crane`): what the paper did and what we measured
//! beyond it. The library holds the physics, the control laws and the shipped parameter
//! sets; this crate runs them.
//!
//! - [`paper`]: the paper's experiments (§6): load cases, methods with their published
//!   gains, the published Tables 1 and 2, and one run of a case and a method;
//! - [`reproduction`]: the study that writes `docs/reproduction.md`;
//! - [`deployment`]: the study of the controllers on a rig (`docs/deployment.md`).
//!
//! Each has a thin front in `src/bin/`: `reproduce`, `deployment`, and `reference` (the
//! reference runs that `scripts/run-cases.sh` compares the FMUs with).
#![forbid(unsafe_code)]

pub mod deployment;
pub mod paper;
pub mod reproduction;
