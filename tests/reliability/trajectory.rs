//! The `trajectory` parameter through the packaged FMU's C ABI: a table the controller cannot
//! follow safely is refused by name before the first step, with fmi2Error at
//! fmi2ExitInitializationMode and a log line that names the file (and the row and column where
//! they apply); a refused table is refused again, a good one after it works; the shipped tables
//! run from resources/; and an FMU state saved on a table resumes bit for bit in another
//! process that cannot read the file.
//!
//! Why fmi2ExitInitializationMode and not fmi2SetString: FMI 2.0 lets a master set the
//! parameters in any order until it leaves initialization mode, and whether a table is safe
//! depends on others (trajectory_period, the joint limits, dq_max, ts), so the first moment
//! the check is sound is the exit, where every other parameter rule is checked too.

use crate::common;

use common::reliability::*;
use fmi_import::{Instance, Status};
use std::path::PathBuf;

/// A folder of this test's own, removed when dropped.
struct Dir(PathBuf);

impl Dir {
    fn new(tag: &str) -> Dir {
        let d = std::env::temp_dir().join(format!("rehab-traj-{tag}-{}", std::process::id()));
        std::fs::create_dir_all(&d).unwrap();
        Dir(d)
    }

    /// Writes `text` to `name` and returns its absolute path.
    fn file(&self, name: &str, text: &[u8]) -> String {
        let p = self.0.join(name);
        std::fs::write(&p, text).unwrap();
        p.to_str().unwrap().to_string()
    }
}

impl Drop for Dir {
    fn drop(&mut self) {
        let _ = std::fs::remove_dir_all(&self.0);
    }
}

/// Eight rows of a good table (t up to 7 s, well inside every limit), after `head` lines.
fn rows(head: &str) -> String {
    format!(
        "{head}t,q1,q2\n0,0.60,-1.10\n1,0.62,-1.12\n2,0.65,-1.15\n3,0.66,-1.16\n\
         4,0.64,-1.14\n5,0.62,-1.12\n6,0.61,-1.11\n7,0.60,-1.10\n"
    )
}

fn set_trajectory(f: &Fmus, c: &Instance, name: &str) {
    let s = c
        .set_string(&[f.vr(Model::Controller, "trajectory")], &[name])
        .unwrap();
    expect_ok(s, c, "fmi2SetString(trajectory)");
}

fn set_real(f: &Fmus, c: &Instance, name: &str, v: f64) {
    expect_ok(c.set_real(&[f.vr(Model::Controller, name)], &[v]), c, name);
}

/// Setup and enter initialization mode, then the exit's answer.
fn exit(c: &Instance) -> Status {
    expect_ok(c.setup_experiment(None, 0.0, None), c, "setup");
    expect_ok(c.enter_initialization_mode(), c, "enter");
    c.exit_initialization_mode()
}

