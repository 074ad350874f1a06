//! The paper co-simulation through the two packaged FMUs, reported as the in-process simulator
//! reports it.

use fmi_import::master::{Master, Options};
use fmi_import::{Fmu, Status};
use rehab_fmu::report::{CsvWriter, Row, Summary, COLUMNS};
use std::path::Path;

/// Couple the two FMUs as SPEC §2 says and return every row plus the controller's event lines.
pub fn run(
    controller: &Path,
    leg: &Path,
    stop: Option<f64>,
    mut each: impl FnMut(&Row),
) -> Result<Vec<String>, String> {
    let c = Fmu::unpack(controller).map_err(|e| e.to_string())?;
    let l = Fmu::unpack(leg).map_err(|e| e.to_string())?;
    let exp = c.model_description().default_experiment.unwrap_or_default();
    let options = Options {
        start: exp.start_time.unwrap_or(0.0),
        stop: stop.or(exp.stop_time).unwrap_or(280.0),
        step: exp.step_size.unwrap_or(1e-3),
        ..Options::default()
    };
    let stop = options.stop;
    let mut m = Master::new(&c, &l, options, &COLUMNS[1..]).map_err(|e| e.to_string())?;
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
    Ok(lines)
}

pub fn paper(
    controller: &Path,
    leg: &Path,
    out: &Path,
    stop: Option<f64>,
    every: u64,
) -> Result<(), String> {
    let csv_path = out.join("paper.csv");
    let file =
        std::fs::File::create(&csv_path).map_err(|e| format!("{}: {e}", csv_path.display()))?;
    let mut csv =
        CsvWriter::new(std::io::BufWriter::new(file), every).map_err(|e| e.to_string())?;
    let mut summary = Summary::default();
    let mut io_err = None;
    let lines = run(controller, leg, stop, |row| {
        summary.add(row);
        if let Err(e) = csv.write(row) {
            io_err.get_or_insert(e);
        }
    })?;
    if let Some(e) = io_err {
        return Err(format!("{}: {e}", csv_path.display()));
    }
    csv.finish().map_err(|e| e.to_string())?;
    summary.attach_reasons(lines.iter().map(String::as_str));
    let mut stdout = std::io::stdout().lock();
    summary.print(&mut stdout).map_err(|e| e.to_string())?;
    eprintln!("fmu-build: wrote {}", csv_path.display());
    Ok(())
}
