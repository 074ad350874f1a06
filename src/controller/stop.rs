//! The controller's stop state machine: whether the robot moves or is stopped, and what a stop
//! holds (its brake, the posture its hold anchored on, the supervisor's fault), together with
//! the homing a `resume` started. One enum, so that a brake without a stop or a fault while
//! the robot moves cannot be written down; the transition function builds the next state and
//! says why the mode switched.

use super::events::Reason;
use super::modes::Mode;
use super::recovery::Homing;
use super::supervisor::Fault;
use crate::trajectory::Desired;
use nalgebra::Vector2;
use serde::{Deserialize, Serialize};
use std::f64::consts::PI;

/// A stop's braking profile: q̇_ref = ρ(t − t_stop)·q̇_stop, ρ falling from 1 to 0 along cos²
/// over T_brake. The paper's stop sets q̇_ref = 0 at once; differentiated, that jump is an
/// impulse in M·q̈_ref, and damping alone (L·s = −L·q̇ with L ≈ 4) takes seconds to stop the
/// leg. The brake keeps s continuous and stops within T_brake; after it, Eq 24 holds as written.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Brake {
    pub t_stop: f64,
    pub dq_stop: Vector2<f64>,
}

impl Brake {
    /// (q̇_ref, q̈_ref) at time t.
    pub fn reference(&self, t: f64, t_brake: f64) -> (Vector2<f64>, Vector2<f64>) {
        if t_brake <= 0.0 {
            return (Vector2::zeros(), Vector2::zeros());
        }
        let x = ((t - self.t_stop) / t_brake).clamp(0.0, 1.0);
        if x >= 1.0 {
            return (Vector2::zeros(), Vector2::zeros());
        }
        let u = x * PI / 2.0;
        let rho = libm::cos(u).powi(2);
        let rho_dot = -libm::sin(2.0 * u) * PI / (2.0 * t_brake);
        (self.dq_stop * rho, self.dq_stop * rho_dot)
    }

    /// ∫ q̇_ref dt from t_stop to t: how far the brake lets the leg travel by then.
    pub fn displacement(&self, t: f64, t_brake: f64) -> Vector2<f64> {
        if t_brake <= 0.0 {
            return Vector2::zeros();
        }
        let x = ((t - self.t_stop) / t_brake).clamp(0.0, 1.0);
        if x >= 1.0 {
            return self.dq_stop * (t_brake / 2.0);
        }
        self.dq_stop * (t_brake * (x / 2.0 + libm::sin(PI * x) / (2.0 * PI)))
    }

    /// The position hold of a stop anchored at `anchor` (docs/paper-flaws.md, the stop that
    /// holds): the posture the brake comes to rest in, q_hold(t) = q_anchor + ∫ q̇_brake, held
    /// by q̇_ref = q̇_brake + Λ·(q_hold − q). Eq 24–25 only damp, so any model error moves the
    /// leg at ΔG/L; with the hold it stays within ΔG/(L·Λ), and the estimated model (whose
    /// constant torques act as the integral action) takes that to zero. Returns (q̇_ref, q̈_ref)
    /// at the sample (q, q̇).
    /// `lambda` is Λ as the loop's delay allows it (loop_gains.rs).
    pub fn hold(
        &self,
        anchor: &Vector2<f64>,
        t: f64,
        q: &Vector2<f64>,
        dq: &Vector2<f64>,
        lambda: f64,
        t_brake: f64,
    ) -> (Vector2<f64>, Vector2<f64>) {
        let (v, a) = self.reference(t, t_brake);
        let q_hold = anchor + self.displacement(t, t_brake);
        // q̈_ref from the measured speed, not a difference of q: Λ/t_s amplifies sensor noise
        // on q a thousandfold, Λ alone amplifies noise on q̇.
        (v + (q_hold - q) * lambda, a + (v - dq) * lambda)
    }
}

