//! The closed loop in one process: controller + virtual patient + leg, coupled as an FMI master
//! couples the two FMUs (the interface contract, Gauss–Seidel): the leg's outputs at t go to the controller,
//! the controller's command for [t, t+h] goes to the leg, then the leg steps. Or Jacobi, as
//! libcosim's fixed-step algorithm and a parallel container couple them: both step from the
//! values of the communication point, so the leg applies over [t, t+h] the command the
//! controller computed at t − h.
//!
//! It stays beside the FMU masters (rehab-cosim's) because it is the same loop without FMI:
//! the tests that run hundreds of legs for minutes of simulated time
//! (tests/closed_loop/any_leg.rs, tests/closed_loop/slow_loops.rs) run here at in-process
//! speed, on legs whose every property the tests set, and with readings a test can tamper with
//! between the leg and the controller ([`ClosedLoop::step_reading`]), which no FMU exposes.
//! tests/fmus/fmu_cosim.rs holds the FMUs' run to this loop's digits.

use crate::controller::params::{ParamError, Params};
use crate::controller::sample::Sample;
use crate::controller::{Command, MultiModeController};
use crate::plant::leg::Leg;
use crate::plant::patient::Target;
use crate::plant::scenario::Scenario;
use nalgebra::Vector2;

/// One communication point: the leg's outputs at t and the command computed from them.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Record {
    pub t: f64,
    pub q: Vector2<f64>,
    pub dq: Vector2<f64>,
    pub fh: Vector2<f64>,
    pub x: Vector2<f64>,
    /// the `resume` input as the master set it for this step
    pub resume: bool,
    pub cmd: Command,
}

/// How the master passes values between the two FMUs.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Coupling {
    /// the leg steps on the command just computed (the interface contract's loop)
    #[default]
    GaussSeidel,
    /// both step on the values of the communication point: the leg on the command of the
    /// step before (at t = 0, the controller's initial outputs)
    Jacobi,
}

#[derive(Clone)]
pub struct ClosedLoop {
    pub controller: MultiModeController,
    pub leg: Leg,
    pub h: f64,
    pub t0: f64,
    pub k: u64,
    /// the `resume` input as the master sets it
    pub resume: bool,
    pub coupling: Coupling,
    /// the command the leg applies next under Jacobi coupling
    held: Option<Command>,
}

impl ClosedLoop {
    pub fn new(params: Params, scenario: Scenario, h: f64) -> Result<ClosedLoop, ParamError> {
        let leg = Leg::new(params.robot, scenario, 0.0);
        Self::with_leg(params, leg, h)
    }

    /// The controller with `params` on a leg of its own (another robot, joints, sensors).
    pub fn with_leg(params: Params, leg: Leg, h: f64) -> Result<ClosedLoop, ParamError> {
        let controller = MultiModeController::new(params, 0.0)?;
        Ok(Self::coupling(controller, leg, h))
    }

    fn coupling(controller: MultiModeController, leg: Leg, h: f64) -> ClosedLoop {
        ClosedLoop {
            controller,
            leg,
            h,
            t0: 0.0,
            k: 0,
            resume: false,
            coupling: Coupling::GaussSeidel,
            held: None,
        }
    }

    /// `controller` (ready to run from t = 0, on any trajectory) on `leg`. The leg is first
    /// shown the controller's initial target, as a master passes the controller's outputs of
    /// initialization mode on to the leg: its patient's first force is towards the
    /// controller's q_d(0), whatever the trajectory (`with_leg`'s leg starts on Eq 56's).
    pub fn on(mut controller: MultiModeController, mut leg: Leg, h: f64) -> ClosedLoop {
        let read = leg.reading();
        let first = controller.preview(
            0.0,
            &Sample {
                q: read.q,
                dq: read.dq,
                fh: read.fh,
                resume: false,
            },
        );
        leg.target = Target {
            q: first.q_des,
            dq: first.dq_des,
        };
        leg.sample_force();
        leg.restart_sensor();
        Self::coupling(controller, leg, h)
    }

    /// The same loop, coupled `coupling`.
    pub fn coupled(mut self, coupling: Coupling) -> ClosedLoop {
        self.coupling = coupling;
        self
    }

    pub fn time(&self) -> f64 {
        self.t0 + self.k as f64 * self.h
    }

    /// One communication step.
    pub fn step(&mut self) -> Record {
        self.step_reading(|_| {})
    }

    /// One communication step in which the controller reads what `tamper` makes of the leg's
    /// outputs (a faulty sensor; the leg itself is untouched). The record holds the readings
    /// as tampered.
    pub fn step_reading(&mut self, tamper: impl FnOnce(&mut Sample)) -> Record {
        let t = self.time();
        let read = self.leg.reading();
        let mut sample = Sample {
            q: read.q,
            dq: read.dq,
            fh: read.fh,
            resume: self.resume,
        };
        tamper(&mut sample);
        let applied = match self.coupling {
            Coupling::GaussSeidel => None,
            // the controller's outputs at the first point are those of initialization: the
            // command for the leg as it starts
            Coupling::Jacobi => Some(match self.held {
                Some(c) => c,
                None => self.controller.preview(t, &sample),
            }),
        };
        let cmd = self.controller.step(t, self.h, &sample);
        if self.coupling == Coupling::Jacobi {
            self.held = Some(cmd);
        }
        let applied = applied.unwrap_or(cmd);
        let rec = Record {
            t,
            resume: self.resume,
            q: sample.q,
            dq: sample.dq,
            fh: sample.fh,
            x: self.leg.end_point(),
            cmd,
        };
        self.leg.tau = applied.tau;
        self.leg.target = Target {
            q: applied.q_des,
            dq: applied.dq_des,
        };
        // The leg's clock is the master's communication point, as an FMU's is.
        self.leg.t = t;
        self.leg.step(self.h);
        self.k += 1;
        rec
    }

    /// Run until `stop`, handing every record to `each`.
    pub fn run_until(&mut self, stop: f64, mut each: impl FnMut(&Record)) {
        while self.time() < stop - 0.5 * self.h {
            let r = self.step();
            each(&r);
        }
    }
}

/// Every record of a run of `scenario` with `params` from 0 to `stop`.
pub fn simulate(
    params: Params,
    scenario: Scenario,
    h: f64,
    stop: f64,
) -> Result<Vec<Record>, ParamError> {
    let mut sim = ClosedLoop::new(params, scenario, h)?;
    let mut out = Vec::with_capacity((stop / h) as usize + 1);
    sim.run_until(stop, |r| out.push(*r));
    Ok(out)
}
