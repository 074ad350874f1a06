//! The importer against a real shared library: a stand-in FMU built from C.

mod common;

use std::ffi::c_int;

use common::{only_version_library, stub_library, vr, STUB_GUID};
use fmi_import::ffi::{self, FUNCTION_NAMES};
use fmi_import::{Error, Instance, Library, Status, StatusKind};

fn instance(logging_on: bool) -> Instance {
    Library::open(stub_library())
        .unwrap()
        .instantiate("stub1", STUB_GUID, None, logging_on)
        .unwrap()
}

fn messages(instance: &Instance) -> Vec<String> {
    instance.take_log().into_iter().map(|l| l.message).collect()
}

#[test]
fn missing_symbols_are_all_named() {
    let err = Library::open(only_version_library()).unwrap_err();
    let Error::MissingSymbols { path, symbols } = &err else {
        panic!("expected MissingSymbols, got {err:?}");
    };
    assert_eq!(path, only_version_library());
    let expected: Vec<_> = FUNCTION_NAMES
        .iter()
        .copied()
        .filter(|n| *n != "fmi2GetVersion")
        .collect();
    assert_eq!(symbols, &expected);
    assert_eq!(expected.len(), 33);
    let text = err.to_string();
    assert!(text.contains("fmi2GetTypesPlatform") && text.contains("fmi2GetStringStatus"));
    assert!(!text.contains("fmi2GetVersion,"), "{text}");
}

#[test]
fn dlopen_failures_carry_the_reason() {
    let missing = common::scratch("no-such-library.so");
    match Library::open(&missing) {
        Err(Error::Load { path, message }) => {
            assert_eq!(path, missing);
            assert!(message.contains("no-such-library.so"), "{message}");
        }
        other => panic!("expected a load error, got {other:?}"),
    }
    assert!(matches!(Library::open(""), Err(Error::Load { .. })));
    let not_elf = common::scratch("not-elf.so");
    std::fs::write(&not_elf, b"hello").unwrap();
    assert!(matches!(Library::open(&not_elf), Err(Error::Load { .. })));
}

#[test]
fn every_function_resolves_and_version_is_read() {
    let lib = Library::open(stub_library()).unwrap();
    assert_eq!(FUNCTION_NAMES.len(), 34);
    assert_eq!(lib.version().as_deref(), Some("2.0"));
    assert_eq!(lib.types_platform().as_deref(), Some("default"));
    assert_eq!(lib.path(), stub_library());
}

#[test]
fn simulation_round_trip() {
    let inst = instance(false);
    assert_eq!(inst.name(), "stub1");
    assert_eq!(
        inst.setup_experiment(Some(1e-6), 0.0, Some(1.0)),
        Status::Ok
    );
    assert_eq!(inst.enter_initialization_mode(), Status::Ok);
    assert_eq!(inst.set_real(&[vr::U], &[2.0]), Status::Ok);
    assert_eq!(inst.exit_initialization_mode(), Status::Ok);
    for k in 0..5 {
        assert_eq!(inst.do_step(k as f64 * 0.1, 0.1, true), Status::Ok);
    }
    let mut reals = [0.0; 3];
    assert_eq!(
        inst.get_real(&[vr::X, vr::U, vr::TIME], &mut reals),
        Status::Ok
    );
    assert!(
        (reals[0] - 2.0).abs() < 1e-12,
        "x = 1 + 2 * 0.5, got {reals:?}"
    );
    assert_eq!(reals[1], 2.0);
    assert!((reals[2] - 0.5).abs() < 1e-12);
    let mut counter = [0];
    assert_eq!(inst.get_integer(&[vr::COUNTER], &mut counter), Status::Ok);
    assert_eq!(counter, [5]);
    assert_eq!(inst.terminate(), Status::Ok);
    assert_eq!(
        inst.get_boolean_status(StatusKind::Terminated),
        (Status::Ok, true)
    );
    assert_eq!(inst.reset(), Status::Ok);
    assert_eq!(inst.get_real(&[vr::X], &mut reals[..1]), Status::Ok);
    assert_eq!(reals[0], 1.0);
    assert!(
        inst.log_lines().is_empty(),
        "logging was off and nothing failed"
    );
}

