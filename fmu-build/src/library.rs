//! The shared library the FMUs ship, built for every platform of `fmi_sys::platform` with
//! cargo-zigbuild: one library per platform that exports both the FMI 2.0 and the FMI 3.0
//! functions, so one build serves both archives.
//!
//! zig links every target from this one machine but macOS: Linux against stub libraries of
//! glibc 2.17 (the binary asks for no newer symbol version, so it loads on RHEL/CentOS 7 and
//! everything after), Windows against MinGW's import libraries (with the export list of the
//! crate's `build.rs`). macOS is linked by Rust's own `rust-lld` as `ld64.lld` (see
//! [`macos_linking`]): zig 0.15's Mach-O linker takes no export list and exported every
//! global symbol of std (some 2,800) and its own `__mh_dylib_header`. Both tools come
//! from the Python package registry as pinned wheels (`ziglang` carries the zig compiler,
//! `cargo-zigbuild` the cargo wrapper) and are installed under `<target>/tools/` on first use;
//! each target's Rust standard library comes from `rustup target add`, run here when one is
//! missing. Where either cannot be had, the build stops and names the command that installs
//! it: it never ships fewer platforms without being asked to (`FMU_PLATFORMS=host`, see
//! [`selected`]).

use crate::error::BuildError;
use fmi_sys::platform::{self, Os, Platform, PLATFORMS};
use std::path::{Path, PathBuf};
use std::process::Command;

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
        "{why}; the shared library is built with zig for every platform and needs both tools: \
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

/// The one way the build runs `program` (the pinned `zig` or `cargo-zigbuild`): with zig from
/// the wheel, not whatever `zig` the PATH has, and its caches under `<target>/tools/`; `what`
/// names the call if it fails.
fn run_pinned(
    command: &mut Command,
    program: &Path,
    target: &Path,
    zig: &Path,
    what: impl FnOnce() -> String,
) -> Result<(), BuildError> {
    let tools = target.join("tools");
    let status = command
        .env("CARGO_ZIGBUILD_ZIG_PATH", zig)
        .env("CARGO_ZIGBUILD_CACHE_DIR", tools.join("zigbuild-cache"))
        .env("ZIG_GLOBAL_CACHE_DIR", tools.join("zig-cache"))
        .env("ZIG_LOCAL_CACHE_DIR", tools.join("zig-cache"))
        .status()
        .map_err(BuildError::run(program))?;
    if status.success() {
        Ok(())
    } else {
        Err(BuildError::Tool {
            what: what(),
            status,
        })
    }
}

/// Runs the pinned `zig` or `cargo-zigbuild` (installing them first if need be) with `args`
/// in `dir`, as the build runs them: the tests cross-build their test master and a test-only
/// DLL with it (`fmu-build --tool zig cc …`, `fmu-build --tool cargo-zigbuild zigbuild …`).
pub fn run_tool(target: &Path, dir: &Path, tool: &str, args: &[String]) -> Result<(), BuildError> {
    let (zigbuild, zig) = tools(target)?;
    let program = match tool {
        "zig" => zig.clone(),
        "cargo-zigbuild" => zigbuild,
        other => {
            return Err(BuildError::Other(format!(
                "--tool {other}: it runs `zig` or `cargo-zigbuild`"
            )))
        }
    };
    let mut command = Command::new(&program);
    command.current_dir(dir).args(args);
    run_pinned(&mut command, &program, target, &zig, || {
        format!("{tool} {}", args.join(" "))
    })
}

/// The variable that limits the build to the host's platform, the developer's inner loop.
pub const PLATFORMS_VAR: &str = "FMU_PLATFORMS";

/// The platforms to build: all of them, or with `FMU_PLATFORMS=host` only this machine's.
pub fn selected() -> Result<Vec<&'static Platform>, BuildError> {
    match std::env::var(PLATFORMS_VAR) {
        Err(std::env::VarError::NotPresent) => Ok(PLATFORMS.iter().collect()),
        Ok(v) if v == "all" => Ok(PLATFORMS.iter().collect()),
        Ok(v) if v == "host" => {
            let host = platform::host().ok_or_else(|| {
                BuildError::Other(format!(
                    "{PLATFORMS_VAR}=host: this machine ({} {}) is none of the platforms the \
                     FMUs are built for",
                    std::env::consts::ARCH,
                    std::env::consts::OS
                ))
            })?;
            Ok(vec![host])
        }
        Ok(v) => Err(BuildError::Other(format!(
            "{PLATFORMS_VAR}={v}: it takes `host` (only this machine's binary) or `all`"
        ))),
        Err(e) => Err(BuildError::Other(format!("{PLATFORMS_VAR}: {e}"))),
    }
}

