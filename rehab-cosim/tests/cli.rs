//! `rehab-cosim` as a user runs it: the binary on the packaged FMUs (the test command builds
//! them first: `cargo run --release -p fmu-build -- --no-cosim`).

use rehab_fmu::controller::modes::Mode;
use rehab_fmu::controller::params::Params;
use rehab_fmu::plant::scenario::Scenario;
use rehab_fmu::report::{self, Summary};
use rehab_fmu::sim::{simulate, ClosedLoop, Coupling};
use serde_json::Value;
use std::io::{Read, Write};
use std::path::{Path, PathBuf};
use std::process::{Command, Output};
use std::sync::atomic::{AtomicU32, Ordering};

mod common;
use common::{fmu, fmu3};

/// A fresh scratch directory for one test.
fn scratch(tag: &str) -> PathBuf {
    static N: AtomicU32 = AtomicU32::new(0);
    let d = std::env::temp_dir().join(format!(
        "rehab-cosim-test-{}-{tag}-{}",
        std::process::id(),
        N.fetch_add(1, Ordering::Relaxed)
    ));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn cosim(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_rehab-cosim"))
        .args(args)
        .output()
        .expect("rehab-cosim runs")
}

/// Run with the two packaged FMI 2.0 FMUs and `extra`; the summary, or a panic with stderr.
fn summary(extra: &[&str]) -> Value {
    summary_of(&fmu("RehabController"), &fmu("Leg2Dof"), extra)
}

/// Run the controller `c` with the leg `l` and `extra`; the summary, or a panic with stderr.
fn summary_of(c: &Path, l: &Path, extra: &[&str]) -> Value {
    let mut args = vec![
        "--controller",
        c.to_str().unwrap(),
        "--leg",
        l.to_str().unwrap(),
    ];
    args.extend_from_slice(extra);
    let out = cosim(&args);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "{args:?} failed: {stderr}");
    let stdout = String::from_utf8(out.stdout).unwrap();
    assert_eq!(stdout.lines().count(), 1, "one JSON line: {stdout}");
    serde_json::from_str(stdout.trim()).unwrap()
}

