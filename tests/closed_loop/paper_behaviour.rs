//! The paper's behaviour (README, "The paper's run") and the fixes of docs/paper-flaws.md, each shown by running the real
//! controller against the real leg and virtual patient.

use nalgebra::Vector2;
use rehab_fmu::controller::assistance::next_eta;
use rehab_fmu::controller::learning::next_gamma;
use rehab_fmu::controller::modes::Mode;
use rehab_fmu::controller::params::Params;
use rehab_fmu::controller::supervisor::Fault;
use rehab_fmu::plant::scenario::Scenario;
use rehab_fmu::sim::{simulate, ClosedLoop, Record};
use std::sync::OnceLock;

const H: f64 = 1e-3;

fn run(name: &str) -> Vec<Record> {
    simulate(
        Params::default(),
        Scenario::built_in(name).unwrap(),
        H,
        280.0,
    )
    .unwrap()
}

fn paper() -> &'static [Record] {
    static RUN: OnceLock<Vec<Record>> = OnceLock::new();
    RUN.get_or_init(|| run("paper"))
}

fn weak() -> &'static [Record] {
    static RUN: OnceLock<Vec<Record>> = OnceLock::new();
    RUN.get_or_init(|| run("weak"))
}

/// Maximal runs of one mode: (mode, start, end).
fn segments(run: &[Record]) -> Vec<(Mode, f64, f64)> {
    let mut out: Vec<(Mode, f64, f64)> = Vec::new();
    for r in run {
        match out.last_mut() {
            Some(seg) if seg.0 == r.cmd.mode => seg.2 = r.t + H,
            _ => out.push((r.cmd.mode, r.t, r.t + H)),
        }
    }
    out
}

fn first_exit(run: &[Record]) -> f64 {
    run.iter().find(|r| r.cmd.beta < 1.0).unwrap().t
}

/// Per cycle: (r_par, r_ort, η_j, γ_j, λ_min(L) at the cycle's end, RMS ‖e‖, main mode).
struct Cycle {
    r_par: f64,
    r_ort: f64,
    eta: f64,
    gamma: f64,
    lambda_end: f64,
    rms_e: f64,
    all_robot: bool,
}

fn cycles(run: &[Record]) -> Vec<Cycle> {
    let mut out: Vec<Cycle> = Vec::new();
    let mut sum = 0.0;
    let mut n = 0.0;
    let mut current = 0;
    for r in run {
        if r.cmd.cycle != current {
            current = r.cmd.cycle;
            sum = 0.0;
            n = 0.0;
            out.push(Cycle {
                r_par: r.cmd.r_par,
                r_ort: r.cmd.r_ort,
                eta: r.cmd.eta,
                gamma: r.cmd.gamma,
                lambda_end: 0.0,
                rms_e: 0.0,
                all_robot: true,
            });
        }
        let c = out.last_mut().unwrap();
        sum += r.cmd.e_norm * r.cmd.e_norm;
        n += 1.0;
        c.rms_e = (sum / n).sqrt();
        c.lambda_end = r.cmd.lambda_min_l;
        c.all_robot &= r.cmd.mode == Mode::RobotDominant;
    }
    out
}

#[test]
fn starts_in_safety_stop_holds_the_leg_and_leaves_at_4_436_s() {
    let run = paper();
    let r0 = &run[0];
    assert!(
        (r0.cmd.e_norm - 0.360).abs() < 5e-4,
        "‖e(0)‖ = {}",
        r0.cmd.e_norm
    );
    assert_eq!(r0.cmd.mode, Mode::SafetyStop);
    let exit = first_exit(run);
    // README ("The paper's run", flaw #3): β first < 1 at 4.436 s, to the sample.
    assert!((exit - 4.436).abs() < 0.5 * H, "β first < 1 at {exit}");
    for r in run.iter().take_while(|r| r.t < exit) {
        assert_eq!(r.cmd.beta, 1.0);
        assert!(
            r.dq.norm() < 1e-6,
            "the leg moved at t = {}: {}",
            r.t,
            r.dq.norm()
        );
        // τ_c neutralises τ_h (Eq 24).
        assert!((r.cmd.tau_c + r.cmd.tau_h).norm() < 1e-12, "t = {}", r.t);
    }
    // The patient does push during the stop, so the neutralisation is tested, not vacuous.
    assert!(run
        .iter()
        .take_while(|r| r.t < exit)
        .any(|r| r.cmd.tau_h.norm() > 1.0));
    // Then robot-dominant with r_1 = −1 (α = 1).
    let after = run.iter().find(|r| r.t > exit + 1.0).unwrap();
    assert_eq!(after.cmd.mode, Mode::RobotDominant);
    assert_eq!(after.cmd.alpha, 1.0);
}

