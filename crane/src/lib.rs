//! Physics and control of an underactuated overhead crane, after Lin & Wu (2026),
//! *Robust Trajectory Tracking Control of Underactuated Overhead Cranes via Time
//! Delay Estimation and the Sliding Mode Technique*.
//!
//! Pure Rust, no FFI: everything the two FMUs compute, plus the closed-loop
//! reference runner and the paper's experiments.
//!
//! - [`plant`]: the exact nonlinear crane, disturbances, RK4 integrator;
//! - [`rig`]: a real rig's position sensors (resolution, noise) and drive (lag, limits);
//! - [`trajectory`]: the anti-sway reference trajectory (eq. 23);
//! - [`control`]: the proposed TDE-SMC and the baselines of Wu et al. and Lei et al.;
//! - [`metrics`]: `t_s`, `M_p`, `θ_max`, `E_ss`;
//! - [`runner`]: Gauss–Seidel and Jacobi closed loops;
//! - [`paper`]: load cases, methods and the published tables;
//! - [`reproduction`]: the study that writes `docs/reproduction.md`;
//! - [`deployment`]: the study of the controllers on a rig (`docs/deployment.md`);
//! - [`persist`]: the dynamic state as numbers, for an FMU's serialized state.
#![forbid(unsafe_code)]

pub mod control;
pub mod deployment;
mod error;
pub mod metrics;
pub mod paper;
pub mod persist;
pub mod plant;
pub mod reproduction;
pub mod rig;
pub mod runner;
pub mod trajectory;

pub use error::Error;
