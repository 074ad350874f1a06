//! The unified law of Eq 3 at one sample, in a given mode, from the state before the sample:
//!
//!   τ_r = M·q̈_ref + C·q̇_ref + G + α(K·e + D·ė) + L·s + τ_c,
//!   q̇_ref = (1 − β)(q̇_d + α·A·e + (1 − α)·q̇_h),  s = q̇_ref − q̇,  e = q_d − q.

use super::adaptation::{self, Regressor, Theta};
use super::learning::{self, Learned, LearningBuffer, Rates};
use super::loop_gains::Gains;
use super::modes::Mode;
use super::params::Params;
use super::sample::Sample;
use super::stop::{Braking, Previous, StopState};
use super::{assistance, compensation};
use crate::dynamics::Posture;
use nalgebra::{Matrix2, Vector2};

/// The values the law needs at one sample, computed once.
pub(super) struct Frame {
    pub t: f64,
    pub x: Sample,
    pub e: Vector2<f64>,
    pub de: Vector2<f64>,
    pub dq_d: Vector2<f64>,
    /// q̈_d where Eq 3's q̈_ref takes it analytically: a table's spline (and the homing on
    /// it); `None` on Eq 56, whose q̈_ref stays the released backward difference
    pub ddq_d: Option<Vector2<f64>>,
    pub tau_h: Vector2<f64>,
    pub alpha: f64,
    pub beta: f64,
    pub slot: Option<usize>,
    /// the speed a stop brakes from (supervisor.rs)
    pub brake_from: Vector2<f64>,
    /// the measured posture can be trusted this sample
    pub posture_trusted: bool,
    /// a real overspeed (supervisor.rs): the stop damps the leg to rest
    pub overspeed: bool,
    /// the supervisor holds the robot (a fault of the inputs or of the torque)
    pub fault: bool,
    /// a `resume`'s homing leads the leg: learning pauses
    pub homing: bool,
    /// sines and cosines of x.q
    pub pose: Posture,
    /// the hold's gains as the loop's delay allows them (loop_gains.rs)
    pub gains: Gains,
}

/// What the law reads of the controller's state as it was before the sample: borrowed where
/// it is more than a word, so that handing it over copies nothing of size.
pub(super) struct Before<'a> {
    /// moving or stopped, and the stop's brake
    pub stop: &'a StopState,
    /// q̇_h of Eq 20
    pub dq_h: &'a Vector2<f64>,
    /// θ̂, the estimated model
    pub theta: &'a Theta,
    /// Eq 16's memory
    pub buffer: &'a LearningBuffer,
    /// the task cycle j, from 1
    pub cycle: u32,
    /// Eq 16's rates at this cycle
    pub rates: &'a Rates,
    /// η_j of Eq 14
    pub eta: f64,
    /// the last robot-dominant L
    pub l_last: &'a Matrix2<f64>,
    /// the robot has moved since the run began
    pub moved: bool,
    /// the leg's first answer has dated the loop's delay (loop_gains.rs)
    pub answered: bool,
    /// the observer's estimate of the torque the model does not explain
    pub residual: Vector2<f64>,
}

/// The law's result at one sample, before it is committed to the state.
pub(super) struct Law {
    pub tau: Vector2<f64>,
    pub dq_ref: Vector2<f64>,
    pub l: Matrix2<f64>,
    pub learned: Learned,
    pub tau_c: Vector2<f64>,
    pub store: bool,
    /// the stop's brake and hold after this sample (`NotStarted` when the robot moves)
    pub braking: Braking,
    /// Y and s of the reference term, when the law used the estimated model
    pub regressor: Option<(Regressor, Vector2<f64>)>,
}

/// The speed below which a damping stop has brought the leg to rest and hands over to the
/// hold, rad/s (every joint).
pub const AT_REST: f64 = 0.02;

