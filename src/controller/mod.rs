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
pub mod factors;
mod law;
pub mod learning;
pub mod loop_gains;
pub mod modes;
pub mod observer;
pub mod param_table;
pub mod params;
pub mod recovery;
pub mod sample;
pub mod stop;
pub mod supervisor;

use crate::dynamics::{sym_eigenvalues, Posture};
use crate::trajectory::table::{Limits, TableTrajectory};
use crate::trajectory::Desired;
use adaptation::{Regressor, Theta};
use evaluation::CycleIntegral;
use events::{Event, EventKind, Events};
use factors::Situation;
use law::Frame;
use learning::{LearningBuffer, Rates};
use loop_gains::{Gains, Monitor};
use modes::{AlphaSmoother, BetaExit, Mode};
use nalgebra::{Matrix2, Vector2};
use observer::Observer;
use params::Params;
use recovery::Homing;
use sample::Sample;
use serde::{Deserialize, Serialize};
use std::f64::consts::PI;
use std::sync::Arc;
use stop::{Braking, Latch, StopState, Why};
use supervisor::{Fault, Supervised};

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
    /// the loop delay the gains respected at this sample (loop_gains.rs), s
    pub loop_delay: f64,
    /// what happened this step; not part of the state
    #[serde(skip)]
    pub events: Events,
}

impl Command {
    /// A command for [`MultiModeController::step_into`] to overwrite: every field is written
    /// by a step.
    fn blank() -> Command {
        let zero = Vector2::zeros();
        Command {
            tau: zero,
            q_des: zero,
            dq_des: zero,
            alpha: 0.0,
            beta: 0.0,
            mode: Mode::SafetyStop,
            cycle: 0,
            r_par: 0.0,
            r_ort: 0.0,
            eta: 0.0,
            gamma: 0.0,
            e_norm: 0.0,
            lambda_min_l: 0.0,
            lambda_max_l: 0.0,
            k_norm: 0.0,
            d_norm: 0.0,
            tau_c_norm: 0.0,
            dq_h: zero,
            dq_ref: zero,
            tau_h: zero,
            tau_c: zero,
            fault: None,
            loop_delay: 0.0,
            events: Events::default(),
        }
    }
}

/// The controller's learned and running state. Everything the next step depends on is here,
/// so a snapshot of this struct is a complete FMU state.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct MultiModeController {
    params: Params,
    /// the desired trajectory when a table gives it (its spline, run at the task period in
    /// force); `None`: Eq 56 of `params.trajectory`. Shared, not copied, by a preview.
    table: Option<Arc<TableTrajectory>>,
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
    buffer: LearningBuffer,
    /// moving or stopped, the stop's brake, hold and fault, and a `resume`'s homing
    stop: StopState,
    last_trusted: Sample,
    /// the inputs of the last sample and its time, raw: whether an angle and a speed beyond
    /// their limits agree with each other (supervisor.rs)
    before: Option<supervisor::Before>,
    /// trajectory time minus controller time, set when `resume` re-anchors the phase
    phase_offset: f64,
    /// the `resume` input of the previous sample, for its rising edge
    resume_before: bool,
    /// θ̂, the estimated model of the leg (adaptation.rs); starts at the nominal robot
    theta: Theta,
    /// the parameters that sat on a bound after the last update (bit i: θ̂ i+1), so that each
    /// arrival at a bound is logged once
    at_bound: u16,
    /// the torque the estimated model does not explain, cancelled in patient-dominant mode
    /// (adapt only)
    observer: Observer,
    /// watches the loop for an oscillation that grows, and cuts the gains (adapt only)
    monitor: Monitor,
    /// the robot has moved since the run began: until then the run is in the stop it starts
    /// in, whose estimate is the nominal robot's, never yet checked against this leg (law.rs)
    moved: bool,
    /// the last sample's gains, reused while what they follow from is unchanged
    #[serde(skip)]
    gains_memo: GainsMemo,
    /// the estimate's nominal values and bounds, kept while the parameters hold
    #[serde(skip)]
    bounds_memo: BoundsMemo,
}

