//! The paper co-simulation through the two packaged FMUs, reported as the in-process simulator
//! reports it.

use crate::error::BuildError;
use fmi_import::{Fmu, Status};
use rehab_cosim::master::{Master, Options};
use rehab_fmu::report::{CsvWriter, Row, Summary, COLUMNS};
use std::io::Write;
use std::path::Path;

/// Parameters of the run that the figures draw (bounds and thresholds), read back from the
/// controller after initialization and written next to the CSV as `<stem>_params.csv`.
const FIGURE_PARAMS: [&str; 9] = [
    "a",
    "b",
    "c",
    "d",
    "r_par_min",
    "r_par_max",
    "r_ort_min",
    "r_ort_max",
    "T",
];

/// (name, value) pairs.
type Pairs = Vec<(String, String)>;

/// `[FMU.]NAME=VALUE` settings, split into (controller, leg) parameters. Without a prefix a
/// name belongs to the controller when it has such a variable, else to the leg.
fn split_params(settings: &[String], c: &Fmu, l: &Fmu) -> Result<(Pairs, Pairs), String> {
    let (cmd, lmd) = (c.model_description(), l.model_description());
    let (mut cp, mut lp) = (Vec::new(), Vec::new());
    for s in settings {
        let (name, value) = s
            .split_once('=')
            .ok_or_else(|| format!("--set {s}: expected [FMU.]NAME=VALUE"))?;
        let (fmu, var) = match name.split_once('.') {
            Some((f, v)) if f == cmd.model_name || f == lmd.model_name => (Some(f), v),
            _ => (None, name),
        };
        let to_controller = match fmu {
            Some(f) => f == cmd.model_name,
            None => cmd.variable(var).is_some(),
        };
        let md = if to_controller { cmd } else { lmd };
        if md.variable(var).is_none() {
            return Err(format!(
                "--set {s}: {} has no variable {var}",
                md.model_name
            ));
        }
        let pair = (var.to_string(), value.to_string());
        if to_controller {
            cp.push(pair);
        } else {
            lp.push(pair);
        }
    }
    Ok((cp, lp))
}

/// The values of [`FIGURE_PARAMS`] in the controller, and the leg's scenario.
fn read_params(m: &Master, c: &Fmu, l: &Fmu) -> Result<Pairs, String> {
    let mut out = Vec::new();
    for name in FIGURE_PARAMS {
        let (vr, _) = c
            .model_description()
            .vr(name)
            .ok_or_else(|| format!("the controller has no parameter {name}"))?;
        let mut v = [0.0];
        if !m.controller.get_real(&[vr], &mut v).is_success() {
            return Err(format!("fmi2GetReal({name}) failed on the controller"));
        }
        out.push((name.to_string(), format!("{}", v[0])));
    }
    if let Some((vr, _)) = l.model_description().vr("scenario") {
        let mut v = [None];
        if m.plant.get_string(&[vr], &mut v).is_success() {
            let s = v[0].take().unwrap_or_default();
            out.push(("scenario".to_string(), s));
        }
    }
    Ok(out)
}

