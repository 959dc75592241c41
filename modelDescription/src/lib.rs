//! Host-side tooling, never linked into an FMU: renders `modelDescription.xml` from a
//! model's variable table (quick-xml), the documentation page and icon ([`page`]), and
//! packs the `.fmu` (zip).
//!
//! - One XML per standard ([`render_for`]): FMI 2.0 (`target/fmu/`) and FMI 3.0
//!   (`target/fmu/fmi3/`), from the same table; both validate against the standards'
//!   XSDs ([`validate_schema`]).
//! - GUID / FMI 3.0 `instantiationToken`: [`fmi_export::guid`], the same function the
//!   library calls at instantiation, so XML and binary always agree.
//! - `<ModelExchange>` (for a model with continuous states) and `<CoSimulation>` list only
//!   the capabilities that are true.
//! - A choice (`Type::Choice`) is an `<Integer>` / `<Int32>` with `min="1"`, `max="n"` and
//!   a `declaredType`; the descriptions of both give every code and its meaning (fmpy
//!   shows the variable's). Not `<Enumeration>`: libcosim and Ecos skip those.
//! - Units: SI base units; angles display in degrees (FMI 3.0: through one
//!   `<Float64Type>` per unit).
//! - `<ModelStructure>`: a Co-Simulation-only model's outputs are states of the FMU (no
//!   direct feedthrough), so they give `dependencies=""`; with Model Exchange the
//!   outputs and the `der(…)` variables (`<Derivatives>` / `<ContinuousStateDerivative>`)
//!   give the knowns the model declares (`Model::dependencies`: the plant's, the
//!   sparsity of its exact Jacobian; parameters among them in FMI 3.0 only), in
//!   ascending order; without a declaration a state output depends on its state and the
//!   rest on every known. The initial unknowns are the outputs and the derivatives, with
//!   the knowns of Initialization Mode the model declares (`Model::initial_dependencies`),
//!   else none written (every known).
//! - A model with directional derivatives (`Model::DIRECTIONAL_DERIVATIVES`) says so in
//!   both interfaces: FMI 2.0 `providesDirectionalDerivative`, FMI 3.0
//!   `providesDirectionalDerivatives` and `providesAdjointDerivatives`.
//! - Packing is byte-reproducible: fixed entry order and timestamps, no wall clock.
//! - Only portable libraries are packed: [`elf`] reads what a library needs and the
//!   packer refuses one above the glibc 2.17 floor or linked beyond the C runtime.

pub mod binary;
pub mod cli;
pub mod description;
pub mod pack;
pub mod page;
pub mod source_fmu;
pub mod ssv;
mod variable;
mod xml;

pub use cli::cli;
pub use description::{render, render_for, validate_schema};
pub use pack::archive::read_entry;
pub use pack::{fmu_bytes, fmu_bytes_for, pack, pack_ssp};
