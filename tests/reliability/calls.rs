//! The FMI 2.0 calling-sequence matrix through the real shared library, for both models: every
//! function in every state an instance can reach (Instantiated, InitializationMode,
//! StepComplete, Terminated, Error, and Instantiated again after fmi2Reset). Allowed calls do
//! what they should; forbidden ones answer fmi2Error with an "illegal call sequence" line and
//! leave an instance that can still be read, reset and freed. fmi2Reset restores the defaults.

use crate::common;

use common::reliability::*;
use fmi_import::{ffi, Causality, Instance, Status, VarType};
use std::ffi::{c_int, CStr, CString};
use std::ptr;

/// An FMI function, by its C name.
type Call = &'static str;

/// Every function of the FMI 2.0 API, from the one declaration of it the importer and the
/// exporter share, except those that take no instance or make or end one.
fn calls() -> impl Iterator<Item = Call> {
    ffi::FUNCTION_NAMES.iter().copied().filter(|name| {
        !matches!(
            *name,
            "fmi2GetTypesPlatform" | "fmi2GetVersion" | "fmi2Instantiate" | "fmi2FreeInstance"
        )
    })
}

/// The states an instance of a synchronous FMU can be driven to by real calls.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum State {
    Instantiated,
    InitializationMode,
    StepComplete,
    Terminated,
    Error,
    /// Instantiated again, by fmi2Reset from StepComplete
    AfterReset,
}

const STATES: [State; 6] = [
    State::Instantiated,
    State::InitializationMode,
    State::StepComplete,
    State::Terminated,
    State::Error,
    State::AfterReset,
];

impl State {
    /// The name the FMU's messages use.
    fn fmi_name(self) -> &'static str {
        match self {
            State::Instantiated | State::AfterReset => "Instantiated",
            State::InitializationMode => "InitializationMode",
            State::StepComplete => "StepComplete",
            State::Terminated => "Terminated",
            State::Error => "Error",
        }
    }
}

/// The shared calling-sequence matrix (FMI 2.0 §4.2.4), typed in again here: one character per
/// state in the order Instantiated, InitializationMode, StepComplete, Terminated, then Error,
/// where the standard lets a master only read values, go back to a saved FMU state, reset or
/// free (and this FMU also lets it change logging and handle its saved states).
fn allowed(call: Call, state: State) -> bool {
    let row = match call {
        "fmi2SetDebugLogging" => "yyyyy",
        "fmi2Reset" => "yyyyy",
        "fmi2SetupExperiment" | "fmi2EnterInitializationMode" => "y....",
        "fmi2ExitInitializationMode" => ".y...",
        "fmi2Terminate" => "..y..",
        "fmi2GetReal" | "fmi2GetInteger" | "fmi2GetBoolean" | "fmi2GetString" => ".yyyy",
        "fmi2SetReal" | "fmi2SetInteger" | "fmi2SetBoolean" | "fmi2SetString" => "yyy..",
        "fmi2GetFMUstate" => "yyyy.",
        "fmi2SetFMUstate"
        | "fmi2FreeFMUstate"
        | "fmi2SerializedFMUstateSize"
        | "fmi2SerializeFMUstate"
        | "fmi2DeSerializeFMUstate" => "yyyyy",
        "fmi2GetDirectionalDerivative" => ".yyyy",
        "fmi2SetRealInputDerivatives" => "yyy..",
        "fmi2GetRealOutputDerivatives" => "..yyy",
        "fmi2DoStep" => "..y..",
        "fmi2CancelStep" => ".....",
        "fmi2GetStatus"
        | "fmi2GetRealStatus"
        | "fmi2GetIntegerStatus"
        | "fmi2GetBooleanStatus"
        | "fmi2GetStringStatus" => "..yy.",
        other => panic!("the matrix has no row for {other}"),
    };
    let column = match state {
        State::Instantiated | State::AfterReset => 0,
        State::InitializationMode => 1,
        State::StepComplete => 2,
        State::Terminated => 3,
        State::Error => 4,
    };
    row.as_bytes()[column] == b'y'
}

/// What an allowed call answers here.
fn answer(call: Call) -> Status {
    match call {
        // the capabilities the XML declares false
        "fmi2GetDirectionalDerivative"
        | "fmi2SetRealInputDerivatives"
        | "fmi2GetRealOutputDerivatives" => Status::Error,
        // status kinds a synchronous FMU does not have
        "fmi2GetIntegerStatus" | "fmi2GetStringStatus" => Status::Discard,
        _ => Status::Ok,
    }
}

