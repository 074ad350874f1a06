//! Gains that respect the loop's delay (beyond the paper; docs/paper-flaws.md, slow loops).
//!
//! The stop's hold (κ, Λ), the estimation (Γ) and the momentum observer (K_o) are feedback
//! loops closed through the master: the controller samples at the start of a step and holds
//! its torque over it, a Jacobi master applies that torque one step later still, and a
//! sensor may add its own delay. A loop of bandwidth ω with a delay τ keeps a phase margin of
//! π/2 − ω·τ, so a gain that is fine at 1 ms oscillates at 10 ms (κ = 100 1/s with 10 ms of
//! delay leaves no margin at all). Each bandwidth is therefore capped at φ/τ_loop, with
//!
//!   τ_loop = `loop_delay` + 1.5·h
//!
//! (h the communication step: half a step of sample-and-hold, and one more step in case the
//! master is Jacobi, which the controller cannot tell) and φ = [`PHASE_BUDGET`]. Γ scales with
//! the square of the cut: the estimate acts as the hold's integral action, whose bandwidth
//! goes as Γ times the loop gain. At the contract's 1 ms step the caps are far above the
//! defaults, which therefore hold as they are.
//!
//! A delay nobody declared (a sensor's, say) shows as an oscillation that grows:
//! [`Monitor`] watches the sliding variable s for it and cuts the gains further when it sees
//! one (logged), so the loop settles instead of tripping the supervisor.

use super::params::Params;
use nalgebra::Vector2;
use serde::{Deserialize, Serialize};

/// The phase, in radians, that a loop's bandwidth may spend on the loop's delay: it leaves
/// π/2 − 0.5 ≈ 61° of margin to a first-order loop, and about 45° once the hold's position
/// loop and the estimate's integral action take their share.
pub const PHASE_BUDGET: f64 = 0.5;

/// The longest loop delay the monitor will ascribe to the loop, s: a quarter of the longest
/// period it looks at (two [`LONGEST_HALF`]s); the hold's κ is then [`PHASE_BUDGET`]/0.05 =
/// 10 1/s.
pub const MAX_DELAY: f64 = LONGEST_HALF / 2.0;

/// The gains of one sample.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Gains {
    /// κ of the hold's speed loop, L = κ·M̂, 1/s
    pub kappa: f64,
    /// κ of a damping stop (a real overspeed), 1/s: the hold's, within what a loop with
    /// [`UNDECLARED`] more delay than known allows, for a brake must never be what drives the
    /// leg, whatever delay has not shown itself yet
    pub damp: f64,
    /// Λ of the hold's position loop, 1/s
    pub lambda: f64,
    /// the factor on every Γ of the estimation
    pub adapt: f64,
    /// K_o of the momentum observer, 1/s
    pub observer: f64,
    /// the bound on λ_max(L) of Eq 14 (docs/paper-flaws.md #2), N·m·s/rad
    pub l_max: f64,
    /// the factor on the learning rates Q_K, Q_D, Q_τ of Eq 16 (learning.rs): the bound's
    /// own cut, l_max / L_max
    pub learn: f64,
}

/// τ_loop: the loop's delay as the controller knows it at communication step h, with the
/// monitor's estimate `seen` (0: none), s.
pub fn loop_delay(h: f64, p: &Params, seen: f64) -> f64 {
    (p.loop_delay + 1.5 * h).max(seen)
}

/// The delay a run starts out assuming the loop may have beyond what it was told, s.
pub const UNDECLARED: f64 = 0.02;

/// The time over which the gains rise from the start's to those of the loop as known, s.
pub const RAMP: f64 = 2.0;

/// The cut of the hold's gains that a loop delay τ calls for (1: none).
fn hold_cut(tau: f64, p: &Params) -> f64 {
    if p.hold_bandwidth > 0.0 {
        (PHASE_BUDGET / tau / p.hold_bandwidth).min(1.0)
    } else {
        1.0
    }
}

/// The start of a run's extra caution: the gains are those for `delay` with the weight
/// `weight` (1: wholly, 0: not at all), geometrically between them and the loop's own.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Start {
    pub delay: f64,
    pub weight: f64,
}

