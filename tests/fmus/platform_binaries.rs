//! Every binary of every packaged archive, read as the platform's loader reads it (with the
//! `object` crate): for each platform of `fmi_sys::platform::PLATFORMS`, in both FMI
//! versions' archives of both models,
//!
//! - it is there, under the folder names of its FMI version, and no other folder is;
//! - its architecture is the platform's (`darwin64`: a universal binary of x86_64 and arm64,
//!   each slice the same bytes as the FMI 3.0 archive's `x86_64-darwin`/`aarch64-darwin`);
//! - it exports exactly the FMI 2.0 and FMI 3.0 functions, nothing else;
//! - a DLL carries no link time (`TimeDateStamp` 0), so that a rebuild gives the same bytes;
//! - it imports only from the system: on Windows only DLLs that ship with Windows 10, on
//!   macOS only `/usr/lib/libSystem.B.dylib`, on Linux only glibc's libraries (their symbol
//!   versions are `glibc_baseline.rs`'s);
//! - a Mach-O names itself `@rpath/librehab_fmu.dylib` (no path of the build machine), claims
//!   the platform's minimum macOS (`LC_BUILD_VERSION`, or `LC_VERSION_MIN_MACOSX`), and on arm64 carries an ad-hoc code
//!   signature whose page hashes match the bytes it covers.
//!
//! The archives are built first when missing or stale (`tests/common/packaged.rs`). Nothing
//! here runs a binary: `platform_runs.rs` runs the Windows and aarch64 Linux ones.

use crate::common;

use fmi_sys::platform::{self, Os, Platform, PLATFORMS};
use object::read::macho::{FatArch, MachOFatFile32, MachOFile64};
use object::{macho, Architecture, Endianness, NameOrOrdinal, Object};
use std::collections::BTreeSet;
use std::io::Read;
use std::path::Path;

const MODELS: [&str; 2] = ["RehabController", "Leg2Dof"];

/// The functions every binary exports: both versions' C API.
fn fmi_functions() -> BTreeSet<String> {
    let names: BTreeSet<String> = fmi_import::ffi::FUNCTION_NAMES
        .iter()
        .chain(fmi_export::fmi3::FUNCTION_NAMES)
        .map(|s| s.to_string())
        .collect();
    assert_eq!(names.len(), 34 + 75);
    names
}

/// Every file of an archive under `binaries/`, by path.
fn binaries(archive: &Path) -> Vec<(String, Vec<u8>)> {
    let file =
        std::fs::File::open(archive).unwrap_or_else(|e| panic!("{}: {e}", archive.display()));
    let mut zip = zip::ZipArchive::new(file).expect("an FMU is a zip");
    let mut out = Vec::new();
    for i in 0..zip.len() {
        let mut entry = zip.by_index(i).unwrap();
        if entry.is_file() && entry.name().starts_with("binaries/") {
            let mut bytes = Vec::new();
            entry.read_to_end(&mut bytes).unwrap();
            out.push((entry.name().to_string(), bytes));
        }
    }
    out
}

fn architecture(p: &Platform) -> Architecture {
    match p.arch {
        "x86_64" => Architecture::X86_64,
        "x86" => Architecture::I386,
        "aarch64" => Architecture::Aarch64,
        other => panic!("no architecture for {other}"),
    }
}

/// The names a binary exports, as its loader resolves them (a Mach-O's C names lose their
/// leading underscore).
fn exports(file: &object::File, p: &Platform) -> BTreeSet<String> {
    file.exports()
        .expect("a readable export table")
        .map(|e| {
            let e = e.expect("a readable export");
            let NameOrOrdinal::Name(name) = e.name() else {
                panic!("{}: an export by ordinal only", p.fmi3)
            };
            let name = String::from_utf8_lossy(name).into_owned();
            match p.os {
                Os::MacOs => name
                    .strip_prefix('_')
                    .unwrap_or_else(|| panic!("{}: a Mach-O export {name}", p.fmi3))
                    .to_string(),
                Os::Linux | Os::Windows => name,
            }
        })
        .collect()
}

fn import_libraries(file: &object::File) -> Vec<String> {
    file.import_libraries()
        .expect("a readable import table")
        .map(|l| String::from_utf8_lossy(l.expect("a readable import").name()).into_owned())
        .collect()
}

