//! Arbitrary sequences of FMI calls with arbitrary arguments — NULL arrays, unknown value
//! references, odd numbers and strings, stale and foreign FMU states — on either model. Every
//! answer must be one a synchronous FMU gives (a caught panic answers fmi2Fatal and fails
//! here), and afterwards the instance resets, initializes and steps again.
#![no_main]
#![feature(c_variadic)]

#[path = "common.rs"]
mod common;

use libfuzzer_sys::arbitrary::{self, Arbitrary};
use libfuzzer_sys::fuzz_target;
use fmi_export::functions::*;
use fmi_export::types::{fmi2Component, fmi2FMUstate, fmi2String, Fmi2Status};
use std::ffi::CString;
use std::ptr;

#[derive(Debug, Arbitrary)]
enum Op {
    Setup(f64, Option<f64>),
    Enter,
    Exit,
    Terminate,
    Reset,
    /// a step from where the last one ended (plus an offset), of size h
    Step(Option<f64>, f64),
    Steps(u8),
    GetReal(Vec<u8>),
    GetInteger(Vec<u8>),
    GetBoolean(Vec<u8>),
    GetString(Vec<u8>),
    SetReal(Vec<(u8, f64)>),
    SetInteger(Vec<(u8, i32)>),
    SetBoolean(Vec<(u8, i32)>),
    SetString(Vec<(u8, Option<String>)>),
    GetState(u8),
    SetState(u8),
    FreeState(u8),
    Serialize(u8, bool),
    Deserialize(u8, Vec<(u16, u8)>, u8),
    Logging(bool, Vec<Option<String>>),
    Status(u8, i32),
    Unsupported(u8),
    NullArray(u8),
}

#[derive(Debug, Arbitrary)]
struct Case {
    model: bool,
    logging: bool,
    initialized: bool,
    ops: Vec<Op>,
}

struct Harness {
    c: fmi2Component,
    slots: [fmi2FMUstate; 4],
    pool: Vec<Vec<u8>>,
    now: f64,
}

fn cstrings(texts: &[Option<String>]) -> (Vec<Option<CString>>, Vec<fmi2String>) {
    let owned: Vec<Option<CString>> = texts
        .iter()
        .map(|t| t.as_ref().and_then(|t| CString::new(t.as_str()).ok()))
        .collect();
    let ptrs = owned
        .iter()
        .map(|s| s.as_ref().map_or(ptr::null(), |s| s.as_ptr()))
        .collect();
    (owned, ptrs)
}

impl Harness {
    /// A state handle: one of the harness's slots (NULL when empty or freed), or an address
    /// no state ever had.
    fn handle(&self, i: u8) -> fmi2FMUstate {
        match i % 6 {
            4 => ptr::null_mut(),
            5 => 0x5eed_0000usize as fmi2FMUstate,
            k => self.slots[usize::from(k)],
        }
    }

    fn slot(&mut self, i: u8) -> Option<&mut fmi2FMUstate> {
        self.slots.get_mut(usize::from(i % 6))
    }