impl Start {
    /// No extra caution.
    pub const NONE: Start = Start {
        delay: 0.0,
        weight: 0.0,
    };
}

/// The gains at communication step h, with the monitor's estimate of the delay `seen` and
/// the start's caution ([`Monitor::start`]).
pub fn gains(h: f64, p: &Params, seen: f64, start: Start) -> Gains {
    let tau = loop_delay(h, p, seen);
    let cut = if start.weight > 0.0 && start.delay > tau {
        let w = start.weight.min(1.0);
        libm::pow(hold_cut(start.delay, p), w) * libm::pow(hold_cut(tau, p), 1.0 - w)
    } else {
        hold_cut(tau, p)
    };
    let bound = l_max(tau, p);
    let cautious = hold_cut(tau.max(p.loop_delay + UNDECLARED + 1.5 * h), p);
    Gains {
        kappa: p.hold_bandwidth * cut,
        damp: p.hold_bandwidth * cut.min(cautious),
        lambda: p.hold_lambda * cut,
        adapt: cut * cut,
        observer: p.observer_gain.min(PHASE_BUDGET / tau),
        l_max: bound,
        learn: if bound < p.l_max {
            bound / p.l_max
        } else {
            1.0
        },
    }
}

/// The bound on λ_max(L) for a loop delay τ: `L_max` as given up to τ = 3·t_s, and beyond
/// it L_max·3·t_s/τ. L_max's default, λ_min(M)/(2·t_s), lets the paper's speed loop spend
/// (L/M)·τ = 1.5 rad of phase on a delay of 3·t_s (a 2 ms Jacobi step); a longer delay gets
/// the same phase, not more. Never below λ_max(L_0): the paper's own gain stays.
pub fn l_max(tau: f64, p: &Params) -> f64 {
    let reach = 3.0 * p.sample_time;
    let bound = if tau > reach {
        p.l_max * reach / tau
    } else {
        p.l_max
    };
    bound.max(crate::dynamics::max_eigenvalue(&p.l0))
}

/// Watches s for an oscillation that grows, and estimates from its period the delay of the
/// loop that makes it.
///
/// A loop of bandwidth ω_c and delay τ oscillates where the delay has spent a quarter turn of
/// phase, ω·τ = π/2: its period is 4τ, so a quarter of the period is the delay. Each joint's s,
/// smoothed over [`SMOOTH`] seconds against sensor noise and taken about its mean over
/// [`MEAN`] seconds so that slow motion does not count, is cut into half-cycles at its zero
/// crossings. [`HALVES`] half-cycles in a row whose peaks grow (the last one [`GROWTH`] times
/// the first, above [`FLOOR`]) and whose lengths agree within [`REGULAR`] are an oscillation
/// that grows: noise has neither the regular length nor the growth, and a transient (a stop,
/// a push, the exit from a stop) decays.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
pub struct Monitor {
    /// the loop's delay as the oscillations or the leg's first answer have shown it, s (0:
    /// none seen)
    seen: f64,
    joints: [Swing; 2],
    onset: Onset,
}

/// The leg's first answer, at the start of a run. A leg that is not the model starts to move
/// the moment the first command meets it (its gravity is not the model's); its sensors report
/// that motion a loop delay later. The first speeds that rise clearly above noise, three
/// samples in a row, extrapolated back to zero along their line, date the motion's start in
/// the sensors' time: that is the delay, before any feedback has had time to act on it.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
struct Onset {
    /// the watch is over: the delay was found, or the window passed without an answer
    over: bool,
    /// a clear answer came and dated the delay
    found: bool,
    /// the samples above [`ONSET_SPEED`] in a row, (age, ‖q̇‖), and how many
    fit: Fit,
    n: u8,
}

/// A least-squares line through points (x, y), from its sums.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
struct Fit {
    n: f64,
    x: f64,
    y: f64,
    xx: f64,
    xy: f64,
    yy: f64,
}

impl Fit {
    fn add(&mut self, x: f64, y: f64) {
        self.n += 1.0;
        self.x += x;
        self.y += y;
        self.xx += x * x;
        self.xy += x * y;
        self.yy += y * y;
    }