/// Couple the two FMUs as the interface contract says and return every row plus the controller's event lines
/// and the run's parameters (see [`FIGURE_PARAMS`]). `settings` are `[FMU.]NAME=VALUE`.
pub fn run(
    controller: &Path,
    leg: &Path,
    stop: Option<f64>,
    settings: &[String],
    mut each: impl FnMut(&Row),
) -> Result<(Vec<String>, Pairs), String> {
    let c = Fmu::unpack(controller).map_err(|e| e.to_string())?;
    let l = Fmu::unpack(leg).map_err(|e| e.to_string())?;
    let exp = c.model_description().default_experiment.unwrap_or_default();
    let (controller_params, plant_params) = split_params(settings, &c, &l)?;
    let options = Options {
        start: exp.start_time.unwrap_or(0.0),
        stop: stop.or(exp.stop_time).unwrap_or(280.0),
        step: exp.step_size.unwrap_or(1e-3),
        controller_params,
        plant_params,
        ..Options::default()
    };
    let stop = options.stop;
    let mut m = Master::new(&c, &l, options, &COLUMNS[1..]).map_err(|e| e.to_string())?;
    let params = read_params(&m, &c, &l)?;
    let mut row: Row = [0.0; 32];
    let mut lines = Vec::new();
    let mut next_progress = 0.0;
    while !m.done() {
        let t = m.time();
        let status = m.step(&mut row[1..]).map_err(|e| format!("t = {t}: {e}"))?;
        row[0] = t;
        for line in m.controller.take_log() {
            if line.category == "logEvents" {
                lines.push(line.message);
            } else if status != Status::Ok || line.status != Status::Ok {
                eprintln!("  controller: {}", line.message);
            }
        }
        each(&row);
        if t >= next_progress {
            eprint!("\r  co-simulating: t = {t:>6.1} s of {stop} s");
            next_progress += 10.0;
        }
    }
    eprintln!("\r  co-simulating: t = {stop:>6.1} s of {stop} s");
    m.terminate().map_err(|e| e.to_string())?;
    Ok((lines, params))
}

pub fn paper(
    controller: &Path,
    leg: &Path,
    out: &Path,
    stop: Option<f64>,
    every: u64,
    settings: &[String],
) -> Result<(), BuildError> {
    let csv_path = out.join("paper.csv");
    let mut summary = Summary::default();
    let (lines, params) = run_to_csv(&csv_path, every, controller, leg, stop, settings, |row| {
        summary.add(row)
    })?;
    let params_path = out.join("paper_params.csv");
    let mut text = String::from("name,value\n");
    for (name, value) in &params {
        text.push_str(&format!("{name},{value}\n"));
    }
    std::fs::File::create(&params_path)
        .and_then(|mut f| f.write_all(text.as_bytes()))
        .map_err(BuildError::io(&params_path))?;
    summary.attach_reasons(lines.iter().map(String::as_str));
    let mut stdout = std::io::stdout().lock();
    summary.print(&mut stdout).map_err(|e| e.to_string())?;
    eprintln!("fmu-build: wrote {}", csv_path.display());
    Ok(())
}

/// The run `--figures` draws the trajectory figure from: the weak patient on
/// `trajectory = gait.csv` (the table of the FMU's resources) for 120 s through the two
/// packaged FMUs, `settings` applied too, written to `<out>/gait_weak.csv` (every `every`-th
/// row). Returns the CSV's path.
pub fn gait_weak(
    controller: &Path,
    leg: &Path,
    out: &Path,
    every: u64,
    settings: &[String],
) -> Result<std::path::PathBuf, BuildError> {
    let csv_path = out.join("gait_weak.csv");
    let mut settings = settings.to_vec();
    settings.push("RehabController.trajectory=gait.csv".into());
    settings.push("Leg2Dof.scenario=weak".into());
    eprintln!("fmu-build: the weak patient on trajectory = gait.csv, for its figure");
    let stop = Some(120.0);
    run_to_csv(&csv_path, every, controller, leg, stop, &settings, |_| ())?;
    eprintln!("fmu-build: wrote {}", csv_path.display());
    Ok(csv_path)
}

/// [`run`], every `every`-th row written to `csv_path` and every row shown to `each` too.
fn run_to_csv(
    csv_path: &Path,
    every: u64,
    controller: &Path,
    leg: &Path,
    stop: Option<f64>,
    settings: &[String],
    mut each: impl FnMut(&Row),
) -> Result<(Vec<String>, Pairs), BuildError> {
    let file = std::fs::File::create(csv_path).map_err(BuildError::io(csv_path))?;
    let mut csv =
        CsvWriter::new(std::io::BufWriter::new(file), every).map_err(|e| e.to_string())?;
    let mut io_err = None;
    let out = run(controller, leg, stop, settings, |row| {
        each(row);
        if let Err(e) = csv.write(row) {
            io_err.get_or_insert(e);
        }
    })?;
    if let Some(e) = io_err {
        return Err(BuildError::io(csv_path)(e));
    }
    csv.finish().map_err(|e| e.to_string())?;
    Ok(out)
}
