//! Instructions per controller step through the C ABI, counted by valgrind's callgrind:
//! a count that the machine's load does not disturb, unlike a time.
//!
//! ```sh
//! cargo run --release -p fmu-build -- --no-cosim   # the archives it loads
//! cargo bench --bench step_instructions            # FMI 2.0, FMI 3.0 and in process
//! cargo bench --bench step_instructions -- --steps 2000,12000 --from 0 --variants fmi2,fmi3
//! ```
//!
//! The program runs itself under `valgrind --tool=callgrind` twice per variant, driving the
//! packaged `RehabController` (`target/fmu/RehabController.fmu` through fmi-import's FMI 2.0
//! importer, `target/fmu/fmi3/RehabController.fmu` through its FMI 3.0 one) for `K0 + N1` and
//! for `K0 + N2` steps of: set the six inputs (`q1`, `q2`, `dq1`, `dq2`, `Fh_x`, `Fh_y`), do
//! the step, get the six outputs the leg needs (`tau*`, `q_des*`, `dq_des*`). Everything
//! else both runs do alike (loading the archive, instantiating, recording the inputs), so
//! `(I(N2) − I(N1)) / (N2 − N1)` is what one step costs, over steps `K0 + N1` to `K0 + N2` of
//! the paper's closed loop. The `in_process` row is `MultiModeController::step` on the same
//! samples, without any FMI. Two more variants can be named with `--variants`: `fmi2_rlib` and
//! `fmi3_rlib` drive the same FMI functions linked into this program (not the packaged
//! library), whose symbols `callgrind_annotate` can name where the packaged library is stripped.
//!
//! The inputs are the leg's outputs on the paper's closed loop in process
//! (`rehab_fmu::sim::ClosedLoop`, which the packaged pair reproduces bit for bit), recorded
//! for the longer run's length in every run so that the recording cancels out. The default,
//! steps 2 000 to 12 000 from the start, is safety-stop up to the exit at 4.435 s and then
//! robot-dominant with the learning of Eq 16 running.
//!
//! Without valgrind it says so and exits successfully.

mod common;

use common::fresh;
use fmi_import::fmi3::{Fmu3, Library3};
use fmi_import::{Fmu, Library, Status};
use rehab_fmu::controller::params::Params;
use rehab_fmu::controller::sample::Sample;
use rehab_fmu::controller::MultiModeController;
use rehab_fmu::plant::scenario::Scenario;
use rehab_fmu::sim::ClosedLoop;
use std::hint::black_box;
use std::path::Path;
use std::process::Command;

const H: f64 = 1e-3;
const INPUTS: [&str; 6] = ["q1", "q2", "dq1", "dq2", "Fh_x", "Fh_y"];
const OUTPUTS: [&str; 6] = ["tau1", "tau2", "q_des1", "q_des2", "dq_des1", "dq_des2"];
const VARIANTS: [&str; 3] = ["fmi2", "fmi3", "in_process"];

#[inline(always)]
fn ok(s: Status) {
    if s != Status::Ok {
        panic!("answered {s:?}");
    }
}

/// The controller's inputs (the leg's outputs) at the first `n` communication points of the
/// paper's closed loop, and the first torque the controller answered to the last of them.
fn record(n: usize) -> (Vec<[f64; 6]>, f64) {
    let mut sim =
        ClosedLoop::new(Params::default(), Scenario::built_in("paper").unwrap(), H).unwrap();
    let mut tau = 0.0;
    let x = (0..n)
        .map(|_| {
            let r = sim.step();
            tau = r.cmd.tau[0];
            [r.q[0], r.q[1], r.dq[0], r.dq[1], r.fh[0], r.fh[1]]
        })
        .collect();
    (x, tau)
}

