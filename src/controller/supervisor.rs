//! The safety supervisor (beyond the paper): every sample, before the command leaves,
//! anything the controller cannot trust — a non-finite input, a joint outside its range, a
//! speed or interaction force beyond its limit, a torque demand beyond saturation — ends in
//! safety-stop at once. A supervisor stop is left only when the inputs are sane again and
//! ‖e‖ ≤ b (hysteresis: a stop is not left at the edge that caused it).
//!
//! [`supervise`] is the first stage of a step: the inputs checked and made into the sample the
//! law computes with.

use super::params::Params;
use super::sample::{Sample, INPUT_NAMES};
use super::stop::StopState;
use nalgebra::Vector2;
use serde::{Deserialize, Serialize};
use std::fmt;

/// What the supervisor could not trust.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub enum Fault {
    /// index into `INPUT_NAMES`
    NonFinite {
        input: usize,
    },
    /// `believed`: the angles and speeds agree with each other (see [`agree`]), so the leg
    /// really is there
    JointRange {
        joint: usize,
        value: f64,
        min: f64,
        max: f64,
        believed: bool,
    },
    /// `believed`: the angles moved as fast as the speeds say: a real overspeed, not a faulty
    /// speed sensor
    Speed {
        joint: usize,
        value: f64,
        limit: f64,
        believed: bool,
    },
    Force {
        value: f64,
        limit: f64,
    },
    Torque {
        joint: usize,
        value: f64,
        limit: f64,
    },
}

impl Fault {
    /// The fault puts the measured posture in doubt (q or q̇ non-finite, or beyond its limit
    /// in readings that disagree with each other), so a hold must not anchor on it; a force
    /// or torque fault, and an angle or speed beyond its limit that the readings agree on,
    /// leave the posture trusted.
    pub fn posture_untrusted(&self) -> bool {
        match *self {
            Fault::NonFinite { input } => input < 4,
            Fault::JointRange { believed, .. } | Fault::Speed { believed, .. } => !believed,
            Fault::Force { .. } | Fault::Torque { .. } => false,
        }
    }

    /// Mark an angle or speed fault as believed (the readings agree) or not; other faults are
    /// as they are.
    pub fn believe(&mut self, agree: bool) {
        if let Fault::JointRange { believed, .. } | Fault::Speed { believed, .. } = self {
            *believed = agree;
        }
    }

    /// The same check on the same joint or input, whatever the values.
    pub fn same_kind(&self, other: &Fault) -> bool {
        match (self, other) {
            (Fault::NonFinite { input: a }, Fault::NonFinite { input: b }) => a == b,
            (Fault::JointRange { joint: a, .. }, Fault::JointRange { joint: b, .. })
            | (Fault::Speed { joint: a, .. }, Fault::Speed { joint: b, .. })
            | (Fault::Torque { joint: a, .. }, Fault::Torque { joint: b, .. }) => a == b,
            (Fault::Force { .. }, Fault::Force { .. }) => true,
            _ => false,
        }
    }
}

impl fmt::Display for Fault {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match *self {
            // A fault read back from an FMU state is as good as its bytes: an index out of
            // range must not turn the formatting of a log line into a panic.
            Fault::NonFinite { input } => match INPUT_NAMES.get(input) {
                Some(name) => write!(f, "input {name} is not a finite number"),
                None => write!(f, "input {input} is not a finite number"),
            },
            Fault::JointRange {
                joint,
                value,
                min,
                max,
                believed,
            } => write!(
                f,
                "q{} = {value:.4} rad outside the joint range [{min:.4}, {max:.4}] rad{}",
                joint + 1,
                if believed {
                    " (the readings agree: the leg is held where it is)"
                } else {
                    " (the readings disagree: not trusted)"
                }
            ),
            Fault::Speed {
                joint,
                value,
                limit,
                believed,
            } => write!(
                f,
                "|dq{}| = {:.4} rad/s exceeds dq_max = {limit} rad/s{}",
                joint + 1,
                value.abs(),
                if believed {
                    " (the angles move as fast: a real overspeed, braking to rest as hard as tau_max allows)"
                } else {
                    " (the angles do not move so: not trusted)"
                }
            ),
            Fault::Force { value, limit } => {
                write!(f, "|Fh| = {value:.2} N exceeds Fh_max = {limit} N")
            }
            Fault::Torque {
                joint,
                value,
                limit,
            } => write!(
                f,
                "demanded |tau{}| = {:.2} N.m exceeds tau_max = {limit} N.m",
                joint + 1,
                value.abs()
            ),
        }
    }
}

