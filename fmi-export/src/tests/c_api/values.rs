//! fmi2Get*/fmi2Set*: value references, types, permissions, all-or-nothing.

use super::harness::Fmu;
use crate::functions::*;
use crate::machine::State;
use crate::tests::fixture::{vr, MAX_GAIN};
use crate::types::*;
use std::ptr;

#[test]
fn start_values_read_back_in_initialization_mode() {
    let f = Fmu::lag();
    f.ok(f.enter_init());
    assert_eq!(f.get_real(vr::U), 0.0);
    assert_eq!(f.get_bool(vr::ENABLED), fmi2True);
    assert_eq!(f.get_real(vr::T), 0.5);
    assert_eq!(f.get_real(vr::K), 2.0);
    assert_eq!(f.get_int(vr::N_SUB), 1);
    assert_eq!(f.get_string(vr::LABEL), "lag");
    assert_eq!(f.get_real(vr::RATE), 2.0);
    assert_eq!(f.get_int(vr::ORDER), 1);
}

#[test]
fn sets_before_initialization_refresh_the_outputs() {
    let f = Fmu::lag();
    f.ok(f.set_real(vr::T, 0.25));
    f.ok(f.enter_init());
    assert_eq!(f.get_real(vr::RATE), 4.0, "calculated parameter follows T");
    f.ok(f.set_real(vr::U, 3.0));
    assert_eq!(
        f.get_real(vr::Y_FF),
        3.0,
        "feedthrough output follows u in init mode"
    );
}

#[test]
fn unknown_value_reference_is_named() {
    let f = Fmu::lag_running();
    let mut v = 0.0;
    // SAFETY: live component, local pointers.
    let status = unsafe { fmi2GetReal(f.c(), &99, 1, &mut v) };
    assert_eq!(status, Fmi2Status::Error);
    assert!(
        f.logged("fmi2GetReal: unknown value reference 99"),
        "{:#?}",
        f.lines()
    );

    let f = Fmu::lag_running();
    assert_eq!(f.set_real(1234, 1.0), Fmi2Status::Error);
    assert!(f.logged("unknown value reference 1234"));
}

#[test]
fn wrong_type_is_named() {
    let f = Fmu::lag_running();
    let mut v = 0.0;
    // SAFETY: live component, local pointers.
    assert_eq!(
        unsafe { fmi2GetReal(f.c(), &vr::COUNT, 1, &mut v) },
        Fmi2Status::Error
    );
    assert!(
        f.logged("\"count\" (vr 8) is a Integer variable, not Real"),
        "{:#?}",
        f.lines()
    );

    let f = Fmu::lag_running();
    assert_eq!(f.set_int(vr::U, 1), Fmi2Status::Error);
    assert!(f.logged("\"u\" (vr 0) is a Real variable, not Integer"));

    let f = Fmu::lag_running();
    assert_eq!(f.set_bool(vr::LABEL, 1), Fmi2Status::Error);
    assert!(f.logged("\"label\" (vr 5) is a String variable, not Boolean"));
}

#[test]
fn after_initialization_only_inputs_and_tunable_parameters_can_be_set() {
    let f = Fmu::lag_running();
    f.ok(f.set_real(vr::U, 1.0));
    f.ok(f.set_bool(vr::ENABLED, fmi2False));
    f.ok(f.set_real(vr::K, 3.0));
    assert_eq!(f.get_real(vr::K), 3.0);

    type Set = fn(&Fmu) -> Fmi2Status;
    let cases: [(&str, Set, &str); 3] = [
        (
            "fixed Real parameter",
            |f| f.set_real(vr::T, 1.0),
            "\"T\" (vr 2) is a fixed parameter",
        ),
        (
            "fixed Integer parameter",
            |f| f.set_int(vr::N_SUB, 2),
            "\"n_sub\" (vr 4) is a fixed parameter",
        ),
        (
            "fixed String parameter",
            |f| f.set_string(vr::LABEL, "x"),
            "\"label\" (vr 5) is a fixed parameter",
        ),
    ];
    for (what, set, needle) in cases {
        let g = Fmu::lag_running();
        assert_eq!(set(&g), Fmi2Status::Error, "{what}");
        assert!(g.logged(needle), "{what}: {:#?}", g.lines());
    }
    assert_eq!(f.set_real(vr::T, 1.0), Fmi2Status::Error);
    assert_eq!(f.get_real(vr::T), 0.5, "refused sets change nothing");
}

