//! Bad input through the C ABI of the real shared library: NULL instances, arrays and strings,
//! unknown value references, wrong types, bad step sizes and communication points, Booleans
//! other than 0 and 1, every rule of the parameter validation, sets the state does not allow,
//! and bad arguments to fmi2Instantiate. Each answers fmi2Error (or NULL) with a message that
//! names the problem; none crashes, and the instance can be reset and used again.

use crate::common;

use common::reliability::*;
use fmi_import::{ffi, Causality, Instance, LogSink, Status, VarType};
use std::ffi::{c_int, CString};
use std::ptr;
use std::time::Instant;

fn initialized(f: &Fmus, m: Model) -> Instance {
    let inst = f.instance(m, "bad input");
    initialize(&inst);
    inst
}

#[test]
fn a_null_instance_answers_error_from_every_function() {
    let f = Fmus::load();
    for m in Model::BOTH {
        let fx = *f.lib(m).functions();
        let c: ffi::fmi2Component = ptr::null_mut();
        let mut st: ffi::fmi2FMUstate = ptr::null_mut();
        let (mut r, mut i, mut b, mut s) = (0.0, 0, 0, ptr::null());
        let vr = 0u32;
        let mut n = 0usize;
        let mut byte: ffi::fmi2Byte = 0;
        // SAFETY: every pointer points to a local; the NULL component is what is tested.
        let answers = unsafe {
            [
                (fx.set_debug_logging)(c, 1, 0, ptr::null()),
                (fx.setup_experiment)(c, 0, 0.0, 0.0, 0, 0.0),
                (fx.enter_initialization_mode)(c),
                (fx.exit_initialization_mode)(c),
                (fx.terminate)(c),
                (fx.reset)(c),
                (fx.get_real)(c, &vr, 1, &mut r),
                (fx.get_integer)(c, &vr, 1, &mut i),
                (fx.get_boolean)(c, &vr, 1, &mut b),
                (fx.get_string)(c, &vr, 1, &mut s),
                (fx.set_real)(c, &vr, 1, &r),
                (fx.set_integer)(c, &vr, 1, &i),
                (fx.set_boolean)(c, &vr, 1, &b),
                (fx.set_string)(c, &vr, 1, &s),
                (fx.get_fmu_state)(c, &mut st),
                (fx.set_fmu_state)(c, st),
                (fx.free_fmu_state)(c, &mut st),
                (fx.serialized_fmu_state_size)(c, st, &mut n),
                (fx.serialize_fmu_state)(c, st, &mut byte, 1),
                (fx.deserialize_fmu_state)(c, &byte, 1, &mut st),
                (fx.get_directional_derivative)(c, &vr, 1, &vr, 1, &r, &mut r),
                (fx.set_real_input_derivatives)(c, &vr, 1, &i, &r),
                (fx.get_real_output_derivatives)(c, &vr, 1, &i, &mut r),
                (fx.do_step)(c, 0.0, H, 1),
                (fx.cancel_step)(c),
                (fx.get_status)(c, 0, &mut i),
                (fx.get_real_status)(c, 2, &mut r),
                (fx.get_integer_status)(c, 0, &mut i),
                (fx.get_boolean_status)(c, 3, &mut b),
                (fx.get_string_status)(c, 1, &mut s),
            ]
        };
        for (k, a) in answers.iter().enumerate() {
            assert_eq!(*a, ffi::fmi2Error, "{}: function {k}", m.identifier());
        }
        // SAFETY: fmi2FreeInstance(NULL) is a no-op by the standard.
        unsafe { (fx.free_instance)(c) };
    }
}