/// Check the inputs against the limits; the first fault found is reported.
pub fn check_inputs(x: &Sample, p: &Params) -> Option<Fault> {
    let values = [x.q[0], x.q[1], x.dq[0], x.dq[1], x.fh[0], x.fh[1]];
    if let Some(i) = values.iter().position(|v| !v.is_finite()) {
        return Some(Fault::NonFinite { input: i });
    }
    for j in 0..2 {
        if x.q[j] < p.q_min[j] || x.q[j] > p.q_max[j] {
            return Some(Fault::JointRange {
                joint: j,
                value: x.q[j],
                min: p.q_min[j],
                max: p.q_max[j],
                believed: false,
            });
        }
    }
    for j in 0..2 {
        if x.dq[j].abs() > p.dq_max {
            return Some(Fault::Speed {
                joint: j,
                value: x.dq[j],
                limit: p.dq_max,
                believed: false,
            });
        }
    }
    let f = x.fh.norm();
    if f > p.fh_max {
        return Some(Fault::Force {
            value: f,
            limit: p.fh_max,
        });
    }
    None
}

/// The readings of a sample agree with those of the sample before, `prev` = (t, sample): each
/// angle moved by what its speeds, averaged over the interval, say (within 1 mrad plus a
/// quarter of that travel, which sensor noise, a speed filter's lag and the change of speed
/// within one step stay inside). A glitch of either the angle or the speed breaks it; a leg
/// that really moves keeps it, however fast, and under any delay that both readings share.
pub fn agree(prev: &(f64, Sample), t: f64, x: &Sample) -> bool {
    let (t0, before) = prev;
    let h = t - t0;
    let finite = |s: &Sample| s.q.iter().chain(s.dq.iter()).all(|v| v.is_finite());
    // (an infinite speed would make the tolerance infinite too)
    if !(h > 0.0 && h.is_finite() && finite(before) && finite(x)) {
        return false;
    }
    (0..2).all(|j| {
        let travel = h * (before.dq[j] + x.dq[j]) / 2.0;
        let moved = x.q[j] - before.q[j];
        (moved - travel).abs() <= AGREE_ABS + 0.25 * travel.abs()
    })
}

/// The absolute part of [`agree`]'s tolerance, rad.
pub const AGREE_ABS: f64 = 1e-3;

/// The first joint whose torque demand exceeds the saturation limit.
pub fn check_torque(tau: &Vector2<f64>, p: &Params) -> Option<Fault> {
    (0..2)
        .find(|&j| tau[j].abs() > p.tau_max || !tau[j].is_finite())
        .map(|j| Fault::Torque {
            joint: j,
            value: tau[j],
            limit: p.tau_max,
        })
}

/// A sample the law can compute with: non-finite angles and speeds are replaced by the last
/// trusted ones, a non-finite force by zero (nothing to neutralise that can be known).
pub fn sanitize(x: &Sample, last_trusted: &Sample) -> Sample {
    let pick = |v: f64, last: f64| if v.is_finite() { v } else { last };
    let mut out = *x;
    for j in 0..2 {
        out.q[j] = pick(x.q[j], last_trusted.q[j]);
        out.dq[j] = pick(x.dq[j], last_trusted.dq[j]);
        out.fh[j] = pick(x.fh[j], 0.0);
    }
    out
}