/// `trajectory` (and `reals`) refused at fmi2ExitInitializationMode with a line that has
/// every part; then refused again after fmi2Reset with the same settings, and again after
/// restoring a state saved in initialization mode; a good table after it works.
fn refused_twice_then_fixed(f: &Fmus, name: &str, reals: &[(&str, f64)], parts: &[&str]) {
    let c = f.instance(Model::Controller, "refused");
    let configure = |c: &Instance| {
        set_trajectory(f, c, name);
        for (n, v) in reals {
            set_real(f, c, n, *v);
        }
    };
    let mut all = vec!["fmi2ExitInitializationMode: parameter "];
    all.extend_from_slice(parts);
    configure(&c);
    let first = expect_error(exit(&c), &c, &all);
    // nothing steps after the refusal
    assert_eq!(c.do_step(0.0, H, true), Status::Error, "{name}");
    expect_ok(c.reset(), &c, "fmi2Reset");
    configure(&c);
    let again = expect_error(exit(&c), &c, &all);
    let error = |lines: &[fmi_import::LogLine]| {
        lines
            .iter()
            .find(|l| l.status == Status::Error && l.message.starts_with(all[0]))
            .map(|l| l.message.clone())
    };
    assert_eq!(error(&first), error(&again), "refused the same way twice");
    // through a state saved in initialization mode, as a master that retries does
    expect_ok(c.reset(), &c, "fmi2Reset");
    configure(&c);
    expect_ok(c.setup_experiment(None, 0.0, None), &c, "setup");
    expect_ok(c.enter_initialization_mode(), &c, "enter");
    let (s, in_init) = c.get_fmu_state();
    expect_ok(s, &c, "fmi2GetFMUstate");
    let in_init = in_init.unwrap();
    expect_error(c.exit_initialization_mode(), &c, &all);
    expect_ok(c.set_fmu_state(&in_init), &c, "fmi2SetFMUstate");
    expect_error(c.exit_initialization_mode(), &c, &all);
    // a good table then: the shipped gait.csv, with the other settings as they were unless
    // they were the fault
    expect_ok(c.set_fmu_state(&in_init), &c, "fmi2SetFMUstate");
    expect_ok(in_init.free(), &c, "fmi2FreeFMUstate");
    set_trajectory(f, &c, "gait.csv");
    set_real(f, &c, "trajectory_period", 0.0);
    set_real(f, &c, "dq_max", 3.0);
    expect_ok(c.exit_initialization_mode(), &c, "exit with gait.csv");
    expect_ok(c.do_step(0.0, H, true), &c, "fmi2DoStep");
}

/// Every refusal of the issue, through the C ABI: missing or unreadable, a bad format, the
/// joint range, the speed limit.
#[test]
fn every_unsafe_table_is_refused_by_name_before_the_first_step() {
    let f = Fmus::load();
    let d = Dir::new("refused");
    let missing = d.0.join("missing.csv");
    let missing = missing.to_str().unwrap();
    refused_twice_then_fixed(&f, missing, &[], &["trajectory: ", missing, "no such file"]);
    refused_twice_then_fixed(
        &f,
        "not_shipped.csv",
        &[],
        &["not_shipped.csv: no such file", "resources folder"],
    );
    // a file that cannot be read (the kernel answers EIO to a read of it at offset 0)
    refused_twice_then_fixed(&f, "/proc/self/mem", &[], &["cannot read /proc/self/mem"]);
    let mut bytes = rows("# a comment\n").into_bytes();
    bytes[20] = 0xff;
    let binary = d.file("binary.csv", &bytes);
    refused_twice_then_fixed(&f, &binary, &[], &[&binary, "line 3 is not UTF-8"]);

    let header = d.file(
        "header.csv",
        rows("").replace("t,q1,q2", "t,hip,knee").as_bytes(),
    );
    refused_twice_then_fixed(
        &f,
        &header,
        &[],
        &[
            &header,
            "line 1: the header must be `t,q1,q2`",
            "`t,hip,knee`",
        ],
    );
    let cases: [(&str, &str, &str, &str); 7] = [
        (
            "word.csv",
            "2,0.65,-1.15",
            "2,0.65,knee",
            "row 3 (line 5), column q2: `knee` is not a number",
        ),
        (
            "nan.csv",
            "1,0.62",
            "1,NaN",
            "row 2 (line 4), column q1: `NaN` is not a finite number",
        ),
        (
            "cells.csv",
            "3,0.66,-1.16",
            "3,0.66",
            "row 4 (line 6): 3 cells (t,q1,q2) expected, 2 found",
        ),
        (
            "start.csv",
            "0,0.60,-1.10\n1",
            "0.5,0.60,-1.10\n1",
            "row 1 (line 3), column t: the period must start at t = 0, is 0.5",
        ),
        (
            "order.csv",
            "4,0.64",
            "2.5,0.64",
            "row 5 (line 7), column t: t must rise strictly, but 2.5 follows 3",
        ),
        (
            "open.csv",
            "7,0.60,-1.10",
            "7,0.60,-1.101",
            "row 8 (line 10), column q2: the last row must close the period",
        ),
        ("short.csv", "6,0.61,-1.11\n", "", "7 rows, fewer than 8"),
    ];
    for (file, from, to, part) in cases {
        let text = rows("# one period\n").replacen(from, to, 1);
        assert_ne!(text, rows("# one period\n"), "{file}");
        let path = d.file(file, text.as_bytes());
        refused_twice_then_fixed(&f, &path, &[], &["trajectory: ", &path, part]);
    }

    // beyond the joint range: at a row (q2 above q2_max = -5 deg), and between two rows,
    // where only the cubic overshoots q1_max = 110 deg (1.91986 rad)
    let high = rows("").replacen("3,0.66,-1.16", "3,0.66,-0.05", 1);
    let high = d.file("high.csv", high.as_bytes());
    refused_twice_then_fixed(
        &f,
        &high,
        &[],
        &[
            &high,
            "at row 4 (line 5), column q2: the path reaches -0.05 rad",
            "q2_max",
        ],
    );
    let peak = "t,q1,q2\n0,1.0,-1\n1,1.5,-1\n2,1.915,-1\n3,1.915,-1\n4,1.5,-1\n5,1.2,-1\n\
                6,1.1,-1\n7,1.0,-1\n";
    let peak = d.file("overshoot.csv", peak.as_bytes());
    refused_twice_then_fixed(
        &f,
        &peak,
        &[],
        &[
            &peak,
            "between row 3 (line 4) and row 4 (line 5), column q1",
            "q1_max = 1.9198",
        ],
    );

    // too fast for dq_max: the shipped gait.csv at 1.5 s a cycle peaks at 4.01 rad/s
    refused_twice_then_fixed(
        &f,
        "gait.csv",
        &[("trajectory_period", 1.5)],
        &[
            "trajectory: gait.csv: between row ",
            "column q2",
            "peak speed |dq_d| = 4.01",
            "exceeds dq_max = 3 rad/s",
        ],
    );
    // or dq_max lowered below its 0.602 rad/s at 10 s
    refused_twice_then_fixed(
        &f,
        "gait.csv",
        &[("dq_max", 0.5)],
        &["trajectory: gait.csv", "exceeds dq_max = 0.5 rad/s"],
    );
    // a period that is not a whole number of samples ts
    refused_twice_then_fixed(
        &f,
        "gait.csv",
        &[("trajectory_period", 12.0005)],
        &["trajectory_period: gait.csv: the task period 12.0005 s must be a whole number of samples"],
    );
    // trajectory_period on Eq 56
    refused_twice_then_fixed(
        &f,
        "",
        &[("trajectory_period", 12.0)],
        &["trajectory_period: time-scales a trajectory table, and trajectory = \"\""],
    );
}