#[test]
fn the_paper_scenario_shows_the_modes_in_order() {
    let run = paper();
    let segs = segments(run);
    let modes: Vec<Mode> = segs.iter().map(|s| s.0).collect();
    use Mode::*;
    assert_eq!(
        modes,
        [
            SafetyStop,
            RobotDominant,
            PatientDominant,
            RobotDominant,
            PatientDominant,
            SafetyStop
        ],
        "{segs:?}"
    );
    for s in &segs[1..5] {
        assert!(s.2 - s.1 >= 10.0, "{s:?} lasts less than a cycle");
    }
    // README ("The paper's run through each importer", the Gauss–Seidel row): the switches after
    // the exit, to the sample (the first row of the new mode, paper.csv's convention).
    let switches: Vec<f64> = segs[2..].iter().map(|s| s.1).collect();
    for (got, want) in switches.iter().zip([80.850, 180.851, 240.851, 273.453]) {
        assert!(
            (got - want).abs() < 0.5 * H,
            "switch at {got}, README {want}: {segs:?}"
        );
    }
    // README flaw #9: the push begins at 271 s and stops the robot 2.45 s later.
    let push = Scenario::built_in("paper").unwrap().pushes[0].start;
    assert_eq!(push, 271.0);
    let stop = segs[5].1;
    assert!(
        (stop - push - 2.45).abs() < 0.005,
        "stopped {} s after the push",
        stop - push
    );
    // ... and the leg is at rest (< 10⁻⁵ rad/s) within 2 s of the stop and stays so to the end
    // of the run, though it was moving when the stop came.
    let at_stop = run.iter().find(|r| r.t >= stop).unwrap();
    assert!(
        at_stop.dq.norm() > 0.01,
        "at the stop: {}",
        at_stop.dq.norm()
    );
    for r in run.iter().filter(|r| r.t >= stop + 2.0) {
        assert!(r.dq.norm() < 1e-5, "t = {}: {}", r.t, r.dq.norm());
    }
    assert!(run.last().unwrap().t - stop > 2.0);
}

#[test]
fn assistance_and_learning_factor_follow_the_evaluation() {
    let p = Params::default();
    let cs = cycles(paper());
    let mut rising = 0;
    let mut flat = 0;
    let mut falling = 0;
    let mut gamma_falls = 0;
    for j in 1..cs.len() {
        let (prev, c) = (&cs[j - 1], &cs[j]);
        if !(prev.all_robot && c.all_robot) {
            continue;
        }
        if c.r_par < p.r_par_min {
            assert!(c.lambda_end > prev.lambda_end, "cycle {}", j + 1);
            rising += 1;
        } else if c.r_par > p.r_par_max {
            assert!(c.lambda_end < prev.lambda_end, "cycle {}", j + 1);
            falling += 1;
        } else {
            assert_eq!(c.lambda_end, prev.lambda_end, "cycle {}", j + 1);
            flat += 1;
        }
        if c.r_ort.abs() > p.r_ort_max {
            // falls, unless it already sits on its clamp (docs/paper-flaws.md #1)
            let floor = -(1.0 - p.gamma_margin);
            assert!(
                c.gamma < prev.gamma || (c.gamma == floor && prev.gamma == floor),
                "γ at cycle {}",
                j + 1
            );
            gamma_falls += 1;
        }
    }
    assert!(
        rising >= 2 && flat >= 2 && falling >= 2,
        "{rising} {flat} {falling}"
    );
    assert!(gamma_falls >= 5, "{gamma_falls}");
    // The paper: |r_ort| > r_max in cycles 2–7, and γ falls there.
    for (j, c) in cs.iter().enumerate().take(7).skip(1) {
        assert!(
            c.r_ort.abs() > p.r_ort_max,
            "cycle {}: r_ort = {}",
            j + 1,
            c.r_ort
        );
    }
    // README ("The paper's run"): r_2 = −2.37 N (±1 %), below r_min although cycle 1 is
    // 44 % stop; so by Eq 14–15 and 57 η rises in cycles 2–4, holds in 5–6 and falls in 7–8,
    // and by Eq 17 and 58 γ falls in cycles 2–7 and holds in 8.
    assert!(
        (cs[1].r_par - -2.37).abs() < 0.01 * 2.37,
        "r_2 = {}",
        cs[1].r_par
    );
    for (j, want) in [(2, 1), (3, 1), (4, 1), (5, 0), (6, 0), (7, -1), (8, -1)] {
        let (prev, c) = (&cs[j - 2], &cs[j - 1]);
        let got = if c.eta > prev.eta {
            1
        } else if c.eta < prev.eta {
            -1
        } else {
            0
        };
        assert_eq!(got, want, "η in cycle {j}: {} after {}", c.eta, prev.eta);
        let gamma_falls = c.gamma < prev.gamma;
        assert_eq!(
            gamma_falls,
            j <= 7,
            "γ in cycle {j}: {} after {}",
            c.gamma,
            prev.gamma
        );
    }
}

