//! Link arguments of the FMUs' shared library that rustc does not give when zig links it
//! (cargo-zigbuild, which the packager builds every platform with):
//!
//! - **Windows**: rustc limits a cdylib's exports with a module-definition file (`list.def`),
//!   which cargo-zigbuild drops because zig's linker refused it as rustc passes it
//!   (`-Wl,<path>`). Without any export list the MinGW linker exports every global symbol
//!   (some 2,700 of Rust's internals). The same list, written here from the one declaration of
//!   the FMI function names and given to zig as an input file, exports exactly those.
//! - **macOS**: without `-install_name` the linker records the output's absolute path (the
//!   build machine's target directory) as the dylib's id; `@rpath/<file>` depends on no path.
//!   `-dead_strip_dylibs` drops the load commands of dylibs the library takes no symbol from:
//!   Rust's `libc` crate links `libiconv` for functions the library never calls.
//!
//! Other linkers (a native MinGW or Apple toolchain) get rustc's own arguments as well; these
//! say the same. The packager links macOS with `rust-lld` (`ld64.lld`), which takes these
//! arguments as they are; a C compiler driving the linker takes them after `-Wl,`.

use std::path::PathBuf;

fn main() {
    println!("cargo:rerun-if-changed=build.rs");
    println!("cargo:rerun-if-env-changed=RUSTC_LINKER");
    let os = std::env::var("CARGO_CFG_TARGET_OS").unwrap_or_default();
    // the [lib] name, as rustc names the file
    let lib = format!("lib{}", env!("CARGO_PKG_NAME").replace('-', "_"));
    match os.as_str() {
        "windows" => {
            let mut def = String::from("EXPORTS\n");
            for name in fmi_sys::fmi2::FUNCTION_NAMES
                .iter()
                .chain(fmi_sys::fmi3::FUNCTION_NAMES)
            {
                def.push_str("    ");
                def.push_str(name);
                def.push('\n');
            }
            let path = PathBuf::from(std::env::var_os("OUT_DIR").expect("cargo sets OUT_DIR"))
                .join("fmi.def");
            std::fs::write(&path, def).expect("OUT_DIR is writable");
            println!("cargo:rustc-cdylib-link-arg={}", path.display());
        }
        "macos" => {
            let id = format!("@rpath/{lib}.dylib");
            let lld = std::env::var("RUSTC_LINKER").is_ok_and(|l| {
                std::path::Path::new(&l)
                    .file_name()
                    .is_some_and(|n| n.to_string_lossy().contains("lld"))
            });
            if lld {
                for arg in ["-install_name", &id, "-dead_strip_dylibs"] {
                    println!("cargo:rustc-cdylib-link-arg={arg}");
                }
            } else {
                println!("cargo:rustc-cdylib-link-arg=-Wl,-install_name,{id}");
                println!("cargo:rustc-cdylib-link-arg=-Wl,-dead_strip_dylibs");
            }
        }
        _ => {}
    }
}