/// The controller through FMI 2.0: the packaged library, or (`rlib`) the same functions
/// linked into this program, whose symbols callgrind_annotate can name.
fn drive_fmi2(rlib: bool, inputs: &[[f64; 6]], u: &mut [f64; 6]) {
    let fmu = Fmu::unpack(fresh("fmu/RehabController.fmu")).unwrap();
    let md = fmu.model_description();
    let vr = |n: &str| md.vr(n).unwrap_or_else(|| panic!("no variable {n}")).0;
    let (vin, vout) = (INPUTS.map(vr), OUTPUTS.map(vr));
    let lib = if rlib {
        // SAFETY: the table is this program's own exports, the FMI 2.0 functions of the
        // product's models.
        unsafe { Library::in_process(rehab_fmu::fmi2_functions()) }
    } else {
        fmu.load().unwrap()
    };
    let c = lib
        .instantiate("controller", &md.guid, Some(&fmu.resource_uri()), false)
        .unwrap();
    ok(c.setup_experiment(None, 0.0, None));
    ok(c.enter_initialization_mode());
    ok(c.exit_initialization_mode());
    for (k, x) in inputs.iter().enumerate() {
        ok(c.set_real(&vin, black_box(x)));
        ok(c.do_step(k as f64 * H, H, true));
        ok(c.get_real(&vout, u));
        black_box(&u);
    }
}

/// [`drive_fmi2`] through FMI 3.0.
fn drive_fmi3(rlib: bool, inputs: &[[f64; 6]], u: &mut [f64; 6]) {
    let fmu = Fmu3::unpack(fresh("fmu/fmi3/RehabController.fmu")).unwrap();
    let md = fmu.model_description();
    let vr = |n: &str| md.vr(n).unwrap_or_else(|| panic!("no variable {n}")).0;
    let (vin, vout) = (INPUTS.map(vr), OUTPUTS.map(vr));
    let lib = if rlib {
        // SAFETY: the table is this program's own exports, the FMI 3.0 functions of the
        // product's models.
        unsafe { Library3::in_process(rehab_fmu::fmi3_functions()) }
    } else {
        fmu.load().unwrap()
    };
    let c = lib
        .instantiate_co_simulation(
            "controller",
            &md.instantiation_token,
            Some(&fmu.resource_path()),
            false,
        )
        .unwrap();
    ok(c.enter_initialization_mode(None, 0.0, None));
    ok(c.exit_initialization_mode());
    for (k, x) in inputs.iter().enumerate() {
        ok(c.set_float64(&vin, black_box(x)));
        ok(c.do_step(k as f64 * H, H, true).status);
        ok(c.get_float64(&vout, u));
        black_box(&u);
    }
}

/// Drives `variant` through the first `steps` of `inputs`; the torque of the last step.
fn drive(variant: &str, inputs: &[[f64; 6]], steps: usize) -> f64 {
    let mut u = [0.0; 6];
    let inputs = &inputs[..steps];
    match variant {
        "fmi2" => drive_fmi2(false, inputs, &mut u),
        "fmi3" => drive_fmi3(false, inputs, &mut u),
        "fmi2_rlib" => drive_fmi2(true, inputs, &mut u),
        "fmi3_rlib" => drive_fmi3(true, inputs, &mut u),
        "in_process" => {
            let mut c = MultiModeController::new(Params::default(), 0.0).unwrap();
            for (k, x) in inputs.iter().enumerate() {
                let x = black_box(x);
                let s = Sample {
                    q: [x[0], x[1]].into(),
                    dq: [x[2], x[3]].into(),
                    fh: [x[4], x[5]].into(),
                    resume: false,
                };
                u[0] = black_box(c.step(k as f64 * H, H, &s)).tau[0];
            }
        }
        other => panic!("no variant {other}: {VARIANTS:?} or fmi2_rlib, fmi3_rlib"),
    }
    u[0]
}