    /// (slope, intercept, RMS of the residuals), once there are three points or more.
    fn line(&self) -> Option<(f64, f64, f64)> {
        if self.n < 3.0 {
            return None;
        }
        let sxx = self.xx - self.x * self.x / self.n;
        let sxy = self.xy - self.x * self.y / self.n;
        let syy = self.yy - self.y * self.y / self.n;
        if sxx.is_nan() || sxx <= 0.0 {
            return None;
        }
        let a = sxy / sxx;
        let b = (self.y - a * self.x) / self.n;
        let residual = ((syy - a * sxy).max(0.0) / (self.n - 2.0)).sqrt();
        Some((a, b, residual))
    }
}

/// A speed the leg's first answer must rise above, rad/s: five times the speed noise of a
/// good encoder's difference.
pub const ONSET_SPEED: f64 = 0.01;
/// How many speeds the first answer's line takes: at least, and at most before it gives up.
pub const ONSET_SAMPLES: (u8, u8) = (4, 20);
/// How well the first answer's line must date the motion's start, s.
pub const ONSET_PRECISION: f64 = 3e-3;
/// How long the start of a run watches for the leg's first answer, s: longer than any delay
/// the gains could be made for without it.
pub const ONSET_WINDOW: f64 = 0.1;

/// One joint's half-cycles.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
struct Swing {
    started: bool,
    smooth: f64,
    mean: f64,
    /// the sign of the half-cycle that runs, its start and its peak |z|
    positive: bool,
    start: f64,
    peak: f64,
    /// the last half-cycles closed: (peak, length), oldest first
    closed: [(f64, f64); HALVES],
    count: u8,
}

/// The time constant of the smoothing against sensor noise, s.
pub const SMOOTH: f64 = 0.002;
/// The time constant of the mean taken out of s, s.
pub const MEAN: f64 = 0.2;
/// How much the third peak must exceed the first.
pub const GROWTH: f64 = 1.25;
/// A peak below this, rad/s, is never an oscillation to act on.
pub const FLOOR: f64 = 0.01;
/// How many half-cycles in a row must grow.
pub const HALVES: usize = 4;
/// The longest over the shortest of the half-cycles.
pub const REGULAR: f64 = 1.5;
/// Half-cycles longer than this, s, are motion, not a loop's oscillation.
pub const LONGEST_HALF: f64 = 0.1;
/// Half-cycles shorter than this, s (or than one step), are noise.
pub const SHORTEST_HALF: f64 = 0.004;

/// What the monitor saw at a sample.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Seen {
    /// the joint (0 hip, 1 knee)
    pub joint: usize,
    /// the peaks of the half-cycles, rad/s
    pub peaks: [f64; HALVES],
    /// the period they show, s
    pub period: f64,
    /// the loop's delay the gains respect from now on, s
    pub delay: f64,
}

impl Monitor {
    /// The loop's delay the oscillations or the leg's first answer have shown, s (0: none).
    pub fn seen(&self) -> f64 {
        self.seen
    }

    /// The leg's first answer was clear enough to date the loop's delay
    /// ([`Monitor::first_answer`]).
    pub fn answered(&self) -> bool {
        self.onset.found
    }

    /// The start's caution `age` seconds into the run at communication step h (see
    /// [`gains`]): until [`ONSET_WINDOW`] has passed without a clear first answer of the leg,
    /// the gains are those for [`UNDECLARED`] more delay than declared; then that caution
    /// falls away over [`RAMP`] seconds, leaving the loop's own gains and the watch of its
    /// oscillations. A clear answer ends the caution at once: the delay it showed becomes
    /// part of the loop's (see [`Monitor::first_answer`]).
    pub fn start(&self, age: f64, h: f64, p: &Params) -> Start {
        if self.onset.found || !age.is_finite() {
            return Start::NONE;
        }
        Start {
            delay: p.loop_delay + UNDECLARED + 1.5 * h,
            weight: (1.0 - (age - ONSET_WINDOW) / RAMP).clamp(0.0, 1.0),
        }
    }