#[test]
fn a_weak_patient_stays_robot_dominant_and_the_error_falls() {
    let run = weak();
    let exit = first_exit(run);
    assert!(run
        .iter()
        .filter(|r| r.t > exit + 0.1)
        .all(|r| r.cmd.mode == Mode::RobotDominant));
    let cs = cycles(run);
    println!("weak patient, per cycle:");
    println!("  j  r_par     lambda_min(L)  RMS |e| [rad]");
    for (j, c) in cs.iter().enumerate() {
        println!(
            "{:>3}  {:>7.3}  {:>12.3}  {:.6}",
            j + 1,
            c.r_par,
            c.lambda_end,
            c.rms_e
        );
    }
    assert!(
        cs.last().unwrap().rms_e < cs[1].rms_e,
        "last {} vs cycle 2 {}",
        cs.last().unwrap().rms_e,
        cs[1].rms_e
    );
    // cycle over cycle, while L rises
    for j in 2..8 {
        assert!(cs[j].rms_e < cs[j - 1].rms_e, "cycle {}", j + 1);
    }
    // README ("Any leg"): the last cycle's RMS ‖e‖ is 0.0003 rad, to the printed digit.
    let last = cs.last().unwrap().rms_e;
    assert!(
        (last - 0.0003).abs() < 0.5e-4,
        "last-cycle RMS ‖e‖ = {last}"
    );
}

/// README ("Any leg"): with the paper's law (`adapt = false`) the weak patient's last-cycle RMS
/// ‖e‖ is 0.0053 rad, to the printed digit: the estimated model's gain over Eq 3's nominal one.
#[test]
fn the_papers_law_leaves_the_weak_patient_a_larger_error() {
    let p = Params {
        adapt: false,
        ..Params::default()
    };
    let run = simulate(p, Scenario::built_in("weak").unwrap(), H, 280.0).unwrap();
    let cs = cycles(&run);
    let last = cs.last().unwrap().rms_e;
    assert!(
        (last - 0.0053).abs() < 0.5e-4,
        "last-cycle RMS ‖e‖ = {last}"
    );
}