/// The state after an allowed call answered `status` in `state`.
fn after(call: Call, state: State, status: Status) -> &'static str {
    if status == Status::Error {
        return "Error";
    }
    match call {
        "fmi2EnterInitializationMode" => "InitializationMode",
        "fmi2ExitInitializationMode" | "fmi2DoStep" => "StepComplete",
        "fmi2Terminate" => "Terminated",
        // the saved state comes from Instantiated
        "fmi2Reset" | "fmi2SetFMUstate" => "Instantiated",
        _ => state.fmi_name(),
    }
}

/// A variable of `m` of `var_type` that can be read in any state reading is allowed in, and
/// one that can be set in `state`; `None` where the model has none (then the call passes no
/// value references, which is still checked against the state).
fn readable(f: &Fmus, m: Model, var_type: VarType) -> Option<u32> {
    let md = f.md(m);
    md.variables
        .iter()
        .find(|v| v.var_type == var_type)
        .map(|v| v.value_reference)
}

fn settable(f: &Fmus, m: Model, var_type: VarType, state: State) -> Option<u32> {
    let md = f.md(m);
    md.variables
        .iter()
        .find(|v| {
            v.var_type == var_type
                && match state {
                    State::StepComplete => v.causality == Causality::Input,
                    _ => matches!(v.causality, Causality::Input | Causality::Parameter),
                }
        })
        .map(|v| v.value_reference)
}

/// An instance driven to `state`, with a state saved (and serialized) while Instantiated.
struct Subject {
    inst: Instance,
    saved: ffi::fmi2FMUstate,
    bytes: Vec<u8>,
    /// where the next step starts
    t: f64,
}

fn drive(f: &Fmus, m: Model, state: State) -> Subject {
    let inst = f.instance(m, "matrix");
    let (s, saved) = inst.get_fmu_state();
    expect_ok(s, &inst, "fmi2GetFMUstate");
    let saved = saved.unwrap();
    let (s, bytes) = inst.serialize_fmu_state(&saved);
    expect_ok(s, &inst, "fmi2SerializeFMUstate");
    let saved = saved.into_raw();
    let mut t = 0.0;
    match state {
        State::Instantiated => {}
        State::InitializationMode => {
            expect_ok(inst.setup_experiment(None, 0.0, None), &inst, "setup");
            expect_ok(inst.enter_initialization_mode(), &inst, "enter");
        }
        State::StepComplete | State::Terminated | State::AfterReset => {
            initialize(&inst);
            expect_ok(inst.do_step(0.0, H, true), &inst, "fmi2DoStep");
            t = H;
            match state {
                State::Terminated => expect_ok(inst.terminate(), &inst, "fmi2Terminate"),
                State::AfterReset => {
                    expect_ok(inst.reset(), &inst, "fmi2Reset");
                    t = 0.0;
                }
                _ => {}
            }
        }
        State::Error => {
            initialize(&inst);
            // a step that does not start where the last one ended
            assert_eq!(inst.do_step(1.0, H, true), Status::Error);
        }
    }
    inst.take_log();
    Subject {
        inst,
        saved,
        bytes,
        t,
    }
}