#[test]
fn outputs_constants_and_calculated_parameters_cannot_be_set() {
    for state in [State::Instantiated, State::StepMode] {
        let make = || {
            if state == State::Instantiated {
                Fmu::lag()
            } else {
                Fmu::lag_running()
            }
        };
        let f = make();
        assert_eq!(f.set_real(vr::Y, 1.0), Fmi2Status::Error);
        assert!(f.logged("\"y\" (vr 6)"), "{:#?}", f.lines());
        let f = make();
        assert_eq!(f.set_real(vr::RATE, 1.0), Fmi2Status::Error);
        assert!(f.logged("\"rate\" (vr 9)"));
        let f = make();
        assert_eq!(f.set_int(vr::ORDER, 2), Fmi2Status::Error);
        assert!(f.logged("\"order\" (vr 10) is a constant"));
        let f = make();
        assert_eq!(f.set_int(vr::COUNT, 2), Fmi2Status::Error);
        assert!(f.logged("\"count\" (vr 8)"));
    }
}

#[test]
fn a_refused_set_writes_nothing() {
    // Instantiated: u and T are settable, y is not; the whole call is refused.
    let f = Fmu::lag();
    assert_eq!(
        f.set_reals(&[vr::U, vr::T, vr::Y], &[5.0, 7.0, 9.0]),
        Fmi2Status::Error
    );
    assert_eq!(f.get_real(vr::U), 0.0);
    assert_eq!(f.get_real(vr::T), 0.5);

    // StepComplete: a NaN tunable parameter after a valid input.
    let f = Fmu::lag_running();
    assert_eq!(
        f.set_reals(&[vr::U, vr::K], &[5.0, f64::NAN]),
        Fmi2Status::Error
    );
    assert!(f.logged("\"k\" (vr 3): value NaN is not finite"));
    assert_eq!(f.get_real(vr::U), 0.0);
    assert_eq!(f.get_real(vr::K), 2.0);

    // An unknown value reference at the end of the list.
    let f = Fmu::lag_running();
    assert_eq!(f.set_reals(&[vr::U, 77], &[5.0, 1.0]), Fmi2Status::Error);
    assert_eq!(f.get_real(vr::U), 0.0);
}

#[test]
fn a_rejected_tunable_change_is_rolled_back() {
    let f = Fmu::lag_running();
    f.ok(f.set_real(vr::K, 7.0));
    let too_big = MAX_GAIN * 10.0;
    // k named twice: the rollback must end at the value from before the call.
    assert_eq!(
        f.set_reals(&[vr::U, vr::K, vr::K], &[4.0, 50.0, too_big]),
        Fmi2Status::Error
    );
    assert!(
        f.logged("parameter k = 1000 exceeds 100"),
        "{:#?}",
        f.lines()
    );
    assert_eq!(f.get_real(vr::K), 7.0);
    assert_eq!(f.get_real(vr::U), 0.0);
}

#[test]
fn non_finite_inputs_pass_to_the_model_parameters_do_not() {
    let f = Fmu::lag_running();
    f.ok(f.set_real(vr::U, f64::NAN));
    assert!(f.get_real(vr::U).is_nan());
    assert_eq!(
        f.step(0.0, 0.1),
        Fmi2Status::Warning,
        "the fixture warns on a NaN input"
    );
    assert!(f.logged("u is not finite"));

    let f = Fmu::lag();
    assert_eq!(f.set_real(vr::T, f64::INFINITY), Fmi2Status::Error);
    assert!(f.logged("\"T\" (vr 2): value inf is not finite"));
}

