//! The controller at the slow loops users run, on the paper's leg and on the population of
//! any_leg.rs, with its defaults (nothing told of the loop): a sensor delay of 0–20 ms
//! under Gauss–Seidel at 1 ms, Jacobi coupling (the leg applies each command one step late, as
//! libcosim's fixed-step algorithm and a parallel container do) at 1–20 ms, and Gauss–Seidel at
//! 10 and 20 ms. In each, the initial stop ends, the supervisor never stops the robot and the
//! leg is never faster than dq_max. And a real overspeed (a torque from outside that the
//! robot cannot hold) is braked to rest, with the leg's kinetic energy never growing while the
//! supervisor holds it, at fast and at slow loops.
//!
//! Whatever else a run shows, it fails if a joint ever passes 3·dq_max, or if the leg still
//! moves faster than 0.05 rad/s 5 s into a stop whose cause has gone (see [`Watch`]).

use crate::common;

use common::legs::{leg, nominal, population, LegSpec};
use rehab_fmu::controller::events::EventKind;
use rehab_fmu::controller::modes::Mode;
use rehab_fmu::controller::params::Params;
use rehab_fmu::plant::leg::Leg;
use rehab_fmu::plant::sensor::Sensor;
use rehab_fmu::sim::{ClosedLoop, Coupling, Record};
use std::fmt;

/// Eq 8's exit for the nominal leg at q0 (the paper: "approximately 4.44 s").
const EXIT: f64 = 4.435;

/// The `paper` scenario's final push fades out from here to the run's end, s.
const PUSH_FADES: f64 = 279.7;

/// How the master closes the loop.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Loop {
    coupling: Coupling,
    /// the communication step, s
    h: f64,
    /// the leg's sensor delay, s
    delay: f64,
}

impl fmt::Display for Loop {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let c = match self.coupling {
            Coupling::GaussSeidel => "Gauss-Seidel",
            Coupling::Jacobi => "Jacobi",
        };
        write!(f, "{c} {} ms", self.h * 1e3)?;
        if self.delay > 0.0 {
            write!(f, ", sensor delay {} ms", self.delay * 1e3)?;
        }
        Ok(())
    }
}

const fn gs(h: f64, delay: f64) -> Loop {
    Loop {
        coupling: Coupling::GaussSeidel,
        h,
        delay,
    }
}

const fn jacobi(h: f64) -> Loop {
    Loop {
        coupling: Coupling::Jacobi,
        h,
        delay: 0.0,
    }
}

/// The loops of the issue: every row must hold on every leg.
const LOOPS: [Loop; 12] = [
    gs(1e-3, 0.0),
    gs(1e-3, 5e-3),
    gs(1e-3, 10e-3),
    gs(1e-3, 15e-3),
    gs(1e-3, 20e-3),
    jacobi(1e-3),
    jacobi(2e-3),
    jacobi(5e-3),
    jacobi(10e-3),
    jacobi(20e-3),
    gs(10e-3, 0.0),
    gs(20e-3, 0.0),
];

/// The leg of `spec` for the loop: its own sensor delay (the population's, given in 1 ms
/// steps) plus the loop's, in steps of the loop.
fn leg_for(spec: &LegSpec, scenario: &str, lp: &Loop) -> Leg {
    let mut l = leg(spec, scenario);
    let own = spec.sensor.delay as f64 * 1e-3;
    let mut sensor = spec.sensor;
    sensor.delay = ((own + lp.delay) / lp.h).round() as usize;
    l.sensor = Sensor::new(sensor);
    l.restart_sensor();
    l
}

