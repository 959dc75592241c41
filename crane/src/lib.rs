//! Physics and control of an underactuated overhead crane, after Lin & Wu (2026),
//! *Robust Trajectory Tracking Control of Underactuated Overhead Cranes via Time
//! Delay Estimation and the Sliding Mode Technique*.
//!
//! Pure Rust, no FFI: everything the two FMUs compute, and the closed-loop reference
//! runner. The paper's experiments and the studies live in the `studies` crate, which
//! uses this one.
//!
//! - [`plant`]: the exact nonlinear crane, disturbances, RK4 integrator;
//! - [`jacobian`]: the exact Jacobian of its right-hand side (states and inputs);
//! - [`rig`]: a real rig's position sensors (resolution, noise) and drive (lag, limits),
//!   and the shipped rig ([`rig::presets`]);
//! - [`trajectory`]: the anti-sway reference trajectory (eq. 23);
//! - [`control`]: the proposed TDE-SMC and the baselines of Wu et al. and Lei et al.,
//!   and the shipped parameter sets ([`control::presets`]);
//! - [`metrics`]: `t_s`, `M_p`, `θ_max`, `E_ss`;
//! - [`runner`]: Gauss–Seidel and Jacobi closed loops;
//! - [`persist`]: the dynamic state as numbers, for an FMU's serialized state.
#![forbid(unsafe_code)]

pub mod control;
mod error;
pub mod jacobian;
pub mod metrics;
pub mod persist;
pub mod plant;
pub mod rig;
pub mod runner;
pub mod trajectory;

pub use error::Error;
