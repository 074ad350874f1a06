//! No heap allocation after initialization through the FMI 3.0 C ABI either: every call of a
//! communication step — fmi3SetFloat64, fmi3SetBoolean, fmi3SetInt32, fmi3DoStep,
//! fmi3GetFloat64, fmi3GetInt32, fmi3GetBoolean on both FMUs — is counted by a global
//! allocator (per thread) over the paper's whole run (every mode and every switch between
//! them), a resume and a supervisor stop, as `alloc_per_step.rs` does for FMI 2.0.
//!
//! The product's library exports the FMI 3.0 functions beside the FMI 2.0 ones; this test
//! binary links it and drives them in-process (`rehab_fmu::fmi3_functions()`) with
//! fmi-import's FMI 3.0 importer ([`Library3::in_process`]): the code an importer calls,
//! counted.
//!
//! Run with `--nocapture` to see the per-mode table.

mod alloc_ffi;

use alloc_ffi::{allocations, CONTROLLER_TO_LEG, LEG_TO_CONTROLLER};
use fmi_import::fmi3::ffi::{fmi3InstanceEnvironment, fmi3Status, fmi3String};
use fmi_import::fmi3::{Instance3, Library3, ModelDescription3};
use fmi_import::Status;
use std::cell::Cell;
use std::ffi::CStr;

const H: f64 = 1e-3;
const MODES: [&str; 3] = ["safety-stop", "robot-dominant", "patient-dominant"];

/// What the logger saw; the callback only counts, so it allocates nothing and every
/// allocation counted is the FMU's own.
#[derive(Default)]
struct Log {
    lines: Cell<u64>,
    events: Cell<u64>,
    warnings: Cell<u64>,
    errors: Cell<u64>,
}

unsafe extern "C" fn count_line(
    env: fmi3InstanceEnvironment,
    status: fmi3Status,
    category: fmi3String,
    _message: fmi3String,
) {
    // SAFETY: the environment is the boxed `Log` of the instance, alive as long as it is.
    let log = unsafe { &*(env as *const Log) };
    log.lines.set(log.lines.get() + 1);
    // SAFETY: NULL or NUL-terminated.
    if !category.is_null() && unsafe { CStr::from_ptr(category) } == c"logEvents" {
        log.events.set(log.events.get() + 1);
    }
    match status {
        1 => log.warnings.set(log.warnings.get() + 1),
        3 | 4 => log.errors.set(log.errors.get() + 1),
        _ => {}
    }
}

/// One in-process FMI 3.0 instance, logging to a counting [`Log`].
struct Fmu {
    inst: Instance3,
    md: ModelDescription3,
    // Boxed: the instance keeps a pointer to it. Declared after `inst`, so dropped after it.
    log: Box<Log>,
}

#[track_caller]
fn check(status: Status, what: &str) {
    assert!(
        matches!(status, Status::Ok | Status::Warning),
        "{what} answered {status:?}"
    );
}

impl Fmu {
    fn instantiate(identifier: &str) -> Fmu {
        let entry =
            rehab_fmu::models::find(identifier).unwrap_or_else(|| panic!("no model {identifier}"));
        let md = ModelDescription3::parse(&entry.model_description_fmi3().unwrap()).unwrap();
        let log = Box::<Log>::default();
        // SAFETY: the table is this test binary's own exports, the FMI 3.0 functions of the
        // product's models.
        let library = unsafe { Library3::in_process(rehab_fmu::fmi3_functions()) };
        let before = allocations();
        // SAFETY: count_line only reads the boxed Log, which outlives the instance.
        let inst = unsafe {
            library.instantiate_co_simulation_with_logger(
                identifier,
                &md.instantiation_token,
                None,
                false,
                (&*log as *const Log).cast_mut().cast(),
                count_line,
            )
        }
        .unwrap_or_else(|e| panic!("fmi3InstantiateCoSimulation: {e}"));
        // The counter sees the FMU's own allocations: a zero below is not a blind spot.
        assert!(allocations() > before, "instantiating allocates");
        check(
            inst.enter_initialization_mode(None, 0.0, None),
            "fmi3EnterInitializationMode",
        );
        check(
            inst.exit_initialization_mode(),
            "fmi3ExitInitializationMode",
        );
        Fmu { inst, md, log }
    }

