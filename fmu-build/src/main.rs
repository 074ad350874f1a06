//! `cargo run --release -p fmu-build [-- --no-cosim] [--stop S] [--every N]`
//!
//! 1. builds the release shared library of `rehab-fmu`,
//! 2. writes `target/fmu/RehabController.fmu` and `target/fmu/Leg2Dof.fmu` (byte-identical on
//!    every rebuild),
//! 3. co-simulates the `paper` scenario through the two packaged FMUs, prints the mode timeline
//!    and the per-cycle table, and writes `target/fmu/paper.csv`.

mod archive;
mod cosim;

use std::path::{Path, PathBuf};
use std::process::{Command, ExitCode};

struct Args {
    cosim: bool,
    stop: Option<f64>,
    every: u64,
}

fn parse_args() -> Result<Args, String> {
    let mut a = Args {
        cosim: true,
        stop: None,
        every: 10,
    };
    let mut it = std::env::args().skip(1);
    while let Some(flag) = it.next() {
        match flag.as_str() {
            "--no-cosim" => a.cosim = false,
            "--stop" => {
                let v = it.next().ok_or("--stop needs a value")?;
                a.stop = Some(v.parse().map_err(|e| format!("--stop {v}: {e}"))?);
            }
            "--every" => {
                let v = it.next().ok_or("--every needs a value")?;
                a.every = v.parse().map_err(|e| format!("--every {v}: {e}"))?;
            }
            "-h" | "--help" => {
                return Err("usage: fmu-build [--no-cosim] [--stop S] [--every N]".into())
            }
            other => return Err(format!("unknown argument {other} (try --help)")),
        }
    }
    Ok(a)
}

fn workspace_root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .parent()
        .expect("fmu-build lives inside the workspace")
        .to_path_buf()
}

fn target_dir(root: &Path) -> PathBuf {
    std::env::var_os("CARGO_TARGET_DIR")
        .map(PathBuf::from)
        .unwrap_or_else(|| root.join("target"))
}

/// Build the release cdylib and return its path.
fn build_library(root: &Path) -> Result<PathBuf, String> {
    let cargo = std::env::var("CARGO").unwrap_or_else(|_| "cargo".into());
    eprintln!("fmu-build: building the release shared library");
    let status = Command::new(cargo)
        .current_dir(root)
        .args(["build", "--release", "--lib", "-p", "rehab-fmu"])
        .status()
        .map_err(|e| format!("cannot run cargo: {e}"))?;
    if !status.success() {
        return Err(format!("cargo build failed ({status})"));
    }
    let lib = target_dir(root).join("release").join("librehab_fmu.so");
    if !lib.is_file() {
        return Err(format!("{} was not built", lib.display()));
    }
    Ok(lib)
}

fn run() -> Result<(), String> {
    let args = parse_args()?;
    let root = workspace_root();
    let lib = build_library(&root)?;
    let out = target_dir(&root).join("fmu");
    std::fs::create_dir_all(&out).map_err(|e| format!("{}: {e}", out.display()))?;
    let so = std::fs::read(&lib).map_err(|e| format!("{}: {e}", lib.display()))?;
    let mut fmus = Vec::new();
    for entry in rehab_fmu::models::registry() {
        let path = archive::write_fmu(entry, &so, &root, &out)?;
        eprintln!("fmu-build: wrote {}", path.display());
        fmus.push(path);
    }
    if args.cosim {
        cosim::paper(&fmus[0], &fmus[1], &out, args.stop, args.every)?;
    }
    Ok(())
}

fn main() -> ExitCode {
    match run() {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("fmu-build: {e}");
            ExitCode::FAILURE
        }
    }
}