/// F_h = 0 gives r_par = r_ort = 0 (Eq 4–5) at every boundary, so what is checked is what the
/// controller makes of that evaluation.
#[test]
fn a_passive_patient_reads_as_able_and_goes_patient_dominant() {
    let p = Params::default();
    let run = run("passive");
    assert!(run.iter().all(|r| r.fh == Vector2::zeros()));
    let exit = first_exit(&run);
    // Cycle 1 is judged by Table 1's r_1 = −1 N < d, not by a force measured in it
    // (docs/paper-flaws.md #5): robot-dominant with α = 1 from the exit to its end, although
    // the patient does nothing.
    for r in run.iter().filter(|r| r.t > exit + 0.1 && r.t < 10.0) {
        assert_eq!(r.cmd.mode, Mode::RobotDominant, "t = {}", r.t);
        assert_eq!(r.cmd.alpha, 1.0, "t = {}", r.t);
    }
    // r_2 = 0 > c: Eq 9 gives α = 0, reached along Eq 10's smoothing from the boundary on, so
    // the switch comes within cycle 2's first second, not before the boundary (an evaluation
    // of the cycle still running) and not a cycle late.
    let switch = run
        .iter()
        .find(|r| r.cmd.mode == Mode::PatientDominant)
        .unwrap()
        .t;
    assert!(
        switch > 10.0 && switch < 11.0,
        "patient-dominant from {switch}"
    );
    assert!(run
        .iter()
        .filter(|r| r.t >= switch)
        .all(|r| r.cmd.mode == Mode::PatientDominant));
    // α(r_j) < 0.5 at every boundary: η_j and γ_j hold (docs/silent-choices.md, "Cycle
    // boundaries"). Updated anyway, Eq 57 would lower η (r_par = 0 > r_max) and Eq 58 raise γ
    // (|r_ort| = 0 < r_min) every cycle.
    let (eta0, gamma0) = (run[0].cmd.eta, run[0].cmd.gamma);
    assert!(next_eta(eta0, 0.0, &p, p.l_max) < eta0 && next_gamma(gamma0, 0.0, &p) > gamma0);
    assert!(cycles(&run).len() == 28);
    for r in &run {
        assert_eq!((r.cmd.eta, r.cmd.gamma), (eta0, gamma0), "t = {}", r.t);
    }
    // Patient-dominant mode with no patient: Eq 20 leaves q̇_h at 0, the reference is q̇_d
    // alone (Eq 18), and the leg follows it within the band where μ(s) fades (s_min).
    for r in run.iter().filter(|r| r.t > switch + 3.0) {
        assert_eq!(r.cmd.dq_h, Vector2::zeros(), "t = {}", r.t);
        let err = (r.dq - r.cmd.dq_des).norm();
        assert!(err < p.s_min, "t = {}: speed error {err}", r.t);
    }
}

#[test]
fn gamma_stays_in_its_range_and_l_under_its_bound() {
    let p = Params::default();
    for r in paper().iter().chain(weak()) {
        assert!(
            r.cmd.gamma > -1.0 && r.cmd.gamma < 1.0,
            "γ = {}",
            r.cmd.gamma
        );
        // The bound is on the paper's L; a stop's hold has its own gain, κ·M̂ (and hands it
        // over along β), so the bound applies where β = 0.
        if r.cmd.beta > 0.0 {
            continue;
        }
        assert!(
            r.cmd.lambda_max_l <= p.l_max * (1.0 + 1e-12),
            "λ = {}",
            r.cmd.lambda_max_l
        );
    }
    // The weak patient drives L to the bound, and 280 s stay stable.
    assert!(weak().last().unwrap().cmd.lambda_max_l > 0.99 * p.l_max);
    for r in weak().iter().filter(|r| r.t >= 10.0) {
        assert!(
            r.cmd.tau.norm() < 150.0,
            "t = {}: ‖τ‖ = {}",
            r.t,
            r.cmd.tau.norm()
        );
        assert!(r.cmd.fault.is_none());
    }
}

#[test]
fn without_the_bound_l_grows_until_the_loop_chatters() {
    // The literal Eq 14 (docs/paper-flaws.md #2): the same weak patient, L unbounded.
    let p = Params {
        l_max: 1e9,
        ..Params::default()
    };
    let mut sim = ClosedLoop::new(p, Scenario::built_in("weak").unwrap(), H).unwrap();
    let mut peak: f64 = 0.0;
    let mut lambda: f64 = 0.0;
    sim.run_until(280.0, |r| {
        peak = peak.max(r.cmd.tau.norm());
        lambda = lambda.max(r.cmd.lambda_max_l);
    });
    assert!(lambda > 400.0, "λ_max(L) = {lambda}");
    assert!(peak > 150.0, "peak ‖τ‖ = {peak}");
}

/// Peak ‖τ‖ and ‖q̇‖ while β leaves 1 (from the exit over `T_beta`), to 1 %.
fn exit_peaks(run: &[Record], t_beta: f64) -> (f64, f64) {
    let exit = first_exit(run);
    run.iter()
        .filter(|r| r.t >= exit && r.t <= exit + t_beta)
        .fold((0.0_f64, 0.0_f64), |(tau, dq), r| {
            (tau.max(r.cmd.tau.norm()), dq.max(r.dq.norm()))
        })
}

fn within_1_percent(got: f64, want: f64) -> bool {
    (got - want).abs() <= 0.01 * want
}

