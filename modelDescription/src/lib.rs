//! Host-side tooling: renders `modelDescription.xml` from a variable table and packs
//! the `.fmu` files. Shell: arrives with the FMU issue (see `docs/architecture.md`).