#[test]
fn null_arrays_and_strings_are_named() {
    let f = Fmus::load();
    for m in Model::BOTH {
        let vr = [f.vr(m, "tau1")];
        let real = [0.0];
        let int = [0];
        let s = CString::new("x").unwrap();
        let strings = [s.as_ptr()];
        type Raw = Box<dyn Fn(&Instance) -> c_int>;
        // SAFETY (every closure): the component is live; the NULL pointer is the one tested,
        // every other pointer points to an array of the length passed.
        let cases: Vec<(&str, bool, Vec<&str>, Raw)> = vec![
            (
                "get_real vr",
                true,
                vec!["fmi2GetReal", "vr[] is NULL"],
                Box::new(move |i| unsafe {
                    (i.functions().get_real)(i.component(), ptr::null(), 1, [0.0].as_mut_ptr())
                }),
            ),
            (
                "get_real value",
                true,
                vec!["fmi2GetReal", "value[] is NULL"],
                Box::new(move |i| unsafe {
                    (i.functions().get_real)(i.component(), vr.as_ptr(), 1, ptr::null_mut())
                }),
            ),
            (
                "get_integer",
                true,
                vec!["fmi2GetInteger", "value[] is NULL"],
                Box::new(move |i| unsafe {
                    (i.functions().get_integer)(i.component(), vr.as_ptr(), 1, ptr::null_mut())
                }),
            ),
            (
                "get_boolean",
                true,
                vec!["fmi2GetBoolean", "vr[] is NULL"],
                Box::new(move |i| unsafe {
                    (i.functions().get_boolean)(i.component(), ptr::null(), 1, [0].as_mut_ptr())
                }),
            ),
            (
                "get_string",
                true,
                vec!["fmi2GetString", "value[] is NULL"],
                Box::new(move |i| unsafe {
                    (i.functions().get_string)(i.component(), vr.as_ptr(), 1, ptr::null_mut())
                }),
            ),
            (
                "set_real vr",
                false,
                vec!["fmi2SetReal", "vr[] is NULL"],
                Box::new(move |i| unsafe {
                    (i.functions().set_real)(i.component(), ptr::null(), 1, real.as_ptr())
                }),
            ),
            (
                "set_real value",
                false,
                vec!["fmi2SetReal", "value[] is NULL"],
                Box::new(move |i| unsafe {
                    (i.functions().set_real)(i.component(), vr.as_ptr(), 1, ptr::null())
                }),
            ),
            (
                "set_integer",
                false,
                vec!["fmi2SetInteger", "value[] is NULL"],
                Box::new(move |i| unsafe {
                    (i.functions().set_integer)(i.component(), vr.as_ptr(), 1, ptr::null())
                }),
            ),
            (
                "set_boolean",
                false,
                vec!["fmi2SetBoolean", "vr[] is NULL"],
                Box::new(move |i| unsafe {
                    (i.functions().set_boolean)(i.component(), ptr::null(), 1, int.as_ptr())
                }),
            ),
            (
                "set_string array",
                false,
                vec!["fmi2SetString", "value[] is NULL"],
                Box::new(move |i| unsafe {
                    (i.functions().set_string)(i.component(), vr.as_ptr(), 1, ptr::null())
                }),
            ),
            (
                "debug categories",
                false,
                vec![
                    "fmi2SetDebugLogging",
                    "categories[] with nCategories > 0 is NULL",
                ],
                Box::new(|i| unsafe {
                    (i.functions().set_debug_logging)(i.component(), 1, 2, ptr::null())
                }),
            ),
            (
                "debug category",
                false,
                vec!["fmi2SetDebugLogging", "categories[1] is NULL"],
                Box::new(move |i| unsafe {
                    let cats = [strings[0], ptr::null()];
                    (i.functions().set_debug_logging)(i.component(), 1, 2, cats.as_ptr())
                }),
            ),
            (
                "get state",
                true,
                vec!["fmi2GetFMUstate", "FMUstate is NULL"],
                Box::new(|i| unsafe {
                    (i.functions().get_fmu_state)(i.component(), ptr::null_mut())
                }),
            ),
            (
                "set state",
                true,
                vec!["fmi2SetFMUstate", "not a state of this instance"],
                Box::new(|i| unsafe {
                    (i.functions().set_fmu_state)(i.component(), ptr::null_mut())
                }),
            ),
            (
                "free state",
                true,
                vec!["fmi2FreeFMUstate", "FMUstate is NULL"],
                Box::new(|i| unsafe {
                    (i.functions().free_fmu_state)(i.component(), ptr::null_mut())
                }),
            ),
            (
                "state size",
                true,
                vec!["fmi2SerializedFMUstateSize", "not a state of this instance"],
                Box::new(|i| unsafe {
                    let mut n = 0;
                    (i.functions().serialized_fmu_state_size)(
                        i.component(),
                        ptr::null_mut(),
                        &mut n,
                    )
                }),
            ),
            (
                "deserialize bytes",
                true,
                vec!["fmi2DeSerializeFMUstate", "serializedState is NULL"],
                Box::new(|i| unsafe {
                    let mut st = ptr::null_mut();
                    (i.functions().deserialize_fmu_state)(i.component(), ptr::null(), 10, &mut st)
                }),
            ),
            (
                "deserialize out",
                true,
                vec!["fmi2DeSerializeFMUstate", "FMUstate is NULL"],
                Box::new(|i| unsafe {
                    (i.functions().deserialize_fmu_state)(
                        i.component(),
                        [0].as_ptr(),
                        1,
                        ptr::null_mut(),
                    )
                }),
            ),
            (
                "status",
                true,
                vec!["fmi2GetStatus", "value is NULL"],
                Box::new(|i| unsafe {
                    (i.functions().get_status)(i.component(), 0, ptr::null_mut())
                }),
            ),
            (
                "real status",
                true,
                vec!["fmi2GetRealStatus", "value is NULL"],
                Box::new(|i| unsafe {
                    (i.functions().get_real_status)(i.component(), 2, ptr::null_mut())
                }),
            ),
            (
                "boolean status",
                true,
                vec!["fmi2GetBooleanStatus", "value is NULL"],
                Box::new(|i| unsafe {
                    (i.functions().get_boolean_status)(i.component(), 3, ptr::null_mut())
                }),
            ),
        ];
        for (what, init, parts, call) in cases {
            let inst = if init {
                initialized(&f, m)
            } else {
                f.instance(m, "bad input")
            };
            let status = Status::from_raw(call(&inst));
            let lines = inst.take_log();
            assert_eq!(
                status,
                Status::Error,
                "{}: {what}: {lines:#?}",
                m.identifier()
            );
            assert!(
                logged(&lines, &parts),
                "{}: {what}: {lines:#?}",
                m.identifier()
            );
            expect_ok(inst.reset(), &inst, "fmi2Reset");
            initialize(&inst);
        }
        // Saved-state calls with NULL buffers, on a real saved state.
        let inst = initialized(&f, m);
        let (s, state) = inst.get_fmu_state();
        expect_ok(s, &inst, "fmi2GetFMUstate");
        let state = state.unwrap();
        // SAFETY: live component and state; the NULL out-pointers are what is tested.
        unsafe {
            let fx = inst.functions();
            let r =
                (fx.serialized_fmu_state_size)(inst.component(), state.as_raw(), ptr::null_mut());
            expect_error(
                Status::from_raw(r),
                &inst,
                &["fmi2SerializedFMUstateSize", "size is NULL"],
            );
            let r = (fx.serialize_fmu_state)(inst.component(), state.as_raw(), ptr::null_mut(), 10);
            expect_error(
                Status::from_raw(r),
                &inst,
                &["fmi2SerializeFMUstate", "serializedState is NULL"],
            );
            let mut small = [0 as ffi::fmi2Byte; 10];
            let r =
                (fx.serialize_fmu_state)(inst.component(), state.as_raw(), small.as_mut_ptr(), 10);
            expect_error(
                Status::from_raw(r),
                &inst,
                &["fmi2SerializeFMUstate", "size = 10 differs"],
            );
        }
        // A NULL string among the values of fmi2SetString.
        if m == Model::Leg {
            let inst = f.instance(m, "bad input");
            let vr = f.vr(m, "scenario");
            let values: [ffi::fmi2String; 1] = [ptr::null()];
            // SAFETY: one value reference and one (NULL) string.
            let r =
                unsafe { (inst.functions().set_string)(inst.component(), &vr, 1, values.as_ptr()) };
            expect_error(
                Status::from_raw(r),
                &inst,
                &["fmi2SetString", "\"scenario\"", "value is NULL"],
            );
            let inst = f.instance(m, "bad input");
            let bad = [0xffu8, 0xfe, 0];
            let values: [ffi::fmi2String; 1] = [bad.as_ptr().cast()];
            // SAFETY: as above, a NUL-terminated (non-UTF-8) string.
            let r =
                unsafe { (inst.functions().set_string)(inst.component(), &vr, 1, values.as_ptr()) };
            expect_error(Status::from_raw(r), &inst, &["fmi2SetString", "not UTF-8"]);
        }
    }
}