    fn vrs<const N: usize>(&self, names: [&str; N]) -> [u32; N] {
        names.map(|n| self.md.vr(n).unwrap_or_else(|| panic!("no variable {n}")).0)
    }
}

/// The two FMUs coupled Gauss–Seidel, with every buffer allocated up front.
struct Loop {
    ctrl: Fmu,
    leg: Fmu,
    leg_out: [u32; 6],
    ctrl_in: [u32; 6],
    ctrl_out: [u32; 6],
    leg_in: [u32; 6],
    diagnostics: [u32; 16],
    ints: [u32; 2],
    resume: [u32; 1],
    stop_flag: [u32; 1],
    k: u64,
}

struct Step {
    mode: i32,
    allocations: u64,
    status: Status,
}

impl Loop {
    fn new() -> Loop {
        let ctrl = Fmu::instantiate("RehabController");
        let leg = Fmu::instantiate("Leg2Dof");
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
        let mut flag = [false; 1];
        let (c, l) = (&self.ctrl.inst, &self.leg.inst);
        let before = allocations();
        check(l.get_float64(&self.leg_out, &mut x), "fmi3GetFloat64");
        if let Some(q1) = glitch {
            x[0] = q1;
        }
        check(c.set_float64(&self.ctrl_in, &x), "fmi3SetFloat64");
        check(c.set_boolean(&self.resume, &[resume]), "fmi3SetBoolean");
        // Neither model has an Int32 input; the empty call still runs the layer's checks.
        check(c.set_int32(&[], &[]), "fmi3SetInt32");
        let cs = c.do_step(t, H, true);
        check(cs.status, "fmi3DoStep (controller)");
        check(c.get_float64(&self.ctrl_out, &mut u), "fmi3GetFloat64");
        check(
            c.get_float64(&self.diagnostics, &mut diag),
            "fmi3GetFloat64",
        );
        check(c.get_int32(&self.ints, &mut ints), "fmi3GetInt32");
        check(c.get_boolean(&self.stop_flag, &mut flag), "fmi3GetBoolean");
        check(l.set_float64(&self.leg_in, &u), "fmi3SetFloat64");
        check(l.do_step(t, H, true).status, "fmi3DoStep (leg)");
        let allocations = allocations() - before;
        self.k += 1;
        Step {
            mode: ints[0],
            allocations,
            status: cs.status,
        }
    }
}

#[derive(Default)]
struct Tally {
    steps: [u64; 3],
    allocations: [u64; 3],
    switches: u64,
    warnings: u64,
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
fn an_fmi3_communication_step_allocates_nothing_in_any_mode() {
    let mut l = Loop::new();
    let tally = run(&mut l);
    tally.print("logging off (fmi3InstantiateCoSimulation with loggingOn = false):");
    tally.assert_allocation_free();
    assert_eq!(l.ctrl.log.lines.get(), 0, "nothing was enabled");
    assert_eq!(l.leg.log.lines.get(), 0, "nothing was enabled");
}

#[test]
fn with_log_events_on_the_fmi3_fmu_still_allocates_nothing() {
    let mut l = Loop::new();
    for fmu in [&l.ctrl, &l.leg] {
        check(
            fmu.inst
                .set_debug_logging(true, &["logEvents", "logStatusWarning"])
                .unwrap(),
            "fmi3SetDebugLogging",
        );
    }
    let tally = run(&mut l);
    tally.print("logEvents and logStatusWarning on:");
    println!(
        "  {} lines logged by the controller, {} of them events",
        l.ctrl.log.lines.get(),
        l.ctrl.log.events.get()
    );
    tally.assert_allocation_free();
    assert!(
        tally.logged_steps >= 6 + 28,
        "mode switches and cycle starts are logged: {} steps logged",
        tally.logged_steps
    );
    assert_eq!(l.ctrl.log.warnings.get(), tally.warnings);
    assert_eq!(l.ctrl.log.errors.get(), 0);
}
