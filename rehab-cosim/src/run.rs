//! One co-simulation: unpack and check both FMUs, resolve the parameters, couple them with the
//! importer's [`Master`] (Gauss–Seidel, or Jacobi) and gather the CSV and the summary.
//!
//! Each archive's FMI version is read from its `modelDescription.xml` (`fmiVersion`); the
//! contract, the parameters and the columns are read through the importer's one view of both
//! versions' descriptions ([`Description`]), and one run, generic over the version
//! ([`CoSimFmu`]), drives either pair. The two FMUs must be of one version: a pair of mixed
//! versions is refused as bad input (exit status 2) before anything is instantiated, because
//! the master couples two instances of one version (one [`CoSimInstance`] type), and each FMU
//! is packaged in both versions, so that the user can take the other archive.

use crate::contract::PLANT_TO_CONTROLLER;
use crate::contract::{self, SUPERVISOR_STOP};
use crate::master::{Coupling, Master, Options};
use crate::params::{self, Assignment};
use crate::summary::{Report, Sample, Summary};
use fmi_import::fmi3::Fmu3;
use fmi_import::{AnyFmu, Causality, CoSimFmu, CoSimInstance, Description, Fmu, Status, ValueType};
use std::collections::BTreeMap;
use std::io::Write;
use std::path::PathBuf;
use std::time::Instant;

/// What went wrong, and whether it was the user's input (exit code 2) or the run (1).
#[derive(Debug, Clone, PartialEq)]
pub struct Failure {
    pub code: i32,
    pub message: String,
}

impl Failure {
    pub fn input(message: impl Into<String>) -> Failure {
        Failure {
            code: 2,
            message: message.into(),
        }
    }
    pub fn run(message: impl Into<String>) -> Failure {
        Failure {
            code: 1,
            message: message.into(),
        }
    }
}

/// The couplings `--coupling` takes, by name (the first is the default).
pub const COUPLINGS: [(&str, Coupling); 2] = [
    ("gauss-seidel", Coupling::GaussSeidel),
    ("jacobi", Coupling::Jacobi),
];

/// The name `--coupling` gives `c`.
pub fn coupling_name(c: Coupling) -> &'static str {
    COUPLINGS
        .iter()
        .find(|(_, x)| *x == c)
        .map_or("gauss-seidel", |(name, _)| name)
}

/// Everything one run needs.
#[derive(Debug, Clone, Default)]
pub struct Config {
    pub controller: PathBuf,
    pub leg: PathBuf,
    /// `None`: the controller's DefaultExperiment (else 0, 280 s, 1 ms)
    pub start: Option<f64>,
    pub stop: Option<f64>,
    pub step: Option<f64>,
    pub coupling: Coupling,
    /// in order: later assignments to the same variable win
    pub assignments: Vec<Assignment>,
    /// the CSV to write, if any
    pub out: Option<PathBuf>,
    /// write every `every`-th step to the CSV (1: all)
    pub every: u64,
}

/// The recorded columns: the controller's outputs, then the leg's outputs the controller does
/// not already show (its contract outputs arrive as the controller's inputs of the same name).
/// String variables are left out.
pub fn columns(controller: &dyn Description, leg: &dyn Description) -> Vec<String> {
    let mut out: Vec<String> = controller
        .variables()
        .iter()
        .filter(|v| v.causality == Causality::Output && v.value_type != ValueType::String)
        .map(|v| v.name.to_string())
        .collect();
    for v in leg.variables() {
        if v.causality != Causality::Output || v.value_type == ValueType::String {
            continue;
        }
        let coupled = PLANT_TO_CONTROLLER.contains(&v.name);
        // A name the controller also has would be read from the controller: keep only the
        // coupled ones (equal by construction) and names the controller does not know.
        if coupled || controller.variable(v.name).is_none() {
            out.push(v.name.to_string());
        }
    }
    out
}

fn index(columns: &[String], name: &str) -> Option<usize> {
    columns.iter().position(|c| c == name)
}

/// Drain an instance's log: event lines to the summary (controller only), warnings and errors
/// to stderr (at most `budget` of them, then one line saying how many more there were).
fn drain(inst: &impl CoSimInstance, summary: Option<&mut Summary>, who: &str, budget: &mut i64) {
    let lines = inst.take_log();
    if lines.is_empty() {
        return;
    }
    let mut summary = summary;
    for line in lines {
        if line.category == "logEvents" {
            if let Some(s) = summary.as_deref_mut() {
                s.event(&line.message);
            }
        } else if line.status != Status::Ok {
            if *budget > 0 {
                eprintln!("{who}: {}", line.message);
            } else if *budget == 0 {
                eprintln!("{who}: (further warnings not shown)");
            }
            *budget -= 1;
        }
    }
}

fn log_text(inst: &impl CoSimInstance) -> String {
    let lines: Vec<String> = inst
        .take_log()
        .into_iter()
        .filter(|l| l.status != Status::Ok)
        .map(|l| l.message)
        .collect();
    if lines.is_empty() {
        String::new()
    } else {
        format!(": {}", lines.join("; "))
    }
}