#[test]
fn zero_length_calls_touch_no_pointer() {
    let f = Fmus::load();
    for m in Model::BOTH {
        let inst = f.instance(m, "nvr = 0");
        let fx = *inst.functions();
        let c = inst.component();
        // SAFETY: nvr = 0, so the (NULL) arrays are never read or written.
        let before = unsafe {
            [
                (fx.set_real)(c, ptr::null(), 0, ptr::null()),
                (fx.set_integer)(c, ptr::null(), 0, ptr::null()),
                (fx.set_boolean)(c, ptr::null(), 0, ptr::null()),
                (fx.set_string)(c, ptr::null(), 0, ptr::null()),
                (fx.set_debug_logging)(c, 0, 0, ptr::null()),
            ]
        };
        initialize(&inst);
        // SAFETY: as above.
        let after = unsafe {
            [
                (fx.get_real)(c, ptr::null(), 0, ptr::null_mut()),
                (fx.get_integer)(c, ptr::null(), 0, ptr::null_mut()),
                (fx.get_boolean)(c, ptr::null(), 0, ptr::null_mut()),
                (fx.get_string)(c, ptr::null(), 0, ptr::null_mut()),
                (fx.set_real)(c, ptr::null(), 0, ptr::null()),
            ]
        };
        for a in before.iter().chain(&after) {
            assert_eq!(
                *a,
                ffi::fmi2OK,
                "{}: {:#?}",
                m.identifier(),
                inst.log_lines()
            );
        }
        expect_ok(inst.do_step(0.0, H, true), &inst, "fmi2DoStep");
    }
}

#[test]
fn unknown_value_references_are_named_and_nothing_is_written() {
    let f = Fmus::load();
    for m in Model::BOTH {
        let n = f.md(m).variables.len() as u32;
        let input = f.vrs(m, Causality::Input, VarType::Real)[0];
        for bad in [n, n + 1, 9999, u32::MAX] {
            let inst = initialized(&f, m);
            let before = f.observe(m, &inst);
            let s = inst.set_real(&[input, bad], &[0.25, 0.5]);
            expect_error(
                s,
                &inst,
                &["fmi2SetReal", &format!("unknown value reference {bad}")],
            );
            assert!(f.observe(m, &inst) == before, "a refused set wrote");
            let mut v = [0.0];
            let s = inst.get_real(&[bad], &mut v);
            expect_error(
                s,
                &inst,
                &["fmi2GetReal", &format!("unknown value reference {bad}")],
            );
            let mut i = [0];
            expect_error(
                inst.get_integer(&[bad], &mut i),
                &inst,
                &["unknown value reference"],
            );
            let mut b = [false];
            expect_error(
                inst.get_boolean(&[bad], &mut b),
                &inst,
                &["unknown value reference"],
            );
            let mut s = [None];
            expect_error(
                inst.get_string(&[bad], &mut s),
                &inst,
                &["unknown value reference"],
            );
        }
    }
}

