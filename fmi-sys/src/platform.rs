//! The platforms an FMU's `binaries/` folder names, declared once: the packager builds a binary
//! for each and places it under the folder names of both FMI versions, the importer finds its
//! host's folder here, and the tests inspect every packaged binary against its row.
//!
//! FMI 2.0 names a folder per operating system and word size (`win64`, `darwin64`), FMI 3.0
//! per architecture and operating system (`x86_64-windows`, `aarch64-darwin`). FMI 2.0 has no
//! folder for 64-bit ARM: it has no `aarch64-linux`, and an Apple-silicon Mac looks in
//! `darwin64`, so that folder holds a universal binary of both macOS architectures.

/// An operating system the FMUs carry binaries for.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Os {
    Linux,
    Windows,
    MacOs,
}

impl Os {
    /// The shared library's file extension (both FMI versions use the same).
    pub const fn library_extension(self) -> &'static str {
        match self {
            Os::Linux => "so",
            Os::Windows => "dll",
            Os::MacOs => "dylib",
        }
    }

    /// `std::env::consts::OS` of a program running there.
    pub const fn rust_name(self) -> &'static str {
        match self {
            Os::Linux => "linux",
            Os::Windows => "windows",
            Os::MacOs => "macos",
        }
    }
}

/// One platform: one binary, built for one Rust target.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Platform {
    /// The Rust target triple (`rustup target add` installs its standard library).
    pub rust_target: &'static str,
    /// What cargo-zigbuild is given: the triple, on Linux with the glibc version zig links
    /// against (the binary then asks for no newer symbol version).
    pub zig_target: &'static str,
    pub os: Os,
    /// `std::env::consts::ARCH` of a program running there.
    pub arch: &'static str,
    /// The FMI 3.0 platform tuple, the folder under `binaries/`.
    pub fmi3: &'static str,
    /// The FMI 2.0 folder under `binaries/`; `None` where FMI 2.0 names none (aarch64 Linux).
    /// Two platforms sharing a folder (`darwin64`) share one universal binary there.
    pub fmi2: Option<&'static str>,
    /// The oldest system the binary is built for: the glibc symbol versions on Linux, the
    /// minimum macOS version in the Mach-O (`LC_BUILD_VERSION`), the Windows release whose
    /// system DLLs it may import.
    pub min_os: (u32, u32),
}

impl Platform {
    /// `<fmi3 tuple>/<identifier>.<ext>`'s file name: `<identifier>.<ext>`.
    pub fn file_name(&self, identifier: &str) -> String {
        format!("{identifier}.{}", self.os.library_extension())
    }

    /// The minimum system in words, as the README's table states it.
    pub fn min_os_text(&self) -> String {
        let (major, minor) = self.min_os;
        match self.os {
            Os::Linux => format!("glibc {major}.{minor}"),
            Os::Windows => format!("Windows {major}"),
            Os::MacOs => format!("macOS {major}.{minor}"),
        }
    }
}

/// Every platform, in the order the packager builds them (the host's first).
pub const PLATFORMS: &[Platform] = &[
    Platform {
        rust_target: "x86_64-unknown-linux-gnu",
        zig_target: "x86_64-unknown-linux-gnu.2.17",
        os: Os::Linux,
        arch: "x86_64",
        fmi3: "x86_64-linux",
        fmi2: Some("linux64"),
        min_os: (2, 17),
    },
    Platform {
        rust_target: "aarch64-unknown-linux-gnu",
        zig_target: "aarch64-unknown-linux-gnu.2.17",
        os: Os::Linux,
        arch: "aarch64",
        fmi3: "aarch64-linux",
        fmi2: None,
        min_os: (2, 17),
    },
    Platform {
        rust_target: "x86_64-pc-windows-gnu",
        zig_target: "x86_64-pc-windows-gnu",
        os: Os::Windows,
        arch: "x86_64",
        fmi3: "x86_64-windows",
        fmi2: Some("win64"),
        min_os: (10, 0),
    },
    Platform {
        rust_target: "i686-pc-windows-gnu",
        zig_target: "i686-pc-windows-gnu",
        os: Os::Windows,
        arch: "x86",
        fmi3: "x86-windows",
        fmi2: Some("win32"),
        min_os: (10, 0),
    },
    Platform {
        rust_target: "x86_64-apple-darwin",
        zig_target: "x86_64-apple-darwin",
        os: Os::MacOs,
        arch: "x86_64",
        fmi3: "x86_64-darwin",
        fmi2: Some("darwin64"),
        min_os: (10, 12),
    },
    Platform {
        rust_target: "aarch64-apple-darwin",
        zig_target: "aarch64-apple-darwin",
        os: Os::MacOs,
        arch: "aarch64",
        fmi3: "aarch64-darwin",
        fmi2: Some("darwin64"),
        min_os: (11, 0),
    },
];

