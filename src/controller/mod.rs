//! The multi-mode adaptive controller of Liang et al. (2024), one sample at a time.
//!
//! Sampling (the paper is continuous-time): the controller samples q, q̇, F_h at the start of
//! each step and holds τ_r over the step. The unified law is Eq 3,
//!
//!   τ_r = M·q̈_ref + C·q̇_ref + G + α(K·e + D·ė) + L·s + τ_c,
//!   q̇_ref = (1 − β)(q̇_d + α·A·e + (1 − α)·q̇_h),  s = q̇_ref − q̇,  e = q_d − q,
//!
//! with q̈_ref the backward difference of q̇_ref over the last step (the paper does not say how
//! q̈_ref is formed; a difference needs no derivative of the measured speed).

pub mod adaptation;
pub mod admittance;
pub mod assistance;
pub mod compensation;
pub mod evaluation;
pub mod events;
pub mod learning;
pub mod modes;
pub mod observer;
pub mod param_table;
pub mod params;
pub mod recovery;
pub mod supervisor;

use crate::dynamics::{max_eigenvalue, min_eigenvalue, Posture};
use adaptation::{Regressor, Theta};
use evaluation::CycleIntegral;
use events::{Event, EventKind, Events, Reason};
use learning::{Learned, LearningBuffer, Rates};
use modes::{AlphaSmoother, BetaExit, Mode};
use nalgebra::{Matrix2, Vector2};
use observer::Observer;
use params::Params;
use recovery::Homing;
use serde::{Deserialize, Serialize};
use std::f64::consts::PI;
use supervisor::{Fault, Sample};

/// Everything the controller outputs for one step (the FMU's outputs, and a few diagnostics).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Command {
    /// τ_r, N·m (Eq 3), after saturation
    pub tau: Vector2<f64>,
    pub q_des: Vector2<f64>,
    pub dq_des: Vector2<f64>,
    pub alpha: f64,
    pub beta: f64,
    pub mode: Mode,
    pub cycle: u32,
    pub r_par: f64,
    pub r_ort: f64,
    pub eta: f64,
    pub gamma: f64,
    pub e_norm: f64,
    pub lambda_min_l: f64,
    pub lambda_max_l: f64,
    pub k_norm: f64,
    pub d_norm: f64,
    pub tau_c_norm: f64,
    pub dq_h: Vector2<f64>,
    pub dq_ref: Vector2<f64>,
    /// τ_h = Jᵀ·F_h, N·m (Eq 2)
    pub tau_h: Vector2<f64>,
    /// τ_c, N·m
    pub tau_c: Vector2<f64>,
    /// the supervisor fault holding the robot, if any
    pub fault: Option<Fault>,
    /// what happened this step; not part of the state
    #[serde(skip)]
    pub events: Events,
}

/// A stop's braking profile: q̇_ref = ρ(t − t_stop)·q̇_stop, ρ falling from 1 to 0 along cos²
/// over T_brake. The paper's stop sets q̇_ref = 0 at once; differentiated, that jump is an
/// impulse in M·q̈_ref, and damping alone (L·s = −L·q̇ with L ≈ 4) takes seconds to stop the
/// leg. The brake keeps s continuous and stops within T_brake; after it, Eq 24 holds as written.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
struct Brake {
    t_stop: f64,
    dq_stop: Vector2<f64>,
}

impl Brake {
    /// (q̇_ref, q̈_ref) at time t.
    fn reference(&self, t: f64, t_brake: f64) -> (Vector2<f64>, Vector2<f64>) {
        if t_brake <= 0.0 {
            return (Vector2::zeros(), Vector2::zeros());
        }
        let x = ((t - self.t_stop) / t_brake).clamp(0.0, 1.0);
        if x >= 1.0 {
            return (Vector2::zeros(), Vector2::zeros());
        }
        let u = x * PI / 2.0;
        let rho = u.cos().powi(2);
        let rho_dot = -(2.0 * u).sin() * PI / (2.0 * t_brake);
        (self.dq_stop * rho, self.dq_stop * rho_dot)
    }