fn unpack(flag: &str, path: &std::path::Path) -> Result<AnyFmu, Failure> {
    if !path.is_file() {
        return Err(Failure::input(format!(
            "{flag} {}: no such file",
            path.display()
        )));
    }
    AnyFmu::unpack(path)
        .map_err(|e| Failure::input(format!("{flag} {}: not a usable FMU: {e}", path.display())))
}

/// The controller and the leg, unpacked, checked against the contract, of one FMI version.
#[derive(Debug)]
pub enum Pair {
    Fmi2(Fmu, Fmu),
    Fmi3(Fmu3, Fmu3),
}

impl Pair {
    /// The controller's and the leg's model descriptions.
    pub fn descriptions(&self) -> (&dyn Description, &dyn Description) {
        match self {
            Pair::Fmi2(c, l) => (c.model_description(), l.model_description()),
            Pair::Fmi3(c, l) => (c.model_description(), l.model_description()),
        }
    }
}

/// Unpack both FMUs, each by the FMI version its description declares, check them against
/// the contract, and refuse a pair of two versions (see the module's documentation).
pub fn load(cfg: &Config) -> Result<Pair, Failure> {
    let c = unpack("--controller", &cfg.controller)?;
    let l = unpack("--leg", &cfg.leg)?;
    contract::check(
        c.description(),
        &cfg.controller.display().to_string(),
        l.description(),
        &cfg.leg.display().to_string(),
    )
    .map_err(Failure::input)?;
    match (c, l) {
        (AnyFmu::Fmi2(c), AnyFmu::Fmi2(l)) => Ok(Pair::Fmi2(c, l)),
        (AnyFmu::Fmi3(c), AnyFmu::Fmi3(l)) => Ok(Pair::Fmi3(c, l)),
        (c, l) => Err(Failure::input(format!(
            "--controller {} is an FMI {} FMU and --leg {} an FMI {} one: the two must be of \
             one FMI version (rehab-cosim couples two instances of one version); the packager \
             writes each FMU in both (FMI 2.0 in target/fmu/, FMI 3.0 in target/fmu/fmi3/)",
            cfg.controller.display(),
            c.description().fmi_version(),
            cfg.leg.display(),
            l.description().fmi_version(),
        ))),
    }
}

/// The start, stop and step of the run: the config's, else the controller's DefaultExperiment.
pub fn experiment(cfg: &Config, controller: &dyn Description) -> Result<Options, Failure> {
    let exp = controller.default_experiment().unwrap_or_default();
    let start = cfg.start.or(exp.start_time).unwrap_or(0.0);
    let stop = cfg.stop.or(exp.stop_time).unwrap_or(280.0);
    let step = cfg.step.or(exp.step_size).unwrap_or(1e-3);
    if !(step.is_finite() && step > 0.0) {
        return Err(Failure::input(format!(
            "--step {step}: must be a finite number > 0"
        )));
    }
    if !(start.is_finite() && stop.is_finite() && stop > start) {
        return Err(Failure::input(format!(
            "--start {start} --stop {stop}: need finite times with stop > start"
        )));
    }
    if (stop - start) / step > 1e10 {
        return Err(Failure::input(format!(
            "--stop {stop} --step {step}: more than 10^10 steps"
        )));
    }
    Ok(Options {
        start,
        stop,
        step,
        coupling: cfg.coupling,
        ..Options::default()
    })
}

/// Run the co-simulation `cfg` describes and return its summary.
pub fn run(cfg: &Config) -> Result<Report, Failure> {
    let wall = Instant::now();
    let pair = load(cfg)?;
    let descriptions = pair.descriptions();
    match &pair {
        Pair::Fmi2(c, l) => drive(cfg, c, l, descriptions, wall),
        Pair::Fmi3(c, l) => drive(cfg, c, l, descriptions, wall),
    }
}

