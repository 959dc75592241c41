//! FMI 2.0 Co-Simulation FMU of the crane plant. Shell: the variable table and the
//! `export_fmi2!` glue arrive with the FMU issue (see `docs/architecture.md`).
