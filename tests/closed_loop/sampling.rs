//! The closed loop at other sample rates than the paper's 1 ms: a controller sample time `ts` of
//! 0.5 ms (the controller and the master's step both 0.5 ms; T = 10 s stays a whole number of
//! ts), and a 2 ms communication step with `ts` left at 1 ms (the controller samples every 2 ms,
//! which the FMU allows: it refuses only steps longer than T). Each is compared with the 1 ms
//! run, whose figures paper_behaviour.rs pins against the README.
//!
//! `L_max` keeps its default, m_min / (2 · 1 ms), as an FMU whose `ts` is set alone does: at
//! 2 ms that is the oscillation limit of the sampled speed loop (docs/paper-flaws.md #2) with
//! no margin left, and the weak patient drives L to it, so the 2 ms run also shows the bound
//! holds there.

use rehab_fmu::controller::modes::Mode;
use rehab_fmu::controller::params::Params;
use rehab_fmu::plant::scenario::Scenario;
use rehab_fmu::sim::{simulate, Record};
use std::sync::OnceLock;

const REFERENCE: f64 = 1e-3;

/// How each variant is run: the step h and the parameters.
#[derive(Clone, Copy)]
enum Rate {
    /// the paper's: ts = h = 1 ms
    Reference,
    /// ts = h = 0.5 ms
    HalfMs,
    /// ts = 1 ms, h = 2 ms
    TwoMsStep,
}

impl Rate {
    fn step(self) -> f64 {
        match self {
            Rate::Reference => REFERENCE,
            Rate::HalfMs => 0.5e-3,
            Rate::TwoMsStep => 2e-3,
        }
    }

    fn params(self) -> Params {
        let p = Params::default();
        match self {
            Rate::HalfMs => Params {
                sample_time: 0.5e-3,
                ..p
            },
            Rate::Reference | Rate::TwoMsStep => p,
        }
    }

    fn run(self, scenario: &str, stop: f64) -> Vec<Record> {
        let p = self.params();
        p.validate().expect("T is a whole number of ts");
        simulate(p, Scenario::built_in(scenario).unwrap(), self.step(), stop).unwrap()
    }
}

fn paper(rate: Rate) -> &'static [Record] {
    static RUNS: [OnceLock<Vec<Record>>; 3] = [OnceLock::new(), OnceLock::new(), OnceLock::new()];
    RUNS[rate as usize].get_or_init(|| rate.run("paper", 280.0))
}

fn weak(rate: Rate) -> &'static [Record] {
    static RUNS: [OnceLock<Vec<Record>>; 3] = [OnceLock::new(), OnceLock::new(), OnceLock::new()];
    RUNS[rate as usize].get_or_init(|| rate.run("weak", 280.0))
}

fn first_exit(run: &[Record]) -> f64 {
    run.iter().find(|r| r.cmd.beta < 1.0).unwrap().t
}

/// The first row of each mode after another: (mode, t).
fn switches(run: &[Record]) -> Vec<(Mode, f64)> {
    run.windows(2)
        .filter(|w| w[0].cmd.mode != w[1].cmd.mode)
        .map(|w| (w[1].cmd.mode, w[1].t))
        .collect()
}

/// RMS ‖e‖ over the last task cycle.
fn last_cycle_rms(run: &[Record]) -> f64 {
    let last = run.last().unwrap().cmd.cycle;
    let e: Vec<f64> = run
        .iter()
        .filter(|r| r.cmd.cycle == last)
        .map(|r| r.cmd.e_norm * r.cmd.e_norm)
        .collect();
    (e.iter().sum::<f64>() / e.len() as f64).sqrt()
}

