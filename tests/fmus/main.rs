//! The packaged FMUs themselves: the archives' binaries on every platform (their exports,
//! imports and glibc baseline, and runs under wine and qemu), the model descriptions, the
//! FMI 3.0 importer and co-simulation, and the paper's run through the shared libraries. One
//! test binary, so that the crate is linked once for all of them and their tests run side by
//! side.

#[path = "../common/mod.rs"]
mod common;

mod exports;
mod fmi3_cosim;
mod fmi3_exports;
mod fmi3_import;
mod fmi3_model_description;
mod fmi3_trajectory;
mod fmu_cosim;
mod glibc_baseline;
mod model_description;
mod platform_binaries;
mod platform_runs;