/// The sample of one step, as the law may use it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Supervised {
    /// the inputs, sanitised; an untrusted posture replaced by the brake's estimate
    pub x: Sample,
    /// what the supervisor could not trust in the inputs, if anything
    pub fault: Option<Fault>,
    /// the measured posture can be trusted this sample
    pub posture_trusted: bool,
    /// the speed a stop brakes from: the measured one when it can be trusted, else the last
    /// trusted one, within ±dq_max (a glitch must not become a braking reference)
    pub brake_from: Vector2<f64>,
    /// a real overspeed: a speed beyond dq_max in readings that agree with the angles' motion
    pub overspeed: bool,
    /// this sample as the next one needs it
    pub before: Before,
}

/// The inputs of a sample as the next one needs them: their time, the readings, and whether
/// its posture was believed (no fault on the angles or speeds, or one whose readings agreed).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Before {
    pub t: f64,
    pub x: Sample,
    pub believed: bool,
}

/// Check the inputs before anything uses them, and make them a sample the law can use.
/// `last_trusted` is the last sample without a fault, `before` the sample before this one,
/// `stop` the state before this sample.
// Inlined always into the step, its one caller: the supervised sample is built in place
// rather than returned through memory (32 instructions a sample).
#[inline(always)]
pub fn supervise(
    t: f64,
    input: &Sample,
    last_trusted: &Sample,
    before: Option<&Before>,
    stop: &StopState,
    p: &Params,
) -> Supervised {
    let mut fault = check_inputs(input, p);
    let Some(found) = &mut fault else {
        // The common case, said directly, without the general path's checks that cannot
        // fire (it gives the same, bit for bit): every input finite and within its limit, so
        // the sanitised sample is the input, the posture is trusted, no speed exceeds dq_max
        // (no overspeed, whatever `agree` says, and nothing for the clamp of `brake_from` to
        // change) and the force is kept.
        return Supervised {
            x: *input,
            fault: None,
            posture_trusted: true,
            brake_from: input.dq,
            overspeed: false,
            before: Before {
                t,
                x: *input,
                believed: true,
            },
        };
    };
    // An angle or a speed beyond its limit is believed when the readings agree with those of
    // a sample that was believed itself: the leg really is there, or really moves that fast
    // (docs/paper-flaws.md). A chain of belief starts only from a sample without a fault, so
    // an angle stuck beyond its limit after a glitch is never believed, however still the
    // leg then is.
    let agree = before.is_some_and(|b| b.believed && agree(&(b.t, b.x), t, input));
    found.believe(agree);
    let overspeed = agree && input.dq.iter().any(|v| v.abs() > p.dq_max);
    let posture_trusted = fault.is_none_or(|f| !f.posture_untrusted());
    let mut x = sanitize(input, last_trusted);
    // A force beyond F_h,max cannot be trusted either: a stop does not neutralise it (if the
    // reading is wrong, neutralising it would push the leg; if it is right, the push is what
    // the observer then finds unexplained, and a supervisor stop cancels that, as much as the
    // leg really feels). Every stage takes the force as unknown, as a non-finite one.
    if matches!(fault, Some(Fault::Force { .. })) {
        x.fh = Vector2::zeros();
    }
    if !posture_trusted {
        // Where the leg is cannot be trusted: the law takes it to be where the stop's brake
        // has taken it from the last trusted posture, and damps it towards the brake's
        // speed with the measured speeds while those are sane (open loop when they are
        // not), until a trusted reading comes (docs/paper-flaws.md).
        let from = last_trusted.dq.map(|v| v.clamp(-p.dq_max, p.dq_max));
        let brake = stop.brake_at(t, from);
        x.q = last_trusted.q + brake.displacement(t, p.t_brake);
        let speeds_sane = input
            .dq
            .iter()
            .all(|v| v.is_finite() && v.abs() <= p.dq_max);
        if !speeds_sane {
            x.dq = brake.reference(t, p.t_brake).0;
        }
    }
    // A believed angle or speed fault reads the leg as it is: the brake starts from its speed.
    let believed = matches!(
        fault,
        Some(Fault::JointRange { believed: true, .. } | Fault::Speed { believed: true, .. })
    );
    let brake_from = if fault.is_some() && !believed {
        last_trusted.dq
    } else {
        x.dq
    }
    .map(|v| v.clamp(-p.dq_max, p.dq_max));
    Supervised {
        x,
        fault,
        posture_trusted,
        brake_from,
        overspeed,
        before: Before {
            t,
            x: *input,
            believed: posture_trusted,
        },
    }
}

