//! The README's figures for `resume` ("Leaving a safety-stop"), pinned on the in-process closed
//! loop: after the paper run's push-stop, a resume at 281 s is robot-dominant at once, the
//! homing target peaks at 0.48 rad/s, the leg catches up faster than it, and it is back on the
//! path within the cycle. (The bounds ‖τ‖ ≤ 120 N·m and ‖q̇‖ ≤ 0.62 rad/s are in
//! recovery.rs; the paper run's own figures in paper_behaviour.rs.)

use rehab_fmu::controller::modes::Mode;
use rehab_fmu::controller::params::Params;
use rehab_fmu::plant::scenario::Scenario;
use rehab_fmu::sim::{ClosedLoop, Record};

const H: f64 = 1e-3;
const RESUME: f64 = 281.0;

/// The paper run to 280 s, held stopped to 281 s, then `resume` set until 300 s: the records
/// from the resume on.
fn resumed() -> Vec<Record> {
    let p = Params::default();
    let mut sim = ClosedLoop::new(p, Scenario::built_in("paper").unwrap(), H).unwrap();
    let mut before = Vec::new();
    sim.run_until(RESUME, |r| before.push(*r));
    // The push (from 271 s) stopped the robot and the stop still holds, with the leg more than
    // a from q_d: there is something to resume from, and Eq 8 alone would not end it.
    assert!(before
        .iter()
        .filter(|r| r.t >= 274.0)
        .all(|r| r.cmd.mode == Mode::SafetyStop));
    let e = before.last().unwrap().cmd.e_norm;
    assert!(e > p.a, "‖e‖ = {e} before the resume");
    sim.resume = true;
    let mut after = Vec::new();
    sim.run_until(300.0, |r| after.push(*r));
    after
}

#[test]
fn resume_after_the_push_stop_is_robot_dominant_at_once_and_back_on_the_path_within_the_cycle() {
    let p = Params::default();
    let after = resumed();
    // "at once": the very sample that sees the rising edge is robot-dominant with α = 1
    // (docs/paper-flaws.md #8), and the mode stays robot-dominant until the leg is back on the
    // path (α follows Eq 9–10 again once the homing has ended).
    let first = &after[0];
    assert!((first.t - RESUME).abs() < 0.5 * H);
    assert_eq!(first.cmd.mode, Mode::RobotDominant);
    assert_eq!(first.cmd.alpha, 1.0);
    // "back on the path within the cycle": ‖e‖ below 1 mrad before the cycle that holds the
    // resume ends (cycle 29, [280 s, 290 s)).
    let on_path = after
        .iter()
        .find(|r| r.cmd.e_norm < 1e-3 && r.t > RESUME + 0.5)
        .expect("never back on the path");
    assert!(on_path.t < 290.0, "on the path only at {}", on_path.t);
    assert_eq!(on_path.cmd.cycle, 29);
    assert!(after
        .iter()
        .take_while(|r| r.t <= on_path.t)
        .all(|r| r.cmd.mode == Mode::RobotDominant));

    // "the homing target peaks at 0.48 rad/s" (±1 %); the path's own speed never reaches it,
    // so the peak is the homing's. The leg, held back by β's exit ramp, catches up faster.
    let homing = after
        .iter()
        .take_while(|r| r.t <= on_path.t)
        .map(|r| r.cmd.dq_des.norm())
        .fold(0.0_f64, f64::max);
    assert!((homing - 0.48).abs() <= 0.01 * 0.48, "homing peak {homing}");
    let path_peak = (0..10_000)
        .map(|i| p.trajectory.at(i as f64 * H).dq.norm())
        .fold(0.0_f64, f64::max);
    assert!(path_peak < 0.9 * homing, "the path peaks at {path_peak}");
    let leg = after
        .iter()
        .take_while(|r| r.t <= on_path.t)
        .map(|r| r.dq.norm())
        .fold(0.0_f64, f64::max);
    assert!(
        leg > homing,
        "the leg peaks at {leg}, the target at {homing}"
    );
}