/// The DLLs a Windows binary may import: each ships with every Windows 10.
/// - `kernel32`, `ntdll`, `advapi32`, `ws2_32`, `userenv`: Rust's standard library (threads,
///   files, environment, its socket layer's start-up, the home directory);
/// - `bcryptprimitives`: `ProcessPrng`, the random bytes of std's `HashMap` keys (Windows 10
///   and later; wine lacks it, see `platform_runs.rs`);
/// - `api-ms-win-core-synch-l1-2-0`: `WaitOnAddress`, std's locks (Windows 8 and later);
/// - `api-ms-win-crt-*`: the Universal C Runtime, part of Windows 10 (zig links MinGW's UCRT
///   flavour, not the legacy `msvcrt.dll`).
fn windows_10_dll(name: &str) -> bool {
    let name = name.to_ascii_lowercase();
    [
        "kernel32.dll",
        "ntdll.dll",
        "advapi32.dll",
        "ws2_32.dll",
        "userenv.dll",
        "bcryptprimitives.dll",
        "api-ms-win-core-synch-l1-2-0.dll",
    ]
    .contains(&name.as_str())
        || (name.starts_with("api-ms-win-crt-") && name.ends_with("-l1-1-0.dll"))
}

/// glibc's own libraries, the only ones a Linux binary may need (and the dynamic loader).
fn glibc_library(name: &str) -> bool {
    [
        "libc.so.6",
        "libm.so.6",
        "libpthread.so.0",
        "libdl.so.2",
        "librt.so.1",
        "ld-linux-x86-64.so.2",
        "ld-linux-aarch64.so.1",
    ]
    .contains(&name)
}

/// What every thin binary must be, whatever its format.
fn check_thin(p: &Platform, bytes: &[u8], what: &str) {
    let file = object::File::parse(bytes).unwrap_or_else(|e| panic!("{what}: {e}"));
    assert_eq!(file.architecture(), architecture(p), "{what}: architecture");
    let expected = fmi_functions();
    let exported = exports(&file, p);
    let extra: Vec<_> = exported.difference(&expected).take(10).collect();
    let missing: Vec<_> = expected.difference(&exported).collect();
    assert!(
        extra.is_empty() && missing.is_empty(),
        "{what}: {} exports; not FMI functions (the first ten): {extra:?}; missing: {missing:?}",
        exported.len()
    );
    let libraries = import_libraries(&file);
    match p.os {
        Os::Windows => {
            assert!(
                matches!(file, object::File::Pe32(_) | object::File::Pe64(_)),
                "{what}: a PE"
            );
            let foreign: Vec<_> = libraries.iter().filter(|l| !windows_10_dll(l)).collect();
            assert!(
                foreign.is_empty(),
                "{what}: imports DLLs that are not Windows 10's: {foreign:?}"
            );
            assert!(libraries
                .iter()
                .any(|l| l.eq_ignore_ascii_case("kernel32.dll")));
        }
        Os::Linux => {
            let foreign: Vec<_> = libraries.iter().filter(|l| !glibc_library(l)).collect();
            assert!(
                foreign.is_empty(),
                "{what}: needs libraries beyond glibc: {foreign:?}"
            );
        }
        Os::MacOs => check_mach_o(p, bytes, what),
    }
}