#[test]
fn wrong_types_are_named() {
    let f = Fmus::load();
    let c = Model::Controller;
    let (mode, tau1, resume, q1) = (
        f.vr(c, "mode"),
        f.vr(c, "tau1"),
        f.vr(c, "resume"),
        f.vr(c, "q1"),
    );
    // each refusal puts the instance in Error, so every case gets its own
    let fresh = || initialized(&f, c);
    let inst = fresh();
    expect_error(
        inst.get_real(&[mode], &mut [0.0]),
        &inst,
        &["fmi2GetReal", "\"mode\"", "is a Integer variable, not Real"],
    );
    let inst = fresh();
    expect_error(
        inst.get_integer(&[tau1], &mut [0]),
        &inst,
        &[
            "fmi2GetInteger",
            "\"tau1\"",
            "is a Real variable, not Integer",
        ],
    );
    let inst = fresh();
    expect_error(
        inst.get_boolean(&[tau1], &mut [false]),
        &inst,
        &["fmi2GetBoolean", "\"tau1\"", "not Boolean"],
    );
    let inst = fresh();
    expect_error(
        inst.get_string(&[tau1], &mut [None]),
        &inst,
        &["fmi2GetString", "\"tau1\"", "not String"],
    );
    let inst = fresh();
    expect_error(
        inst.set_real(&[resume], &[1.0]),
        &inst,
        &[
            "fmi2SetReal",
            "\"resume\"",
            "is a Boolean variable, not Real",
        ],
    );
    let inst = fresh();
    expect_error(
        inst.set_boolean(&[q1], &[true]),
        &inst,
        &["fmi2SetBoolean", "\"q1\"", "not Boolean"],
    );
    let inst = fresh();
    expect_error(
        inst.set_integer(&[q1], &[1]),
        &inst,
        &["fmi2SetInteger", "\"q1\"", "not Integer"],
    );
    let l = Model::Leg;
    let leg = f.instance(l, "types");
    let s = leg.set_string(&[f.vr(l, "tau1")], &["1.0"]).unwrap();
    expect_error(s, &leg, &["fmi2SetString", "\"tau1\"", "not String"]);
    let leg = f.instance(l, "types");
    expect_error(
        leg.set_real(&[f.vr(l, "scenario")], &[1.0]),
        &leg,
        &["fmi2SetReal", "\"scenario\"", "is a String variable"],
    );
}

#[test]
fn booleans_other_than_zero_and_one_are_refused() {
    let f = Fmus::load();
    let c = Model::Controller;
    for name in ["resume", "D_learning_consistent"] {
        for bad in [2, -1, 255, c_int::MAX] {
            let inst = f.instance(c, "booleans");
            let vr = f.vr(c, name);
            // SAFETY: one value reference, one value.
            let r = unsafe { (inst.functions().set_boolean)(inst.component(), &vr, 1, &bad) };
            expect_error(
                Status::from_raw(r),
                &inst,
                &[
                    "fmi2SetBoolean",
                    name,
                    &format!("{bad} is not an fmi2Boolean"),
                ],
            );
        }
    }
}

#[test]
fn bad_step_sizes_and_communication_points_are_refused() {
    let f = Fmus::load();
    for m in Model::BOTH {
        let inst = initialized(&f, m);
        expect_ok(inst.do_step(0.0, H, true), &inst, "fmi2DoStep");
        let (s, state) = inst.get_fmu_state();
        expect_ok(s, &inst, "fmi2GetFMUstate");
        let state = state.unwrap();
        let before = f.observe(m, &inst);
        let cases: [(f64, f64, &str); 11] = [
            (H, 0.0, "communicationStepSize = 0 must be finite and > 0"),
            (
                H,
                -H,
                "communicationStepSize = -0.001 must be finite and > 0",
            ),
            (
                H,
                f64::NAN,
                "communicationStepSize = NaN must be finite and > 0",
            ),
            (H, f64::INFINITY, "must be finite and > 0"),
            (H, f64::NEG_INFINITY, "must be finite and > 0"),
            (f64::NAN, H, "currentCommunicationPoint = NaN is not finite"),
            (f64::INFINITY, H, "is not finite"),
            (3.0 * H, H, "is not where the last step ended"),
            (0.0, H, "is not where the last step ended"),
            (-1.0, H, "is not where the last step ended"),
            (H + 1e-6, H, "is not where the last step ended"),
        ];
        for (t, h, message) in cases {
            let s = inst.do_step(t, h, true);
            expect_error(s, &inst, &["fmi2DoStep", message]);
            assert!(
                f.observe(m, &inst) == before,
                "a refused step changed values"
            );
            expect_ok(inst.set_fmu_state(&state), &inst, "fmi2SetFMUstate");
        }
        // masters that add up h drift by rounding only; that is accepted
        expect_ok(
            inst.do_step(H + 1e-15, H, true),
            &inst,
            "a point within the tolerance",
        );
    }
}