/// q̇_ref and q̈_ref of a stop: the brake, and with `adapt` the hold once it is anchored
/// (stop.rs), with the stop's braking after this sample. A real overspeed damps the leg
/// instead, for both laws, until every joint is slower than [`AT_REST`] or T_brake has
/// passed since the last sample of overspeed; then the stop goes on as one that begins there.
fn stop_reference(
    braking: Braking,
    f: &Frame,
    p: &Params,
) -> (Vector2<f64>, Vector2<f64>, Braking) {
    let x = &f.x;
    let zero = Vector2::zeros();
    if f.overspeed {
        return (zero, zero, Braking::Damping { since: f.t });
    }
    let braking = match braking {
        Braking::Damping { since } => {
            // Readings that cannot be believed mid-brake say nothing of the speed: the brake
            // goes on without them (q̇ taken for q̇_ref, so it commands no feedback) for its time.
            let moving = !f.posture_trusted || x.dq.iter().any(|v| v.abs() > AT_REST);
            if moving && f.t - since < p.t_brake {
                return (zero, zero, braking);
            }
            // slow again: a stop that begins here
            Braking::NotStarted
        }
        other => other,
    };
    let brake = braking.brake().unwrap_or(super::stop::Brake {
        t_stop: f.t,
        dq_stop: f.brake_from,
    });
    if p.adapt {
        let anchor = match braking.anchor() {
            Some(a) => Some(a),
            None if f.posture_trusted => Some(x.q - brake.displacement(f.t, p.t_brake)),
            None => None,
        };
        match anchor {
            Some(anchor) => {
                let (v, a) = brake.hold(&anchor, f.t, &x.q, &x.dq, f.gains.lambda, p.t_brake);
                (v, a, Braking::Held { brake, anchor })
            }
            // not anchored yet: the brake, open loop (x follows it, so s = 0)
            None => {
                let (v, a) = brake.reference(f.t, p.t_brake);
                (v, a, Braking::Open(brake))
            }
        }
    } else {
        let (v, a) = brake.reference(f.t, p.t_brake);
        (v, a, Braking::Open(brake))
    }
}

/// q̇_ref and q̈_ref while the robot moves (Eq 3). `prev` is the sample before, when the
/// robot moved then.
fn path_reference(
    f: &Frame,
    dq_h: &Vector2<f64>,
    prev: Option<Previous>,
    p: &Params,
) -> (Vector2<f64>, Vector2<f64>) {
    let dq_ref = (f.dq_d + p.a_gain * f.e * f.alpha + dq_h * (1.0 - f.alpha)) * (1.0 - f.beta);
    // The difference is taken between samples of this law only: the sample before a
    // stop's end followed the brake, and a stop left mid-brake (a supervisor stop
    // after a one-sample glitch) would turn that jump of reference into hundreds of
    // N·m of M·q̈_ref, and so into a torque fault, sample after sample.
    let ddq_ref = match prev {
        Some(b) if f.t > b.t => {
            let h = f.t - b.t;
            let difference = (dq_ref - b.dq_ref) / h;
            match f.ddq_d {
                // Eq 3 on a table: q̇_ref = (1 − β)(q̇_d + …), and the difference of its
                // (1 − β)·q̇_d is replaced by (1 − β)·q̈_d, the spline's own (the discrete
                // product rule, so α, β, e and q̇_h are still differenced as they were).
                Some(ddq_d) => difference + (ddq_d - (f.dq_d - b.dq_d) / h) * (1.0 - f.beta),
                None => difference,
            }
        }
        _ => Vector2::zeros(),
    };
    // Leaving a stop, the hold lets go at once: the path may lead away from the held
    // posture (homing after `resume` does), and the leg is at rest there, so s ≈ 0 and
    // the change of L is no jolt; β's cos² exit (§5 #3) makes q̇_ref gentle.
    (dq_ref, ddq_ref)
}

