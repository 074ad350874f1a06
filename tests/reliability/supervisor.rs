//! The safety supervisor and the way out of a stop, through the real shared library: each kind
//! of fault stops the robot in the very step it appears, answered with fmi2Warning and a
//! logged reason; the stop holds while the fault does and is left only with sane inputs and
//! ‖e‖ ≤ b; the commanded torque never exceeds tau_max; `resume` brings the robot back to the
//! path after the push-stop of the paper's run.

use crate::common;

use common::reliability::*;
use fmi_import::{Instance, LogLine, Status};

const STOP: i32 = 0;
const ROBOT_DOMINANT: i32 = 1;

fn listen(c: &Instance) {
    let s = c
        .set_debug_logging(true, &["logEvents", "logStatusWarning"])
        .unwrap();
    expect_ok(s, c, "fmi2SetDebugLogging");
}

fn param(f: &Fmus, c: &Instance, name: &str) -> f64 {
    let mut v = [0.0];
    expect_ok(
        c.get_real(&[f.vr(Model::Controller, name)], &mut v),
        c,
        name,
    );
    v[0]
}

/// The lines a supervisor stop must leave: a warning and an event, both with the reason.
fn assert_reported(lines: &[LogLine], reason: &str, context: &str) {
    for (status, category) in [
        (Status::Warning, "logStatusWarning"),
        (Status::Ok, "logEvents"),
    ] {
        assert!(
            lines.iter().any(|l| l.status == status
                && l.category == category
                && l.message.contains("supervisor")
                && l.message.contains(reason)),
            "{context}: no {category} line with \"{reason}\": {lines:#?}"
        );
    }
}

/// Input index (q1 q2 dq1 dq2 Fh_x Fh_y), value, and what the reason must say.
fn input_faults() -> Vec<(usize, f64, String)> {
    let mut v = Vec::new();
    for (i, name) in PLANT_TO_CONTROLLER.iter().enumerate() {
        for bad in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
            v.push((i, bad, format!("input {name} is not a finite number")));
        }
    }
    v.push((0, -1.0, "q1 = -1.0000 rad outside the joint range".into()));
    v.push((0, 2.0, "q1 = 2.0000 rad outside the joint range".into()));
    v.push((1, 0.2, "q2 = 0.2000 rad outside the joint range".into()));
    v.push((1, -3.0, "q2 = -3.0000 rad outside the joint range".into()));
    v.push((
        2,
        3.5,
        "|dq1| = 3.5000 rad/s exceeds dq_max = 3 rad/s".into(),
    ));
    v.push((
        3,
        -3.2,
        "|dq2| = 3.2000 rad/s exceeds dq_max = 3 rad/s".into(),
    ));
    v.push((4, 200.0, "|Fh| = 200.00 N exceeds Fh_max = 150 N".into()));
    v.push((5, -151.0, "exceeds Fh_max = 150 N".into()));
    v
}

