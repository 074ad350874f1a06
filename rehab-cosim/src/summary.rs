//! The run's summary, gathered step by step from the contract outputs, written as one JSON line.
//!
//! Every step k covers [t_k, t_k + h) with the command the controller computed at t_k, so a
//! mode held for n steps is held n·h seconds. Cycles are the runs of equal `cycle` output, as in
//! the in-process simulator's per-cycle table (`rms_e_per_cycle[i]` equals its RMS |e| of the
//! i-th cycle row).

use serde::Serialize;
use std::collections::BTreeMap;

/// The contract outputs of one step.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Sample {
    pub t: f64,
    pub mode: f64,
    pub cycle: f64,
    pub e_norm: f64,
    pub tau1: f64,
    pub tau2: f64,
    /// the leg's speed readings at t
    pub dq1: f64,
    pub dq2: f64,
    /// `None` when the controller has no `supervisor_stop` output
    pub supervisor_stop: Option<bool>,
}

/// Share of the run's time in each mode (0 safety-stop, 1 robot-dominant, 2 patient-dominant;
/// `other` counts any value the contract does not define).
#[derive(Debug, Clone, Default, PartialEq, Serialize)]
pub struct ModeShare {
    pub safety_stop: f64,
    pub robot_dominant: f64,
    pub patient_dominant: f64,
    pub other: f64,
}

/// What `rehab-cosim` prints. Times in s, errors in rad, torques in N·m.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Report {
    /// model names of the two FMUs
    pub controller: String,
    pub leg: String,
    pub start: f64,
    pub stop: f64,
    pub step: f64,
    /// how the master coupled the two: "gauss-seidel" or "jacobi" (`--coupling`)
    pub coupling: String,
    pub steps: u64,
    /// entries into safety-stop during the run; a start in safety-stop (the approach to the
    /// path when ‖e(0)‖ ≥ a) is not one of them, see `initial_stop_s`
    pub safety_stop_count: u64,
    /// time of the first such entry
    pub first_stop_t: Option<f64>,
    /// total time in safety-stop, the initial one included
    pub safety_stop_s: f64,
    /// how long the run stayed in the safety-stop it started in (0 if it did not start in one)
    pub initial_stop_s: f64,
    pub mode_share: ModeShare,
    /// number of changes of the `mode` output
    pub mode_switches: u64,
    pub cycles: usize,
    /// RMS ‖e‖ over the whole run
    pub rms_e: f64,
    /// RMS ‖e‖ of each cycle, in the order they ran
    pub rms_e_per_cycle: Vec<f64>,
    /// peak ‖τ‖ = hypot(tau1, tau2) and when it happened (null if a torque was not finite)
    pub peak_tau: f64,
    pub peak_tau_t: f64,
    /// the largest |dq1|, |dq2| the leg reported, rad/s (its speed readings: with a sensor
    /// delay, the true speed that much earlier; null if a reading was not finite)
    pub max_abs_dq: f64,
    /// rising edges of `supervisor_stop` and the time it was true (null without that output)
    pub supervisor_stop_count: Option<u64>,
    pub supervisor_stop_s: Option<f64>,
    /// the controller's logged events that name the supervisor, in order (at most
    /// [`MAX_EVENTS`]; `supervisor_events_total` counts them all)
    pub supervisor_events: Vec<String>,
    pub supervisor_events_total: u64,
    /// the parameters set on each FMU, as given
    pub set: BTreeMap<String, BTreeMap<String, String>>,
    /// the CSV written, if any
    pub csv: Option<String>,
    /// wall-clock time of the co-simulation (load, initialise, run, write), s
    pub wall_s: f64,
}

/// The most supervisor event lines kept in the summary.
pub const MAX_EVENTS: usize = 50;

struct Cycle {
    value: f64,
    sum_e2: f64,
    n: u64,
}

/// Accumulates [`Sample`]s.
pub struct Summary {
    h: f64,
    n: u64,
    mode_n: [u64; 4],
    last_mode: Option<f64>,
    stop_entries: u64,
    first_stop_t: Option<f64>,
    initial_stop_n: u64,
    in_initial_stop: bool,
    switches: u64,
    cycles: Vec<Cycle>,
    sum_e2: f64,
    peak_tau: f64,
    peak_tau_t: f64,
    max_abs_dq: f64,
    sup_seen: bool,
    sup_last: bool,
    sup_edges: u64,
    sup_n: u64,
    events: Vec<String>,
    events_total: u64,
}

fn mode_index(mode: f64) -> usize {
    [0.0, 1.0, 2.0].iter().position(|&m| m == mode).unwrap_or(3)
}