/// Runs `call` on its own thread and gives up after 10 s, so that a call that would compute
/// for hours fails the test instead of stalling the suite.
fn bounded(
    inst: Instance,
    call: impl FnOnce(&Instance) -> Status + Send + 'static,
) -> (Status, Vec<fmi_import::LogLine>) {
    let (tx, rx) = std::sync::mpsc::channel();
    std::thread::spawn(move || {
        let status = call(&inst);
        let _ = tx.send((status, inst.take_log()));
    });
    rx.recv_timeout(std::time::Duration::from_secs(10))
        .expect("the call did not return within 10 s")
}

/// A step so long that the model would compute for hours is refused at once.
#[test]
fn steps_too_long_for_the_model_are_refused_without_computing_them() {
    let f = Fmus::load();
    let started = Instant::now();
    let c = initialized(&f, Model::Controller);
    let (s, lines) = bounded(c, |c| c.do_step(0.0, 1e12, true));
    assert_eq!(s, Status::Error, "{lines:#?}");
    assert!(
        logged(&lines, &["fmi2DoStep", "exceeds the task period T = 10 s"]),
        "{lines:#?}"
    );
    let leg = initialized(&f, Model::Leg);
    let (s, lines) = bounded(leg, |l| l.do_step(0.0, 1e12, true));
    assert_eq!(s, Status::Error, "{lines:#?}");
    assert!(
        logged(&lines, &["fmi2DoStep", "RK4 sub-steps"]),
        "{lines:#?}"
    );
    let leg = f.instance(Model::Leg, "tiny sub-step");
    expect_ok(
        leg.set_real(&[f.vr(Model::Leg, "max_substep")], &[1e-300]),
        &leg,
        "set",
    );
    initialize(&leg);
    let (s, lines) = bounded(leg, |l| l.do_step(0.0, H, true));
    assert_eq!(s, Status::Error, "{lines:#?}");
    assert!(
        logged(&lines, &["fmi2DoStep", "RK4 sub-steps"]),
        "{lines:#?}"
    );
    // A hang guard, not a speed test: the refused steps would compute for hours, so a
    // refusal that computed first could not finish within a minute.
    assert!(
        started.elapsed().as_secs_f64() < 60.0,
        "{:?}",
        started.elapsed()
    );
    // the longest steps still allowed are taken
    let c = initialized(&f, Model::Controller);
    expect_ok(c.do_step(0.0, 10.0, true), &c, "a step of one period");
    let leg = initialized(&f, Model::Leg);
    expect_ok(leg.do_step(0.0, 1.0, true), &leg, "a one-second step");
}

#[test]
fn non_finite_inputs_stop_the_leg_step_with_their_name() {
    let f = Fmus::load();
    let m = Model::Leg;
    for name in ["tau1", "tau2", "q_des1", "q_des2", "dq_des1", "dq_des2"] {
        for bad in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
            let inst = initialized(&f, m);
            expect_ok(
                inst.set_real(&[f.vr(m, name)], &[bad]),
                &inst,
                "inputs may be set to anything",
            );
            let before = f.observe(m, &inst);
            expect_error(
                inst.do_step(0.0, H, true),
                &inst,
                &[
                    "fmi2DoStep",
                    &format!("input {name} is not a finite number"),
                ],
            );
            let after = f.observe(m, &inst);
            assert!(after == before, "{name}: the refused step moved the leg");
        }
    }
}

#[test]
fn a_non_finite_value_is_refused_for_every_parameter() {
    let f = Fmus::load();
    for m in Model::BOTH {
        let params: Vec<(String, u32)> = f
            .md(m)
            .variables
            .iter()
            .filter(|v| v.causality == Causality::Parameter && v.var_type == VarType::Real)
            .map(|v| (v.name.clone(), v.value_reference))
            .collect();
        assert!(params.len() > 5);
        let inst = f.instance(m, "non-finite parameters");
        for (name, vr) in &params {
            for bad in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
                let s = inst.set_real(&[*vr], &[bad]);
                expect_error(
                    s,
                    &inst,
                    &[
                        "fmi2SetReal",
                        &format!("\"{name}\" (vr {vr})"),
                        "is not finite",
                    ],
                );
                expect_ok(inst.reset(), &inst, "fmi2Reset");
            }
        }
        initialize(&inst);
    }
}

