//! FMI cross-check files for RehabController's open-loop run, in the cross-check layout
//! `fmus/2.0/cs/<platform>/<tool>/<version>/RehabController/`, once for every FMI 2.0 platform
//! the archive carries (`linux64`, `win64`, `win32`, `darwin64`): the FMU, `_in.csv` (the leg
//! held still at q0, F_h = 0, `resume` false), `_ref.csv` (the outputs an importer must
//! reproduce), `_ref.opt` and a `ReadMe.txt`. The reference is computed here, on the build
//! machine, and is the same file in every platform's folder.
//!
//! The reference follows the importer's convention (fmpy, the cross-check tools): the row at t
//! holds the outputs after `fmi2DoStep(t − h, h)`, and the row at the start time the outputs
//! of initialization mode. The controller's outputs at t are therefore the command it computed
//! for [t − h, t] from the inputs at t − h.

use crate::error::BuildError;
use fmi_import::{Fmu, Status, VarType};
use std::path::{Path, PathBuf};

pub const START: f64 = 0.0;
/// Long enough for the exit from the initial safety-stop (4.435 s) and β's gentle exit.
pub const STOP: f64 = 10.0;
pub const STEP: f64 = 1e-3;
/// Communication steps per reference row (10 ms): 1001 rows, well under the rules' 1 MB.
pub const EVERY: u64 = 10;

/// The controller's inputs, in `_in.csv` order.
pub const INPUTS: [&str; 7] = ["q1", "q2", "dq1", "dq2", "Fh_x", "Fh_y", "resume"];
/// The outputs in `_ref.csv` (the rules recommend at most ten).
pub const OUTPUTS: [&str; 10] = [
    "tau1", "tau2", "q_des1", "q_des2", "dq_des1", "dq_des2", "alpha", "beta", "mode", "e_norm",
];

fn check(status: Status, what: &str) -> Result<(), String> {
    if status.is_success() {
        Ok(())
    } else {
        Err(format!("cross-check run: {what} answered {status:?}"))
    }
}

fn quoted_header(names: &[&str]) -> String {
    let mut h = String::from("\"time\"");
    for n in names {
        h.push_str(&format!(",\"{n}\""));
    }
    h.push('\n');
    h
}

/// The directory the files for `platform` (an FMI 2.0 folder name) go to under `out`.
pub fn dir(out: &Path, platform: &str) -> PathBuf {
    out.join("cross-check")
        .join("fmus/2.0/cs")
        .join(platform)
        .join("rehab-fmu")
        .join(env!("CARGO_PKG_VERSION"))
        .join("RehabController")
}