/// After initialization dq_max is tunable: a value the table's peak speed exceeds is refused
/// (fmi2Error naming the file and the peak) and the old one stays; one above it is taken.
#[test]
fn a_tunable_dq_max_below_the_tables_peak_speed_is_refused() {
    let f = Fmus::load();
    let c = f.instance(Model::Controller, "tunable");
    set_trajectory(&f, &c, "gait.csv");
    expect_ok(exit(&c), &c, "exit");
    let vr = f.vr(Model::Controller, "dq_max");
    expect_error(
        c.set_real(&[vr], &[0.5]),
        &c,
        &[
            "fmi2SetReal",
            "parameter trajectory: gait.csv",
            "exceeds dq_max = 0.5 rad/s",
        ],
    );
    let mut v = [0.0];
    expect_ok(c.get_real(&[vr], &mut v), &c, "get");
    assert_eq!(v[0], 3.0, "the refused value did not stay");
    // (the refused call left the instance in fmi2Error; a new session takes a good value)
    let c = f.instance(Model::Controller, "tunable again");
    set_trajectory(&f, &c, "gait.csv");
    expect_ok(exit(&c), &c, "exit");
    expect_ok(c.set_real(&[vr], &[0.7]), &c, "dq_max = 0.7");
    expect_ok(c.do_step(0.0, H, true), &c, "fmi2DoStep");
}