/// The nominal estimate and the projection's bounds of the parameters (adaptation.rs),
/// computed at the first sample that needs them and forgotten, like [`GainsMemo`], by any
/// change of the parameters through [`MultiModeController::params_mut`]. Not part of a
/// state, nor of a controller's value: any two compare equal.
#[derive(Debug, Clone, Copy, Default)]
struct BoundsMemo(Option<adaptation::Bounds>);

impl PartialEq for BoundsMemo {
    fn eq(&self, _: &BoundsMemo) -> bool {
        true
    }
}

impl BoundsMemo {
    /// The bounds of `p`, computed only if not known.
    fn bounds(&mut self, p: &Params) -> &adaptation::Bounds {
        self.0.get_or_insert_with(|| {
            adaptation::Bounds::around(&p.adaptation, &adaptation::parameters(&p.robot))
        })
    }
}

/// The gains of the last sample and what `loop_gains::gains` computed them from: h, the
/// monitor's delay, the start's caution and the parameters (any change of which, through
/// [`MultiModeController::params_mut`], forgets them). Most samples ask for the same gains
/// again, and the answer costs several `pow` and divisions. Not part of a state (a decoded
/// controller computes them afresh), and not part of a controller's value: any two compare
/// equal.
#[derive(Debug, Clone, Copy, Default)]
struct GainsMemo(Option<([u64; 4], Gains)>);

impl PartialEq for GainsMemo {
    fn eq(&self, _: &GainsMemo) -> bool {
        true
    }
}

impl GainsMemo {
    /// `loop_gains::gains(h, p, seen, start)`, computed only if its arguments changed.
    fn gains(&mut self, h: f64, p: &Params, seen: f64, start: loop_gains::Start) -> Gains {
        let key = [
            h.to_bits(),
            seen.to_bits(),
            start.delay.to_bits(),
            start.weight.to_bits(),
        ];
        match self.0 {
            Some((k, g)) if k == key => g,
            _ => {
                let g = loop_gains::gains(h, p, seen, start);
                self.0 = Some((key, g));
                g
            }
        }
    }
}

/// Tolerance for deciding that t has reached a cycle boundary: far below any sample time,
/// far above the rounding of t = k·h over a long run.
const TIME_EPS: f64 = 1e-7;

impl MultiModeController {
    /// A controller with the given parameters, on Eq 56, ready to run from `t0`. The
    /// parameters are checked first.
    pub fn new(params: Params, t0: f64) -> Result<Self, params::ParamError> {
        Self::on_table(params, None, t0)
    }

    /// A controller that follows `table` in place of Eq 56 (`None`: Eq 56), ready to run from
    /// `t0`. The parameters and the table against them are checked first.
    pub fn on_table(
        params: Params,
        table: Option<TableTrajectory>,
        t0: f64,
    ) -> Result<Self, params::ParamError> {
        let table = table.map(Arc::new);
        check(&params, table.as_deref())?;
        Ok(Self::with_buffer(
            params,
            table,
            t0,
            LearningBuffer::default(),
        ))
    }

    /// A controller whose parameters are not checked yet (an FMU in its instantiated state);
    /// `initialize` checks them and sizes the buffers.
    pub fn new_unchecked(params: Params, t0: f64) -> Self {
        Self::with_buffer(params, None, t0, LearningBuffer::default())
    }

