//! Shared by the integration tests: where the packaged FMUs are, FMI 2.0 (`fmu`) and FMI 3.0
//! (`fmu3`), built first if need be, by the workspace's one helper for it.
#![allow(dead_code)]

#[path = "../../../tests/common/packaged.rs"]
mod packaged;

pub use packaged::{packaged as fmu, packaged_fmi3 as fmu3};
