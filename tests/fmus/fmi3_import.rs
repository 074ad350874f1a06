//! fmi-import's FMI 3.0 importer against the packaged FMI 3.0 FMUs: unpack, load, instantiate
//! with the recording logger, initialize, the Float64, Int32, Boolean and String wrappers,
//! fmi3DoStep with its out-arguments, FMU states (get, set, serialize, deserialize), terminate,
//! reset and free.

use crate::common;

use fmi_import::fmi3::{Fmu3, Instance3, VarType3, PLATFORM3};
use fmi_import::{Error, Status};

/// The packaged FMI 3.0 archive `name`, unpacked (also for `fmi3_trajectory`).
pub(crate) fn unpack(name: &str) -> Fmu3 {
    let path = common::packaged::packaged_fmi3(name);
    Fmu3::unpack(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

/// A Co-Simulation instance of `fmu` with its token and resources (also for `fmi3_trajectory`).
pub(crate) fn instantiate(fmu: &Fmu3, name: &str, logging_on: bool) -> Instance3 {
    let md = fmu.model_description();
    fmu.load()
        .unwrap()
        .instantiate_co_simulation(
            name,
            &md.instantiation_token,
            Some(&fmu.resource_path()),
            logging_on,
        )
        .unwrap()
}

fn vr(fmu: &Fmu3, name: &str, var_type: VarType3) -> u32 {
    let (vr, t) = fmu
        .model_description()
        .vr(name)
        .unwrap_or_else(|| panic!("no variable {name}"));
    assert_eq!(t, var_type, "{name}");
    vr
}

#[test]
fn unpacks_the_fmi3_archive_and_loads_its_binary() {
    let fmu = unpack("RehabController");
    let md = fmu.model_description();
    assert_eq!(md.fmi_version, "3.0");
    assert_eq!(md.model_identifier, "RehabController");
    assert!(!md.instantiation_token.is_empty());
    assert_eq!(PLATFORM3, "x86_64-linux");
    assert!(fmu
        .binary_path()
        .ends_with("binaries/x86_64-linux/RehabController.so"));
    assert_eq!(
        md.variable("time").map(|v| v.causality.as_str()),
        Some("independent")
    );
    let library = fmu.load().unwrap();
    assert_eq!(library.version().as_deref(), Some("3.0"));
    // The FMI 2.0 importer does not take an FMI 3.0 description, and the other way round.
    let fmi3_archive = common::packaged::packaged_fmi3("RehabController");
    assert!(matches!(
        fmi_import::Fmu::unpack(&fmi3_archive),
        Err(Error::ModelDescription(_))
    ));
    let fmi2_archive = common::packaged::packaged("RehabController");
    assert!(matches!(
        Fmu3::unpack(&fmi2_archive),
        Err(Error::ModelDescription(_))
    ));
}

#[test]
fn a_wrong_token_is_refused_with_the_fmus_reason() {
    let fmu = unpack("RehabController");
    let err = fmu
        .load()
        .unwrap()
        .instantiate_co_simulation("c", "{not-the-token}", None, true)
        .unwrap_err();
    match &err {
        Error::Instantiate3 { instance_name, log } => {
            assert_eq!(instance_name, "c");
            assert!(!log.is_empty(), "the FMU says why");
            assert!(log.iter().any(|l| l.status == Status::Error), "{log:?}");
        }
        other => panic!("expected Instantiate3, got {other:?}"),
    }
    assert!(err.to_string().contains("fmi3InstantiateCoSimulation"));
}

#[test]
fn drives_the_leg_through_every_wrapper() {
    let fmu = unpack("Leg2Dof");
    let leg = instantiate(&fmu, "leg", true);
    // Instantiated with loggingOn, the call traces are recorded, with the instance's name.
    let lines = leg.take_log();
    assert!(lines.iter().all(|l| l.instance == "leg"));
    // ... and nothing else: the resource path (a folder, as FMI 3.0 passes it) was taken.
    assert!(lines.iter().all(|l| l.status == Status::Ok), "{lines:?}");

    let scenario = vr(&fmu, "scenario", VarType3::String);
    let seed = vr(&fmu, "noise_seed", VarType3::Int32);
    let q1 = vr(&fmu, "q1", VarType3::Float64);
    let tau1 = vr(&fmu, "tau1", VarType3::Float64);
    let time = vr(&fmu, "time", VarType3::Float64);

    assert_eq!(
        leg.set_string(&[scenario], &["passive"]).unwrap(),
        Status::Ok
    );
    assert_eq!(leg.set_int32(&[seed], &[7]), Status::Ok);
    assert!(
        leg.set_string(&[scenario], &["a\0b"]).is_err(),
        "NUL refused"
    );
    let mut s = [None];
    assert_eq!(
        leg.enter_initialization_mode(None, 0.0, Some(1.0)),
        Status::Ok,
        "{:?}",
        leg.log_lines()
    );
    assert_eq!(leg.get_string(&[scenario], &mut s), Status::Ok);
    assert_eq!(s[0].as_deref(), Some("passive"));
    let mut n = [0];
    assert_eq!(leg.get_int32(&[seed], &mut n), Status::Ok);
    assert_eq!(n, [7]);
    assert_eq!(leg.exit_initialization_mode(), Status::Ok);
    assert_eq!(leg.set_float64(&[tau1], &[1.0]), Status::Ok);
    let step = leg.do_step(0.0, 1e-3, true);
    assert_eq!(step.status, Status::Ok);
    assert!(!step.event_handling_needed && !step.terminate_simulation && !step.early_return);
    assert_eq!(step.last_successful_time, 1e-3);
    let mut t = [0.0];
    assert_eq!(leg.get_float64(&[time], &mut t), Status::Ok);
    assert_eq!(t, [1e-3]);

    // FMU states: save, step on, restore, and the same step again gives the same q1.
    let (status, saved) = leg.get_fmu_state();
    assert_eq!(status, Status::Ok);
    let saved = saved.expect("a state");
    let (status, bytes) = leg.serialize_fmu_state(&saved);
    assert_eq!(status, Status::Ok);
    assert!(!bytes.is_empty());
    let mut first = [0.0];
    assert!(leg.do_step(1e-3, 1e-3, false).status.is_success());
    assert_eq!(leg.get_float64(&[q1], &mut first), Status::Ok);
    assert_eq!(leg.set_fmu_state(&saved), Status::Ok);
    let mut again = [0.0];
    assert!(leg.do_step(1e-3, 1e-3, false).status.is_success());
    assert_eq!(leg.get_float64(&[q1], &mut again), Status::Ok);
    assert_eq!(first[0].to_bits(), again[0].to_bits());
    assert_eq!(leg.free_fmu_state(saved), Status::Ok);
    let (status, restored) = leg.deserialize_fmu_state(&bytes);
    assert_eq!(status, Status::Ok);
    let restored = restored.expect("a state");
    assert_eq!(leg.set_fmu_state(&restored), Status::Ok);
    assert_eq!(leg.get_float64(&[time], &mut t), Status::Ok);
    assert_eq!(t, [1e-3], "back at the saved time");
    drop(restored);

    // A step from the wrong communication point is refused and logged.
    leg.take_log();
    assert_eq!(leg.do_step(5.0, 1e-3, true).status, Status::Error);
    assert!(leg.log_lines().iter().any(|l| l.status == Status::Error));

    assert_eq!(leg.reset(), Status::Ok);
    assert_eq!(leg.enter_initialization_mode(None, 0.0, None), Status::Ok);
    assert_eq!(leg.get_string(&[scenario], &mut s), Status::Ok);
    assert_eq!(
        s[0].as_deref(),
        Some("paper"),
        "reset restores the start values"
    );
    assert_eq!(leg.exit_initialization_mode(), Status::Ok);
    assert_eq!(leg.terminate(), Status::Ok);
}

#[test]
fn the_controllers_booleans_and_log_events() {
    let fmu = unpack("RehabController");
    let c = instantiate(&fmu, "controller", false);
    assert!(c.take_log().is_empty(), "logging off");
    assert_eq!(
        c.set_debug_logging(true, &["logEvents"]).unwrap(),
        Status::Ok
    );
    let resume = vr(&fmu, "resume", VarType3::Boolean);
    let stop = vr(&fmu, "supervisor_stop", VarType3::Boolean);
    let mode = vr(&fmu, "mode", VarType3::Int32);
    assert_eq!(c.enter_initialization_mode(None, 0.0, None), Status::Ok);
    assert_eq!(c.exit_initialization_mode(), Status::Ok);
    assert_eq!(c.set_boolean(&[resume], &[true]), Status::Ok);
    let mut flags = [true, false];
    assert_eq!(c.get_boolean(&[stop, resume], &mut flags), Status::Ok);
    assert_eq!(flags, [false, true]);
    let mut t = 0.0;
    for _ in 0..100 {
        let s = c.do_step(t, 1e-3, true);
        assert!(s.status.is_success(), "{:?}: {:?}", s.status, c.log_lines());
        t += 1e-3;
    }
    let mut m = [-1];
    assert_eq!(c.get_int32(&[mode], &mut m), Status::Ok);
    assert!((0..3).contains(&m[0]));
    let events = c.take_log();
    assert!(
        events.iter().all(|l| l.category == "logEvents"),
        "only logEvents enabled: {events:?}"
    );
    assert_eq!(c.terminate(), Status::Ok);
}