    /// `new_unchecked`, with the learning buffers made from the allocation of `buffer`.
    fn with_buffer(
        params: Params,
        table: Option<Arc<TableTrajectory>>,
        t0: f64,
        buffer: LearningBuffer,
    ) -> Self {
        let q0 = Vector2::new(7.0 * PI / 36.0, -13.0 * PI / 36.0);
        let mut c = MultiModeController {
            theta: adaptation::parameters(&params.robot),
            at_bound: 0,
            observer: Observer::default(),
            monitor: Monitor::default(),
            moved: false,
            gains_memo: GainsMemo::default(),
            bounds_memo: BoundsMemo::default(),
            rates: Rates::new(0.0, &params, 1.0),
            l_last: params.l0,
            buffer: LearningBuffer::default(),
            params,
            table,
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
            stop: StopState::START,
            phase_offset: 0.0,
            resume_before: false,
            before: None,
            last_trusted: Sample {
                q: q0,
                dq: Vector2::zeros(),
                fh: Vector2::zeros(),
                resume: false,
            },
        };
        c.start_first_cycle();
        if c.validate().is_ok() {
            c.buffer = buffer.reset(c.period(), c.params.sample_time);
        }
        c
    }

    /// Check the parameters, size the learning buffers and start cycle 1 at `t0`. The buffers
    /// of the instantiated state are cleared and reused rather than replaced, so an instance
    /// never holds two sets of them (800 kB each at T = 10 s, 1 ms).
    pub fn initialize(&mut self, t0: f64) -> Result<(), params::ParamError> {
        self.validate()?;
        let buffer = std::mem::take(&mut self.buffer);
        let table = self.table.take();
        *self = Self::with_buffer(self.params, table, t0, buffer);
        Ok(())
    }

    /// Every parameter's rule, and the table trajectory's against them (check).
    pub fn validate(&self) -> Result<(), params::ParamError> {
        check(&self.params, self.table.as_deref())
    }

    /// The desired trajectory from now on: a table's spline, or Eq 56 (`None`). For an FMU
    /// before its initialization; `initialize` checks it.
    pub fn set_table(&mut self, table: Option<Arc<TableTrajectory>>) {
        self.table = table;
    }

    /// `self` becomes a copy of `source` (an FMU state saved or restored in memory), the
    /// learning buffers copied into the memory `self` already holds rather than allocated
    /// anew: they are 800 kB of the state. `source` lends its buffers out meanwhile and is as
    /// it was when this returns.
    pub fn copy_from(&mut self, source: &mut MultiModeController) {
        let lent = std::mem::take(&mut source.buffer);
        let mut buffer = std::mem::take(&mut self.buffer);
        buffer.clone_from(&lent);
        self.clone_from(source);
        self.buffer = buffer;
        source.buffer = lent;
    }

    /// The learning memory's size: one slot of K(t−T), D(t−T), τ_c(t−T) per controller sample
    /// of the task period in force (sized at initialization).
    pub fn learning_slots(&self) -> usize {
        self.buffer.len()
    }

    /// The table trajectory, if one replaces Eq 56.
    pub fn table(&self) -> Option<&TableTrajectory> {
        self.table.as_deref()
    }

    /// The task period in force, s: T on Eq 56, a table trajectory's period (its last t, or
    /// `trajectory_period`) otherwise. The cycles, their evaluation (Eq 4–5) and the learning
    /// memory (Eq 16) run on it.
    pub fn period(&self) -> f64 {
        match &self.table {
            Some(tr) => tr.period(),
            None => self.params.period,
        }
    }

    /// q_d, q̇_d and q̈_d of the desired trajectory at trajectory time t: Eq 56, or the
    /// table's spline, whose derivatives are its own (analytic).
    pub fn desired(&self, t: f64) -> Desired {
        match &self.table {
            Some(tr) => tr.at(t),
            None => self.params.trajectory.at(t),
        }
    }

    /// η_1, γ_1 from r_1 of Table 1 (Eq 14, 17 with η_0 = γ_0 = 0).
    fn start_first_cycle(&mut self) {
        self.cycle = 1;
        self.r_par = self.params.r1_par;
        self.r_ort = self.params.r1_ort;
        self.eta = 0.0;
        self.gamma = 0.0;
        self.adapt_to_evaluation(self.params.l_max);
    }

