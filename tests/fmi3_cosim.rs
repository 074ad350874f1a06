//! The paper run through the FMI 3.0 pair is the FMI 2.0 run, bit for bit: RehabController
//! and Leg2Dof as FMI 3.0 FMUs, coupled with the Gauss–Seidel loop of fmi-import's master
//! (the same calls in the same order: the plant's outputs onto the controller, the
//! controller's step, the recorded columns, the command onto the plant, the plant's step),
//! step for step next to the FMI 2.0 pair driven by that master, over the whole 280 s; every
//! column of every row compared with `f64::to_bits`, and the controller's event lines too.
//! When `target/fmu/paper.csv` is there and newer than the archives (written by
//! `fmu-build` without `--no-cosim`), its rows are compared as well: the CSV holds every
//! `--every`-th row, each number printed in the shortest form that reads back to the same
//! bits, and a `--stop` run compares as far as it goes. A CSV from a run with `--set` is a
//! different run and fails the comparison; run `fmu-build` without `--set` again.

mod common;

use fmi_import::fmi3::{Fmu3, Instance3, Library3, ModelDescription3, VarType3};
use fmi_import::master::{Master, Options, CONTROLLER_TO_PLANT, PLANT_TO_CONTROLLER};
use fmi_import::{Fmu, Status};
use rehab_fmu::report::{Row, COLUMNS};
use std::io::BufRead;
use std::path::Path;

/// The columns fmu-build's co-simulation records (every one but `time`, which it writes).
fn recorded() -> &'static [&'static str] {
    &COLUMNS[1..]
}

/// The variables of one FMU that the row records, by type, and the columns they go to.
#[derive(Default)]
struct Group {
    float_vr: Vec<u32>,
    float_at: Vec<usize>,
    float: Vec<f64>,
    int_vr: Vec<u32>,
    int_at: Vec<usize>,
    int: Vec<i32>,
    bool_vr: Vec<u32>,
    bool_at: Vec<usize>,
    boolean: Vec<bool>,
}

impl Group {
    fn add(&mut self, column: usize, vr: u32, var_type: VarType3) {
        match var_type {
            VarType3::Float64 => {
                self.float_vr.push(vr);
                self.float_at.push(column);
                self.float.push(0.0);
            }
            VarType3::Int32 => {
                self.int_vr.push(vr);
                self.int_at.push(column);
                self.int.push(0);
            }
            VarType3::Boolean => {
                self.bool_vr.push(vr);
                self.bool_at.push(column);
                self.boolean.push(false);
            }
            other => panic!("a recorded column of type {other:?}"),
        }
    }

    fn record(&mut self, inst: &Instance3, row: &mut [f64]) {
        ok(inst.get_float64(&self.float_vr, &mut self.float), inst);
        ok(inst.get_int32(&self.int_vr, &mut self.int), inst);
        ok(inst.get_boolean(&self.bool_vr, &mut self.boolean), inst);
        for (&i, &v) in self.float_at.iter().zip(&self.float) {
            row[i] = v;
        }
        for (&i, &v) in self.int_at.iter().zip(&self.int) {
            row[i] = v as f64;
        }
        for (&i, &v) in self.bool_at.iter().zip(&self.boolean) {
            row[i] = v as i32 as f64;
        }
    }
}

#[track_caller]
fn ok(status: Status, inst: &Instance3) {
    assert!(
        status.is_success(),
        "{}: {status:?}: {:?}",
        inst.name(),
        inst.log_lines()
    );
}

fn float_vr(md: &ModelDescription3, name: &str) -> u32 {
    match md.vr(name) {
        Some((vr, VarType3::Float64)) => vr,
        other => panic!(
            "{}: {name} is {other:?}, the contract needs Float64",
            md.model_name
        ),
    }
}

/// fmi-import's master, through the FMI 3.0 functions: the same sequence of calls.
struct Master3 {
    controller: Instance3,
    plant: Instance3,
    _libraries: (Library3, Library3),
    p2c: (Vec<u32>, Vec<u32>),
    c2p: (Vec<u32>, Vec<u32>),
    groups: [Group; 2],
    buf: Vec<f64>,
    options: Options,
    k: u64,
}

