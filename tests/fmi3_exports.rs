//! The packaged FMI 3.0 binary exports exactly the functions of the FMI 3.0 header (Model
//! Exchange and Scheduled Execution ones included: they answer fmi3Error, their instantiation
//! functions NULL) and no FMI 2.0 function. The archives are built first when missing or stale
//! (`tests/common/packaged.rs`).

mod common;

use object::{Object, ObjectSymbol};
use std::collections::BTreeSet;
use std::io::Read;

fn binary(name: &str) -> Vec<u8> {
    let path = common::packaged::packaged_fmi3(name);
    let file = std::fs::File::open(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    let mut zip = zip::ZipArchive::new(file).expect("an FMU is a zip");
    let mut entry = zip
        .by_name(&format!("binaries/x86_64-linux/{name}.so"))
        .expect("the binary under the FMI 3.0 platform tuple");
    let mut bytes = Vec::new();
    entry.read_to_end(&mut bytes).unwrap();
    bytes
}

#[test]
fn the_fmi3_binary_exports_every_fmi3_function_and_nothing_else() {
    let expected: BTreeSet<&str> = fmi_export::fmi3::FUNCTION_NAMES.iter().copied().collect();
    assert_eq!(expected.len(), 75);
    for name in ["RehabController", "Leg2Dof"] {
        let bytes = binary(name);
        let elf = object::File::parse(&*bytes).expect("an ELF shared library");
        let defined: BTreeSet<String> = elf
            .dynamic_symbols()
            .filter(|s| s.is_definition() && s.is_global())
            .filter_map(|s| s.name().ok().map(str::to_string))
            .collect();
        let defined: BTreeSet<&str> = defined.iter().map(String::as_str).collect();
        assert!(
            !defined.iter().any(|s| s.starts_with("fmi2")),
            "{name}: FMI 2.0 symbols in the FMI 3.0 binary"
        );
        assert_eq!(defined, expected, "{name}: exported symbols");
    }
}