    /// Take the measured speeds of the sample `age` seconds into the run, at communication
    /// step h (see `Onset`); returns the delay it shows once the leg has answered clearly.
    ///
    /// The speeds above [`ONSET_SPEED`] are fitted by a line (least squares, at least
    /// [`ONSET_SAMPLES`].0 of them and at most .1); where it crosses zero is the motion's start
    /// in the sensors' time. The answer is clear when the line dates that start to within
    /// [`ONSET_PRECISION`] (its residuals over its slope); a leg close to the model, or one
    /// whose first motion friction slows, answers too faintly against the sensors' noise to
    /// date anything, and a transient that small needs no caution of its own beyond the
    /// start's.
    pub fn first_answer(&mut self, age: f64, h: f64, dq: &Vector2<f64>) -> Option<f64> {
        let o = &mut self.onset;
        if o.over {
            return None;
        }
        let v = dq.norm();
        if !age.is_finite() || age >= ONSET_WINDOW {
            o.over = true;
            return None;
        }
        if v.is_nan() || v <= ONSET_SPEED {
            o.n = 0;
            o.fit = Fit::default();
            return None;
        }
        o.fit.add(age, v);
        o.n = o.n.saturating_add(1);
        let (lo, hi) = ONSET_SAMPLES;
        if o.n < lo {
            return None;
        }
        let dated = o.fit.line().and_then(|(a, b, spread)| {
            let start = -b / a;
            (a > 0.0 && spread / a <= ONSET_PRECISION).then_some(start)
        });
        let Some(start) = dated else {
            if o.n >= hi {
                o.over = true;
            }
            return None;
        };
        o.over = true;
        o.found = true;
        // the sensors' delay, and the loop's own half step of sample-and-hold and one step of
        // a Jacobi master on top
        // (the line's start, late by its own uncertainty rather than early)
        let delay = (start.clamp(0.0, age) + ONSET_PRECISION + 1.5 * h).min(MAX_DELAY);
        self.seen = self.seen.max(delay);
        Some(delay)
    }

    /// Take s of the sample at t, h after the last, when the loop's delay as known so far is
    /// `known` (s); returns what it saw when an oscillation showed a longer delay. An
    /// oscillation whose period shows a delay the gains already respect is not theirs (a
    /// patient's tremor, a push), and changes nothing.
    pub fn sample(&mut self, t: f64, h: f64, s: &Vector2<f64>, known: f64) -> Option<Seen> {
        if !(s.iter().all(|v| v.is_finite()) && t.is_finite() && h > 0.0 && h.is_finite()) {
            return None;
        }
        let mut out = None;
        for j in 0..2 {
            let Some((peaks, period)) = self.joints[j].sample(t, h, s[j]) else {
                continue;
            };
            let delay = (period / 4.0).min(MAX_DELAY);
            // (a tenth more than what the gains respect: the same oscillation measured again
            // must not creep the estimate up)
            if delay > 1.1 * known.max(self.seen) {
                self.seen = delay;
                self.joints = [Swing::default(); 2];
                out = Some(Seen {
                    joint: j,
                    peaks,
                    period,
                    delay,
                });
                break;
            }
        }
        out
    }
}

