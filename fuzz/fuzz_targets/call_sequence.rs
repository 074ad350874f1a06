//! Arbitrary sequences of FMI calls with arbitrary arguments — NULL arrays, unknown value
//! references, odd numbers and strings, stale and foreign FMU states — on either model. Every
//! answer must be one a synchronous FMU gives (a caught panic answers fmi2Fatal and fails
//! here), and afterwards the instance resets, initializes and steps again.
//!
//! The FMI 2.0 face of `sequence.rs`, which runs the case; here are the FMI 2.0 calls and
//! the ops only FMI 2.0 has.
#![no_main]
#![feature(c_variadic)]

#[path = "common.rs"]
mod common;
#[path = "sequence.rs"]
mod sequence;

use fmi_export::functions::*;
use fmi_export::types::Fmi2Status;
use libfuzzer_sys::arbitrary::{self, Arbitrary};
use libfuzzer_sys::fuzz_target;
use sequence::{cstrings, vrs, Api, Case, Handle, Harness, VR_RANGE};
use std::ffi::c_char;
use std::ptr;

#[derive(Debug, Arbitrary)]
enum Own {
    Setup(f64, Option<f64>),
    Enter,
    GetReal(Vec<u8>),
    GetInteger(Vec<u8>),
    GetBoolean(Vec<u8>),
    GetString(Vec<u8>),
    SetReal(Vec<(u8, f64)>),
    SetInteger(Vec<(u8, i32)>),
    SetBoolean(Vec<(u8, i32)>),
    SetString(Vec<(u8, Option<String>)>),
    Status(u8, i32),
    Unsupported(u8),
    NullArray(u8),
}

struct Fmi2;

impl Api for Fmi2 {
    type Status = Fmi2Status;
    const OK: Fmi2Status = Fmi2Status::Ok;
    const WARNING: Fmi2Status = Fmi2Status::Warning;
    const DO_STEP: &'static str = "fmi2DoStep";
    type Own = Own;

    fn instantiate(which: usize, logging: bool) -> Handle {
        common::instantiate(which, logging)
    }

    fn check(status: Fmi2Status, what: &str) {
        common::check(status, what);
    }

    unsafe fn initialize(c: Handle) -> Vec<(&'static str, Fmi2Status)> {
        unsafe {
            vec![
                ("setup", fmi2SetupExperiment(c, 0, 0.0, 0.0, 0, 0.0)),
                ("enter", fmi2EnterInitializationMode(c)),
                ("exit", fmi2ExitInitializationMode(c)),
            ]
        }
    }

    unsafe fn free_instance(c: Handle) {
        common::free_instance(c);
    }

    unsafe fn exit_initialization_mode(c: Handle) -> Fmi2Status {
        unsafe { fmi2ExitInitializationMode(c) }
    }

    unsafe fn terminate(c: Handle) -> Fmi2Status {
        unsafe { fmi2Terminate(c) }
    }

    unsafe fn reset(c: Handle) -> Fmi2Status {
        unsafe { fmi2Reset(c) }
    }

    unsafe fn do_step(c: Handle, t: f64, h: f64) -> Fmi2Status {
        unsafe { fmi2DoStep(c, t, h, 1) }
    }

    unsafe fn set_debug_logging(
        c: Handle,
        on: bool,
        n: usize,
        categories: *const *const c_char,
    ) -> Fmi2Status {
        unsafe { fmi2SetDebugLogging(c, i32::from(on), n, categories) }
    }

    unsafe fn get_state(c: Handle, state: *mut Handle) -> Fmi2Status {
        unsafe { fmi2GetFMUstate(c, state) }
    }

    unsafe fn set_state(c: Handle, state: Handle) -> Fmi2Status {
        unsafe { fmi2SetFMUstate(c, state) }
    }

    unsafe fn free_state(c: Handle, state: *mut Handle) -> Fmi2Status {
        unsafe { fmi2FreeFMUstate(c, state) }
    }

    unsafe fn serialized_size(c: Handle, state: Handle, size: *mut usize) -> Fmi2Status {
        unsafe { fmi2SerializedFMUstateSize(c, state, size) }
    }

    unsafe fn serialize(c: Handle, state: Handle, bytes: *mut u8, size: usize) -> Fmi2Status {
        unsafe { fmi2SerializeFMUstate(c, state, bytes.cast(), size) }
    }

    unsafe fn deserialize(
        c: Handle,
        bytes: *const u8,
        size: usize,
        state: *mut Handle,
    ) -> Fmi2Status {
        unsafe { fmi2DeSerializeFMUstate(c, bytes.cast(), size, state) }
    }