#[cfg(test)]
mod tests {
    use super::super::stop::{Brake, Braking};
    use super::*;

    fn sane() -> Sample {
        Sample {
            q: Vector2::new(0.6, -1.1),
            dq: Vector2::new(0.1, -0.1),
            fh: Vector2::new(3.0, -2.0),
            resume: false,
        }
    }

    #[test]
    fn sane_inputs_pass() {
        assert_eq!(check_inputs(&sane(), &Params::default()), None);
    }

    #[test]
    fn each_limit_is_caught() {
        let p = Params::default();
        let mut x = sane();
        x.fh[1] = f64::NAN;
        assert_eq!(check_inputs(&x, &p), Some(Fault::NonFinite { input: 5 }));
        assert!(check_inputs(&x, &p).unwrap().to_string().contains("Fh_y"));
        let mut x = sane();
        x.q[1] = 0.1;
        assert!(matches!(
            check_inputs(&x, &p),
            Some(Fault::JointRange { joint: 1, .. })
        ));
        let mut x = sane();
        x.dq[0] = -3.5;
        assert!(matches!(
            check_inputs(&x, &p),
            Some(Fault::Speed { joint: 0, .. })
        ));
        let mut x = sane();
        x.fh = Vector2::new(120.0, 120.0);
        assert!(matches!(check_inputs(&x, &p), Some(Fault::Force { .. })));
        assert!(matches!(
            check_torque(&Vector2::new(10.0, -250.0), &p),
            Some(Fault::Torque { joint: 1, .. })
        ));
        assert_eq!(check_torque(&Vector2::new(199.0, -199.0), &p), None);
    }

    /// Readings agree when the angles moved by what the speeds say; a glitch of the angle or
    /// of the speed, or a non-finite reading, does not.
    #[test]
    fn readings_agree_when_the_angles_move_as_the_speeds_say() {
        let before = (1.0, sane());
        let h = 1e-3;
        let mut x = sane();
        x.dq = Vector2::new(4.0, -5.0);
        x.q += (before.1.dq + x.dq) * (h / 2.0);
        assert!(agree(&before, 1.0 + h, &x), "a real overspeed");
        let mut glitch = x;
        glitch.q = before.1.q;
        assert!(!agree(&before, 1.0 + h, &glitch), "the speed alone jumped");
        let mut jump = sane();
        jump.q[1] += 0.05;
        assert!(!agree(&before, 1.0 + h, &jump), "the angle alone jumped");
        let mut nan = x;
        nan.q[0] = f64::NAN;
        assert!(!agree(&before, 1.0 + h, &nan));
        let mut inf = sane();
        inf.dq[1] = f64::NEG_INFINITY;
        assert!(!agree(&before, 1.0 + h, &inf), "an infinite speed");
        assert!(!agree(&before, 1.0, &x), "no time between them");
        // believing marks only angle and speed faults
        let mut f = check_inputs(&x, &Params::default()).unwrap();
        assert!(f.posture_untrusted());
        f.believe(true);
        assert!(!f.posture_untrusted());
        assert!(f.to_string().contains("real overspeed"), "{f}");
        let mut force = Fault::Force {
            value: 200.0,
            limit: 150.0,
        };
        force.believe(true);
        assert!(matches!(force, Fault::Force { .. }));
    }