/// How far a stop's brake has got.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub enum Braking {
    /// no sample of the stop yet: the controller starts stopped, before its first sample
    NotStarted,
    /// braking open loop; with `adapt`, the hold is not anchored yet (the stop was caused by
    /// an untrusted reading and no trusted one has come since)
    Open(Brake),
    /// the hold anchored (adapt only): `anchor` is the first trusted posture of the stop less
    /// the brake's travel until then
    Held { brake: Brake, anchor: Vector2<f64> },
    /// a real overspeed (the angles move as fast as the speeds say), last seen at `since`: q̇_ref = 0
    /// and damping only, as hard as τ_max allows, until the leg is slow again; no position
    /// term pulls it back to where the overspeed began (that would give it speed again)
    Damping { since: f64 },
}

impl Braking {
    /// The brake's profile; a damping stop's is zero speed from its start.
    pub fn brake(&self) -> Option<Brake> {
        match *self {
            Braking::NotStarted => None,
            Braking::Open(b) | Braking::Held { brake: b, .. } => Some(b),
            Braking::Damping { since } => Some(Brake {
                t_stop: since,
                dq_stop: Vector2::zeros(),
            }),
        }
    }

    pub fn anchor(&self) -> Option<Vector2<f64>> {
        match *self {
            Braking::Held { anchor, .. } => Some(anchor),
            _ => None,
        }
    }
}

/// Who leads while the robot moves (Eq 9–10: α ≥ 0.5 is robot-dominant).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum Lead {
    Robot,
    Patient,
}

/// The sample before, while the robot moved: q̈_ref is a difference of this law's samples
/// only (law.rs).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Previous {
    pub t: f64,
    pub dq_ref: Vector2<f64>,
    /// q̇_d of that sample, whose difference a table's analytic q̈_d replaces (Eq 3)
    pub dq_d: Vector2<f64>,
}

/// The robot moves or is stopped; a `resume`'s homing runs in either (a stop that comes while
/// homing does not cancel it: its time runs on, and leaving the stop before it ends is the
/// resume's doing).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub enum StopState {
    Running {
        lead: Lead,
        /// the previous sample, for q̈_ref
        prev: Previous,
        homing: Option<Homing>,
    },
    Stopped {
        braking: Braking,
        /// the supervisor fault holding the robot, if any
        fault: Option<Fault>,
        homing: Option<Homing>,
    },
}

impl StopState {
    /// Where a controller starts: stopped, no brake yet, no fault.
    pub const START: StopState = StopState::Stopped {
        braking: Braking::NotStarted,
        fault: None,
        homing: None,
    };

    pub fn mode(&self) -> Mode {
        match self {
            StopState::Running {
                lead: Lead::Robot, ..
            } => Mode::RobotDominant,
            StopState::Running {
                lead: Lead::Patient,
                ..
            } => Mode::PatientDominant,
            StopState::Stopped { .. } => Mode::SafetyStop,
        }
    }

    pub fn is_stopped(&self) -> bool {
        matches!(self, StopState::Stopped { .. })
    }

    pub fn fault(&self) -> Option<Fault> {
        match *self {
            StopState::Stopped { fault, .. } => fault,
            StopState::Running { .. } => None,
        }
    }

    pub fn homing(&self) -> Option<Homing> {
        match *self {
            StopState::Running { homing, .. } | StopState::Stopped { homing, .. } => homing,
        }
    }

    /// The running stop's braking, or `NotStarted` when the robot moves.
    pub fn braking(&self) -> Braking {
        match *self {
            StopState::Stopped { braking, .. } => braking,
            StopState::Running { .. } => Braking::NotStarted,
        }
    }

    /// The brake of a stop at t: the running stop's, or a new one from the speed `from`.
    pub fn brake_at(&self, t: f64, from: Vector2<f64>) -> Brake {
        self.braking().brake().unwrap_or(Brake {
            t_stop: t,
            dq_stop: from,
        })
    }