/// The command that installs the standard libraries of `targets`.
fn rustup_command(targets: &[&str]) -> String {
    format!("rustup target add {}", targets.join(" "))
}

/// Installs the Rust standard library of every target in `platforms` that rustup lacks.
fn rust_targets(platforms: &[&Platform]) -> Result<(), BuildError> {
    let wanted: Vec<&str> = platforms.iter().map(|p| p.rust_target).collect();
    let missing = |why: String, targets: &[&str]| {
        BuildError::Other(format!(
            "{why}; the FMUs carry a binary for every platform and need each target's standard \
             library: install them with\n    {}\nand run fmu-build again",
            rustup_command(targets)
        ))
    };
    let listed = Command::new("rustup")
        .args(["target", "list", "--installed"])
        .output();
    let installed = match listed {
        Ok(out) if out.status.success() => String::from_utf8_lossy(&out.stdout).into_owned(),
        Ok(out) => {
            return Err(missing(
                format!("rustup target list failed ({})", out.status),
                &wanted,
            ))
        }
        Err(e) => return Err(missing(format!("cannot run rustup: {e}"), &wanted)),
    };
    let absent: Vec<&str> = wanted
        .iter()
        .copied()
        .filter(|t| !installed.lines().any(|l| l.trim() == *t))
        .collect();
    if absent.is_empty() {
        return Ok(());
    }
    eprintln!("fmu-build: {}", rustup_command(&absent));
    match Command::new("rustup")
        .args(["target", "add"])
        .args(&absent)
        .status()
    {
        Ok(s) if s.success() => Ok(()),
        Ok(s) => Err(missing(format!("rustup could not add them ({s})"), &absent)),
        Err(e) => Err(missing(format!("cannot run rustup: {e}"), &absent)),
    }
}

/// The stub libraries a macOS link needs besides zig's `libSystem.tbd`: Rust's `libc` crate
/// links `-liconv`, and rustc adds `-lc -lm`. None of them provides a symbol the library uses
/// (std takes everything from libSystem, which comes first on the link line), so each is an
/// empty text stub, and `-dead_strip_dylibs` (`build.rs`) leaves no load command for any: the
/// dylib loads `/usr/lib/libSystem.B.dylib` alone. Were a symbol ever needed from one, the
/// link would fail, never ship an unresolved import.
const MACOS_STUBS: [(&str, &str); 3] = [
    ("libiconv.tbd", "/usr/lib/libiconv.2.dylib"),
    // on macOS libc.dylib and libm.dylib are links to libSystem
    ("libc.tbd", "/usr/lib/libSystem.B.dylib"),
    ("libm.tbd", "/usr/lib/libSystem.B.dylib"),
];

fn macos_stub(install_name: &str) -> String {
    format!(
        "--- !tapi-tbd\ntbd-version:     4\ntargets:         [ x86_64-macos, arm64-macos ]\n\
         install-name:    '{install_name}'\ncurrent-version: 1\ncompatibility-version: 1\n...\n"
    )
}

/// `rust-lld`, which ships with the Rust toolchain: `<sysroot>/lib/rustlib/<host>/bin/`.
fn rust_lld() -> Result<PathBuf, BuildError> {
    let rustc = |arg: &str| -> Result<String, BuildError> {
        let out = Command::new("rustc")
            .arg(arg)
            .output()
            .map_err(BuildError::run(Path::new("rustc")))?;
        Ok(String::from_utf8_lossy(&out.stdout).into_owned())
    };
    let sysroot = rustc("--print=sysroot")?;
    let verbose = rustc("-vV")?;
    let host = verbose
        .lines()
        .find_map(|l| l.strip_prefix("host: "))
        .ok_or("rustc -vV names no host")?;
    let lld = Path::new(sysroot.trim())
        .join("lib/rustlib")
        .join(host.trim())
        .join("bin/rust-lld");
    if lld.is_file() {
        Ok(lld)
    } else {
        Err(BuildError::Other(format!(
            "{} is missing: the macOS libraries are linked with the rust-lld of the Rust \
             toolchain; reinstall it with\n    rustup toolchain install stable --force\nand \
             run fmu-build again",
            lld.display()
        )))
    }
}

