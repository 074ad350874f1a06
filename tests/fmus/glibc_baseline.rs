//! The Linux libraries inside the FMUs (x86_64 and aarch64, in both FMI versions' archives)
//! load on glibc 2.17 or newer: no symbol they import asks for a newer symbol version (read from
//! the ELF's dynamic symbols and their version needs, as the dynamic loader reads them).

use crate::common;

use object::elf;
use object::read::elf::{ElfFile64, Sym};
use object::{Endianness, SymbolIndex};
use std::io::Read;

/// The oldest glibc the FMUs support, the Linux rows' minimum of `fmi_sys::platform`.
const BASELINE: (u32, u32) = (2, 17);

/// `binaries/<folder>/<file>` of an archive.
fn entry(archive: &std::path::Path, path: &str) -> Vec<u8> {
    let file = std::fs::File::open(archive).expect("the archive");
    let mut zip = zip::ZipArchive::new(file).expect("an FMU is a zip");
    let mut entry = zip
        .by_name(path)
        .unwrap_or_else(|e| panic!("{}: {path}: {e}", archive.display()));
    let mut bytes = Vec::new();
    entry.read_to_end(&mut bytes).unwrap();
    bytes
}

/// Every Linux library of every archive: (what, bytes).
fn linux_libraries() -> Vec<(String, Vec<u8>)> {
    let mut out = Vec::new();
    for name in ["RehabController", "Leg2Dof"] {
        for p in fmi_sys::platform::PLATFORMS {
            if p.os != fmi_sys::platform::Os::Linux {
                continue;
            }
            assert_eq!(p.min_os, BASELINE, "{}: the baseline", p.fmi3);
            let file = p.file_name(name);
            let fmi3 = common::packaged::packaged_fmi3(name);
            let path = format!("binaries/{}/{file}", p.fmi3);
            out.push((format!("fmi3/{name}.fmu:{path}"), entry(&fmi3, &path)));
            if let Some(folder) = p.fmi2 {
                let fmi2 = common::packaged::packaged(name);
                let path = format!("binaries/{folder}/{file}");
                out.push((format!("{name}.fmu:{path}"), entry(&fmi2, &path)));
            }
        }
    }
    out
}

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
fn every_shipped_linux_library_needs_no_glibc_newer_than_2_17() {
    let libraries = linux_libraries();
    assert_eq!(
        libraries.len(),
        2 * 3,
        "x86_64 in both versions, aarch64 in FMI 3.0"
    );
    for (name, so) in libraries {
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
            "{name} needs symbol versions newer than GLIBC_{}.{}: {}",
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
