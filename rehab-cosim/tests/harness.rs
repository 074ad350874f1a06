//! rehab-cosim against the importer's own Master loop: the same numbers, about the same speed,
//! and no per-call trace logging left on (which once made a 280 s run four times slower).

use fmi_import::fmi3::Fmu3;
use fmi_import::{CoSimFmu, CoSimInstance, Description, Fmu, Unpacked};
use rehab_cosim::master::{Master, Options};
use std::path::{Path, PathBuf};
use std::process::Command;
use std::time::{Duration, Instant};

mod common;
use common::{fmu, fmu3};

/// The bare harness: the Master stepping the paper run, recording what the CLI records, on
/// the FMI 2.0 archives.
fn harness(stop: f64) -> (Duration, f64, Vec<fmi_import::LogLine>) {
    harness_of(stop, fmu, |p| Fmu::unpack(p))
}

/// The bare harness on the archives `path` names, of the version `unpack` reads.
fn harness_of<D: Description>(
    stop: f64,
    path: fn(&str) -> PathBuf,
    unpack: fn(&Path) -> Result<Unpacked<D>, fmi_import::Error>,
) -> (Duration, f64, Vec<fmi_import::LogLine>)
where
    Unpacked<D>: CoSimFmu,
{
    let t0 = Instant::now();
    let c = unpack(&path("RehabController")).unwrap();
    let l = unpack(&path("Leg2Dof")).unwrap();
    let cols = rehab_cosim::run::columns(c.model_description(), l.model_description());
    let names: Vec<&str> = cols.iter().map(String::as_str).collect();
    let options = Options {
        stop,
        ..Options::default()
    };
    let mut m = Master::new(&c, &l, options, &names).unwrap();
    let i_e = cols.iter().position(|c| c == "e_norm").unwrap();
    let mut row = vec![0.0; cols.len()];
    let (mut sum, mut n) = (0.0, 0u64);
    let mut log = Vec::new();
    while !m.done() {
        assert!(m.step(&mut row).unwrap().is_success());
        sum += row[i_e] * row[i_e];
        n += 1;
        log.extend(m.controller.take_log());
        log.extend(m.plant.take_log());
    }
    m.terminate().unwrap();
    (t0.elapsed(), (sum / n as f64).sqrt(), log)
}

fn cli(stop: f64) -> (Duration, serde_json::Value) {
    cli_of(stop, fmu)
}

fn cli_of(stop: f64, path: fn(&str) -> PathBuf) -> (Duration, serde_json::Value) {
    let t0 = Instant::now();
    let out = Command::new(env!("CARGO_BIN_EXE_rehab-cosim"))
        .args(["--controller", path("RehabController").to_str().unwrap()])
        .args(["--leg", path("Leg2Dof").to_str().unwrap()])
        .args(["--stop", &stop.to_string()])
        .output()
        .unwrap();
    let elapsed = t0.elapsed();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    (elapsed, serde_json::from_slice(&out.stdout).unwrap())
}

#[test]
fn the_master_logs_only_what_it_asked_for() {
    let (_, _, log) = harness(10.0);
    let traces: Vec<_> = log.iter().filter(|l| l.category == "logAll").collect();
    assert!(
        traces.is_empty(),
        "{} call traces, e.g. {:?}",
        traces.len(),
        traces.first()
    );
    // The events it did ask for still arrive: the exit from the initial stop at 4.435 s.
    assert!(
        log.iter()
            .any(|l| l.category == "logEvents" && l.message.starts_with("t = 4.43")),
        "{log:?}"
    );
}

/// How fast each is goes in the benchmarks (`paper_280s`), not in a test: a timed assertion
/// fails on a busy machine. The times are printed for the reader.
#[test]
fn a_280_s_run_agrees_with_the_bare_harness() {
    let (h, rms, _) = harness(280.0);
    let (c, s) = cli(280.0);
    println!(
        "280 s run: harness {h:?}, rehab-cosim {c:?} (process, unpacking and summary included)"
    );
    assert_eq!(s["rms_e"].as_f64().unwrap(), rms);
}

/// The FMI 3.0 archives through rehab-cosim and through the bare harness of the same version
/// (the master's `Master3`): the same RMS ‖e‖, and no call traces logged.
#[test]
fn an_fmi3_run_agrees_with_the_bare_harness() {
    let (_, rms, log) = harness_of(30.0, fmu3, |p| Fmu3::unpack(p));
    let (_, s) = cli_of(30.0, fmu3);
    assert_eq!(s["rms_e"].as_f64().unwrap(), rms);
    assert!(log.iter().all(|l| l.category != "logAll"), "{log:?}");
}