/// From robot-dominant mode at 30 s: the fault stops the robot in its first step and holds
/// it for as long as it lasts (20 ms here), with the torque within its limit; once the inputs
/// are sane the stop is left only when ‖e‖ ≤ b, and that is logged too.
#[test]
fn each_fault_stops_at_once_holds_and_is_left_only_with_sane_inputs_and_small_error() {
    let f = Fmus::load();
    let mut sim = CoSim::new(&f, |c, _| listen(c));
    sim.run_until(30.0, |_| {});
    let k = sim.k;
    let (c_state, l_state) = {
        let (c, l) = sim.save();
        (c.into_raw(), l.into_raw())
    };
    let (tau_max, b) = (param(&f, &sim.c, "tau_max"), param(&f, &sim.c, "b"));
    let restore = |sim: &mut CoSim<'_>| {
        // SAFETY: live states of these instances, freed only by fmi2FreeInstance.
        unsafe {
            let r = (sim.c.functions().set_fmu_state)(sim.c.component(), c_state);
            assert_eq!(Status::from_raw(r), Status::Ok);
            let r = (sim.l.functions().set_fmu_state)(sim.l.component(), l_state);
            assert_eq!(Status::from_raw(r), Status::Ok);
        }
        sim.k = k;
        sim.c.take_log();
    };

    for (i, value, reason) in input_faults() {
        let inject = move |x: &mut [f64; 6]| x[i] = value;
        restore(&mut sim);
        let first = sim.step_with(inject);
        let context = format!("{reason} at t = {}", first.t);
        assert_eq!(first.status, Status::Warning, "{context}");
        assert_eq!(first.mode, STOP, "{context}");
        assert!(first.supervisor_stop, "{context}");
        assert!(
            first
                .tau
                .iter()
                .all(|v| v.is_finite() && v.abs() <= tau_max),
            "{context}: {:?}",
            first.tau
        );
        let lines = sim.c.take_log();
        assert_reported(&lines, &reason, &context);
        assert!(
            logged(&lines, &["robot-dominant -> safety-stop"]),
            "{context}: {lines:#?}"
        );
        // While the fault lasts the stop holds, even where ‖e‖ ≤ b (the path is near: only a
        // joint-range fault makes the controller believe the leg is far), and no further
        // warnings are raised for it.
        let mut held_near_the_path = 0;
        for _ in 0..20 {
            let s = sim.step_with(inject);
            assert_eq!(s.mode, STOP, "{context}: left at t = {}", s.t);
            assert!(s.supervisor_stop, "{context}");
            if s.status != Status::Ok {
                // only for a fault of another kind (the torque that neutralises a force the
                // leg does not feel moves it, until its speed is a fault of its own)
                assert_eq!(s.status, Status::Warning, "{context}: t = {}", s.t);
                assert!(
                    logged(&sim.c.take_log(), &["safety-stop held by the supervisor"]),
                    "{context}: t = {}",
                    s.t
                );
            }
            assert!(s.tau.iter().all(|v| v.abs() <= tau_max), "{context}");
            held_near_the_path += usize::from(s.e_norm <= b);
        }
        if !reason.contains("joint range") {
            assert!(held_near_the_path > 0, "{context}: ‖e‖ > b all along");
        }
        // Sane again: the stop is left at the first step with ‖e‖ ≤ b, not before.
        let mut left = None;
        while sim.time() < 70.0 {
            let s = sim.step();
            assert!(s.tau.iter().all(|v| v.abs() <= tau_max), "{context}");
            if s.mode != STOP {
                left = Some(s);
                break;
            }
            assert!(
                s.e_norm > b,
                "{context}: still stopped at ‖e‖ = {} <= b (t = {})",
                s.e_norm,
                s.t
            );
        }
        let left = left.unwrap_or_else(|| panic!("{context}: the stop never ended"));
        assert!(left.e_norm <= b, "{context}: left at ‖e‖ = {}", left.e_norm);
        assert!(!left.supervisor_stop, "{context}");
        assert!(
            logged(&sim.c.take_log(), &["supervisor stop cleared"]),
            "{context}"
        );
    }
}