/// The shipped tables run from the FMU's resources: the name reads back, the task period is
/// the table's (or trajectory_period), the outputs of initialization mode already follow
/// the table (q_des is its first row), and weak on gait.csv runs 30 s with no stop after the
/// initial one.
#[test]
fn the_shipped_tables_run_from_resources() {
    let f = Fmus::load();
    for (name, period, scaled) in [("gait.csv", 10.0, 15.0), ("knee_flexion.csv", 8.0, 4.0)] {
        let c = f.instance(Model::Controller, name);
        set_trajectory(&f, &c, name);
        expect_ok(c.setup_experiment(None, 0.0, None), &c, "setup");
        expect_ok(c.enter_initialization_mode(), &c, "enter");
        let mut s = [None];
        expect_ok(
            c.get_string(&[f.vr(Model::Controller, "trajectory")], &mut s),
            &c,
            "get",
        );
        assert_eq!(s[0].as_deref(), Some(name));
        let out = ["q_des1", "q_des2", "task_period"].map(|n| f.vr(Model::Controller, n));
        let mut v = [0.0; 3];
        expect_ok(c.get_real(&out, &mut v), &c, "get");
        let first: Vec<f64> = std::fs::read_to_string(
            common::packaged::workspace_root()
                .join("trajectories")
                .join(name),
        )
        .unwrap()
        .lines()
        .find(|l| l.starts_with("0.0000,"))
        .unwrap()
        .split(',')
        .skip(1)
        .map(|x| x.parse().unwrap())
        .collect();
        assert_eq!(&v[..2], &first[..], "{name}: q_des in initialization mode");
        assert_eq!(v[2], period);
        set_real(&f, &c, "trajectory_period", scaled);
        expect_ok(c.exit_initialization_mode(), &c, "exit");
        expect_ok(c.get_real(&out, &mut v), &c, "get");
        assert_eq!(v[2], scaled, "{name}: task_period");
    }
    let mut sim = CoSim::new(&f, |c, l| {
        set_trajectory(&f, c, "gait.csv");
        let s = l
            .set_string(&[f.vr(Model::Leg, "scenario")], &["weak"])
            .unwrap();
        expect_ok(s, l, "scenario");
    });
    let mut exit_at = None;
    sim.run_until(30.0, |s| {
        if exit_at.is_none() && s.beta < 1.0 {
            exit_at = Some(s.t);
        }
        if exit_at.is_some() {
            assert_ne!(s.mode, 0, "a stop at {} s", s.t);
        }
        assert_eq!(s.status, Status::Ok);
    });
    let exit_at = exit_at.expect("the initial stop ends");
    assert!((exit_at - 1.004).abs() < 0.01, "{exit_at}");
}

const CHILD_ENV: &str = "REHAB_FMU_TRAJECTORY_RESUME_DIR";

