//! Shared by the integration tests that load the packaged FMUs: [`fmu`] unpacks one (built
//! first if need be, see [`packaged`]), and [`reliability`] drives the two through their shared
//! library (the tests in `reliability/` and `reliability_memory.rs`).
#![allow(dead_code)]

pub mod legs;
pub mod packaged;
pub mod reliability;

use fmi_import::Fmu;

/// `target/fmu/<name>.fmu`, unpacked.
pub fn fmu(name: &str) -> Fmu {
    let path = packaged::packaged(name);
    Fmu::unpack(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

/// The name the test harness knows test `name` by, in the module whose `module_path!()` is
/// `module`: the module's path without the test binary's crate name, then `name` (what
/// `--exact` matches, for a test that runs itself again in a child process).
pub fn test_name(module: &str, name: &str) -> String {
    match module.split_once("::") {
        Some((_, path)) => format!("{path}::{name}"),
        None => name.to_string(),
    }
}
