//! No heap allocation after initialization, through either FMI version's C ABI: every call of
//! a communication step — fmi2SetReal, fmi2SetInteger, fmi2SetBoolean, fmi2DoStep,
//! fmi2GetReal, fmi2GetInteger, fmi2GetBoolean on both FMUs, and the same calls of FMI 3.0
//! (fmi3SetFloat64, fmi3SetInt32, fmi3SetBoolean, fmi3DoStep, fmi3GetFloat64, fmi3GetInt32,
//! fmi3GetBoolean) — is counted by a global allocator (per thread) over the paper's whole run
//! (every mode and every switch between them), a resume and a supervisor stop; on Eq 56 and
//! on a trajectory table (the spline is evaluated in place, from the state).
//!
//! One loop and one set of checks, run once per version ([`Face`]): the FMI 2.0 functions of
//! the rlib and the FMI 3.0 functions the product's library exports beside them
//! (`rehab_fmu::fmi3_functions()`), both driven in-process by fmi-import.
//!
//! Run with `--nocapture` to see the per-mode table.

mod alloc_ffi;

use alloc_ffi::fmi3::Fmu3;
use alloc_ffi::{allocations, check, Fmu, Log, CONTROLLER_TO_LEG, LEG_TO_CONTROLLER};
use fmi_import::ffi::{fmi2False, fmi2True};
use fmi_import::Status;
use std::ffi::{c_int, CStr};

const H: f64 = 1e-3;
const MODES: [&str; 3] = ["safety-stop", "robot-dominant", "patient-dominant"];

/// One instance as a communication step drives it, through one FMI version's functions;
/// every call's status is checked inside, the step's status returned.
trait Face: Sized {
    /// How the version's instantiation says "logging off" and "logging on", for the titles.
    const LOGGING_OFF: &'static str;
    const LOGGING_ON: &'static str;
    /// The version's Boolean (`fmi2Boolean`, C's `bool`).
    type Bool: Copy + Default;

    fn boolean(on: bool) -> Self::Bool;
    fn instantiate(identifier: &str, logging_on: bool) -> Self;
    fn vrs<const N: usize>(&self, names: [&str; N]) -> [u32; N];
    fn set_string(&self, vr: u32, value: &str);
    fn initialize(&self);
    fn enable_log_categories(&self, categories: &[&CStr]);
    fn log(&self) -> &Log;
    fn get_real(&self, vr: &[u32], v: &mut [f64]);
    fn set_real(&self, vr: &[u32], v: &[f64]);
    fn get_integer(&self, vr: &[u32], v: &mut [i32]);
    fn set_integer(&self, vr: &[u32], v: &[i32]);
    fn get_boolean(&self, vr: &[u32], v: &mut [Self::Bool]);
    fn set_boolean(&self, vr: &[u32], v: &[Self::Bool]);
    fn do_step(&self, t: f64, h: f64) -> Status;
}

impl Face for Fmu {
    const LOGGING_OFF: &'static str = "fmi2Instantiate with loggingOn = fmi2False";
    const LOGGING_ON: &'static str = "loggingOn = fmi2True";
    type Bool = c_int;

    fn boolean(on: bool) -> c_int {
        if on {
            fmi2True
        } else {
            fmi2False
        }
    }
    fn instantiate(identifier: &str, logging_on: bool) -> Fmu {
        Fmu::instantiate(identifier, logging_on)
    }
    fn vrs<const N: usize>(&self, names: [&str; N]) -> [u32; N] {
        Fmu::vrs(self, names)
    }
    fn set_string(&self, vr: u32, value: &str) {
        let s = self.inst.set_string(&[vr], &[value]).unwrap();
        check(s, "fmi2SetString", &self.log);
    }
    fn initialize(&self) {
        Fmu::initialize(self, 0.0, None);
    }
    fn enable_log_categories(&self, categories: &[&CStr]) {
        Fmu::enable_log_categories(self, categories);
    }
    fn log(&self) -> &Log {
        &self.log
    }
    fn get_real(&self, vr: &[u32], v: &mut [f64]) {
        Fmu::get_real(self, vr, v);
    }
    fn set_real(&self, vr: &[u32], v: &[f64]) {
        Fmu::set_real(self, vr, v);
    }
    fn get_integer(&self, vr: &[u32], v: &mut [i32]) {
        Fmu::get_integer(self, vr, v);
    }
    fn set_integer(&self, vr: &[u32], v: &[i32]) {
        Fmu::set_integer(self, vr, v);
    }
    fn get_boolean(&self, vr: &[u32], v: &mut [c_int]) {
        Fmu::get_boolean(self, vr, v);
    }
    fn set_boolean(&self, vr: &[u32], v: &[c_int]) {
        Fmu::set_boolean(self, vr, v);
    }
    fn do_step(&self, t: f64, h: f64) -> Status {
        Fmu::do_step(self, t, h)
    }
}

