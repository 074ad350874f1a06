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
