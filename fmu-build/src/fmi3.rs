//! The FMI 3.0 FMUs: the same models built a second time with the `fmi3` feature, so that the
//! binary exports the FMI 3.0 API only, into a target directory of its own (`<target>/fmi3`),
//! so that the two builds never overwrite each other; then `<out>/fmi3/<identifier>.fmu`, with
//! the FMI 3.0 modelDescription.xml, the binary under the FMI 3.0 platform tuple
//! (`binaries/x86_64-linux/`) and the same documentation, terminals and resources as the
//! FMI 2.0 archive.

use super::archive;
use super::error::BuildError;
use super::library::{self, TRIPLE, ZIG_TARGET};
use std::path::{Path, PathBuf};
use std::process::Command;

/// The FMI 3.0 platform tuple of the binary.
pub const PLATFORM: &str = "x86_64-linux";

/// Build the FMI 3.0 shared library (glibc 2.17 baseline, as the FMI 2.0 one) and return its path.
fn build(root: &Path, target: &Path) -> Result<PathBuf, BuildError> {
    let (zigbuild, zig) = library::tools(target)?;
    let own = target.join("fmi3");
    eprintln!("fmu-build: building the FMI 3.0 shared library for {ZIG_TARGET}");
    let status = Command::new(&zigbuild)
        .current_dir(root)
        .args(["zigbuild", "--release", "--lib", "-p", "rehab-fmu"])
        .args(["--features", "fmi3", "--target"])
        .arg(ZIG_TARGET)
        .arg("--target-dir")
        .arg(&own)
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
            what: "cargo zigbuild --features fmi3".into(),
            status,
        });
    }
    let lib = own
        .join(TRIPLE)
        .join("release")
        .join(rehab_fmu::SHARED_LIBRARY);
    if !lib.is_file() {
        return Err(BuildError::Missing { path: lib });
    }
    Ok(lib)
}

/// The FMI 2.0 archive's entries, turned into the FMI 3.0 ones.
fn fmi3_entries(
    entry: &fmi_export::ModelEntry,
    entries: Vec<archive::Entry>,
) -> Result<Vec<archive::Entry>, BuildError> {
    let id = entry.identifier();
    let fmi2_binary = format!("binaries/linux64/{id}.so");
    entries
        .into_iter()
        .map(|(path, bytes, exec)| {
            Ok(if path == "modelDescription.xml" {
                (
                    path,
                    entry
                        .model_description_fmi3()
                        .map_err(BuildError::Model)?
                        .into_bytes(),
                    exec,
                )
            } else if path == fmi2_binary {
                (format!("binaries/{PLATFORM}/{id}.so"), bytes, exec)
            } else {
                (path, bytes, exec)
            })
        })
        .collect()
}

/// Builds the FMI 3.0 binary and writes `<out>/fmi3/<identifier>.fmu` for every model.
pub fn write_all(root: &Path, target: &Path, out: &Path) -> Result<Vec<PathBuf>, BuildError> {
    let lib = build(root, target)?;
    let so = std::fs::read(&lib).map_err(BuildError::io(&lib))?;
    let dir = out.join("fmi3");
    std::fs::create_dir_all(&dir).map_err(BuildError::io(&dir))?;
    let mut written = Vec::new();
    for entry in rehab_fmu::models::REGISTRY {
        let files = fmi3_entries(entry, archive::contents(entry, &so, root, &[])?)?;
        let path = dir.join(format!("{}.fmu", entry.identifier()));
        let bytes = archive::zip_bytes(files, |_| false)?;
        std::fs::write(&path, bytes).map_err(BuildError::io(&path))?;
        written.push(path);
    }
    Ok(written)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_fmi3_archive_has_the_fmi3_description_and_platform_tuple() {
        let entry = rehab_fmu::models::find("Leg2Dof").unwrap();
        let root = Path::new(env!("CARGO_MANIFEST_DIR")).parent().unwrap();
        let files =
            fmi3_entries(entry, archive::contents(entry, b"ELF", root, &[]).unwrap()).unwrap();
        let names: Vec<&str> = files.iter().map(|f| f.0.as_str()).collect();
        assert!(
            names.contains(&"binaries/x86_64-linux/Leg2Dof.so"),
            "{names:?}"
        );
        assert!(
            !names.iter().any(|n| n.starts_with("binaries/linux64")),
            "{names:?}"
        );
        assert!(names.contains(&"documentation/index.html"));
        assert!(names.iter().any(|n| n.starts_with("resources/")));
        let xml = &files
            .iter()
            .find(|f| f.0 == "modelDescription.xml")
            .unwrap()
            .1;
        assert!(String::from_utf8_lossy(xml).contains("fmiVersion=\"3.0\""));
    }
}