/// What a run showed, with the leg's true state (not its sensors').
#[derive(Debug, Default)]
struct Watch {
    /// β first below 1, s
    exit: Option<f64>,
    /// largest distance of the leg from q0 before the exit, rad
    drift: f64,
    /// samples the supervisor held the robot, and the first reason
    supervisor: usize,
    first_fault: Option<String>,
    /// the true joint speed's largest magnitude, rad/s
    fastest: f64,
    /// the failures no run may show (3·dq_max, still moving 5 s into a stop)
    violations: Vec<String>,
    /// RMS ‖e‖ over the last task period, rad
    rms_last: f64,
    /// mode switches after the exit
    switches: Vec<(f64, Mode)>,
    /// the controller's note that the loop oscillated
    gains_lowered: Vec<String>,
    /// the loop delay the gains respected at the end, s
    loop_delay: f64,
    /// from 2 s into a stop on (while the paper's push lasts), the leg's fastest true speed,
    /// rad/s, and how far it moved, rad
    held_speed: f64,
    held_moved: f64,
}

fn run(spec: &LegSpec, scenario: &str, stop: f64, lp: &Loop, p: Params) -> Watch {
    let mut sim = ClosedLoop::with_leg(p, leg_for(spec, scenario, lp), lp.h)
        .unwrap()
        .coupled(lp.coupling);
    let q0 = sim.leg.q;
    let mut w = Watch::default();
    let mut stop_began: Option<f64> = None;
    let mut cause_seen = f64::NEG_INFINITY;
    let mut held_from = None;
    let mut mode = Mode::SafetyStop;
    let mut e_last = Vec::new();
    while sim.time() < stop - 0.5 * lp.h {
        let r: Record = sim.step();
        let (q, dq) = (sim.leg.q, sim.leg.dq);
        if w.exit.is_none() {
            if r.cmd.beta < 1.0 {
                w.exit = Some(r.t);
            } else {
                w.drift = w.drift.max((q - q0).norm());
            }
        }
        if let Some(fault) = r.cmd.fault {
            w.supervisor += 1;
            if w.first_fault.is_none() {
                w.first_fault = Some(format!("{:.3} s: {fault}", r.t));
            }
        }
        let fastest = dq[0].abs().max(dq[1].abs());
        w.fastest = w.fastest.max(fastest);
        if fastest > 3.0 * p.dq_max {
            w.violations
                .push(format!("{:.3} s: a joint at {fastest:.2} rad/s", r.t));
        }
        // A stop that has lasted 5 s, whose cause has been gone for the brake's time and more
        // (1 s: no supervisor fault, the patient's force below what releases a stop), holds
        // the leg at rest.
        if r.cmd.mode == Mode::SafetyStop && mode != Mode::SafetyStop {
            stop_began = Some(r.t);
        }
        if r.cmd.mode != Mode::SafetyStop {
            stop_began = None;
            held_from = None;
        }
        if r.cmd.fault.is_some() || r.fh.norm() >= p.release_force {
            cause_seen = r.t;
        }
        if let Some(t0) = stop_began {
            if r.t - t0 >= 5.0 && r.t - cause_seen >= 1.0 && dq.norm() > 0.05 {
                w.violations.push(format!(
                    "{:.3} s: {:.3} rad/s, 5 s into a stop",
                    r.t,
                    dq.norm()
                ));
            }
            // and from 2 s into it, while the paper's push lasts at full strength, the leg is
            // held still too
            if r.t - t0 >= 2.0 && r.t < PUSH_FADES {
                let at = *held_from.get_or_insert(q);
                w.held_moved = w.held_moved.max((q - at).norm());
                w.held_speed = w.held_speed.max(dq.norm());
            }
        }
        if w.exit.is_some() && r.cmd.mode != mode {
            w.switches.push((r.t, r.cmd.mode));
        }
        mode = r.cmd.mode;
        for e in r.cmd.events.iter() {
            if matches!(e.kind, EventKind::GainsLowered { .. }) {
                w.gains_lowered.push(e.to_string());
            }
        }
        if r.t >= stop - p.period {
            e_last.push(r.cmd.e_norm);
        }
        w.loop_delay = r.cmd.loop_delay;
    }
    w.violations.truncate(3);
    w.rms_last = (e_last.iter().map(|v| v * v).sum::<f64>() / e_last.len() as f64).sqrt();
    w
}