/// Simulate the controller alone from its start values and return (`_in.csv`, `_ref.csv`).
fn open_loop(controller: &Path) -> Result<(String, String), String> {
    let fmu = Fmu::unpack(controller).map_err(|e| e.to_string())?;
    let md = fmu.model_description();
    let lib = fmu.load().map_err(|e| e.to_string())?;
    let inst = lib
        .instantiate(
            "RehabController",
            &md.guid,
            Some(&fmu.resource_uri()),
            false,
        )
        .map_err(|e| e.to_string())?;

    // The inputs stay at their start values: the leg at rest at q0, no force, no resume.
    let mut real_vr = Vec::new();
    let mut real_in = Vec::new();
    let mut in_row = Vec::new();
    let mut bool_vr = Vec::new();
    for name in INPUTS {
        let v = md
            .variable(name)
            .ok_or_else(|| format!("the controller has no input {name}"))?;
        let start = v.start.clone().unwrap_or_else(|| "0".into());
        match v.var_type {
            VarType::Real => {
                let x: f64 = start.parse().map_err(|e| format!("start of {name}: {e}"))?;
                real_vr.push(v.value_reference);
                real_in.push(x);
                in_row.push(format!("{x}"));
            }
            VarType::Boolean => {
                bool_vr.push(v.value_reference);
                in_row.push(if start == "true" { "1" } else { "0" }.into());
            }
            t => return Err(format!("input {name} has unexpected type {t:?}")),
        }
    }
    let bool_in: Vec<bool> = in_row[real_in.len()..].iter().map(|s| s == "1").collect();
    let mut in_csv = quoted_header(&INPUTS);
    for t in [START, STOP] {
        in_csv.push_str(&format!("{t},{}\n", in_row.join(",")));
    }

    let outputs: Vec<(u32, VarType)> = OUTPUTS
        .iter()
        .map(|n| md.vr(n).ok_or_else(|| format!("no output {n}")))
        .collect::<Result<_, _>>()?;
    let mut ref_csv = quoted_header(&OUTPUTS);
    let record = |t: f64, csv: &mut String| -> Result<(), String> {
        let mut cells = vec![format!("{t}")];
        for &(vr, ty) in &outputs {
            cells.push(match ty {
                VarType::Real => {
                    let mut v = [0.0];
                    check(inst.get_real(&[vr], &mut v), "fmi2GetReal")?;
                    format!("{}", v[0])
                }
                VarType::Integer | VarType::Enumeration => {
                    let mut v = [0];
                    check(inst.get_integer(&[vr], &mut v), "fmi2GetInteger")?;
                    format!("{}", v[0])
                }
                VarType::Boolean => {
                    let mut v = [false];
                    check(inst.get_boolean(&[vr], &mut v), "fmi2GetBoolean")?;
                    (v[0] as i32).to_string()
                }
                VarType::String => String::new(),
            });
        }
        csv.push_str(&cells.join(","));
        csv.push('\n');
        Ok(())
    };

    // The importer's call sequence (as fmpy's simulate_fmu makes it).
    check(
        inst.setup_experiment(None, START, Some(STOP)),
        "fmi2SetupExperiment",
    )?;
    check(
        inst.enter_initialization_mode(),
        "fmi2EnterInitializationMode",
    )?;
    let apply = || -> Result<(), String> {
        check(inst.set_real(&real_vr, &real_in), "fmi2SetReal")?;
        check(inst.set_boolean(&bool_vr, &bool_in), "fmi2SetBoolean")
    };
    apply()?;
    check(
        inst.exit_initialization_mode(),
        "fmi2ExitInitializationMode",
    )?;
    record(START, &mut ref_csv)?;
    let n = ((STOP - START) / STEP).round() as u64;
    for k in 0..n {
        apply()?;
        let t = START + k as f64 * STEP;
        check(inst.do_step(t, STEP, true), "fmi2DoStep")?;
        if (k + 1) % EVERY == 0 {
            record(START + (k + 1) as f64 * STEP, &mut ref_csv)?;
        }
    }
    check(inst.terminate(), "fmi2Terminate")?;
    Ok((in_csv, ref_csv))
}

/// Write the cross-check directory for `controller` under `out` for each of `platforms` (FMI
/// 2.0 folder names); returns their paths.
pub fn write(
    controller: &Path,
    out: &Path,
    platforms: &[&str],
) -> Result<Vec<PathBuf>, BuildError> {
    let (in_csv, ref_csv) = open_loop(controller)?;
    let opt = format!(
        "StartTime, {START:?}\nStopTime, {STOP:?}\nStepSize, {STEP}\nRelTol, 0.0001\n\
         OutputIntervalLength, {}\n",
        STEP * EVERY as f64
    );
    let readme = |platform: &str| {
        format!(
            "RehabController.fmu, FMI 2.0 Co-Simulation, {platform}, exported by rehab-fmu {}.\n\
         \n\
         The controller alone, open loop: its inputs stay at their start values (the leg at\n\
         rest at q0 = [7 pi/36, -13 pi/36], no interaction force, resume false), see\n\
         RehabController_in.csv. It starts in safety-stop (|e| = 0.360 rad > a) and leaves it\n\
         at t = 4.435 s (beta < 1 from the row at 4.44 s); with the leg held still the error\n\
         then grows again. The reference was computed by the exporting tool with a fixed\n\
         communication step of {STEP} s, recording the outputs after each step every {} s\n\
         (on x86_64 Linux; the FMU carries the binaries of every platform, which compute the\n\
         same digits); an importer reproduces it exactly (same binary, constant inputs).\n",
            env!("CARGO_PKG_VERSION"),
            STEP * EVERY as f64
        )
    };
    let fmu_bytes = std::fs::read(controller).map_err(BuildError::io(controller))?;
    let mut dirs = Vec::new();
    for platform in platforms {
        let dir = dir(out, platform);
        std::fs::create_dir_all(&dir).map_err(BuildError::io(&dir))?;
        for (name, bytes) in [
            ("RehabController.fmu", fmu_bytes.as_slice()),
            ("RehabController_in.csv", in_csv.as_bytes()),
            ("RehabController_ref.csv", ref_csv.as_bytes()),
            ("RehabController_ref.opt", opt.as_bytes()),
            ("ReadMe.txt", readme(platform).as_bytes()),
        ] {
            let p = dir.join(name);
            std::fs::write(&p, bytes).map_err(BuildError::io(&p))?;
        }
        dirs.push(dir);
    }
    Ok(dirs)
}