    /// ∫ q̇_ref dt from t_stop to t: how far the brake lets the leg travel by then.
    fn displacement(&self, t: f64, t_brake: f64) -> Vector2<f64> {
        if t_brake <= 0.0 {
            return Vector2::zeros();
        }
        let x = ((t - self.t_stop) / t_brake).clamp(0.0, 1.0);
        if x >= 1.0 {
            return self.dq_stop * (t_brake / 2.0);
        }
        self.dq_stop * (t_brake * (x / 2.0 + (PI * x).sin() / (2.0 * PI)))
    }
}

/// The position hold of a stop (docs/paper-flaws.md, the stop that holds): the posture the
/// brake comes to rest in, q_hold(t) = q_anchor + ∫ q̇_brake, held by
/// q̇_ref = q̇_brake + Λ·(q_hold − q). Eq 24–25 only damp, so any model error moves the leg at
/// ΔG/L; with the hold it stays within ΔG/(L·Λ), and the estimated model (whose constant
/// torques act as the integral action) takes that to zero.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
struct Hold {
    brake: Brake,
    /// the first trusted posture of the stop less the brake's travel until then; None while
    /// the stop was caused by an untrusted reading and no trusted one has come since
    anchor: Option<Vector2<f64>>,
}

impl Hold {
    /// (q̇_ref, q̈_ref) of the hold at the sample x, once anchored.
    fn reference(&self, t: f64, x: &Sample, p: &Params) -> Option<(Vector2<f64>, Vector2<f64>)> {
        let q_base = self.anchor?;
        let (v, a) = self.brake.reference(t, p.t_brake);
        let q_hold = q_base + self.brake.displacement(t, p.t_brake);
        // q̈_ref from the measured speed, not a difference of q: Λ/t_s amplifies sensor noise
        // on q a thousandfold, Λ alone amplifies noise on q̇.
        Some((
            v + (q_hold - x.q) * p.hold_lambda,
            a + (v - x.dq) * p.hold_lambda,
        ))
    }
}

/// The controller's learned and running state. Everything the next step depends on is here,
/// so a snapshot of this struct is a complete FMU state.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct MultiModeController {
    params: Params,
    t0: f64,
    /// task cycle j, from 1
    cycle: u32,
    integral: CycleIntegral,
    r_par: f64,
    r_ort: f64,
    eta: f64,
    gamma: f64,
    rates: Rates,
    l_last: Matrix2<f64>,
    alpha: AlphaSmoother,
    beta: BetaExit,
    dq_h: Vector2<f64>,
    /// (t, q̇_ref) of the previous sample, for q̈_ref
    prev: Option<(f64, Vector2<f64>)>,
    buffer: LearningBuffer,
    mode: Mode,
    fault: Option<Fault>,
    brake: Option<Brake>,
    last_trusted: Sample,
    /// trajectory time minus controller time, set when `resume` re-anchors the phase
    phase_offset: f64,
    homing: Option<Homing>,
    resume_before: bool,
    /// θ̂, the estimated model of the leg (adaptation.rs); starts at the nominal robot
    theta: Theta,
    /// the parameters that sat on a bound after the last update (bit i: θ̂ i+1), so that each
    /// arrival at a bound is logged once
    at_bound: u16,
    /// the stop's position hold (adapt only)
    hold: Option<Hold>,
    /// the torque the estimated model does not explain, cancelled in patient-dominant mode
    /// (adapt only)
    observer: Observer,
}

/// The values the law needs at one sample, computed once.
struct Frame {
    t: f64,
    x: Sample,
    e: Vector2<f64>,
    de: Vector2<f64>,
    dq_d: Vector2<f64>,
    tau_h: Vector2<f64>,
    alpha: f64,
    beta: f64,
    slot: Option<usize>,
    /// the speed a stop brakes from: the measured one when it can be trusted, else the last
    /// trusted one, within ±dq_max (a glitch must not become a braking reference)
    brake_from: Vector2<f64>,
    /// the measured posture can be trusted this sample
    posture_trusted: bool,
    /// sines and cosines of x.q
    pose: Posture,
}