    /// The periodic adjustment of L and γ (Eq 14–17) happens in robot-dominant mode: it is
    /// applied when the cycle's evaluation calls for robot assistance (α(r_j) ≥ 0.5) and
    /// held otherwise, so a patient-dominant stretch does not erode the learned assistance.
    /// `l_max` bounds λ_max(L) as the loop's delay allows (loop_gains.rs).
    fn adapt_to_evaluation(&mut self, l_max: f64) {
        let p = &self.params;
        if modes::alpha(self.r_par, p.c, p.d) >= 0.5 {
            self.eta = assistance::next_eta(self.eta, self.r_par, p, l_max);
            self.gamma = learning::next_gamma(self.gamma, self.r_ort, p);
        }
        self.rates = Rates::new(self.gamma, &self.params, self.rates.scale());
    }

    pub fn params(&self) -> &Params {
        &self.params
    }

    /// Tunable parameters (the interface contract: a, b, c, d, the r-bounds, L0) may change between steps;
    /// the caller validates.
    pub fn params_mut(&mut self) -> &mut Params {
        self.gains_memo = GainsMemo::default();
        self.bounds_memo = BoundsMemo::default();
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
        self.stop.mode()
    }

    pub fn cycle(&self) -> u32 {
        self.cycle
    }

    /// How far t lies into the current task cycle, in periods. A step spans at most one
    /// period, so every t a master can reach from the last sample gives a value in [0, 2);
    /// anything else is a state that was not saved at t (a crafted FMU state, say), where
    /// closing the cycles in between would take as many iterations as there are periods.
    pub fn periods_into_cycle(&self, t: f64) -> f64 {
        (t - self.t0) / self.period() - (f64::from(self.cycle) - 1.0)
    }

    /// What the next step would command, without changing the state (initialization mode).
    /// The learning buffers are lent out for the copy rather than cloned.
    pub fn preview(&mut self, t: f64, x: &Sample) -> Command {
        let buffer = std::mem::take(&mut self.buffer);
        let mut probe = self.clone();
        self.buffer = buffer;
        probe.step(t, self.params.sample_time, x)
    }

    /// One sample at time t; the command is held over [t, t + h]. The stages run in the
    /// order of ARCHITECTURE.md (inside the controller): supervise, observe, close cycles,
    /// reference, factors, law, saturate, transition. The law reads the state as it was before
    /// the sample, so only the transition commits the new one; the stages before the law
    /// commit what the law must already see (the last trusted sample, the observer's sample,
    /// the cycles' evaluations, and a resume's re-anchored phase and cleared q̇_h).
    // Inlined, so that the 480-byte command is built where the caller keeps it instead of
    // being built here and copied out.
    #[inline]
    pub fn step(&mut self, t: f64, h: f64, input: &Sample) -> Command {
        let mut out = Command::blank();
        self.step_into(t, h, input, &mut out);
        out
    }