/// Eq 3 in the given mode, from the state before this sample (`before`): what the law
/// computes is all in its result, for the step to commit.
// Inlined always into the step, its two callers: what `Before` borrows is then read where it
// is, and the law's result is built in place (as a call of its own, with `Before` to build,
// the step cost 36 instructions more; inlined, 14 fewer than the method it replaces).
#[inline(always)]
pub(super) fn law(before: &Before<'_>, f: &Frame, mode: Mode, p: &Params) -> Law {
    let robot = &p.robot;
    let x = &f.x;

    let (dq_ref, ddq_ref, braking) = if mode == Mode::SafetyStop {
        // a stop that runs on keeps its brake; a new one brakes from this sample
        stop_reference(before.stop.braking(), f, p)
    } else {
        let (v, a) = path_reference(f, before.dq_h, before.stop.prev(), p);
        (v, a, Braking::NotStarted)
    };
    let s = dq_ref - x.dq;

    // M·q̈_ref + C·q̇_ref + G: of the estimated model θ̂ (Y·θ̂), or the nominal robot's
    let (reference, regressor) = if p.adapt {
        let y = Regressor::at(&f.pose, &x.q, &x.dq, &dq_ref, &ddq_ref);
        (y.torque(before.theta), Some((y, s)))
    } else {
        let r =
            robot.mass(&x.q) * ddq_ref + robot.coriolis(&x.q, &x.dq) * dq_ref + robot.gravity(&x.q);
        (r, None)
    };

    // Eq 16, in robot-dominant mode only, and paused while homing
    let stored = before.buffer.get(f.slot);
    let (learned, store) = if mode == Mode::RobotDominant && !f.homing {
        if before.cycle <= 1 {
            (Learned::default(), true)
        } else {
            let ed = if p.d_learning_consistent { f.de } else { f.e };
            (learning::update(&stored, before.rates, &s, &f.e, &ed), true)
        }
    } else {
        (stored, false)
    };

    let impedance = if mode == Mode::SafetyStop {
        Vector2::zeros()
    } else {
        (learned.k * f.e + learned.d * f.de) * f.alpha
    };

    // the hold's own gain in a stop (it holds position, Eq 25's L only damps); Eq 15
    // in robot-dominant mode, else the last robot-dominant L (Eq 22, 24). A damping stop
    // brakes with κ·M̂ (κ·M of the nominal robot for the paper's law): every direction of
    // motion decays at the rate κ, which even a delay not yet seen allows.
    let damping = matches!(braking, Braking::Damping { .. });
    let l = if damping {
        let m = if p.adapt {
            adaptation::mass_at(before.theta, f.pose.c2)
        } else {
            robot.mass(&x.q)
        };
        m * f.gains.damp
    } else if mode == Mode::SafetyStop && p.adapt {
        adaptation::mass_at(before.theta, f.pose.c2) * f.gains.kappa
    } else if mode == Mode::RobotDominant {
        assistance::robot_dominant_gain(before.eta, p, f.gains.l_max)
    } else {
        assistance::held_gain(before.cycle, before.l_last, p)
    };

    // τ_c: learned (Eq 16), the patient's torque compensated (Eq 21–23), or in a stop
    // the patient's torque neutralised (Eq 25)
    let tau_c = match mode {
        Mode::RobotDominant => learned.tau_c,
        Mode::PatientDominant => {
            compensation::compensated(&f.tau_h, &s, p.theta_c, p.s_min) - f.tau_h
        }
        Mode::SafetyStop => -f.tau_h,
    };

    // Patient-dominant mode has no position feedback (α = 0), so any torque the model
    // misses drifts the leg; the observer's estimate of it is cancelled there, faded in
    // and out with α and β (docs/paper-flaws.md). A stop the supervisor holds cancels it
    // too, but for a real overspeed's brake (whose cause the estimate has taken in): when
    // readings fail, robot-dominant mode's learned terms drop out of the command while
    // the hold can trust nothing to catch the model's error, which would speed the leg up.
    // The stop a run starts in holds the leg on the nominal model, which this leg may
    // miss by its whole gravity at once: the hold alone gives way by ΔG/(L·Λ) while the
    // estimate learns ΔG over a second. There, once the leg's first answer has dated the
    // loop's delay and that delay allows the hold its full gain, the observer's estimate
    // is cancelled as well, and the estimate learns from the torque the hold delivers,
    // s − L⁻¹·r (Eq 3 with the cancellation in it), so that what is cancelled passes into
    // θ̂ before the exit. A delay nobody declared and no answer has dated gets no such
    // second loop: the hold alone is what the monitor watches.
    let start_hold = p.adapt
        && !before.moved
        && before.answered
        && matches!(braking, Braking::Held { .. })
        && p.hold_bandwidth > 0.0
        && f.gains.kappa >= p.hold_bandwidth;
    let cancel = if (mode == Mode::SafetyStop && f.fault && !damping) || start_hold {
        1.0
    } else {
        (1.0 - f.alpha) * (1.0 - f.beta)
    };
    let unexplained = if p.adapt {
        before.residual * -cancel
    } else {
        Vector2::zeros()
    };

    let feedback = l * s;
    // A damping stop scales its braking torque as a whole to what τ_max leaves beside the
    // rest of the command, rather than letting the saturation cut each joint on its own:
    // −σ·κ·M̂·q̇ with σ ∈ [0, 1] takes energy out in every case, and a cut of one joint
    // only would turn the torque, and could put energy in.
    let feedback = if damping {
        let rest = reference + impedance + tau_c + unexplained;
        feedback * room(&rest, &feedback, p.tau_max)
    } else {
        feedback
    };
    Law {
        tau: reference + impedance + feedback + tau_c + unexplained,
        dq_ref,
        l,
        learned,
        tau_c,
        store,
        braking,
        regressor: match (regressor, start_hold) {
            (Some((y, s)), true) => {
                let back = l
                    .try_inverse()
                    .map_or(Vector2::zeros(), |li| li * unexplained);
                Some((y, s + back))
            }
            (r, _) => r,
        },
    }
}