#[test]
fn error_answers_are_returned_and_logged() {
    let inst = instance(false);
    assert_eq!(inst.do_step(0.0, -1.0, false), Status::Error);
    assert_eq!(inst.do_step(5.0, 0.1, false), Status::Error);
    let mut x = [0.0];
    assert_eq!(inst.get_real(&[99], &mut x), Status::Error);
    assert_eq!(inst.cancel_step(), Status::Error);
    let log = inst.take_log();
    assert_eq!(log.len(), 4, "{log:?}");
    assert!(log.iter().all(|l| l.status == Status::Error
        && l.category == "logStatusError"
        && l.instance == "stub1"));
    assert_eq!(log[0].message, "step size -1 is not positive");
    assert_eq!(log[1].message, "communication point 5 but time is 0");
    assert_eq!(log[2].message, "fmi2GetReal: unknown value reference 99");
    assert!(inst.log_lines().is_empty(), "take_log clears the record");
    assert!(matches!(
        inst.do_step(0.0, 0.0, false).check("fmi2DoStep"),
        Err(Error::Status {
            function: "fmi2DoStep",
            status: Status::Error
        })
    ));
}

#[test]
fn logger_formats_the_fmus_printf_arguments() {
    let inst = instance(true);
    assert_eq!(inst.setup_experiment(None, 0.25, Some(2.0)), Status::Ok);
    assert_eq!(inst.do_step(0.25, 0.5, true), Status::Ok);
    assert_eq!(
        messages(&inst),
        [
            "instantiated stub1 (resources: none)",
            "setup tolerance=0:0 start=0.25 stop=1:2",
            "step 1 to t=0.75 (no_set_prior=1)",
        ]
    );
    let handle = inst.log_handle();
    assert_eq!(inst.set_debug_logging(false, &[]).unwrap(), Status::Ok);
    assert_eq!(inst.do_step(0.75, 0.5, false), Status::Ok);
    assert_eq!(inst.do_step(1.25, 0.0, false), Status::Error);
    let seen = handle.lock().unwrap().clone();
    assert_eq!(seen.len(), 1, "only errors once logging is off: {seen:?}");
    assert_eq!(seen[0].message, "step size 0 is not positive");
}

#[test]
fn debug_logging_categories_reach_the_fmu() {
    let inst = instance(false);
    assert_eq!(
        inst.set_debug_logging(true, &["logEvents", "logLong"])
            .unwrap(),
        Status::Ok
    );
    let log = inst.take_log();
    assert_eq!(log.len(), 2);
    assert_eq!(log[0].category, "logLong");
    assert_eq!(log[0].message, format!("{}|2999", "y".repeat(2999)));
    assert_eq!(log[1].message, "logging on for 2 categories");

    assert_eq!(
        inst.set_debug_logging(true, &["logNope"]).unwrap(),
        Status::Warning
    );
    let log = inst.take_log();
    assert_eq!(
        (log[0].status, log[0].message.as_str()),
        (Status::Warning, "unknown category 'logNope'")
    );
    assert!(matches!(
        inst.set_debug_logging(true, &["a\0b"]),
        Err(Error::Nul(_))
    ));
}

#[test]
fn integer_boolean_and_string_variables() {
    let inst = instance(false);
    assert_eq!(inst.set_integer(&[vr::COUNTER], &[-7]), Status::Ok);
    let mut ints = [0];
    assert_eq!(inst.get_integer(&[vr::COUNTER], &mut ints), Status::Ok);
    assert_eq!(ints, [-7]);
    assert_eq!(inst.get_integer(&[vr::X], &mut ints), Status::Error);
    assert_eq!(
        messages(&inst),
        ["fmi2GetInteger: unknown value reference 0"]
    );

    let mut flags = [false];
    assert_eq!(inst.set_boolean(&[vr::FLAG], &[true]), Status::Ok);
    assert_eq!(inst.get_boolean(&[vr::FLAG], &mut flags), Status::Ok);
    assert_eq!(flags, [true]);

    let mut strings = [None, None];
    assert_eq!(
        inst.get_string(&[vr::LABEL, vr::RESOURCE_LOCATION], &mut strings),
        Status::Ok
    );
    assert_eq!(strings, [Some("initial".to_owned()), None]);
    assert_eq!(
        inst.set_string(&[vr::LABEL], &["knee ü"]).unwrap(),
        Status::Ok
    );
    assert_eq!(inst.get_string(&[vr::LABEL], &mut strings[..1]), Status::Ok);
    assert_eq!(strings[0].as_deref(), Some("knee ü"));
    let long = "z".repeat(100);
    assert_eq!(
        inst.set_string(&[vr::LABEL], &[long.as_str()]).unwrap(),
        Status::Discard
    );
    assert!(
        inst.take_log().is_empty(),
        "with logging off the stub logs only errors"
    );
    assert!(matches!(
        inst.set_string(&[vr::LABEL], &["nul\0"]),
        Err(Error::Nul(_))
    ));
    // Empty requests are legal FMI calls.
    assert_eq!(inst.get_real(&[], &mut []), Status::Ok);
    assert_eq!(inst.set_string(&[], &[]).unwrap(), Status::Ok);
}

