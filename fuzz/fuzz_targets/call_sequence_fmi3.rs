//! The FMI 3.0 twin of `call_sequence`: arbitrary sequences of fmi3 calls with arbitrary
//! arguments — NULL arrays and out-pointers, unknown value references, value counts that do
//! not match, odd numbers and strings, stale and foreign FMU states, configuration mode, the
//! Model Exchange, Scheduled Execution, clock and event functions this FMU declares absent,
//! odd instantiations — on either model, through the bodies `export_fmi3!` exports. Every
//! answer must be an fmi3Status a synchronous Co-Simulation FMU gives (fmi3OK … fmi3Error; a
//! caught panic answers fmi3Fatal and fails here), and afterwards the instance resets,
//! initializes and steps again.
//!
//! The FMI 3.0 face of `sequence.rs`, which runs the case; here are the FMI 3.0 calls and
//! the ops only FMI 3.0 has.
#![no_main]

#[path = "sequence.rs"]
mod sequence;

use fmi_export::fmi3::functions::*;
use fmi_export::fmi3::Fmi3Status as Status;
use fmi_export::fmi3::{fmi3Instance, fmi3InstanceEnvironment, fmi3String};
use libfuzzer_sys::arbitrary::{self, Arbitrary};
use libfuzzer_sys::fuzz_target;
use sequence::{cstrings, vrs, Api, Case, Handle, Harness, VR_RANGE};
use std::ffi::{c_char, CString};
use std::ptr;

#[derive(Debug, Arbitrary)]
enum Own {
    /// toleranceDefined/tolerance, startTime, stopTime if defined
    Enter(Option<f64>, f64, Option<f64>),
    EnterConfiguration,
    ExitConfiguration,
    /// a step as the shared one, with one out-pointer NULL (which, of the four)
    StepNull(Option<f64>, f64, u8),
    /// value references, and how many values more (or fewer) than references are passed
    GetFloat64(Vec<u8>, i8),
    GetInt32(Vec<u8>, i8),
    GetBoolean(Vec<u8>, i8),
    GetString(Vec<u8>, i8),
    SetFloat64(Vec<(u8, f64)>, i8),
    SetInt32(Vec<(u8, i32)>, i8),
    SetBoolean(Vec<(u8, bool)>, i8),
    SetString(Vec<(u8, Option<String>)>, i8),
    Dependencies(u8, u8, bool),
    Unsupported(u8, Vec<u8>),
    NullArray(u8),
    NullInstance(u8),
    /// an instantiation that must be refused (or, if it is not, freed again)
    OddInstantiation(u8, Option<String>),
}

/// Discards every message; the layer has formatted it before it calls.
unsafe extern "C" fn logger(
    _env: fmi3InstanceEnvironment,
    _status: i32,
    _category: fmi3String,
    _message: fmi3String,
) {
}

/// Instantiates model `which` (0 the controller, 1 the leg) for Co-Simulation with the given
/// token, or its own when `token` is None.
fn instantiate(which: usize, logging: bool, token: Option<&CString>) -> fmi3Instance {
    let models = rehab_fmu::models::REGISTRY;
    let own = CString::new(models[which % models.len()].guid()).unwrap();
    let token = token.unwrap_or(&own);
    // SAFETY: NUL-terminated strings that outlive the call; no intermediate variables.
    unsafe {
        fmi3InstantiateCoSimulation(
            c"fuzz".as_ptr(),
            token.as_ptr(),
            ptr::null(),
            false,
            logging,
            false,
            false,
            ptr::null(),
            0,
            ptr::null_mut(),
            Some(logger),
            None,
            models,
        )
    }
}

/// The answers a synchronous Co-Simulation FMU may give: fmi3Fatal means a panic was caught.
fn check(status: Status, what: &str) {
    let raw = status.raw();
    assert!(
        (fmi_export::fmi3::fmi3OK..=fmi_export::fmi3::fmi3Error).contains(&raw),
        "{what} answered {status:?} ({raw})"
    );
}

