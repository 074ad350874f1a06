//! The FMI 3.0 FMUs: `<out>/fmi3/<identifier>.fmu`, with the FMI 3.0 modelDescription.xml,
//! the same libraries as the FMI 2.0 archives (each exports both versions' functions) under
//! the FMI 3.0 platform tuples (`binaries/x86_64-linux/`, `binaries/aarch64-darwin/`, …) and
//! the same documentation, terminals and resources.

use super::archive;
use super::binaries::Binary;
use super::error::BuildError;
use std::path::{Path, PathBuf};

/// The archive's entries with the FMI 3.0 model description.
fn fmi3_entries(
    entry: &fmi_export::ModelEntry,
    entries: Vec<archive::Entry>,
) -> Result<Vec<archive::Entry>, BuildError> {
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
            } else {
                (path, bytes, exec)
            })
        })
        .collect()
}

/// Writes `<out>/fmi3/<identifier>.fmu` for every model, with `binaries`.
pub fn write_all(root: &Path, binaries: &[Binary], out: &Path) -> Result<Vec<PathBuf>, BuildError> {
    let dir = out.join("fmi3");
    std::fs::create_dir_all(&dir).map_err(BuildError::io(&dir))?;
    let mut written = Vec::new();
    for entry in rehab_fmu::models::REGISTRY {
        let files = fmi3_entries(entry, archive::contents(entry, binaries, root, &[])?)?;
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
        let binary = Binary {
            folder: "x86_64-linux",
            extension: "so",
            bytes: b"ELF".to_vec(),
        };
        let files = fmi3_entries(
            entry,
            archive::contents(entry, &[binary], root, &[]).unwrap(),
        )
        .unwrap();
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