impl Summary {
    pub fn new(step: f64) -> Summary {
        Summary {
            h: step,
            n: 0,
            mode_n: [0; 4],
            last_mode: None,
            stop_entries: 0,
            first_stop_t: None,
            initial_stop_n: 0,
            in_initial_stop: true,
            switches: 0,
            cycles: Vec::new(),
            sum_e2: 0.0,
            peak_tau: 0.0,
            peak_tau_t: 0.0,
            max_abs_dq: 0.0,
            sup_seen: false,
            sup_last: false,
            sup_edges: 0,
            sup_n: 0,
            events: Vec::new(),
            events_total: 0,
        }
    }

    pub fn add(&mut self, s: &Sample) {
        let m = mode_index(s.mode);
        self.mode_n[m] += 1;
        let stopped = m == 0;
        match self.last_mode {
            Some(prev) => {
                if prev != s.mode {
                    self.switches += 1;
                    if stopped {
                        self.stop_entries += 1;
                        self.first_stop_t.get_or_insert(s.t);
                    }
                }
            }
            None => self.in_initial_stop = stopped,
        }
        if self.in_initial_stop {
            if stopped {
                self.initial_stop_n += 1;
            } else {
                self.in_initial_stop = false;
            }
        }
        self.last_mode = Some(s.mode);

        let e2 = s.e_norm * s.e_norm;
        self.sum_e2 += e2;
        match self.cycles.last_mut() {
            Some(c) if c.value == s.cycle => {
                c.sum_e2 += e2;
                c.n += 1;
            }
            _ => self.cycles.push(Cycle {
                value: s.cycle,
                sum_e2: e2,
                n: 1,
            }),
        }
        let tau = s.tau1.hypot(s.tau2);
        // A NaN torque becomes the peak and stays (JSON null), instead of hiding behind `>`.
        let nan_peak = self.peak_tau.is_nan();
        if self.n == 0 || (!nan_peak && (tau.is_nan() || tau > self.peak_tau)) {
            self.peak_tau = tau;
            self.peak_tau_t = s.t;
        }
        // NaN sticks, as for the torque
        let dq = s.dq1.abs().max(s.dq2.abs());
        if self.max_abs_dq.is_nan() || s.dq1.is_nan() || s.dq2.is_nan() {
            self.max_abs_dq = f64::NAN;
        } else if dq > self.max_abs_dq {
            self.max_abs_dq = dq;
        }
        if let Some(sup) = s.supervisor_stop {
            self.sup_seen = true;
            if sup && !self.sup_last {
                self.sup_edges += 1;
            }
            if sup {
                self.sup_n += 1;
            }
            self.sup_last = sup;
        }
        self.n += 1;
    }

    /// A `logEvents` line of the controller.
    pub fn event(&mut self, message: &str) {
        if message.contains("supervisor") {
            self.events_total += 1;
            if self.events.len() < MAX_EVENTS {
                self.events.push(message.to_string());
            }
        }
    }