/// The Mach-O load commands a Mac's loader reads before it runs anything.
fn check_mach_o(p: &Platform, bytes: &[u8], what: &str) {
    let file = MachOFile64::<Endianness>::parse(bytes).unwrap_or_else(|e| panic!("{what}: {e}"));
    let endian = file.endian();
    let mut id = None;
    let mut loads = Vec::new();
    let mut minos = None;
    let mut signature = None;
    let mut commands = file.macho_load_commands().unwrap();
    while let Some(command) = commands.next().unwrap() {
        match command.variant().unwrap() {
            object::read::macho::LoadCommandVariant::IdDylib(d) => {
                id = Some(command.string(endian, d.dylib.name).unwrap().to_vec());
            }
            object::read::macho::LoadCommandVariant::Dylib(d) => {
                loads.push(
                    String::from_utf8_lossy(command.string(endian, d.dylib.name).unwrap())
                        .into_owned(),
                );
            }
            object::read::macho::LoadCommandVariant::BuildVersion(v, _) => {
                assert_eq!(
                    v.platform.get(endian),
                    macho::PLATFORM_MACOS,
                    "{what}: built for macOS"
                );
                let version = v.minos.get(endian);
                minos = Some((u32::from(version.major()), u32::from(version.minor())));
            }
            // a deployment target below 10.14 may be recorded the old way
            object::read::macho::LoadCommandVariant::VersionMin(v)
                if command.cmd() == macho::LC_VERSION_MIN_MACOSX =>
            {
                let version = v.version.get(endian);
                minos = Some((u32::from(version.major()), u32::from(version.minor())));
            }
            object::read::macho::LoadCommandVariant::LinkeditData(l)
                if command.cmd() == macho::LC_CODE_SIGNATURE =>
            {
                signature = Some((l.dataoff.get(endian), l.datasize.get(endian)));
            }
            _ => {}
        }
    }
    assert_eq!(
        id.as_deref().map(String::from_utf8_lossy).as_deref(),
        Some("@rpath/librehab_fmu.dylib"),
        "{what}: the install name (LC_ID_DYLIB)"
    );
    assert_eq!(
        loads,
        ["/usr/lib/libSystem.B.dylib"],
        "{what}: the dylibs it loads"
    );
    assert_eq!(minos, Some(p.min_os), "{what}: the minimum macOS");
    if p.arch == "aarch64" {
        let (offset, size) = signature.unwrap_or_else(|| panic!("{what}: no code signature"));
        check_ad_hoc_signature(bytes, offset as usize, size as usize, what);
    }
}

fn be32(bytes: &[u8], at: usize) -> u32 {
    u32::from_be_bytes(bytes[at..at + 4].try_into().expect("four bytes"))
}

/// The embedded signature (Apple's `cs_blobs.h`): a SuperBlob whose CodeDirectory is ad hoc
/// (no certificate), hashes with SHA-256 and holds one hash per page of the bytes before the
/// signature, each of which must match; the loader of an arm64 Mac kills a process that maps
/// a page whose hash does not.
fn check_ad_hoc_signature(bytes: &[u8], offset: usize, size: usize, what: &str) {
    const SUPERBLOB: u32 = 0xfade_0cc0;
    const CODE_DIRECTORY: u32 = 0xfade_0c02;
    const CS_ADHOC: u32 = 0x2;
    const SHA256: u8 = 2;
    let blob = &bytes[offset..offset + size];
    assert_eq!(be32(blob, 0), SUPERBLOB, "{what}: an embedded signature");
    let count = be32(blob, 8) as usize;
    let directory = (0..count)
        .map(|i| be32(blob, 12 + 8 * i + 4) as usize)
        .find(|&at| be32(blob, at) == CODE_DIRECTORY)
        .unwrap_or_else(|| panic!("{what}: a signature without a CodeDirectory"));
    let cd = &blob[directory..];
    assert_ne!(be32(cd, 12) & CS_ADHOC, 0, "{what}: an ad-hoc signature");
    let hash_offset = be32(cd, 16) as usize;
    let code_slots = be32(cd, 28) as usize;
    let code_limit = be32(cd, 32) as usize;
    let (hash_size, hash_type, page_shift) = (cd[36] as usize, cd[37], cd[39]);
    assert_eq!(
        (hash_type, hash_size),
        (SHA256, 32),
        "{what}: SHA-256 page hashes"
    );
    assert_eq!(
        code_limit, offset,
        "{what}: the signature covers everything before it"
    );
    let page = 1usize << page_shift;
    assert_eq!(
        code_slots,
        code_limit.div_ceil(page),
        "{what}: one hash per page"
    );
    for slot in 0..code_slots {
        let start = slot * page;
        let end = (start + page).min(code_limit);
        let stored = &cd[hash_offset + slot * 32..hash_offset + (slot + 1) * 32];
        assert_eq!(
            sha256(&bytes[start..end]).as_slice(),
            stored,
            "{what}: the hash of page {slot}"
        );
    }
}

