//! The FMI 3.0 calling-sequence matrix, NULL instances, bad arguments and FMU states.

use super::*;
use crate::machine::Table;
use crate::tests::fixture::vr;

#[test]
fn every_function_in_every_state_follows_the_matrix() {
    for &state in Fmi3::STATES {
        for call in Call::ALL {
            let f = lag_in(state);
            // SAFETY: a live instance; `invoke` passes harmless arguments.
            let status = unsafe { invoke(call, f.c) };
            let illegal = f.logged("illegal call sequence");
            let what = format!("{} in {}", call.name(), Fmi3::state_name(state));
            if call == Call::FreeInstance {
                // Allowed everywhere; the instance is gone, so Drop must not free it again.
                let mut f = f;
                f.c = ptr::null_mut();
                continue;
            }
            if let Some(why) = Fmi3::absent(call).filter(|_| !Fmi3::allowed_somewhere(call)) {
                assert_eq!(status, Status::Error, "{what}");
                assert!(f.logged(why), "{what}: {:?}", f.messages());
                assert!(!illegal, "{what}");
            } else if call.allowed_in(state) {
                assert!(!illegal, "{what}: {:?}", f.messages());
            } else {
                assert_eq!(status, Status::Error, "{what}");
                let expected = format!(
                    "illegal call sequence: {} in state {}",
                    call.name(),
                    Fmi3::state_name(state)
                );
                assert!(f.logged(&expected), "{what}: {:?}", f.messages());
                f.assert_failed(state == State::Fatal, &what);
            }
        }
    }
}

#[test]
fn fatal_allows_only_free_instance() {
    for call in Call::ALL {
        assert_eq!(
            call.allowed_in(State::Fatal),
            call == Call::FreeInstance,
            "{}",
            call.name()
        );
    }
}

/// FMI 3.0 walks the core's states but FMI 2.0's step states, and saves in four of them.
#[test]
fn fmi3_has_the_core_states_but_fmi2_s_step_states_and_saves_in_four() {
    let fmi2_only = [
        State::StepInProgress,
        State::StepFailed,
        State::StepCanceled,
    ];
    for state in State::ALL {
        let own = Fmi3::STATES.contains(&state);
        assert_eq!(own, !fmi2_only.contains(&state), "{state:?}");
        if !own {
            for call in Call::ALL {
                assert!(!call.allowed_in(state), "{} in {state:?}", call.name());
            }
        }
        let savable = [
            State::Instantiated,
            State::InitializationMode,
            State::StepMode,
            State::Terminated,
        ];
        assert_eq!(
            <Fmi3 as crate::machine::Machine>::savable(state),
            savable.contains(&state)
        );
    }
}

#[test]
fn every_function_answers_a_null_instance_with_error() {
    for call in Call::ALL {
        // SAFETY: NULL is checked before anything is touched.
        let status = unsafe { invoke(call, ptr::null_mut()) };
        if call != Call::FreeInstance {
            assert_eq!(status, Status::Error, "{}", call.name());
        }
    }
}

#[test]
fn instantiation_refuses_what_it_cannot_serve_and_says_why() {
    let f = Fmu::try_new("{not-a-token}");
    assert!(f.c.is_null());
    assert!(
        f.logged("unknown instantiationToken {not-a-token}"),
        "{:?}",
        f.messages()
    );
    // Model Exchange and Scheduled Execution: NULL and the reason.
    let recorder = Box::<Recorder>::default();
    let env = (&*recorder as *const Recorder).cast_mut().cast();
    let token = CString::new(guid::<Lag>()).unwrap();
    // SAFETY: valid strings and callbacks.
    unsafe {
        let models = crate::tests::fixture::registry();
        let me = fmi3InstantiateModelExchange(
            c"me".as_ptr(),
            token.as_ptr(),
            ptr::null(),
            false,
            false,
            env,
            Some(record),
        );
        assert!(me.is_null());
        let se = fmi3InstantiateScheduledExecution(
            c"se".as_ptr(),
            token.as_ptr(),
            ptr::null(),
            false,
            false,
            env,
            Some(record),
            None,
            None,
            None,
        );
        assert!(se.is_null());
        // No logger at all is allowed in FMI 3.0: the instance just cannot tell anything.
        let silent = fmi3InstantiateCoSimulation(
            c"quiet".as_ptr(),
            token.as_ptr(),
            ptr::null(),
            false,
            false,
            false,
            false,
            ptr::null(),
            0,
            ptr::null_mut(),
            None,
            None,
            models,
        );
        assert!(!silent.is_null());
        assert_eq!(
            fmi3DoStep(
                silent,
                0.0,
                0.1,
                false,
                ptr::null_mut(),
                ptr::null_mut(),
                ptr::null_mut(),
                ptr::null_mut()
            ),
            Status::Error
        );
        fmi3FreeInstance(silent);
        // Event mode is refused: hasEventMode = false.
        let events = fmi3InstantiateCoSimulation(
            c"ev".as_ptr(),
            token.as_ptr(),
            ptr::null(),
            false,
            false,
            true,
            false,
            ptr::null(),
            0,
            env,
            Some(record),
            None,
            models,
        );
        assert!(events.is_null());
    }
    let lines = recorder.lines.lock().unwrap();
    assert!(lines.iter().any(|l| l
        .2
        .contains("fmi3InstantiateModelExchange: this FMU implements Co-Simulation only")));
    assert!(lines
        .iter()
        .any(|l| l.2.contains("fmi3InstantiateScheduledExecution")));
    assert!(lines.iter().any(|l| l.2.contains("hasEventMode = false")));
}

