//! `cargo run --release -p fmu-build [-- --no-cosim] [--stop S] [--every N] [--figures]
//! [--set [FMU.]NAME=VALUE]... [--out DIR]`
//!
//! 1. builds the release shared library of `rehab-fmu` for every platform of
//!    `fmi_sys::platform` (see [`library`]; `FMU_PLATFORMS=host` builds only this machine's),
//! 2. writes `target/fmu/RehabController.fmu` and `target/fmu/Leg2Dof.fmu`, and their FMI 3.0
//!    twins in `target/fmu/fmi3/`, each with every platform's binary (byte-identical on every
//!    rebuild),
//! 3. writes the FMI cross-check files of the controller's open-loop run
//!    (`target/fmu/cross-check/fmus/2.0/cs/<platform>/rehab-fmu/<version>/RehabController/`,
//!    for `linux64`, `win64`, `win32` and `darwin64`),
//! 4. co-simulates the `paper` scenario through the two packaged FMUs, prints the mode timeline
//!    and the per-cycle table, and writes `target/fmu/paper.csv` (and `paper_params.csv`, the
//!    bounds the figures draw); `--set` changes a parameter of either FMU for this run,
//! 5. with `--figures`, renders the paper's figures from that CSV into `target/fmu/figures/`,
//!    and the trajectory figure from a weak-patient run on `trajectory = gait.csv`
//!    (`target/fmu/gait_weak.csv`), and packs them into `documentation/figures/` of
//!    RehabController.fmu (without the flag the archive has no figures; both ways a rebuild
//!    gives the same bytes),
//! 6. writes `target/fmu/RehabSystem.ssp`, the closed loop as an SSP 1.0 package.
//!
//! `fmu-build --tool zig|cargo-zigbuild ARGS…` runs the pinned tools instead (installing them
//! if need be): the tests cross-build their test master and a wine fixture with them.

mod archive;
mod binaries;
mod cosim;
mod crosscheck;
mod error;
mod figures;
mod fmi3;
mod library;
mod ssp;
mod universal;

use error::BuildError;
use std::path::{Path, PathBuf};
use std::process::ExitCode;

struct Args {
    cosim: bool,
    stop: Option<f64>,
    every: u64,
    figures: bool,
    settings: Vec<String>,
    out: Option<PathBuf>,
}

const USAGE: &str = "usage: fmu-build [--no-cosim] [--stop S] [--every N] [--figures] \
                     [--set [FMU.]NAME=VALUE]... [--out DIR]\n   or: fmu-build --tool \
                     zig|cargo-zigbuild ARGS... (the pinned tools, installed if need be)";

fn parse_args() -> Result<Args, String> {
    let mut a = Args {
        cosim: true,
        stop: None,
        every: 10,
        figures: false,
        settings: Vec::new(),
        out: None,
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
            "--figures" => a.figures = true,
            "--set" => a.settings.push(it.next().ok_or("--set needs NAME=VALUE")?),
            "--out" => a.out = Some(PathBuf::from(it.next().ok_or("--out needs a directory")?)),
            "-h" | "--help" => return Err(USAGE.into()),
            other => return Err(format!("unknown argument {other} (try --help)")),
        }
    }
    if a.figures && !a.cosim {
        return Err("--figures draws the co-simulation: it cannot go with --no-cosim".into());
    }
    if !a.cosim && !a.settings.is_empty() {
        return Err("--set changes the co-simulation: it cannot go with --no-cosim".into());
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

fn run() -> Result<(), BuildError> {
    let root = workspace_root();
    let mut raw = std::env::args().skip(1);
    if raw.next().as_deref() == Some("--tool") {
        let tool = raw.next().ok_or("--tool needs zig or cargo-zigbuild")?;
        let rest: Vec<String> = raw.collect();
        let here = std::env::current_dir().map_err(BuildError::io(Path::new(".")))?;
        return library::run_tool(&target_dir(&root), &here, &tool, &rest);
    }
    let args = parse_args()?;
    // Fail before the long steps when the figures cannot be rendered.
    let python = if args.figures {
        Some(figures::python(&root)?)
    } else {
        None
    };
    let platforms = library::selected()?;
    let mut built = Vec::new();
    for (platform, lib) in library::build(&root, &target_dir(&root), &platforms)? {
        let bytes = std::fs::read(&lib).map_err(BuildError::io(&lib))?;
        let bytes = binaries::reproducible(platform, bytes)
            .map_err(|e| BuildError::Other(format!("{}: {e}", lib.display())))?;
        built.push((platform, bytes));
    }
    let out = args
        .out
        .clone()
        .unwrap_or_else(|| target_dir(&root).join("fmu"));
    std::fs::create_dir_all(&out).map_err(BuildError::io(&out))?;
    let fmi2_binaries = binaries::fmi2(&built)?;
    for entry in rehab_fmu::models::REGISTRY {
        let path = archive::write_fmu(entry, &fmi2_binaries, &root, &out, &[])?;
        eprintln!("fmu-build: wrote {}", path.display());
    }
    for path in fmi3::write_all(&root, &binaries::fmi3(&built), &out)? {
        eprintln!("fmu-build: wrote {}", path.display());
    }
    if platforms.len() < fmi_sys::platform::PLATFORMS.len() {
        eprintln!(
            "fmu-build: {}: the archives carry only {}; unset it for every platform",
            library::PLATFORMS_VAR,
            platforms
                .iter()
                .map(|p| p.fmi3)
                .collect::<Vec<_>>()
                .join(", ")
        );
    }
    // By name, not by the registry's order: the paper run couples these two.
    let model = |id: &str| {
        rehab_fmu::models::find(id).ok_or_else(|| format!("the registry has no model {id}"))
    };
    let (controller, leg) = (model(ssp::CONTROLLER)?, model(ssp::LEG)?);
    let controller_fmu = out.join(format!("{}.fmu", controller.identifier()));
    let leg_fmu = out.join(format!("{}.fmu", leg.identifier()));
    if args.cosim {
        cosim::paper(
            &controller_fmu,
            &leg_fmu,
            &out,
            args.stop,
            args.every,
            &args.settings,
        )?;
    }
    if let Some(py) = python {
        let gait = cosim::gait_weak(&controller_fmu, &leg_fmu, &out, args.every, &args.settings)?;
        let csvs = [out.join("paper.csv"), gait];
        let figs = figures::render(&py, &root, &csvs, &out.join("figures"))?;
        archive::write_fmu(controller, &fmi2_binaries, &root, &out, &figs)?;
        eprintln!(
            "fmu-build: wrote {} figures into {}",
            figs.len(),
            controller_fmu.display()
        );
    }
    let folders: Vec<&str> = fmi2_binaries.iter().map(|b| b.folder).collect();
    for xc in crosscheck::write(&controller_fmu, &out, &folders)? {
        eprintln!("fmu-build: wrote the cross-check files in {}", xc.display());
    }
    let system = ssp::write(&out)?;
    eprintln!("fmu-build: wrote {}", system.display());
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
