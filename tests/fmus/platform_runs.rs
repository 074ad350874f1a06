//! The paper's 280 s on every platform this Linux machine can run (and 30 s of a trajectory
//! table from the archive's resources on the FMI 2.0 ones), through the project's own
//! importer: the test master (`rehab-cosim/examples/couple.rs`, on fmi-import) cross-built with the
//! pinned cargo-zigbuild for each platform, run there, loading that platform's binary from
//! the packaged archives, and compared with the same run on x86_64 Linux:
//!
//! | platform | archives | run by |
//! | --- | --- | --- |
//! | x86_64-linux | FMI 2.0 (`linux64`), FMI 3.0 | this machine: the reference |
//! | x86_64-windows | FMI 2.0 (`win64`), FMI 3.0 | wine (64-bit prefix) |
//! | x86-windows | FMI 2.0 (`win32`), FMI 3.0 | wine (32-bit prefix) |
//! | aarch64-linux | FMI 3.0 (FMI 2.0 names no aarch64 folder) | qemu-user, glibc of Debian's `libc6-arm64-cross` |
//!
//! Compared: the controller's mode at every step (the switch samples), the number of steps and
//! of warnings, and every output column of both FMUs (a hash of every step's bits, and every
//! 10th step's values). The switch samples, steps and warnings must be the reference's always.
//! Every column must be the reference's bit for bit when the product computes its elementary
//! functions with the pure-Rust `libm` crate (a dependency of the root crate); with the
//! platform's own libm the columns differ by what that libm's last bits make of the closed loop
//! (measured: up to 6·10⁻⁵ rad in the joint angles under wine, 10⁻¹³ in λ(L) on aarch64), and
//! the test prints, for each column, how far.
//!
//! Where wine and qemu are not Windows and an ARM machine:
//! - wine 8 has no `bcryptprimitives.dll` (`ProcessPrng`, in every Windows 10), which Rust's
//!   standard library imports; the runs put a test-only stand-in beside the test master
//!   (`tests/fmus/platform_runs/bcryptprimitives.c`, built here with `zig cc`, never shipped). On
//!   32-bit wine's own stub of that DLL lacks the function and would win, so the run says
//!   `WINEDLLOVERRIDES=bcryptprimitives=n`. The product's DLLs import it as on Windows: the
//!   test changes the machine, never the binaries.
//! - the C runtime and math library a Windows DLL calls are wine's (its `ucrtbase`), not
//!   Microsoft's, and qemu runs aarch64 code on an emulated CPU with Debian's aarch64 glibc;
//!   results computed with the platform's libm are that libm's.
//! - macOS cannot run here: its binaries are inspected only (`platform_binaries.rs`).
//!
//! The runners are Debian packages; `scripts/platform-runners.sh` installs them (the test
//! command runs it first) and this test fails, naming that script's command, where one is
//! missing.

use crate::common;

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::process::Command;

/// What installs every runner, as root on Debian.
const INSTALL: &str = "dpkg --add-architecture i386 && apt-get update && apt-get install -y \
                       wine wine64 wine32:i386 qemu-user-static libc6-arm64-cross";
/// The aarch64 glibc that qemu's `-L` loads the test master's libraries from.
const ARM64_SYSROOT: &str = "/usr/aarch64-linux-gnu";

#[derive(Debug, Clone, Copy, PartialEq)]
enum How {
    Native,
    Wine { win32: bool },
    Qemu,
}

/// One platform this machine runs: its FMI 3.0 tuple, the Rust target the test master is
/// built for, and how it runs.
struct Runner {
    platform: &'static str,
    zig_target: &'static str,
    rust_target: &'static str,
    how: How,
    fmi2: bool,
}