#[test]
#[should_panic(expected = "fmi2GetReal: 2 value references but 1 values")]
fn mismatched_lengths_panic() {
    let inst = instance(false);
    let _ = inst.get_real(&[vr::X, vr::U], &mut [0.0]);
}

fn live_states(inst: &Instance) -> i32 {
    let mut n = [0];
    assert_eq!(inst.get_integer(&[vr::LIVE_STATES], &mut n), Status::Ok);
    n[0]
}

#[test]
fn fmu_states_restore_serialize_and_free() {
    let inst = instance(false);
    assert_eq!(inst.set_real(&[vr::U], &[1.0]), Status::Ok);
    assert_eq!(inst.do_step(0.0, 1.0, false), Status::Ok);
    let (status, state) = inst.get_fmu_state();
    assert_eq!(status, Status::Ok);
    let mut state = state.expect("state produced");
    assert_eq!(live_states(&inst), 1);

    assert_eq!(inst.do_step(1.0, 1.0, false), Status::Ok);
    let mut x = [0.0];
    assert_eq!(inst.get_real(&[vr::X], &mut x), Status::Ok);
    assert_eq!(x, [3.0]);
    assert_eq!(inst.set_fmu_state(&state), Status::Ok);
    assert_eq!(inst.get_real(&[vr::X], &mut x), Status::Ok);
    assert_eq!(x, [2.0], "state restored");

    let (status, size) = inst.serialized_fmu_state_size(&state);
    assert_eq!(status, Status::Ok);
    let (status, bytes) = inst.serialize_fmu_state(&state);
    assert_eq!(status, Status::Ok);
    assert_eq!(bytes.len(), size);

    assert_eq!(inst.do_step(1.0, 1.0, false), Status::Ok);
    assert_eq!(inst.update_fmu_state(&mut state), Status::Ok);
    assert_eq!(live_states(&inst), 1, "updated in place, not reallocated");

    let (status, restored) = inst.deserialize_fmu_state(&bytes);
    assert_eq!(status, Status::Ok);
    let restored = restored.unwrap();
    assert_eq!(live_states(&inst), 2);
    assert_eq!(inst.set_fmu_state(&restored), Status::Ok);
    assert_eq!(inst.get_real(&[vr::X], &mut x), Status::Ok);
    assert_eq!(x, [2.0], "deserialized state is the one serialized");
    assert_eq!(inst.set_fmu_state(&state), Status::Ok);
    assert_eq!(inst.get_real(&[vr::X], &mut x), Status::Ok);
    assert_eq!(x, [3.0], "updated state is the later one");

    assert_eq!(inst.free_fmu_state(restored), Status::Ok);
    assert_eq!(live_states(&inst), 1);
    drop(state);
    assert_eq!(live_states(&inst), 0, "dropping a state frees it");

    let mut corrupt = bytes.clone();
    corrupt[0] ^= 0xff;
    let (status, none) = inst.deserialize_fmu_state(&corrupt);
    assert_eq!((status, none.is_none()), (Status::Error, true));
    let (status, none) = inst.deserialize_fmu_state(&bytes[1..]);
    assert_eq!((status, none.is_none()), (Status::Error, true));
    assert_eq!(live_states(&inst), 0);
}

#[test]
#[should_panic(expected = "used with instance")]
fn states_cannot_cross_instances() {
    let a = instance(false);
    let b = instance(false);
    let state = a.get_fmu_state().1.unwrap();
    let _ = b.set_fmu_state(&state);
}

#[test]
fn status_queries_and_derivatives() {
    let inst = instance(false);
    assert_eq!(
        inst.get_status(StatusKind::DoStepStatus),
        (Status::Ok, Status::Ok)
    );
    assert_eq!(inst.do_step(0.0, 0.5, true), Status::Ok);
    assert_eq!(
        inst.get_real_status(StatusKind::LastSuccessfulTime),
        (Status::Ok, 0.5)
    );
    assert_eq!(
        inst.get_integer_status(StatusKind::DoStepStatus).0,
        Status::Discard
    );
    assert_eq!(
        inst.get_boolean_status(StatusKind::Terminated),
        (Status::Ok, false)
    );
    assert_eq!(
        inst.get_string_status(StatusKind::PendingStatus),
        (Status::Ok, Some("nothing pending".to_owned()))
    );
    assert_eq!(
        inst.get_string_status(StatusKind::Terminated),
        (Status::Discard, None)
    );

    let mut dv = [0.0; 2];
    assert_eq!(
        inst.get_directional_derivative(&[vr::X, vr::TIME], &[vr::U], &[1.5], &mut dv),
        Status::Ok
    );
    assert_eq!(dv, [3.0, 3.0]);
    assert_eq!(
        inst.set_real_input_derivatives(&[vr::U], &[1], &[4.0]),
        Status::Ok
    );
    assert_eq!(
        inst.set_real_input_derivatives(&[vr::U], &[2], &[4.0]),
        Status::Error
    );
    let mut out = [0.0];
    assert_eq!(
        inst.get_real_output_derivatives(&[vr::X], &[1], &mut out),
        Status::Ok
    );
    assert_eq!(inst.do_step(0.5, 1.0, true), Status::Ok);
    assert_eq!(inst.get_real(&[vr::U], &mut out), Status::Ok);
    assert_eq!(out, [4.0], "input derivative was applied over the step");
}

