//! No heap allocation after initialization: every call of a communication step —
//! fmi2SetReal, fmi2SetInteger, fmi2SetBoolean, fmi2DoStep, fmi2GetReal, fmi2GetInteger,
//! fmi2GetBoolean on both FMUs — is counted by a global allocator over the paper's whole run
//! (every mode and every switch between them), a resume and a supervisor stop; on Eq 56 and on
//! a trajectory table (the spline is evaluated in place, from the state).
//!
//! Run with `--nocapture` to see the per-mode table.

mod alloc_ffi;

use alloc_ffi::{allocations, Fmu, CONTROLLER_TO_LEG, LEG_TO_CONTROLLER};
use fmi_import::ffi::{fmi2False, fmi2True};
use fmi_import::Status;

const H: f64 = 1e-3;
const MODES: [&str; 3] = ["safety-stop", "robot-dominant", "patient-dominant"];

/// The two FMUs coupled Gauss–Seidel, with every buffer allocated up front.
struct Loop {
    ctrl: Fmu,
    leg: Fmu,
    leg_out: [u32; 6],
    ctrl_in: [u32; 6],
    ctrl_out: [u32; 6],
    leg_in: [u32; 6],
    /// every other Real output a recording master reads
    diagnostics: [u32; 16],
    ints: [u32; 2],
    resume: [u32; 1],
    stop_flag: [u32; 1],
    k: u64,
}

/// What one step did, for the accounting.
struct Step {
    mode: i32,
    allocations: u64,
    status: Status,
}

impl Loop {
    fn new(logging_on: bool) -> Loop {
        Self::on(logging_on, "")
    }

    /// The loop with the controller's `trajectory` parameter set ("": Eq 56).
    fn on(logging_on: bool, trajectory: &str) -> Loop {
        let ctrl = Fmu::instantiate("RehabController", logging_on);
        if !trajectory.is_empty() {
            let s = ctrl
                .inst
                .set_string(&[ctrl.vr("trajectory")], &[trajectory])
                .unwrap();
            assert_eq!(s, Status::Ok, "{}", ctrl.log.last_message());
        }
        let leg = Fmu::instantiate("Leg2Dof", logging_on);
        ctrl.initialize(0.0, None);
        leg.initialize(0.0, None);
        Loop {
            leg_out: leg.vrs(LEG_TO_CONTROLLER),
            ctrl_in: ctrl.vrs(LEG_TO_CONTROLLER),
            ctrl_out: ctrl.vrs(CONTROLLER_TO_LEG),
            leg_in: leg.vrs(CONTROLLER_TO_LEG),
            diagnostics: ctrl.vrs([
                "alpha",
                "beta",
                "r_par",
                "r_ort",
                "eta",
                "gamma",
                "e_norm",
                "lambda_min_L",
                "lambda_max_L",
                "K_norm",
                "D_norm",
                "tauc_norm",
                "dq_h1",
                "dq_h2",
                "dq_ref1",
                "dq_ref2",
            ]),
            ints: ctrl.vrs(["mode", "cycle"]),
            resume: ctrl.vrs(["resume"]),
            stop_flag: ctrl.vrs(["supervisor_stop"]),
            ctrl,
            leg,
            k: 0,
        }
    }

    fn time(&self) -> f64 {
        self.k as f64 * H
    }

    /// One communication step. `glitch` replaces the measured q1 the controller reads.
    fn step(&mut self, resume: bool, glitch: Option<f64>) -> Step {
        let t = self.time();
        let mut x = [0.0; 6];
        let mut u = [0.0; 6];
        let mut diag = [0.0; 16];
        let mut ints = [0; 2];
        let mut flag = [0; 1];
        let before = allocations();
        self.leg.get_real(&self.leg_out, &mut x);
        if let Some(q1) = glitch {
            x[0] = q1;
        }
        self.ctrl.set_real(&self.ctrl_in, &x);
        self.ctrl
            .set_boolean(&self.resume, &[if resume { fmi2True } else { fmi2False }]);
        // Neither model has an Integer input; the empty call still runs the layer's checks.
        self.ctrl.set_integer(&[], &[]);
        let status = self.ctrl.do_step(t, H);
        self.ctrl.get_real(&self.ctrl_out, &mut u);
        self.ctrl.get_real(&self.diagnostics, &mut diag);
        self.ctrl.get_integer(&self.ints, &mut ints);
        self.ctrl.get_boolean(&self.stop_flag, &mut flag);
        self.leg.set_real(&self.leg_in, &u);
        let _ = self.leg.do_step(t, H); // checked inside
        let allocations = allocations() - before;
        self.k += 1;
        Step {
            mode: ints[0],
            allocations,
            status,
        }
    }
}

#[derive(Default)]
struct Tally {
    steps: [u64; 3],
    allocations: [u64; 3],
    switches: u64,
    warnings: u64,
    /// steps in which the controller logged something, and their allocations
    logged_steps: u64,
    logged_allocations: u64,
}

