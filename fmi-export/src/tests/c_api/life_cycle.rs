//! Instantiation, reset, logging, panics.

use super::harness::{gain_guid, lag_guid, Fmu};
use crate::functions::*;
use crate::state_machine::Call;
use crate::tests::fixture::vr;
use crate::types::*;
use fmi_import::{LogSink, Status};
use libc::c_int;
use std::ffi::CString;
use std::ptr;

// The calling-sequence matrix itself is tested once, on the shipped library, in the
// product's tests/reliability/calls.rs; the layer's own tests here cover what that cannot reach
// (a model that panics, the arguments of fmi2Instantiate, logging).

#[test]
fn a_null_instance_answers_error() {
    let f = Fmu::null();
    for call in Call::ALL.into_iter().filter(|c| *c != Call::FreeInstance) {
        assert_eq!(
            f.invoke(call, ptr::null_mut(), &[]),
            Fmi2Status::Error,
            "{}",
            call.name()
        );
    }
    // SAFETY: NULL is documented to be ignored.
    unsafe { fmi2FreeInstance(ptr::null_mut()) };
}

#[test]
fn platform_and_version_strings() {
    // SAFETY: static NUL-terminated strings.
    unsafe {
        assert_eq!(
            std::ffi::CStr::from_ptr(fmi2GetTypesPlatform()).to_str(),
            Ok("default")
        );
        assert_eq!(
            std::ffi::CStr::from_ptr(fmi2GetVersion()).to_str(),
            Ok("2.0")
        );
    }
}

fn instantiate_raw(
    name: Option<&str>,
    fmu_type: c_int,
    guid: &str,
    functions: Option<&fmi2CallbackFunctions>,
) -> fmi2Component {
    let name = name.map(|n| CString::new(n).unwrap());
    let guid = CString::new(guid).unwrap();
    // SAFETY: valid or NULL pointers, as the test intends.
    unsafe {
        fmi2Instantiate(
            name.as_ref().map_or(ptr::null(), |n| n.as_ptr()),
            fmu_type,
            guid.as_ptr(),
            ptr::null(),
            functions.map_or(ptr::null(), |f| f as *const _),
            fmi2False,
            fmi2False,
            crate::tests::fixture::registry(),
        )
    }
}

#[test]
fn instantiate_refuses_what_it_cannot_serve() {
    let recorder = LogSink::new();
    let cb = recorder.callbacks();
    let logged = |needle: &str| recorder.lines().iter().any(|l| l.message.contains(needle));

    assert!(instantiate_raw(Some("i"), fmi2CoSimulation, "{wrong}", Some(&cb)).is_null());
    assert!(logged("unknown GUID {wrong}"));
    assert!(logged(lag_guid()), "the known GUIDs are listed");

    assert!(instantiate_raw(Some("i"), fmi2ModelExchange, lag_guid(), Some(&cb)).is_null());
    assert!(logged("Co-Simulation only"));

    assert!(instantiate_raw(Some("i"), 7, lag_guid(), Some(&cb)).is_null());
    assert!(logged("unknown fmuType 7"));

    assert!(instantiate_raw(None, fmi2CoSimulation, lag_guid(), Some(&cb)).is_null());
    assert!(logged("instanceName is NULL"));
    assert!(instantiate_raw(Some("  "), fmi2CoSimulation, lag_guid(), Some(&cb)).is_null());
    assert!(logged("instanceName is empty"));

    let no_alloc = fmi2CallbackFunctions {
        allocate_memory: None,
        ..cb
    };
    assert!(instantiate_raw(Some("i"), fmi2CoSimulation, lag_guid(), Some(&no_alloc)).is_null());
    let no_free = fmi2CallbackFunctions {
        free_memory: None,
        ..cb
    };
    assert!(instantiate_raw(Some("i"), fmi2CoSimulation, lag_guid(), Some(&no_free)).is_null());
    assert!(logged(
        "allocateMemory and functions->freeMemory must not be NULL"
    ));

    let before = recorder.lines().len();
    let no_logger = fmi2CallbackFunctions { logger: None, ..cb };
    assert!(instantiate_raw(Some("i"), fmi2CoSimulation, lag_guid(), Some(&no_logger)).is_null());
    assert!(instantiate_raw(Some("i"), fmi2CoSimulation, lag_guid(), None).is_null());
    assert_eq!(recorder.lines().len(), before);

    // The same arguments with everything in place do give an instance.
    let c = instantiate_raw(Some("i"), fmi2CoSimulation, lag_guid(), Some(&cb));
    assert!(!c.is_null());
    // SAFETY: live component, freed once.
    unsafe { fmi2FreeInstance(c) };
}

#[test]
fn one_binary_serves_each_model_by_guid() {
    let mut lag = Fmu::lag();
    let mut gain = Fmu::new(gain_guid());
    assert_ne!(lag_guid(), gain_guid());
    lag.ok(lag.enter_init());
    gain.ok(gain.enter_init());
    // "label" exists only in Lag; Gain has three variables.
    assert_eq!(lag.get_string(vr::LABEL), "lag");
    let mut s: fmi2String = ptr::null();
    // SAFETY: live component, local out-pointer.
    assert_eq!(
        unsafe { fmi2GetString(gain.c(), &vr::LABEL, 1, &mut s) },
        Fmi2Status::Error
    );
    assert!(gain.logged("unknown value reference 5"));
    lag.free();
    gain.free();
}