#[test]
fn instantiate_failure_carries_the_fmus_log() {
    let lib = Library::open(stub_library()).unwrap();
    let err = lib.instantiate("bad", "{wrong}", None, false).unwrap_err();
    let Error::Instantiate { instance_name, log } = &err else {
        panic!("expected Instantiate, got {err:?}");
    };
    assert_eq!(instance_name, "bad");
    assert_eq!(
        log[0].message,
        "wrong type 1 or GUID {wrong}, expected {stub-0000-guid}"
    );
    assert!(err.to_string().contains("expected {stub-0000-guid}"));
    assert!(matches!(
        lib.instantiate("a\0", STUB_GUID, None, false),
        Err(Error::Nul(_))
    ));
}

#[test]
fn raw_escape_hatch_reaches_the_fmu() {
    let inst = instance(false);
    let f = inst.functions();
    // SAFETY: deliberately passing NULL arrays with a non-zero count, which
    // the stub is written to reject without dereferencing them.
    let status =
        unsafe { (f.get_real)(inst.component(), std::ptr::null(), 1, std::ptr::null_mut()) };
    assert_eq!(Status::from_raw(status), Status::Error);
    assert_eq!(inst.take_log()[0].message, "fmi2GetReal: NULL array");

    // fmi2Boolean values other than 0 and 1 are only reachable raw.
    let vrs = [vr::FLAG];
    let two: [c_int; 1] = [2];
    // SAFETY: both arrays have one element.
    let status = unsafe { (f.set_boolean)(inst.component(), vrs.as_ptr(), 1, two.as_ptr()) };
    assert_eq!(status, ffi::fmi2Error);

    // The instance's own logger records into the instance's log.
    let cb = inst.callbacks();
    // SAFETY: the environment is this live instance's sink; the format
    // string matches the arguments.
    unsafe {
        (cb.logger.unwrap())(
            cb.component_environment,
            c"raw".as_ptr(),
            ffi::fmi2Warning,
            c"test".as_ptr(),
            c"%s=%d".as_ptr(),
            c"n".as_ptr(),
            3 as c_int,
        );
    }
    let line = inst.take_log().pop().unwrap();
    assert_eq!(
        (line.instance.as_str(), line.status, line.message.as_str()),
        ("raw", Status::Warning, "n=3")
    );
}

#[test]
fn instances_move_between_threads_and_outlive_their_library_handle() {
    let inst = {
        let lib = Library::open(stub_library()).unwrap();
        lib.instantiate("moved", STUB_GUID, None, true).unwrap()
    };
    let inst = std::thread::spawn(move || {
        assert_eq!(inst.do_step(0.0, 0.1, true), Status::Ok);
        inst
    })
    .join()
    .unwrap();
    assert_eq!(messages(&inst).len(), 2);

    let lib = Library::open(stub_library()).unwrap();
    let lib2 = lib.clone();
    std::thread::spawn(move || assert_eq!(lib2.version().as_deref(), Some("2.0")))
        .join()
        .unwrap();
    let many: Vec<Instance> = (0..4)
        .map(|i| {
            lib.instantiate(&format!("i{i}"), STUB_GUID, None, false)
                .unwrap()
        })
        .collect();
    let handles: Vec<_> = many
        .into_iter()
        .map(|inst| {
            std::thread::spawn(move || {
                for k in 0..100 {
                    assert_eq!(inst.do_step(k as f64 * 0.01, 0.01, true), Status::Ok);
                }
                let mut c = [0];
                assert_eq!(inst.get_integer(&[vr::COUNTER], &mut c), Status::Ok);
                c[0]
            })
        })
        .collect();
    for h in handles {
        assert_eq!(h.join().unwrap(), 100);
    }
}

fn _assert_thread_traits() {
    fn send_sync<T: Send + Sync>() {}
    fn send<T: Send>() {}
    send_sync::<Library>();
    send::<Instance>();
}
