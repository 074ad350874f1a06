//! `couple CONTROLLER.fmu LEG.fmu OUT [--every N] [--stop S] [--set NAME=VALUE ...]`: a
//! controller FMU and a leg FMU that follow the rehab-fmu contract, of either FMI version (read
//! from their descriptions), coupled Gauss–Seidel over their default experiment with this
//! crate's masters, each loading its binary for the platform this program was built for.
//! `--set` sets a parameter of the controller before initialization. One master drives both
//! versions.
//!
//! A test master: it is cross-built for another platform and run there (under wine or qemu,
//! see the workspace's `tests/fmus/platform_runs.rs`), and what it writes to OUT is compared with
//! the same run on x86_64 Linux. OUT is text, one record a line:
//!
//! - `platform <FMI 3.0 tuple> fmi<version>`
//! - `columns <name>…`: every output of both FMUs (Strings aside), the controller's first;
//! - `mode <step> <mode>`: the controller's mode at the first step and at each step it changes;
//! - `hash <column> <hex>`: FNV-1a over the bits of that column in every step;
//! - `row <step> <value>…`: every N-th step (default 10), each value printed in the shortest
//!   form that reads back to the same bits;
//! - `end <steps> <warnings>`: the steps run and how many answered fmi2Warning/fmi3Warning.

use fmi_import::fmi3::Fmu3;
use fmi_import::{CoSimFmu, Error, Fmu, Status};
use rehab_cosim::master::{Master, Options};
use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use std::process::ExitCode;

struct Args {
    controller: PathBuf,
    leg: PathBuf,
    out: PathBuf,
    every: u64,
    stop: Option<f64>,
    /// (name, value) of the controller's parameters
    sets: Vec<(String, String)>,
}

fn args() -> Result<Args, String> {
    let usage =
        "usage: couple CONTROLLER.fmu LEG.fmu OUT [--every N] [--stop S] [--set NAME=VALUE ...]";
    let mut positional = Vec::new();
    let (mut every, mut stop, mut sets) = (10, None, Vec::new());
    let mut it = std::env::args().skip(1);
    while let Some(a) = it.next() {
        match a.as_str() {
            "--every" => {
                let v = it.next().ok_or(usage)?;
                every = v.parse().map_err(|e| format!("--every {v}: {e}"))?;
            }
            "--stop" => {
                let v = it.next().ok_or(usage)?;
                stop = Some(v.parse().map_err(|e| format!("--stop {v}: {e}"))?);
            }
            "--set" => {
                let v = it.next().ok_or(usage)?;
                let (name, value) = v
                    .split_once('=')
                    .ok_or_else(|| format!("--set {v}: expected NAME=VALUE"))?;
                sets.push((name.to_string(), value.to_string()));
            }
            _ => positional.push(PathBuf::from(a)),
        }
    }
    let [controller, leg, out] = <[PathBuf; 3]>::try_from(positional).map_err(|_| usage)?;
    if every == 0 {
        return Err("--every must be at least 1".into());
    }
    Ok(Args {
        controller,
        leg,
        out,
        every,
        stop,
        sets,
    })
}

/// What a run records, of either FMI version.
struct Record {
    columns: Vec<String>,
    text: String,
    hashes: Vec<u64>,
    last_mode: Option<f64>,
    mode_at: usize,
    warnings: u64,
}

impl Record {
    fn new(platform: &str, version: &str, columns: Vec<String>) -> Result<Record, String> {
        let mode_at = columns
            .iter()
            .position(|c| c == "mode")
            .ok_or("the controller has no output `mode`")?;
        let mut text = format!("platform {platform} fmi{version}\ncolumns");
        for c in &columns {
            text.push(' ');
            text.push_str(c);
        }
        text.push('\n');
        Ok(Record {
            hashes: vec![0xcbf2_9ce4_8422_2325; columns.len()],
            columns,
            text,
            last_mode: None,
            mode_at,
            warnings: 0,
        })
    }

    fn step(&mut self, k: u64, row: &[f64], status: Status, every: u64) {
        for (h, v) in self.hashes.iter_mut().zip(row) {
            for byte in v.to_bits().to_le_bytes() {
                *h = (*h ^ u64::from(byte)).wrapping_mul(0x0100_0000_01b3);
            }
        }
        let mode = row[self.mode_at];
        if self.last_mode != Some(mode) {
            let _ = writeln!(self.text, "mode {k} {mode}");
            self.last_mode = Some(mode);
        }
        if status == Status::Warning {
            self.warnings += 1;
        }
        if k.is_multiple_of(every) {
            let _ = write!(self.text, "row {k}");
            for v in row {
                let _ = write!(self.text, " {v:?}");
            }
            self.text.push('\n');
        }
    }

    fn finish(mut self, steps: u64) -> String {
        for (c, h) in self.columns.iter().zip(&self.hashes) {
            let _ = writeln!(self.text, "hash {c} {h:016x}");
        }
        let _ = writeln!(self.text, "end {steps} {}", self.warnings);
        self.text
    }
}

fn options(start: Option<f64>, stop: Option<f64>, step: Option<f64>, cut: Option<f64>) -> Options {
    Options {
        start: start.unwrap_or(0.0),
        stop: cut.or(stop).unwrap_or(280.0),
        step: step.unwrap_or(1e-3),
        ..Options::default()
    }
}

/// Runs the pair of one FMI version (`version`, "2.0" or "3.0") over the controller's
/// default experiment, recording every numeric output of both FMUs (see [`Record`]).
fn run<F: CoSimFmu>(
    a: &Args,
    version: &str,
    unpack: fn(&Path) -> Result<F, Error>,
) -> Result<String, String> {
    let c = unpack(&a.controller).map_err(|e| e.to_string())?;
    let p = unpack(&a.leg).map_err(|e| e.to_string())?;
    let mut columns: Vec<String> = c.numeric_outputs().into_iter().map(String::from).collect();
    columns.extend(p.numeric_outputs().into_iter().map(String::from));
    let exp = c.default_experiment().unwrap_or_default();
    let opts = Options {
        controller_params: a.sets.clone(),
        ..options(exp.start_time, exp.stop_time, exp.step_size, a.stop)
    };
    let names: Vec<&str> = columns.iter().map(String::as_str).collect();
    let mut master = Master::new(&c, &p, opts, &names).map_err(|e| e.to_string())?;
    let mut row = vec![0.0; columns.len()];
    let mut record = Record::new(fmi_import::fmi3::PLATFORM3, version, columns)?;
    let mut k = 0;
    while !master.done() {
        let status = master
            .step(&mut row)
            .map_err(|e| format!("step {k}: {e}"))?;
        record.step(k, &row, status, a.every);
        k += 1;
    }
    master.terminate().map_err(|e| e.to_string())?;
    Ok(record.finish(k))
}

fn main() -> ExitCode {
    let run = || -> Result<(), String> {
        let a = args()?;
        let version = fmi_import::archive_fmi_version(&a.controller)
            .map_err(|e| format!("{}: {e}", a.controller.display()))?;
        let text = match version.as_str() {
            "2.0" => run(&a, "2.0", |path| Fmu::unpack(path))?,
            v if v.starts_with("3.") => run(&a, "3.0", |path| Fmu3::unpack(path))?,
            v => return Err(format!("fmiVersion {v}: neither 2.0 nor 3.x")),
        };
        std::fs::write(&a.out, text).map_err(|e| format!("{}: {e}", a.out.display()))
    };
    match run() {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("couple: {e}");
            ExitCode::FAILURE
        }
    }
}