/// A count of values `delta` away from `n` (at least 0).
fn count(n: usize, delta: i8) -> usize {
    // Mostly the right count, sometimes a wrong one.
    if delta % 4 != 0 {
        n
    } else {
        n.saturating_add_signed(isize::from(delta / 4))
    }
}

/// fmi3DoStep from `t` for `h`, with out-pointer `null` (0 … 3) NULL, or none for any other.
unsafe fn step_with_null(c: Handle, t: f64, h: f64, null: u8) -> Status {
    let (mut event, mut terminate, mut early, mut last) = (false, false, false, 0.0);
    // SAFETY: forwarded contract; the out-pointers are NULL or locals.
    unsafe {
        fmi3DoStep(
            c,
            t,
            h,
            true,
            if null == 0 {
                ptr::null_mut()
            } else {
                &mut event
            },
            if null == 1 {
                ptr::null_mut()
            } else {
                &mut terminate
            },
            if null == 2 {
                ptr::null_mut()
            } else {
                &mut early
            },
            if null == 3 {
                ptr::null_mut()
            } else {
                &mut last
            },
        )
    }
}

struct Fmi3;

impl Api for Fmi3 {
    type Status = Status;
    const OK: Status = Status::Ok;
    const WARNING: Status = Status::Warning;
    const DO_STEP: &'static str = "fmi3DoStep";
    type Own = Own;

    fn instantiate(which: usize, logging: bool) -> Handle {
        let c = instantiate(which, logging, None);
        assert!(
            !c.is_null(),
            "fmi3InstantiateCoSimulation refused model {which}"
        );
        c
    }

    fn check(status: Status, what: &str) {
        check(status, what);
    }

    unsafe fn initialize(c: Handle) -> Vec<(&'static str, Status)> {
        unsafe {
            vec![
                (
                    "enter",
                    fmi3EnterInitializationMode(c, false, 0.0, 0.0, false, 0.0),
                ),
                ("exit", fmi3ExitInitializationMode(c)),
            ]
        }
    }

    unsafe fn free_instance(c: Handle) {
        unsafe { fmi3FreeInstance(c) }
    }

    unsafe fn exit_initialization_mode(c: Handle) -> Status {
        unsafe { fmi3ExitInitializationMode(c) }
    }

    unsafe fn terminate(c: Handle) -> Status {
        unsafe { fmi3Terminate(c) }
    }

    unsafe fn reset(c: Handle) -> Status {
        unsafe { fmi3Reset(c) }
    }

    unsafe fn do_step(c: Handle, t: f64, h: f64) -> Status {
        unsafe { step_with_null(c, t, h, u8::MAX) }
    }

    unsafe fn set_debug_logging(
        c: Handle,
        on: bool,
        n: usize,
        categories: *const *const c_char,
    ) -> Status {
        unsafe { fmi3SetDebugLogging(c, on, n, categories) }
    }

    unsafe fn get_state(c: Handle, state: *mut Handle) -> Status {
        unsafe { fmi3GetFMUState(c, state) }
    }

    unsafe fn set_state(c: Handle, state: Handle) -> Status {
        unsafe { fmi3SetFMUState(c, state) }
    }

    unsafe fn free_state(c: Handle, state: *mut Handle) -> Status {
        unsafe { fmi3FreeFMUState(c, state) }
    }

    unsafe fn serialized_size(c: Handle, state: Handle, size: *mut usize) -> Status {
        unsafe { fmi3SerializedFMUStateSize(c, state, size) }
    }

    unsafe fn serialize(c: Handle, state: Handle, bytes: *mut u8, size: usize) -> Status {
        unsafe { fmi3SerializeFMUState(c, state, bytes, size) }
    }

    unsafe fn deserialize(c: Handle, bytes: *const u8, size: usize, state: *mut Handle) -> Status {
        unsafe { fmi3DeserializeFMUState(c, bytes, size, state) }
    }

