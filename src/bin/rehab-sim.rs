//! The closed loop in one process: `rehab-sim [--scenario NAME|FILE] [--trajectory FILE]
//! [--trajectory-period S] [--stop S] [--step H] [--csv FILE] [--every N]`. Prints the mode
//! timeline and the per-cycle table.

use rehab_fmu::controller::params::Params;
use rehab_fmu::controller::MultiModeController;
use rehab_fmu::plant::leg::Leg;
use rehab_fmu::plant::scenario::Scenario;
use rehab_fmu::report::{CsvWriter, Summary};
use rehab_fmu::sim::ClosedLoop;
use rehab_fmu::trajectory::table::{Table, TableTrajectory};
use std::io::Write;
use std::process::ExitCode;

struct Args {
    scenario: String,
    /// a trajectory table (a path) in place of Eq 56, and the period to run it at (0: its own)
    trajectory: Option<String>,
    trajectory_period: f64,
    stop: Option<f64>,
    step: f64,
    csv: Option<String>,
    every: u64,
}

fn parse() -> Result<Args, String> {
    let mut a = Args {
        scenario: "paper".into(),
        trajectory: None,
        trajectory_period: 0.0,
        stop: None,
        step: 1e-3,
        csv: None,
        every: 10,
    };
    let mut it = std::env::args().skip(1);
    while let Some(flag) = it.next() {
        let mut value = || it.next().ok_or(format!("{flag} needs a value"));
        match flag.as_str() {
            "--scenario" => a.scenario = value()?,
            "--trajectory" => a.trajectory = Some(value()?),
            "--trajectory-period" => {
                a.trajectory_period = value()?
                    .parse()
                    .map_err(|e| format!("--trajectory-period: {e}"))?
            }
            "--stop" => a.stop = Some(value()?.parse().map_err(|e| format!("--stop: {e}"))?),
            "--step" => a.step = value()?.parse().map_err(|e| format!("--step: {e}"))?,
            "--csv" => a.csv = Some(value()?),
            "--every" => a.every = value()?.parse().map_err(|e| format!("--every: {e}"))?,
            "-h" | "--help" => {
                return Err("usage: rehab-sim [--scenario NAME|FILE] [--trajectory FILE] [--trajectory-period S] [--stop S] [--step H] [--csv FILE] [--every N]".into())
            }
            other => return Err(format!("unknown argument {other} (try --help)")),
        }
    }
    if !(a.step > 0.0 && a.step.is_finite()) {
        return Err(format!("--step must be > 0, is {}", a.step));
    }
    Ok(a)
}

fn run() -> Result<(), Box<dyn std::error::Error>> {
    let args = parse()?;
    // A path to a file, or a built-in name.
    let path = std::path::Path::new(&args.scenario);
    let scenario = if path.is_file() {
        Scenario::load(path)?
    } else {
        Scenario::find(&args.scenario, None)?
    };
    let stop = args.stop.unwrap_or(scenario.duration);
    let mut params = Params::default();
    params.sample_time = args.step;
    params.l_max = rehab_fmu::controller::params::default_l_max(&params.robot, args.step);
    let mut sim = match &args.trajectory {
        None => ClosedLoop::new(params, scenario, args.step)?,
        Some(file) => {
            let table = Table::read(std::path::Path::new(file), file)?;
            params.trajectory_period = args.trajectory_period;
            let period = if args.trajectory_period > 0.0 {
                args.trajectory_period
            } else {
                table.period()
            };
            let tr = TableTrajectory::new(file, &table, period)?;
            let c = MultiModeController::on_table(params, Some(tr), 0.0)?;
            ClosedLoop::on(c, Leg::new(params.robot, scenario, 0.0), args.step)
        }
    };
    let mut csv = match &args.csv {
        Some(path) => {
            let f = std::fs::File::create(path).map_err(|e| format!("{path}: {e}"))?;
            Some(
                CsvWriter::new(std::io::BufWriter::new(f), args.every)
                    .map_err(|e| e.to_string())?,
            )
        }
        None => None,
    };
    let mut summary = Summary::default();
    let mut lines = Vec::new();
    let mut io_err = None;
    let mut next_progress = 0.0;
    sim.run_until(stop, |r| {
        let row = r.row();
        summary.add(&row);
        for e in r.cmd.events.iter() {
            lines.push(e.to_string());
        }
        if let Some(w) = csv.as_mut() {
            if let Err(e) = w.write(&row) {
                io_err.get_or_insert(e);
            }
        }
        if r.t >= next_progress {
            eprint!("\r  t = {:>6.1} s of {stop} s", r.t);
            next_progress += 10.0;
        }
    });
    eprintln!("\r  t = {stop:>6.1} s of {stop} s");
    if let Some(e) = io_err {
        return Err(format!("writing the CSV: {e}").into());
    }
    if let Some(w) = csv {
        w.finish().map_err(|e| e.to_string())?;
    }
    summary.attach_reasons(lines.iter().map(String::as_str));
    let mut out = std::io::stdout().lock();
    summary.print(&mut out).map_err(|e| e.to_string())?;
    out.flush().map_err(|e| e.to_string())?;
    Ok(())
}

fn main() -> ExitCode {
    match run() {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("rehab-sim: {e}");
            ExitCode::FAILURE
        }
    }
}
