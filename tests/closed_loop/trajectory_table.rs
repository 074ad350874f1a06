//! A desired trajectory from a table (`trajectory`), on the in-process closed loop: Eq 56
//! written as a table is Eq 56's run; the shipped gait.csv with a weak and a strong patient;
//! the examples' periods, ranges and peak speeds as the README states them; and the readings
//! where the paper is silent (docs/silent-choices.md): Eq 4–5's end-point speed on a table,
//! and the learning memory on a time-scaled period.

use rehab_fmu::controller::modes::Mode;
use rehab_fmu::controller::params::Params;
use rehab_fmu::controller::MultiModeController;
use rehab_fmu::dynamics::Robot;
use rehab_fmu::plant::leg::{Leg, Q0};
use rehab_fmu::plant::scenario::Scenario;
use rehab_fmu::sim::{ClosedLoop, Record};
use rehab_fmu::trajectory::table::{Table, TableTrajectory};
use rehab_fmu::trajectory::Trajectory;
use std::fmt::Write;
use std::path::Path;

const H: f64 = 1e-3;

/// A file of `trajectories/`, the folder the FMUs' resources are packed from.
fn shipped(name: &str) -> Table {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("trajectories");
    Table::find(name, Some(&dir)).unwrap_or_else(|e| panic!("{e}"))
}

fn on(table: &Table, period: f64) -> TableTrajectory {
    TableTrajectory::new("table", table, period).unwrap()
}

/// The controller with the default parameters on `tr` (`None`: Eq 56), the paper's leg with
/// `scenario`, run to `stop`.
fn run(tr: Option<&TableTrajectory>, scenario: &str, stop: f64, params: Params) -> Vec<Record> {
    let leg = Leg::new(Robot::default(), Scenario::built_in(scenario).unwrap(), 0.0);
    let mut sim = match tr {
        None => ClosedLoop::with_leg(params, leg, H).unwrap(),
        Some(tr) => {
            let c = MultiModeController::on_table(params, Some(tr.clone()), 0.0).unwrap();
            ClosedLoop::on(c, leg, H)
        }
    };
    let mut out = Vec::new();
    sim.run_until(stop, |r| out.push(*r));
    out
}

/// (t, mode) at every switch, the first sample included.
fn timeline(r: &[Record]) -> Vec<(f64, Mode)> {
    let mut v: Vec<(f64, Mode)> = Vec::new();
    for x in r {
        if v.last().map(|s| s.1) != Some(x.cmd.mode) {
            v.push((x.t, x.cmd.mode));
        }
    }
    v
}

/// Eq 56 sampled every `step` over one period, as a file would hold it (every number in its
/// shortest exact decimal form).
fn eq56_table(step_ms: u32) -> Table {
    let tr = Trajectory::default();
    let mut text = String::from("# Eq 56, sampled\nt,q1,q2\n");
    let n = 10_000 / step_ms;
    for k in 0..=n {
        let t = f64::from(k * step_ms) / 1000.0;
        // the closing row is the first again (Eq 56 at 10 s differs from it by 1e-16)
        let q = tr.at(if k == n { 0.0 } else { t }).q;
        writeln!(text, "{t},{},{}", q[0], q[1]).unwrap();
    }
    Table::parse(text.as_bytes()).unwrap()
}