#[test]
fn resource_uris_are_decoded_or_dropped_with_a_warning() {
    let mut f = Fmu::try_new(lag_guid(), Some("file:///data/my%20fmu/resources"), true);
    f.ok(f.enter_init());
    assert_eq!(f.get_string(vr::RESOURCES), "/data/my fmu/resources");
    f.free();

    let mut f = Fmu::try_new(lag_guid(), Some("http://example.org/r"), true);
    assert!(!f.c().is_null(), "a bad URI must not stop instantiation");
    assert!(f.lines().iter().any(|l| l.status == Status::Warning
        && l.message
            .contains("continuing without the resources folder")));
    f.ok(f.enter_init());
    assert_eq!(f.get_string(vr::RESOURCES), "");
    f.free();

    let mut f = Fmu::try_new(lag_guid(), None, true);
    f.ok(f.enter_init());
    assert_eq!(f.get_string(vr::RESOURCES), "");
    f.free();
}

#[test]
fn every_line_goes_through_a_percent_s_format_with_the_instance_name() {
    let f = Fmu::lag();
    let odd = CString::new("log%s%n").unwrap();
    let p = odd.as_ptr();
    // SAFETY: live component, one valid category string.
    let status = unsafe { fmi2SetDebugLogging(f.c(), fmi2True, 1, &p) };
    assert_eq!(status, Fmi2Status::Error);
    let lines = f.lines();
    let line = lines
        .iter()
        .find(|l| l.message.contains("log%s%n"))
        .expect("named");
    // Verbatim: the message travels as the argument of a "%s" format, never as the format
    // (the importer's logger formats with vsnprintf, which would have eaten "%s%n").
    assert_eq!(line.instance, "inst");
    assert_eq!(line.category, "logStatusError");
    assert_eq!(line.status, Status::Error);
    assert!(lines.iter().all(|l| l.instance == "inst"));
}

#[test]
fn debug_logging_filters_events_but_never_errors() {
    let f = Fmu::try_new(lag_guid(), None, false);
    f.ok(f.setup(0.0, None));
    f.ok(f.enter_init());
    f.ok(f.exit_init());
    f.ok(f.step(0.0, 0.1));
    assert!(f.lines().is_empty(), "logging off: {:#?}", f.lines());
    assert_eq!(f.step(5.0, 0.1), Fmi2Status::Error);
    assert!(
        f.logged("not where the last step ended"),
        "errors are always logged"
    );

    let f = Fmu::try_new(lag_guid(), None, false);
    let events = c"logEvents".as_ptr();
    // SAFETY: live component, one category string.
    f.ok(unsafe { fmi2SetDebugLogging(f.c(), fmi2True, 1, &events) });
    f.ok(f.setup(0.0, None));
    f.ok(f.enter_init());
    f.ok(f.exit_init());
    f.ok(f.step(0.0, 0.1));
    let lines = f.lines();
    assert!(lines
        .iter()
        .any(|l| l.category == "logEvents" && l.message.contains("step 1 ended")));
    assert!(
        lines.iter().all(|l| l.category != "logAll"),
        "traces stay off"
    );

    // Switching everything off again with nCategories = 0.
    // SAFETY: live component; nCategories = 0 never reads the array.
    f.ok(unsafe { fmi2SetDebugLogging(f.c(), fmi2False, 0, ptr::null()) });
    f.clear_log();
    f.ok(f.step(0.1, 0.1));
    assert!(f.lines().is_empty());

    // logAll turns on call traces too.
    // SAFETY: as above.
    f.ok(unsafe { fmi2SetDebugLogging(f.c(), fmi2True, 0, ptr::null()) });
    f.ok(f.step(0.2, 0.1));
    assert!(f
        .lines()
        .iter()
        .any(|l| l.category == "logAll" && l.message == "fmi2DoStep"));
}

#[test]
fn an_unknown_category_changes_nothing() {
    let f = Fmu::try_new(lag_guid(), None, false);
    let names = [c"logEvents".as_ptr(), c"logNothing".as_ptr()];
    // SAFETY: live component, two category strings.
    let status = unsafe { fmi2SetDebugLogging(f.c(), fmi2True, 2, names.as_ptr()) };
    assert_eq!(status, Fmi2Status::Error);
    assert!(f.logged("unknown log category \"logNothing\""));
    // logEvents was not switched on by the refused call: a reset (allowed in Error) and a
    // step log no event.
    // SAFETY: live component.
    f.ok(unsafe { fmi2Reset(f.c()) });
    f.ok(f.enter_init());
    f.ok(f.exit_init());
    f.clear_log();
    f.ok(f.step(0.0, 0.1));
    assert!(f.lines().is_empty(), "{:#?}", f.lines());
}