/// SHA-256 (FIPS 180-4), enough to check page hashes without another dependency.
fn sha256(data: &[u8]) -> [u8; 32] {
    const K: [u32; 64] = [
        0x428a2f98, 0x71374491, 0xb5c0fbcf, 0xe9b5dba5, 0x3956c25b, 0x59f111f1, 0x923f82a4,
        0xab1c5ed5, 0xd807aa98, 0x12835b01, 0x243185be, 0x550c7dc3, 0x72be5d74, 0x80deb1fe,
        0x9bdc06a7, 0xc19bf174, 0xe49b69c1, 0xefbe4786, 0x0fc19dc6, 0x240ca1cc, 0x2de92c6f,
        0x4a7484aa, 0x5cb0a9dc, 0x76f988da, 0x983e5152, 0xa831c66d, 0xb00327c8, 0xbf597fc7,
        0xc6e00bf3, 0xd5a79147, 0x06ca6351, 0x14292967, 0x27b70a85, 0x2e1b2138, 0x4d2c6dfc,
        0x53380d13, 0x650a7354, 0x766a0abb, 0x81c2c92e, 0x92722c85, 0xa2bfe8a1, 0xa81a664b,
        0xc24b8b70, 0xc76c51a3, 0xd192e819, 0xd6990624, 0xf40e3585, 0x106aa070, 0x19a4c116,
        0x1e376c08, 0x2748774c, 0x34b0bcb5, 0x391c0cb3, 0x4ed8aa4a, 0x5b9cca4f, 0x682e6ff3,
        0x748f82ee, 0x78a5636f, 0x84c87814, 0x8cc70208, 0x90befffa, 0xa4506ceb, 0xbef9a3f7,
        0xc67178f2,
    ];
    let mut h: [u32; 8] = [
        0x6a09e667, 0xbb67ae85, 0x3c6ef372, 0xa54ff53a, 0x510e527f, 0x9b05688c, 0x1f83d9ab,
        0x5be0cd19,
    ];
    let mut message = data.to_vec();
    message.push(0x80);
    while message.len() % 64 != 56 {
        message.push(0);
    }
    message.extend_from_slice(&((data.len() as u64) * 8).to_be_bytes());
    for chunk in message.chunks_exact(64) {
        let mut w = [0u32; 64];
        for (i, word) in w.iter_mut().take(16).enumerate() {
            *word = be32(chunk, 4 * i);
        }
        for i in 16..64 {
            let s0 = w[i - 15].rotate_right(7) ^ w[i - 15].rotate_right(18) ^ (w[i - 15] >> 3);
            let s1 = w[i - 2].rotate_right(17) ^ w[i - 2].rotate_right(19) ^ (w[i - 2] >> 10);
            w[i] = w[i - 16]
                .wrapping_add(s0)
                .wrapping_add(w[i - 7])
                .wrapping_add(s1);
        }
        let [mut a, mut b, mut c, mut d, mut e, mut f, mut g, mut hh] = h;
        for i in 0..64 {
            let s1 = e.rotate_right(6) ^ e.rotate_right(11) ^ e.rotate_right(25);
            let ch = (e & f) ^ (!e & g);
            let t1 = hh
                .wrapping_add(s1)
                .wrapping_add(ch)
                .wrapping_add(K[i])
                .wrapping_add(w[i]);
            let s0 = a.rotate_right(2) ^ a.rotate_right(13) ^ a.rotate_right(22);
            let maj = (a & b) ^ (a & c) ^ (b & c);
            let t2 = s0.wrapping_add(maj);
            (hh, g, f, e, d, c, b, a) = (g, f, e, d.wrapping_add(t1), c, b, a, t1.wrapping_add(t2));
        }
        for (x, y) in h.iter_mut().zip([a, b, c, d, e, f, g, hh]) {
            *x = x.wrapping_add(y);
        }
    }
    let mut out = [0u8; 32];
    for (i, x) in h.iter().enumerate() {
        out[4 * i..4 * i + 4].copy_from_slice(&x.to_be_bytes());
    }
    out
}

#[test]
fn sha256_is_the_standards() {
    let hex = |d: [u8; 32]| d.iter().map(|b| format!("{b:02x}")).collect::<String>();
    assert_eq!(
        hex(sha256(b"")),
        "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855"
    );
    assert_eq!(
        hex(sha256(b"abc")),
        "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad"
    );
    let long = vec![b'a'; 1000];
    assert_eq!(
        hex(sha256(&long)),
        "41edece42d63e8d9bf515a9ba6932e1c20cbc9f5a5d134645adb5db1b9737ea3"
    );
}