    /// The previous sample while the robot moved.
    pub fn prev(&self) -> Option<Previous> {
        match *self {
            StopState::Running { prev, .. } => Some(prev),
            StopState::Stopped { .. } => None,
        }
    }
}

/// The stop's latched values while a sample runs: the fault and the homing, which `resume`,
/// the end of a homing and the supervisor's rules change before the law, and the transition
/// stores in the next state.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Latch {
    pub fault: Option<Fault>,
    pub homing: Option<Homing>,
    /// a `resume` was accepted this sample
    pub resumed: bool,
}

impl Latch {
    pub fn of(state: &StopState) -> Latch {
        Latch {
            fault: state.fault(),
            homing: state.homing(),
            resumed: false,
        }
    }

    /// An accepted `resume` (docs/paper-flaws.md #8): the return to the path starts, and the
    /// supervisor lets go of the robot.
    pub fn resume(&mut self, homing: Homing) {
        self.homing = Some(homing);
        self.fault = None;
        self.resumed = true;
    }

    /// The homing target at t for the path point `path`; the homing ends, and the path is
    /// the target, once it is reached.
    pub fn target(&mut self, t: f64, path: Desired) -> Desired {
        match self.homing.and_then(|h| h.target(t, &path)) {
            Some(target) => target,
            None => {
                self.homing = None;
                path
            }
        }
    }

    /// The supervisor's fault after this sample's inputs: a new input fault holds the robot;
    /// a stop held by the supervisor is left only when the inputs are sane again, ‖e‖ ≤ b and
    /// the stop is not `damping` a real overspeed (the leg is at rest first). True when the
    /// fault was cleared.
    pub fn supervise(
        &mut self,
        input_fault: Option<Fault>,
        e_norm: f64,
        b: f64,
        damping: bool,
    ) -> bool {
        match (self.fault, input_fault) {
            (None, Some(f)) => self.fault = Some(f),
            (Some(_), None) if e_norm <= b && !damping => {
                self.fault = None;
                return true;
            }
            (Some(_), Some(f)) => self.fault = Some(f),
            _ => {}
        }
        false
    }
}

/// Why the mode factors are what they are, for the switch's reason.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Why {
    pub e_norm: f64,
    pub a: f64,
    pub alpha: f64,
    /// the target α of Eq 10 was moving towards
    pub alpha_target: f64,
    pub r_par: f64,
}

/// The next state and what the master must learn of it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Transition {
    pub state: StopState,
    /// the mode switched, and why
    pub switch: Option<Reason>,
    /// a fault that took hold without a switch of mode (the robot was stopped already)
    pub new_fault: Option<Fault>,
}

/// The transition into `mode` after the sample `now` (the next sample's [`Previous`]), the stop's
/// braking `braking` (when `mode` is a stop) and the stop's `latch`.
// Inlined always into the step, its one caller: built in place, the next state is not
// returned through memory and copied again (48 instructions a sample).
#[inline(always)]
pub fn transition(
    before: &StopState,
    mode: Mode,
    latch: &Latch,
    braking: Braking,
    now: Previous,
    why: &Why,
) -> Transition {
    let was = before.mode();
    let switch = if mode == was {
        None
    } else if mode == Mode::SafetyStop {
        Some(match latch.fault {
            Some(f) => Reason::Supervisor(f),
            None => Reason::ErrorAtLeastA {
                e_norm: why.e_norm,
                a: why.a,
            },
        })
    } else if was == Mode::SafetyStop && (latch.homing.is_some() || latch.resumed) {
        Some(Reason::Resume)
    } else if was == Mode::SafetyStop {
        Some(Reason::ErrorBelowA {
            e_norm: why.e_norm,
            a: why.a,
        })
    } else {
        Some(Reason::Alpha {
            alpha: why.alpha,
            target: why.alpha_target,
            r_par: why.r_par,
        })
    };
    // A fault that arrives while the robot is stopped already (Eq 8, or another fault)
    // switches no mode, but the master must still learn that the supervisor holds it now.
    let new_fault = latch.fault.filter(|f| {
        let new = before.fault().is_none_or(|b| !b.same_kind(f));
        new && mode == was
    });
    let state = match mode {
        Mode::SafetyStop => StopState::Stopped {
            braking,
            fault: latch.fault,
            homing: latch.homing,
        },
        Mode::RobotDominant | Mode::PatientDominant => StopState::Running {
            lead: if mode == Mode::RobotDominant {
                Lead::Robot
            } else {
                Lead::Patient
            },
            prev: now,
            homing: latch.homing,
        },
    };
    Transition {
        state,
        switch,
        new_fault,
    }
}