    // SAFETY (the whole function): `h.c` is live; arrays hold the number of elements passed
    // with them, or are NULL with a number > 0 where that is what is tested; out-pointers
    // point to locals.
    unsafe fn own(h: &mut Harness, op: &Own) -> Fmi2Status {
        let c = h.c;
        unsafe {
            match op {
                Own::Setup(start, stop) => {
                    let s = fmi2SetupExperiment(
                        c,
                        0,
                        0.0,
                        *start,
                        i32::from(stop.is_some()),
                        stop.unwrap_or(0.0),
                    );
                    if s == Fmi2Status::Ok {
                        h.now = *start;
                    }
                    s
                }
                Own::Enter => fmi2EnterInitializationMode(c),
                Own::GetReal(v) => {
                    let vr = vrs(v);
                    let mut out = vec![0.0; vr.len()];
                    fmi2GetReal(c, vr.as_ptr(), vr.len(), out.as_mut_ptr())
                }
                Own::GetInteger(v) => {
                    let vr = vrs(v);
                    let mut out = vec![0; vr.len()];
                    fmi2GetInteger(c, vr.as_ptr(), vr.len(), out.as_mut_ptr())
                }
                Own::GetBoolean(v) => {
                    let vr = vrs(v);
                    let mut out = vec![0; vr.len()];
                    fmi2GetBoolean(c, vr.as_ptr(), vr.len(), out.as_mut_ptr())
                }
                Own::GetString(v) => {
                    let vr = vrs(v);
                    let mut out = vec![ptr::null(); vr.len()];
                    fmi2GetString(c, vr.as_ptr(), vr.len(), out.as_mut_ptr())
                }
                Own::SetReal(pairs) => {
                    let vr: Vec<u32> = pairs.iter().map(|p| u32::from(p.0 % VR_RANGE)).collect();
                    let v: Vec<f64> = pairs.iter().map(|p| p.1).collect();
                    fmi2SetReal(c, vr.as_ptr(), vr.len(), v.as_ptr())
                }
                Own::SetInteger(pairs) => {
                    let vr: Vec<u32> = pairs.iter().map(|p| u32::from(p.0 % VR_RANGE)).collect();
                    let v: Vec<i32> = pairs.iter().map(|p| p.1).collect();
                    fmi2SetInteger(c, vr.as_ptr(), vr.len(), v.as_ptr())
                }
                Own::SetBoolean(pairs) => {
                    let vr: Vec<u32> = pairs.iter().map(|p| u32::from(p.0 % VR_RANGE)).collect();
                    let v: Vec<i32> = pairs.iter().map(|p| p.1).collect();
                    fmi2SetBoolean(c, vr.as_ptr(), vr.len(), v.as_ptr())
                }
                Own::SetString(pairs) => {
                    let vr: Vec<u32> = pairs.iter().map(|p| u32::from(p.0 % VR_RANGE)).collect();
                    let texts: Vec<Option<String>> = pairs.iter().map(|p| p.1.clone()).collect();
                    let (_owned, v) = cstrings(&texts);
                    fmi2SetString(c, vr.as_ptr(), vr.len(), v.as_ptr())
                }
                Own::Status(which, kind) => {
                    let (mut i, mut r, mut s) = (0, 0.0, ptr::null());
                    match which % 5 {
                        0 => fmi2GetStatus(c, *kind, &mut i),
                        1 => fmi2GetRealStatus(c, *kind, &mut r),
                        2 => fmi2GetIntegerStatus(c, *kind, &mut i),
                        3 => fmi2GetBooleanStatus(c, *kind, &mut i),
                        _ => fmi2GetStringStatus(c, *kind, &mut s),
                    }
                }
                Own::Unsupported(which) => {
                    let (vr, order, mut out) = (0u32, 1, 0.0);
                    match which % 4 {
                        0 => fmi2GetDirectionalDerivative(c, &vr, 1, &vr, 1, &1.0, &mut out),
                        1 => fmi2SetRealInputDerivatives(c, &vr, 1, &order, &1.0),
                        2 => fmi2GetRealOutputDerivatives(c, &vr, 1, &order, &mut out),
                        _ => fmi2CancelStep(c),
                    }
                }
                Own::NullArray(which) => {
                    let vr = [0u32];
                    match which % 6 {
                        0 => fmi2GetReal(c, ptr::null(), 2, ptr::null_mut()),
                        1 => fmi2GetInteger(c, vr.as_ptr(), 1, ptr::null_mut()),
                        2 => fmi2SetReal(c, vr.as_ptr(), 1, ptr::null()),
                        3 => fmi2SetString(c, ptr::null(), 1, ptr::null()),
                        4 => fmi2SetDebugLogging(c, 1, 3, ptr::null()),
                        _ => fmi2DeSerializeFMUstate(c, ptr::null(), 9, ptr::null_mut()),
                    }
                }
            }
        }
    }
}

fuzz_target!(|case: Case<Own>| sequence::run::<Fmi2>(case));