    #[test]
    fn a_fault_with_an_index_out_of_range_still_formats() {
        let text = Fault::NonFinite { input: 99 }.to_string();
        assert!(text.contains("input 99"), "{text}");
    }

    #[test]
    fn sanitize_keeps_the_last_trusted_values() {
        let last = sane();
        let mut x = sane();
        x.q[0] = f64::INFINITY;
        x.fh[0] = f64::NAN;
        x.dq[1] = 0.7;
        let s = sanitize(&x, &last);
        assert_eq!(s.q[0], last.q[0]);
        assert_eq!(s.fh[0], 0.0);
        assert_eq!(s.dq[1], 0.7);
    }

    fn last() -> Sample {
        Sample {
            q: Vector2::new(0.6, -1.1),
            dq: Vector2::new(0.3, -0.2),
            fh: Vector2::zeros(),
            resume: false,
        }
    }

    fn stopped_at(t_stop: f64) -> StopState {
        StopState::Stopped {
            braking: Braking::Open(Brake {
                t_stop,
                dq_stop: Vector2::new(0.4, -0.4),
            }),
            fault: None,
            homing: None,
        }
    }

    #[test]
    fn sane_inputs_pass_as_they_are() {
        let p = Params::default();
        let mut x = last();
        x.q[0] = 0.7;
        let s = supervise(1.0, &x, &last(), None, &stopped_at(0.0), &p);
        assert_eq!((s.x, s.fault, s.posture_trusted), (x, None, true));
        assert_eq!(s.brake_from, x.dq);
    }

    /// An untrusted posture (both laws): the leg is taken to be where the running stop's brake
    /// has taken it from the last trusted posture; speeds beyond dq_max are the brake's.
    #[test]
    fn an_untrusted_posture_is_the_brakes_estimate() {
        let p = Params::default();
        let mut x = last();
        x.q[1] = f64::NAN;
        x.dq[0] = 2.0 * p.dq_max;
        let stop = stopped_at(1.0);
        let t = 1.0 + p.t_brake / 2.0;
        let s = supervise(t, &x, &last(), None, &stop, &p);
        assert!(!s.posture_trusted);
        assert!(matches!(s.fault, Some(Fault::NonFinite { input: 1 })));
        let brake = stop.braking().brake().unwrap();
        assert_eq!(s.x.q, last().q + brake.displacement(t, p.t_brake));
        assert_eq!(s.x.dq, brake.reference(t, p.t_brake).0);
        assert_eq!(s.brake_from, last().dq, "the last trusted speed");
        // the paper's law too: damping on a speed that cannot be believed, or gravity at an
        // angle that cannot, would put energy into the leg
        let off = Params {
            adapt: false,
            ..Params::default()
        };
        let paper = supervise(t, &x, &last(), None, &stop, &off);
        assert_eq!((paper.x.q, paper.x.dq), (s.x.q, s.x.dq));
    }

    /// A force fault leaves the posture trusted; the speed it brakes from is the last trusted
    /// one, within ±dq_max.
    #[test]
    fn a_force_fault_keeps_the_posture() {
        let p = Params::default();
        let mut x = last();
        x.fh = Vector2::new(p.fh_max * 2.0, 0.0);
        let mut before = last();
        before.dq[0] = 10.0 * p.dq_max;
        let s = supervise(3.0, &x, &before, None, &StopState::START, &p);
        assert!(s.posture_trusted);
        assert!(matches!(s.fault, Some(Fault::Force { .. })));
        assert_eq!(s.x.q, x.q);
        assert_eq!(s.x.fh, Vector2::zeros(), "not neutralised: unknown");
        assert_eq!(s.brake_from, Vector2::new(p.dq_max, before.dq[1]));
    }
}
