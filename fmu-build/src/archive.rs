//! Writing an .fmu: a zip with `modelDescription.xml`, the binaries, the documentation, the
//! terminals and icons, and the resources. Entries are sorted, stamped with the zip epoch and
//! given fixed permissions, so the same inputs always give the same bytes.

use crate::binaries::Binary;
use crate::error::BuildError;
use fmi_export::ModelEntry;
use std::io::Write;
use std::path::{Path, PathBuf};
use zip::write::SimpleFileOptions;
use zip::{CompressionMethod, DateTime, ZipWriter};

/// A rendered figure of the paper run, placed in `documentation/figures/` of the controller.
#[derive(Debug, Clone, PartialEq)]
pub struct Figure {
    /// file name, e.g. `fig08_modes.png`
    pub file: String,
    /// one-line caption (plain text)
    pub caption: String,
    pub bytes: Vec<u8>,
}

fn documentation_prose(identifier: &str) -> &'static str {
    match identifier {
        "RehabController" => include_str!("../doc/RehabController.html"),
        "Leg2Dof" => include_str!("../doc/Leg2Dof.html"),
        _ => "",
    }
}

fn escape(text: &str) -> String {
    text.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

/// The documentation section that shows the figures (empty without figures).
fn figures_html(figures: &[Figure]) -> String {
    if figures.is_empty() {
        return String::new();
    }
    let mut html = String::from(
        "\n<h2>The paper's run</h2>\n<p>Rendered from the co-simulation of this FMU with \
         Leg2Dof (scenario <code>paper</code>, Gauss-Seidel, h = 1 ms, 280 s) by the build that \
         packaged it; the last figure from a 120 s run of the <code>weak</code> patient on \
         <code>trajectory = gait.csv</code>. Shaded: the mode (red safety-stop, blue \
         robot-dominant, green patient-dominant).</p>\n",
    );
    for f in figures {
        html.push_str(&format!(
            "<figure><img src=\"figures/{0}\" alt=\"{1}\" style=\"max-width:100%\">\
             <figcaption>{1}</figcaption></figure>\n",
            escape(&f.file),
            escape(&f.caption)
        ));
    }
    html
}

/// (path in the archive, bytes, executable?)
pub type Entry = (String, Vec<u8>, bool);

pub(crate) fn contents(
    entry: &ModelEntry,
    binaries: &[Binary],
    root: &Path,
    figures: &[Figure],
) -> Result<Vec<Entry>, BuildError> {
    let id = entry.identifier();
    let prose = format!("{}{}", documentation_prose(id), figures_html(figures));
    let mut files = vec![
        (
            "modelDescription.xml".to_string(),
            entry
                .model_description()
                .map_err(BuildError::Model)?
                .into_bytes(),
            false,
        ),
        (
            "documentation/index.html".to_string(),
            entry.documentation_html(&prose).into_bytes(),
            false,
        ),
    ];
    for b in binaries {
        let path = format!("binaries/{}/{id}.{}", b.folder, b.extension);
        files.push((path, b.bytes.clone(), true));
    }
    for (path, bytes) in entry.terminals_and_icons(rehab_fmu::models::terminals::CONTRACT)? {
        files.push((path, bytes, false));
    }
    for f in figures {
        files.push((
            format!("documentation/figures/{}", f.file),
            f.bytes.clone(),
            false,
        ));
    }
    // The scenarios are the leg's; the trajectory tables ship in both FMUs' resources.
    if id == "Leg2Dof" {
        resources(&root.join("scenarios"), "toml", &mut files)?;
    }
    resources(&root.join("trajectories"), "csv", &mut files)?;
    Ok(files)
}

/// Every `*.<ext>` file of `dir` as `resources/<name>`, in name order.
fn resources(dir: &Path, ext: &str, files: &mut Vec<Entry>) -> Result<(), BuildError> {
    let mut names: Vec<PathBuf> = std::fs::read_dir(dir)
        .map_err(BuildError::io(dir))?
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.extension().is_some_and(|x| x == ext))
        .collect();
    names.sort();
    for p in names {
        let bytes = std::fs::read(&p).map_err(BuildError::io(&p))?;
        let name = p
            .file_name()
            .expect("a file")
            .to_string_lossy()
            .into_owned();
        files.push((format!("resources/{name}"), bytes, false));
    }
    Ok(())
}

/// A deterministic zip of `files`: sorted by name, zip-epoch timestamps, fixed permissions.
/// Entries for which `stored` is true are not compressed again (archives inside archives).
pub fn zip_bytes(
    mut files: Vec<Entry>,
    stored: impl Fn(&str) -> bool,
) -> Result<Vec<u8>, BuildError> {
    files.sort_by(|a, b| a.0.cmp(&b.0));
    let mut buf = std::io::Cursor::new(Vec::new());
    {
        let mut zip = ZipWriter::new(&mut buf);
        for (name, bytes, exec) in files {
            let method = if stored(&name) {
                CompressionMethod::Stored
            } else {
                CompressionMethod::Deflated
            };
            let options = SimpleFileOptions::default()
                .compression_method(method)
                .last_modified_time(DateTime::default())
                .unix_permissions(if exec { 0o755 } else { 0o644 });
            let failed = |source| BuildError::Zip {
                entry: Some(name.clone()),
                source,
            };
            zip.start_file(name.as_str(), options).map_err(failed)?;
            zip.write_all(&bytes)
                .map_err(|e| failed(zip::result::ZipError::Io(e)))?;
        }
        zip.finish().map_err(|source| BuildError::Zip {
            entry: None,
            source,
        })?;
    }
    Ok(buf.into_inner())
}

/// Write `<out>/<identifier>.fmu`; `figures` go into `documentation/figures/` and are shown
/// on the documentation page.
pub fn write_fmu(
    entry: &ModelEntry,
    binaries: &[Binary],
    root: &Path,
    out: &Path,
    figures: &[Figure],
) -> Result<PathBuf, BuildError> {
    let path = out.join(format!("{}.fmu", entry.identifier()));
    let bytes = zip_bytes(contents(entry, binaries, root, figures)?, |_| false)?;
    std::fs::write(&path, bytes).map_err(BuildError::io(&path))?;
    Ok(path)
}