/// A torque demand beyond tau_max stops the robot in that step; whatever the loop does, the
/// torque commanded never exceeds the limit.
#[test]
fn the_commanded_torque_never_exceeds_tau_max() {
    let f = Fmus::load();
    for (tau_max, tuned_at) in [(85.0, None), (20.0, Some(30.0))] {
        let mut sim = CoSim::new(&f, |c, _| {
            listen(c);
            if tuned_at.is_none() {
                let vr = f.vr(Model::Controller, "tau_max");
                expect_ok(c.set_real(&[vr], &[tau_max]), c, "tau_max");
            }
        });
        if let Some(t) = tuned_at {
            sim.run_until(t, |_| {});
            // tau_max is tunable: a clinician lowers it during the session
            let vr = f.vr(Model::Controller, "tau_max");
            expect_ok(sim.c.set_real(&[vr], &[tau_max]), &sim.c, "tau_max");
        }
        let mut first_fault = None;
        let end = tuned_at.unwrap_or(0.0) + 30.0;
        while sim.time() < end {
            let s = sim.step();
            assert!(
                s.tau.iter().all(|v| v.abs() <= tau_max),
                "tau_max = {tau_max}: τ = {:?} at t = {}",
                s.tau,
                s.t
            );
            if first_fault.is_none() && s.status == Status::Warning {
                assert_eq!(s.mode, STOP);
                first_fault = Some((s, sim.c.take_log()));
            }
        }
        let (s, lines) = first_fault
            .unwrap_or_else(|| panic!("tau_max = {tau_max}: no torque fault in {end} s"));
        let reason = format!("exceeds tau_max = {tau_max} N.m");
        assert_reported(&lines, &reason, &format!("t = {}", s.t));
        if tuned_at.is_some() {
            assert_eq!(s.t, 30.0, "the lowered limit must stop the very next step");
        }
    }
}

/// A fault that arrives while the robot is stopped already (the first stop of the run, ‖e‖ ≥ a)
/// switches no mode, but the master is still told that the supervisor holds the robot now,
/// and again when a different fault follows; a fault that persists is reported once.
#[test]
fn a_fault_during_a_stop_is_reported_too() {
    let f = Fmus::load();
    let mut sim = CoSim::new(&f, |c, _| listen(c));
    sim.run_until(1.0, |s| assert_eq!(s.mode, STOP));
    sim.c.take_log();
    let s = sim.step_with(|x| x[2] = f64::NAN);
    assert_eq!(s.status, Status::Warning);
    assert!(s.supervisor_stop);
    let lines = sim.c.take_log();
    assert_reported(
        &lines,
        "input dq1 is not a finite number",
        "in the first stop",
    );
    assert!(
        logged(&lines, &["safety-stop held by the supervisor"]),
        "{lines:#?}"
    );
    let s = sim.step_with(|x| x[2] = f64::NAN);
    assert_eq!(
        s.status,
        Status::Ok,
        "the same fault again: {:#?}",
        sim.c.log_lines()
    );
    let s = sim.step_with(|x| x[5] = 500.0);
    assert_eq!(s.status, Status::Warning, "another fault");
    assert_reported(&sim.c.take_log(), "exceeds Fh_max", "another fault");
    let s = sim.step_with(|x| x[5] = 400.0);
    assert_eq!(
        s.status,
        Status::Ok,
        "the same kind of fault, another value"
    );
}

/// docs/paper-flaws.md #8 through the FMUs: the paper's run ends in the push-stop (from ≈ 273.4 s); the stop
/// holds without `resume`; with `resume` from 281 s the robot is back in robot-dominant mode
/// within one cycle, with ‖τ‖ ≤ 120 N·m and ‖q̇‖ ≤ 0.62 rad/s all the way, and on the path.
#[test]
fn resume_after_the_push_stop_returns_to_the_path_gently() {
    let f = Fmus::load();
    let mut sim = CoSim::new(&f, |c, _| listen(c));
    let mut stop_at = None;
    sim.run_until(281.0, |s| {
        if s.t > 200.0 && s.mode == STOP && stop_at.is_none() {
            stop_at = Some(s.t);
        }
        if let Some(t0) = stop_at {
            assert_eq!(s.mode, STOP, "the push-stop ended at {} (began {t0})", s.t);
        }
    });
    let stop_at = stop_at.expect("the paper's run ends in a stop");
    assert!((273.0..274.0).contains(&stop_at), "push-stop at {stop_at}");
    sim.c.take_log();
    let resume = f.vr(Model::Controller, "resume");
    expect_ok(sim.c.set_boolean(&[resume], &[true]), &sim.c, "resume");
    let mut back = None;
    while sim.time() < 300.0 {
        let s = sim.step();
        let tau = s.tau[0].hypot(s.tau[1]);
        let dq = s.dq[0].hypot(s.dq[1]);
        assert!(tau <= 120.0, "t = {}: ‖τ‖ = {tau}", s.t);
        assert!(dq <= 0.62, "t = {}: ‖q̇‖ = {dq}", s.t);
        if s.mode == ROBOT_DOMINANT && back.is_none() {
            back = Some(s.t);
        }
        if back.is_some() {
            assert_ne!(s.mode, STOP, "stopped again at {}", s.t);
        }
    }
    let back = back.expect("robot-dominant after resume");
    assert!(back - 281.0 < 10.0, "robot-dominant only at {back}");
    assert!(logged(&sim.c.take_log(), &["resume requested"]));
    let last = sim.step();
    assert!(last.e_norm < 0.05, "‖e‖ = {} at the end", last.e_norm);
}