/// Eq 56 written as a table sampled at 1 ms gives the default run: the paper's 280 s with the
/// same mode timeline, every switch on the same sample. The path is the same within rounding:
/// q_d within 1e-12 rad, q̇_d 1e-10 rad/s (measured 7e-15, 4e-13). The law is not quite: on a
/// table Eq 3's q̈_ref takes the spline's q̈_d, where Eq 56's takes the backward difference of
/// q̇_d (the released law, kept bit for bit), which lags by half a sample (M·q⃛_d·h/2, about
/// 1e-4 N·m). Up to the first patient-dominant sample (81.26 s) position feedback keeps the two
/// runs within 1e-7 rad (measured 5.4e-8); without it, patient-dominant, the difference adds up, to
/// within 2e-4 rad of q and ‖e‖, 1e-2 N·m of τ and 2e-3 N of r_par + r_ort up to the push at
/// 271 s (measured 8.8e-5, 3.4e-3, 6.2e-4). Under the push the compensation of Eq 21–23
/// switches between its cases on the angle between τ_h and s; the leg stays within 1e-3 rad
/// of the default run (measured 1.8e-4) and the stop comes within a sample of it (273.452
/// against 273.453 s).
#[test]
fn eq56_as_a_table_at_1_ms_is_the_default_run() {
    let p = Params::default();
    let table = eq56_table(1);
    assert_eq!(table.rows().len(), 10_001);
    let tr = on(&table, table.period());
    assert_eq!(tr.period(), p.period);
    let default = run(None, "paper", 280.0, p);
    let tabled = run(Some(&tr), "paper", 280.0, p);
    let (a, b) = (timeline(&default), timeline(&tabled));
    assert_eq!(a.len(), 6, "{a:?}");
    assert_eq!(a[..5], b[..5]);
    // the push-stop: ‖e‖ rises through a at about 0.2 rad/s, so the runs' 1e-4 rad of ‖e‖
    // under the push may move the crossing by a sample
    assert_eq!(a[5].1, b[5].1);
    assert!((a[5].0 - b[5].0).abs() <= 1.5e-3, "{a:?} against {b:?}");
    let mut worst = [0.0f64; 6];
    let mut led: f64 = 0.0;
    let mut patient = false;
    let mut pushed: f64 = 0.0;
    for (a, b) in default.iter().zip(&tabled) {
        assert_eq!(a.cmd.cycle, b.cmd.cycle, "t = {}", a.t);
        if a.t >= 271.0 {
            pushed = pushed
                .max((a.q - b.q).amax())
                .max((a.cmd.e_norm - b.cmd.e_norm).abs());
            continue;
        }
        let d = [
            (a.cmd.q_des - b.cmd.q_des).amax(),
            (a.cmd.dq_des - b.cmd.dq_des).amax(),
            (a.cmd.e_norm - b.cmd.e_norm).abs(),
            (a.q - b.q).amax(),
            (a.cmd.tau - b.cmd.tau).amax(),
            (a.cmd.r_par - b.cmd.r_par).abs() + (a.cmd.r_ort - b.cmd.r_ort).abs(),
        ];
        patient |= a.cmd.mode == Mode::PatientDominant;
        if !patient {
            led = led.max(d[2]).max(d[3]);
        }
        for (w, d) in worst.iter_mut().zip(d) {
            *w = w.max(d);
        }
    }
    println!("to 271 s, q_des, dq_des, |e|, q, tau, r differ by at most {worst:?}, q and |e| by {led:e} before the first patient-dominant sample; under the push q and |e| by {pushed:e}");
    assert!(led <= 1e-7, "robot-dominant: {led:e}");
    // rad, rad/s, rad, rad, N·m, N
    let bounds = [1e-12, 1e-10, 2e-4, 2e-4, 1e-2, 2e-3];
    for (i, (w, b)) in worst.iter().zip(bounds).enumerate() {
        assert!(w <= &b, "difference {i}: {w:e} > {b:e}");
    }
    assert!(pushed <= 1e-3, "{pushed}");
    // a coarser table is Eq 56 less closely, but still the same run
    let coarse = eq56_table(100);
    let tr = on(&coarse, 10.0);
    let tabled = run(Some(&tr), "paper", 280.0, p);
    let switches = |r: &[Record]| timeline(r).iter().map(|s| s.1).collect::<Vec<_>>();
    assert_eq!(switches(&default), switches(&tabled));
}

/// The distance of the leg from q0 before β first drops below 1, and when that is.
fn initial_stop(r: &[Record]) -> (f64, f64) {
    let k = r
        .iter()
        .position(|x| x.cmd.beta < 1.0)
        .expect("the stop ends");
    let q0 = nalgebra::Vector2::new(Q0[0], Q0[1]);
    let drift = r[..=k]
        .iter()
        .map(|x| (x.q - q0).norm())
        .fold(0.0, f64::max);
    (drift, r[k].t)
}

fn rms(e: impl Iterator<Item = f64>) -> f64 {
    let (n, s) = e.fold((0usize, 0.0), |(n, s), v| (n + 1, s + v * v));
    (s / n as f64).sqrt()
}

