//! What a step reports: mode switches with their reason, cycle evaluations, supervisor faults.
//! Events are plain values in a fixed-size list, formatted only when someone logs them, so a
//! step allocates nothing.

use super::modes::Mode;
use super::supervisor::Fault;
use std::fmt;

#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Reason {
    /// ‖e‖ ≥ a (Eq 8)
    ErrorAtLeastA { e_norm: f64, a: f64 },
    /// ‖e‖ < a (Eq 8)
    ErrorBelowA { e_norm: f64, a: f64 },
    /// the supervisor stopped the robot
    Supervisor(Fault),
    /// α crossed 0.5 (Eq 9–10)
    Alpha { alpha: f64, target: f64, r_par: f64 },
    /// the `resume` input started a return to the path
    Resume,
}

impl fmt::Display for Reason {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Reason::ErrorAtLeastA { e_norm, a } => {
                write!(f, "|e| = {e_norm:.4} rad >= a = {a:.4} rad")
            }
            Reason::ErrorBelowA { e_norm, a } => {
                write!(f, "|e| = {e_norm:.4} rad < a = {a:.4} rad")
            }
            Reason::Supervisor(fault) => write!(f, "supervisor: {fault}"),
            Reason::Alpha {
                alpha,
                target,
                r_par,
            } => write!(
                f,
                "alpha = {alpha:.3} crossed 0.5 towards {target:.3} (r_par = {r_par:.3} N)"
            ),
            Reason::Resume => write!(f, "resume requested: returning to the path"),
        }
    }
}

#[derive(Debug, Clone, Copy, PartialEq)]
pub enum EventKind {
    ModeSwitch {
        from: Mode,
        to: Mode,
        reason: Reason,
    },
    /// cycle `cycle` begins with the evaluation of the one before
    CycleStart {
        cycle: u32,
        r_par: f64,
        r_ort: f64,
        eta: f64,
        gamma: f64,
    },
    /// a supervisor stop ended: inputs sane again and ‖e‖ ≤ b
    FaultCleared { e_norm: f64 },
    /// the supervisor took hold (or found another fault) while the robot was stopped already
    SupervisorFault { fault: Fault },
    /// an estimated model parameter (θ̂, 0-based index) arrived at a bound of its projection
    EstimateAtBound {
        index: usize,
        value: f64,
        lo: f64,
        hi: f64,
    },
    /// the loop oscillated with growing amplitude (a delay beyond what the gains allow for),
    /// and the gains were lowered (loop_gains.rs)
    GainsLowered {
        /// the oscillation, and the delay it shows
        seen: super::loop_gains::Seen,
        /// the gains from now on
        after: super::loop_gains::Gains,
    },
}

#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Event {
    pub t: f64,
    pub kind: EventKind,
}

impl fmt::Display for Event {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "t = {:.3} s: ", self.t)?;
        match &self.kind {
            EventKind::ModeSwitch { from, to, reason } => write!(f, "{from} -> {to} ({reason})"),
            EventKind::CycleStart {
                cycle,
                r_par,
                r_ort,
                eta,
                gamma,
            } => write!(
                f,
                "cycle {cycle} starts: r_par = {r_par:.3} N, r_ort = {r_ort:.3} N, eta = {eta:.4}, gamma = {gamma:.4}"
            ),
            EventKind::FaultCleared { e_norm } => write!(
                f,
                "supervisor stop cleared: inputs sane and |e| = {e_norm:.4} rad <= b"
            ),
            EventKind::SupervisorFault { fault } => {
                write!(f, "safety-stop held by the supervisor: {fault}")
            }
            EventKind::EstimateAtBound { index, value, lo, hi } => {
                let meaning = super::adaptation::PARAMETERS.get(*index).map_or("", |p| p.2);
                let side = if value <= lo { "lower" } else { "upper" };
                write!(
                    f,
                    "estimate theta_hat{} ({meaning}) = {value:.4} reached its {side} bound of [{lo:.4}, {hi:.4}]: the leg lies outside what the estimation allows",
                    index + 1
                )
            }
            EventKind::GainsLowered { seen, after } => {
                write!(f, "the loop oscillates: s{} swung", seen.joint + 1)?;
                for p in seen.peaks {
                    write!(f, " {p:.4}")?;
                }
                write!(
                    f,
                    " rad/s in {} growing half-cycles of a {:.1} ms period, so the loop's delay is about {:.1} ms, more than its gains allow for; from now on the hold's gains are {:.1} and {:.1} 1/s, the estimation's gains x {:.4}, the observer's {:.1} 1/s, L_max {:.2} N.m.s/rad (loop_delay declares a known delay)",
                    seen.peaks.len(),
                    seen.period * 1e3,
                    seen.delay * 1e3,
                    after.kappa,
                    after.lambda,
                    after.adapt,
                    after.observer,
                    after.l_max
                )
            }
        }
    }
}

/// The events of one step (a handful at most).
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct Events {
    items: [Option<Event>; 4],
}

impl Events {
    /// Add an event; false when the list is full (the event is dropped).
    pub fn push(&mut self, e: Event) -> bool {
        match self.items.iter_mut().find(|s| s.is_none()) {
            Some(slot) => {
                *slot = Some(e);
                true
            }
            None => false,
        }
    }

    /// In the order they were pushed. `push` fills the first free slot and nothing frees
    /// one, so the events end at the first free slot: a step without any (most of them)
    /// looks at one slot, not four.
    pub fn iter(&self) -> impl Iterator<Item = &Event> {
        self.items.iter().map_while(Option::as_ref)
    }

    pub fn is_empty(&self) -> bool {
        self.items[0].is_none()
    }
}
