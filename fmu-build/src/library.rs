//! The shared library the FMUs ship: `rehab-fmu` built with cargo-zigbuild against glibc 2.17,
//! so that it loads on every Linux x86-64 with glibc 2.17 or newer (RHEL/CentOS 7 on), not only
//! on systems as new as the build machine.
//!
//! zig links against stub libraries of the chosen glibc version, so the binary asks for no
//! symbol version above it. Both tools come from the Python package registry as pinned wheels
//! (`ziglang` carries the zig compiler, `cargo-zigbuild` the cargo wrapper) and are installed
//! under `<target>/tools/` on first use, so a fresh machine needs nothing but Python 3 with pip.

use crate::error::BuildError;
use std::path::{Path, PathBuf};
use std::process::Command;

/// The Rust target, and the same with the glibc version zig links against, as cargo-zigbuild
/// takes it (it builds into `target/<TRIPLE>/`, without the suffix).
pub(crate) const TRIPLE: &str = "x86_64-unknown-linux-gnu";
pub const ZIG_TARGET: &str = "x86_64-unknown-linux-gnu.2.17";
/// Pinned versions of the two wheels, the pair the build is tested with.
const ZIGLANG: &str = "ziglang==0.15.2";
const CARGO_ZIGBUILD: &str = "cargo-zigbuild==0.24.1";

/// Where the two wheels are installed: one directory per pair of versions, so that a change of
/// pin installs afresh instead of mixing versions.
fn tools_dir(target: &Path) -> PathBuf {
    let name = format!("zigbuild-{ZIGLANG}-{CARGO_ZIGBUILD}").replace("==", "-");
    target.join("tools").join(name)
}

fn install_command(dir: &Path) -> String {
    format!(
        "python3 -m pip install --target {} {ZIGLANG} {CARGO_ZIGBUILD}",
        dir.display()
    )
}

/// Why the tools are missing, and the one command that installs them.
fn missing_tools(why: &str, dir: &Path) -> String {
    format!(
        "{why}; the shared library is built with zig against glibc 2.17 and needs both tools: \
         install them with\n    {}\nand run fmu-build again",
        install_command(dir)
    )
}

/// The installed tools, `(cargo-zigbuild, zig)`; installs them first if they are missing.
pub(crate) fn tools(target: &Path) -> Result<(PathBuf, PathBuf), BuildError> {
    let dir = tools_dir(target);
    let zigbuild = dir.join("bin").join("cargo-zigbuild");
    let zig = dir.join("ziglang").join("zig");
    if zigbuild.is_file() && zig.is_file() {
        return Ok((zigbuild, zig));
    }
    eprintln!(
        "fmu-build: installing {ZIGLANG} and {CARGO_ZIGBUILD} into {}",
        dir.display()
    );
    // Into a scratch directory first, so that an interrupted install is never taken for a
    // complete one.
    let partial = dir.with_extension("partial");
    let _ = std::fs::remove_dir_all(&partial);
    let status = Command::new("python3")
        .args([
            "-m",
            "pip",
            "install",
            "--quiet",
            "--disable-pip-version-check",
        ])
        .arg("--no-warn-script-location")
        .arg("--target")
        .arg(&partial)
        .args([ZIGLANG, CARGO_ZIGBUILD])
        .status();
    let failed = |why: String| missing_tools(&why, &dir);
    match status {
        Ok(s) if s.success() => {}
        Ok(s) => return Err(failed(format!("pip could not install them ({s})")).into()),
        Err(e) => return Err(failed(format!("cannot run python3: {e}")).into()),
    }
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::rename(&partial, &dir).map_err(BuildError::io(&dir))?;
    if !(zigbuild.is_file() && zig.is_file()) {
        return Err(failed(format!(
            "{} or {} is missing after the install",
            zigbuild.display(),
            zig.display()
        ))
        .into());
    }
    Ok((zigbuild, zig))
}

/// Build the release cdylib for [`ZIG_TARGET`] and return its path.
pub fn build(root: &Path, target: &Path) -> Result<PathBuf, BuildError> {
    let (zigbuild, zig) = tools(target)?;
    eprintln!("fmu-build: building the release shared library for {ZIG_TARGET}");
    let status = Command::new(&zigbuild)
        .current_dir(root)
        .args([
            "zigbuild",
            "--release",
            "--lib",
            "-p",
            "rehab-fmu",
            "--target",
        ])
        .arg(ZIG_TARGET)
        // zig from the wheel, not whatever `zig` the PATH has; its caches under target/
        .env("CARGO_ZIGBUILD_ZIG_PATH", &zig)
        .env(
            "CARGO_ZIGBUILD_CACHE_DIR",
            target.join("tools").join("zigbuild-cache"),
        )
        .env(
            "ZIG_GLOBAL_CACHE_DIR",
            target.join("tools").join("zig-cache"),
        )
        .env(
            "ZIG_LOCAL_CACHE_DIR",
            target.join("tools").join("zig-cache"),
        )
        .status()
        .map_err(BuildError::run(&zigbuild))?;
    if !status.success() {
        return Err(BuildError::Tool {
            what: "cargo zigbuild".to_string(),
            status,
        });
    }
    let lib = target
        .join(TRIPLE)
        .join("release")
        .join(rehab_fmu::SHARED_LIBRARY);
    if !lib.is_file() {
        return Err(BuildError::Missing { path: lib });
    }
    Ok(lib)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn without_the_tools_the_message_names_the_command_that_installs_them() {
        let dir = tools_dir(Path::new("/x/target"));
        let text = missing_tools("cannot run python3: not found", &dir);
        assert!(text.starts_with("cannot run python3: not found;"), "{text}");
        let command = format!(
            "python3 -m pip install --target {} ziglang==0.15.2 cargo-zigbuild==0.24.1",
            dir.display()
        );
        assert!(text.contains(&command), "{text}");
        // one directory per pair of pinned versions, under the target directory
        assert_eq!(
            dir,
            Path::new("/x/target/tools/zigbuild-ziglang-0.15.2-cargo-zigbuild-0.24.1")
        );
    }
}