impl Face for Fmu3 {
    const LOGGING_OFF: &'static str = "fmi3InstantiateCoSimulation with loggingOn = false";
    const LOGGING_ON: &'static str = "loggingOn = true";
    type Bool = bool;

    fn boolean(on: bool) -> bool {
        on
    }
    fn instantiate(identifier: &str, logging_on: bool) -> Fmu3 {
        Fmu3::instantiate(identifier, logging_on)
    }
    fn vrs<const N: usize>(&self, names: [&str; N]) -> [u32; N] {
        Fmu3::vrs(self, names)
    }
    fn set_string(&self, vr: u32, value: &str) {
        let s = self.inst.set_string(&[vr], &[value]).unwrap();
        check(s, "fmi3SetString", &self.log);
    }
    fn initialize(&self) {
        Fmu3::initialize(self, 0.0, None);
    }
    fn enable_log_categories(&self, categories: &[&CStr]) {
        let names: Vec<&str> = categories.iter().map(|c| c.to_str().unwrap()).collect();
        let s = self.inst.set_debug_logging(true, &names).unwrap();
        check(s, "fmi3SetDebugLogging", &self.log);
    }
    fn log(&self) -> &Log {
        &self.log
    }
    fn get_real(&self, vr: &[u32], v: &mut [f64]) {
        check(self.inst.get_float64(vr, v), "fmi3GetFloat64", &self.log);
    }
    fn set_real(&self, vr: &[u32], v: &[f64]) {
        check(self.inst.set_float64(vr, v), "fmi3SetFloat64", &self.log);
    }
    fn get_integer(&self, vr: &[u32], v: &mut [i32]) {
        check(self.inst.get_int32(vr, v), "fmi3GetInt32", &self.log);
    }
    fn set_integer(&self, vr: &[u32], v: &[i32]) {
        check(self.inst.set_int32(vr, v), "fmi3SetInt32", &self.log);
    }
    fn get_boolean(&self, vr: &[u32], v: &mut [bool]) {
        check(self.inst.get_boolean(vr, v), "fmi3GetBoolean", &self.log);
    }
    fn set_boolean(&self, vr: &[u32], v: &[bool]) {
        check(self.inst.set_boolean(vr, v), "fmi3SetBoolean", &self.log);
    }
    fn do_step(&self, t: f64, h: f64) -> Status {
        let s = self.inst.do_step(t, h, true).status;
        check(s, "fmi3DoStep", &self.log);
        s
    }
}

/// The two FMUs coupled Gauss–Seidel, with every buffer allocated up front.
struct Loop<F: Face> {
    ctrl: F,
    leg: F,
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

impl<F: Face> Loop<F> {
    fn new(logging_on: bool) -> Loop<F> {
        Self::on(logging_on, "")
    }