/// Settings that break one rule of the controller's parameter validation, with the parameter
/// the refusal must name; one case (or more) per rule of `Params::validate`. Rules that only
/// require a value to be finite are covered by the test above: non-finite values never get in.
fn controller_rule_breakers() -> Vec<(&'static str, Vec<(&'static str, f64)>)> {
    use std::f64::consts::FRAC_PI_2;
    vec![
        ("a", vec![("a", -0.1)]),
        ("a", vec![("a", 0.0)]),
        ("b", vec![("b", 0.0)]),
        ("b", vec![("b", 0.3)]),
        ("d", vec![("d", -0.1)]),
        ("d", vec![("c", -0.5)]),
        ("T_smo", vec![("T_smo", -1.0)]),
        ("L0", vec![("L0_11", -1.0)]),
        ("L0", vec![("L0_12", 1.0)]),
        ("L0", vec![("L0_12", 5.0), ("L0_21", 5.0)]),
        ("r_par_min", vec![("r_par_min", 0.0)]),
        ("eta_up", vec![("eta_up", 1.0)]),
        ("eta_up", vec![("eta_up", 0.0)]),
        ("eta_down", vec![("eta_down", 0.1)]),
        ("eta_down", vec![("eta_down", -1.0)]),
        ("Q_K", vec![("Q_K_11", 0.0)]),
        ("Q_D", vec![("Q_D_22", -1.0)]),
        ("Q_tauc", vec![("Q_tauc_12", 40.0), ("Q_tauc_21", 40.0)]),
        ("Q_tauc", vec![("Q_tauc_21", 1.0)]),
        ("r_ort_min", vec![("r_ort_min", -0.1)]),
        ("r_ort_min", vec![("r_ort_min", 0.9)]),
        ("zeta_up", vec![("zeta_up", 0.0)]),
        ("zeta_up", vec![("zeta_up", 1.0)]),
        ("zeta_down", vec![("zeta_down", -1.0)]),
        ("zeta_down", vec![("zeta_down", 0.0)]),
        ("T", vec![("T", 0.0)]),
        ("T", vec![("T", -10.0)]),
        ("ts", vec![("ts", -1e-3)]),
        ("ts", vec![("ts", 0.0)]),
        ("T", vec![("T", 10.0005)]),
        ("T", vec![("ts", 3e-3)]),
        // a period of 10¹⁰ samples would ask for 800 GB of learning buffers
        ("T", vec![("T", 1e7)]),
        ("T", vec![("ts", 1e-300)]),
        ("M_im", vec![("M_im_22", -1.0)]),
        ("B_im", vec![("B_im_12", 100.0), ("B_im_21", 100.0)]),
        ("s_min", vec![("s_min", 0.0)]),
        ("theta_c", vec![("theta_c", FRAC_PI_2)]),
        ("theta_c", vec![("theta_c", 0.0)]),
        ("A", vec![("A_11", 0.0)]),
        ("A", vec![("A_12", 1.0)]),
        ("m1", vec![("m1", 0.0)]),
        ("m2", vec![("m2", -8.0)]),
        ("l1", vec![("l1", 0.0)]),
        ("l2", vec![("l2", -0.4)]),
        ("lc1", vec![("lc1", 0.0)]),
        ("lc2", vec![("lc2", -0.4)]),
        ("g", vec![("g", -9.81)]),
        ("gamma_margin", vec![("gamma_margin", 0.0)]),
        ("gamma_margin", vec![("gamma_margin", 1.0)]),
        ("L_max", vec![("L_max", 0.0)]),
        ("L_max", vec![("L_max", 3.0)]),
        ("T_beta", vec![("T_beta", -1.0)]),
        ("T_brake", vec![("T_brake", -0.5)]),
        ("tau_max", vec![("tau_max", 0.0)]),
        ("q1_min", vec![("q1_min", 2.0)]),
        ("q2_min", vec![("q2_min", 0.0)]),
        ("q2_min", vec![("q2_max", -3.0)]),
        ("dq_max", vec![("dq_max", 0.0)]),
        ("Fh_max", vec![("Fh_max", -1.0)]),
        ("resume_speed", vec![("resume_speed", 0.0)]),
    ]
}

fn exit_is_refused(f: &Fmus, m: Model, name: &str, settings: &[(&str, f64)]) {
    let inst = f.instance(m, "parameters");
    for (p, v) in settings {
        expect_ok(inst.set_real(&[f.vr(m, p)], &[*v]), &inst, p);
    }
    expect_ok(inst.setup_experiment(None, 0.0, None), &inst, "setup");
    expect_ok(inst.enter_initialization_mode(), &inst, "enter");
    let s = inst.exit_initialization_mode();
    let context = format!("{}: {settings:?}", m.identifier());
    let lines = inst.take_log();
    assert_eq!(s, Status::Error, "{context}: accepted");
    let prefix = format!("fmi2ExitInitializationMode: parameter {name}: ");
    assert!(
        lines.iter().any(|l| l.message.starts_with(&prefix)),
        "{context}: {lines:#?}"
    );
    // A master fixes the value after a reset and goes on.
    expect_ok(inst.reset(), &inst, "fmi2Reset");
    initialize(&inst);
    expect_ok(inst.do_step(0.0, H, true), &inst, "fmi2DoStep");
}