#[cfg(test)]
mod tests {
    use super::super::params::Params;
    use super::*;

    const TB: f64 = 0.5;

    fn brake() -> Brake {
        Brake {
            t_stop: 2.0,
            dq_stop: Vector2::new(0.4, -0.8),
        }
    }

    /// ρ = cos²: q̇_ref is the speed at the stop at its start, half of it midway, and 0 from
    /// T_brake on; q̈_ref is 0 at both ends and −q̇_stop·π/(2·T_brake) midway.
    #[test]
    fn the_brake_falls_along_cos2_over_t_brake() {
        let b = brake();
        assert_eq!(b.reference(b.t_stop, TB), (b.dq_stop, Vector2::zeros()));
        let (v, a) = b.reference(b.t_stop + TB / 2.0, TB);
        assert!((v - b.dq_stop / 2.0).norm() < 1e-15);
        assert!((a + b.dq_stop * (PI / (2.0 * TB))).norm() < 1e-12);
        // a quarter in: cos²(π/8)
        let (v, _) = b.reference(b.t_stop + TB / 4.0, TB);
        let rho = libm::cos(PI / 8.0).powi(2);
        assert!((v - b.dq_stop * rho).norm() < 1e-15);
        let zero = (Vector2::zeros(), Vector2::zeros());
        assert_eq!(b.reference(b.t_stop + TB, TB), zero);
        assert_eq!(b.reference(b.t_stop + 3.0, TB), zero);
        // just before the end it is almost stopped, and never reverses
        let (v, _) = b.reference(b.t_stop + TB - 1e-6, TB);
        assert!(v.norm() < 1e-10 && v[0] >= 0.0 && v[1] <= 0.0);
        // no brake time: stopped at once
        assert_eq!(b.reference(b.t_stop, 0.0), zero);
    }

    /// The brake's travel is the integral of its reference speed, and its end value the whole
    /// travel, T_brake·q̇_stop/2 (the hold's posture is the anchor plus that travel).
    #[test]
    fn the_brakes_displacement_integrates_its_reference() {
        let b = brake();
        let h = 1e-5;
        let mut sum = Vector2::zeros();
        let mut t = b.t_stop;
        while t < b.t_stop + 0.3 {
            // midpoint rule
            sum += b.reference(t + h / 2.0, TB).0 * h;
            t += h;
        }
        assert!((b.displacement(t, TB) - sum).norm() < 1e-9);
        assert_eq!(b.displacement(b.t_stop, TB), Vector2::zeros());
        let end = b.dq_stop * (TB / 2.0);
        assert!((b.displacement(b.t_stop + TB - 1e-12, TB) - end).norm() < 1e-9);
        assert_eq!(b.displacement(b.t_stop + 7.0, TB), end);
    }