/// README flaw #3: β leaves 1 along cos² over `T_beta` with peak ‖τ‖ 85 N·m and ‖q̇‖
/// 0.265 rad/s (86 N·m and 0.41 rad/s with the paper's law, `adapt = false`). ‖τ‖ is mostly
/// the gravity torque of the posture (90 N·m at t = 0), so the figure says the exit adds none.
#[test]
fn leaving_the_stop_is_gentle_and_on_time() {
    let p = Params::default();
    let run = paper();
    let exit = first_exit(run);
    assert!((exit - 4.436).abs() < 0.5 * H);
    let (tau, dq) = exit_peaks(run, p.t_beta);
    assert!(within_1_percent(tau, 85.0), "peak ‖τ‖ = {tau}");
    assert!(within_1_percent(dq, 0.265), "peak ‖q̇‖ = {dq}");

    let literal = Params {
        adapt: false,
        ..Params::default()
    };
    let run = simulate(literal, Scenario::built_in("paper").unwrap(), H, 10.0).unwrap();
    assert!((first_exit(&run) - 4.436).abs() < 0.5 * H);
    let (tau, dq) = exit_peaks(&run, p.t_beta);
    assert!(
        within_1_percent(tau, 86.0),
        "adapt = false: peak ‖τ‖ = {tau}"
    );
    assert!(within_1_percent(dq, 0.41), "adapt = false: peak ‖q̇‖ = {dq}");
}

#[test]
fn the_literal_exit_jolts() {
    // With β leaving 1 as Eq 8 says (T_beta = 0) the torque jumps (docs/paper-flaws.md #3): the
    // gentle exit of the test above is the product's doing. README: > 400 N·m with the
    // supervisor's torque limit out of the way; with it, the exit trips the limit and stops.
    let lifted = Params {
        t_beta: 0.0,
        tau_max: 1e4,
        ..Params::default()
    };
    let mut sim = ClosedLoop::new(lifted, Scenario::built_in("paper").unwrap(), H).unwrap();
    let mut peak: f64 = 0.0;
    sim.run_until(10.0, |r| {
        if r.t >= 4.4 {
            peak = peak.max(r.cmd.tau.norm());
        }
    });
    assert!(peak > 400.0, "peak ‖τ‖ = {peak}");

    let literal = Params {
        t_beta: 0.0,
        ..Params::default()
    };
    let mut sim = ClosedLoop::new(literal, Scenario::built_in("paper").unwrap(), H).unwrap();
    let mut fault = None;
    sim.run_until(10.0, |r| {
        if fault.is_none() {
            fault = r.cmd.fault.map(|f| (r.t, f));
        }
    });
    assert!(
        matches!(fault, Some((t, Fault::Torque { .. })) if t > 4.436 && t < 5.0),
        "{fault:?}"
    );
}

/// Speed error ‖q̇ − (q̇_d + q̇_h)‖ in patient-dominant mode. The leg follows q̇_ref through the
/// exact reference term and L·s; the patient's torque passes only inside the θ_c cone and is
/// faded by μ(s) below s_min (Eq 21–23): a torque pushing s beyond s_min is passed in full
/// and opposed by L·s and by the change of q̇_h it causes, so s settles inside the band where μ
/// fades it, ‖s‖ < s_min (0.008 rad/s).
///
/// Both with the estimated model and the observer's cancelling of what it misses (`adapt`, the
/// default) and with the paper's exact reference term (`adapt = false`).
#[test]
fn patient_dominant_speed_converges_to_the_modified_reference() {
    let p = Params::default();
    let bound = p.s_min;
    for (name, adapt) in [
        ("paper", true),
        ("strong", true),
        ("paper", false),
        ("strong", false),
    ] {
        let params = Params { adapt, ..p };
        let run = if name == "paper" && adapt {
            paper().to_vec()
        } else {
            simulate(params, Scenario::built_in(name).unwrap(), H, 280.0).unwrap()
        };
        let segs = segments(&run);
        let mut checked = 0;
        for (mode, start, end) in segs {
            if mode != Mode::PatientDominant || end - start < 10.0 {
                continue;
            }
            let mut worst: f64 = 0.0;
            for r in run.iter().filter(|r| {
                r.t > start + 3.0 && r.t < end && r.cmd.alpha == 0.0 && r.cmd.beta == 0.0
            }) {
                let err = (r.dq - (r.cmd.dq_des + r.cmd.dq_h)).norm();
                worst = worst.max(err);
                checked += 1;
            }
            println!("{name}, adapt = {adapt}: patient-dominant {start:.1}–{end:.1} s, worst speed error {worst:.5} rad/s");
            assert!(worst < bound, "{name}: {worst} ≥ {bound}");
        }
        assert!(checked > 10_000, "{name}: {checked}");
    }
}