    /// [`MultiModeController::step`], the command written into `out` (the FMU's outputs), so
    /// that its 480 bytes are not built in one place and copied to another.
    pub fn step_into(&mut self, t: f64, h: f64, input: &Sample, out: &mut Command) {
        out.events = Events::default();
        let events = &mut out.events;
        let age = t - self.t0;
        if self.params.adapt {
            // before the gains of this sample: the leg's first answer dates the loop's delay
            self.monitor.first_answer(age, h, &input.dq);
        }
        let start = self.monitor.start(age, h, &self.params);
        let gains = self
            .gains_memo
            .gains(h, &self.params, self.monitor.seen(), start);
        if self.rates.scale() != gains.learn {
            self.rates = Rates::new(self.gamma, &self.params, gains.learn);
        }

        // Supervise, before anything uses the inputs.
        let sup = supervisor::supervise(
            t,
            input,
            &self.last_trusted,
            self.before.as_ref(),
            &self.stop,
            &self.params,
        );
        self.before = Some(sup.before);
        if sup.fault.is_none() {
            self.last_trusted = sup.x;
        }
        let x = sup.x;
        // the posture's sines and cosines, once for the whole sample
        let pose = Posture::new(&x.q);
        self.observe(&sup, &pose, &gains);
        self.advance_cycles(t, gains.l_max, events);

        let mut latch = Latch::of(&self.stop);
        let d = self.reference(t, input.resume, &sup, &mut latch);
        // Borrowed, not copied: the parameters are 576 bytes, and nothing below changes them.
        let p = &self.params;
        let e = d.q - x.q;
        let de = d.dq - x.dq;
        let e_norm = e.norm();
        let damping = sup.overspeed || matches!(self.stop.braking(), Braking::Damping { .. });
        if latch.supervise(sup.fault, e_norm, p.b, damping) {
            events.push(Event {
                t,
                kind: EventKind::FaultCleared { e_norm },
            });
        }

        let tau_h = p.robot.jacobian_at(&pose).transpose() * x.fh;
        let slot = self
            .buffer
            .index(t - self.t0 - (self.cycle - 1) as f64 * self.period());
        let situation = Situation {
            stopped: self.stop.is_stopped(),
            fault: latch.fault.is_some(),
            homing: latch.homing.is_some(),
            e_norm,
            fh: &x.fh,
            r_par: self.r_par,
        };
        let mut f = factors::factors(self.alpha, self.beta, t, &situation, p);
        let mut frame = Frame {
            t,
            x,
            e,
            de,
            dq_d: d.dq,
            ddq_d: self.table.as_ref().map(|_| d.ddq),
            tau_h,
            alpha: f.alpha,
            beta: f.beta,
            slot,
            brake_from: sup.brake_from,
            posture_trusted: sup.posture_trusted,
            overspeed: sup.overspeed,
            fault: latch.fault.is_some(),
            homing: situation.homing,
            pose,
            gains,
        };
        let mut mode = Mode::from_factors(f.alpha, f.beta);
        let mut law = law::law(&self.law_before(), &frame, mode, p);

        // Saturation: a demand beyond the limit stops the robot at once, this very sample.
        if latch.fault.is_none() {
            if let Some(fault) = supervisor::check_torque(&law.tau, p) {
                latch.fault = Some(fault);
                f = factors::forced_stop(self.beta, t, p);
                frame.alpha = f.alpha;
                frame.beta = f.beta;
                mode = Mode::SafetyStop;
                law = law::law(&self.law_before(), &frame, mode, p);
            }
        }
        let (tau, saturated) = law::saturate(&law.tau, p);

        let why = Why {
            e_norm,
            a: p.a,
            alpha: f.alpha,
            alpha_target: f.alpha_state.target(),
            r_par: self.r_par,
        };
        let now = stop::Previous {
            t,
            dq_ref: law.dq_ref,
            dq_d: frame.dq_d,
        };
        let next = stop::transition(&self.stop, mode, &latch, law.braking, now, &why);
        if let Some(reason) = next.switch {
            let kind = EventKind::ModeSwitch {
                from: self.stop.mode(),
                to: mode,
                reason,
            };
            events.push(Event { t, kind });
        }
        if let Some(fault) = next.new_fault {
            let kind = EventKind::SupervisorFault { fault };
            events.push(Event { t, kind });
        }

        // Commit.
        self.alpha = f.alpha_state;
        self.beta = f.beta_state;
        self.stop = next.state;
        if law.store {
            self.buffer.set(slot, law.learned);
        }
        if mode == Mode::RobotDominant {
            self.l_last = law.l;
        }
        self.moved |= mode != Mode::SafetyStop;
        if let Some((y, s)) = &law.regressor {
            // Adaptation runs in robot-dominant mode and in a stop that holds a trusted
            // posture, never on untrusted inputs or a saturated command; it is frozen in
            // patient-dominant mode, where the patient's own effort would be learned as a
            // model error (docs/silent-choices.md).
            let runs = match mode {
                Mode::RobotDominant => true,
                Mode::SafetyStop => matches!(law.braking, Braking::Held { .. }),
                Mode::PatientDominant => false,
            };
            if runs && sup.posture_trusted && !saturated && h > 0.0 && h.is_finite() {
                self.adapt(t, h, y, s, gains.adapt, events);
            }
        }
        // The loop's watch: only a trusted posture says how the leg answers the law, and in
        // patient-dominant mode the patient leads the leg, not the gains.
        if sup.posture_trusted && mode != Mode::PatientDominant {
            let known = loop_gains::loop_delay(h, &self.params, 0.0);
            let s = law.dq_ref - x.dq;
            if let Some(seen) = self.monitor.sample(t, h, &s, known) {
                let after = loop_gains::gains(h, &self.params, seen.delay, loop_gains::Start::NONE);
                let kind = EventKind::GainsLowered { seen, after };
                events.push(Event { t, kind });
            }
        }
        self.advance(h, mode, &tau, &tau_h, &x.fh, &d);
        // both from one hypot
        let (lambda_min_l, lambda_max_l) = sym_eigenvalues(&law.l);

        // Field by field: the events are already in place.
        out.tau = tau;
        out.q_des = d.q;
        out.dq_des = d.dq;
        out.alpha = f.alpha;
        out.beta = f.beta;
        out.mode = mode;
        out.cycle = self.cycle;
        out.r_par = self.r_par;
        out.r_ort = self.r_ort;
        out.eta = self.eta;
        out.gamma = self.gamma;
        out.e_norm = e_norm;
        out.lambda_min_l = lambda_min_l;
        out.lambda_max_l = lambda_max_l;
        out.k_norm = law.learned.k.norm();
        out.d_norm = law.learned.d.norm();
        out.tau_c_norm = law.tau_c.norm();
        out.dq_h = self.dq_h;
        out.dq_ref = law.dq_ref;
        out.tau_h = tau_h;
        out.tau_c = law.tau_c;
        out.fault = latch.fault;
        out.loop_delay = loop_gains::loop_delay(h, &self.params, self.monitor.seen());
    }