/// `weak` on gait.csv, 120 s: the initial stop holds the leg at q0 and ends (Eq 8, where the
/// path first comes within a of q0), no stop follows, and the last cycle's RMS ‖e‖ is within
/// 0.02 rad.
#[test]
fn weak_on_gait_csv_holds_ends_the_stop_and_tracks() {
    let table = shipped("gait.csv");
    let tr = on(&table, table.period());
    let r = run(Some(&tr), "weak", 120.0, Params::default());
    let (drift, exit) = initial_stop(&r);
    assert!(
        drift < 1e-3,
        "the leg moved {drift} rad in the initial stop"
    );
    assert!((exit - 1.004).abs() < 0.002, "the stop ended at {exit} s");
    assert!(r[0].cmd.mode == Mode::SafetyStop && r[0].cmd.e_norm > 0.3);
    let after: Vec<Mode> = timeline(&r).iter().skip(1).map(|s| s.1).collect();
    assert_eq!(after, [Mode::RobotDominant], "{:?}", timeline(&r));
    let last = rms(r.iter().filter(|x| x.t >= 110.0).map(|x| x.cmd.e_norm));
    println!(
        "weak on gait.csv: exit {exit} s, hold {drift:.2e} rad, last-cycle RMS |e| {last:.5} rad"
    );
    assert!(last <= 0.02, "last-cycle RMS |e| {last}");
    // the learning makes it fall: the last cycle's below the second's
    let second = rms(r
        .iter()
        .filter(|x| (10.0..20.0).contains(&x.t))
        .map(|x| x.cmd.e_norm));
    assert!(last < second, "{last} vs {second}");
}

/// `strong` on gait.csv: patient-dominant mode from the first evaluation on, ‖e‖ < a
/// throughout after the initial stop.
#[test]
fn strong_on_gait_csv_is_patient_dominant_within_a() {
    let p = Params::default();
    let table = shipped("gait.csv");
    let tr = on(&table, table.period());
    let r = run(Some(&tr), "strong", 120.0, p);
    let (_, exit) = initial_stop(&r);
    let modes: Vec<Mode> = timeline(&r).iter().map(|s| s.1).collect();
    assert_eq!(
        modes,
        [Mode::SafetyStop, Mode::RobotDominant, Mode::PatientDominant],
        "{:?}",
        timeline(&r)
    );
    let pd = timeline(&r)[2].0;
    assert!(pd < 12.0, "patient-dominant from {pd} s");
    let after_exit = r.iter().filter(|x| x.t >= exit);
    let e_max = after_exit.map(|x| x.cmd.e_norm).fold(0.0, f64::max);
    let e_pd = r
        .iter()
        .filter(|x| x.cmd.mode == Mode::PatientDominant)
        .map(|x| x.cmd.e_norm)
        .fold(0.0, f64::max);
    println!("strong on gait.csv: patient-dominant from {pd} s, max |e| {e_max:.4} after the exit, {e_pd:.4} in patient-dominant mode");
    assert!(e_max < p.a, "{e_max}");
    assert!(e_pd < 0.5 * p.a, "{e_pd}");
}