const RUNNERS: [Runner; 4] = [
    Runner {
        platform: "x86_64-linux",
        zig_target: "x86_64-unknown-linux-gnu.2.17",
        rust_target: "x86_64-unknown-linux-gnu",
        how: How::Native,
        fmi2: true,
    },
    Runner {
        platform: "x86_64-windows",
        zig_target: "x86_64-pc-windows-gnu",
        rust_target: "x86_64-pc-windows-gnu",
        how: How::Wine { win32: false },
        fmi2: true,
    },
    Runner {
        platform: "x86-windows",
        zig_target: "i686-pc-windows-gnu",
        rust_target: "i686-pc-windows-gnu",
        how: How::Wine { win32: true },
        fmi2: true,
    },
    Runner {
        platform: "aarch64-linux",
        zig_target: "aarch64-unknown-linux-gnu.2.17",
        rust_target: "aarch64-unknown-linux-gnu",
        how: How::Qemu,
        fmi2: false,
    },
];

fn target_dir(root: &Path) -> PathBuf {
    std::env::var_os("CARGO_TARGET_DIR")
        .map(|d| root.join(d))
        .unwrap_or_else(|| root.join("target"))
}

/// `fmu-build --tool TOOL ARGS…`: the pinned zig or cargo-zigbuild, run in `dir`.
fn tool(root: &Path, dir: &Path, tool: &str, args: &[&str]) {
    let status = Command::new(env!("CARGO"))
        .current_dir(dir)
        .args(["run", "--release", "--quiet", "--manifest-path"])
        .arg(root.join("fmu-build").join("Cargo.toml"))
        .args(["--", "--tool", tool])
        .args(args)
        .status()
        .expect("cargo runs");
    assert!(
        status.success(),
        "fmu-build --tool {tool} {args:?}: {status}"
    );
}

fn on_path(program: &str) -> bool {
    std::env::var_os("PATH")
        .is_some_and(|paths| std::env::split_paths(&paths).any(|d| d.join(program).is_file()))
}

/// Every runner is there, or the test fails saying how to install it.
fn require_runners() {
    let mut missing = Vec::new();
    for program in ["wine", "qemu-aarch64-static"] {
        if !on_path(program) {
            missing.push(program.to_string());
        }
    }
    if !Path::new("/usr/lib/wine/wine").exists() {
        missing.push("wine32:i386 (/usr/lib/wine/wine)".into());
    }
    if !Path::new(ARM64_SYSROOT)
        .join("lib/ld-linux-aarch64.so.1")
        .exists()
    {
        missing.push(format!("libc6-arm64-cross ({ARM64_SYSROOT})"));
    }
    assert!(
        missing.is_empty(),
        "the platform runners are missing ({}): run ./scripts/platform-runners.sh, or as \
         root\n    {INSTALL}",
        missing.join(", ")
    );
}

/// `/a/b` as wine's `Z:` drive names it.
fn wine_path(path: &Path) -> String {
    format!("Z:{}", path.display()).replace('/', "\\")
}

/// One run of the test master: its label, the runner, the pair of archives (controller,
/// leg) and the test master's options.
type Job<'a> = (String, &'static Runner, (&'a Path, &'a Path), &'a [&'a str]);

