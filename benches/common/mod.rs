//! What both benchmarks need of the packaged archives: where cargo put them, and a refusal to
//! measure one older than the sources it is built from (fmu-build packs the library it builds
//! for the glibc baseline, not the one `cargo bench` builds): measuring yesterday's library
//! would be worse than no figure.

use std::path::{Path, PathBuf};
use std::time::SystemTime;

/// Where cargo builds: `CARGO_TARGET_DIR` when the caller set one (relative to the package,
/// which is where cargo runs benchmarks), else the package's `target/`.
pub fn target_dir() -> PathBuf {
    std::env::var_os("CARGO_TARGET_DIR")
        .map(PathBuf::from)
        .unwrap_or_else(|| PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("target"))
}

/// The newest modification time of the files under `dir`.
fn newest(dir: &Path) -> SystemTime {
    let mut t = SystemTime::UNIX_EPOCH;
    for entry in std::fs::read_dir(dir).into_iter().flatten().flatten() {
        let path = entry.path();
        let m = if path.is_dir() {
            newest(&path)
        } else {
            entry
                .metadata()
                .and_then(|m| m.modified())
                .unwrap_or(SystemTime::UNIX_EPOCH)
        };
        t = t.max(m);
    }
    t
}

/// The archive at `path` under the target directory, refused when it is missing or older than
/// its sources.
pub fn fresh(path: impl AsRef<Path>) -> PathBuf {
    let path = target_dir().join(path);
    assert!(
        path.is_file(),
        "{} is missing: run `cargo run --release -p fmu-build -- --no-cosim` first",
        path.display()
    );
    let packed = std::fs::metadata(&path)
        .and_then(|m| m.modified())
        .expect("the archive's modification time");
    let root = PathBuf::from(env!("CARGO_MANIFEST_DIR"));
    let sources = ["src", "fmi-export/src", "fmi-sys/src"]
        .iter()
        .map(|d| newest(&root.join(d)))
        .max()
        .unwrap_or(SystemTime::UNIX_EPOCH);
    assert!(
        packed >= sources,
        "{} is older than its sources: run `cargo run --release -p fmu-build -- --no-cosim` again",
        path.display()
    );
    path
}