/// The instructions callgrind counted in a run of this program driving `variant` for
/// `steps` of `total` recorded inputs.
fn count(valgrind: &Path, variant: &str, steps: usize, total: usize) -> u64 {
    let out = std::env::temp_dir().join(format!(
        "step_instructions.{}.{variant}.{steps}.out",
        std::process::id()
    ));
    let run = Command::new(valgrind)
        .arg("--tool=callgrind")
        .arg(format!("--callgrind-out-file={}", out.display()))
        .arg(std::env::current_exe().unwrap())
        .args(["--drive", variant, &steps.to_string(), &total.to_string()])
        .output()
        .expect("valgrind runs");
    assert!(
        run.status.success(),
        "valgrind {variant} {steps}: {}",
        String::from_utf8_lossy(&run.stderr)
    );
    let text = std::fs::read_to_string(&out).expect("callgrind's output file");
    let _ = std::fs::remove_file(&out);
    text.lines()
        .find_map(|l| {
            l.strip_prefix("summary:")
                .or_else(|| l.strip_prefix("totals:"))
        })
        .and_then(|v| v.split_whitespace().next()?.parse().ok())
        .expect("callgrind's instruction total")
}

/// The value after `flag` in `args`.
fn arg<T: std::str::FromStr>(args: &[String], flag: &str) -> Option<T> {
    let i = args.iter().position(|a| a == flag)?;
    Some(
        args.get(i + 1)
            .and_then(|v| v.parse().ok())
            .unwrap_or_else(|| panic!("{flag} takes a value")),
    )
}

fn main() {
    let args: Vec<String> = std::env::args().collect();
    if let Some(i) = args.iter().position(|a| a == "--drive") {
        // One measured run: `--drive <variant> <steps> <recorded>`.
        let variant = &args[i + 1];
        let steps: usize = args[i + 2].parse().unwrap();
        let total: usize = args[i + 3].parse().unwrap();
        let (inputs, tau) = record(total);
        let last = drive(variant, &inputs, steps);
        if steps == total {
            // The FMU reproduces the closed loop it was fed from, bit for bit.
            assert_eq!(last.to_bits(), tau.to_bits(), "{variant}: the last torque");
        }
        return;
    }

    let from: usize = arg(&args, "--from").unwrap_or(0);
    let steps: String = arg(&args, "--steps").unwrap_or_else(|| "2000,12000".into());
    let (n1, n2): (usize, usize) = match steps.split_once(',').map(|(a, b)| (a.parse(), b.parse()))
    {
        Some((Ok(a), Ok(b))) if a < b => (a, b),
        _ => panic!("--steps takes N1,N2 with N1 < N2"),
    };
    let Some(valgrind) = std::env::var_os("PATH").and_then(|paths| {
        std::env::split_paths(&paths)
            .map(|d| d.join("valgrind"))
            .find(|p| p.is_file())
    }) else {
        println!("step_instructions: skipped: valgrind is not installed");
        return;
    };
    // Refuse a stale archive before spending minutes under valgrind.
    fresh("fmu/RehabController.fmu");
    fresh("fmu/fmi3/RehabController.fmu");

    let variants: String = arg(&args, "--variants").unwrap_or_else(|| VARIANTS.join(","));
    let total = from + n2;
    println!(
        "instructions per controller step, steps {}..{} of the paper run (callgrind)",
        from + n1,
        from + n2
    );
    let mut per_step = Vec::new();
    for variant in variants.split(',') {
        let a = count(&valgrind, variant, from + n1, total);
        let b = count(&valgrind, variant, from + n2, total);
        let per = (b as f64 - a as f64) / (n2 - n1) as f64;
        per_step.push((variant, per));
        println!(
            "  {variant:<11} {per:>8.1}   (I({}) = {a}, I({}) = {b})",
            from + n1,
            from + n2
        );
    }
    let of = |v: &str| per_step.iter().find(|(n, _)| *n == v).map(|(_, p)| *p);
    if let (Some(two), Some(three)) = (of("fmi2"), of("fmi3")) {
        println!("  fmi3 / fmi2 {:>8.3}", three / two);
    }
}
