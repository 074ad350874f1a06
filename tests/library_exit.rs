//! A library leaves nothing behind in its host: a process that loads the packaged FMUs, runs
//! them and exits normally exits with status 0, whether it unloaded the library first or not.
//!
//! Each case runs in a child process (this test binary again, running one ignored test), since
//! what can go wrong happens after `main` returns: an exit handler the library left registered
//! would run after the library was unmapped and kill the child with SIGSEGV.

mod common;

use common::reliability::*;
use std::process::Command;

/// Set in the child to the case it runs.
const CASE: &str = "REHAB_FMU_EXIT_CASE";

/// A second of the paper's co-simulation through both FMUs, every instance freed.
fn session(f: &Fmus) {
    let mut sim = CoSim::new(f, |_, _| {});
    // every step's status is checked on the way
    sim.run_until(1.0, |_| {});
    assert_eq!(sim.k, 1000);
}

/// Runs the ignored test `name` in a child process and returns its combined output.
fn run_child(name: &str) -> String {
    let exe = std::env::current_exe().expect("the test binary");
    let out = Command::new(exe)
        .args([name, "--exact", "--include-ignored", "--test-threads=1"])
        .env(CASE, name)
        .output()
        .expect("the test binary runs again");
    let text = format!(
        "{}{}",
        String::from_utf8_lossy(&out.stdout),
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(
        out.status.success(),
        "the host of `{name}` ended with {} (a signal is a crash at exit):\n{text}",
        out.status
    );
    // the child ran the case, and it passed
    assert!(text.contains("1 passed"), "{text}");
    text
}

#[test]
fn a_host_that_unloads_the_library_exits_cleanly() {
    run_child("child_unloads_before_exit");
}

#[test]
fn a_host_that_keeps_the_library_loaded_exits_cleanly() {
    run_child("child_exits_with_the_library_loaded");
}

#[test]
fn a_host_that_exits_with_an_instance_alive_exits_cleanly() {
    run_child("child_exits_with_an_instance_alive");
}

#[test]
#[ignore = "a child of the tests above"]
fn child_unloads_before_exit() {
    let f = Fmus::load();
    session(&f);
    // dropping the last handles unloads both libraries (dlclose); the process then exits
    drop(f);
    assert!(std::env::var_os(CASE).is_some());
}

#[test]
#[ignore = "a child of the tests above"]
fn child_exits_with_the_library_loaded() {
    let f = Fmus::load();
    session(&f);
    // never unloaded: the library's finalizer runs at exit instead
    std::mem::forget(f);
}

#[test]
#[ignore = "a child of the tests above"]
fn child_exits_with_an_instance_alive() {
    let f = Fmus::load();
    session(&f);
    let inst = f.instance(Model::Controller, "left alive");
    initialize(&inst);
    assert!(inst.do_step(0.0, H, true).is_success());
    // neither freed nor unloaded: at exit the finalizer must leave the tables to it
    std::mem::forget(inst);
    std::mem::forget(f);
}
