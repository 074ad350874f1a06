//! The shared library inside both FMUs loads on glibc 2.17 or newer: no symbol it imports asks
//! for a newer symbol version (read from the ELF's dynamic symbols and their version needs, as
//! the dynamic loader reads them).

mod common;

use object::elf;
use object::read::elf::{ElfFile64, Sym};
use object::{Endianness, SymbolIndex};

/// The oldest glibc the FMUs support.
const BASELINE: (u32, u32) = (2, 17);

/// `GLIBC_2.14` → (2, 14); other version names → None.
fn glibc_version(name: &str) -> Option<(u32, u32)> {
    let rest = name.strip_prefix("GLIBC_")?;
    let mut parts = rest.split('.').map(|p| p.parse::<u32>().ok());
    Some((parts.next()??, parts.next().flatten().unwrap_or(0)))
}

/// (symbol, version name) of every imported dynamic symbol that names a version.
fn versioned_imports(so: &[u8]) -> Vec<(String, String)> {
    let file = ElfFile64::<Endianness>::parse(so).expect("an ELF64 shared library");
    let endian = file.endian();
    let sections = file.elf_section_table();
    let versions = sections
        .versions(endian, so)
        .expect("a readable version table")
        .expect("a library linked against glibc has symbol versions");
    let symbols = sections
        .symbols(endian, so, elf::SHT_DYNSYM)
        .expect("a dynamic symbol table");
    let mut out = Vec::new();
    for (i, sym) in symbols.iter().enumerate() {
        if !sym.is_undefined(endian) {
            continue;
        }
        let index = versions.version_index(endian, SymbolIndex(i)).index();
        if let Some(version) = versions.version(index).expect("a valid version index") {
            let name = sym.name(endian, symbols.strings()).expect("a symbol name");
            out.push((
                String::from_utf8_lossy(name).into_owned(),
                String::from_utf8_lossy(version.name()).into_owned(),
            ));
        }
    }
    out
}

#[test]
fn the_shipped_library_needs_no_glibc_newer_than_2_17() {
    for name in ["RehabController", "Leg2Dof"] {
        let fmu = common::fmu(name);
        let so = std::fs::read(fmu.binary_path()).expect("the FMU's binary");
        let imports = versioned_imports(&so);
        let glibc: Vec<_> = imports
            .iter()
            .filter_map(|(s, v)| glibc_version(v).map(|n| (s, v, n)))
            .collect();
        // the check sees the library's imports at all: memcpy, pthread_* and the like
        assert!(glibc.len() > 10, "{name}: only {imports:?}");
        let too_new: Vec<String> = glibc
            .iter()
            .filter(|(_, _, n)| *n > BASELINE)
            .map(|(s, v, _)| format!("{s}@{v}"))
            .collect();
        assert!(
            too_new.is_empty(),
            "{name}: binaries/linux64/{name}.so needs symbol versions newer than GLIBC_{}.{}: {}",
            BASELINE.0,
            BASELINE.1,
            too_new.join(", ")
        );
        let newest = glibc.iter().map(|g| g.2).max().unwrap();
        println!(
            "{name}: {} versioned imports, the newest GLIBC_{}.{}",
            glibc.len(),
            newest.0,
            newest.1
        );
    }
}

#[test]
fn glibc_version_names_are_read_as_numbers() {
    assert_eq!(glibc_version("GLIBC_2.2.5"), Some((2, 2)));
    assert_eq!(glibc_version("GLIBC_2.34"), Some((2, 34)));
    assert_eq!(glibc_version("GLIBC_PRIVATE"), None);
    assert_eq!(glibc_version("GCC_3.0"), None);
    // compared as numbers, not as text ("2.9" > "2.17" as text)
    assert!(glibc_version("GLIBC_2.34").unwrap() > BASELINE);
    assert!(glibc_version("GLIBC_2.9").unwrap() < BASELINE);
}