/// The law's result at one sample, before it is committed to the state.
struct Law {
    tau: Vector2<f64>,
    dq_ref: Vector2<f64>,
    l: Matrix2<f64>,
    learned: Learned,
    tau_c: Vector2<f64>,
    store: bool,
    brake: Option<Brake>,
    hold: Option<Hold>,
    /// Y and s of the reference term, when the law used the estimated model
    regressor: Option<(Regressor, Vector2<f64>)>,
}

/// Tolerance for deciding that t has reached a cycle boundary: far below any sample time,
/// far above the rounding of t = k·h over a long run.
const TIME_EPS: f64 = 1e-7;

impl MultiModeController {
    /// A controller with the given parameters, ready to run from `t0`. The parameters are
    /// checked first.
    pub fn new(params: Params, t0: f64) -> Result<Self, params::ParamError> {
        params.validate()?;
        Ok(Self::new_unchecked(params, t0))
    }

    /// A controller whose parameters are not checked yet (an FMU in its instantiated state);
    /// `initialize` checks them and sizes the buffers.
    pub fn new_unchecked(params: Params, t0: f64) -> Self {
        Self::with_buffer(params, t0, LearningBuffer::default())
    }

    /// `new_unchecked`, with the learning buffers made from the allocation of `buffer`.
    fn with_buffer(params: Params, t0: f64, buffer: LearningBuffer) -> Self {
        let q0 = Vector2::new(7.0 * PI / 36.0, -13.0 * PI / 36.0);
        let mut c = MultiModeController {
            theta: adaptation::parameters(&params.robot),
            at_bound: 0,
            hold: None,
            observer: Observer::default(),
            rates: Rates::new(0.0, &params),
            l_last: params.l0,
            buffer: LearningBuffer::default(),
            params,
            t0,
            cycle: 1,
            integral: CycleIntegral::default(),
            r_par: 0.0,
            r_ort: 0.0,
            eta: 0.0,
            gamma: 0.0,
            alpha: AlphaSmoother::default(),
            beta: BetaExit::default(),
            dq_h: Vector2::zeros(),
            prev: None,
            mode: Mode::SafetyStop,
            fault: None,
            brake: None,
            phase_offset: 0.0,
            homing: None,
            resume_before: false,
            last_trusted: Sample {
                q: q0,
                dq: Vector2::zeros(),
                fh: Vector2::zeros(),
                resume: false,
            },
        };
        c.start_first_cycle();
        if c.params.validate().is_ok() {
            c.buffer = buffer.reset(&c.params);
        }
        c
    }

    /// Check the parameters, size the learning buffers and start cycle 1 at `t0`. The buffers
    /// of the instantiated state are cleared and reused rather than replaced, so an instance
    /// never holds two sets of them (800 kB each at T = 10 s, 1 ms).
    pub fn initialize(&mut self, t0: f64) -> Result<(), params::ParamError> {
        self.params.validate()?;
        let buffer = std::mem::take(&mut self.buffer);
        *self = Self::with_buffer(self.params, t0, buffer);
        Ok(())
    }

    /// η_1, γ_1 from r_1 of Table 1 (Eq 14, 17 with η_0 = γ_0 = 0).
    fn start_first_cycle(&mut self) {
        self.cycle = 1;
        self.r_par = self.params.r1_par;
        self.r_ort = self.params.r1_ort;
        self.eta = 0.0;
        self.gamma = 0.0;
        self.adapt_to_evaluation();
    }

