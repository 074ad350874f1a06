//! Shared by the integration tests: where the packaged FMUs are (built first if need be, by
//! the workspace's one helper for it).
#![allow(dead_code)]

#[path = "../../../tests/common/packaged.rs"]
mod packaged;

pub use packaged::packaged as fmu;