    // SAFETY (the whole function): `h.c` is live; arrays hold the number of elements passed
    // with them, or are NULL with a number > 0 where that is what is tested; out-pointers
    // point to locals or are NULL where that is what is tested.
    unsafe fn own(h: &mut Harness, op: &Own) -> Status {
        let c = h.c;
        unsafe {
            match op {
                Own::StepNull(offset, step, null) => {
                    let t = h.now + offset.unwrap_or(0.0);
                    let s = step_with_null(c, t, *step, null % 4);
                    if matches!(s, Status::Ok | Status::Warning) {
                        h.now = t + step;
                    }
                    s
                }
                Own::Enter(tolerance, start, stop) => {
                    let s = fmi3EnterInitializationMode(
                        c,
                        tolerance.is_some(),
                        tolerance.unwrap_or(0.0),
                        *start,
                        stop.is_some(),
                        stop.unwrap_or(0.0),
                    );
                    if s == Status::Ok {
                        h.now = *start;
                    }
                    s
                }
                Own::EnterConfiguration => fmi3EnterConfigurationMode(c),
                Own::ExitConfiguration => fmi3ExitConfigurationMode(c),
                Own::GetFloat64(v, d) => {
                    let vr = vrs(v);
                    let mut out = vec![0.0; count(vr.len(), *d)];
                    fmi3GetFloat64(c, vr.as_ptr(), vr.len(), out.as_mut_ptr(), out.len())
                }
                Own::GetInt32(v, d) => {
                    let vr = vrs(v);
                    let mut out = vec![0; count(vr.len(), *d)];
                    fmi3GetInt32(c, vr.as_ptr(), vr.len(), out.as_mut_ptr(), out.len())
                }
                Own::GetBoolean(v, d) => {
                    let vr = vrs(v);
                    let mut out = vec![false; count(vr.len(), *d)];
                    fmi3GetBoolean(c, vr.as_ptr(), vr.len(), out.as_mut_ptr(), out.len())
                }
                Own::GetString(v, d) => {
                    let vr = vrs(v);
                    let mut out = vec![ptr::null(); count(vr.len(), *d)];
                    fmi3GetString(c, vr.as_ptr(), vr.len(), out.as_mut_ptr(), out.len())
                }
                Own::SetFloat64(pairs, d) => {
                    let vr: Vec<u32> = pairs.iter().map(|p| u32::from(p.0 % VR_RANGE)).collect();
                    let mut v: Vec<f64> = pairs.iter().map(|p| p.1).collect();
                    v.resize(count(v.len(), *d), 0.0);
                    fmi3SetFloat64(c, vr.as_ptr(), vr.len(), v.as_ptr(), v.len())
                }
                Own::SetInt32(pairs, d) => {
                    let vr: Vec<u32> = pairs.iter().map(|p| u32::from(p.0 % VR_RANGE)).collect();
                    let mut v: Vec<i32> = pairs.iter().map(|p| p.1).collect();
                    v.resize(count(v.len(), *d), 0);
                    fmi3SetInt32(c, vr.as_ptr(), vr.len(), v.as_ptr(), v.len())
                }
                Own::SetBoolean(pairs, d) => {
                    let vr: Vec<u32> = pairs.iter().map(|p| u32::from(p.0 % VR_RANGE)).collect();
                    let mut v: Vec<bool> = pairs.iter().map(|p| p.1).collect();
                    v.resize(count(v.len(), *d), false);
                    fmi3SetBoolean(c, vr.as_ptr(), vr.len(), v.as_ptr(), v.len())
                }
                Own::SetString(pairs, d) => {
                    let vr: Vec<u32> = pairs.iter().map(|p| u32::from(p.0 % VR_RANGE)).collect();
                    let mut texts: Vec<Option<String>> =
                        pairs.iter().map(|p| p.1.clone()).collect();
                    texts.resize(count(texts.len(), *d), None);
                    let (_owned, v) = cstrings(&texts);
                    fmi3SetString(c, vr.as_ptr(), vr.len(), v.as_ptr(), v.len())
                }
                Own::Dependencies(vr, n, null) => {
                    let vr = u32::from(vr % VR_RANGE);
                    let mut number = 0usize;
                    let s = fmi3GetNumberOfVariableDependencies(
                        c,
                        vr,
                        if *null { ptr::null_mut() } else { &mut number },
                    );
                    check(s, "fmi3GetNumberOfVariableDependencies");
                    // as many as it said, or as many as the input says
                    let n = if n % 2 == 0 {
                        number
                    } else {
                        usize::from(n % 16)
                    };
                    let (mut a, mut b, mut e, mut k) = (
                        vec![0usize; n],
                        vec![0u32; n],
                        vec![0usize; n],
                        vec![0i32; n],
                    );
                    let kinds = if *null && n > 0 {
                        ptr::null_mut()
                    } else {
                        k.as_mut_ptr()
                    };
                    fmi3GetVariableDependencies(
                        c,
                        vr,
                        a.as_mut_ptr(),
                        b.as_mut_ptr(),
                        e.as_mut_ptr(),
                        kinds,
                        n,
                    )
                }
                Own::Unsupported(which, v) => {
                    let vr = vrs(v);
                    let n = vr.len();
                    let mut f = vec![0.0f64; n.max(1)];
                    let mut b = vec![false; n.max(1)];
                    let orders = vec![1i32; n.max(1)];
                    let (mut x, mut y, mut z, mut w, mut u, mut t) =
                        (false, false, false, false, false, 0.0);
                    let mut size = 0usize;
                    match which % 16 {
                        0 => fmi3EnterEventMode(c),
                        1 => fmi3GetFloat32(c, vr.as_ptr(), n, ptr::null_mut(), n),
                        2 => fmi3GetInt64(c, vr.as_ptr(), n, ptr::null_mut(), n),
                        3 => fmi3GetBinary(c, vr.as_ptr(), n, ptr::null_mut(), ptr::null_mut(), n),
                        4 => fmi3GetClock(c, vr.as_ptr(), n, b.as_mut_ptr()),
                        5 => fmi3SetClock(c, vr.as_ptr(), n, b.as_ptr()),
                        6 => fmi3SetUInt8(c, vr.as_ptr(), n, ptr::null(), n),
                        7 => fmi3GetDirectionalDerivative(
                            c,
                            vr.as_ptr(),
                            n,
                            vr.as_ptr(),
                            n,
                            f.as_ptr(),
                            n,
                            f.as_mut_ptr(),
                            n,
                        ),
                        8 => fmi3GetOutputDerivatives(
                            c,
                            vr.as_ptr(),
                            n,
                            orders.as_ptr(),
                            f.as_mut_ptr(),
                            n,
                        ),
                        9 => fmi3UpdateDiscreteStates(
                            c, &mut x, &mut y, &mut z, &mut w, &mut u, &mut t,
                        ),
                        10 => fmi3SetTime(c, t),
                        11 => fmi3EnterStepMode(c),
                        12 => fmi3GetContinuousStates(c, f.as_mut_ptr(), n),
                        13 => fmi3GetNumberOfContinuousStates(c, &mut size),
                        14 => fmi3ActivateModelPartition(c, vr.first().copied().unwrap_or(0), t),
                        _ => fmi3CompletedIntegratorStep(c, true, &mut x, &mut y),
                    }
                }
                Own::NullArray(which) => {
                    let vr = [0u32];
                    match which % 8 {
                        0 => fmi3GetFloat64(c, ptr::null(), 2, ptr::null_mut(), 2),
                        1 => fmi3GetInt32(c, vr.as_ptr(), 1, ptr::null_mut(), 1),
                        2 => fmi3SetFloat64(c, vr.as_ptr(), 1, ptr::null(), 1),
                        3 => fmi3SetString(c, ptr::null(), 1, ptr::null(), 1),
                        4 => fmi3SetDebugLogging(c, true, 3, ptr::null()),
                        5 => fmi3DeserializeFMUState(c, ptr::null(), 9, ptr::null_mut()),
                        6 => fmi3GetFMUState(c, ptr::null_mut()),
                        _ => fmi3SerializedFMUStateSize(c, h.handle(0), ptr::null_mut()),
                    }
                }
                Own::NullInstance(which) => {
                    let n = ptr::null_mut();
                    let vr = [0u32];
                    let mut out = [0.0];
                    let s = match which % 6 {
                        0 => fmi3EnterInitializationMode(n, false, 0.0, 0.0, false, 0.0),
                        1 => fmi3GetFloat64(n, vr.as_ptr(), 1, out.as_mut_ptr(), 1),
                        2 => fmi3Reset(n),
                        3 => fmi3Terminate(n),
                        4 => fmi3SetDebugLogging(n, true, 0, ptr::null()),
                        _ => fmi3EnterConfigurationMode(n),
                    };
                    assert_eq!(s, Status::Error, "a NULL instance answered {s:?}");
                    fmi3FreeInstance(n);
                    s
                }
                Own::OddInstantiation(which, token) => {
                    let token = token.as_ref().and_then(|t| CString::new(t.as_str()).ok());
                    let own =
                        CString::new(rehab_fmu::models::REGISTRY[h.model % 2].guid()).unwrap();
                    let models = rehab_fmu::models::REGISTRY;
                    let vr = [0u32];
                    let other = match which % 6 {
                        // a token the input chose (none: its own, a second instance of the model)
                        0 => instantiate(h.model, false, token.as_ref()),
                        1 => fmi3InstantiateCoSimulation(
                            ptr::null(),
                            own.as_ptr(),
                            ptr::null(),
                            false,
                            false,
                            false,
                            false,
                            ptr::null(),
                            0,
                            ptr::null_mut(),
                            Some(logger),
                            None,
                            models,
                        ),
                        2 => fmi3InstantiateCoSimulation(
                            c"fuzz".as_ptr(),
                            own.as_ptr(),
                            ptr::null(),
                            false,
                            true,
                            true,
                            false,
                            vr.as_ptr(),
                            1,
                            ptr::null_mut(),
                            None,
                            None,
                            models,
                        ),
                        3 => fmi3InstantiateModelExchange(
                            c"fuzz".as_ptr(),
                            own.as_ptr(),
                            ptr::null(),
                            false,
                            true,
                            ptr::null_mut(),
                            Some(logger),
                        ),
                        4 => fmi3InstantiateScheduledExecution(
                            c"fuzz".as_ptr(),
                            own.as_ptr(),
                            ptr::null(),
                            false,
                            true,
                            ptr::null_mut(),
                            Some(logger),
                            None,
                            None,
                            None,
                        ),
                        _ => fmi3InstantiateCoSimulation(
                            c"fuzz".as_ptr(),
                            ptr::null(),
                            c"/no/such/folder".as_ptr(),
                            false,
                            true,
                            false,
                            false,
                            ptr::null(),
                            0,
                            ptr::null_mut(),
                            Some(logger),
                            None,
                            models,
                        ),
                    };
                    let accepted = which % 6 == 0
                        && token.as_ref().is_none_or(|t| {
                            models.iter().any(|m| m.guid().as_bytes() == t.as_bytes())
                        });
                    assert_eq!(
                        !other.is_null(),
                        accepted,
                        "instantiation {which} with {token:?}"
                    );
                    fmi3FreeInstance(other);
                    Status::Ok
                }
            }
        }
    }
}

fuzz_target!(|case: Case<Own>| sequence::run::<Fmi3>(case));