    /// The loop with the controller's `trajectory` parameter set ("": Eq 56).
    fn on(logging_on: bool, trajectory: &str) -> Loop<F> {
        let ctrl = F::instantiate("RehabController", logging_on);
        if !trajectory.is_empty() {
            let [vr] = ctrl.vrs(["trajectory"]);
            ctrl.set_string(vr, trajectory);
        }
        let leg = F::instantiate("Leg2Dof", logging_on);
        ctrl.initialize();
        leg.initialize();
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
        let mut flag = [F::Bool::default(); 1];
        let (c, l) = (&self.ctrl, &self.leg);
        let before = allocations();
        l.get_real(&self.leg_out, &mut x);
        if let Some(q1) = glitch {
            x[0] = q1;
        }
        c.set_real(&self.ctrl_in, &x);
        c.set_boolean(&self.resume, &[F::boolean(resume)]);
        // Neither model has an Integer input; the empty call still runs the layer's checks.
        c.set_integer(&[], &[]);
        let status = c.do_step(t, H);
        c.get_real(&self.ctrl_out, &mut u);
        c.get_real(&self.diagnostics, &mut diag);
        c.get_integer(&self.ints, &mut ints);
        c.get_boolean(&self.stop_flag, &mut flag);
        l.set_real(&self.leg_in, &u);
        let _ = l.do_step(t, H); // checked inside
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

    /// Every mode was visited for a while and none of its steps allocated; the modes switched
    /// back and forth and the glitch stopped the robot.
    #[track_caller]
    fn assert_allocation_free(&self) {
        for (m, name) in MODES.iter().enumerate() {
            assert!(
                self.steps[m] >= 1000,
                "the run should spend a while in {name}: {} steps",
                self.steps[m]
            );
            assert_eq!(
                self.allocations[m], 0,
                "{name} steps allocated {} times",
                self.allocations[m]
            );
        }
        assert!(self.switches >= 6, "{} mode switches", self.switches);
        assert!(self.warnings >= 1, "the glitch should stop the robot");
    }
}

/// The paper's 280 s, then 10 s after a `resume` request, then a non-finite measurement (a
/// supervisor stop) and 10 s more with a second resume.
fn run<F: Face>(l: &mut Loop<F>) -> Tally {
    let mut tally = Tally::default();
    let mut mode = 0;
    let mut go = |l: &mut Loop<F>, resume: bool, glitch: Option<f64>, tally: &mut Tally| {
        let before = l.ctrl.log().lines.get();
        let s = l.step(resume, glitch);
        tally.add(&s, &mut mode, before, l.ctrl.log().lines.get());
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

fn logging_off<F: Face>() {
    let mut l = Loop::<F>::new(false);
    let tally = run(&mut l);
    tally.print(&format!("logging off ({}):", F::LOGGING_OFF));
    tally.assert_allocation_free();
    // Nothing was enabled, so nothing reached the logger (errors would have, and failed).
    for fmu in [&l.ctrl, &l.leg] {
        let log = fmu.log();
        assert_eq!(log.lines.get(), 0, "{}", log.last_message());
    }
}

fn log_events_on<F: Face>() {
    // The lines are formatted in the buffer the logger reserved at instantiation and handed
    // to the logger callback; this test's callback only counts them, so every allocation
    // counted would be the FMU's.
    let mut l = Loop::<F>::new(false);
    for fmu in [&l.ctrl, &l.leg] {
        fmu.enable_log_categories(&[c"logEvents", c"logStatusWarning"]);
    }
    let tally = run(&mut l);
    tally.print("logEvents and logStatusWarning on:");
    let log = l.ctrl.log();
    println!(
        "  {} lines logged by the controller, {} of them events",
        log.lines.get(),
        log.events.get()
    );
    tally.assert_allocation_free();
    assert!(
        tally.logged_steps >= 6 + 28,
        "mode switches and cycle starts are logged: {} steps logged",
        tally.logged_steps
    );
    assert_eq!(log.warnings.get(), tally.warnings);
    assert_eq!(log.errors.get(), 0, "{}", log.last_message());
}

fn every_category_on<F: Face>() {
    let mut l = Loop::<F>::new(true);
    let tally = run(&mut l);
    tally.print(&format!(
        "{} (every category, logAll traces each call):",
        F::LOGGING_ON
    ));
    let lines = l.ctrl.log().lines.get();
    println!("  {lines} lines logged by the controller");
    // Each step traces at least the eight calls the controller receives.
    assert!(lines >= 8 * tally.steps.iter().sum::<u64>());
    assert_eq!(tally.allocations, [0; 3]);
}

fn on_a_trajectory_table<F: Face>() {
    let gait = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("trajectories/gait.csv");
    let mut l = Loop::<F>::on(false, gait.to_str().unwrap());
    let tally = run(&mut l);
    tally.print("on gait.csv (trajectory = <the repository's trajectories/gait.csv>):");
    for (m, name) in MODES.iter().enumerate() {
        assert!(tally.steps[m] >= 1000, "{name}: {} steps", tally.steps[m]);
    }
    assert!(tally.switches >= 6, "{} mode switches", tally.switches);
    assert_eq!(tally.allocations, [0; 3], "allocations per mode");
}

/// Each check above, as one test per FMI version.
macro_rules! for_both_versions {
    ($($check:ident: $fmi2:ident, $fmi3:ident;)*) => {
        $(
            #[test]
            fn $fmi2() {
                $check::<Fmu>();
            }

            #[test]
            fn $fmi3() {
                $check::<Fmu3>();
            }
        )*
    };
}

for_both_versions! {
    logging_off:
        a_communication_step_allocates_nothing_in_any_mode,
        an_fmi3_communication_step_allocates_nothing_in_any_mode;
    log_events_on:
        with_log_events_on_the_fmu_still_allocates_nothing,
        with_log_events_on_the_fmi3_fmu_still_allocates_nothing;
    every_category_on:
        with_every_category_on_call_traces_allocate_nothing_either,
        with_every_category_on_fmi3_call_traces_allocate_nothing_either;
    on_a_trajectory_table:
        on_a_trajectory_table_a_step_allocates_nothing_either,
        on_a_trajectory_table_an_fmi3_step_allocates_nothing_either;
}