    /// The report, with the run's identity filled in by the caller.
    pub fn finish(self) -> Report {
        let h = self.h;
        let share = |k: u64| k as f64 / self.n.max(1) as f64;
        Report {
            controller: String::new(),
            leg: String::new(),
            start: 0.0,
            stop: 0.0,
            step: h,
            coupling: String::new(),
            steps: self.n,
            safety_stop_count: self.stop_entries,
            first_stop_t: self.first_stop_t,
            safety_stop_s: self.mode_n[0] as f64 * h,
            initial_stop_s: self.initial_stop_n as f64 * h,
            mode_share: ModeShare {
                safety_stop: share(self.mode_n[0]),
                robot_dominant: share(self.mode_n[1]),
                patient_dominant: share(self.mode_n[2]),
                other: share(self.mode_n[3]),
            },
            mode_switches: self.switches,
            cycles: self.cycles.len(),
            rms_e: (self.sum_e2 / self.n.max(1) as f64).sqrt(),
            rms_e_per_cycle: self
                .cycles
                .iter()
                .map(|c| (c.sum_e2 / c.n as f64).sqrt())
                .collect(),
            peak_tau: self.peak_tau,
            peak_tau_t: self.peak_tau_t,
            max_abs_dq: self.max_abs_dq,
            supervisor_stop_count: self.sup_seen.then_some(self.sup_edges),
            supervisor_stop_s: self.sup_seen.then_some(self.sup_n as f64 * h),
            supervisor_events: self.events,
            supervisor_events_total: self.events_total,
            set: BTreeMap::new(),
            csv: None,
            wall_s: 0.0,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn s(t: f64, mode: f64, cycle: f64, e: f64, tau: (f64, f64), sup: bool) -> Sample {
        Sample {
            t,
            mode,
            cycle,
            e_norm: e,
            tau1: tau.0,
            tau2: tau.1,
            dq1: 0.0,
            dq2: 0.0,
            supervisor_stop: Some(sup),
        }
    }

    #[test]
    fn counts_stops_after_the_start_and_times_each_mode() {
        let mut sum = Summary::new(0.5);
        // stop (initial) 2 steps, robot 2, stop 1 (supervisor), patient 3
        let modes = [0.0, 0.0, 1.0, 1.0, 0.0, 2.0, 2.0, 2.0];
        for (k, m) in modes.iter().enumerate() {
            let sup = k == 4;
            sum.add(&s(
                k as f64 * 0.5,
                *m,
                1.0 + (k / 4) as f64,
                1.0,
                (3.0, 4.0),
                sup,
            ));
        }
        sum.event("t = 2.000 s: robot-dominant -> safety-stop (supervisor: torque)");
        sum.event("t = 4.435 s: safety-stop -> robot-dominant (|e| < a)");
        let r = sum.finish();
        assert_eq!(r.steps, 8);
        assert_eq!(r.safety_stop_count, 1);
        assert_eq!(r.first_stop_t, Some(2.0));
        assert_eq!(r.safety_stop_s, 1.5);
        assert_eq!(r.initial_stop_s, 1.0);
        assert_eq!(r.mode_share.safety_stop, 3.0 / 8.0);
        assert_eq!(r.mode_share.robot_dominant, 2.0 / 8.0);
        assert_eq!(r.mode_share.patient_dominant, 3.0 / 8.0);
        assert_eq!(r.mode_switches, 3);
        assert_eq!(r.cycles, 2);
        assert_eq!(r.peak_tau, 5.0);
        assert_eq!(r.supervisor_stop_count, Some(1));
        assert_eq!(r.supervisor_stop_s, Some(0.5));
        assert_eq!(r.supervisor_events.len(), 1);
        assert_eq!(r.supervisor_events_total, 1);
    }

    #[test]
    fn rms_per_cycle_and_peak_torque() {
        let mut sum = Summary::new(1.0);
        sum.add(&s(0.0, 1.0, 1.0, 3.0, (0.0, 1.0), false));
        sum.add(&s(1.0, 1.0, 1.0, 4.0, (0.0, -7.0), false));
        sum.add(&s(2.0, 1.0, 2.0, 1.0, (2.0, 0.0), false));
        let r = sum.finish();
        assert_eq!(r.rms_e_per_cycle, vec![12.5f64.sqrt(), 1.0]);
        assert_eq!(r.rms_e, (26.0f64 / 3.0).sqrt());
        assert_eq!((r.peak_tau, r.peak_tau_t), (7.0, 1.0));
        assert_eq!(r.initial_stop_s, 0.0);
        assert_eq!(r.safety_stop_count, 0);
        assert_eq!(r.first_stop_t, None);
        assert_eq!(r.supervisor_stop_count, Some(0));
    }

    #[test]
    fn no_supervisor_output_is_null_and_unknown_modes_are_other() {
        let mut sum = Summary::new(1.0);
        let mut x = s(0.0, 7.0, 1.0, 0.0, (0.0, 0.0), false);
        x.supervisor_stop = None;
        sum.add(&x);
        let r = sum.finish();
        assert_eq!(r.supervisor_stop_count, None);
        assert_eq!(r.mode_share.other, 1.0);
        let json = serde_json::to_string(&r).unwrap();
        assert!(json.contains("\"supervisor_stop_count\":null"), "{json}");
    }

    #[test]
    fn the_fastest_speed_reading_of_either_joint() {
        let mut sum = Summary::new(1.0);
        for (dq1, dq2) in [(0.5, -0.2), (-1.5, 0.3), (0.1, 1.2)] {
            let mut x = s(0.0, 1.0, 1.0, 0.0, (0.0, 0.0), false);
            (x.dq1, x.dq2) = (dq1, dq2);
            sum.add(&x);
        }
        assert_eq!(sum.finish().max_abs_dq, 1.5);
        let mut sum = Summary::new(1.0);
        for dq2 in [1.0, f64::NAN, 2.0] {
            let mut x = s(0.0, 1.0, 1.0, 0.0, (0.0, 0.0), false);
            x.dq2 = dq2;
            sum.add(&x);
        }
        assert!(sum.finish().max_abs_dq.is_nan());
    }

    #[test]
    fn a_nan_torque_is_the_peak() {
        let mut sum = Summary::new(1.0);
        sum.add(&s(0.0, 1.0, 1.0, 0.0, (1.0, 0.0), false));
        sum.add(&s(1.0, 1.0, 1.0, 0.0, (f64::NAN, 0.0), false));
        sum.add(&s(2.0, 1.0, 1.0, 0.0, (2.0, 0.0), false));
        assert!(sum.finish().peak_tau.is_nan());
    }
}