#[test]
fn every_rule_of_the_parameter_validation_is_refused_with_the_parameter_name() {
    let f = Fmus::load();
    let cases = controller_rule_breakers();
    for (name, settings) in &cases {
        exit_is_refused(&f, Model::Controller, name, settings);
    }
    for name in ["m1", "m2", "l1", "l2", "lc1", "lc2", "max_substep"] {
        exit_is_refused(&f, Model::Leg, name, &[(name, 0.0)]);
        exit_is_refused(&f, Model::Leg, name, &[(name, -1.0)]);
    }
    exit_is_refused(&f, Model::Leg, "g", &[("g", -1.0)]);

    let leg = f.instance(Model::Leg, "scenario");
    let s = leg
        .set_string(&[f.vr(Model::Leg, "scenario")], &["no such scenario"])
        .unwrap();
    expect_ok(s, &leg, "set scenario");
    expect_ok(leg.setup_experiment(None, 0.0, None), &leg, "setup");
    expect_ok(leg.enter_initialization_mode(), &leg, "enter");
    expect_error(
        leg.exit_initialization_mode(),
        &leg,
        &[
            "fmi2ExitInitializationMode: parameter scenario",
            "no such scenario",
        ],
    );
}

/// After initialization a tunable parameter may change, but only to a value that passes the
/// validation; a refused change leaves the old value in place.
#[test]
fn tunable_changes_are_validated_and_a_refused_one_changes_nothing() {
    let f = Fmus::load();
    let c = Model::Controller;
    let tunable: [(&str, f64, &str); 6] = [
        ("b", 0.3, "parameter b"),
        ("a", 0.1, "parameter b"),
        ("d", 0.0, "parameter d"),
        ("tau_max", -1.0, "parameter tau_max"),
        ("L0_12", 1.0, "parameter L0"),
        ("r_ort_min", 0.7, "parameter r_ort_min"),
    ];
    for (name, bad, message) in tunable {
        let inst = initialized(&f, c);
        let before = f.observe(c, &inst);
        let s = inst.set_real(&[f.vr(c, name)], &[bad]);
        expect_error(s, &inst, &["fmi2SetReal", message]);
        assert!(
            f.observe(c, &inst) == before,
            "{name}: the refused value stayed"
        );
    }
    let inst = initialized(&f, c);
    let vrs = [
        f.vr(c, "tau_max"),
        f.vr(c, "dq_max"),
        f.vr(c, "a"),
        f.vr(c, "b"),
    ];
    expect_ok(
        inst.set_real(&vrs, &[150.0, 2.0, 0.3, 0.2]),
        &inst,
        "valid tunable changes",
    );
    let mut v = [0.0; 4];
    expect_ok(inst.get_real(&vrs, &mut v), &inst, "get");
    assert_eq!(v, [150.0, 2.0, 0.3, 0.2]);
    expect_ok(inst.do_step(0.0, H, true), &inst, "fmi2DoStep");
}

/// Fixed parameters cannot change once initialization is over, outputs never, and the refusal
/// names the variable and the rule.
#[test]
fn fixed_parameters_after_initialization_and_outputs_at_any_time_are_refused() {
    let f = Fmus::load();
    for m in Model::BOTH {
        let md = f.md(m);
        let fixed: Vec<_> = md
            .variables
            .iter()
            .filter(|v| {
                v.causality == Causality::Parameter
                    && v.variability == fmi_import::Variability::Fixed
            })
            .collect();
        let outputs: Vec<_> = md
            .variables
            .iter()
            .filter(|v| v.causality == Causality::Output)
            .collect();
        assert!(!fixed.is_empty() && !outputs.is_empty());
        let inst = initialized(&f, m);
        for v in &fixed {
            let vr = [v.value_reference];
            let s = match v.var_type {
                VarType::Real => inst.set_real(&vr, &[1.0]),
                VarType::Boolean => inst.set_boolean(&vr, &[true]),
                VarType::Integer => inst.set_integer(&vr, &[1]),
                VarType::String => inst.set_string(&vr, &["paper"]).unwrap(),
                other => panic!("{other:?}"),
            };
            expect_error(
                s,
                &inst,
                &[
                    &format!("\"{}\"", v.name),
                    "is a fixed parameter; after initialization only inputs and tunable parameters can be set",
                ],
            );
            expect_ok(inst.reset(), &inst, "fmi2Reset");
            initialize(&inst);
        }
        for stage in ["Instantiated", "InitializationMode", "StepComplete"] {
            for v in &outputs {
                let inst = f.instance(m, "outputs");
                match stage {
                    "InitializationMode" => {
                        expect_ok(inst.setup_experiment(None, 0.0, None), &inst, "setup");
                        expect_ok(inst.enter_initialization_mode(), &inst, "enter");
                    }
                    "StepComplete" => initialize(&inst),
                    _ => {}
                }
                let vr = [v.value_reference];
                let s = match v.var_type {
                    VarType::Real => inst.set_real(&vr, &[1.0]),
                    VarType::Integer => inst.set_integer(&vr, &[1]),
                    VarType::Boolean => inst.set_boolean(&vr, &[true]),
                    other => panic!("{other:?}"),
                };
                expect_error(s, &inst, &["fmi2Set", &format!("\"{}\"", v.name)]);
            }
        }
    }
}