/// The row of the platform this program was built for, if it is one of [`PLATFORMS`].
pub const fn host() -> Option<&'static Platform> {
    let mut i = 0;
    while i < PLATFORMS.len() {
        let p = &PLATFORMS[i];
        if crate::str_eq(p.arch, std::env::consts::ARCH)
            && crate::str_eq(p.os.rust_name(), std::env::consts::OS)
        {
            return Some(p);
        }
        i += 1;
    }
    None
}

/// The platform built for `rust_target`, if it is one of [`PLATFORMS`].
pub fn by_rust_target(rust_target: &str) -> Option<&'static Platform> {
    PLATFORMS.iter().find(|p| p.rust_target == rust_target)
}

/// The FMI 2.0 folders, each once, in [`PLATFORMS`]' order, with the platforms whose binary
/// goes there (two for the universal `darwin64`).
pub fn fmi2_folders() -> Vec<(&'static str, Vec<&'static Platform>)> {
    let mut folders: Vec<(&'static str, Vec<&'static Platform>)> = Vec::new();
    for p in PLATFORMS {
        let Some(folder) = p.fmi2 else { continue };
        match folders.iter_mut().find(|(f, _)| *f == folder) {
            Some((_, members)) => members.push(p),
            None => folders.push((folder, vec![p])),
        }
    }
    folders
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::collections::BTreeSet;

    #[test]
    fn every_folder_name_is_the_standards_and_none_is_used_twice_in_a_version() {
        let fmi3: BTreeSet<&str> = PLATFORMS.iter().map(|p| p.fmi3).collect();
        assert_eq!(fmi3.len(), PLATFORMS.len());
        // FMI 3.0, 2.5.1.1: <arch>-<sys>
        for p in PLATFORMS {
            let (arch, sys) = p.fmi3.split_once('-').unwrap();
            assert!(["x86", "x86_64", "aarch64"].contains(&arch), "{}", p.fmi3);
            assert!(["windows", "linux", "darwin"].contains(&sys), "{}", p.fmi3);
        }
        let folders: Vec<&str> = fmi2_folders().iter().map(|f| f.0).collect();
        assert_eq!(folders, ["linux64", "win64", "win32", "darwin64"]);
        let darwin = &fmi2_folders()[3].1;
        assert_eq!(darwin.len(), 2, "darwin64 is universal: x86_64 and arm64");
    }

    #[test]
    fn the_host_is_found_by_its_arch_and_os() {
        let host = host().expect("the tests run on a listed platform");
        assert_eq!(host.arch, std::env::consts::ARCH);
        assert_eq!(host.os.rust_name(), std::env::consts::OS);
        assert_eq!(by_rust_target(host.rust_target), Some(host));
        assert_eq!(by_rust_target("riscv64gc-unknown-linux-gnu"), None);
    }

    #[test]
    fn the_minimum_systems_read_as_the_readme_states_them() {
        let texts: Vec<String> = PLATFORMS.iter().map(Platform::min_os_text).collect();
        assert_eq!(
            texts,
            [
                "glibc 2.17",
                "glibc 2.17",
                "Windows 10",
                "Windows 10",
                "macOS 10.12",
                "macOS 11.0"
            ]
        );
    }
}