    // SAFETY (the whole function): `self.c` is live; arrays hold the number of elements
    // passed with them, or are NULL with a number > 0 where that is what is tested;
    // out-pointers point to locals or to the harness's slots.
    unsafe fn run(&mut self, op: &Op) -> Fmi2Status {
        let c = self.c;
        let vrs = |v: &[u8]| v.iter().map(|&x| u32::from(x % 120)).collect::<Vec<u32>>();
        unsafe {
            match op {
                Op::Setup(start, stop) => {
                    let s = fmi2SetupExperiment(
                        c,
                        0,
                        0.0,
                        *start,
                        i32::from(stop.is_some()),
                        stop.unwrap_or(0.0),
                    );
                    if s == Fmi2Status::Ok {
                        self.now = *start;
                    }
                    s
                }
                Op::Enter => fmi2EnterInitializationMode(c),
                Op::Exit => fmi2ExitInitializationMode(c),
                Op::Terminate => fmi2Terminate(c),
                Op::Reset => {
                    let s = fmi2Reset(c);
                    if s == Fmi2Status::Ok {
                        self.now = 0.0;
                    }
                    s
                }
                Op::Step(offset, h) => {
                    let t = self.now + offset.unwrap_or(0.0);
                    let s = fmi2DoStep(c, t, *h, 1);
                    if matches!(s, Fmi2Status::Ok | Fmi2Status::Warning) {
                        self.now = t + h;
                    }
                    s
                }
                Op::Steps(_) => unreachable!("expanded by the caller"),
                Op::GetReal(v) => {
                    let vr = vrs(v);
                    let mut out = vec![0.0; vr.len()];
                    fmi2GetReal(c, vr.as_ptr(), vr.len(), out.as_mut_ptr())
                }
                Op::GetInteger(v) => {
                    let vr = vrs(v);
                    let mut out = vec![0; vr.len()];
                    fmi2GetInteger(c, vr.as_ptr(), vr.len(), out.as_mut_ptr())
                }
                Op::GetBoolean(v) => {
                    let vr = vrs(v);
                    let mut out = vec![0; vr.len()];
                    fmi2GetBoolean(c, vr.as_ptr(), vr.len(), out.as_mut_ptr())
                }
                Op::GetString(v) => {
                    let vr = vrs(v);
                    let mut out = vec![ptr::null(); vr.len()];
                    fmi2GetString(c, vr.as_ptr(), vr.len(), out.as_mut_ptr())
                }
                Op::SetReal(pairs) => {
                    let vr: Vec<u32> = pairs.iter().map(|p| u32::from(p.0 % 120)).collect();
                    let v: Vec<f64> = pairs.iter().map(|p| p.1).collect();
                    fmi2SetReal(c, vr.as_ptr(), vr.len(), v.as_ptr())
                }
                Op::SetInteger(pairs) => {
                    let vr: Vec<u32> = pairs.iter().map(|p| u32::from(p.0 % 120)).collect();
                    let v: Vec<i32> = pairs.iter().map(|p| p.1).collect();
                    fmi2SetInteger(c, vr.as_ptr(), vr.len(), v.as_ptr())
                }
                Op::SetBoolean(pairs) => {
                    let vr: Vec<u32> = pairs.iter().map(|p| u32::from(p.0 % 120)).collect();
                    let v: Vec<i32> = pairs.iter().map(|p| p.1).collect();
                    fmi2SetBoolean(c, vr.as_ptr(), vr.len(), v.as_ptr())
                }
                Op::SetString(pairs) => {
                    let vr: Vec<u32> = pairs.iter().map(|p| u32::from(p.0 % 120)).collect();
                    let texts: Vec<Option<String>> = pairs.iter().map(|p| p.1.clone()).collect();
                    let (_owned, v) = cstrings(&texts);
                    fmi2SetString(c, vr.as_ptr(), vr.len(), v.as_ptr())
                }
                Op::GetState(i) => {
                    let mut st = self.handle(*i);
                    let s = fmi2GetFMUstate(c, &mut st);
                    if s == Fmi2Status::Ok {
                        if let Some(slot) = self.slot(*i) {
                            *slot = st;
                        }
                    }
                    s
                }
                Op::SetState(i) => fmi2SetFMUstate(c, self.handle(*i)),
                Op::FreeState(i) => {
                    let mut st = self.handle(*i);
                    let s = fmi2FreeFMUstate(c, &mut st);
                    if s == Fmi2Status::Ok {
                        if let Some(slot) = self.slot(*i) {
                            *slot = st;
                        }
                    }
                    s
                }
                Op::Serialize(i, wrong_size) => {
                    let st = self.handle(*i);
                    let mut n = 0;
                    let s = fmi2SerializedFMUstateSize(c, st, &mut n);
                    if s != Fmi2Status::Ok {
                        return s;
                    }
                    let n = n + usize::from(*wrong_size);
                    let mut out = vec![0u8; n];
                    let s = fmi2SerializeFMUstate(c, st, out.as_mut_ptr().cast(), n);
                    if s == Fmi2Status::Ok && self.pool.len() < 8 {
                        self.pool.push(out);
                    }
                    s
                }
                Op::Deserialize(from, edits, into) => {
                    let mut bytes = match self.pool.len() {
                        0 => Vec::new(),
                        n => self.pool[usize::from(*from) % n].clone(),
                    };
                    for &(at, value) in edits {
                        if !bytes.is_empty() {
                            let n = bytes.len();
                            bytes[usize::from(at) % n] = value;
                        }
                    }
                    let mut st = self.handle(*into);
                    let s = fmi2DeSerializeFMUstate(c, bytes.as_ptr().cast(), bytes.len(), &mut st);
                    if s == Fmi2Status::Ok {
                        if let Some(slot) = self.slot(*into) {
                            *slot = st;
                        }
                    }
                    s
                }
                Op::Logging(on, cats) => {
                    let (_owned, v) = cstrings(cats);
                    fmi2SetDebugLogging(c, i32::from(*on), v.len(), v.as_ptr())
                }
                Op::Status(which, kind) => {
                    let (mut i, mut r, mut s) = (0, 0.0, ptr::null());
                    match which % 5 {
                        0 => fmi2GetStatus(c, *kind, &mut i),
                        1 => fmi2GetRealStatus(c, *kind, &mut r),
                        2 => fmi2GetIntegerStatus(c, *kind, &mut i),
                        3 => fmi2GetBooleanStatus(c, *kind, &mut i),
                        _ => fmi2GetStringStatus(c, *kind, &mut s),
                    }
                }
                Op::Unsupported(which) => {
                    let (vr, order, mut out) = (0u32, 1, 0.0);
                    match which % 4 {
                        0 => fmi2GetDirectionalDerivative(c, &vr, 1, &vr, 1, &1.0, &mut out),
                        1 => fmi2SetRealInputDerivatives(c, &vr, 1, &order, &1.0),
                        2 => fmi2GetRealOutputDerivatives(c, &vr, 1, &order, &mut out),
                        _ => fmi2CancelStep(c),
                    }
                }
                Op::NullArray(which) => {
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

fuzz_target!(|case: Case| {
    let c = common::instantiate(usize::from(case.model), case.logging);
    let mut h = Harness {
        c,
        slots: [ptr::null_mut(); 4],
        pool: Vec::new(),
        now: 0.0,
    };
    // SAFETY: `c` is live until fmi2FreeInstance at the end.
    unsafe {
        if case.initialized {
            common::check(fmi2SetupExperiment(c, 0, 0.0, 0.0, 0, 0.0), "setup");
            common::check(fmi2EnterInitializationMode(c), "enter");
            common::check(fmi2ExitInitializationMode(c), "exit");
        }
        for op in case.ops.iter().take(64) {
            if let Op::Steps(n) = op {
                for _ in 0..(n % 64) {
                    common::check(h.run(&Op::Step(None, 1e-3)), "fmi2DoStep");
                }
            } else {
                common::check(h.run(op), &format!("{op:?}"));
            }
        }
        // the instance is still usable
        assert_eq!(fmi2Reset(c), Fmi2Status::Ok);
        assert_eq!(fmi2SetupExperiment(c, 0, 0.0, 0.0, 0, 0.0), Fmi2Status::Ok);
        assert_eq!(fmi2EnterInitializationMode(c), Fmi2Status::Ok);
        assert_eq!(fmi2ExitInitializationMode(c), Fmi2Status::Ok);
        common::check(fmi2DoStep(c, 0.0, 1e-3, 1), "fmi2DoStep after reset");
    }
    common::free_instance(c);
});