/// Calls `call` through the raw C function with arguments that are right in every respect but
/// the state.
fn invoke(f: &Fmus, m: Model, s: &mut Subject, call: Call, state: State) -> Status {
    let fx = *s.inst.functions();
    let c = s.inst.component();
    let vrs = |v: Option<u32>| v.map_or(Vec::new(), |v| vec![v]);
    let scenario = CString::new("paper").unwrap();
    // SAFETY: `c` is a live component; every array holds as many elements as passed with it,
    // every out-pointer points to a local, and `s.saved` is a live state of this instance.
    let raw = unsafe {
        match call {
            "fmi2SetDebugLogging" => (fx.set_debug_logging)(c, ffi::fmi2True, 0, ptr::null()),
            "fmi2SetupExperiment" => (fx.setup_experiment)(c, 0, 0.0, 0.0, 0, 0.0),
            "fmi2EnterInitializationMode" => (fx.enter_initialization_mode)(c),
            "fmi2ExitInitializationMode" => (fx.exit_initialization_mode)(c),
            "fmi2Terminate" => (fx.terminate)(c),
            "fmi2Reset" => (fx.reset)(c),
            "fmi2GetReal" => {
                let vr = vrs(readable(f, m, VarType::Real));
                let mut v = vec![0.0; vr.len()];
                (fx.get_real)(c, vr.as_ptr(), vr.len(), v.as_mut_ptr())
            }
            "fmi2GetInteger" => {
                let vr = vrs(readable(f, m, VarType::Integer));
                let mut v = vec![0; vr.len()];
                (fx.get_integer)(c, vr.as_ptr(), vr.len(), v.as_mut_ptr())
            }
            "fmi2GetBoolean" => {
                let vr = vrs(readable(f, m, VarType::Boolean));
                let mut v = vec![0; vr.len()];
                (fx.get_boolean)(c, vr.as_ptr(), vr.len(), v.as_mut_ptr())
            }
            "fmi2GetString" => {
                let vr = vrs(readable(f, m, VarType::String));
                let mut v = vec![ptr::null(); vr.len()];
                (fx.get_string)(c, vr.as_ptr(), vr.len(), v.as_mut_ptr())
            }
            "fmi2SetReal" => {
                let vr = vrs(settable(f, m, VarType::Real, state));
                let v = vec![0.5; vr.len()];
                (fx.set_real)(c, vr.as_ptr(), vr.len(), v.as_ptr())
            }
            "fmi2SetInteger" => {
                let vr = vrs(settable(f, m, VarType::Integer, state));
                let v = vec![1; vr.len()];
                (fx.set_integer)(c, vr.as_ptr(), vr.len(), v.as_ptr())
            }
            "fmi2SetBoolean" => {
                let vr = vrs(settable(f, m, VarType::Boolean, state));
                let v = vec![ffi::fmi2False; vr.len()];
                (fx.set_boolean)(c, vr.as_ptr(), vr.len(), v.as_ptr())
            }
            "fmi2SetString" => {
                let vr = vrs(settable(f, m, VarType::String, state));
                let v = vec![scenario.as_ptr(); vr.len()];
                (fx.set_string)(c, vr.as_ptr(), vr.len(), v.as_ptr())
            }
            "fmi2GetFMUstate" => {
                let mut st = ptr::null_mut();
                let r = (fx.get_fmu_state)(c, &mut st);
                if r == ffi::fmi2OK {
                    assert!(!st.is_null());
                }
                r
            }
            "fmi2SetFMUstate" => (fx.set_fmu_state)(c, s.saved),
            "fmi2FreeFMUstate" => {
                let r = (fx.free_fmu_state)(c, &mut s.saved);
                if r == ffi::fmi2OK {
                    assert!(s.saved.is_null(), "fmi2FreeFMUstate leaves NULL");
                }
                r
            }
            "fmi2SerializedFMUstateSize" => {
                let mut n = 0;
                let r = (fx.serialized_fmu_state_size)(c, s.saved, &mut n);
                if r == ffi::fmi2OK {
                    assert_eq!(n, s.bytes.len());
                }
                r
            }
            "fmi2SerializeFMUstate" => {
                let mut out = vec![0u8; s.bytes.len()];
                let r = (fx.serialize_fmu_state)(c, s.saved, out.as_mut_ptr().cast(), out.len());
                if r == ffi::fmi2OK {
                    assert!(out == s.bytes);
                }
                r
            }
            "fmi2DeSerializeFMUstate" => {
                let mut st = ptr::null_mut();
                (fx.deserialize_fmu_state)(c, s.bytes.as_ptr().cast(), s.bytes.len(), &mut st)
            }
            "fmi2GetDirectionalDerivative" => {
                let (unknown, known) = (
                    f.vrs(m, Causality::Output, VarType::Real)[0],
                    f.vrs(m, Causality::Input, VarType::Real)[0],
                );
                let dv = [1.0];
                let mut out = [0.0];
                (fx.get_directional_derivative)(
                    c,
                    &unknown,
                    1,
                    &known,
                    1,
                    dv.as_ptr(),
                    out.as_mut_ptr(),
                )
            }
            "fmi2SetRealInputDerivatives" => {
                let vr = f.vrs(m, Causality::Input, VarType::Real)[0];
                (fx.set_real_input_derivatives)(c, &vr, 1, &1, &0.0)
            }
            "fmi2GetRealOutputDerivatives" => {
                let vr = f.vrs(m, Causality::Output, VarType::Real)[0];
                let mut out = 0.0;
                (fx.get_real_output_derivatives)(c, &vr, 1, &1, &mut out)
            }
            "fmi2DoStep" => (fx.do_step)(c, s.t, H, ffi::fmi2True),
            "fmi2CancelStep" => (fx.cancel_step)(c),
            "fmi2GetStatus" => {
                let mut v: c_int = -1;
                let r = (fx.get_status)(c, 0, &mut v);
                if r == ffi::fmi2OK {
                    assert_eq!(v, ffi::fmi2OK);
                }
                r
            }
            "fmi2GetRealStatus" => {
                let mut v = -1.0;
                let r = (fx.get_real_status)(c, 2, &mut v);
                if r == ffi::fmi2OK {
                    assert_eq!(v, s.t, "fmi2LastSuccessfulTime");
                }
                r
            }
            "fmi2GetIntegerStatus" => {
                let mut v = 0;
                (fx.get_integer_status)(c, 1, &mut v)
            }
            "fmi2GetBooleanStatus" => {
                let mut v = -1;
                let r = (fx.get_boolean_status)(c, 3, &mut v);
                if r == ffi::fmi2OK {
                    assert_eq!(v, ffi::fmi2False, "fmi2Terminated");
                }
                r
            }
            "fmi2GetStringStatus" => {
                let mut v = ptr::null();
                (fx.get_string_status)(c, 1, &mut v)
            }
            other => panic!("no call written for {other}"),
        }
    };
    Status::from_raw(raw)
}