/// Run expecting failure; (exit code, stderr).
fn failure(args: &[&str]) -> (i32, String) {
    let out = cosim(args);
    assert!(!out.status.success(), "{args:?} should fail");
    assert!(out.stdout.is_empty(), "no summary on failure");
    (
        out.status.code().unwrap(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

fn f(v: &Value) -> f64 {
    v.as_f64().unwrap_or_else(|| panic!("{v} is not a number"))
}

fn close(a: f64, b: f64) -> bool {
    (a - b).abs() <= 1e-12 * a.abs().max(b.abs()).max(1.0)
}

#[test]
fn the_paper_run_summary_equals_the_in_process_simulators_table() {
    let s = summary(&[]);
    let records = simulate(
        Params::default(),
        Scenario::built_in("paper").unwrap(),
        1e-3,
        280.0,
    )
    .unwrap();
    let mut want = Summary::default();
    for r in &records {
        want.add(&r.row());
    }
    assert_eq!(s["controller"], "RehabController");
    assert_eq!(s["leg"], "Leg2Dof");
    assert_eq!(s["steps"].as_u64().unwrap(), records.len() as u64);
    assert_eq!((f(&s["stop"]), f(&s["step"])), (280.0, 1e-3));

    let rms = s["rms_e_per_cycle"].as_array().unwrap();
    assert_eq!(rms.len(), want.cycles.len());
    assert_eq!(s["cycles"].as_u64().unwrap(), 28);
    for (got, c) in rms.iter().zip(&want.cycles) {
        assert!(
            close(f(got), c.rms_e()),
            "cycle {}: {got} vs {}",
            c.cycle,
            c.rms_e()
        );
    }
    let peak = want.cycles.iter().map(|c| c.peak_tau).fold(0.0, f64::max);
    assert!(
        close(f(&s["peak_tau"]), peak),
        "{} vs {peak}",
        s["peak_tau"]
    );

    let n = records.len() as f64;
    let samples = |m: Mode| {
        want.cycles
            .iter()
            .map(|c| c.mode_samples[m as usize])
            .sum::<u64>() as f64
    };
    let share = &s["mode_share"];
    assert!(close(
        f(&share["safety_stop"]),
        samples(Mode::SafetyStop) / n
    ));
    assert!(close(
        f(&share["robot_dominant"]),
        samples(Mode::RobotDominant) / n
    ));
    assert!(close(
        f(&share["patient_dominant"]),
        samples(Mode::PatientDominant) / n
    ));
    assert_eq!(f(&share["other"]), 0.0);
    assert!(close(
        f(&s["safety_stop_s"]),
        samples(Mode::SafetyStop) * 1e-3
    ));

    // README: safety-stop until 4.436 s, ..., the push stops the robot at 273.4 s.
    assert!(
        close(f(&s["initial_stop_s"]), 4.436),
        "{}",
        s["initial_stop_s"]
    );
    assert_eq!(s["safety_stop_count"], 1);
    let first = f(&s["first_stop_t"]);
    assert!((first - 273.44).abs() < 0.05, "{first}");
    assert_eq!(
        s["mode_switches"].as_u64().unwrap(),
        want.switches.len() as u64
    );
    assert_eq!(s["supervisor_stop_count"], 0);
    assert_eq!(s["csv"], Value::Null);
}

#[test]
fn the_csv_holds_every_nth_step_with_the_contract_outputs() {
    let dir = scratch("csv");
    let csv = dir.join("run.csv");
    let s = summary(&[
        "--stop",
        "12",
        "--out",
        csv.to_str().unwrap(),
        "--every",
        "7",
    ]);
    assert_eq!(s["csv"], csv.to_str().unwrap());
    let text = std::fs::read_to_string(&csv).unwrap();
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    assert_eq!(header[0], "time");
    for name in report::COLUMNS {
        if name == "resume" {
            continue; // an input of the controller, not an output
        }
        assert!(header.contains(&name), "{name} missing from {header:?}");
    }
    assert!(header.contains(&"supervisor_stop"));
    let rows: Vec<Vec<&str>> = lines.map(|l| l.split(',').collect()).collect();
    assert_eq!(rows.len(), 12000usize.div_ceil(7));
    let records = simulate(
        Params::default(),
        Scenario::built_in("paper").unwrap(),
        1e-3,
        12.0,
    )
    .unwrap();
    for (i, row) in rows.iter().enumerate() {
        assert_eq!(row.len(), header.len());
        let want = records[7 * i].row();
        for (j, name) in report::COLUMNS.iter().enumerate() {
            if *name == "resume" {
                continue;
            }
            let got: f64 = row[header.iter().position(|h| h == name).unwrap()]
                .parse()
                .unwrap();
            assert!(close(got, want[j]), "row {i} {name}: {got} vs {}", want[j]);
        }
    }
    let mode = header.iter().position(|h| *h == "mode").unwrap();
    assert_eq!(rows[0][mode], "0", "integers are written as integers");
}

/// `summary` of a run of `stop` seconds with `--set` for each of `sets`, then `extra`.
fn with_sets(stop: &str, sets: &[&str], extra: &[&str]) -> Value {
    let mut args = vec!["--stop", stop];
    for s in sets {
        args.extend(["--set", s]);
    }
    args.extend_from_slice(extra);
    summary(&args)
}

#[test]
fn parameters_reach_the_fmu_they_name() {
    let weak = with_sets("30", &["leg.scenario=weak"], &[]);
    // c (and d < c) below the weak patient's r_par (−3 N): patient-dominant from cycle 2.
    let lenient = with_sets("30", &["leg.scenario=weak", "c=-5", "d=-6"], &[]);
    let qualified = with_sets(
        "30",
        &["scenario=weak", "controller.c=-5", "controller.d=-6"],
        &[],
    );
    assert!(f(&weak["mode_share"]["patient_dominant"]) < 0.01, "{weak}");
    assert!(
        f(&lenient["mode_share"]["patient_dominant"]) > 0.3,
        "{lenient}"
    );
    // The same assignment, bare or qualified, is the same run.
    for k in ["rms_e_per_cycle", "mode_share", "peak_tau", "safety_stop_s"] {
        assert_eq!(lenient[k], qualified[k], "{k}");
    }
    assert_eq!(lenient["set"]["controller"]["c"], "-5");
    assert_eq!(lenient["set"]["leg"]["scenario"], "weak");
    // A later --set wins.
    let last = with_sets("30", &["scenario=weak", "d=-6", "c=9", "c=-5"], &[]);
    assert_eq!(last["rms_e_per_cycle"], lenient["rms_e_per_cycle"]);
}

#[test]
fn a_scenario_file_drives_the_virtual_patient() {
    let dir = scratch("scenario");
    let file = dir.join("lagging.toml");
    std::fs::write(
        &file,
        "name = \"lagging\"\nperiod = 10.0\nduration = 30.0\npatient = { k_h = 0.0, d_h = 0.0, f_par = -3.0, f_ort = 0.3 }\n",
    )
    .unwrap();
    let set = format!("leg.scenario={}", file.display());
    let from_file = with_sets("30", &[&set], &[]);
    let built_in = with_sets("30", &["leg.scenario=weak"], &[]);
    assert_eq!(from_file["rms_e_per_cycle"], built_in["rms_e_per_cycle"]);
    assert_eq!(from_file["peak_tau"], built_in["peak_tau"]);
}

/// The controller's String parameter `trajectory` through the generic `--set`: a table of
/// the FMU's resources by name, the same file by absolute path, "" for Eq 56; a table the FMU
/// refuses fails the run with its reason.
#[test]
fn a_trajectory_table_drives_the_controller() {
    let weak = ["leg.scenario=weak", "controller.trajectory=gait.csv"];
    let gait = with_sets("30", &weak, &[]);
    assert_eq!(gait["set"]["controller"]["trajectory"], "gait.csv");
    // gait.csv comes within a of q0 at 1.004 s (Eq 56: 4.436 s), and no stop follows
    assert!((f(&gait["initial_stop_s"]) - 1.004).abs() < 1e-9, "{gait}");
    assert_eq!(gait["safety_stop_count"], 0);
    let per_cycle = gait["rms_e_per_cycle"].as_array().unwrap();
    assert_eq!(per_cycle.len(), 3);
    assert!(f(&per_cycle[2]) < 0.02, "{gait}");
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).parent().unwrap();
    let file = root.join("trajectories").join("gait.csv");
    let by_path = format!("controller.trajectory={}", file.display());
    let absolute = with_sets("30", &["leg.scenario=weak", &by_path], &[]);
    assert_eq!(absolute["rms_e_per_cycle"], gait["rms_e_per_cycle"]);
    // trajectory_period is the controller's alone: a bare name reaches it
    let slow = with_sets("30", &[weak[0], weak[1], "trajectory_period=15"], &[]);
    assert_eq!(slow["cycles"], 2, "{slow}");
    let eq56 = with_sets("10", &["controller.trajectory="], &[]);
    let default = with_sets("10", &[], &[]);
    assert_eq!(eq56["rms_e_per_cycle"], default["rms_e_per_cycle"]);
    assert!((f(&eq56["initial_stop_s"]) - 4.436).abs() < 1e-9, "{eq56}");
    let (c, l) = (fmu("RehabController"), fmu("Leg2Dof"));
    let (code, err) = failure(&[
        "--controller",
        c.to_str().unwrap(),
        "--leg",
        l.to_str().unwrap(),
        "--stop",
        "1",
        "--set",
        "controller.trajectory=gait.csv",
        "--set",
        "trajectory_period=1.5",
    ]);
    // refused while the co-simulation is set up, before any step: exit status 2
    assert_eq!(code, 2, "{err}");
    assert!(
        err.contains("parameter trajectory: gait.csv") && err.contains("exceeds dq_max"),
        "{err}"
    );
}

#[test]
fn params_files_in_toml_and_json_equal_the_same_sets() {
    let dir = scratch("params");
    let toml = dir.join("p.toml");
    let json = dir.join("p.json");
    std::fs::write(
        &toml,
        "[controller]\na = 0.3\nc = -5\nd = -6\n[leg]\nscenario = \"weak\"\n",
    )
    .unwrap();
    std::fs::write(
        &json,
        r#"{"controller": {"a": 0.3, "d": -6}, "c": -5, "leg.scenario": "weak"}"#,
    )
    .unwrap();
    let by_set = with_sets("20", &["a=0.3", "c=-5", "d=-6", "scenario=weak"], &[]);
    let by_toml = summary(&["--stop", "20", "--params", toml.to_str().unwrap()]);
    let by_json = summary(&["--stop", "20", "--params", json.to_str().unwrap()]);
    for s in [&by_toml, &by_json] {
        assert_eq!(s["rms_e_per_cycle"], by_set["rms_e_per_cycle"]);
        assert_eq!(s["mode_share"], by_set["mode_share"]);
        assert_eq!(s["set"], by_set["set"]);
    }
    // --set wins over the file, whatever the order on the line.
    let over = with_sets("20", &["c=9"], &["--params", toml.to_str().unwrap()]);
    assert_eq!(over["set"]["controller"]["c"], "9");
    // a = 0.3 is still below ‖e(0)‖ = 0.360, so the run starts in a stop, but leaves it
    // earlier than with a = π/12: a reached the controller.
    let default_a = with_sets("20", &["c=-5", "d=-6", "scenario=weak"], &[]);
    assert!(f(&by_set["initial_stop_s"]) < f(&default_a["initial_stop_s"]));
}

#[test]
fn bad_parameters_are_refused_with_a_clear_message() {
    let (c, l) = (fmu("RehabController"), fmu("Leg2Dof"));
    let (c, l) = (c.to_str().unwrap(), l.to_str().unwrap());
    let run = |extra: &[&str]| {
        let mut a = vec!["--controller", c, "--leg", l, "--stop", "1"];
        a.extend_from_slice(extra);
        failure(&a)
    };
    let (code, e) = run(&["--set", "m1=4"]);
    assert_eq!(code, 2);
    assert!(
        e.contains("both RehabController and Leg2Dof") && e.contains("controller.m1"),
        "{e}"
    );
    let (_, e) = run(&["--set", "no_such=1"]);
    assert!(
        e.contains("neither RehabController nor Leg2Dof has a variable no_such"),
        "{e}"
    );
    let (_, e) = run(&["--set", "leg.a=0.3"]);
    assert!(e.contains("leg (Leg2Dof) has no variable a"), "{e}");
    let (code, e) = run(&["--set", "a=steep"]);
    assert_eq!(code, 2);
    assert!(
        e.contains("RehabController.a") && e.contains("`steep` is not a valid Real"),
        "{e}"
    );
    let (_, e) = run(&["--set", "controller.tau1=3"]);
    assert!(e.contains("tau1 is an output and cannot be set"), "{e}");
    let (_, e) = run(&["--set", "D_learning_consistent=maybe"]);
    assert!(e.contains("Boolean"), "{e}");
    // Accepted by type, refused by the FMU: its own reason comes through.
    let (code, e) = run(&["--set", "leg.scenario=no-such-patient"]);
    assert_eq!(code, 2);
    assert!(e.contains("no-such-patient") && e.contains("paper"), "{e}");
    let (_, e) = run(&["--set", "a=-1"]);
    assert!(e.contains("parameter a: must lie in (0, 3.14"), "{e}");
    let dir = scratch("badparams");
    let p = dir.join("p.toml");
    std::fs::write(&p, "[plant]\nx = 1\n").unwrap();
    let (_, e) = run(&["--params", p.to_str().unwrap()]);
    assert!(e.contains("unknown table [plant]"), "{e}");
    let (_, e) = run(&["--params", dir.join("missing.toml").to_str().unwrap()]);
    assert!(e.contains("missing.toml"), "{e}");
}

/// A copy of `src` with its modelDescription.xml passed through `edit`.
fn edited_fmu(src: &Path, dst: &Path, edit: impl Fn(&str) -> String) {
    let mut archive = zip::ZipArchive::new(std::fs::File::open(src).unwrap()).unwrap();
    let mut out = zip::ZipWriter::new(std::fs::File::create(dst).unwrap());
    for i in 0..archive.len() {
        let mut entry = archive.by_index(i).unwrap();
        let name = entry.name().to_string();
        let mut bytes = Vec::new();
        entry.read_to_end(&mut bytes).unwrap();
        if name == "modelDescription.xml" {
            bytes = edit(std::str::from_utf8(&bytes).unwrap()).into_bytes();
        }
        if entry.is_dir() {
            out.add_directory(name, zip::write::SimpleFileOptions::default())
                .unwrap();
        } else {
            out.start_file(name, zip::write::SimpleFileOptions::default())
                .unwrap();
            out.write_all(&bytes).unwrap();
        }
    }
    out.finish().unwrap();
}

/// Controller `cs` and leg `ls` given the wrong way round, or the controller given twice:
/// refused with exit status 2, saying which (either FMI version's archives).
fn refuses_the_two_swapped_or_the_controller_twice(cs: &str, ls: &str) {
    let (code, e) = failure(&["--controller", ls, "--leg", cs]);
    assert_eq!(code, 2);
    assert!(e.contains("swapped"), "{e}");
    assert!(
        e.contains("tau1 is an input; the contract needs an output"),
        "{e}"
    );
    let (code, e) = failure(&["--controller", cs, "--leg", cs]);
    assert_eq!(code, 2);
    assert!(
        e.contains("--leg") && e.contains("looks like a controller FMU"),
        "{e}"
    );
}

/// A copy of controller `c` with `mode` and `e_norm` renamed, run against `leg`: refused with
/// exit status 2, naming both (either FMI version's archive).
fn refuses_a_controller_without_mode_and_e_norm(c: &Path, leg: &str, dir: &Path) {
    let lacking = dir.join("Lacking.fmu");
    edited_fmu(c, &lacking, |xml| {
        xml.replace("name=\"mode\"", "name=\"op_mode\"")
            .replace("name=\"e_norm\"", "name=\"err\"")
    });
    let (code, e) = failure(&["--controller", lacking.to_str().unwrap(), "--leg", leg]);
    assert_eq!(code, 2);
    assert!(
        e.contains("mode is missing") && e.contains("e_norm is missing"),
        "{e}"
    );
}

#[test]
fn a_wrong_fmu_is_refused_with_what_it_lacks() {
    let (c, l) = (fmu("RehabController"), fmu("Leg2Dof"));
    let (cs, ls) = (c.to_str().unwrap(), l.to_str().unwrap());
    refuses_the_two_swapped_or_the_controller_twice(cs, ls);

    let dir = scratch("wrong");
    let junk = dir.join("junk.fmu");
    std::fs::write(&junk, b"not a zip archive").unwrap();
    let (code, e) = failure(&["--controller", junk.to_str().unwrap(), "--leg", ls]);
    assert_eq!(code, 2);
    assert!(e.contains("junk.fmu: not a usable FMU"), "{e}");
    let (_, e) = failure(&["--controller", "nowhere.fmu", "--leg", ls]);
    assert!(e.contains("nowhere.fmu: no such file"), "{e}");

    // A controller without the outputs the summary needs.
    refuses_a_controller_without_mode_and_e_norm(&c, ls, &dir);
    // A leg whose coupling output is declared as an Integer.
    let odd = dir.join("Odd.fmu");
    edited_fmu(&l, &odd, |xml| {
        let at = xml.find("name=\"Fh_x\"").unwrap();
        let real = at + xml[at..].find("<Real").unwrap();
        let end = real + xml[real..].find("/>").unwrap() + 2;
        format!("{}<Integer/>{}", &xml[..real], &xml[end..])
    });
    let (_, e) = failure(&["--controller", cs, "--leg", odd.to_str().unwrap()]);
    assert!(
        e.contains("Fh_x is Integer; the contract needs Real"),
        "{e}"
    );
}

#[test]
fn list_and_help() {
    let (c, l) = (fmu("RehabController"), fmu("Leg2Dof"));
    let out = cosim(&[
        "--controller",
        c.to_str().unwrap(),
        "--leg",
        l.to_str().unwrap(),
        "--list",
    ]);
    assert!(out.status.success());
    let text = String::from_utf8(out.stdout).unwrap();
    assert!(text.contains("controller.a "), "{text}");
    assert!(text.contains("leg.scenario "), "{text}");
    assert!(text.contains("[in both: qualify it]"), "{text}");
    let out = cosim(&["--help"]);
    assert!(out.status.success());
    assert!(String::from_utf8(out.stdout)
        .unwrap()
        .contains("--set NAME=VALUE"));
    let (code, e) = failure(&["--controller", "c.fmu"]);
    assert_eq!(code, 2);
    assert!(e.contains("--leg is required"), "{e}");
}

/// The issue's first table, through the packaged FMUs: a leg 5 % heavier or lighter than the
/// controller's model, or with its thigh's centre of mass 1 cm off, runs the paper's course
/// with `adapt = true` (the default), and falls out of it with the paper's law.
#[test]
fn a_leg_that_is_not_the_model_runs_the_paper_course() {
    for sets in [
        &["leg.m1=8.4", "leg.m2=8.4"][..],
        &["leg.m1=7.6", "leg.m2=7.6"][..],
        &["leg.lc1=0.31"][..],
    ] {
        let s = with_sets("280", sets, &[]);
        let exit = f(&s["initial_stop_s"]);
        assert!((exit - 4.436).abs() <= 0.002, "{sets:?}: {s}");
        // one stop after the initial one: the push's, at about 273.4 s
        assert_eq!(s["safety_stop_count"], 1, "{sets:?}: {s}");
        assert!((f(&s["first_stop_t"]) - 273.4).abs() < 0.5, "{sets:?}: {s}");
        assert_eq!(s["supervisor_stop_count"], 0, "{sets:?}: {s}");
        assert!(
            f(&s["mode_share"]["patient_dominant"]) > 0.4,
            "{sets:?}: {s}"
        );

        let mut paper_law: Vec<&str> = sets.to_vec();
        paper_law.push("controller.adapt=false");
        let off = with_sets("20", &paper_law, &[]);
        // the heavier and the lighter leg leave the joint range during the initial stop, the
        // other one stops again at once: the paper's stop only damps
        assert!(
            f(&off["mode_share"]["safety_stop"]) > 0.5,
            "{paper_law:?}: {off}"
        );
    }
}

/// `--coupling jacobi` through the FMUs is the in-process closed loop coupled Jacobi: every
/// contract column of every row, the first step's (the leg on the controller's outputs after
/// initialization) included. The summary says which coupling ran.
#[test]
fn jacobi_through_the_fmus_is_the_in_process_jacobi_loop() {
    let dir = scratch("jacobi");
    let csv = dir.join("run.csv");
    let s = summary(&[
        "--stop",
        "12",
        "--coupling",
        "jacobi",
        "--out",
        csv.to_str().unwrap(),
        "--every",
        "1",
    ]);
    assert_eq!(s["coupling"], "jacobi");
    let text = std::fs::read_to_string(&csv).unwrap();
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let rows: Vec<Vec<f64>> = lines
        .map(|l| l.split(',').map(|v| v.parse().unwrap()).collect())
        .collect();
    let mut sim = ClosedLoop::new(
        Params::default(),
        Scenario::built_in("paper").unwrap(),
        1e-3,
    )
    .unwrap()
    .coupled(Coupling::Jacobi);
    let mut records = Vec::new();
    sim.run_until(12.0, |r| records.push(*r));
    assert_eq!(rows.len(), records.len());
    let mut gauss_seidel = simulate(
        Params::default(),
        Scenario::built_in("paper").unwrap(),
        1e-3,
        12.0,
    )
    .unwrap()
    .into_iter();
    let mut differs_from_gauss_seidel = false;
    for (i, (row, rec)) in rows.iter().zip(&records).enumerate() {
        let want = rec.row();
        let gs = gauss_seidel.next().unwrap().row();
        for (j, name) in report::COLUMNS.iter().enumerate() {
            if *name == "resume" {
                continue;
            }
            let got = row[header.iter().position(|h| h == name).unwrap()];
            assert!(close(got, want[j]), "row {i} {name}: {got} vs {}", want[j]);
            differs_from_gauss_seidel |= !close(got, gs[j]);
        }
    }
    // (the coupling reached the master: the leg's answer is not the Gauss–Seidel loop's)
    assert!(differs_from_gauss_seidel);
}

#[test]
fn jacobi_at_1_ms_leaves_the_initial_stop_within_10_ms_of_gauss_seidel() {
    let default = with_sets("30", &["leg.scenario=weak"], &[]);
    let gauss_seidel = with_sets("30", &["leg.scenario=weak"], &["--coupling=gauss-seidel"]);
    let jacobi = with_sets("30", &["leg.scenario=weak"], &["--coupling", "jacobi"]);
    assert_eq!(default["coupling"], "gauss-seidel");
    assert_eq!(gauss_seidel["coupling"], "gauss-seidel");
    // Gauss–Seidel named is the default, figure for figure.
    let mut a = default.as_object().unwrap().clone();
    let mut b = gauss_seidel.as_object().unwrap().clone();
    a.remove("wall_s");
    b.remove("wall_s");
    assert_eq!(a, b);
    let (e_gs, e_j) = (f(&default["initial_stop_s"]), f(&jacobi["initial_stop_s"]));
    assert!(
        (e_gs - e_j).abs() <= 0.010,
        "exit {e_gs} s vs {e_j} s under Jacobi"
    );
    assert!((e_j - 4.435).abs() <= 0.010, "{jacobi}");
    assert_eq!(jacobi["safety_stop_count"], 0, "{jacobi}");
    assert_eq!(jacobi["supervisor_stop_count"], 0, "{jacobi}");
    assert_ne!(jacobi["rms_e_per_cycle"], default["rms_e_per_cycle"]);
}

/// The issue's loops through the FMUs, on the paper's leg and a leg 20 % heavier, the `weak`
/// patient for 30 s: Jacobi at 1–20 ms, Gauss–Seidel at 10 and 20 ms, and Gauss–Seidel at
/// 1 ms with 0–20 ms of sensor delay. In each the initial stop ends within 0.05 s of 4.435 s,
/// the supervisor never stops the robot, the weak patient is never stopped again, and the
/// leg's speed readings (the true speed one delay earlier; the run is longer by the delay so
/// that they cover the 30 s) stay within dq_max = 3 rad/s.
#[test]
fn the_slow_loops_of_the_issue_hold_through_the_fmus() {
    let dir = scratch("slow");
    let mut failures = Vec::new();
    let mut cases: Vec<(&str, f64, u32)> = Vec::new();
    for h in [1e-3, 2e-3, 5e-3, 10e-3, 20e-3] {
        cases.push(("jacobi", h, 0));
    }
    for h in [10e-3, 20e-3] {
        cases.push(("gauss-seidel", h, 0));
    }
    for delay in [5, 10, 15, 20] {
        cases.push(("gauss-seidel", 1e-3, delay));
    }
    for leg in [&[][..], &["leg.m1=9.6", "leg.m2=9.6"][..]] {
        for (i, (coupling, h, delay)) in cases.iter().enumerate() {
            let csv = dir.join(format!("{i}-{}.csv", leg.len()));
            let stop = (30.0 + *delay as f64 * 1e-3).to_string();
            let delay_set = format!("leg.delay_steps={delay}");
            let mut sets = vec!["leg.scenario=weak", delay_set.as_str()];
            sets.extend_from_slice(leg);
            let step = h.to_string();
            let s = with_sets(
                &stop,
                &sets,
                &[
                    "--step",
                    &step,
                    "--coupling",
                    coupling,
                    "--out",
                    csv.to_str().unwrap(),
                    "--every",
                    "1",
                ],
            );
            let who = format!("{leg:?} {coupling} {} ms, delay {delay} ms", h * 1e3);
            let exit = f(&s["initial_stop_s"]);
            if (exit - 4.435).abs() > 0.05 {
                failures.push(format!("{who}: exit at {exit} s"));
            }
            if s["supervisor_stop_count"] != 0 || s["safety_stop_count"] != 0 {
                failures.push(format!(
                    "{who}: stopped: {} {}",
                    s["supervisor_stop_count"], s["supervisor_events"]
                ));
            }
            let text = std::fs::read_to_string(&csv).unwrap();
            let mut lines = text.lines();
            let header: Vec<&str> = lines.next().unwrap().split(',').collect();
            let at = |n: &str| header.iter().position(|h| *h == n).unwrap();
            let (i1, i2) = (at("dq1"), at("dq2"));
            // (a NaN reading counts as the fastest: f64::max would drop it)
            let fastest = lines
                .map(|l| {
                    let v: Vec<&str> = l.split(',').collect();
                    let dq1: f64 = v[i1].parse().unwrap();
                    let dq2: f64 = v[i2].parse().unwrap();
                    if dq1.is_nan() || dq2.is_nan() {
                        f64::NAN
                    } else {
                        dq1.abs().max(dq2.abs())
                    }
                })
                .fold(0.0, |a: f64, b| if b.is_nan() || b > a { b } else { a });
            if fastest.is_nan() || fastest > 3.0 {
                failures.push(format!("{who}: a joint at {fastest} rad/s"));
            }
            // the summary's own figure is the same reading's
            let max_abs_dq = f(&s["max_abs_dq"]);
            assert!(
                close(max_abs_dq, fastest),
                "{who}: {max_abs_dq} vs {fastest}"
            );
            println!(
                "{who}: exit {exit:.3} s, fastest reading {fastest:.3} rad/s, last-cycle RMS |e| {:.4} rad",
                f(s["rms_e_per_cycle"].as_array().unwrap().last().unwrap())
            );
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

/// A therapist's table at slow loops: gait.csv (q̈_d up to 1.05 rad/s², 24 times Eq 56's)
/// through the FMUs, weak and strong for 30 s, Jacobi at 10 and 20 ms, Gauss–Seidel at 20 ms
/// and at 1 ms with 20 ms of sensor delay. The initial stop ends within 0.05 s of 1.004 s
/// (where gait.csv first comes within a of q0), nothing stops the robot after it, no speed
/// reading passes dq_max = 3 rad/s, and the weak patient's last cycle tracks within 0.02 rad.
#[test]
fn a_trajectory_table_holds_at_slow_loops() {
    let mut failures = Vec::new();
    let cases: [(&str, &str, &str); 4] = [
        ("jacobi", "0.01", "0"),
        ("jacobi", "0.02", "0"),
        ("gauss-seidel", "0.02", "0"),
        ("gauss-seidel", "0.001", "20"),
    ];
    for (coupling, step, delay) in cases {
        for patient in ["weak", "strong"] {
            let delay_set = format!("leg.delay_steps={delay}");
            let scenario = format!("leg.scenario={patient}");
            let sets = [
                "controller.trajectory=gait.csv",
                scenario.as_str(),
                delay_set.as_str(),
            ];
            let s = with_sets("30", &sets, &["--step", step, "--coupling", coupling]);
            let who = format!("{patient}, {coupling} {step} s, delay {delay} steps");
            let exit = f(&s["initial_stop_s"]);
            if (exit - 1.004).abs() > 0.05 {
                failures.push(format!("{who}: exit at {exit} s"));
            }
            if s["supervisor_stop_count"] != 0 || s["safety_stop_count"] != 0 {
                failures.push(format!("{who}: stopped: {}", s["supervisor_events"]));
            }
            let fastest = f(&s["max_abs_dq"]);
            if fastest > 3.0 {
                failures.push(format!("{who}: a joint at {fastest} rad/s"));
            }
            let rms = f(s["rms_e_per_cycle"].as_array().unwrap().last().unwrap());
            if patient == "weak" && rms > 0.02 {
                failures.push(format!("{who}: last-cycle RMS |e| {rms} rad"));
            }
            println!("{who}: exit {exit:.3} s, fastest {fastest:.3} rad/s, last-cycle RMS |e| {rms:.4} rad");
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

/// Beyond the slow loops the gains find for themselves: Jacobi at 20 ms with 20 ms of sensor
/// delay (about 50 ms of loop delay). Declared (`loop_delay = 0.02`), the weak and the strong
/// patient run 60 s on the paper's leg with the initial stop ending on time, no stop after it
/// and no speed reading beyond dq_max (README, "Where the stop does not hold").
#[test]
fn a_declared_delay_holds_where_an_undeclared_one_is_too_long() {
    for patient in ["weak", "strong"] {
        let scenario = format!("leg.scenario={patient}");
        let sets = [
            scenario.as_str(),
            "leg.delay_steps=1",
            "controller.loop_delay=0.02",
        ];
        let s = with_sets("60", &sets, &["--step", "0.02", "--coupling", "jacobi"]);
        let exit = f(&s["initial_stop_s"]);
        assert!((exit - 4.435).abs() <= 0.05, "{patient}: exit at {exit} s");
        assert_eq!(
            s["safety_stop_count"], 0,
            "{patient}: {}",
            s["supervisor_events"]
        );
        let fastest = f(&s["max_abs_dq"]);
        assert!(fastest <= 3.0, "{patient}: a joint at {fastest} rad/s");
        println!("{patient}: exit {exit:.3} s, fastest {fastest:.3} rad/s");
    }
    // Undeclared, the same loop is beyond the stop (the README's limit, pinned like a strict
    // xfail: a fix makes this fail, and the README's paragraph goes with it).
    let s = with_sets(
        "60",
        &["leg.scenario=weak", "leg.delay_steps=1"],
        &["--step", "0.02", "--coupling", "jacobi"],
    );
    assert!(
        s["supervisor_stop_count"].as_u64().unwrap() >= 1 && f(&s["max_abs_dq"]) > 3.0,
        "the undeclared 50 ms loop no longer trips the supervisor: {s}"
    );
}

#[test]
fn an_unknown_coupling_is_refused_with_the_choices() {
    let (c, l) = (fmu("RehabController"), fmu("Leg2Dof"));
    let (c, l) = (c.to_str().unwrap(), l.to_str().unwrap());
    let (code, e) = failure(&["--controller", c, "--leg", l, "--coupling", "parallel"]);
    assert_eq!(code, 2);
    assert!(
        e.contains("--coupling parallel: unknown coupling")
            && e.contains("gauss-seidel")
            && e.contains("jacobi"),
        "{e}"
    );
    let (code, e) = failure(&["--controller", c, "--leg", l, "--coupling"]);
    assert_eq!(code, 2);
    assert!(e.contains("--coupling needs a value"), "{e}");
    let out = cosim(&["--help"]);
    let help = String::from_utf8(out.stdout).unwrap();
    assert!(
        help.contains("--coupling C") && help.contains("libcosim"),
        "{help}"
    );
}

/// The summary of `c` with `l` and `extra`, without what differs between two runs of one
/// course (the wall time, the CSV's path).
fn figures(c: &Path, l: &Path, extra: &[&str]) -> serde_json::Map<String, Value> {
    let Value::Object(mut s) = summary_of(c, l, extra) else {
        panic!("the summary is not an object")
    };
    s.remove("wall_s").expect("a wall time");
    s.remove("csv").expect("a csv entry");
    s
}

/// The FMI 3.0 archives through rehab-cosim are the FMI 2.0 ones: the same summary, figure
/// for figure, and the same CSV, byte for byte, Gauss–Seidel and Jacobi, with a controller
/// parameter, a leg parameter and the leg's String parameter set (each of which changes the
/// run: the sets reach the FMI 3.0 FMUs).
#[test]
fn the_fmi3_pair_runs_as_the_fmi2_pair_bit_for_bit() {
    let dir = scratch("fmi3");
    let (c2, l2) = (fmu("RehabController"), fmu("Leg2Dof"));
    let (c3, l3) = (fmu3("RehabController"), fmu3("Leg2Dof"));
    let sets = [
        "--set",
        "a=0.3",
        "--set",
        "leg.m1=8.4",
        "--set",
        "leg.scenario=weak",
    ];
    for coupling in ["gauss-seidel", "jacobi"] {
        let (csv2, csv3) = (
            dir.join(format!("{coupling}-2.csv")),
            dir.join(format!("{coupling}-3.csv")),
        );
        let run = |c: &Path, l: &Path, csv: &Path| {
            let mut args = vec!["--stop", "20", "--coupling", coupling, "--every", "1"];
            args.extend(["--out", csv.to_str().unwrap()]);
            args.extend_from_slice(&sets);
            figures(c, l, &args)
        };
        let s2 = run(&c2, &l2, &csv2);
        let s3 = run(&c3, &l3, &csv3);
        assert_eq!(s3, s2, "{coupling}");
        assert_eq!(s3["coupling"], coupling);
        assert_eq!(s3["steps"], 20000);
        assert_eq!(s3["set"]["controller"]["a"], "0.3");
        assert_eq!(s3["set"]["leg"]["m1"], "8.4");
        let (b2, b3) = (std::fs::read(&csv2).unwrap(), std::fs::read(&csv3).unwrap());
        assert_eq!(b2.len(), b3.len(), "{coupling}: the CSVs' sizes");
        assert!(b2 == b3, "{coupling}: the CSVs differ");
        assert_eq!(b3.iter().filter(|&&b| b == b'\n').count(), 20001);
        // Each set changes the FMI 3.0 run: the run without it differs.
        for i in (1..sets.len()).step_by(2) {
            let mut args = vec!["--stop", "20", "--coupling", coupling];
            for j in (1..sets.len()).step_by(2).filter(|&j| j != i) {
                args.extend(["--set", sets[j]]);
            }
            let without = figures(&c3, &l3, &args);
            assert_ne!(
                without["rms_e_per_cycle"], s3["rms_e_per_cycle"],
                "{coupling}: {} changes nothing",
                sets[i]
            );
        }
    }
}

/// `--list` on the FMI 3.0 archives: the FMI 2.0 list line for line, each type in FMI 3.0's
/// words, and not the independent variable `time` (which both FMI 3.0 FMUs declare).
#[test]
fn list_works_for_fmi3_and_leaves_out_time() {
    let list = |c: &Path, l: &Path| {
        let out = cosim(&[
            "--controller",
            c.to_str().unwrap(),
            "--leg",
            l.to_str().unwrap(),
            "--list",
        ]);
        assert!(
            out.status.success(),
            "{}",
            String::from_utf8_lossy(&out.stderr)
        );
        String::from_utf8(out.stdout).unwrap()
    };
    let two = list(&fmu("RehabController"), &fmu("Leg2Dof"));
    let three = list(&fmu3("RehabController"), &fmu3("Leg2Dof"));
    assert!(three.contains("controller.a "), "{three}");
    assert!(three.contains("leg.scenario "), "{three}");
    assert!(three.contains("[in both: qualify it]"), "{three}");
    assert!(
        three
            .lines()
            .all(|l| !l.starts_with("controller.time ") && !l.starts_with("leg.time ")),
        "{three}"
    );
    let in_fmi3_words = |line: &str| {
        line.replacen(" Real     ", " Float64  ", 1)
            .replacen(" Integer  ", " Int32    ", 1)
    };
    let want: Vec<String> = two.lines().map(in_fmi3_words).collect();
    let got: Vec<&str> = three.lines().collect();
    assert_eq!(got, want);
    assert!(got.len() > 100, "{three}");
}

/// The refusals on FMI 3.0 archives, exit status 2: the two swapped, the controller given
/// twice, a controller and a leg that lack or mis-declare contract variables (named in FMI 3.0's
/// types), names neither FMU has, and the independent variable `time`, bare or qualified.
#[test]
fn fmi3_archives_are_refused_as_fmi2_ones_are() {
    let (c, l) = (fmu3("RehabController"), fmu3("Leg2Dof"));
    let (cs, ls) = (c.to_str().unwrap(), l.to_str().unwrap());
    refuses_the_two_swapped_or_the_controller_twice(cs, ls);

    let dir = scratch("wrong3");
    refuses_a_controller_without_mode_and_e_norm(&c, ls, &dir);
    let odd = dir.join("Odd.fmu");
    edited_fmu(&l, &odd, |xml| {
        let at = xml.find("<Float64 name=\"Fh_x\"").unwrap();
        format!("{}<Int32{}", &xml[..at], &xml[at + "<Float64".len()..])
    });
    let (code, e) = failure(&["--controller", cs, "--leg", odd.to_str().unwrap()]);
    assert_eq!(code, 2);
    assert!(
        e.contains("Fh_x is Int32; the contract needs Float64"),
        "{e}"
    );

    let run = |set: &str| failure(&["--controller", cs, "--leg", ls, "--stop", "1", "--set", set]);
    let (code, e) = run("no_such=1");
    assert_eq!(code, 2);
    assert!(
        e.contains("neither RehabController nor Leg2Dof has a variable no_such"),
        "{e}"
    );
    let (code, e) = run("leg.a=0.3");
    assert_eq!(code, 2);
    assert!(e.contains("leg (Leg2Dof) has no variable a"), "{e}");
    let (code, e) = run("m1=4");
    assert_eq!(code, 2);
    assert!(
        e.contains("both RehabController and Leg2Dof") && e.contains("controller.m1"),
        "{e}"
    );
    let (code, e) = run("a=steep");
    assert_eq!(code, 2);
    assert!(e.contains("`steep` is not a valid Float64"), "{e}");
    for (set, model) in [
        ("time=1", "RehabController"),
        ("controller.time=1", "RehabController"),
        ("leg.time=1", "Leg2Dof"),
    ] {
        let (code, e) = run(set);
        assert_eq!(code, 2, "{set}");
        assert!(
            e.contains(&format!(
                "{model}'s time is the independent variable and cannot be set"
            )) && !e.contains("write controller.time"),
            "{set}: {e}"
        );
    }
}

/// A controller and a leg of two FMI versions are refused, exit status 2, for a run and for
/// `--list`, either way round, naming both versions (README, "One run from the command line").
#[test]
fn a_pair_of_two_fmi_versions_is_refused() {
    for (c, l, cv, lv) in [
        (fmu3("RehabController"), fmu("Leg2Dof"), "3.0", "2.0"),
        (fmu("RehabController"), fmu3("Leg2Dof"), "2.0", "3.0"),
    ] {
        let (cs, ls) = (c.to_str().unwrap(), l.to_str().unwrap());
        for extra in [&["--stop", "1"][..], &["--list"][..]] {
            let mut args = vec!["--controller", cs, "--leg", ls];
            args.extend_from_slice(extra);
            let (code, e) = failure(&args);
            assert_eq!(code, 2, "{args:?}: {e}");
            assert!(
                e.contains(&format!("--controller {cs} is an FMI {cv} FMU"))
                    && e.contains(&format!("--leg {ls} an FMI {lv} one"))
                    && e.contains("must be of one FMI version"),
                "{args:?}: {e}"
            );
        }
    }
}