#[test]
fn reset_restores_start_values_and_keeps_name_and_logging() {
    let f = Fmu::lag_running();
    f.ok(f.set_real(vr::U, 1.0));
    f.ok(f.set_real(vr::K, 4.0));
    f.ok(f.step(0.0, 0.5));
    assert!(f.get_real(vr::Y) > 0.0);
    // SAFETY: live component.
    f.ok(unsafe { fmi2Reset(f.c()) });
    f.ok(f.setup(0.0, None));
    f.ok(f.enter_init());
    assert_eq!(f.get_real(vr::U), 0.0);
    assert_eq!(f.get_real(vr::K), 2.0);
    assert_eq!(f.get_real(vr::Y), 0.0);
    assert_eq!(f.get_int(vr::COUNT), 0);
    f.ok(f.exit_init());
    f.clear_log();
    f.ok(f.step(0.0, 0.1));
    let lines = f.lines();
    assert!(lines
        .iter()
        .any(|l| l.category == "logEvents" && l.instance == "inst"));
}

#[test]
fn a_refused_exit_initialization_leaves_reset_or_a_saved_state() {
    let f = Fmu::lag();
    f.ok(f.set_real(vr::T, 0.0));
    f.ok(f.enter_init());
    let in_init = f.get_state();
    assert_eq!(f.exit_init(), Fmi2Status::Error);
    assert!(f.logged("parameter T = 0 must be > 0"));
    // Stepping is refused in Error; reading is not.
    assert_eq!(f.step(0.0, 0.1), Fmi2Status::Error);
    assert_eq!(f.get_real(vr::T), 0.0);
    // Back to initialization mode through the state saved there, fix T, go on.
    f.ok(f.set_state(in_init));
    f.ok(f.set_real(vr::T, 0.25));
    f.ok(f.exit_init());
    f.ok(f.step(0.0, 0.1));
}

#[test]
fn a_panic_in_the_model_is_fatal_and_only_free_remains() {
    let mut f = Fmu::lag_running();
    f.ok(f.set_real(vr::U, crate::tests::fixture::PANIC_INPUT));
    assert_eq!(f.step(0.0, 0.1), Fmi2Status::Fatal);
    assert!(f.lines().iter().any(|l| l.status == Status::Fatal
        && l.category == "logStatusFatal"
        && l.message.contains("fixture asked to panic")));
    f.clear_log();
    let mut real = 0.0;
    // SAFETY: live component, local out-pointer.
    assert_eq!(
        unsafe { fmi2GetReal(f.c(), &vr::U, 1, &mut real) },
        Fmi2Status::Error
    );
    assert!(f.logged("illegal call sequence: fmi2GetReal in state Fatal"));
    // SAFETY: live component.
    assert_eq!(unsafe { fmi2Reset(f.c()) }, Fmi2Status::Error);
    f.free();
}

#[test]
fn status_queries_of_a_synchronous_fmu() {
    let f = Fmu::lag_running();
    f.ok(f.step(0.0, 0.25));
    // SAFETY: live component, local out-pointers (all calls of this test).
    unsafe {
        let mut status: c_int = -1;
        f.ok(fmi2GetStatus(f.c(), fmi2DoStepStatus, &mut status));
        assert_eq!(status, Fmi2Status::Ok as c_int);
        assert_eq!(
            fmi2GetStatus(f.c(), fmi2PendingStatus, &mut status),
            Fmi2Status::Discard
        );
        assert_eq!(f.last_time(), 0.25);
        let mut terminated = -1;
        f.ok(fmi2GetBooleanStatus(f.c(), fmi2Terminated, &mut terminated));
        assert_eq!(terminated, fmi2False);
        let mut int = 0;
        assert_eq!(
            fmi2GetIntegerStatus(f.c(), fmi2DoStepStatus, &mut int),
            Fmi2Status::Discard
        );
        let mut s: fmi2String = ptr::null();
        assert_eq!(
            fmi2GetStringStatus(f.c(), fmi2PendingStatus, &mut s),
            Fmi2Status::Discard
        );
        let mut real = 0.0;
        assert_eq!(
            fmi2GetRealStatus(f.c(), fmi2DoStepStatus, &mut real),
            Fmi2Status::Discard
        );
        assert_eq!(
            fmi2GetRealStatus(f.c(), fmi2LastSuccessfulTime, ptr::null_mut()),
            Fmi2Status::Error
        );
    }
}

#[test]
fn a_discard_answer_does_not_stop_the_simulation() {
    let f = Fmu::lag_running();
    let mut status: c_int = -1;
    // SAFETY: live component, local out-pointer.
    assert_eq!(
        unsafe { fmi2GetStatus(f.c(), fmi2PendingStatus, &mut status) },
        Fmi2Status::Discard
    );
    f.ok(f.step(0.0, 0.1));
}

#[test]
fn unsupported_functions_say_so() {
    for call in [
        Call::GetDirectionalDerivative,
        Call::SetRealInputDerivatives,
        Call::GetRealOutputDerivatives,
    ] {
        let f = Fmu::lag_running();
        assert_eq!(f.invoke(call, ptr::null_mut(), &[]), Fmi2Status::Error);
        assert!(
            f.logged(&format!("{}: not supported", call.name())),
            "{:#?}",
            f.lines()
        );
    }
}