/// The largest σ in [0, 1] with |base + σ·u| ≤ limit on every joint (0 where base alone is
/// beyond it).
fn room(base: &Vector2<f64>, u: &Vector2<f64>, limit: f64) -> f64 {
    let mut sigma: f64 = 1.0;
    for j in 0..2 {
        let (b, v) = (base[j], u[j]);
        if b.abs() >= limit || !b.is_finite() {
            return 0.0;
        }
        if (b + v).abs() > limit {
            sigma = sigma.min((limit * v.signum() - b) / v);
        }
    }
    sigma.clamp(0.0, 1.0)
}

/// The command as it leaves: τ within ±τ_max, a non-finite demand as 0. True when the demand
/// had to be cut (the adaptation must not learn from such a sample).
pub(super) fn saturate(tau: &Vector2<f64>, p: &Params) -> (Vector2<f64>, bool) {
    let saturated = tau.iter().any(|v| !v.is_finite() || v.abs() > p.tau_max);
    let out = tau.map(|v| {
        if v.is_finite() {
            v.clamp(-p.tau_max, p.tau_max)
        } else {
            0.0
        }
    });
    (out, saturated)
}

#[cfg(test)]
mod tests {
    use super::super::stop::{Brake, Lead, StopState};
    use super::*;
    use crate::controller::MultiModeController;
    use nalgebra::Matrix2;

    const T: f64 = 12.0;
    const H: f64 = 1e-3;

    fn paper_law() -> Params {
        Params {
            adapt: false,
            ..Params::default()
        }
    }

    fn controller(p: &Params) -> MultiModeController {
        let mut c = MultiModeController::new(*p, 0.0).unwrap();
        c.dq_h = Vector2::new(0.05, -0.02);
        c
    }

    fn frame(alpha: f64, beta: f64) -> Frame {
        let q = Vector2::new(0.6, -1.1);
        Frame {
            t: T,
            x: Sample {
                q,
                dq: Vector2::new(0.1, -0.2),
                fh: Vector2::zeros(),
                resume: false,
            },
            e: Vector2::new(0.02, -0.01),
            de: Vector2::new(-0.03, 0.04),
            dq_d: Vector2::new(0.3, -0.4),
            ddq_d: None,
            tau_h: Vector2::new(1.5, -0.5),
            alpha,
            beta,
            slot: None,
            brake_from: Vector2::new(0.2, -0.1),
            posture_trusted: true,
            overspeed: false,
            fault: false,
            homing: false,
            pose: Posture::new(&q),
            gains: super::super::loop_gains::gains(
                H,
                &Params::default(),
                0.0,
                super::super::loop_gains::Start::NONE,
            ),
        }
    }