#[test]
fn values_round_trip_by_type_and_time_is_the_independent_variable() {
    let f = Fmu::lag_stepping();
    assert_eq!(f.set_f64(vr::U, 1.5), Status::Ok);
    let (status, last) = f.step(0.0, 0.25);
    assert_eq!(status, Status::Ok);
    assert_eq!(last, 0.25);
    let time = <Lag as crate::model::FmuModel>::VARIABLES.len() as u32;
    assert_eq!(f.get_f64(time), 0.25);
    assert!(f.get_f64(vr::Y) > 0.0);
    // SAFETY: a live instance and locals.
    unsafe {
        let mut b = false;
        assert_eq!(fmi3GetBoolean(f.c, &vr::ENABLED, 1, &mut b, 1), Status::Ok);
        assert!(b);
        let no = false;
        assert_eq!(fmi3SetBoolean(f.c, &vr::ENABLED, 1, &no, 1), Status::Ok);
        assert_eq!(fmi3GetBoolean(f.c, &vr::ENABLED, 1, &mut b, 1), Status::Ok);
        assert!(!b);
        let mut n = 0i32;
        assert_eq!(fmi3GetInt32(f.c, &vr::COUNT, 1, &mut n, 1), Status::Ok);
        assert_eq!(n, 1);
        let mut s: fmi3String = ptr::null();
        assert_eq!(fmi3GetString(f.c, &vr::LABEL, 1, &mut s, 1), Status::Ok);
        assert_eq!(CStr::from_ptr(s).to_str(), Ok("lag"));
    }
}

#[test]
fn bad_arguments_answer_error_and_say_what_is_wrong() {
    type Case<'a> = (&'a str, &'a dyn Fn(&Fmu) -> Status);
    let cases: &[Case] = &[
        ("unknown value reference 999", &|f| {
            let mut v = 0.0;
            // SAFETY: a live instance and locals.
            unsafe { fmi3GetFloat64(f.c, &999, 1, &mut v, 1) }
        }),
        ("nValues = 2 differs from nValueReferences = 1", &|f| {
            let mut v = [0.0; 2];
            // SAFETY: as above.
            unsafe { fmi3GetFloat64(f.c, &vr::Y, 1, v.as_mut_ptr(), 2) }
        }),
        ("is a Float64 variable, not Int32", &|f| {
            let mut v = 0;
            // SAFETY: as above.
            unsafe { fmi3GetInt32(f.c, &vr::Y, 1, &mut v, 1) }
        }),
        (
            "is a Float64 variable, not Float32; this FMU has no Float32 variables",
            &|f| {
                let mut v = 0.0f32;
                // SAFETY: as above.
                unsafe { fmi3GetFloat32(f.c, &vr::Y, 1, &mut v, 1) }
            },
        ),
        ("this FMU has no UInt64 variables", &|f| {
            let v = 1u64;
            // SAFETY: as above.
            unsafe { fmi3SetUInt64(f.c, &vr::COUNT, 1, &v, 1) }
        }),
        ("this FMU has no Binary variables", &|f| {
            let (size, data) = (1usize, [0u8].as_ptr());
            // SAFETY: as above.
            unsafe { fmi3SetBinary(f.c, &vr::LABEL, 1, &size, &data, 1) }
        }),
        ("is the independent variable and cannot be set", &|f| {
            f.set_f64(<Lag as crate::model::FmuModel>::VARIABLES.len() as u32, 1.0)
        }),
        ("valueReferences[] is NULL but nValueReferences > 0", &|f| {
            let mut v = 0.0;
            // SAFETY: NULL with a length: the FMU must check it.
            unsafe { fmi3GetFloat64(f.c, ptr::null(), 1, &mut v, 1) }
        }),
        ("lastSuccessfulTime is NULL", &|f| {
            let mut b = false;
            // SAFETY: as above.
            unsafe {
                fmi3DoStep(
                    f.c,
                    0.0,
                    0.1,
                    false,
                    &mut b,
                    &mut b.clone(),
                    &mut b.clone(),
                    ptr::null_mut(),
                )
            }
        }),
        ("is not where the last step ended", &|f| f.step(1.0, 0.1).0),
        ("communicationStepSize = 0 must be finite and > 0", &|f| {
            f.step(0.0, 0.0).0
        }),
        ("dependencies are declared for outputs only", &|f| {
            let mut n = 0;
            // SAFETY: as above.
            unsafe { fmi3GetNumberOfVariableDependencies(f.c, vr::U, &mut n) }
        }),
        ("providesDirectionalDerivatives = false", &|f| {
            // SAFETY: no arrays are read.
            unsafe {
                fmi3GetDirectionalDerivative(
                    f.c,
                    ptr::null(),
                    0,
                    ptr::null(),
                    0,
                    ptr::null(),
                    0,
                    ptr::null_mut(),
                    0,
                )
            }
        }),
    ];
    for (needle, call) in cases {
        let f = Fmu::lag_stepping();
        assert_eq!(call(&f), Status::Error, "{needle}");
        assert!(f.logged(needle), "{needle}: {:?}", f.messages());
        f.assert_failed(false, needle);
    }
}