#[test]
fn every_fmi3_archive_carries_every_platform_as_its_loader_wants_it() {
    for model in MODELS {
        let archive = common::packaged::packaged_fmi3(model);
        let files = binaries(&archive);
        let expected: BTreeSet<String> = PLATFORMS
            .iter()
            .map(|p| format!("binaries/{}/{}", p.fmi3, p.file_name(model)))
            .collect();
        let present: BTreeSet<String> = files.iter().map(|f| f.0.clone()).collect();
        assert_eq!(present, expected, "{model}: FMI 3.0 binaries");
        for p in PLATFORMS {
            let path = format!("binaries/{}/{}", p.fmi3, p.file_name(model));
            let bytes = &files.iter().find(|f| f.0 == path).unwrap().1;
            check_thin(p, bytes, &format!("fmi3/{model}.fmu:{path}"));
        }
    }
}

#[test]
fn every_fmi2_archive_carries_every_fmi2_platform_and_darwin64_is_universal() {
    for model in MODELS {
        let fmi3 = binaries(&common::packaged::packaged_fmi3(model));
        let files = binaries(&common::packaged::packaged(model));
        let folders = platform::fmi2_folders();
        let expected: BTreeSet<String> = folders
            .iter()
            .map(|(folder, members)| format!("binaries/{folder}/{}", members[0].file_name(model)))
            .collect();
        let present: BTreeSet<String> = files.iter().map(|f| f.0.clone()).collect();
        assert_eq!(present, expected, "{model}: FMI 2.0 binaries");
        for (folder, members) in folders {
            let path = format!("binaries/{folder}/{}", members[0].file_name(model));
            let bytes = &files.iter().find(|f| f.0 == path).unwrap().1;
            let what = format!("{model}.fmu:{path}");
            if let [p] = members.as_slice() {
                check_thin(p, bytes, &what);
                continue;
            }
            let fat = MachOFatFile32::parse(&**bytes)
                .unwrap_or_else(|e| panic!("{what}: a universal binary: {e}"));
            let arches: Vec<Architecture> = fat.arches().iter().map(|a| a.architecture()).collect();
            let wanted: Vec<Architecture> = members.iter().map(|p| architecture(p)).collect();
            assert_eq!(arches, wanted, "{what}: the slices");
            for (arch, p) in fat.arches().iter().zip(&members) {
                let slice = arch.data(&**bytes).unwrap();
                assert_eq!(
                    arch.offset() % (1 << arch.align()),
                    0,
                    "{what}: aligned slice"
                );
                check_thin(p, slice, &format!("{what} ({})", p.arch));
                let thin = format!("binaries/{}/{}", p.fmi3, p.file_name(model));
                let same = fmi3.iter().find(|f| f.0 == thin).unwrap();
                assert!(same.1 == slice, "{what}: the {} slice is {thin}", p.arch);
            }
        }
    }
}

#[test]
fn the_readme_table_lists_every_platform_with_its_folders_and_minimum_system() {
    let readme = std::fs::read_to_string(common::packaged::workspace_root().join("README.md"))
        .expect("README.md");
    let section = readme
        .split("\n## ")
        .find(|s| s.starts_with("Platforms"))
        .expect("a Platforms section");
    let rows: Vec<&str> = section.lines().filter(|l| l.starts_with("| `")).collect();
    assert_eq!(
        rows.len(),
        PLATFORMS.len(),
        "one row per platform: {rows:#?}"
    );
    for (row, p) in rows.iter().zip(PLATFORMS) {
        let folder = p.fmi2.map_or("—".to_string(), |f| format!("`{f}`"));
        assert!(
            row.starts_with(&format!("| `{}` / {folder}", p.fmi3)),
            "{}: {row}",
            p.fmi3
        );
        assert!(
            row.contains(&format!("`{}", p.rust_target)),
            "{}: {row}",
            p.fmi3
        );
        assert!(
            row.ends_with(&format!("| {} |", p.min_os_text())),
            "{}: {row}",
            p.fmi3
        );
    }
}