    fn close(a: &Vector2<f64>, b: &Vector2<f64>) {
        assert!((a - b).norm() <= 1e-9 * (1.0 + b.norm()), "{a} vs {b}");
    }

    /// Robot-dominant (α = 1, β = 0), cycle 1 (K = D = 0, τ_c = 0): τ = M·q̈_ref + C·q̇_ref + G
    /// + L0·s, with q̇_ref = q̇_d + A·e and q̈_ref the difference to the previous sample's.
    #[test]
    fn eq3_robot_dominant_by_hand() {
        let p = paper_law();
        let mut c = controller(&p);
        let vp = Vector2::new(0.28, -0.41);
        c.stop = StopState::Running {
            lead: Lead::Robot,
            prev: Previous {
                t: T - H,
                dq_ref: vp,
                dq_d: Vector2::zeros(),
            },
            homing: None,
        };
        let f = frame(1.0, 0.0);
        let law = super::law(&c.law_before(), &f, Mode::RobotDominant, &p);
        let r = &p.robot;
        let dq_ref = f.dq_d + p.a_gain * f.e;
        let ddq_ref = (dq_ref - vp) / H;
        let s = dq_ref - f.x.dq;
        let want = r.mass(&f.x.q) * ddq_ref
            + r.coriolis(&f.x.q, &f.x.dq) * dq_ref
            + r.gravity(&f.x.q)
            + p.l0 * (1.0 + c.eta) * s;
        close(&law.dq_ref, &dq_ref);
        close(&law.tau, &want);
        assert_eq!(law.tau_c, Vector2::zeros());
        assert_eq!(law.l, p.l0 * (1.0 + c.eta), "Eq 14");
        assert!(law.store, "robot-dominant mode learns");
        assert_eq!(law.braking, Braking::NotStarted);
        assert!(law.regressor.is_none(), "the paper's law has no estimate");
    }

    /// On a table (Eq 3 with the spline's q̈_d) q̈_ref differs from Eq 56's backward difference
    /// by (1 − β)·(q̈_d − Δq̇_d/h) alone, so the torque by M times that.
    #[test]
    fn eq3_on_a_table_takes_the_splines_acceleration() {
        let p = paper_law();
        let mut c = controller(&p);
        let dq_d_before = Vector2::new(0.29, -0.38);
        c.stop = StopState::Running {
            lead: Lead::Robot,
            prev: Previous {
                t: T - H,
                dq_ref: Vector2::new(0.28, -0.41),
                dq_d: dq_d_before,
            },
            homing: None,
        };
        let beta = 0.25;
        let eq56 = frame(1.0, beta);
        let ddq_d = Vector2::new(-1.5, 2.5);
        let table = Frame {
            ddq_d: Some(ddq_d),
            ..frame(1.0, beta)
        };
        let a = super::law(&c.law_before(), &eq56, Mode::RobotDominant, &p);
        let b = super::law(&c.law_before(), &table, Mode::RobotDominant, &p);
        close(&a.dq_ref, &b.dq_ref);
        let shift = (ddq_d - (eq56.dq_d - dq_d_before) / H) * (1.0 - beta);
        close(&(b.tau - a.tau), &(p.robot.mass(&eq56.x.q) * shift));
        assert!(shift.norm() > 1.0, "the test tells the two apart");
    }