impl Tally {
    fn add(&mut self, s: &Step, previous_mode: &mut i32, lines_before: u64, lines_after: u64) {
        let m = s.mode as usize;
        self.steps[m] += 1;
        self.allocations[m] += s.allocations;
        if s.mode != *previous_mode {
            self.switches += 1;
            *previous_mode = s.mode;
        }
        if s.status == Status::Warning {
            self.warnings += 1;
        }
        if lines_after > lines_before {
            self.logged_steps += 1;
            self.logged_allocations += s.allocations;
        }
    }

    fn print(&self, title: &str) {
        println!("{title}");
        println!("  mode               steps  allocations");
        for (m, name) in MODES.iter().enumerate() {
            println!(
                "  {:<17} {:>6}  {:>11}",
                name, self.steps[m], self.allocations[m]
            );
        }
        println!(
            "  mode switches {}, supervisor warnings {}, steps that logged {} ({} allocations)",
            self.switches, self.warnings, self.logged_steps, self.logged_allocations
        );
    }
}

/// The paper's 280 s, then 10 s after a `resume` request, then a non-finite measurement (a
/// supervisor stop) and 10 s more with a second resume.
fn run(l: &mut Loop) -> Tally {
    let mut tally = Tally::default();
    let mut mode = 0;
    let mut go = |l: &mut Loop, resume: bool, glitch: Option<f64>, tally: &mut Tally| {
        let before = l.ctrl.log.lines.get();
        let s = l.step(resume, glitch);
        tally.add(&s, &mut mode, before, l.ctrl.log.lines.get());
    };
    while l.time() < 280.0 - 0.5 * H {
        go(l, false, None, &mut tally);
    }
    while l.time() < 290.0 - 0.5 * H {
        go(l, true, None, &mut tally);
    }
    go(l, false, Some(f64::NAN), &mut tally);
    while l.time() < 295.0 - 0.5 * H {
        go(l, false, None, &mut tally);
    }
    while l.time() < 300.0 - 0.5 * H {
        go(l, true, None, &mut tally);
    }
    tally
}

#[test]
fn a_communication_step_allocates_nothing_in_any_mode() {
    let mut l = Loop::new(false);
    let tally = run(&mut l);
    tally.print("logging off (fmi2Instantiate with loggingOn = fmi2False):");
    for (m, name) in MODES.iter().enumerate() {
        assert!(
            tally.steps[m] >= 1000,
            "the run should spend a while in {name}: {} steps",
            tally.steps[m]
        );
        assert_eq!(
            tally.allocations[m], 0,
            "{name} steps allocated {} times",
            tally.allocations[m]
        );
    }
    assert!(tally.switches >= 6, "{} mode switches", tally.switches);
    assert!(tally.warnings >= 1, "the glitch should stop the robot");
    // Nothing was enabled, so nothing reached the logger (errors would have, and failed).
    assert_eq!(l.ctrl.log.lines.get(), 0, "{}", l.ctrl.log.last_message());
}

#[test]
fn with_log_events_on_the_fmu_still_allocates_nothing() {
    // The lines are formatted on the stack and handed to the logger callback; this test's
    // callback only counts them, so every allocation counted would be the FMU's.
    let mut l = Loop::new(false);
    l.ctrl
        .enable_log_categories(&[c"logEvents", c"logStatusWarning"]);
    l.leg
        .enable_log_categories(&[c"logEvents", c"logStatusWarning"]);
    let tally = run(&mut l);
    tally.print("logEvents and logStatusWarning on:");
    println!(
        "  {} lines logged by the controller, {} of them events",
        l.ctrl.log.lines.get(),
        l.ctrl.log.events.get()
    );
    assert!(
        tally.logged_steps >= 6 + 28,
        "mode switches and cycle starts are logged: {} steps logged",
        tally.logged_steps
    );
    assert_eq!(l.ctrl.log.warnings.get(), tally.warnings);
    assert_eq!(tally.allocations, [0; 3], "allocations per mode");
}

#[test]
fn with_every_category_on_call_traces_allocate_nothing_either() {
    let mut l = Loop::new(true);
    let tally = run(&mut l);
    tally.print("loggingOn = fmi2True (every category, logAll traces each call):");
    println!(
        "  {} lines logged by the controller",
        l.ctrl.log.lines.get()
    );
    // Each step traces at least the eight calls the controller receives.
    assert!(l.ctrl.log.lines.get() >= 8 * tally.steps.iter().sum::<u64>());
    assert_eq!(tally.allocations, [0; 3]);
}

#[test]
fn on_a_trajectory_table_a_step_allocates_nothing_either() {
    let gait = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("trajectories/gait.csv");
    let mut l = Loop::on(false, gait.to_str().unwrap());
    let tally = run(&mut l);
    tally.print("on gait.csv (trajectory = <the repository's trajectories/gait.csv>):");
    for (m, name) in MODES.iter().enumerate() {
        assert!(tally.steps[m] >= 1000, "{name}: {} steps", tally.steps[m]);
    }
    assert!(tally.switches >= 6, "{} mode switches", tally.switches);
    assert_eq!(tally.allocations, [0; 3], "allocations per mode");
}
