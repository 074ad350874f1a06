//! `--figures`: the paper's figures rendered from the run's CSV by `scripts/figures.py`
//! (matplotlib), with the Python of the project's virtual environment `.venv` (the one the
//! test command makes from `tests/python/requirements.txt`).
//!
//! The script writes deterministic PNGs (fixed size and dpi, matplotlib's own defaults and
//! fonts, no timestamp or software metadata) and a manifest `figures.txt` (file TAB caption per
//! line), so the same run gives the same bytes and a rebuild gives the same archives.

use crate::archive::Figure;
use crate::error::BuildError;
use std::path::{Path, PathBuf};
use std::process::Command;

const HOW_TO: &str = "make it with `python3 -m venv .venv && .venv/bin/pip install -r \
                      tests/python/requirements.txt` (./scripts/test-all.sh makes it too)";

/// The virtual environment's Python, checked to import matplotlib.
pub fn python(root: &Path) -> Result<PathBuf, BuildError> {
    let py = root.join(".venv").join("bin").join("python");
    if !py.exists() {
        return Err(format!(
            "--figures renders with matplotlib from the project's Python environment, and \
             {} does not exist: {HOW_TO}",
            py.display()
        )
        .into());
    }
    let ok = Command::new(&py)
        .args(["-c", "import matplotlib"])
        .status()
        .map_err(BuildError::run(&py))?;
    if !ok.success() {
        return Err(format!(
            "--figures needs matplotlib, which {} cannot import: {HOW_TO}",
            py.display()
        )
        .into());
    }
    Ok(py)
}

/// Render the figures into `dir` and return them in the manifest's order: the paper's from
/// `csvs[0]`, and the trajectory figure from `csvs[1]` (the script's optional third argument).
pub fn render(
    py: &Path,
    root: &Path,
    csvs: &[PathBuf; 2],
    dir: &Path,
) -> Result<Vec<Figure>, BuildError> {
    let script = root.join("scripts").join("figures.py");
    eprintln!("fmu-build: rendering the figures into {}", dir.display());
    let status = Command::new(py)
        .arg(&script)
        .arg(&csvs[0])
        .arg(dir)
        .arg(&csvs[1])
        .status()
        .map_err(BuildError::run(&script))?;
    if !status.success() {
        return Err(BuildError::Tool {
            what: script.display().to_string(),
            status,
        });
    }
    let manifest = dir.join("figures.txt");
    let text = std::fs::read_to_string(&manifest).map_err(BuildError::io(&manifest))?;
    let mut figures = Vec::new();
    for line in text.lines().filter(|l| !l.trim().is_empty()) {
        let (file, caption) = line
            .split_once('\t')
            .ok_or_else(|| format!("{}: bad line {line:?}", manifest.display()))?;
        let path = dir.join(file);
        let bytes = std::fs::read(&path).map_err(BuildError::io(&path))?;
        figures.push(Figure {
            file: file.to_string(),
            caption: caption.to_string(),
            bytes,
        });
    }
    if figures.is_empty() {
        return Err(format!("{} lists no figure", manifest.display()).into());
    }
    Ok(figures)
}

#[cfg(test)]
mod tests {
    #[test]
    fn a_missing_venv_says_how_to_make_it() {
        let root = std::env::temp_dir().join(format!("fmu-build-no-venv-{}", std::process::id()));
        std::fs::create_dir_all(&root).unwrap();
        let e = super::python(&root).unwrap_err();
        std::fs::remove_dir_all(&root).ok();
        // The message is the contract here: it tells the user how to make the environment.
        let e = e.to_string();
        assert!(e.contains("--figures"), "{e}");
        assert!(e.contains("python3 -m venv .venv"), "{e}");
        assert!(e.contains("tests/python/requirements.txt"), "{e}");
    }
}