impl Swing {
    /// Returns the peaks and the period when they show an oscillation that grows.
    fn sample(&mut self, t: f64, h: f64, s: f64) -> Option<([f64; HALVES], f64)> {
        if !self.started {
            *self = Swing {
                started: true,
                smooth: s,
                mean: s,
                start: t,
                ..Swing::default()
            };
            return None;
        }
        self.smooth += (s - self.smooth) * (h / (h + SMOOTH));
        self.mean += (self.smooth - self.mean) * (h / (h + MEAN));
        let z = self.smooth - self.mean;
        if (z > 0.0) == self.positive || z == 0.0 {
            self.peak = self.peak.max(z.abs());
            return None;
        }
        // a zero crossing closes the half-cycle
        self.closed.rotate_left(1);
        self.closed[HALVES - 1] = (self.peak, t - self.start);
        self.positive = z > 0.0;
        self.start = t;
        self.peak = z.abs();
        self.count = self.count.saturating_add(1);
        if usize::from(self.count) < HALVES {
            return None;
        }
        let peaks = self.closed.map(|c| c.0);
        let lengths = self.closed.map(|c| c.1);
        let shortest = SHORTEST_HALF.max(0.99 * h);
        let lo = lengths.iter().copied().fold(f64::INFINITY, f64::min);
        let hi = lengths.iter().copied().fold(0.0, f64::max);
        let (first, last) = (peaks[0], peaks[HALVES - 1]);
        let grows =
            peaks.windows(2).all(|w| w[0] < w[1]) && last >= GROWTH * first && last >= FLOOR;
        let regular = lo >= shortest && hi <= LONGEST_HALF && hi <= REGULAR * lo;
        let period = 2.0 * lengths.iter().sum::<f64>() / HALVES as f64;
        (grows && regular).then_some((peaks, period))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::plant::sensor::SplitMix64;

    /// At the contract's 1 ms step the gains are the parameters' own; at a 20 ms step (a
    /// Jacobi master's 30 ms of loop delay) each bandwidth is φ/τ, L_max and the learning
    /// rates a tenth of theirs; a declared delay counts the same way.
    #[test]
    fn the_gains_follow_the_loops_delay() {
        let p = Params::default();
        let g = gains(1e-3, &p, 0.0, Start::NONE);
        assert_eq!(
            (g.kappa, g.lambda, g.adapt, g.observer, g.l_max, g.learn),
            (
                p.hold_bandwidth,
                p.hold_lambda,
                1.0,
                p.observer_gain,
                p.l_max,
                1.0
            )
        );
        let g = gains(20e-3, &p, 0.0, Start::NONE);
        let tau = 30e-3;
        assert!((g.kappa - PHASE_BUDGET / tau).abs() < 1e-9);
        assert!((g.lambda / g.kappa - p.hold_lambda / p.hold_bandwidth).abs() < 1e-12);
        assert!((g.adapt - (g.kappa / p.hold_bandwidth).powi(2)).abs() < 1e-12);
        assert!((g.observer - PHASE_BUDGET / tau).abs() < 1e-9);
        assert!((g.l_max - p.l_max * 3e-3 / tau).abs() < 1e-9);
        assert!((g.learn - g.l_max / p.l_max).abs() < 1e-12);
        let declared = Params {
            loop_delay: 28.5e-3,
            ..p
        };
        let same = |a: Gains, b: Gains| {
            let (x, y) = (
                [a.kappa, a.lambda, a.adapt, a.observer, a.l_max, a.learn],
                [b.kappa, b.lambda, b.adapt, b.observer, b.l_max, b.learn],
            );
            x.iter()
                .zip(y)
                .all(|(u, v)| (u - v).abs() <= 1e-9 * v.abs())
        };
        assert!(same(gains(1e-3, &declared, 0.0, Start::NONE), g));
        // what an oscillation showed counts when it is longer than the loop's own
        assert!(same(gains(1e-3, &p, tau, Start::NONE), g));
        // L_max never falls below λ_max(L0)
        let slow = gains(0.2, &p, 0.0, Start::NONE);
        assert_eq!(slow.l_max, crate::dynamics::max_eigenvalue(&p.l0));
        // a damping stop's κ respects 20 ms more delay than known
        let fast = gains(1e-3, &p, 0.0, Start::NONE);
        assert!((fast.damp - PHASE_BUDGET / (UNDECLARED + 1.5e-3)).abs() < 1e-9);
    }

    /// A run starts cautious and ends the caution at once when the leg's first answer dated
    /// the delay, or over RAMP seconds after the window when it did not.
    #[test]
    fn the_start_is_cautious_until_the_leg_answers_or_the_ramp_ends() {
        let p = Params::default();
        let h = 1e-3;
        let m = Monitor::default();
        let s = m.start(0.0, h, &p);
        assert_eq!(s.weight, 1.0);
        assert!((s.delay - (UNDECLARED + 1.5 * h)).abs() < 1e-15);
        let cautious = gains(h, &p, 0.0, s);
        assert!((cautious.kappa - PHASE_BUDGET / s.delay).abs() < 1e-9);
        assert_eq!(m.start(ONSET_WINDOW + RAMP / 2.0, h, &p).weight, 0.5);
        assert_eq!(m.start(ONSET_WINDOW + RAMP, h, &p).weight, 0.0);
        // a clear answer: the leg starts to move at 12 ms in the sensors' time, 20 rad/s²
        let mut m = Monitor::default();
        let mut found = None;
        for k in 0..100 {
            let age = k as f64 * h;
            let v = 20.0 * (age - 12e-3).max(0.0);
            found = found.or(m.first_answer(age, h, &Vector2::new(v, 0.0)));
        }
        let delay = found.expect("dated");
        assert!(
            (delay - (12e-3 + ONSET_PRECISION + 1.5 * h)).abs() < 1e-9,
            "{delay}"
        );
        assert_eq!(m.seen(), delay);
        assert_eq!(m.start(0.05, h, &p), Start::NONE);
    }

    /// Noise alone dates nothing; a leg that answers faintly against it is dated late if at
    /// all, never early (an early date would give the gains of a faster loop).
    #[test]
    fn a_faint_or_noisy_answer_is_never_dated_early() {
        let h = 1e-3;
        for seed in 1..50 {
            let mut rng = SplitMix64(seed);
            let (mut noise, mut faint) = (Monitor::default(), Monitor::default());
            for k in 0..200 {
                let age = k as f64 * h;
                let n = Vector2::new(0.003 * rng.gaussian(), 0.003 * rng.gaussian());
                assert_eq!(noise.first_answer(age, h, &n), None, "seed {seed}");
                let v = 0.5 * (age - 5e-3).max(0.0) + 0.004 * rng.gaussian();
                if let Some(d) = faint.first_answer(age, h, &Vector2::new(v, 0.0)) {
                    assert!(d >= 5e-3 + 1.5 * h, "seed {seed}: dated {d}");
                }
            }
        }
    }

    fn growing(m: &mut Monitor, h: f64, period: f64, rate: f64, secs: f64) -> Option<Seen> {
        let w = std::f64::consts::TAU / period;
        let mut k = 0;
        while (k as f64) * h < secs {
            let t = k as f64 * h;
            let s = 1e-4 * (rate * t).exp() * (w * t).sin();
            if let Some(seen) = m.sample(t, h, &Vector2::new(s, 0.5 * s), 1.5e-3) {
                return Some(seen);
            }
            k += 1;
        }
        None
    }

    /// An oscillation of an 80 ms period that grows is found, with the delay a quarter of its
    /// period (a 20 ms loop delay); one that decays, one too slow to be a loop's and noise are
    /// not.
    #[test]
    fn the_monitor_finds_a_growing_oscillation_and_its_delay() {
        let h = 1e-3;
        let mut m = Monitor::default();
        let seen = growing(&mut m, h, 0.08, 10.0, 3.0).expect("found");
        assert_eq!(seen.joint, 0);
        assert!((seen.period - 0.08).abs() < 0.01, "{}", seen.period);
        assert!((seen.delay - 0.02).abs() < 0.003, "{}", seen.delay);
        assert!(seen.peaks.iter().all(|&p| p >= 0.0) && seen.peaks[HALVES - 1] >= FLOOR);
        assert_eq!(m.seen(), seen.delay);
        // the same again shows no longer delay: nothing new
        assert!(growing(&mut m, h, 0.08, 10.0, 3.0).is_none());

        assert!(growing(&mut Monitor::default(), h, 0.08, -3.0, 3.0).is_none());
        assert!(growing(&mut Monitor::default(), h, 1.0, 5.0, 3.0).is_none());
        let mut m = Monitor::default();
        let mut rng = SplitMix64(11);
        for k in 0..100_000 {
            let s = Vector2::new(0.005 * rng.gaussian(), 0.005 * rng.gaussian());
            assert!(m.sample(k as f64 * h, h, &s, 1.5e-3).is_none(), "k = {k}");
        }
        // a delay the gains already respect changes nothing
        let mut m = Monitor::default();
        let mut k = 0;
        let w = std::f64::consts::TAU / 0.08;
        while k < 3000 {
            let t = k as f64 * h;
            let s = 1e-4 * (10.0 * t).exp() * (w * t).sin();
            assert!(m.sample(t, h, &Vector2::new(s, 0.0), 0.05).is_none());
            k += 1;
        }
    }
}
