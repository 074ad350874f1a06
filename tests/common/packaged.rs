//! The packaged FMUs, fresh: built with the packager when they are missing or older than any
//! source they are built from, so that `cargo test` works on a fresh clone and never tests a
//! stale library. Shared by the workspace's test suites that load them (the root crate's and
//! rehab-cosim's).

use std::path::{Path, PathBuf};
use std::process::Command;
use std::sync::Mutex;
use std::time::SystemTime;

/// What the packaged FMUs are built from: a file here newer than an archive means the
/// archive holds an old library or an old model description.
const SOURCES: &[&str] = &[
    "Cargo.toml",
    "Cargo.lock",
    "src",
    "fmi-export",
    "fmi-sys",
    "fmu-build",
    "scenarios",
    "trajectories",
];

fn newest(path: &Path) -> Option<(SystemTime, PathBuf)> {
    let meta = std::fs::metadata(path).ok()?;
    if meta.is_file() {
        return Some((meta.modified().ok()?, path.to_path_buf()));
    }
    std::fs::read_dir(path)
        .ok()?
        .filter_map(|e| e.ok())
        .filter(|e| e.file_name() != "target")
        .filter_map(|e| newest(&e.path()))
        .max()
}

/// The newest source file and its time, if any.
fn newest_source(root: &Path) -> Option<(SystemTime, PathBuf)> {
    SOURCES.iter().filter_map(|s| newest(&root.join(s))).max()
}

/// The platforms' folders that `archive` lacks under `binaries/` (a developer's
/// `FMU_PLATFORMS=host` build has only the host's): the tests always test every platform.
fn missing_platforms(archive: &Path, fmi3: bool) -> Result<Vec<&'static str>, String> {
    let file = std::fs::File::open(archive).map_err(|e| format!("{}: {e}", archive.display()))?;
    let zip = zip::ZipArchive::new(file).map_err(|e| format!("{}: {e}", archive.display()))?;
    let folders: Vec<&'static str> = if fmi3 {
        fmi_sys::platform::PLATFORMS
            .iter()
            .map(|p| p.fmi3)
            .collect()
    } else {
        fmi_sys::platform::fmi2_folders()
            .into_iter()
            .map(|f| f.0)
            .collect()
    };
    Ok(folders
        .into_iter()
        .filter(|f| {
            let prefix = format!("binaries/{f}/");
            !zip.file_names().any(|n| n.starts_with(&prefix))
        })
        .collect())
}

/// Is every packaged FMU (FMI 2.0 and FMI 3.0) there, with every platform's binary, and newer
/// than every source?
fn packaged_and_fresh(root: &Path) -> Result<(), String> {
    let source = newest_source(root);
    let archives = ["RehabController", "Leg2Dof"].into_iter().flat_map(|name| {
        [
            (fmu_dir(root).join(format!("{name}.fmu")), false),
            (fmu_dir(root).join("fmi3").join(format!("{name}.fmu")), true),
        ]
    });
    for (path, fmi3) in archives {
        let built = std::fs::metadata(&path)
            .and_then(|m| m.modified())
            .map_err(|_| format!("{} is missing", path.display()))?;
        if let Some((changed, file)) = &source {
            if *changed > built {
                return Err(format!(
                    "{} is older than {}",
                    path.display(),
                    file.display()
                ));
            }
        }
        let missing = missing_platforms(&path, fmi3)?;
        if !missing.is_empty() {
            return Err(format!(
                "{} has no binary for {}",
                path.display(),
                missing.join(", ")
            ));
        }
    }
    Ok(())
}

/// Builds the FMUs with the packager (`cargo run --release -p fmu-build -- --no-cosim`) when
/// they are missing or older than their sources, once per test binary: so that `cargo test`
/// works on a fresh clone, and never tests a stale library.
fn ensure_packaged(root: &Path) {
    static CHECKED: Mutex<bool> = Mutex::new(false);
    let mut checked = CHECKED.lock().unwrap_or_else(|p| p.into_inner());
    if *checked {
        return;
    }
    if let Err(why) = packaged_and_fresh(root) {
        eprintln!("{why}: building the FMUs (cargo run --release -p fmu-build -- --no-cosim)");
        let status = Command::new(env!("CARGO"))
            .current_dir(root)
            .args([
                "run",
                "--release",
                "--quiet",
                "-p",
                "fmu-build",
                "--",
                "--no-cosim",
            ])
            // every platform, whatever a developer's shell limits the build to
            .env_remove("FMU_PLATFORMS")
            .status()
            .expect("cargo runs");
        assert!(status.success(), "fmu-build failed ({status})");
        if let Err(why) = packaged_and_fresh(root) {
            panic!("after fmu-build: {why}");
        }
    }
    *checked = true;
}

/// The workspace root: the directory that holds the packager.
pub fn workspace_root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .ancestors()
        .find(|d| d.join("fmu-build").is_dir())
        .expect("the tests run inside the workspace")
        .to_path_buf()
}

/// `target/fmu/<name>.fmu` (or under `CARGO_TARGET_DIR`), built first if need be.
pub fn packaged(name: &str) -> PathBuf {
    let root = workspace_root();
    ensure_packaged(&root);
    fmu_dir(&root).join(format!("{name}.fmu"))
}

/// `target/fmu/fmi3/<name>.fmu`, the FMI 3.0 archive, built first if need be (the packager
/// writes both versions' archives at once).
pub fn packaged_fmi3(name: &str) -> PathBuf {
    let root = workspace_root();
    ensure_packaged(&root);
    fmu_dir(&root).join("fmi3").join(format!("{name}.fmu"))
}

fn fmu_dir(root: &Path) -> PathBuf {
    std::env::var_os("CARGO_TARGET_DIR")
        .map(|d| root.join(d))
        .unwrap_or_else(|| root.join("target"))
        .join("fmu")
}