/// The README's figures of the two examples: period, range and peak speed of each joint
/// (the spline's, between the rows included), and the shortest trajectory_period dq_max
/// allows.
#[test]
fn the_examples_periods_ranges_and_peak_speeds_are_the_readmes() {
    // (file, period s, [(lo, hi) deg, peak rad/s] per joint)
    type Joint = ((f64, f64), f64);
    let expected: [(&str, f64, [Joint; 2]); 2] = [
        (
            "gait.csv",
            10.0,
            [((10.8, 53.3), 0.351), ((-101.3, -46.1), 0.602)],
        ),
        (
            "knee_flexion.csv",
            8.0,
            [((35.0, 35.0), 0.0), ((-95.0, -35.0), 0.491)],
        ),
    ];
    let p = Params::default();
    for (name, period, joints) in expected {
        let table = shipped(name);
        assert_eq!(table.period(), period, "{name}");
        let tr = on(&table, period);
        let s = tr.spline();
        let mut fastest: f64 = 0.0;
        for (j, ((lo, hi), peak)) in joints.iter().enumerate() {
            let (l, h) = s.range(j);
            let v = s.peak_speed(j).value;
            println!(
                "{name} q{}: {:.1} to {:.1} deg, peak speed {v:.3} rad/s",
                j + 1,
                l.value.to_degrees(),
                h.value.to_degrees()
            );
            assert!((l.value.to_degrees() - lo).abs() < 0.05, "{name} q{j} low");
            assert!((h.value.to_degrees() - hi).abs() < 0.05, "{name} q{j} high");
            assert!((v - peak).abs() < 5e-4, "{name} q{j} peak {v}");
            assert!(l.value > p.q_min[j] && h.value < p.q_max[j]);
            fastest = fastest.max(v);
        }
        // the shortest period within dq_max: the speeds scale with 1/period
        let shortest = period * fastest / p.dq_max;
        println!("{name}: shortest trajectory_period within dq_max {shortest:.2} s");
        let limits = |tr: &TableTrajectory| {
            rehab_fmu::controller::check(
                &Params {
                    trajectory_period: tr.period(),
                    ..p
                },
                Some(tr),
            )
        };
        assert!(limits(&on(&table, (shortest * 1000.0).ceil() / 1000.0)).is_ok());
        let e = limits(&on(&table, (shortest * 1000.0).floor() / 1000.0)).unwrap_err();
        assert_eq!(e.name, "trajectory");
        assert!(e.rule.contains("exceeds dq_max = 3 rad/s"), "{e}");
    }
}

/// Where the paper is silent: Eq 4–5 on a table take the end-point speed ẋ_d = J(q_d)·q̇_d
/// with q̇_d the spline's own derivative (the `dq_des` the controller sends), not a
/// difference of the table's rows; r_j is the mean over cycle j−1 of F_h along and across
/// it, and a sample where ẋ_d vanishes adds nothing (but counts in T).
#[test]
fn eq4_on_a_table_takes_the_splines_end_point_speed() {
    let p = Params::default();
    let table = shipped("gait.csv");
    let tr = on(&table, table.period());
    let r = run(Some(&tr), "weak", 40.0, p);
    // outside a resume's homing the command is the spline, value and derivative
    for x in r.iter().step_by(97) {
        let d = tr.at(x.t);
        assert_eq!(x.cmd.q_des, d.q, "t = {}", x.t);
        assert_eq!(x.cmd.dq_des, d.dq, "t = {}", x.t);
    }
    // r_j from the records, by Eq 4–5 with ẋ_d = J(q_des)·dq_des
    let robot = p.robot;
    let mut sums = [[0.0f64; 2]; 5];
    for x in &r {
        let j = (x.t / tr.period() + 1e-9).floor() as usize;
        let xd = robot.jacobian(&x.cmd.q_des) * x.cmd.dq_des;
        let n = xd.norm();
        if n > 1e-12 {
            let along = xd / n;
            let across = nalgebra::Vector2::new(-along[1], along[0]);
            sums[j][0] += x.fh.dot(&along) * H;
            sums[j][1] += x.fh.dot(&across) * H;
        }
    }
    for j in 1..4 {
        let first = r.iter().find(|x| x.cmd.cycle as usize == j + 1).unwrap();
        let (par, ort) = (sums[j - 1][0] / tr.period(), sums[j - 1][1] / tr.period());
        assert!(
            (first.cmd.r_par - par).abs() < 1e-9,
            "r_par of cycle {}",
            j + 1
        );
        assert!(
            (first.cmd.r_ort - ort).abs() < 1e-9,
            "r_ort of cycle {}",
            j + 1
        );
    }
    // the weak patient's −3 N along the path reads as −3 N (+0.3 across): the direction is
    // the spline's, the one the patient pushes along
    let c3 = r.iter().find(|x| x.cmd.cycle == 3).unwrap();
    assert!((c3.cmd.r_par + 3.0).abs() < 0.05, "{}", c3.cmd.r_par);
}

