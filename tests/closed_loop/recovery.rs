//! The way out of a safety-stop (docs/paper-flaws.md #8) and the supervisor's stops, on the real closed loop.

use nalgebra::Vector2;
use rehab_fmu::controller::modes::Mode;
use rehab_fmu::controller::params::Params;
use rehab_fmu::controller::supervisor::Fault;
use rehab_fmu::plant::scenario::Scenario;
use rehab_fmu::sim::{ClosedLoop, Record};

const H: f64 = 1e-3;

fn paper_loop() -> ClosedLoop {
    ClosedLoop::new(Params::default(), Scenario::built_in("paper").unwrap(), H).unwrap()
}

#[test]
fn resume_after_the_push_stop_returns_to_the_path_gently() {
    let mut sim = paper_loop();
    sim.run_until(280.0, |_| {});
    assert_eq!(
        sim.controller.mode(),
        Mode::SafetyStop,
        "the paper run ends stopped"
    );
    // Without resume the stop holds for the rest of the next cycle.
    let mut held = sim_clone_run(&sim, 281.0);
    assert!(held.iter().all(|r| r.cmd.mode == Mode::SafetyStop));
    held.clear();

    sim.run_until(281.0, |_| {});
    sim.resume = true;
    let mut after: Vec<Record> = Vec::new();
    sim.run_until(300.0, |r| after.push(*r));
    // the CSV's resume column says what the master set
    let resume = rehab_fmu::report::col("resume");
    assert!(after.iter().all(|r| r.row()[resume] == 1.0));
    let rd = after
        .iter()
        .find(|r| r.cmd.mode == Mode::RobotDominant)
        .expect("robot-dominant after resume");
    assert!(rd.t - 281.0 < 10.0, "robot-dominant only at {}", rd.t);
    // On the way back: no torque spike, limited speed, and on the path at the end.
    for r in &after {
        assert!(
            r.cmd.tau.norm() <= 120.0,
            "t = {}: ‖τ‖ = {}",
            r.t,
            r.cmd.tau.norm()
        );
        // the homing target peaks at 0.48 rad/s; the leg, held back by β's exit ramp, catches
        // up at up to 0.61 rad/s
        assert!(r.dq.norm() <= 0.62, "t = {}: ‖q̇‖ = {}", r.t, r.dq.norm());
        assert_ne!(r.cmd.mode, Mode::SafetyStop, "stopped again at {}", r.t);
    }
    let last = after.last().unwrap();
    assert!(
        last.cmd.e_norm < 0.05,
        "‖e‖ = {} at the end",
        last.cmd.e_norm
    );
}

/// Run a copy of the loop's controller and leg for `secs` without touching the original.
fn sim_clone_run(sim: &ClosedLoop, until: f64) -> Vec<Record> {
    let mut copy = sim.clone();
    copy.resume = false;
    let mut out = Vec::new();
    copy.run_until(until, |r| out.push(*r));
    out
}

#[test]
fn resume_is_ignored_outside_a_stop() {
    let mut a = paper_loop();
    let mut b = paper_loop();
    a.run_until(20.0, |_| {});
    b.run_until(20.0, |_| {});
    b.resume = true;
    let mut ra = Vec::new();
    let mut rb = Vec::new();
    a.run_until(30.0, |r| ra.push(*r));
    b.run_until(30.0, |r| rb.push(*r));
    assert_eq!(ra.len(), rb.len());
    for (x, y) in ra.iter().zip(&rb) {
        assert_eq!(x.cmd.tau, y.cmd.tau);
    }
}

/// Drive the controller alone with a leg held at q (as if the robot's I/O reported it).
fn step_with(sim: &mut ClosedLoop, f: impl Fn(&mut rehab_fmu::plant::leg::Leg)) -> Record {
    f(&mut sim.leg);
    sim.step()
}

#[test]
fn the_supervisor_stops_at_once_on_each_fault_and_needs_e_below_b_to_let_go() {
    let p = Params::default();
    type Fault_ = fn(&mut rehab_fmu::plant::leg::Leg);
    let cases: [(&str, Fault_); 4] = [
        ("NaN speed", |l| l.dq[0] = f64::NAN),
        ("speed", |l| l.dq[1] = 3.5),
        ("force", |l| l.fh = Vector2::new(200.0, 0.0)),
        ("joint range", |l| l.q[1] = 0.2),
    ];
    for (name, inject) in cases {
        let mut sim = paper_loop();
        sim.run_until(30.0, |_| {});
        assert_eq!(sim.controller.mode(), Mode::RobotDominant);
        let saved = (sim.leg.q, sim.leg.dq, sim.leg.fh);
        let r = step_with(&mut sim, inject);
        assert_eq!(r.cmd.mode, Mode::SafetyStop, "{name}");
        assert!(r.cmd.fault.is_some(), "{name}");
        assert!(
            r.cmd
                .tau
                .iter()
                .all(|v| v.is_finite() && v.abs() <= p.tau_max),
            "{name}"
        );
        let reason = r
            .cmd
            .events
            .iter()
            .map(|e| e.to_string())
            .collect::<Vec<_>>()
            .join("; ");
        assert!(reason.contains("supervisor"), "{name}: {reason}");
        // sane again: the stop holds until ‖e‖ ≤ b
        sim.leg.q = saved.0;
        sim.leg.dq = saved.1;
        sim.leg.fh = saved.2;
        let mut left = None;
        sim.run_until(60.0, |r| {
            if left.is_none() && r.cmd.mode != Mode::SafetyStop {
                left = Some(*r);
            }
        });
        let r = left.unwrap_or_else(|| panic!("{name}: the stop never ended"));
        assert!(
            r.cmd.e_norm <= p.b,
            "{name}: left at ‖e‖ = {}",
            r.cmd.e_norm
        );
    }
}

#[test]
fn a_torque_demand_beyond_the_limit_stops_and_never_leaves_saturated() {
    let p = Params {
        tau_max: 85.0,
        ..Params::default()
    };
    let mut sim = ClosedLoop::new(p, Scenario::built_in("paper").unwrap(), H).unwrap();
    let mut fault = None;
    sim.run_until(30.0, |r| {
        assert!(r.cmd.tau.iter().all(|v| v.abs() <= 85.0), "t = {}", r.t);
        if fault.is_none() {
            fault = r.cmd.fault;
        }
    });
    assert!(matches!(fault, Some(Fault::Torque { .. })), "{fault:?}");
}