#[test]
fn booleans_must_be_zero_or_one() {
    let f = Fmu::lag_running();
    assert_eq!(f.set_bool(vr::ENABLED, 2), Fmi2Status::Error);
    assert!(f.logged("\"enabled\" (vr 1): 2 is not an fmi2Boolean"));
    assert_eq!(f.get_bool(vr::ENABLED), fmi2True);
}

#[test]
fn strings_round_trip_and_stay_valid_until_the_next_get() {
    let f = Fmu::lag();
    f.ok(f.set_string(vr::LABEL, "knee ünd hip"));
    f.ok(f.enter_init());
    let vrs = [vr::LABEL, vr::RESOURCES, vr::LABEL];
    let mut out: [fmi2String; 3] = [ptr::null(); 3];
    // SAFETY: live component, arrays of three; the returned pointers are read before the
    // next call on the instance.
    unsafe {
        f.ok(fmi2GetString(f.c(), vrs.as_ptr(), 3, out.as_mut_ptr()));
        assert_eq!(
            std::ffi::CStr::from_ptr(out[0]).to_str(),
            Ok("knee ünd hip")
        );
        assert_eq!(std::ffi::CStr::from_ptr(out[1]).to_str(), Ok(""));
        assert_eq!(
            std::ffi::CStr::from_ptr(out[2]).to_str(),
            Ok("knee ünd hip")
        );
    }

    let f = Fmu::lag();
    let bad = [0xffu8, 0];
    let p = bad.as_ptr().cast::<libc::c_char>();
    // SAFETY: live component, a NUL-terminated (non-UTF-8) string.
    assert_eq!(
        unsafe { fmi2SetString(f.c(), &vr::LABEL, 1, &p) },
        Fmi2Status::Error
    );
    assert!(f.logged("is not UTF-8"));
    let null: fmi2String = ptr::null();
    let f = Fmu::lag();
    // SAFETY: live component; a NULL element is what is being tested.
    assert_eq!(
        unsafe { fmi2SetString(f.c(), &vr::LABEL, 1, &null) },
        Fmi2Status::Error
    );
    assert!(f.logged("value is NULL"));
}

#[test]
fn zero_length_calls_do_nothing_and_null_arrays_are_reported() {
    let f = Fmu::lag_running();
    // SAFETY: nvr = 0 never reads the arrays; the NULL cases are what is tested.
    unsafe {
        f.ok(fmi2GetReal(f.c(), ptr::null(), 0, ptr::null_mut()));
        f.ok(fmi2SetReal(f.c(), ptr::null(), 0, ptr::null()));
        f.ok(fmi2SetString(f.c(), ptr::null(), 0, ptr::null()));
        assert_eq!(
            fmi2GetReal(f.c(), ptr::null(), 1, &mut 0.0),
            Fmi2Status::Error
        );
    }
    assert!(f.logged("fmi2GetReal: vr[] is NULL but nvr > 0"));
    let f = Fmu::lag_running();
    // SAFETY: as above.
    assert_eq!(
        unsafe { fmi2SetReal(f.c(), &vr::U, 1, ptr::null()) },
        Fmi2Status::Error
    );
    assert!(f.logged("fmi2SetReal: value[] is NULL but nvr > 0"));
}

#[test]
fn a_refused_call_puts_the_instance_in_error_where_reading_still_works() {
    let f = Fmu::lag_running();
    f.ok(f.set_real(vr::U, 1.0));
    f.ok(f.step(0.0, 0.1));
    let y = f.get_real(vr::Y);
    assert_eq!(f.set_real(vr::T, 2.0), Fmi2Status::Error);
    assert_eq!(f.get_real(vr::Y), y);
    assert_eq!(f.step(0.1, 0.1), Fmi2Status::Error);
    assert!(f.logged("illegal call sequence: fmi2DoStep in state Error"));
}