/// The paper's run at `rate` against the 1 ms run: the same initial stop and exit, the same mode
/// sequence at nearly the same times, and the push-stop that brings the leg to rest.
fn paper_run_matches_the_reference(rate: Rate) {
    let (run, reference) = (paper(rate), paper(Rate::Reference));
    let h = rate.step();
    // Sampling cannot place an event closer than the coarser of the two steps.
    let coarse = h.max(REFERENCE);

    let exit = first_exit(run);
    let exit_ref = first_exit(reference);
    assert!(
        (exit - exit_ref).abs() <= coarse + 1e-9,
        "exit at {exit}, 1 ms run {exit_ref}"
    );
    // The initial stop holds the leg still, whatever the rate.
    for r in run.iter().take_while(|r| r.t < exit) {
        assert!(r.dq.norm() < 1e-6, "t = {}: ‖q̇‖ = {}", r.t, r.dq.norm());
    }

    let got = switches(run);
    let want = switches(reference);
    let modes: Vec<Mode> = got.iter().map(|s| s.0).collect();
    let modes_ref: Vec<Mode> = want.iter().map(|s| s.0).collect();
    assert_eq!(modes, modes_ref, "{got:?} vs {want:?}");
    use Mode::*;
    assert_eq!(
        modes,
        [
            RobotDominant,
            PatientDominant,
            RobotDominant,
            PatientDominant,
            SafetyStop
        ]
    );
    // The switches between robot- and patient-dominant follow α's smoothing after a cycle
    // boundary (Eq 9–10), which the rate does not change: within a step of the coarser rate.
    for ((_, t), (_, t_ref)) in got.iter().zip(&want).take(4) {
        assert!(
            (t - t_ref).abs() <= coarse + 1e-9,
            "switch at {t}, 1 ms run {t_ref}"
        );
    }
    // The push-stop comes when the push has driven ‖e‖ to a + stop_hysteresis; the leg's
    // answer to the push is sampled coarser, which moves the crossing by a few steps (2 ms:
    // 10 ms later), so within 10 of them.
    let (stop, stop_ref) = (got[4].1, want[4].1);
    assert!(
        (stop - stop_ref).abs() <= 10.0 * coarse,
        "push-stop at {stop}, 1 ms run {stop_ref}"
    );
    // README flaw #9 holds at this rate too: at rest (< 10⁻⁵ rad/s) within 2 s of the stop.
    for r in run.iter().filter(|r| r.t >= stop + 2.0) {
        assert!(r.dq.norm() < 1e-5, "t = {}: ‖q̇‖ = {}", r.t, r.dq.norm());
    }
    // Tracking: in the robot-dominant cycles 2–8 the error stays that of the 1 ms run.
    for j in 2..=8 {
        let rms = |run: &[Record]| {
            let e: Vec<f64> = run
                .iter()
                .filter(|r| r.cmd.cycle == j)
                .map(|r| r.cmd.e_norm * r.cmd.e_norm)
                .collect();
            (e.iter().sum::<f64>() / e.len() as f64).sqrt()
        };
        let (got, want) = (rms(run), rms(reference));
        assert!(
            (got - want).abs() <= 0.05 * want,
            "cycle {j}: RMS ‖e‖ {got} vs {want} at 1 ms"
        );
    }
}

/// The weak patient at `rate`: robot-dominant from the exit on without a stop, L at its bound,
/// the torque bounded and the last cycle's RMS ‖e‖ within 5 % of the 1 ms run's.
fn weak_patient_is_tracked(rate: Rate) {
    let (run, reference) = (weak(rate), weak(Rate::Reference));
    let p = rate.params();
    let exit = first_exit(run);
    assert!((exit - first_exit(reference)).abs() <= rate.step().max(REFERENCE) + 1e-9);
    for r in run.iter().filter(|r| r.t > exit + 0.1) {
        assert_eq!(r.cmd.mode, Mode::RobotDominant, "t = {}", r.t);
        assert!(r.cmd.fault.is_none(), "t = {}: {:?}", r.t, r.cmd.fault);
        assert!(
            r.cmd.tau.norm() < 150.0,
            "t = {}: ‖τ‖ = {}",
            r.t,
            r.cmd.tau.norm()
        );
        if r.cmd.beta == 0.0 {
            assert!(r.cmd.lambda_max_l <= p.l_max * (1.0 + 1e-12));
        }
    }
    assert!(run.last().unwrap().cmd.lambda_max_l > 0.99 * p.l_max);
    let (got, want) = (last_cycle_rms(run), last_cycle_rms(reference));
    assert!(
        (got - want).abs() <= 0.05 * want,
        "last-cycle RMS ‖e‖ {got} vs {want} at 1 ms"
    );
}

#[test]
fn the_paper_run_at_ts_half_a_millisecond() {
    paper_run_matches_the_reference(Rate::HalfMs);
}

#[test]
fn the_paper_run_with_a_2_ms_communication_step() {
    paper_run_matches_the_reference(Rate::TwoMsStep);
}

#[test]
fn the_weak_patient_at_ts_half_a_millisecond() {
    weak_patient_is_tracked(Rate::HalfMs);
}

#[test]
fn the_weak_patient_with_a_2_ms_communication_step() {
    weak_patient_is_tracked(Rate::TwoMsStep);
}
