//! The paper run through the FMI 3.0 pair is the FMI 2.0 run, bit for bit (and so is a slow
//! Jacobi loop with parameters set, at the end of this file): RehabController
//! and Leg2Dof as FMI 3.0 FMUs, coupled by rehab-cosim's one master (the same calls in the
//! same order through either version: the plant's outputs onto the controller, the
//! controller's step, the recorded columns, the command onto the plant, the plant's step),
//! step for step next to the FMI 2.0 pair driven by that master, over the whole 280 s; every
//! column of every row compared with `f64::to_bits`, and the controller's event lines too.
//! When `target/fmu/paper.csv` is there and newer than the archives (written by
//! `fmu-build` without `--no-cosim`), its rows are compared as well: the CSV holds every
//! `--every`-th row, each number printed in the shortest form that reads back to the same
//! bits, and a `--stop` run compares as far as it goes. A CSV from a run with `--set` is a
//! different run and fails the comparison; run `fmu-build` without `--set` again.

use crate::common;

use fmi_import::fmi3::Fmu3;
use fmi_import::{CoSimFmu, CoSimInstance, Fmu, Status};
use rehab_cosim::master::{Coupling, Master, Master3, Options};
use rehab_fmu::report::{Row, COLUMNS};
use std::io::BufRead;
use std::path::Path;

/// The columns fmu-build's co-simulation records (every one but `time`, which it writes).
fn recorded() -> &'static [&'static str] {
    &COLUMNS[1..]
}

/// The run's settings, from the FMI 2.0 controller's default experiment, as fmu-build reads
/// them.
fn options(c: &Fmu) -> Options {
    let exp = c.model_description().default_experiment.unwrap_or_default();
    Options {
        start: exp.start_time.unwrap_or(0.0),
        stop: exp.stop_time.unwrap_or(280.0),
        step: exp.step_size.unwrap_or(1e-3),
        ..Options::default()
    }
}

/// `target/fmu/paper.csv`'s rows in order, when fmu-build's co-simulation wrote it after the
/// archives were last built; `None` otherwise.
fn paper_csv() -> Option<impl Iterator<Item = Vec<u64>>> {
    let archive = common::packaged::packaged("RehabController");
    let csv = archive.parent()?.join("paper.csv");
    let modified = |p: &Path| std::fs::metadata(p).and_then(|m| m.modified()).ok();
    if modified(&csv)? < modified(&archive)? {
        eprintln!("{} is older than the archives: not compared", csv.display());
        return None;
    }
    let file = std::fs::File::open(&csv).ok()?;
    let mut lines = std::io::BufReader::new(file).lines();
    let header = lines.next()?.ok()?;
    assert_eq!(header, COLUMNS.join(","), "paper.csv's columns");
    Some(lines.map(|l| {
        l.expect("paper.csv reads")
            .split(',')
            .map(|v| v.parse::<f64>().expect("a number").to_bits())
            .collect()
    }))
}

/// What a lockstep run of the two pairs saw.
#[derive(Default)]
struct Seen {
    steps: u64,
    warnings: u64,
    events: u64,
    csv_rows: u64,
    modes: [bool; 3],
}

/// Steps the FMI 2.0 pair `m2` and the FMI 3.0 pair `m3` side by side to the end, requiring
/// every column of every row, every step status and every controller event to be the same;
/// `csv` rows, when given, must match the FMI 3.0 rows they date.
fn lockstep(
    m2: &mut Master,
    m3: &mut Master3,
    mut csv: Option<impl Iterator<Item = Vec<u64>>>,
) -> Seen {
    let (mut row2, mut row3): (Row, Row) = ([0.0; 32], [0.0; 32]);
    let mut seen = Seen::default();
    let mut pending_csv = csv.as_mut().and_then(Iterator::next);
    while !m2.done() {
        let t = m2.time();
        assert_eq!(t.to_bits(), m3.time().to_bits());
        let s2 = m2.step(&mut row2[1..]).unwrap();
        let s3 = m3.step(&mut row3[1..]).unwrap();
        (row2[0], row3[0]) = (t, t);
        assert_eq!(s2, s3, "t = {t}: the controller's step status");
        seen.warnings += u64::from(s3 == Status::Warning);
        for (i, name) in COLUMNS.iter().enumerate() {
            assert_eq!(
                row2[i].to_bits(),
                row3[i].to_bits(),
                "t = {t}: {name} is {} through FMI 2.0, {} through FMI 3.0",
                row2[i],
                row3[i]
            );
        }
        let events2 = event_lines(m2.controller.take_log());
        let events3 = event_lines(m3.controller.take_log());
        assert_eq!(events2, events3, "t = {t}: the controller's events");
        seen.events += events3.len() as u64;
        m3.plant.take_log();
        m2.plant.take_log();
        seen.modes[row3[9] as usize] = true;
        if let Some(expected) = pending_csv.as_ref() {
            if expected[0] == t.to_bits() {
                let got: Vec<u64> = row3.iter().map(|v| v.to_bits()).collect();
                assert_eq!(*expected, got, "t = {t}: paper.csv's row");
                seen.csv_rows += 1;
                pending_csv = csv.as_mut().and_then(Iterator::next);
            }
        }
        seen.steps += 1;
    }
    if csv.is_some() {
        assert!(
            pending_csv.is_none(),
            "paper.csv has rows the run did not reach"
        );
    }
    m2.terminate().unwrap();
    m3.terminate().unwrap();
    seen
}