impl Master3 {
    fn new(controller: &Fmu3, plant: &Fmu3, options: Options, columns: &[&str]) -> Master3 {
        let (cmd, pmd) = (controller.model_description(), plant.model_description());
        let (clib, plib) = (controller.load().unwrap(), plant.load().unwrap());
        let c = clib
            .instantiate_co_simulation(
                "controller",
                &cmd.instantiation_token,
                Some(&controller.resource_path()),
                true,
            )
            .unwrap();
        let p = plib
            .instantiate_co_simulation(
                "plant",
                &pmd.instantiation_token,
                Some(&plant.resource_path()),
                true,
            )
            .unwrap();
        let cats = [
            "logEvents",
            "logStatusWarning",
            "logStatusError",
            "logStatusFatal",
        ];
        ok(c.set_debug_logging(false, &[]).unwrap(), &c);
        ok(p.set_debug_logging(false, &[]).unwrap(), &p);
        for inst in [&c, &p] {
            if let Ok(mut lines) = inst.log_handle().lock() {
                lines.retain(|l| l.status != Status::Ok || l.category != "logAll");
            }
        }
        ok(c.set_debug_logging(true, &cats).unwrap(), &c);
        ok(p.set_debug_logging(true, &cats).unwrap(), &p);
        let p2c = (
            PLANT_TO_CONTROLLER.map(|n| float_vr(pmd, n)).to_vec(),
            PLANT_TO_CONTROLLER.map(|n| float_vr(cmd, n)).to_vec(),
        );
        let c2p = (
            CONTROLLER_TO_PLANT.map(|n| float_vr(cmd, n)).to_vec(),
            CONTROLLER_TO_PLANT.map(|n| float_vr(pmd, n)).to_vec(),
        );
        let mut groups = [Group::default(), Group::default()];
        for (column, name) in columns.iter().enumerate() {
            let (side, md) = if cmd.variable(name).is_some() {
                (0, cmd)
            } else {
                (1, pmd)
            };
            let (vr, var_type) = md
                .vr(name)
                .unwrap_or_else(|| panic!("neither FMU has {name}"));
            groups[side].add(column, vr, var_type);
        }
        for inst in [&c, &p] {
            ok(
                inst.enter_initialization_mode(None, options.start, Some(options.stop)),
                inst,
            );
        }
        for inst in [&c, &p] {
            ok(inst.exit_initialization_mode(), inst);
        }
        Master3 {
            controller: c,
            plant: p,
            _libraries: (clib, plib),
            p2c,
            c2p,
            groups,
            buf: vec![0.0; 6],
            options,
            k: 0,
        }
    }

    fn time(&self) -> f64 {
        self.options.start + self.k as f64 * self.options.step
    }

    fn transfer(&mut self, from_controller: bool) {
        let (src, dst, (from, to)) = if from_controller {
            (&self.controller, &self.plant, &self.c2p)
        } else {
            (&self.plant, &self.controller, &self.p2c)
        };
        ok(src.get_float64(from, &mut self.buf), src);
        ok(dst.set_float64(to, &self.buf), dst);
    }

    fn step(&mut self, row: &mut [f64]) -> Status {
        let (t, h) = (self.time(), self.options.step);
        self.transfer(false);
        let cs = self.controller.do_step(t, h, true);
        ok(cs.status, &self.controller);
        assert!(!cs.terminate_simulation && !cs.early_return && !cs.event_handling_needed);
        self.groups[0].record(&self.controller, row);
        self.groups[1].record(&self.plant, row);
        self.transfer(true);
        let ps = self.plant.do_step(t, h, true);
        ok(ps.status, &self.plant);
        self.k += 1;
        cs.status
    }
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
    let mut m3 = Master3::new(&c3, &p3, options.clone(), recorded());
    let mut csv = paper_csv();
    let (mut row2, mut row3): (Row, Row) = ([0.0; 32], [0.0; 32]);
    let (mut steps, mut warnings, mut events, mut csv_rows) = (0u64, 0u64, 0u64, 0u64);
    let mut modes = [false; 3];
    let mut pending_csv = csv.as_mut().and_then(Iterator::next);
    while !m2.done() {
        let t = m2.time();
        assert_eq!(t.to_bits(), m3.time().to_bits());
        let s2 = m2.step(&mut row2[1..]).unwrap();
        let s3 = m3.step(&mut row3[1..]);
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
    ok(m3.controller.terminate(), &m3.controller);
    ok(m3.plant.terminate(), &m3.plant);
}