/// fmi2Instantiate answers NULL for what it cannot serve, saying why wherever there is a
/// logger to say it to; a resource location it cannot read only costs a warning.
#[test]
fn instantiate_refuses_bad_arguments() {
    let f = Fmus::load();
    let lib = f.lib(Model::Controller);
    let fx = *lib.functions();
    let guid = CString::new(f.md(Model::Controller).guid.clone()).unwrap();
    let leg_guid = CString::new(f.md(Model::Leg).guid.clone()).unwrap();
    let name = CString::new("instantiate").unwrap();
    let empty = CString::new("  ").unwrap();
    let other = CString::new("{00000000-0000-0000-0000-000000000000}").unwrap();
    let bad_uri = CString::new("http://example.org/resources").unwrap();

    type Case<'a> = (
        &'a str,
        ffi::fmi2String,
        c_int,
        ffi::fmi2String,
        Option<&'a str>,
    );
    let cases: [Case; 6] = [
        (
            "unknown GUID",
            name.as_ptr(),
            ffi::fmi2CoSimulation,
            other.as_ptr(),
            Some("unknown GUID"),
        ),
        (
            "NULL GUID",
            name.as_ptr(),
            ffi::fmi2CoSimulation,
            ptr::null(),
            Some("fmuGUID is NULL"),
        ),
        (
            "Model Exchange",
            name.as_ptr(),
            ffi::fmi2ModelExchange,
            guid.as_ptr(),
            Some("Co-Simulation only"),
        ),
        (
            "unknown fmuType",
            name.as_ptr(),
            7,
            guid.as_ptr(),
            Some("unknown fmuType 7"),
        ),
        (
            "NULL name",
            ptr::null(),
            ffi::fmi2CoSimulation,
            guid.as_ptr(),
            Some("instanceName is NULL"),
        ),
        (
            "empty name",
            empty.as_ptr(),
            ffi::fmi2CoSimulation,
            guid.as_ptr(),
            Some("instanceName is empty"),
        ),
    ];
    for (what, n, kind, g, expect) in cases {
        let sink = LogSink::new();
        let callbacks = sink.callbacks();
        // SAFETY: every string is NULL or NUL-terminated and alive; the callbacks point at the
        // sink, which outlives the call.
        let c = unsafe { (fx.instantiate)(n, kind, g, ptr::null(), &callbacks, 0, 0) };
        assert!(c.is_null(), "{what}: instantiated");
        let lines = sink.lines();
        if let Some(e) = expect {
            assert!(
                lines
                    .iter()
                    .any(|l| l.status == Status::Error && l.message.contains(e)),
                "{what}: {lines:#?}"
            );
        }
    }
    // Missing callbacks: no logger at all (nothing to tell), or no memory functions.
    let sink = LogSink::new();
    let mut callbacks = sink.callbacks();
    // SAFETY: as above; NULL callbacks are what is tested.
    unsafe {
        assert!((fx.instantiate)(
            name.as_ptr(),
            1,
            guid.as_ptr(),
            ptr::null(),
            ptr::null(),
            0,
            0
        )
        .is_null());
        callbacks.logger = None;
        assert!((fx.instantiate)(
            name.as_ptr(),
            1,
            guid.as_ptr(),
            ptr::null(),
            &callbacks,
            0,
            0
        )
        .is_null());
        let mut callbacks = sink.callbacks();
        callbacks.allocate_memory = None;
        assert!((fx.instantiate)(
            name.as_ptr(),
            1,
            guid.as_ptr(),
            ptr::null(),
            &callbacks,
            0,
            0
        )
        .is_null());
    }
    assert!(
        logged(&sink.lines(), &["allocateMemory"]),
        "{:#?}",
        sink.lines()
    );

    // One binary, both models: the leg's GUID gives a leg; an unreadable resource location
    // is a warning, not a refusal.
    let sink = LogSink::new();
    let callbacks = sink.callbacks();
    // SAFETY: as above; the instance is freed once, below.
    unsafe {
        let c = (fx.instantiate)(
            name.as_ptr(),
            1,
            leg_guid.as_ptr(),
            bad_uri.as_ptr(),
            &callbacks,
            0,
            1,
        );
        assert!(!c.is_null(), "{:#?}", sink.lines());
        let vr = f.vr(Model::Leg, "scenario");
        let s = CString::new("paper").unwrap();
        assert_eq!((fx.set_string)(c, &vr, 1, &s.as_ptr()), ffi::fmi2OK);
        (fx.free_instance)(c);
    }
    assert!(
        sink.lines().iter().any(|l| l.status == Status::Warning
            && l.message
                .contains("continuing without the resources folder")),
        "{:#?}",
        sink.lines()
    );
}