    /// The periodic adjustment of L and γ (Eq 14–17) happens in robot-dominant mode: it is
    /// applied when the cycle's evaluation calls for robot assistance (α(r_j) ≥ 0.5) and
    /// held otherwise, so a patient-dominant stretch does not erode the learned assistance.
    fn adapt_to_evaluation(&mut self) {
        let p = &self.params;
        if modes::alpha(self.r_par, p.c, p.d) >= 0.5 {
            self.eta = assistance::next_eta(self.eta, self.r_par, p);
            self.gamma = learning::next_gamma(self.gamma, self.r_ort, p);
        }
        self.rates = Rates::new(self.gamma, &self.params);
    }

    pub fn params(&self) -> &Params {
        &self.params
    }

    /// Tunable parameters (the interface contract: a, b, c, d, the r-bounds, L0) may change between steps;
    /// the caller validates.
    pub fn params_mut(&mut self) -> &mut Params {
        &mut self.params
    }

    /// θ̂, the estimated model of the leg (adaptation.rs).
    pub fn theta(&self) -> &Theta {
        &self.theta
    }

    /// The torque on the leg that the estimated model does not explain, N·m (observer.rs).
    pub fn unexplained_torque(&self) -> Vector2<f64> {
        self.observer.residual()
    }

    pub fn mode(&self) -> Mode {
        self.mode
    }

    pub fn cycle(&self) -> u32 {
        self.cycle
    }

    /// How far t lies into the current task cycle, in periods. A step spans at most one
    /// period, so every t a master can reach from the last sample gives a value in [0, 2);
    /// anything else is a state that was not saved at t (a crafted FMU state, say), where
    /// closing the cycles in between would take as many iterations as there are periods.
    pub fn periods_into_cycle(&self, t: f64) -> f64 {
        (t - self.t0) / self.params.period - (f64::from(self.cycle) - 1.0)
    }

    /// What the next step would command, without changing the state (initialization mode).
    /// The learning buffers are lent out for the copy rather than cloned.
    pub fn preview(&mut self, t: f64, x: &Sample) -> Command {
        let buffer = std::mem::take(&mut self.buffer);
        let mut probe = self.clone();
        self.buffer = buffer;
        probe.step(t, self.params.sample_time, x)
    }