    /// The hold pulls towards anchor + travel with Λ, on top of the brake's speed.
    #[test]
    fn the_hold_pulls_towards_the_anchored_posture() {
        let p = Params::default();
        let b = brake();
        let anchor = Vector2::new(0.5, -1.0);
        let t = b.t_stop + 2.0 * p.t_brake; // brake over
        let q = anchor + b.dq_stop * (p.t_brake / 2.0) + Vector2::new(0.01, 0.0);
        let dq = Vector2::new(0.0, 0.02);
        let (v, a) = b.hold(&anchor, t, &q, &dq, p.hold_lambda, p.t_brake);
        assert!((v - Vector2::new(-0.01 * p.hold_lambda, 0.0)).norm() < 1e-12);
        assert!((a - Vector2::new(0.0, -0.02 * p.hold_lambda)).norm() < 1e-12);
    }

    fn running() -> StopState {
        StopState::Running {
            lead: Lead::Robot,
            prev: Previous {
                t: 1.0,
                dq_ref: Vector2::zeros(),
                dq_d: Vector2::zeros(),
            },
            homing: None,
        }
    }

    fn stopped(fault: Option<Fault>) -> StopState {
        StopState::Stopped {
            braking: Braking::Open(brake()),
            fault,
            homing: None,
        }
    }

    const FORCE: Fault = Fault::Force {
        value: 150.0,
        limit: 100.0,
    };

    const WHY: Why = Why {
        e_norm: 0.3,
        a: 0.26,
        alpha: 0.49,
        alpha_target: 0.2,
        r_par: -0.2,
    };

    fn latch(fault: Option<Fault>, homing: Option<Homing>) -> Latch {
        Latch {
            fault,
            homing,
            resumed: false,
        }
    }

    fn go(before: &StopState, mode: Mode, l: &Latch) -> Transition {
        let braking = if mode == Mode::SafetyStop {
            Braking::Open(brake())
        } else {
            Braking::NotStarted
        };
        let now = Previous {
            t: 3.0,
            dq_ref: Vector2::new(0.1, 0.2),
            dq_d: Vector2::new(0.3, 0.4),
        };
        transition(before, mode, l, braking, now, &WHY)
    }

    #[test]
    fn each_switch_has_its_reason() {
        let none = latch(None, None);
        // into a stop: the supervisor's fault, else Eq 8
        let t = go(&running(), Mode::SafetyStop, &latch(Some(FORCE), None));
        assert_eq!(t.switch, Some(Reason::Supervisor(FORCE)));
        assert_eq!(t.new_fault, None, "the switch says it");
        assert_eq!(t.state.fault(), Some(FORCE));
        let t = go(&running(), Mode::SafetyStop, &none);
        let eq8 = Reason::ErrorAtLeastA {
            e_norm: 0.3,
            a: 0.26,
        };
        assert_eq!(t.switch, Some(eq8));
        assert_eq!(t.state, stopped(None));
        // out of a stop: resume's homing, else Eq 8
        let h = Homing::start(2.0, &Vector2::zeros(), &Vector2::new(0.1, 0.0), 0.3);
        let t = go(&stopped(None), Mode::RobotDominant, &latch(None, Some(h)));
        assert_eq!(t.switch, Some(Reason::Resume));
        assert_eq!(t.state.homing(), Some(h), "the homing runs on");
        let resumed = Latch {
            resumed: true,
            ..none
        };
        let t = go(&stopped(None), Mode::RobotDominant, &resumed);
        assert_eq!(t.switch, Some(Reason::Resume));
        let t = go(&stopped(None), Mode::PatientDominant, &none);
        let eq8 = Reason::ErrorBelowA {
            e_norm: 0.3,
            a: 0.26,
        };
        assert_eq!(t.switch, Some(eq8));
        // between the moving modes: α
        let t = go(&running(), Mode::PatientDominant, &none);
        let alpha = Reason::Alpha {
            alpha: 0.49,
            target: 0.2,
            r_par: -0.2,
        };
        assert_eq!(t.switch, Some(alpha));
        assert_eq!(
            t.state,
            StopState::Running {
                lead: Lead::Patient,
                prev: Previous {
                    t: 3.0,
                    dq_ref: Vector2::new(0.1, 0.2),
                    dq_d: Vector2::new(0.3, 0.4),
                },
                homing: None,
            }
        );
        // no switch
        assert_eq!(go(&running(), Mode::RobotDominant, &none).switch, None);
        assert_eq!(go(&stopped(None), Mode::SafetyStop, &none).switch, None);
    }