/// Where the paper is silent: the learning memory has one slot per controller sample of the
/// task period in force, so its size follows the period (the table's, or trajectory_period),
/// bounded by MAX_SAMPLES_PER_PERIOD (10⁶ slots, 80 MB); slot i is phase i·ts of that period.
/// The period is fixed for a run: a new one starts a new memory, nothing is remapped.
#[test]
fn the_learning_memory_and_the_cycles_follow_the_task_period() {
    let p = Params::default();
    let table = shipped("gait.csv");
    for period in [10.0, 5.0, 20.0] {
        let params = Params {
            trajectory_period: if period == 10.0 { 0.0 } else { period },
            ..p
        };
        let c = MultiModeController::on_table(params, Some(on(&table, period)), 0.0).unwrap();
        assert_eq!(c.period(), period);
        assert_eq!(c.learning_slots(), (period * 1000.0) as usize);
    }
    // beyond 10⁶ samples: refused, naming trajectory_period; not a whole number of ts either
    for (period, rule) in [(1000.5, "at most 1000000"), (20.0005, "whole number")] {
        let params = Params {
            trajectory_period: period,
            ..p
        };
        let e = MultiModeController::on_table(params, Some(on(&table, period)), 0.0)
            .expect_err("refused");
        assert_eq!(e.name, "trajectory_period", "{e}");
        assert!(
            e.rule.contains(rule) && e.rule.starts_with("table: "),
            "{e}"
        );
    }
    // a spline not at the period in force is refused, and trajectory_period without a table
    let e = MultiModeController::on_table(p, Some(on(&table, 12.0)), 0.0).unwrap_err();
    assert!(e.rule.contains("not the period in force 10 s"), "{e}");
    let e = MultiModeController::new(
        Params {
            trajectory_period: 12.0,
            ..p
        },
        0.0,
    )
    .err()
    .unwrap();
    assert_eq!(e.name, "trajectory_period");

    // at twice the period the cycles, their evaluations and the learning run on 20 s: the
    // path is the table's at half speed
    let params = Params {
        trajectory_period: 20.0,
        ..p
    };
    let slow = on(&table, 20.0);
    let r = run(Some(&slow), "weak", 45.0, params);
    let starts: Vec<f64> = r
        .windows(2)
        .filter(|w| w[1].cmd.cycle != w[0].cmd.cycle)
        .map(|w| w[1].t)
        .collect();
    assert_eq!(starts.len(), 2);
    assert!((starts[0] - 20.0).abs() < 0.5 * H && (starts[1] - 40.0).abs() < 0.5 * H);
    let own = on(&table, 10.0);
    for x in r.iter().step_by(331) {
        let d = own.at(x.t / 2.0);
        assert!((x.cmd.q_des - d.q).amax() < 1e-12);
        assert!((x.cmd.dq_des - d.dq / 2.0).amax() < 1e-12);
    }
    // η_j (and with it L) rose at each boundary (the weak patient lags), once per 20 s
    let eta = |t: f64| r.iter().find(|x| x.t >= t).unwrap().cmd.eta;
    assert!(eta(19.0) < eta(21.0) && eta(21.0) == eta(39.0));
    assert!(eta(39.0) < eta(41.0));
    // and the tracking still comes right
    let last = rms(r.iter().filter(|x| x.t >= 40.0).map(|x| x.cmd.e_norm));
    assert!(last < 0.02, "{last}");
}

/// q_d, q̇_d, q̈_d of the shipped tables are continuous across the period's end (C²), and the
/// spline runs through every row.
#[test]
fn the_shipped_tables_are_c2_across_the_period_end() {
    for name in ["gait.csv", "knee_flexion.csv"] {
        let table = shipped(name);
        let tr = on(&table, table.period());
        let t_end = table.period();
        let (l, r) = (tr.at(t_end - 1e-9), tr.at(t_end + 1e-9));
        assert!((l.q - r.q).amax() < 1e-8, "{name}");
        assert!((l.dq - r.dq).amax() < 1e-7, "{name}");
        assert!((l.ddq - r.ddq).amax() < 1e-6, "{name}");
        for row in table.rows() {
            let d = tr.at(row.t);
            assert!((d.q[0] - row.q[0]).abs() < 1e-12 && (d.q[1] - row.q[1]).abs() < 1e-12);
        }
    }
}
