//! Writing an .fmu: a zip with `modelDescription.xml`, the binary, the documentation and the
//! resources. Entries are sorted, stamped with the zip epoch and given fixed permissions, so the
//! same inputs always give the same bytes.

use rehab_fmu::fmi::ModelEntry;
use std::io::Write;
use std::path::{Path, PathBuf};
use zip::write::SimpleFileOptions;
use zip::{CompressionMethod, DateTime, ZipWriter};

fn documentation_prose(identifier: &str) -> &'static str {
    match identifier {
        "RehabController" => include_str!("../doc/RehabController.html"),
        "Leg2Dof" => include_str!("../doc/Leg2Dof.html"),
        _ => "",
    }
}

/// (path in the archive, bytes, executable?)
fn contents(
    entry: &ModelEntry,
    so: &[u8],
    root: &Path,
) -> Result<Vec<(String, Vec<u8>, bool)>, String> {
    let id = entry.identifier();
    let mut files = vec![
        (
            "modelDescription.xml".to_string(),
            entry.model_description()?.into_bytes(),
            false,
        ),
        (format!("binaries/linux64/{id}.so"), so.to_vec(), true),
        (
            "documentation/index.html".to_string(),
            entry
                .documentation_html(documentation_prose(id))
                .into_bytes(),
            false,
        ),
    ];
    if id == "Leg2Dof" {
        let dir = root.join("scenarios");
        let mut names: Vec<PathBuf> = std::fs::read_dir(&dir)
            .map_err(|e| format!("{}: {e}", dir.display()))?
            .filter_map(|e| e.ok().map(|e| e.path()))
            .filter(|p| p.extension().is_some_and(|x| x == "toml"))
            .collect();
        names.sort();
        for p in names {
            let bytes = std::fs::read(&p).map_err(|e| format!("{}: {e}", p.display()))?;
            let name = p
                .file_name()
                .expect("a file")
                .to_string_lossy()
                .into_owned();
            files.push((format!("resources/{name}"), bytes, false));
        }
    }
    files.sort_by(|a, b| a.0.cmp(&b.0));
    Ok(files)
}

pub fn write_fmu(
    entry: &ModelEntry,
    so: &[u8],
    root: &Path,
    out: &Path,
) -> Result<PathBuf, String> {
    let path = out.join(format!("{}.fmu", entry.identifier()));
    let mut buf = std::io::Cursor::new(Vec::new());
    {
        let mut zip = ZipWriter::new(&mut buf);
        for (name, bytes, exec) in contents(entry, so, root)? {
            let options = SimpleFileOptions::default()
                .compression_method(CompressionMethod::Deflated)
                .last_modified_time(DateTime::default())
                .unix_permissions(if exec { 0o755 } else { 0o644 });
            zip.start_file(name.as_str(), options)
                .map_err(|e| format!("zip {name}: {e}"))?;
            zip.write_all(&bytes)
                .map_err(|e| format!("zip {name}: {e}"))?;
        }
        zip.finish().map_err(|e| format!("zip: {e}"))?;
    }
    std::fs::write(&path, buf.into_inner()).map_err(|e| format!("{}: {e}", path.display()))?;
    Ok(path)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn workspace_root() -> PathBuf {
        Path::new(env!("CARGO_MANIFEST_DIR"))
            .parent()
            .unwrap()
            .to_path_buf()
    }

    #[test]
    fn the_same_inputs_give_the_same_bytes() {
        let root = workspace_root();
        let so = b"\x7fELF stand-in for the shared library".to_vec();
        let dirs = [0, 1].map(|i| {
            let d = std::env::temp_dir().join(format!("fmu-build-det-{}-{i}", std::process::id()));
            std::fs::create_dir_all(&d).unwrap();
            d
        });
        for entry in rehab_fmu::models::registry() {
            let a = std::fs::read(write_fmu(entry, &so, &root, &dirs[0]).unwrap()).unwrap();
            let b = std::fs::read(write_fmu(entry, &so, &root, &dirs[1]).unwrap()).unwrap();
            assert_eq!(a, b, "{}", entry.identifier());
            // and the archive holds what an importer looks for, with '/' separators
            let mut zip = zip::ZipArchive::new(std::io::Cursor::new(a)).unwrap();
            let names: Vec<String> = (0..zip.len())
                .map(|i| zip.by_index(i).unwrap().name().to_string())
                .collect();
            let id = entry.identifier();
            for want in [
                "modelDescription.xml".to_string(),
                format!("binaries/linux64/{id}.so"),
                "documentation/index.html".to_string(),
            ] {
                assert!(names.contains(&want), "{id}: {names:?}");
            }
            assert!(names
                .iter()
                .all(|n| !n.starts_with('/') && !n.starts_with('.')));
            if id == "Leg2Dof" {
                assert!(
                    names.contains(&"resources/paper.toml".to_string()),
                    "{names:?}"
                );
            }
        }
        for d in dirs {
            std::fs::remove_dir_all(d).unwrap();
        }
    }
}