/// The state an instance is in, read from the refusal of fmi2CancelStep (allowed only while an
/// asynchronous step runs, so refused everywhere here, naming the state). Leaves it in Error.
fn state_of(inst: &Instance) -> String {
    inst.take_log();
    assert_eq!(inst.cancel_step(), Status::Error);
    let lines = inst.take_log();
    let prefix = "illegal call sequence: fmi2CancelStep in state ";
    lines
        .iter()
        .find_map(|l| l.message.strip_prefix(prefix))
        .unwrap_or_else(|| panic!("no state in {lines:#?}"))
        .to_string()
}

#[test]
fn every_function_in_every_state_answers_as_the_standard_says() {
    let f = Fmus::load();
    let mut checked = 0;
    for m in Model::BOTH {
        for state in STATES {
            for call in calls() {
                let mut s = drive(&f, m, state);
                let context = format!("{}: {} in {state:?}", m.identifier(), call);
                let status = invoke(&f, m, &mut s, call, state);
                let lines = s.inst.take_log();
                let illegal = format!(
                    "illegal call sequence: {} in state {}",
                    call,
                    state.fmi_name()
                );
                if allowed(call, state) {
                    assert_eq!(status, answer(call), "{context}: {lines:#?}");
                    assert!(
                        !logged(&lines, &["illegal call sequence"]),
                        "{context}: {lines:#?}"
                    );
                    if status == Status::Error {
                        assert!(logged(&lines, &["not supported"]), "{context}: {lines:#?}");
                    }
                    assert_eq!(state_of(&s.inst), after(call, state, status), "{context}");
                } else {
                    assert_eq!(status, Status::Error, "{context}: {lines:#?}");
                    assert!(
                        lines
                            .iter()
                            .any(|l| l.status == Status::Error && l.message == illegal),
                        "{context}: {lines:#?}"
                    );
                    // Refused: the instance is in Error, where it can still be read…
                    assert_eq!(state_of(&s.inst), "Error", "{context}");
                    let vr = f.vrs(m, Causality::Output, VarType::Real);
                    let mut v = vec![0.0; vr.len()];
                    expect_ok(s.inst.get_real(&vr, &mut v), &s.inst, &context);
                    // …and reset to a usable instance.
                    expect_ok(s.inst.reset(), &s.inst, &context);
                    initialize(&s.inst);
                    expect_ok(s.inst.do_step(0.0, H, true), &s.inst, &context);
                }
                // Whatever happened, the instance frees without complaint (the saved state
                // it still holds included).
                let log = s.inst.log_handle();
                drop(s.inst);
                let freed = log.lock().unwrap();
                assert!(
                    !freed.iter().any(|l| l.status != Status::Ok),
                    "{context}: {freed:#?}"
                );
                checked += 1;
            }
        }
    }
    assert_eq!(checked, 2 * STATES.len() * calls().count());
}