    /// One sample at time t; the command is held over [t, t + h].
    pub fn step(&mut self, t: f64, h: f64, input: &Sample) -> Command {
        let mut events = Events::default();
        let fault_before = self.fault;

        // Supervisor, before anything uses the inputs.
        let input_fault = supervisor::check_inputs(input, &self.params);
        let posture_trusted = input_fault.is_none_or(|f| !f.posture_untrusted());
        let mut x = supervisor::sanitize(input, &self.last_trusted);
        if self.params.adapt && !posture_trusted {
            // Where the leg is cannot be trusted: the law takes it to be where the stop's brake
            // has taken it from the last trusted posture, and damps it towards the brake's
            // speed with the measured speeds while those are sane (open loop when they are
            // not), until a trusted reading comes (docs/paper-flaws.md).
            let p = &self.params;
            let from = self.last_trusted.dq.map(|v| v.clamp(-p.dq_max, p.dq_max));
            let brake = self.stop_brake(t, from);
            x.q = self.last_trusted.q + brake.displacement(t, p.t_brake);
            let speeds_sane = input
                .dq
                .iter()
                .all(|v| v.is_finite() && v.abs() <= p.dq_max);
            if !speeds_sane {
                x.dq = brake.reference(t, p.t_brake).0;
            }
        }
        if input_fault.is_none() {
            self.last_trusted = x;
        }
        // the posture's sines and cosines, once for the whole sample
        let pose = Posture::new(&x.q);
        if self.params.adapt {
            if posture_trusted {
                let gain = self.params.observer_gain;
                self.observer.sample(&self.theta, &pose, &x.q, &x.dq, gain);
            } else {
                self.observer.restart();
            }
        }

        self.advance_cycles(t, &mut events);
        // Borrowed, not copied: the parameters are 576 bytes, and nothing below changes them.
        let p = &self.params;

        // Resume (docs/paper-flaws.md #8): a rising edge in a stop, with sane inputs.
        let resume_edge = input.resume && !self.resume_before;
        self.resume_before = input.resume;
        let mut resumed = false;
        if resume_edge && self.mode == Mode::SafetyStop && input_fault.is_none() {
            let tau = recovery::nearest_phase(&p.trajectory, p.period, &x.q);
            self.phase_offset = tau - (t - self.t0);
            let path = p.trajectory.at(tau);
            self.homing = Some(Homing::start(t, &x.q, &path.q, p.resume_speed));
            self.fault = None;
            self.dq_h = Vector2::zeros();
            resumed = true;
        }
        let path = p.trajectory.at(t - self.t0 + self.phase_offset);
        let d = match self.homing.and_then(|h| h.target(t, &path)) {
            Some(target) => target,
            None => {
                self.homing = None;
                path
            }
        };
        let homing = self.homing.is_some();
        let e = d.q - x.q;
        let de = d.dq - x.dq;
        let e_norm = e.norm();

        match (self.fault, input_fault) {
            (None, Some(f)) => self.fault = Some(f),
            (Some(_), None) if e_norm <= p.b => {
                self.fault = None;
                events.push(Event {
                    t,
                    kind: EventKind::FaultCleared { e_norm },
                });
            }
            (Some(_), Some(f)) => self.fault = Some(f),
            _ => {}
        }

        let tau_h = p.robot.jacobian_at(&pose).transpose() * x.fh;
        let slot = self
            .buffer
            .index(t - self.t0 - (self.cycle - 1) as f64 * p.period);
        let mut frame = Frame {
            t,
            x,
            e,
            de,
            dq_d: d.dq,
            tau_h,
            alpha: 0.0,
            beta: 1.0,
            slot,
            brake_from: if input_fault.is_some() {
                self.last_trusted.dq
            } else {
                x.dq
            }
            .map(|v| v.clamp(-p.dq_max, p.dq_max)),
            posture_trusted,
            pose,
        };

        let mut alpha_state = self.alpha;
        let mut beta_state = self.beta;
        // Eq 8. With adapt, no stop is left while the patient pushes harder than
        // release_force (the hold keeps the leg where the push stopped it, and q_d coming
        // round must not hand the leg back to that push), and a stop begins only at
        // ‖e‖ ≥ a + stop_hysteresis, so that sensor noise on ‖e‖ ≈ a cannot flicker it on
        // and off; below that β stays just under 1, where q̇_ref ≈ 0 as in a stop.
        let holding = p.adapt && self.mode == Mode::SafetyStop && x.fh.norm() > p.release_force;
        let band = p.adapt && self.mode != Mode::SafetyStop && e_norm < p.a + p.stop_hysteresis;
        let beta_eq8 = if self.fault.is_some() || holding {
            1.0
        } else if band {
            // β of Eq 8 is flat to rounding near a: held just under 1 explicitly
            modes::beta(e_norm, p.a, p.b).min(1.0 - 1e-12)
        } else {
            modes::beta(e_norm, p.a, p.b)
        };
        frame.beta = beta_state.update(t, beta_eq8, p.t_beta);
        let alpha_target = modes::alpha(self.r_par, p.c, p.d);
        frame.alpha = if frame.beta >= 1.0 {
            alpha_state.reset_to_zero();
            0.0
        } else {
            // homing is robot-led; Eq 10 takes α from 1 to its Eq 9 value afterwards
            let target = if homing { 1.0 } else { alpha_target };
            if self.mode == Mode::SafetyStop {
                alpha_state.settle(t, target);
            }
            alpha_state.update(t, target, p.t_smo)
        };
        let mut mode = Mode::from_factors(frame.alpha, frame.beta);
        let mut law = self.law(&frame, mode, p);

        // Saturation: a demand beyond the limit stops the robot at once, this very sample.
        if self.fault.is_none() {
            if let Some(f) = supervisor::check_torque(&law.tau, p) {
                self.fault = Some(f);
                beta_state = self.beta;
                frame.beta = beta_state.update(t, 1.0, p.t_beta);
                alpha_state.reset_to_zero();
                frame.alpha = 0.0;
                mode = Mode::SafetyStop;
                law = self.law(&frame, mode, p);
            }
        }
        let saturated = law
            .tau
            .iter()
            .any(|v| !v.is_finite() || v.abs() > p.tau_max);
        let tau = law.tau.map(|v| {
            if v.is_finite() {
                v.clamp(-p.tau_max, p.tau_max)
            } else {
                0.0
            }
        });

        if mode != self.mode {
            let reason = if mode == Mode::SafetyStop {
                match self.fault {
                    Some(f) => Reason::Supervisor(f),
                    None => Reason::ErrorAtLeastA { e_norm, a: p.a },
                }
            } else if self.mode == Mode::SafetyStop && (homing || resumed) {
                Reason::Resume
            } else if self.mode == Mode::SafetyStop {
                Reason::ErrorBelowA { e_norm, a: p.a }
            } else {
                Reason::Alpha {
                    alpha: frame.alpha,
                    target: alpha_state.target(),
                    r_par: self.r_par,
                }
            };
            events.push(Event {
                t,
                kind: EventKind::ModeSwitch {
                    from: self.mode,
                    to: mode,
                    reason,
                },
            });
        }

        // A fault that arrives while the robot is stopped already (Eq 8, or another fault)
        // switches no mode, but the master must still learn that the supervisor holds it now.
        if let Some(f) = self.fault {
            let new_fault = fault_before.is_none_or(|before| !before.same_kind(&f));
            if new_fault && mode == self.mode {
                events.push(Event {
                    t,
                    kind: EventKind::SupervisorFault { fault: f },
                });
            }
        }

        // Commit.
        self.alpha = alpha_state;
        self.beta = beta_state;
        self.mode = mode;
        self.brake = law.brake;
        self.hold = law.hold;
        if law.store {
            self.buffer.set(slot, law.learned);
        }
        if mode == Mode::RobotDominant {
            self.l_last = law.l;
        }
        self.prev = Some((t, law.dq_ref));
        if let Some((y, s)) = law.regressor {
            // Adaptation runs in robot-dominant mode and in a stop that holds a trusted
            // posture, never on untrusted inputs or a saturated command; it is frozen in
            // patient-dominant mode, where the patient's own effort would be learned as a
            // model error (docs/silent-choices.md).
            let runs = match mode {
                Mode::RobotDominant => true,
                Mode::SafetyStop => law.hold.is_some_and(|hold| hold.anchor.is_some()),
                Mode::PatientDominant => false,
            };
            if runs && posture_trusted && !saturated && h > 0.0 && h.is_finite() {
                let nominal = adaptation::parameters(&p.robot);
                let mask = adaptation::update(&mut self.theta, &y, &s, h, &p.adaptation, &nominal);
                let mut logged = mask;
                for i in 0..adaptation::N {
                    if mask & !self.at_bound & (1 << i) == 0 {
                        continue;
                    }
                    let (lo, hi) = p.adaptation.bounds(i, &nominal);
                    let kind = EventKind::EstimateAtBound {
                        index: i,
                        value: self.theta[i],
                        lo,
                        hi,
                    };
                    if !events.push(Event { t, kind }) {
                        logged &= !(1 << i); // logged at the next sample instead
                    }
                }
                self.at_bound = logged;
            }
        }
        // Eq 20 over [t, t+h]. In a stop the patient's torque is neutralised (τ_c + τ_h = 0),
        // so it is not remembered as a speed demand: q̇_h relaxes to zero.
        let drive = if mode == Mode::SafetyStop {
            Vector2::zeros()
        } else {
            tau_h
        };
        if p.adapt && h > 0.0 && h.is_finite() {
            self.observer.apply(&(tau + tau_h), h);
        }
        if h > 0.0 && h.is_finite() {
            self.dq_h = admittance::advance(&self.dq_h, &drive, &p.m_im, &p.b_im, h);
            let xd_dot = p.robot.jacobian(&d.q) * d.dq;
            self.integral.add(&x.fh, &xd_dot, h);
        }

        Command {
            tau,
            q_des: d.q,
            dq_des: d.dq,
            alpha: frame.alpha,
            beta: frame.beta,
            mode,
            cycle: self.cycle,
            r_par: self.r_par,
            r_ort: self.r_ort,
            eta: self.eta,
            gamma: self.gamma,
            e_norm,
            lambda_min_l: min_eigenvalue(&law.l),
            lambda_max_l: max_eigenvalue(&law.l),
            k_norm: law.learned.k.norm(),
            d_norm: law.learned.d.norm(),
            tau_c_norm: law.tau_c.norm(),
            dq_h: self.dq_h,
            dq_ref: law.dq_ref,
            tau_h,
            tau_c: law.tau_c,
            fault: self.fault,
            events,
        }
    }