/// The environment that links `p` (a macOS platform) with `rust-lld` as `ld64.lld` against
/// zig's `libSystem.tbd` and [`MACOS_STUBS`]. rustc gives that linker the export list
/// (`-exported_symbols_list`: exactly the FMI functions) and `-platform_version` with the
/// target's default deployment target (macOS 10.12 on x86_64, 11.0 on arm64, the rows'
/// `min_os`); lld signs arm64 output ad hoc, as an Apple-silicon Mac requires.
fn macos_linking(
    command: &mut Command,
    p: &Platform,
    target: &Path,
    zig: &Path,
) -> Result<(), BuildError> {
    let stubs = target.join("tools").join("macos-stubs");
    std::fs::create_dir_all(&stubs).map_err(BuildError::io(&stubs))?;
    for (file, install_name) in MACOS_STUBS {
        let path = stubs.join(file);
        let text = macos_stub(install_name);
        if std::fs::read_to_string(&path).ok().as_deref() != Some(text.as_str()) {
            std::fs::write(&path, text).map_err(BuildError::io(&path))?;
        }
    }
    let libsystem = zig
        .parent()
        .expect("zig lies in its wheel's folder")
        .join("lib/libc/darwin");
    let env = p.rust_target.to_uppercase().replace('-', "_");
    command
        .env(format!("CARGO_TARGET_{env}_LINKER"), rust_lld()?)
        .env(
            format!("CARGO_TARGET_{env}_RUSTFLAGS"),
            format!(
                "-C linker-flavor=ld64.lld -C link-arg=-L{} -C link-arg=-L{}",
                stubs.display(),
                libsystem.display()
            ),
        );
    Ok(())
}

/// Builds the release cdylib for every platform in `platforms`, in one cargo invocation (cargo
/// shares the host's build scripts and proc-macros between the targets and compiles two
/// targets' crates at once on two cores), and returns each platform's library.
pub fn build(
    root: &Path,
    target: &Path,
    platforms: &[&'static Platform],
) -> Result<Vec<(&'static Platform, PathBuf)>, BuildError> {
    rust_targets(platforms)?;
    let (zigbuild, zig) = tools(target)?;
    let names: Vec<&str> = platforms.iter().map(|p| p.zig_target).collect();
    eprintln!(
        "fmu-build: building the release shared library for {}",
        names.join(", ")
    );
    let mut command = Command::new(&zigbuild);
    command
        .current_dir(root)
        .args(["zigbuild", "--release", "--lib", "-p", "rehab-fmu"]);
    for name in &names {
        command.args(["--target", name]);
    }
    for p in platforms.iter().filter(|p| p.os == Os::MacOs) {
        macos_linking(&mut command, p, target, &zig)?;
    }
    run_pinned(&mut command, &zigbuild, target, &zig, || {
        "cargo zigbuild".to_string()
    })?;
    platforms
        .iter()
        .map(|p| {
            let lib = target
                .join(p.rust_target)
                .join("release")
                .join(library_file(p));
            if lib.is_file() {
                Ok((*p, lib))
            } else {
                Err(BuildError::Missing { path: lib })
            }
        })
        .collect()
}

/// The file cargo writes for the cdylib on `p`'s operating system.
fn library_file(p: &Platform) -> String {
    match p.os {
        Os::Windows => "rehab_fmu.dll".into(),
        Os::Linux | Os::MacOs => format!("librehab_fmu.{}", p.os.library_extension()),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_missing_targets_are_named_in_the_command_that_installs_them() {
        assert_eq!(
            rustup_command(&["x86_64-pc-windows-gnu", "aarch64-apple-darwin"]),
            "rustup target add x86_64-pc-windows-gnu aarch64-apple-darwin"
        );
    }

    #[test]
    fn the_library_file_is_named_as_cargo_names_a_cdylib_there() {
        let names: Vec<String> = PLATFORMS.iter().map(library_file).collect();
        assert_eq!(
            names,
            [
                "librehab_fmu.so",
                "librehab_fmu.so",
                "rehab_fmu.dll",
                "rehab_fmu.dll",
                "librehab_fmu.dylib",
                "librehab_fmu.dylib"
            ]
        );
    }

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
