//! The packaged shared library exports exactly the FMI 2.0 common and Co-Simulation API and the
//! FMI 3.0 API (one library serves both versions' archives): every function fmpy resolves at
//! load, and nothing else an importer could trip on. `platform_binaries.rs` checks the same of
//! every platform's binary.

use crate::common;

use std::collections::BTreeSet;
use std::process::Command;

#[test]
fn the_binary_exports_every_fmi2_and_fmi3_function_and_nothing_else() {
    let fmi2: BTreeSet<&str> = fmi_import::ffi::FUNCTION_NAMES.iter().copied().collect();
    assert_eq!(fmi2.len(), 34);
    let mut expected = fmi2;
    expected.extend(fmi_export::fmi3::FUNCTION_NAMES.iter().copied());
    assert_eq!(
        expected.len(),
        34 + 75,
        "the names of the two versions do not clash"
    );
    for name in ["RehabController", "Leg2Dof"] {
        let fmu = common::fmu(name);
        // Every symbol resolves (the importer refuses a library that lacks one).
        let lib = fmu.load().unwrap_or_else(|e| panic!("{name}: {e}"));
        assert_eq!(lib.version().as_deref(), Some("2.0"));
        assert_eq!(lib.types_platform().as_deref(), Some("default"));
        let out = Command::new("nm")
            .args(["-D", "--defined-only"])
            .arg(fmu.binary_path())
            .output()
            .expect("nm (binutils) runs");
        assert!(out.status.success(), "nm failed on {name}");
        let defined: BTreeSet<String> = String::from_utf8_lossy(&out.stdout)
            .lines()
            .filter_map(|l| l.split_whitespace().nth(2).map(str::to_string))
            .collect();
        let defined: BTreeSet<&str> = defined.iter().map(String::as_str).collect();
        assert_eq!(defined, expected, "{name}: exported symbols");
    }
}