/// An FMU state saved on a table trajectory holds the spline: serialized at 25 s of weak on
/// a table given by an absolute path, the file removed, another process deserializes both
/// instances and runs on to 50 s, step for step the uninterrupted run.
#[test]
fn a_state_on_a_table_resumes_in_another_process_without_the_file() {
    let f = Fmus::load();
    if let Some(dir) = std::env::var_os(CHILD_ENV) {
        let dir = PathBuf::from(dir);
        let c = std::fs::read(dir.join("controller.state")).unwrap();
        let l = std::fs::read(dir.join("leg.state")).unwrap();
        let mut sim = restored(&f, &c, &l, 25_000);
        let mut name = [None];
        expect_ok(
            sim.c
                .get_string(&[f.vr(Model::Controller, "trajectory")], &mut name),
            &sim.c,
            "get",
        );
        assert!(name[0].as_deref().unwrap().ends_with("copied_gait.csv"));
        let d = sim.digests_until(50.0);
        std::fs::write(dir.join("digests"), to_bytes(&d)).unwrap();
        return;
    }
    let d = Dir::new("resume");
    let gait =
        std::fs::read(common::packaged::workspace_root().join("trajectories/gait.csv")).unwrap();
    let path = d.file("copied_gait.csv", &gait);
    let mut sim = CoSim::new(&f, |c, l| {
        set_trajectory(&f, c, &path);
        set_real(&f, c, "trajectory_period", 7.0);
        let s = l
            .set_string(&[f.vr(Model::Leg, "scenario")], &["weak"])
            .unwrap();
        expect_ok(s, l, "scenario");
    });
    sim.run_until(25.0, |_| {});
    let (c, l) = sim.serialize();
    std::fs::remove_file(&path).unwrap();
    std::fs::write(d.0.join("controller.state"), &c).unwrap();
    std::fs::write(d.0.join("leg.state"), &l).unwrap();
    let child = std::process::Command::new(std::env::current_exe().unwrap())
        .args([
            "--exact",
            &common::test_name(
                module_path!(),
                "a_state_on_a_table_resumes_in_another_process_without_the_file",
            ),
            "--test-threads=1",
        ])
        .env(CHILD_ENV, &d.0)
        .output()
        .unwrap();
    let expected = sim.digests_until(50.0);
    assert!(
        child.status.success(),
        "the resuming process failed: {}\n{}",
        String::from_utf8_lossy(&child.stdout),
        String::from_utf8_lossy(&child.stderr)
    );
    let resumed = from_bytes(&std::fs::read(d.0.join("digests")).unwrap());
    assert_eq!(expected.len(), 25_000);
    assert_eq!(resumed.len(), expected.len());
    if let Some(i) = (0..expected.len()).find(|&i| expected[i] != resumed[i]) {
        panic!(
            "the resumed run differs from t = {} s on",
            25.0 + i as f64 * H
        );
    }
}

/// A state saved on a table, restored into an instance on Eq 56, brings the table with it;
/// a crafted state whose spline is damaged is refused and changes nothing.
#[test]
fn a_restored_state_brings_its_table_and_a_damaged_one_is_refused() {
    let f = Fmus::load();
    let mut on_table = CoSim::new(&f, |c, _| set_trajectory(&f, c, "knee_flexion.csv"));
    on_table.run_until(3.0, |_| {});
    let (bytes, _) = on_table.serialize();
    let c = f.instance(Model::Controller, "eq56");
    initialize(&c);
    let task_period = f.vr(Model::Controller, "task_period");
    let mut v = [0.0];
    expect_ok(c.get_real(&[task_period], &mut v), &c, "get");
    assert_eq!(v[0], 10.0);
    let (s, state) = c.deserialize_fmu_state(&bytes);
    expect_ok(s, &c, "fmi2DeSerializeFMUstate");
    let state = state.unwrap();
    expect_ok(c.set_fmu_state(&state), &c, "fmi2SetFMUstate");
    expect_ok(c.get_real(&[task_period], &mut v), &c, "get");
    assert_eq!(v[0], 8.0, "the knee exercise's period came with the state");
    expect_ok(state.free(), &c, "free");

    // a knot time of the spline moved behind its neighbour: the second knot, t = 0.1 s with
    // the hip held at 35 deg (0.610865238 rad, as the file writes it)
    let layout = StateLayout::of(&bytes);
    let model = &bytes[layout.model.clone()];
    let knot: Vec<u8> = [0.1f64, 0.610865238]
        .iter()
        .flat_map(|v| v.to_le_bytes())
        .collect();
    let at = model
        .windows(16)
        .position(|w| w == knot)
        .expect("the spline's second knot is in the state");
    let mut damaged = bytes.clone();
    damaged[layout.model.start + at..][..8].copy_from_slice(&5.0f64.to_le_bytes());
    reseal(&mut damaged);
    let before = f.observe(Model::Controller, &c);
    let (s, state) = c.deserialize_fmu_state(&damaged);
    expect_ok(s, &c, "fmi2DeSerializeFMUstate");
    let state = state.unwrap();
    expect_error(
        c.set_fmu_state(&state),
        &c,
        &[
            "fmi2SetFMUstate",
            "parameter trajectory",
            "trajectory spline knot 2 does not follow knot 1",
        ],
    );
    assert_eq!(before, f.observe(Model::Controller, &c), "nothing changed");
    expect_ok(state.free(), &c, "free");
}