/// The messages of the `logEvents` lines of a record.
fn event_lines(lines: Vec<fmi_import::LogLine>) -> Vec<String> {
    let events = lines.into_iter().filter(|l| l.category == "logEvents");
    events.map(|l| l.message).collect()
}

/// The four archives: the FMI 2.0 controller and leg, then the FMI 3.0 ones.
fn archives() -> (Fmu, Fmu, Fmu3, Fmu3) {
    let fmi3 = |name| Fmu3::unpack(common::packaged::packaged_fmi3(name)).unwrap();
    (
        common::fmu("RehabController"),
        common::fmu("Leg2Dof"),
        fmi3("RehabController"),
        fmi3("Leg2Dof"),
    )
}

#[test]
fn the_fmi3_pair_runs_the_paper_bit_for_bit_as_the_fmi2_pair() {
    let (c2, p2, c3, p3) = archives();
    let options = options(&c2);
    assert_eq!(options.stop, 280.0, "the paper's whole run");
    let mut m2 = Master::new(&c2, &p2, options.clone(), recorded()).unwrap();
    let mut m3 = Master3::new(&c3, &p3, options.clone(), recorded()).unwrap();
    let csv = paper_csv();
    let compared_csv = csv.is_some();
    let seen = lockstep(&mut m2, &mut m3, csv);
    assert_eq!(seen.steps, 280_000);
    assert_eq!(seen.modes, [true; 3], "the run goes through every mode");
    assert!(
        seen.events >= 6,
        "mode switches are events: {}",
        seen.events
    );
    if compared_csv {
        assert!(seen.csv_rows > 0);
        eprintln!("{} rows of paper.csv compared", seen.csv_rows);
    }
    eprintln!(
        "{} steps, {} controller events, {} warnings: identical",
        seen.steps, seen.events, seen.warnings
    );
}

/// The one master drives both versions alike at a slow loop too: Jacobi at 20 ms, a leg 20 %
/// heavier than the model with one step of sensor delay, and another safety threshold on the
/// controller, all set as parameters before initialization through either version's calls.
#[test]
fn a_slow_jacobi_loop_with_parameters_is_the_same_through_fmi3_as_through_fmi2() {
    let (c2, p2, c3, p3) = archives();
    let set = |pairs: &[(&str, &str)]| -> Vec<(String, String)> {
        let owned = pairs.iter().map(|(n, v)| (n.to_string(), v.to_string()));
        owned.collect()
    };
    let options = Options {
        stop: 30.0,
        step: 0.02,
        coupling: Coupling::Jacobi,
        controller_params: set(&[("a", "0.3")]),
        plant_params: set(&[("m1", "9.6"), ("m2", "9.6"), ("delay_steps", "1")]),
        ..options(&c2)
    };
    let mut m2 = Master::new(&c2, &p2, options.clone(), recorded()).unwrap();
    let mut m3 = Master3::new(&c3, &p3, options, recorded()).unwrap();
    // The parameters reached both versions' instances.
    assert_eq!(parameter(&m2.plant, &p2, "m1"), 9.6);
    assert_eq!(parameter(&m3.plant, &p3, "m1"), 9.6);
    assert_eq!(parameter(&m3.controller, &c3, "a"), 0.3);
    let seen = lockstep(&mut m2, &mut m3, None::<std::iter::Empty<Vec<u64>>>);
    assert_eq!(seen.steps, 1_500);
    assert!(seen.modes[0], "the run starts in its stop");
    assert!(seen.modes[1], "and leaves it for the robot's lead");
}

/// The Float64 value of the variable called `name`, through either version's face.
fn parameter<F: CoSimFmu>(inst: &F::Instance, fmu: &F, name: &str) -> f64 {
    let (vr, _) = fmu.lookup(name).expect("the FMU has the variable");
    let mut value = [f64::NAN];
    assert!(inst.get_f64(&[vr], &mut value).is_success());
    value[0]
}
