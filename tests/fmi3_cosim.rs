//! The paper run through the FMI 3.0 pair is the FMI 2.0 run, bit for bit: RehabController
//! and Leg2Dof as FMI 3.0 FMUs, coupled by rehab-cosim's FMI 3.0 master (the same calls in the
//! same order as its FMI 2.0 master: the plant's outputs onto the controller, the
//! controller's step, the recorded columns, the command onto the plant, the plant's step),
//! step for step next to the FMI 2.0 pair driven by that master, over the whole 280 s; every
//! column of every row compared with `f64::to_bits`, and the controller's event lines too.
//! When `target/fmu/paper.csv` is there and newer than the archives (written by
//! `fmu-build` without `--no-cosim`), its rows are compared as well: the CSV holds every
//! `--every`-th row, each number printed in the shortest form that reads back to the same
//! bits, and a `--stop` run compares as far as it goes. A CSV from a run with `--set` is a
//! different run and fails the comparison; run `fmu-build` without `--set` again.

mod common;

use fmi_import::fmi3::Fmu3;
use fmi_import::{Fmu, Status};
use rehab_cosim::master::Master3;
use rehab_cosim::master::{Master, Options};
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

#[test]
fn the_fmi3_pair_runs_the_paper_bit_for_bit_as_the_fmi2_pair() {
    let c2 = common::fmu("RehabController");
    let p2 = common::fmu("Leg2Dof");
    let c3 = Fmu3::unpack(common::packaged::packaged_fmi3("RehabController")).unwrap();
    let p3 = Fmu3::unpack(common::packaged::packaged_fmi3("Leg2Dof")).unwrap();
    let options = options(&c2);
    assert_eq!(options.stop, 280.0, "the paper's whole run");
    let mut m2 = Master::new(&c2, &p2, options.clone(), recorded()).unwrap();
    let mut m3 = Master3::new(&c3, &p3, options.clone(), recorded()).unwrap();
    let mut csv = paper_csv();
    let (mut row2, mut row3): (Row, Row) = ([0.0; 32], [0.0; 32]);
    let (mut steps, mut warnings, mut events, mut csv_rows) = (0u64, 0u64, 0u64, 0u64);
    let mut modes = [false; 3];
    let mut pending_csv = csv.as_mut().and_then(Iterator::next);
    while !m2.done() {
        let t = m2.time();
        assert_eq!(t.to_bits(), m3.time().to_bits());
        let s2 = m2.step(&mut row2[1..]).unwrap();
        let s3 = m3.step(&mut row3[1..]).unwrap();
        (row2[0], row3[0]) = (t, t);
        assert_eq!(s2, s3, "t = {t}: the controller's step status");
        warnings += u64::from(s3 == Status::Warning);
        for (i, name) in COLUMNS.iter().enumerate() {
            assert_eq!(
                row2[i].to_bits(),
                row3[i].to_bits(),
                "t = {t}: {name} is {} through FMI 2.0, {} through FMI 3.0",
                row2[i],
                row3[i]
            );
        }
        let events2: Vec<String> = m2
            .controller
            .take_log()
            .into_iter()
            .filter(|l| l.category == "logEvents")
            .map(|l| l.message)
            .collect();
        let events3: Vec<String> = m3
            .controller
            .take_log()
            .into_iter()
            .filter(|l| l.category == "logEvents")
            .map(|l| l.message)
            .collect();
        assert_eq!(events2, events3, "t = {t}: the controller's events");
        events += events3.len() as u64;
        m3.plant.take_log();
        m2.plant.take_log();
        modes[row3[9] as usize] = true;
        if let Some(expected) = pending_csv.as_ref() {
            if expected[0] == t.to_bits() {
                let got: Vec<u64> = row3.iter().map(|v| v.to_bits()).collect();
                assert_eq!(*expected, got, "t = {t}: paper.csv's row");
                csv_rows += 1;
                pending_csv = csv.as_mut().and_then(Iterator::next);
            }
        }
        steps += 1;
    }
    assert_eq!(steps, 280_000);
    assert_eq!(modes, [true; 3], "the run goes through every mode");
    assert!(events >= 6, "mode switches are events: {events}");
    if csv.is_some() {
        assert!(
            pending_csv.is_none(),
            "paper.csv has rows the run did not reach"
        );
        assert!(csv_rows > 0);
        eprintln!("{csv_rows} rows of paper.csv compared");
    }
    eprintln!("{steps} steps, {events} controller events, {warnings} warnings: identical");
    m2.terminate().unwrap();
    m3.terminate().unwrap();
}