/// The run of a pair of one FMI version, `F`; `cmd` and `lmd` are their descriptions.
fn drive<F: CoSimFmu>(
    cfg: &Config,
    c: &F,
    l: &F,
    (cmd, lmd): (&dyn Description, &dyn Description),
    wall: Instant,
) -> Result<Report, Failure> {
    let mut options = experiment(cfg, cmd)?;
    let (cp, lp) = params::resolve(&cfg.assignments, cmd, lmd).map_err(Failure::input)?;
    options.controller_params = cp.clone();
    options.plant_params = lp.clone();
    let (start, stop, step) = (options.start, options.stop, options.step);

    let cols = columns(cmd, lmd);
    let at = |name: &str| index(&cols, name).expect("checked by the contract");
    let (i_mode, i_cycle, i_e) = (at("mode"), at("cycle"), at("e_norm"));
    let (i_tau1, i_tau2) = (at("tau1"), at("tau2"));
    let (i_dq1, i_dq2) = (at("dq1"), at("dq2"));
    let i_sup = index(&cols, SUPERVISOR_STOP);
    // Integer and Boolean columns are written without a fraction.
    let integral: Vec<bool> = cols
        .iter()
        .map(|n| {
            let t = cmd
                .variable(n)
                .or_else(|| lmd.variable(n))
                .map(|v| v.value_type);
            matches!(
                t,
                Some(ValueType::Int32 | ValueType::Enumeration | ValueType::Boolean)
            )
        })
        .collect();

    let mut csv = match &cfg.out {
        Some(path) => {
            let file = std::fs::File::create(path)
                .map_err(|e| Failure::input(format!("--out {}: {e}", path.display())))?;
            let mut w = std::io::BufWriter::with_capacity(1 << 16, file);
            let header = std::iter::once("time")
                .chain(cols.iter().map(String::as_str))
                .collect::<Vec<_>>()
                .join(",");
            writeln!(w, "{header}")
                .map_err(|e| Failure::run(format!("--out {}: {e}", path.display())))?;
            Some((w, path))
        }
        None => None,
    };
    let every = cfg.every.max(1);

    let names: Vec<&str> = cols.iter().map(String::as_str).collect();
    let mut m = Master::new(c, l, options, &names).map_err(|e| {
        // Parameters were checked above, so what is left is the FMUs refusing them or failing
        // to initialise: that is about the input too.
        Failure::input(format!("setting up the co-simulation: {e}"))
    })?;

    let mut summary = Summary::new(step);
    let mut row = vec![0.0; cols.len()];
    let mut budget: i64 = 20;
    let mut k: u64 = 0;
    let mut line = String::with_capacity(64 * cols.len());
    while !m.done() {
        let t = m.time();
        if let Err(e) = m.step(&mut row) {
            let ctrl = log_text(&m.controller);
            let leg = log_text(&m.plant);
            return Err(Failure::run(format!(
                "t = {t} s: {e}{}{}",
                if ctrl.is_empty() {
                    String::new()
                } else {
                    format!("; controller{ctrl}")
                },
                if leg.is_empty() {
                    String::new()
                } else {
                    format!("; leg{leg}")
                },
            )));
        }
        drain(&m.controller, Some(&mut summary), "controller", &mut budget);
        drain(&m.plant, None, "leg", &mut budget);
        summary.add(&Sample {
            t,
            mode: row[i_mode],
            cycle: row[i_cycle],
            e_norm: row[i_e],
            tau1: row[i_tau1],
            tau2: row[i_tau2],
            dq1: row[i_dq1],
            dq2: row[i_dq2],
            supervisor_stop: i_sup.map(|i| row[i] != 0.0),
        });
        if let Some((w, path)) = csv.as_mut() {
            if k.is_multiple_of(every) {
                use std::fmt::Write as _;
                line.clear();
                let _ = write!(line, "{t}");
                for (v, int) in row.iter().zip(&integral) {
                    if *int {
                        let _ = write!(line, ",{}", *v as i64);
                    } else {
                        let _ = write!(line, ",{v}");
                    }
                }
                line.push('\n');
                w.write_all(line.as_bytes())
                    .map_err(|e| Failure::run(format!("--out {}: {e}", path.display())))?;
            }
        }
        k += 1;
    }
    m.terminate()
        .map_err(|e| Failure::run(format!("terminating: {e}")))?;
    if let Some((mut w, path)) = csv.take() {
        w.flush()
            .map_err(|e| Failure::run(format!("--out {}: {e}", path.display())))?;
    }

    let mut report = summary.finish();
    report.controller = cmd.model_name().to_string();
    report.leg = lmd.model_name().to_string();
    report.start = start;
    report.stop = stop;
    report.step = step;
    report.coupling = coupling_name(cfg.coupling).to_string();
    let to_map = |v: Vec<(String, String)>| v.into_iter().collect::<BTreeMap<_, _>>();
    report.set.insert("controller".into(), to_map(cp));
    report.set.insert("leg".into(), to_map(lp));
    report.csv = cfg.out.as_ref().map(|p| p.display().to_string());
    report.wall_s = wall.elapsed().as_secs_f64();
    Ok(report)
}

/// The variables either FMU lets a user set, for `--list`: (qualified name, type, causality,
/// start, description). FMI 3.0's independent variable `time` is not one of them.
pub fn settable_list(controller: &dyn Description, leg: &dyn Description) -> Vec<String> {
    let mut out = Vec::new();
    for (who, md) in [("controller", controller), ("leg", leg)] {
        for v in md.variables() {
            if matches!(v.causality, Causality::Parameter | Causality::Input)
                && v.variability != fmi_import::Variability::Constant
            {
                let both = controller.variable(v.name).is_some() && leg.variable(v.name).is_some();
                out.push(format!(
                    "{who}.{:<24} {:<8} {:<10} start {:<14} {}{}",
                    v.name,
                    v.type_name,
                    format!("{:?}", v.causality),
                    v.start.unwrap_or("-"),
                    v.description.unwrap_or(""),
                    if both { " [in both: qualify it]" } else { "" }
                ));
            }
        }
    }
    out
}