/// Every job's output and wall time, in the jobs' order, run two at a time: the emulated
/// runs (qemu's, the slowest, then wine's) start first, so that the last to finish is short.
fn run_all(root: &Path, work: &Path, jobs: &[Job<'_>]) -> Vec<(String, f64)> {
    let mut order: Vec<usize> = (0..jobs.len()).collect();
    order.sort_by_key(|&i| match jobs[i].1.how {
        How::Qemu => 0,
        How::Wine { .. } => 1,
        How::Native => 2,
    });
    let next = std::sync::atomic::AtomicUsize::new(0);
    let done = std::sync::Mutex::new(vec![None; jobs.len()]);
    std::thread::scope(|scope| {
        for _ in 0..2 {
            scope.spawn(|| loop {
                let k = next.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
                let Some(&i) = order.get(k) else {
                    return;
                };
                let (label, runner, pair, extra) = &jobs[i];
                let started = std::time::Instant::now();
                let text = run(root, work, runner, *pair, extra, label);
                let took = started.elapsed().as_secs_f64();
                done.lock().unwrap()[i] = Some((text, took));
            });
        }
    });
    let done = done.into_inner().unwrap();
    done.into_iter()
        .map(|d| d.expect("every run finished"))
        .collect()
}

/// Runs the test master on `runner` for one pair of archives, with the test master's options
/// `extra`, and returns what it wrote.
fn run(
    root: &Path,
    work: &Path,
    runner: &Runner,
    (controller, leg): (&Path, &Path),
    extra: &[&str],
    label: &str,
) -> String {
    let exe_name = match runner.how {
        How::Wine { .. } => "couple.exe",
        How::Native | How::Qemu => "couple",
    };
    let built = target_dir(root)
        .join(runner.rust_target)
        .join("release")
        .join("examples")
        .join(exe_name);
    let out = work.join(format!("{label}.txt"));
    let _ = std::fs::remove_file(&out);
    let mut command = match runner.how {
        How::Native => {
            let mut c = Command::new(&built);
            c.arg(controller).arg(leg).arg(&out).args(extra);
            c
        }
        How::Qemu => {
            let mut c = Command::new("qemu-aarch64-static");
            c.args(["-L", ARM64_SYSROOT])
                .arg(&built)
                .arg(controller)
                .arg(leg)
                .arg(&out)
                .args(extra);
            c
        }
        How::Wine { win32 } => {
            // the stand-in DLL lies beside the program, which Windows' loader searches first
            // one copy per run, since two runs of one platform may be under way at once
            let dir = work.join(runner.platform);
            let exe = dir.join(format!("couple-{label}.exe"));
            std::fs::copy(&built, &exe).unwrap();
            let prefix = work.join(if win32 { "wine32" } else { "wine64" });
            let mut c = Command::new("wine");
            c.env("WINEPREFIX", &prefix)
                .env("WINEARCH", if win32 { "win32" } else { "win64" })
                .env("WINEDEBUG", "-all")
                .arg(wine_path(&exe))
                .arg(wine_path(controller))
                .arg(wine_path(leg))
                .arg(wine_path(&out))
                .args(extra);
            if win32 {
                c.env("WINEDLLOVERRIDES", "bcryptprimitives=n");
            }
            c
        }
    };
    let mut output = command.output().expect("the runner starts");
    if !output.status.success()
        && output.stderr.is_empty()
        && matches!(runner.how, How::Wine { .. })
    {
        // Once in many full runs wine has exited 1 before the program said a word (the test
        // master prints every failure of its own, and a panic prints too): wine could not
        // start it. That one case is run again, once, and said; a failure of the program
        // fails as before.
        eprintln!(
            "{label}: wine exited {} without a word: run again once",
            output.status
        );
        output = command.output().expect("the runner starts");
    }
    assert!(
        output.status.success(),
        "{label}: {}\n{}",
        output.status,
        String::from_utf8_lossy(&output.stderr)
    );
    std::fs::read_to_string(&out).unwrap_or_else(|e| {
        panic!(
            "{label}: no output ({e}); stderr:\n{}",
            String::from_utf8_lossy(&output.stderr)
        )
    })
}

/// A run as the test master wrote it.
#[derive(Debug, Default)]
struct Digest {
    platform: String,
    columns: Vec<String>,
    modes: Vec<(u64, String)>,
    hashes: BTreeMap<String, String>,
    rows: Vec<(u64, Vec<f64>)>,
    end: String,
}

fn parse(text: &str) -> Digest {
    let mut d = Digest::default();
    for line in text.lines() {
        let (kind, rest) = line.split_once(' ').unwrap_or((line, ""));
        let mut words = rest.split(' ');
        match kind {
            "platform" => d.platform = rest.to_string(),
            "columns" => d.columns = words.map(str::to_string).collect(),
            "mode" => d.modes.push((
                words.next().unwrap().parse().unwrap(),
                words.next().unwrap().to_string(),
            )),
            "hash" => {
                d.hashes.insert(
                    words.next().unwrap().to_string(),
                    words.next().unwrap().to_string(),
                );
            }
            "row" => {
                let k = words.next().unwrap().parse().unwrap();
                d.rows
                    .push((k, words.map(|v| v.parse().unwrap()).collect()));
            }
            "end" => d.end = rest.to_string(),
            other => panic!("an unknown record {other}"),
        }
    }
    d
}

/// How far a run is from the reference: the columns whose bits differ in some step, and the
/// largest difference of each over the recorded rows.
fn distance(reference: &Digest, run: &Digest) -> Vec<(String, f64)> {
    let mut out = Vec::new();
    for (i, column) in reference.columns.iter().enumerate() {
        if reference.hashes[column] == run.hashes[column] {
            continue;
        }
        let largest = reference
            .rows
            .iter()
            .zip(&run.rows)
            .map(|((_, a), (_, b))| (a[i] - b[i]).abs())
            .fold(0.0, f64::max);
        out.push((column.clone(), largest));
    }
    out
}

/// Does the product compute sin, cos, exp, … with the pure-Rust `libm` crate (the same digits
/// on every platform), rather than with the platform's C library?
fn pure_rust_libm(root: &Path) -> bool {
    declares_libm(&std::fs::read_to_string(root.join("Cargo.toml")).expect("the root manifest"))
}

/// Does a manifest's `[dependencies]` table name `libm`?
fn declares_libm(manifest: &str) -> bool {
    let manifest = format!("\n{manifest}");
    let Some(dependencies) = manifest
        .split("\n[")
        .find(|section| section.starts_with("dependencies]"))
    else {
        return false;
    };
    dependencies.lines().any(|l| {
        l.split('=')
            .next()
            .is_some_and(|name| name.trim() == "libm")
    })
}

#[test]
fn the_libm_dependency_is_read_from_the_dependencies_table_only() {
    let with = "[package]\nname = \"x\"\n\n[dependencies]\nnalgebra = \"0.33\"\nlibm = \"0.2\"\n";
    assert!(declares_libm(with));
    let dev_only = "[dependencies]\nnalgebra = \"0.33\"\n\n[dev-dependencies]\nlibm = \"0.2\"\n";
    assert!(!declares_libm(dev_only));
    assert!(!declares_libm("[dependencies]\nlibmath = \"1\"\n"));
}

#[test]
fn the_paper_runs_on_every_platform_this_machine_runs_as_on_x86_64_linux() {
    require_runners();
    let root = common::packaged::workspace_root();
    let bit_for_bit = pure_rust_libm(&root);
    let archives = [
        (
            common::packaged::packaged("RehabController"),
            common::packaged::packaged("Leg2Dof"),
        ),
        (
            common::packaged::packaged_fmi3("RehabController"),
            common::packaged::packaged_fmi3("Leg2Dof"),
        ),
    ];
    let work = target_dir(&root).join("platform-runs");
    std::fs::create_dir_all(&work).unwrap();

    // The test master for every platform, in one cargo invocation.
    let mut args = vec![
        "zigbuild",
        "--release",
        "-p",
        "rehab-cosim",
        "--example",
        "couple",
    ];
    for r in &RUNNERS {
        args.extend(["--target", r.zig_target]);
    }
    tool(&root, &root, "cargo-zigbuild", &args);
    // The stand-in for wine, beside each Windows test master.
    let fixture = root.join("tests").join("fmus").join("platform_runs");
    for (platform, zig) in [
        ("x86_64-windows", "x86_64-windows-gnu"),
        ("x86-windows", "x86-windows-gnu"),
    ] {
        let dir = work.join(platform);
        std::fs::create_dir_all(&dir).unwrap();
        let dll = dir.join("bcryptprimitives.dll");
        tool(
            &root,
            &fixture,
            "zig",
            &[
                "cc",
                "-target",
                zig,
                "-shared",
                "-O2",
                "-nostdlib",
                "-o",
                dll.to_str().unwrap(),
                "bcryptprimitives.c",
                "bcryptprimitives.def",
                "-ladvapi32",
            ],
        );
    }

    // Every run first, two at a time (they are independent processes, and emulated ones are
    // slow), then the comparisons in order: the paper through both versions on every runner,
    // then the trajectory table through FMI 2.0.
    let table = ["--stop", "30", "--set", "trajectory=gait.csv"];
    let mut jobs: Vec<Job<'_>> = Vec::new();
    for (version, pair) in ["fmi2", "fmi3"].iter().zip(&archives) {
        for runner in RUNNERS.iter().filter(|r| r.fmi2 || *version == "fmi3") {
            let label = format!("{}-{version}", runner.platform);
            jobs.push((label, runner, (&pair.0, &pair.1), &[]));
        }
    }
    // A trajectory table from the archive's resources/ (the controller finds it through the
    // resource location the importer passes, a file: URI of a Windows path under wine), 30 s
    // of gait.csv, through FMI 2.0, where the test master can set a parameter.
    for runner in RUNNERS.iter().filter(|r| r.fmi2) {
        let label = format!("{}-fmi2-gait", runner.platform);
        jobs.push((label, runner, (&archives[0].0, &archives[0].1), &table));
    }
    let mut outputs = run_all(&root, &work, &jobs).into_iter();
    let paper_runs = jobs.len() - RUNNERS.iter().filter(|r| r.fmi2).count();

    let mut failures = Vec::new();
    let mut reference: Option<Digest> = None;
    for (label, runner, _, _) in &jobs[..paper_runs] {
        let (text, took) = outputs.next().expect("one output per run");
        let digest = parse(&text);
        assert!(
            digest.platform.starts_with(runner.platform),
            "{label}: {}",
            digest.platform
        );
        let Some(reference) = &reference else {
            assert_eq!(runner.how, How::Native, "the reference runs first");
            assert!(digest.modes.len() > 4, "{label}: the paper's switches");
            println!(
                "{label}: the reference, {} steps, {} switches ({took:.1} s)",
                digest.end,
                digest.modes.len() - 1
            );
            reference = Some(digest);
            continue;
        };
        assert_eq!(digest.columns, reference.columns, "{label}: the columns");
        if digest.modes != reference.modes {
            failures.push(format!(
                "{label}: the mode timeline differs: {:?} against {:?}",
                digest.modes, reference.modes
            ));
        }
        if digest.end != reference.end {
            failures.push(format!(
                "{label}: steps and warnings {} against {}",
                digest.end, reference.end
            ));
        }
        let far = distance(reference, &digest);
        if far.is_empty() {
            println!("{label}: bit for bit the reference ({took:.1} s)");
        } else {
            println!(
                "{label}: {} columns differ from the reference ({took:.1} s): {far:?}",
                far.len()
            );
            if bit_for_bit {
                failures.push(format!("{label}: not bit for bit: {far:?}"));
            }
        }
    }

    let mut reference: Option<Digest> = None;
    for (label, _, _, _) in &jobs[paper_runs..] {
        let (text, _) = outputs.next().expect("one output per run");
        let digest = parse(&text);
        let Some(reference) = &reference else {
            // gait.csv's initial stop ends at 1.004 s, Eq 56's at 4.436 s: the table is in force
            let exit = digest.modes.get(1).map_or(0, |m| m.0);
            assert!(
                (990..=1020).contains(&exit),
                "{label}: the switches {:?}",
                digest.modes
            );
            reference = Some(digest);
            continue;
        };
        if digest.modes != reference.modes || digest.end != reference.end {
            failures.push(format!(
                "{label}: {:?} {} against {:?} {}",
                digest.modes, digest.end, reference.modes, reference.end
            ));
        }
        let far = distance(reference, &digest);
        println!(
            "{label}: {} columns differ from x86_64-linux: {far:?}",
            far.len()
        );
        if bit_for_bit && !far.is_empty() {
            failures.push(format!("{label}: not bit for bit: {far:?}"));
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}