/// `resume` outside a stop changes nothing at all.
#[test]
fn resume_outside_a_stop_changes_nothing() {
    let f = Fmus::load();
    let mut sim = CoSim::new(&f, |_, _| {});
    sim.run_until(20.0, |_| {});
    let k = sim.k;
    let (c_state, l_state) = {
        let (c, l) = sim.save();
        (c.into_raw(), l.into_raw())
    };
    let plain: Vec<[u64; 2]> = (0..2000)
        .map(|_| sim.step().tau.map(f64::to_bits))
        .collect();
    // SAFETY: live states of these instances.
    unsafe {
        let r = (sim.c.functions().set_fmu_state)(sim.c.component(), c_state);
        assert_eq!(Status::from_raw(r), Status::Ok);
        let r = (sim.l.functions().set_fmu_state)(sim.l.component(), l_state);
        assert_eq!(Status::from_raw(r), Status::Ok);
    }
    sim.k = k;
    let resume = f.vr(Model::Controller, "resume");
    expect_ok(sim.c.set_boolean(&[resume], &[true]), &sim.c, "resume");
    let with_resume: Vec<[u64; 2]> = (0..2000)
        .map(|_| sim.step().tau.map(f64::to_bits))
        .collect();
    assert!(plain == with_resume);
    let s = sim.step();
    assert_ne!(s.mode, STOP);
}

/// A sensor delay nobody declared (Leg2Dof's `delay_steps` = 20 at 1 ms): the controller finds
/// it from the oscillation it starts, lowers its gains and says so with fmi2Warning and a
/// warning line; the supervisor never stops the robot, and `loop_delay_used` then reads the
/// delay the gains respect. Declared (`loop_delay` = 20 ms), the same loop needs no such
/// finding: no warning at all, and the gains respect the declared delay from the start.
#[test]
fn an_undeclared_delay_is_found_and_said_and_a_declared_one_is_respected() {
    let f = Fmus::load();
    for declared in [false, true] {
        let mut sim = CoSim::new(&f, |c, l| {
            listen(c);
            let vr = f.vr(Model::Leg, "delay_steps");
            expect_ok(l.set_integer(&[vr], &[20]), l, "delay_steps");
            if declared {
                let vr = f.vr(Model::Controller, "loop_delay");
                expect_ok(c.set_real(&[vr], &[0.02]), c, "loop_delay");
            }
        });
        let mut warned = Vec::new();
        while sim.time() < 8.0 {
            let s = sim.step();
            assert!(!s.supervisor_stop, "declared {declared}: t = {}", s.t);
            if s.status == Status::Warning {
                warned.push(s.t);
            }
        }
        let lines = sim.c.take_log();
        let used = param(&f, &sim.c, "loop_delay_used");
        let said = lines.iter().any(|l| {
            l.status == Status::Warning
                && l.category == "logStatusWarning"
                && l.message.contains("the loop oscillates")
        });
        if declared {
            assert!(warned.is_empty() && !said, "{warned:?} {lines:#?}");
            assert!((used - 0.0215).abs() < 1e-12, "{used}");
        } else {
            assert!(!warned.is_empty() && said, "{lines:#?}");
            assert!(used > 0.015 && used < 0.03, "loop_delay_used = {used}");
        }
    }
}