    /// A fault that comes while stopped switches nothing but is reported once per kind.
    #[test]
    fn a_fault_in_a_stop_is_reported_without_a_switch() {
        let t = go(&stopped(None), Mode::SafetyStop, &latch(Some(FORCE), None));
        assert_eq!((t.switch, t.new_fault), (None, Some(FORCE)));
        let again = Fault::Force {
            value: 170.0,
            limit: 100.0,
        };
        let t = go(
            &stopped(Some(FORCE)),
            Mode::SafetyStop,
            &latch(Some(again), None),
        );
        assert_eq!(t.new_fault, None, "the same kind of fault");
        let speed = Fault::Speed {
            joint: 0,
            value: 4.0,
            limit: 3.0,
            believed: false,
        };
        let t = go(
            &stopped(Some(FORCE)),
            Mode::SafetyStop,
            &latch(Some(speed), None),
        );
        assert_eq!(t.new_fault, Some(speed));
        assert_eq!(t.state.fault(), Some(speed));
    }

    #[test]
    fn the_supervisors_fault_needs_sane_inputs_and_e_within_b_to_clear() {
        let b = 0.17;
        let mut l = latch(None, None);
        assert!(!l.supervise(Some(FORCE), 0.0, b, false));
        assert_eq!(l.fault, Some(FORCE));
        assert!(!l.supervise(None, b + 1e-9, b, false), "‖e‖ > b holds it");
        assert!(!l.supervise(None, 0.0, b, true), "a damping stop holds it");
        assert_eq!(l.fault, Some(FORCE));
        let speed = Fault::Speed {
            joint: 1,
            value: 4.0,
            limit: 3.0,
            believed: false,
        };
        assert!(
            !l.supervise(Some(speed), 0.0, b, false),
            "the latest fault holds it"
        );
        assert_eq!(l.fault, Some(speed));
        assert!(l.supervise(None, b, b, false));
        assert_eq!(l.fault, None);
    }

    #[test]
    fn a_homing_ends_on_the_path() {
        let path = Desired {
            q: Vector2::new(0.5, -1.0),
            dq: Vector2::new(0.1, 0.0),
            ddq: Vector2::zeros(),
        };
        let q = Vector2::new(0.6, -1.0);
        let mut l = latch(Some(FORCE), None);
        l.resume(Homing::start(1.0, &q, &path.q, 0.3));
        assert_eq!(l.fault, None, "resume lets go of the robot");
        assert!(l.resumed);
        assert_eq!(l.target(1.0, path).q, q, "the homing starts at the leg");
        assert!(l.homing.is_some());
        assert_eq!(l.target(100.0, path), path);
        assert_eq!(l.homing, None, "ended once the path is reached");
    }

    #[test]
    fn the_state_says_its_mode_brake_and_previous_sample() {
        assert_eq!(StopState::START.mode(), Mode::SafetyStop);
        assert_eq!(StopState::START.braking(), Braking::NotStarted);
        let fresh = StopState::START.brake_at(4.0, Vector2::new(0.1, 0.0));
        assert_eq!(fresh.t_stop, 4.0);
        assert_eq!(stopped(None).brake_at(4.0, Vector2::zeros()), brake());
        assert_eq!(running().brake_at(4.0, Vector2::zeros()).t_stop, 4.0);
        assert_eq!(running().mode(), Mode::RobotDominant);
        assert_eq!(
            running().prev().map(|b| (b.t, b.dq_ref)),
            Some((1.0, Vector2::zeros()))
        );
        assert_eq!(stopped(None).prev(), None);
    }
}