    /// Close every cycle that ended before t: r_j from the cycle just ended (Eq 4–5,
    /// docs/paper-flaws.md #5), then η_j and γ_j.
    fn advance_cycles(&mut self, t: f64, events: &mut Events) {
        let period = self.params.period;
        while t - self.t0 >= self.cycle as f64 * period - TIME_EPS {
            let (r_par, r_ort) = self.integral.finish(period);
            self.r_par = r_par;
            self.r_ort = r_ort;
            self.cycle += 1;
            self.adapt_to_evaluation();
            events.push(Event {
                t,
                kind: EventKind::CycleStart {
                    cycle: self.cycle,
                    r_par,
                    r_ort,
                    eta: self.eta,
                    gamma: self.gamma,
                },
            });
        }
    }

    /// The brake of a stop at t: the running stop's, or a new one from the speed `from`.
    fn stop_brake(&self, t: f64, from: Vector2<f64>) -> Brake {
        match (self.mode, self.brake) {
            (Mode::SafetyStop, Some(b)) => b,
            _ => Brake {
                t_stop: t,
                dq_stop: from,
            },
        }
    }

    /// Eq 3 in the given mode, from the state before this sample.
    fn law(&self, f: &Frame, mode: Mode, p: &Params) -> Law {
        let robot = &p.robot;
        let x = &f.x;

        let zero = Vector2::zeros();
        let mut hold = None;
        let (dq_ref, ddq_ref, brake) = if mode == Mode::SafetyStop {
            let brake = self.stop_brake(f.t, f.brake_from);
            if p.adapt {
                let mut h = match (self.mode, self.hold) {
                    (Mode::SafetyStop, Some(h)) => h,
                    _ => Hold {
                        brake,
                        anchor: None,
                    },
                };
                if h.anchor.is_none() && f.posture_trusted {
                    h.anchor = Some(x.q - brake.displacement(f.t, p.t_brake));
                }
                hold = Some(h);
                // not anchored yet: the brake, open loop (x follows it, so s = 0)
                let (v, a) = h
                    .reference(f.t, x, p)
                    .unwrap_or_else(|| brake.reference(f.t, p.t_brake));
                (v, a, Some(brake))
            } else {
                let (v, a) = brake.reference(f.t, p.t_brake);
                (v, a, Some(brake))
            }
        } else {
            let dq_ref =
                (f.dq_d + p.a_gain * f.e * f.alpha + self.dq_h * (1.0 - f.alpha)) * (1.0 - f.beta);
            // The difference is taken between samples of this law only: the sample before a
            // stop's end followed the brake, and a stop left mid-brake (a supervisor stop
            // after a one-sample glitch) would turn that jump of reference into hundreds of
            // N·m of M·q̈_ref, and so into a torque fault, sample after sample.
            let ddq_ref = match self.prev {
                Some((tp, vp)) if f.t > tp && self.mode != Mode::SafetyStop => {
                    (dq_ref - vp) / (f.t - tp)
                }
                _ => zero,
            };
            // Leaving a stop, the hold lets go at once: the path may lead away from the held
            // posture (homing after `resume` does), and the leg is at rest there, so s ≈ 0 and
            // the change of L is no jolt; β's cos² exit (§5 #3) makes q̇_ref gentle.
            (dq_ref, ddq_ref, None)
        };
        let s = dq_ref - x.dq;

        let (reference, regressor) = if p.adapt {
            let y = Regressor::at(&f.pose, &x.q, &x.dq, &dq_ref, &ddq_ref);
            (y.torque(&self.theta), Some((y, s)))
        } else {
            let r = robot.mass(&x.q) * ddq_ref
                + robot.coriolis(&x.q, &x.dq) * dq_ref
                + robot.gravity(&x.q);
            (r, None)
        };

        let before = self.buffer.get(f.slot);
        let (learned, store) = if mode == Mode::RobotDominant && self.homing.is_none() {
            if self.cycle <= 1 {
                (Learned::default(), true)
            } else {
                let ed = if p.d_learning_consistent { f.de } else { f.e };
                (
                    learning::update(&before, &self.rates, &s, &f.e, &ed, p),
                    true,
                )
            }
        } else {
            (before, false)
        };

        let impedance = if mode == Mode::SafetyStop {
            Vector2::zeros()
        } else {
            (learned.k * f.e + learned.d * f.de) * f.alpha
        };

        // the hold's own gain in a stop (it holds position, Eq 25's L only damps)
        let l = match (mode, hold) {
            (_, Some(_)) => adaptation::mass_at(&self.theta, f.pose.c2) * p.hold_bandwidth,
            (Mode::RobotDominant, None) => assistance::robot_dominant_gain(self.eta, p),
            _ => assistance::held_gain(self.cycle, &self.l_last, p),
        };

        let tau_c = match mode {
            Mode::RobotDominant => learned.tau_c,
            Mode::PatientDominant => {
                compensation::compensated(&f.tau_h, &s, p.theta_c, p.s_min) - f.tau_h
            }
            Mode::SafetyStop => -f.tau_h,
        };

        // Patient-dominant mode has no position feedback (α = 0), so any torque the model
        // misses drifts the leg; the observer's estimate of it is cancelled there, faded in
        // and out with α and β (docs/paper-flaws.md).
        let unexplained = if p.adapt {
            self.observer.residual() * -((1.0 - f.alpha) * (1.0 - f.beta))
        } else {
            zero
        };

        Law {
            tau: reference + impedance + l * s + tau_c + unexplained,
            dq_ref,
            l,
            learned,
            tau_c,
            store,
            brake,
            hold,
            regressor,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The brake's travel is the integral of its reference speed, and its end value the whole
    /// travel, T_brake·q̇_stop/2 (the hold's posture is the anchor plus that travel).
    #[test]
    fn the_brakes_displacement_integrates_its_reference() {
        let b = Brake {
            t_stop: 2.0,
            dq_stop: Vector2::new(0.4, -0.8),
        };
        let tb = 0.5;
        let h = 1e-5;
        let mut sum = Vector2::zeros();
        let mut t = b.t_stop;
        while t < b.t_stop + 0.3 {
            // midpoint rule
            sum += b.reference(t + h / 2.0, tb).0 * h;
            t += h;
        }
        assert!((b.displacement(t, tb) - sum).norm() < 1e-9);
        assert_eq!(b.displacement(b.t_stop, tb), Vector2::zeros());
        let end = b.dq_stop * (tb / 2.0);
        assert!((b.displacement(b.t_stop + tb - 1e-12, tb) - end).norm() < 1e-9);
        assert_eq!(b.displacement(b.t_stop + 7.0, tb), end);
    }
}