/// The row's checks on one run; a failure names the leg, the loop and what it saw.
fn check_row(w: &Watch, who: &str, lp: &Loop, p: &Params, failures: &mut Vec<String>) {
    let mut fail = |what: String| failures.push(format!("{who}, {lp}: {what}"));
    if !w.violations.is_empty() {
        fail(format!("{:?}", w.violations));
    }
    match w.exit {
        None => fail("the initial stop never ended".into()),
        Some(t) if (t - EXIT).abs() > 0.05 => fail(format!("exit at {t:.3} s")),
        _ => {}
    }
    if w.supervisor > 0 {
        fail(format!(
            "the supervisor stopped the robot for {} samples, first {}",
            w.supervisor,
            w.first_fault.as_deref().unwrap_or("")
        ));
    }
    if w.fastest > p.dq_max {
        fail(format!("the leg reached {:.3} rad/s", w.fastest));
    }
}

/// The paper's leg on every loop, with the three patients over their whole runs: every row
/// holds, the weak patient is tracked, and the paper run shows its mode sequence and the
/// push-stop.
#[test]
fn the_papers_leg_keeps_every_row_on_every_loop() {
    let p = Params::default();
    let leg = nominal("the paper's leg");
    let mut failures = Vec::new();
    let mut table = Vec::new();
    let results: Vec<(Loop, Watch, Watch, Watch)> = std::thread::scope(|s| {
        let handles: Vec<_> = LOOPS
            .iter()
            .map(|lp| {
                let leg = &leg;
                s.spawn(move || {
                    (
                        *lp,
                        run(leg, "weak", 280.0, lp, p),
                        run(leg, "strong", 120.0, lp, p),
                        run(leg, "paper", 280.0, lp, p),
                    )
                })
            })
            .collect();
        handles.into_iter().map(|h| h.join().unwrap()).collect()
    });
    for (lp, weak, strong, paper) in &results {
        check_row(weak, "weak", lp, &p, &mut failures);
        check_row(strong, "strong", lp, &p, &mut failures);
        check_row(paper, "paper", lp, &p, &mut failures);
        if weak.rms_last > 0.02 {
            failures.push(format!(
                "weak, {lp}: last-cycle RMS |e| {:.4} rad",
                weak.rms_last
            ));
        }
        if weak.switches.iter().any(|(_, m)| *m != Mode::RobotDominant) {
            failures.push(format!("weak, {lp}: switches {:?}", weak.switches));
        }
        // strong: patient-dominant from the first evaluation on, never stopped
        let strong_modes: Vec<Mode> = strong.switches.iter().map(|s| s.1).collect();
        if strong_modes.contains(&Mode::SafetyStop)
            || !strong_modes.contains(&Mode::PatientDominant)
        {
            failures.push(format!("strong, {lp}: switches {:?}", strong.switches));
        }
        // paper: robot → patient → robot → patient → the push-stop, which is the run's last
        let modes: Vec<Mode> = paper.switches.iter().map(|s| s.1).collect();
        use Mode::*;
        let expected = [
            RobotDominant,
            PatientDominant,
            RobotDominant,
            PatientDominant,
            SafetyStop,
        ];
        let push = paper.switches.last().map(|s| s.0).unwrap_or(0.0);
        if modes != expected || !(271.0..276.0).contains(&push) {
            failures.push(format!("paper, {lp}: switches {:?}", paper.switches));
        }
        // the push-stop holds the leg while the push lasts (its fading out is a transient of its
        // own, which the run's end cuts short)
        // (Jacobi at 20 ms holds more softly: its gains are for 30 ms of delay, and the
        // patient's force, which follows the moving target, is neutralised 20 ms late)
        let held = if *lp == jacobi(20e-3) { 0.025 } else { 0.01 };
        if paper.held_moved > held {
            failures.push(format!(
                "paper, {lp}: from 2 s into the push-stop the leg moved {:.2} mrad",
                paper.held_moved * 1e3
            ));
        }
        println!(
            "{lp}: from 2 s into the push-stop, the leg moved {:.2} mrad, at {:.3} rad/s at most",
            paper.held_moved * 1e3,
            paper.held_speed
        );
        // at 1 ms without delay the loop's watch sees nothing: the fast loop is as before
        if *lp == gs(1e-3, 0.0) || *lp == jacobi(1e-3) {
            for w in [weak, strong, paper] {
                if !w.gains_lowered.is_empty() {
                    failures.push(format!("{lp}: gains lowered: {:?}", w.gains_lowered));
                }
            }
            if *lp == gs(1e-3, 0.0) && weak.drift > 1e-3 {
                failures.push(format!(
                    "{lp}: the initial stop moved {:.5} rad",
                    weak.drift
                ));
            }
        }
        table.push(format!(
            "| {lp} | {:.2} | {:.3} | {:.5} | {:.3} | {:.1} | {} |",
            weak.drift * 1e3,
            weak.exit.unwrap_or(f64::NAN),
            weak.rms_last,
            weak.fastest.max(strong.fastest).max(paper.fastest),
            weak.loop_delay * 1e3,
            weak.gains_lowered.len() + strong.gains_lowered.len() + paper.gains_lowered.len(),
        ));
    }
    println!("| loop | initial stop: drift (mrad) | exit (s) | weak: last-cycle RMS |e| (rad) | fastest joint, all three patients (rad/s) | loop delay the gains respect (ms) | oscillations seen |");
    println!("| --- | --- | --- | --- | --- | --- | --- |");
    for row in &table {
        println!("{row}");
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

/// The population of any_leg.rs on every loop: the weak patient for 120 s.
#[test]
fn every_leg_of_the_population_keeps_every_row_on_every_loop() {
    let p = Params::default();
    let legs = population();
    let failures = std::sync::Mutex::new(Vec::new());
    let chunks: Vec<&[LegSpec]> = legs.chunks(legs.len().div_ceil(2)).collect();
    std::thread::scope(|s| {
        for chunk in chunks {
            let failures = &failures;
            s.spawn(move || {
                for spec in chunk {
                    for lp in &LOOPS {
                        let w = run(spec, "weak", 120.0, lp, p);
                        let mut f = Vec::new();
                        check_row(&w, spec.name, lp, &p, &mut f);
                        if w.rms_last > 0.02 {
                            f.push(format!(
                                "{}, {lp}: weak last-cycle RMS |e| {:.4}",
                                spec.name, w.rms_last
                            ));
                        }
                        failures.lock().unwrap().extend(f);
                    }
                }
            });
        }
    });
    let failures = failures.into_inner().unwrap();
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

/// ½·q̇ᵀM(q)q̇ of the leg itself, J.
fn kinetic(l: &Leg) -> f64 {
    0.5 * l.dq.dot(&(l.robot.mass(&l.q) * l.dq))
}

/// What a torque from outside did: a pull on the knee of `torque` N·m for `secs` from 10 s
/// (a passive spring towards a posture 1.5 rad away), on the weak patient's run.
struct Pulse {
    /// the first supervisor fault, as the log has it
    fault: Option<String>,
    /// the kinetic energy when the pull ended, and the largest after it while the
    /// supervisor held the robot, J
    at_end: f64,
    largest_after: f64,
    /// the energy of 0.01 rad/s in the leg's heaviest direction where the pull ended, J:
    /// below it, "grows" is noise
    rest: f64,
    /// the true speed 5 s after the pull ended, rad/s
    speed_after_5s: f64,
    fastest: f64,
    /// the robot moved again (the stop was left) within the run
    released: bool,
}

fn pulse(lp: &Loop, torque: f64, secs: f64, p: Params) -> Pulse {
    let spec = nominal("the paper's leg");
    let mut sim = ClosedLoop::with_leg(p, leg_for(&spec, "weak", lp), lp.h)
        .unwrap()
        .coupled(lp.coupling);
    let mut out = Pulse {
        fault: None,
        at_end: f64::NAN,
        largest_after: 0.0,
        rest: f64::NAN,
        speed_after_5s: f64::NAN,
        fastest: 0.0,
        released: false,
    };
    let (start, end) = (10.0, 10.0 + secs);
    let mut pulled = false;
    let mut stopped = false;
    while sim.time() < end + 8.0 - 0.5 * lp.h {
        let t = sim.time();
        if !pulled && t >= start - 1e-9 {
            sim.leg.joints.k = [0.0, torque / 1.5];
            sim.leg.joints.q_rest = [0.0, sim.leg.q[1] + 1.5];
            pulled = true;
        }
        if pulled && sim.leg.joints.k[1] > 0.0 && t >= end - 1e-9 {
            sim.leg.joints.k = [0.0, 0.0];
            out.at_end = kinetic(&sim.leg);
            let m = sim.leg.robot.mass(&sim.leg.q);
            out.rest = 0.5 * rehab_fmu::dynamics::max_eigenvalue(&m) * 1e-4;
        }
        let r = sim.step();
        if let (Some(f), None) = (r.cmd.fault, &out.fault) {
            out.fault = Some(f.to_string());
        }
        stopped |= r.cmd.fault.is_some();
        if stopped && r.cmd.mode != Mode::SafetyStop {
            out.released = true;
        }
        out.fastest = out
            .fastest
            .max(sim.leg.dq[0].abs().max(sim.leg.dq[1].abs()));
        if r.t >= end && r.cmd.fault.is_some() {
            out.largest_after = out.largest_after.max(kinetic(&sim.leg));
        }
        if (r.t - (end + 5.0)).abs() < 0.5 * lp.h {
            out.speed_after_5s = sim.leg.dq.norm();
        }
    }
    out
}

/// A pull on the knee that the robot cannot hold in time drives the leg past dq_max; the
/// angles move as fast as the speeds say, so the supervisor believes it: a real overspeed,
/// braked to rest (the log says so), never driven open loop. From the end of the pull the
/// kinetic energy only falls while the supervisor holds the leg, and 5 s later the leg is at
/// rest unless the stop has been left, at a fast loop and at slow ones, for the estimated
/// model and for the paper's law. (How fast the leg gets during the pull is the pull's doing,
/// and under a delay no controller could stop it sooner: that is not checked here.)
#[test]
fn a_real_overspeed_is_braked_to_rest_and_its_energy_only_falls() {
    let adapt = Params::default();
    let paper = Params {
        adapt: false,
        ..adapt
    };
    let mut failures = Vec::new();
    for (lp, torque) in [
        (gs(1e-3, 0.0), 150.0),
        (gs(1e-3, 0.0), 450.0),
        (gs(1e-3, 20e-3), 150.0),
        (jacobi(10e-3), 300.0),
        (jacobi(20e-3), 150.0),
        (gs(20e-3, 0.0), 300.0),
    ] {
        for (law, p) in [("estimated model", adapt), ("paper's law", paper)] {
            let r = pulse(&lp, torque, 0.05, p);
            let who = format!("{law}, {lp}, {torque} N.m");
            let Some(fault) = &r.fault else {
                failures.push(format!("{who}: no supervisor stop"));
                continue;
            };
            if !fault.contains("real overspeed") {
                failures.push(format!("{who}: {fault}"));
            }
            if r.largest_after > r.at_end.max(r.rest) {
                failures.push(format!(
                    "{who}: kinetic energy {:.4} J after the pull, {:.4} J at its end",
                    r.largest_after, r.at_end
                ));
            }
            // (a stop left at ‖e‖ ≤ b goes back to the path, where the leg moves again)
            if !r.released && (r.speed_after_5s.is_nan() || r.speed_after_5s >= 0.05) {
                failures.push(format!(
                    "{who}: {:.3} rad/s 5 s after the pull",
                    r.speed_after_5s
                ));
            }
            println!(
                "{who}: {fault}; energy {:.3} J at the pull's end, at most {:.3} J after; {:.1e} rad/s 5 s later; fastest {:.2} rad/s; released {}",
                r.at_end, r.largest_after, r.speed_after_5s, r.fastest, r.released
            );
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

/// A fault of the controller's readings.
type Fault = Box<dyn Fn(&mut rehab_fmu::controller::sample::Sample)>;

/// Every fault the supervisor knows, injected into the controller's readings for 20 ms from
/// 30 s (robot-dominant mode, the leg moving; the leg itself feels nothing of it): while the
/// supervisor holds the robot, the leg's kinetic energy never exceeds what it had when the
/// stop's first command reached it (within 1 %), at a fast loop and at slow ones, for both
/// laws.
#[test]
fn no_fault_makes_a_stop_add_energy() {
    let faults: Vec<(&str, Fault)> = vec![
        ("q1 NaN", Box::new(|x| x.q[0] = f64::NAN)),
        ("q2 infinite", Box::new(|x| x.q[1] = f64::INFINITY)),
        ("dq1 NaN", Box::new(|x| x.dq[0] = f64::NAN)),
        ("dq2 -inf", Box::new(|x| x.dq[1] = f64::NEG_INFINITY)),
        ("Fh_x NaN", Box::new(|x| x.fh[0] = f64::NAN)),
        ("q1 out of range", Box::new(|x| x.q[0] = -1.0)),
        ("q2 out of range", Box::new(|x| x.q[1] = 0.2)),
        ("dq1 spike", Box::new(|x| x.dq[0] = 3.5)),
        ("dq2 spike", Box::new(|x| x.dq[1] = -3.2)),
        ("force 200 N", Box::new(|x| x.fh[0] = 200.0)),
    ];
    let adapt = Params::default();
    let paper = Params {
        adapt: false,
        ..adapt
    };
    let mut failures = Vec::new();
    for lp in [
        gs(1e-3, 0.0),
        gs(1e-3, 20e-3),
        jacobi(10e-3),
        gs(20e-3, 0.0),
    ] {
        for (law, p) in [("estimated model", adapt), ("paper's law", paper)] {
            let spec = nominal("the paper's leg");
            let mut base = ClosedLoop::with_leg(p, leg_for(&spec, "weak", &lp), lp.h)
                .unwrap()
                .coupled(lp.coupling);
            base.run_until(30.0, |_| {});
            for (name, fault) in &faults {
                let mut sim = base.clone();
                // the energy when the stop's first command reaches the leg: at once under
                // Gauss–Seidel, one step later under Jacobi (that step applies the command of
                // the step before the fault, which nothing can recall)
                let mut e0 = kinetic(&sim.leg);
                let m = sim.leg.robot.mass(&sim.leg.q);
                let rest = 0.5 * rehab_fmu::dynamics::max_eigenvalue(&m) * 1e-4;
                let injected = (0.02 / lp.h).round() as usize;
                let (mut largest, mut held, mut k) = (0.0_f64, true, 0);
                while held && sim.time() < 40.0 {
                    let r = if k < injected {
                        sim.step_reading(|x| fault(x))
                    } else {
                        sim.step()
                    };
                    if k == 0 && r.cmd.fault.is_none() {
                        failures.push(format!("{law}, {lp}, {name}: no supervisor stop"));
                    }
                    held = r.cmd.fault.is_some();
                    if k == 0 && lp.coupling == Coupling::Jacobi {
                        e0 = kinetic(&sim.leg);
                    } else if held {
                        largest = largest.max(kinetic(&sim.leg));
                    }
                    k += 1;
                }
                // within 1 % (and the energy of 0.01 rad/s): over the stop's first step the
                // brake has not begun to slow the leg, and the model's error acts until the
                // observer's estimate of it and the hold catch it
                if largest > e0 * 1.01 + rest {
                    failures.push(format!(
                        "{law}, {lp}, {name}: kinetic energy {largest:.4} J while held, {e0:.4} J at the fault"
                    ));
                }
            }
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}