    /// Patient-dominant (α = 0, β = 0.3): q̇_ref = 0.7·(q̇_d + q̇_h), no impedance, L0 (cycle 1),
    /// τ_c of Eq 21–23 less τ_h, nothing learned.
    #[test]
    fn eq3_patient_dominant_by_hand() {
        let p = paper_law();
        let mut c = controller(&p);
        let vp = Vector2::new(0.2, -0.3);
        c.stop = StopState::Running {
            lead: Lead::Patient,
            prev: Previous {
                t: T - H,
                dq_ref: vp,
                dq_d: Vector2::zeros(),
            },
            homing: None,
        };
        let f = frame(0.0, 0.3);
        let law = super::law(&c.law_before(), &f, Mode::PatientDominant, &p);
        let r = &p.robot;
        let dq_ref = (f.dq_d + c.dq_h) * 0.7;
        let ddq_ref = (dq_ref - vp) / H;
        let s = dq_ref - f.x.dq;
        let tau_c = compensation::compensated(&f.tau_h, &s, p.theta_c, p.s_min) - f.tau_h;
        let want = r.mass(&f.x.q) * ddq_ref
            + r.coriolis(&f.x.q, &f.x.dq) * dq_ref
            + r.gravity(&f.x.q)
            + p.l0 * s
            + tau_c;
        close(&law.dq_ref, &dq_ref);
        close(&law.tau_c, &tau_c);
        close(&law.tau, &want);
        assert!(!law.store);
    }

    /// Safety-stop (β = 1) on its first sample: the brake starts at the speed it brakes from,
    /// with q̈_ref = 0 (ρ̇(0) = 0), and τ_c = −τ_h neutralises the patient.
    #[test]
    fn eq3_safety_stop_by_hand() {
        let p = paper_law();
        let c = controller(&p);
        let f = frame(0.0, 1.0);
        let law = super::law(&c.law_before(), &f, Mode::SafetyStop, &p);
        let r = &p.robot;
        let dq_ref = f.brake_from;
        let s = dq_ref - f.x.dq;
        let want = r.coriolis(&f.x.q, &f.x.dq) * dq_ref + r.gravity(&f.x.q) + p.l0 * s - f.tau_h;
        close(&law.dq_ref, &dq_ref);
        close(&law.tau, &want);
        assert_eq!(law.tau_c, -f.tau_h);
        let brake = Brake {
            t_stop: T,
            dq_stop: f.brake_from,
        };
        assert_eq!(
            law.braking,
            Braking::Open(brake),
            "a new brake from this sample"
        );

        // Midway through the brake: q̇_ref = q̇_stop/2, q̈_ref = −q̇_stop·π/(2·T_brake).
        let mut c = controller(&p);
        let dq_stop = Vector2::new(0.4, -0.6);
        let old = Brake {
            t_stop: T - p.t_brake / 2.0,
            dq_stop,
        };
        c.stop = StopState::Stopped {
            braking: Braking::Open(old),
            fault: None,
            homing: None,
        };
        let law = super::law(&c.law_before(), &f, Mode::SafetyStop, &p);
        let dq_ref = dq_stop / 2.0;
        let ddq_ref = -dq_stop * (std::f64::consts::PI / (2.0 * p.t_brake));
        let s = dq_ref - f.x.dq;
        let want = r.mass(&f.x.q) * ddq_ref
            + r.coriolis(&f.x.q, &f.x.dq) * dq_ref
            + r.gravity(&f.x.q)
            + p.l0 * s
            - f.tau_h;
        close(&law.dq_ref, &dq_ref);
        close(&law.tau, &want);
        assert_eq!(law.braking, Braking::Open(old), "the running brake is kept");
    }

    /// With adapt, a stop on a trusted posture anchors its hold at once: the anchor is the
    /// posture less the brake's travel, and the hold's own gain replaces L.
    #[test]
    fn a_stop_with_adapt_anchors_its_hold_on_a_trusted_posture() {
        let p = Params::default();
        let c = controller(&p);
        let f = frame(0.0, 1.0);
        let law = super::law(&c.law_before(), &f, Mode::SafetyStop, &p);
        match law.braking {
            Braking::Held { brake, anchor } => {
                assert_eq!(brake.t_stop, T);
                assert_eq!(anchor, f.x.q, "no travel yet at the stop's first sample");
            }
            other => panic!("not anchored: {other:?}"),
        }
        let want = adaptation::mass_at(&c.theta, f.pose.c2) * p.hold_bandwidth;
        assert_eq!(law.l, want);
        // an untrusted posture leaves it open
        let mut f = frame(0.0, 1.0);
        f.posture_trusted = false;
        assert!(matches!(
            super::law(&c.law_before(), &f, Mode::SafetyStop, &p).braking,
            Braking::Open(_)
        ));
    }

