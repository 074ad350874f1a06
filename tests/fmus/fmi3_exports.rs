//! The packaged FMI 3.0 binary exports exactly the functions of the FMI 3.0 header (Model
//! Exchange and Scheduled Execution ones included: they answer fmi3Error, their instantiation
//! functions NULL) and, since one library per platform serves both versions' archives, the
//! FMI 2.0 functions, and nothing else; it is the same file as the FMI 2.0 archive's. The
//! archives are built first when missing or stale (`tests/common/packaged.rs`).

use crate::common;

use object::{Object, ObjectSymbol};
use std::collections::BTreeSet;
use std::io::Read;

fn binary(path: std::path::PathBuf, entry: &str) -> Vec<u8> {
    let file = std::fs::File::open(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    let mut zip = zip::ZipArchive::new(file).expect("an FMU is a zip");
    let mut entry = zip
        .by_name(entry)
        .unwrap_or_else(|e| panic!("{}: {entry}: {e}", path.display()));
    let mut bytes = Vec::new();
    entry.read_to_end(&mut bytes).unwrap();
    bytes
}

#[test]
fn the_fmi3_binary_exports_every_fmi3_and_fmi2_function_and_nothing_else() {
    let fmi3: BTreeSet<&str> = fmi_export::fmi3::FUNCTION_NAMES.iter().copied().collect();
    assert_eq!(fmi3.len(), 75);
    let mut expected = fmi3.clone();
    expected.extend(fmi_import::ffi::FUNCTION_NAMES.iter().copied());
    for name in ["RehabController", "Leg2Dof"] {
        let bytes = binary(
            common::packaged::packaged_fmi3(name),
            &format!("binaries/x86_64-linux/{name}.so"),
        );
        let fmi2 = binary(
            common::packaged::packaged(name),
            &format!("binaries/linux64/{name}.so"),
        );
        assert!(bytes == fmi2, "{name}: one library for both versions");
        let elf = object::File::parse(&*bytes).expect("an ELF shared library");
        let defined: BTreeSet<String> = elf
            .dynamic_symbols()
            .filter(|s| s.is_definition() && s.is_global())
            .filter_map(|s| s.name().ok().map(str::to_string))
            .collect();
        let defined: BTreeSet<&str> = defined.iter().map(String::as_str).collect();
        assert!(fmi3.is_subset(&defined), "{name}: every FMI 3.0 function");
        assert_eq!(defined, expected, "{name}: exported symbols");
    }
}