#[test]
fn free_instance_is_allowed_in_every_state() {
    let f = Fmus::load();
    for m in Model::BOTH {
        for state in STATES {
            let s = drive(&f, m, state);
            let log = s.inst.log_handle();
            drop(s.inst);
            let lines = log.lock().unwrap();
            assert!(
                lines.is_empty(),
                "{}: fmi2FreeInstance in {state:?}: {lines:#?}",
                m.identifier()
            );
        }
    }
}

#[test]
fn version_and_platform_answer_in_every_state() {
    let f = Fmus::load();
    for m in Model::BOTH {
        for state in STATES {
            let _s = drive(&f, m, state);
            let lib = f.lib(m);
            assert_eq!(lib.version().as_deref(), Some("2.0"));
            assert_eq!(lib.types_platform().as_deref(), Some("default"));
            // SAFETY: both return static NUL-terminated strings.
            unsafe {
                let fx = lib.functions();
                assert_eq!(CStr::from_ptr((fx.get_version)()).to_bytes(), b"2.0");
                assert_eq!(
                    CStr::from_ptr((fx.get_types_platform)()).to_bytes(),
                    b"default"
                );
            }
        }
    }
}

/// Both instances reset to their start values: after fmi2Reset they read, and then run, exactly
/// like fresh instances, whatever was changed and whichever state they were reset from.
#[test]
fn reset_restores_every_start_value_from_every_state() {
    let f = Fmus::load();
    let fresh = {
        let sim = CoSim::new(&f, |_, _| {});
        sim.observe()
    };
    let mut fresh_run = CoSim::new(&f, |_, _| {});
    let expected: Vec<Vec<u64>> = (0..5000)
        .map(|_| {
            fresh_run.step();
            fresh_run.observe()
        })
        .collect();

    let changes = |c: &Instance, l: &Instance| {
        let set = |inst: &Instance, m: Model, name: &str, v: f64| {
            expect_ok(inst.set_real(&[f.vr(m, name)], &[v]), inst, name);
        };
        set(c, Model::Controller, "T", 5.0);
        set(c, Model::Controller, "tau_max", 150.0);
        set(c, Model::Controller, "L0_11", 6.0);
        set(c, Model::Controller, "q1", 0.9);
        expect_ok(
            c.set_boolean(&[f.vr(Model::Controller, "resume")], &[true]),
            c,
            "resume",
        );
        set(l, Model::Leg, "m1", 9.0);
        set(l, Model::Leg, "q1_0", 0.7);
        expect_ok(
            l.set_string(&[f.vr(Model::Leg, "scenario")], &["weak"])
                .unwrap(),
            l,
            "scenario",
        );
    };
    for from in ["StepComplete", "Terminated", "Error", "InitializationMode"] {
        let mut sim = CoSim::new(&f, changes);
        sim.run_until(3.0, |_| {});
        for inst in [&sim.c, &sim.l] {
            match from {
                "Terminated" => expect_ok(inst.terminate(), inst, "fmi2Terminate"),
                "Error" => assert_eq!(inst.do_step(0.0, -1.0, true), Status::Error),
                "InitializationMode" => {
                    expect_ok(inst.reset(), inst, "fmi2Reset");
                    expect_ok(inst.setup_experiment(None, 0.0, None), inst, "setup");
                    expect_ok(inst.enter_initialization_mode(), inst, "enter");
                }
                _ => {}
            }
            expect_ok(inst.reset(), inst, "fmi2Reset");
            inst.take_log();
        }
        // Reset answers Instantiated, where the defaults are what initialization starts from.
        for inst in [&sim.c, &sim.l] {
            expect_ok(inst.setup_experiment(None, 0.0, None), inst, "setup");
            expect_ok(inst.enter_initialization_mode(), inst, "enter");
        }
        for inst in [&sim.c, &sim.l] {
            expect_ok(inst.exit_initialization_mode(), inst, "exit");
        }
        assert!(sim.observe() == fresh, "after a reset from {from}");
        sim.k = 0;
        for (i, want) in expected.iter().enumerate() {
            sim.step();
            assert!(
                sim.observe() == *want,
                "after a reset from {from}: differs at step {i}"
            );
        }
    }
}