    /// Eq 16's update of D: with `d_learning_consistent` it learns from ė (Q_D·s·ėᵀ), without
    /// from e as the paper prints it; with e ≠ ė the two give different D, and K is the same.
    #[test]
    fn d_learning_consistent_learns_from_the_error_rate() {
        let mut p = paper_law();
        let f = frame(1.0, 0.0);
        assert_ne!(f.e, f.de);
        let mut run = |consistent: bool| {
            p.d_learning_consistent = consistent;
            let mut c = controller(&p);
            c.cycle = 2;
            super::law(&c.law_before(), &f, Mode::RobotDominant, &p).learned
        };
        let with = run(true);
        let without = run(false);
        assert_eq!(with.k, without.k);
        assert_ne!(with.d, without.d);
        // by hand, from D(t − T) = 0: D = (I + (1 + γ)·Q_D)⁻¹·Q_D·s·e_dᵀ
        let p = paper_law();
        let c = controller(&p);
        let dq_ref = f.dq_d + p.a_gain * f.e;
        let s = dq_ref - f.x.dq;
        let inv = (Matrix2::identity() + p.q_d * (1.0 + c.gamma))
            .try_inverse()
            .unwrap();
        let d_of = |ed: &Vector2<f64>| inv * (p.q_d * s * ed.transpose());
        assert!((with.d - d_of(&f.de)).norm() < 1e-12);
        assert!((without.d - d_of(&f.e)).norm() < 1e-12);
    }

    /// While homing, robot-dominant mode stores nothing: the return does not enter the
    /// learned profile.
    #[test]
    fn learning_pauses_while_homing() {
        let p = paper_law();
        let mut c = controller(&p);
        c.cycle = 2;
        let mut f = frame(1.0, 0.0);
        let learning = super::law(&c.law_before(), &f, Mode::RobotDominant, &p);
        assert!(learning.store);
        assert_ne!(learning.learned, Learned::default());
        f.homing = true;
        let homing = super::law(&c.law_before(), &f, Mode::RobotDominant, &p);
        assert!(!homing.store);
        assert_eq!(homing.learned, Learned::default(), "the slot's old value");
    }

    /// A damping stop's torque keeps its direction: the largest σ that keeps every joint
    /// within the limit, 1 when it fits, 0 when the rest of the command is beyond it alone.
    #[test]
    fn the_damping_torque_is_scaled_as_a_whole() {
        let base = Vector2::new(150.0, -20.0);
        assert_eq!(room(&base, &Vector2::new(10.0, 10.0), 200.0), 1.0);
        let sigma = room(&base, &Vector2::new(100.0, -50.0), 200.0);
        assert!((sigma - 0.5).abs() < 1e-12, "{sigma}");
        let sigma = room(&base, &Vector2::new(-10.0, -360.0), 200.0);
        assert!((sigma - 0.5).abs() < 1e-12, "{sigma}");
        assert_eq!(
            room(&Vector2::new(250.0, 0.0), &Vector2::new(-1.0, 0.0), 200.0),
            0.0
        );
        assert_eq!(
            room(&Vector2::new(f64::NAN, 0.0), &Vector2::new(1.0, 0.0), 200.0),
            0.0
        );
    }

    #[test]
    fn saturation_clamps_and_zeroes_what_is_not_finite() {
        let p = Params::default();
        let (tau, cut) = saturate(&Vector2::new(p.tau_max + 1.0, -3.0), &p);
        assert_eq!(tau, Vector2::new(p.tau_max, -3.0));
        assert!(cut);
        let (tau, cut) = saturate(&Vector2::new(f64::NAN, -3.0), &p);
        assert_eq!(tau, Vector2::new(0.0, -3.0));
        assert!(cut);
        let (tau, cut) = saturate(&Vector2::new(2.0, -3.0), &p);
        assert_eq!(tau, Vector2::new(2.0, -3.0));
        assert!(!cut);
    }
}