#[test]
fn dependencies_list_the_inputs_an_output_depends_on() {
    let f = Fmu::lag_stepping();
    for out in [vr::Y, vr::Y_FF] {
        let mut n = usize::MAX;
        // SAFETY: a live instance and arrays of `n` elements.
        unsafe {
            assert_eq!(
                fmi3GetNumberOfVariableDependencies(f.c, out, &mut n),
                Status::Ok
            );
            let (mut e1, mut ind, mut e2, mut kinds) =
                (vec![9; n], vec![99; n], vec![9; n], vec![0; n]);
            assert_eq!(
                fmi3GetVariableDependencies(
                    f.c,
                    out,
                    e1.as_mut_ptr(),
                    ind.as_mut_ptr(),
                    e2.as_mut_ptr(),
                    kinds.as_mut_ptr(),
                    n
                ),
                Status::Ok
            );
            let table = <Lag as crate::model::FmuModel>::VARIABLES;
            for i in 0..n {
                assert_eq!((e1[i], e2[i], kinds[i]), (0, 0, fmi3Dependent));
                assert_eq!(
                    table[ind[i] as usize].causality,
                    crate::variables::Causality::Input
                );
            }
        }
    }
}

#[test]
fn a_state_rolls_back_bit_for_bit_and_serializes_to_the_same_bytes() {
    let f = Fmu::lag_stepping();
    assert_eq!(f.set_f64(vr::U, 1.0), Status::Ok);
    let mut t = 0.0;
    for _ in 0..5 {
        assert_eq!(f.step(t, 0.1).0, Status::Ok);
        t += 0.1;
    }
    let saved = f.get_state();
    let bytes = f.serialize(saved);
    let run = |f: &Fmu, t0: f64| -> Vec<u64> {
        let mut t = t0;
        (0..5)
            .map(|_| {
                assert_eq!(f.step(t, 0.1).0, Status::Ok);
                t += 0.1;
                f.get_f64(vr::Y).to_bits()
            })
            .collect()
    };
    let first = run(&f, t);
    // SAFETY: a state of this instance.
    assert_eq!(unsafe { fmi3SetFMUState(f.c, saved) }, Status::Ok);
    assert_eq!(run(&f, t), first, "rollback");
    let (status, back) = f.deserialize(&bytes);
    assert_eq!(status, Status::Ok);
    assert_eq!(
        f.serialize(back),
        bytes,
        "serialize ∘ deserialize is the identity"
    );
    // SAFETY: as above.
    assert_eq!(unsafe { fmi3SetFMUState(f.c, back) }, Status::Ok);
    assert_eq!(run(&f, t), first, "deserialized state");
    // In another instance, too.
    let g = Fmu::lag();
    let (status, other) = g.deserialize(&bytes);
    assert_eq!(status, Status::Ok);
    // SAFETY: a state of `g`.
    assert_eq!(unsafe { fmi3SetFMUState(g.c, other) }, Status::Ok);
    // Stepping again (allowed in step mode only) is the proof the state came back too.
    assert_eq!(run(&g, t), first, "another instance");
    // Damaged bytes are refused.
    let mut damaged = bytes.clone();
    *damaged.last_mut().unwrap() ^= 1;
    assert_eq!(g.deserialize(&damaged).0, Status::Error);
    assert!(g.logged("checksum"), "{:?}", g.messages());
}