    /// What the law reads of the state before the sample (law.rs).
    fn law_before(&self) -> law::Before<'_> {
        law::Before {
            stop: &self.stop,
            dq_h: &self.dq_h,
            theta: &self.theta,
            buffer: &self.buffer,
            cycle: self.cycle,
            rates: &self.rates,
            eta: self.eta,
            l_last: &self.l_last,
            moved: self.moved,
            answered: self.monitor.answered(),
            residual: self.observer.residual(),
        }
    }

    /// The momentum observer takes the sample (adapt only); an untrusted posture restarts it.
    fn observe(&mut self, sup: &Supervised, pose: &Posture, gains: &Gains) {
        if self.params.adapt {
            if sup.posture_trusted {
                let gain = gains.observer;
                self.observer
                    .sample(&self.theta, pose, &sup.x.q, &sup.x.dq, gain);
            } else {
                self.observer.restart();
            }
        }
    }

    /// The reference of the sample: the path (Eq 56, or a table's spline) at the trajectory's
    /// phase, or the homing target after `resume` (recovery.rs). A rising edge of `resume` in
    /// a stop, with sane inputs, re-anchors the phase at the point of the path nearest the leg
    /// and starts the homing there (docs/paper-flaws.md #8).
    fn reference(&mut self, t: f64, resume: bool, sup: &Supervised, latch: &mut Latch) -> Desired {
        let edge = resume && !self.resume_before;
        self.resume_before = resume;
        if edge && self.stop.is_stopped() && sup.fault.is_none() {
            let q = &sup.x.q;
            let tau = recovery::nearest_phase(|tau| self.desired(tau).q, self.period(), q);
            self.phase_offset = tau - (t - self.t0);
            let path = self.desired(tau);
            latch.resume(Homing::start(t, q, &path.q, self.params.resume_speed));
            self.dq_h = Vector2::zeros();
        }
        let path = self.desired(t - self.t0 + self.phase_offset);
        latch.target(t, path)
    }

    /// The estimate's update over [t, t+h] from the reference term's Y and s (adaptation.rs),
    /// each arrival of a parameter at a bound logged once.
    /// `scale` is the loop's factor on every Γ (loop_gains.rs).
    fn adapt(
        &mut self,
        t: f64,
        h: f64,
        y: &Regressor,
        s: &Vector2<f64>,
        scale: f64,
        events: &mut Events,
    ) {
        let p = &self.params;
        let bounds = self.bounds_memo.bounds(p);
        let gains = if scale == 1.0 {
            p.adaptation
        } else {
            p.adaptation.scaled(scale)
        };
        let mask = adaptation::update_within(&mut self.theta, y, s, h, &gains, bounds);
        if mask & !self.at_bound == 0 {
            // no parameter arrived at a bound this sample: nothing to log
            self.at_bound = mask;
            return;
        }
        let mut logged = mask;
        for i in 0..adaptation::N {
            if mask & !self.at_bound & (1 << i) == 0 {
                continue;
            }
            let (lo, hi) = (bounds.lo[i], bounds.hi[i]);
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

    /// What runs on over [t, t+h] under the command τ: the observer's torque, q̇_h of Eq 20
    /// and the cycle's evaluation integral (Eq 4–5).
    fn advance(
        &mut self,
        h: f64,
        mode: Mode,
        tau: &Vector2<f64>,
        tau_h: &Vector2<f64>,
        fh: &Vector2<f64>,
        d: &Desired,
    ) {
        let p = &self.params;
        // In a stop the patient's torque is neutralised (τ_c + τ_h = 0), so it is not
        // remembered as a speed demand: q̇_h relaxes to zero.
        let drive = if mode == Mode::SafetyStop {
            Vector2::zeros()
        } else {
            *tau_h
        };
        if p.adapt && h > 0.0 && h.is_finite() {
            self.observer.apply(&(tau + tau_h), h);
        }
        if h > 0.0 && h.is_finite() {
            self.dq_h = admittance::advance(&self.dq_h, &drive, &p.m_im, &p.b_im, h);
            // Eq 4–5: ẋ_d = J(q_d)·q̇_d, with Eq 56's q̇_d or a table spline's own derivative
            // (docs/silent-choices.md)
            let xd_dot = p.robot.jacobian(&d.q) * d.dq;
            self.integral.add(fh, &xd_dot, h);
        }
    }

    /// Close every cycle that ended before t: r_j from the cycle just ended (Eq 4–5,
    /// docs/paper-flaws.md #5), then η_j and γ_j.
    fn advance_cycles(&mut self, t: f64, l_max: f64, events: &mut Events) {
        let period = self.period();
        while t - self.t0 >= self.cycle as f64 * period - TIME_EPS {
            let (r_par, r_ort) = self.integral.finish(period);
            self.r_par = r_par;
            self.r_ort = r_ort;
            self.cycle += 1;
            self.adapt_to_evaluation(l_max);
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
}

/// The parameters' rules, then the trajectory's: without a table `trajectory_period` must be 0;
/// with one, the spline runs at the period in force (`trajectory_period`, or the table's own),
/// that period is a whole number of samples (the learning memory's slots, at most
/// [`params::MAX_SAMPLES_PER_PERIOD`]), and the path keeps within the supervisor's joint range
/// and speed limit. A table's refusal names `trajectory` (or `trajectory_period` when that set
/// the period) and says the file and where in it.
pub fn check(p: &Params, table: Option<&TableTrajectory>) -> Result<(), params::ParamError> {
    p.validate()?;
    let refuse = |name: &'static str, rule: String| Err(params::ParamError { name, rule });
    let Some(tr) = table else {
        if p.trajectory_period != 0.0 {
            return refuse(
                "trajectory_period",
                format!(
                    "time-scales a trajectory table, and trajectory = \"\" (Eq 56, whose period \
                     T and qd_omega set): must be 0, is {}",
                    p.trajectory_period
                ),
            );
        }
        return Ok(());
    };
    tr.well_formed()
        .or_else(|rule| refuse("trajectory", rule))?;
    let (name, period) = if p.trajectory_period > 0.0 {
        ("trajectory_period", p.trajectory_period)
    } else {
        ("trajectory", tr.table_period())
    };
    if tr.period() != period {
        return refuse(
            name,
            format!(
                "{}: the trajectory runs at a period of {} s, not the period in force {period} s",
                tr.file(),
                tr.period()
            ),
        );
    }
    if let Some(rule) = params::period_rule(period, p.sample_time) {
        return refuse(
            name,
            TableTrajectory::period_error(tr.file(), period, rule).to_string(),
        );
    }
    let limits = Limits {
        q_min: p.q_min,
        q_max: p.q_max,
        dq_max: p.dq_max,
    };
    tr.check(&limits)
        .or_else(|e| refuse("trajectory", e.to_string()))
}

#[cfg(test)]
mod tests {
    use super::*;
    use events::Reason;

    fn sample(q: Vector2<f64>, fh: Vector2<f64>, resume: bool) -> Sample {
        Sample {
            q,
            dq: Vector2::zeros(),
            fh,
            resume,
        }
    }

    fn reasons(c: &Command) -> Vec<Reason> {
        c.events
            .iter()
            .filter_map(|e| match e.kind {
                EventKind::ModeSwitch { reason, .. } => Some(reason),
                _ => None,
            })
            .collect()
    }

    /// A supervisor stop (a force beyond F_h,max), then `resume`: with sane inputs its rising
    /// edge clears the fault and starts the homing, and the robot leaves the stop for the
    /// resume's reason; with the force still too high it clears nothing.
    #[test]
    fn resume_clears_a_supervisor_stop_only_with_sane_inputs() {
        let p = Params::default();
        let q = p.trajectory.at(0.0).q + Vector2::new(0.2, 0.0);
        let push = Vector2::new(p.fh_max * 2.0, 0.0);
        let mut c = MultiModeController::new(p, 0.0).unwrap();
        let cmd = c.step(0.0, 1e-3, &sample(q, push, false));
        assert!(matches!(cmd.fault, Some(Fault::Force { .. })));
        assert_eq!(cmd.mode, Mode::SafetyStop);

        let mut refused = c.clone();
        let cmd = refused.step(1e-3, 1e-3, &sample(q, push, true));
        assert!(cmd.fault.is_some(), "bad inputs: the stop holds");
        assert_eq!(refused.stop.homing(), None);
        assert_eq!(cmd.mode, Mode::SafetyStop);

        let cmd = c.step(1e-3, 1e-3, &sample(q, Vector2::zeros(), true));
        assert_eq!(cmd.fault, None);
        assert!(c.stop.homing().is_some(), "homing");
        assert_eq!(cmd.q_des, q, "the homing starts at the leg");
        assert_eq!(cmd.mode, Mode::RobotDominant);
        assert_eq!(reasons(&cmd), vec![Reason::Resume]);
        // held high, `resume` is no new edge
        let before = c.phase_offset;
        c.step(2e-3, 1e-3, &sample(q, Vector2::zeros(), true));
        assert_eq!(c.phase_offset, before);
    }

    /// The state's fault and mode come from one enum: a fault while moving stops the robot
    /// this very sample, with the supervisor as the reason.
    #[test]
    fn a_fault_while_moving_stops_at_once() {
        let p = Params::default();
        let mut c = MultiModeController::new(p, 0.0).unwrap();
        let q = p.trajectory.at(0.0).q;
        let mut t = 0.0;
        while c.mode() == Mode::SafetyStop && t < 1.0 {
            c.step(t, 1e-3, &sample(q, Vector2::zeros(), false));
            t += 1e-3;
        }
        assert_ne!(c.mode(), Mode::SafetyStop, "on the path, Eq 8 lets go");
        let mut bad = sample(q, Vector2::zeros(), false);
        bad.dq[0] = f64::NAN;
        let cmd = c.step(t, 1e-3, &bad);
        assert_eq!(cmd.mode, Mode::SafetyStop);
        assert!(matches!(
            reasons(&cmd)[..],
            [Reason::Supervisor(Fault::NonFinite { input: 2 })]
        ));
        assert!(matches!(c.stop, StopState::Stopped { fault: Some(_), .. }));
    }
}
