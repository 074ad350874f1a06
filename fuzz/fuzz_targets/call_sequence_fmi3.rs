//! The FMI 3.0 twin of `call_sequence`: arbitrary sequences of fmi3 calls with arbitrary
//! arguments — NULL arrays and out-pointers, unknown value references, value counts that do
//! not match, odd numbers and strings, stale and foreign FMU states, configuration mode, the
//! Model Exchange, Scheduled Execution, clock and event functions this FMU declares absent,
//! odd instantiations — on either model, through the bodies `export_fmi3!` exports. Every
//! answer must be an fmi3Status a synchronous Co-Simulation FMU gives (fmi3OK … fmi3Error; a
//! caught panic answers fmi3Fatal and fails here), and afterwards the instance resets,
//! initializes and steps again.
#![no_main]

use fmi_export::fmi3::functions::*;
use fmi_export::fmi3::{fmi3FMUState, fmi3Instance, fmi3InstanceEnvironment, fmi3String};
use fmi_export::fmi3::Fmi3Status as Status;
use libfuzzer_sys::arbitrary::{self, Arbitrary};
use libfuzzer_sys::fuzz_target;
use std::ffi::CString;
use std::ptr;

/// Past the last row of either model's table, so unknown value references are exercised.
const VR_RANGE: u8 = 120;

#[derive(Debug, Arbitrary)]
enum Op {
    /// toleranceDefined/tolerance, startTime, stopTime if defined
    Enter(Option<f64>, f64, Option<f64>),
    Exit,
    EnterConfiguration,
    ExitConfiguration,
    Terminate,
    Reset,
    /// a step from where the last one ended (plus an offset), of size h; which out-pointer
    /// (if any) is NULL
    Step(Option<f64>, f64, u8),
    Steps(u8),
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
    GetState(u8),
    SetState(u8),
    FreeState(u8),
    Serialize(u8, bool),
    Deserialize(u8, Vec<(u16, u8)>, u8),
    Logging(bool, Vec<Option<String>>),
    Unsupported(u8, Vec<u8>),
    NullArray(u8),
    NullInstance(u8),
    /// an instantiation that must be refused (or, if it is not, freed again)
    OddInstantiation(u8, Option<String>),
}

#[derive(Debug, Arbitrary)]
struct Case {
    model: bool,
    logging: bool,
    initialized: bool,
    ops: Vec<Op>,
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

struct Harness {
    c: fmi3Instance,
    model: usize,
    slots: [fmi3FMUState; 4],
    pool: Vec<Vec<u8>>,
    now: f64,
}

fn cstrings(texts: &[Option<String>]) -> (Vec<Option<CString>>, Vec<fmi3String>) {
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

/// A count of values `delta` away from `n` (at least 0).
fn count(n: usize, delta: i8) -> usize {
    // Mostly the right count, sometimes a wrong one.
    if delta % 4 != 0 {
        n
    } else {
        n.saturating_add_signed(isize::from(delta / 4))
    }
}

fn vrs(v: &[u8]) -> Vec<u32> {
    v.iter().map(|&x| u32::from(x % VR_RANGE)).collect()
}

impl Harness {
    /// A state handle: one of the harness's slots (NULL when empty or freed), or an address
    /// no state ever had.
    fn handle(&self, i: u8) -> fmi3FMUState {
        match i % 6 {
            4 => ptr::null_mut(),
            5 => 0x5eed_0000usize as fmi3FMUState,
            k => self.slots[usize::from(k)],
        }
    }

    fn slot(&mut self, i: u8) -> Option<&mut fmi3FMUState> {
        self.slots.get_mut(usize::from(i % 6))
    }

    // SAFETY (the whole function): `self.c` is live; arrays hold the number of elements
    // passed with them, or are NULL with a number > 0 where that is what is tested;
    // out-pointers point to locals or to the harness's slots.
    unsafe fn run(&mut self, op: &Op) -> Status {
        let c = self.c;
        unsafe {
            match op {
                Op::Enter(tolerance, start, stop) => {
                    let s = fmi3EnterInitializationMode(
                        c,
                        tolerance.is_some(),
                        tolerance.unwrap_or(0.0),
                        *start,
                        stop.is_some(),
                        stop.unwrap_or(0.0),
                    );
                    if s == Status::Ok {
                        self.now = *start;
                    }
                    s
                }
                Op::Exit => fmi3ExitInitializationMode(c),
                Op::EnterConfiguration => fmi3EnterConfigurationMode(c),
                Op::ExitConfiguration => fmi3ExitConfigurationMode(c),
                Op::Terminate => fmi3Terminate(c),
                Op::Reset => {
                    let s = fmi3Reset(c);
                    if s == Status::Ok {
                        self.now = 0.0;
                    }
                    s
                }
                Op::Step(offset, h, null) => {
                    let t = self.now + offset.unwrap_or(0.0);
                    let (mut event, mut terminate, mut early, mut last) =
                        (false, false, false, 0.0);
                    let n = null % 8;
                    let s = fmi3DoStep(
                        c,
                        t,
                        *h,
                        true,
                        if n == 4 { ptr::null_mut() } else { &mut event },
                        if n == 5 {
                            ptr::null_mut()
                        } else {
                            &mut terminate
                        },
                        if n == 6 { ptr::null_mut() } else { &mut early },
                        if n == 7 { ptr::null_mut() } else { &mut last },
                    );
                    if matches!(s, Status::Ok | Status::Warning) {
                        self.now = t + h;
                    }
                    s
                }
                Op::Steps(_) => unreachable!("expanded by the caller"),
                Op::GetFloat64(v, d) => {
                    let vr = vrs(v);
                    let mut out = vec![0.0; count(vr.len(), *d)];
                    fmi3GetFloat64(c, vr.as_ptr(), vr.len(), out.as_mut_ptr(), out.len())
                }
                Op::GetInt32(v, d) => {
                    let vr = vrs(v);
                    let mut out = vec![0; count(vr.len(), *d)];
                    fmi3GetInt32(c, vr.as_ptr(), vr.len(), out.as_mut_ptr(), out.len())
                }
                Op::GetBoolean(v, d) => {
                    let vr = vrs(v);
                    let mut out = vec![false; count(vr.len(), *d)];
                    fmi3GetBoolean(c, vr.as_ptr(), vr.len(), out.as_mut_ptr(), out.len())
                }
                Op::GetString(v, d) => {
                    let vr = vrs(v);
                    let mut out = vec![ptr::null(); count(vr.len(), *d)];
                    fmi3GetString(c, vr.as_ptr(), vr.len(), out.as_mut_ptr(), out.len())
                }
                Op::SetFloat64(pairs, d) => {
                    let vr: Vec<u32> = pairs.iter().map(|p| u32::from(p.0 % VR_RANGE)).collect();
                    let mut v: Vec<f64> = pairs.iter().map(|p| p.1).collect();
                    v.resize(count(v.len(), *d), 0.0);
                    fmi3SetFloat64(c, vr.as_ptr(), vr.len(), v.as_ptr(), v.len())
                }
                Op::SetInt32(pairs, d) => {
                    let vr: Vec<u32> = pairs.iter().map(|p| u32::from(p.0 % VR_RANGE)).collect();
                    let mut v: Vec<i32> = pairs.iter().map(|p| p.1).collect();
                    v.resize(count(v.len(), *d), 0);
                    fmi3SetInt32(c, vr.as_ptr(), vr.len(), v.as_ptr(), v.len())
                }
                Op::SetBoolean(pairs, d) => {
                    let vr: Vec<u32> = pairs.iter().map(|p| u32::from(p.0 % VR_RANGE)).collect();
                    let mut v: Vec<bool> = pairs.iter().map(|p| p.1).collect();
                    v.resize(count(v.len(), *d), false);
                    fmi3SetBoolean(c, vr.as_ptr(), vr.len(), v.as_ptr(), v.len())
                }
                Op::SetString(pairs, d) => {
                    let vr: Vec<u32> = pairs.iter().map(|p| u32::from(p.0 % VR_RANGE)).collect();
                    let mut texts: Vec<Option<String>> =
                        pairs.iter().map(|p| p.1.clone()).collect();
                    texts.resize(count(texts.len(), *d), None);
                    let (_owned, v) = cstrings(&texts);
                    fmi3SetString(c, vr.as_ptr(), vr.len(), v.as_ptr(), v.len())
                }
                Op::Dependencies(vr, n, null) => {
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
                Op::GetState(i) => {
                    let mut st = self.handle(*i);
                    let s = fmi3GetFMUState(c, &mut st);
                    if s == Status::Ok {
                        if let Some(slot) = self.slot(*i) {
                            *slot = st;
                        }
                    }
                    s
                }
                Op::SetState(i) => fmi3SetFMUState(c, self.handle(*i)),
                Op::FreeState(i) => {
                    let mut st = self.handle(*i);
                    let s = fmi3FreeFMUState(c, &mut st);
                    if s == Status::Ok {
                        if let Some(slot) = self.slot(*i) {
                            *slot = st;
                        }
                    }
                    s
                }
                Op::Serialize(i, wrong_size) => {
                    let st = self.handle(*i);
                    let mut n = 0;
                    let s = fmi3SerializedFMUStateSize(c, st, &mut n);
                    if s != Status::Ok {
                        return s;
                    }
                    let n = n + usize::from(*wrong_size);
                    let mut out = vec![0u8; n];
                    let s = fmi3SerializeFMUState(c, st, out.as_mut_ptr(), n);
                    if s == Status::Ok && self.pool.len() < 8 {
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
                    let s = fmi3DeserializeFMUState(c, bytes.as_ptr(), bytes.len(), &mut st);
                    if s == Status::Ok {
                        if let Some(slot) = self.slot(*into) {
                            *slot = st;
                        }
                    }
                    s
                }
                Op::Logging(on, cats) => {
                    let (_owned, v) = cstrings(cats);
                    fmi3SetDebugLogging(c, *on, v.len(), v.as_ptr())
                }
                Op::Unsupported(which, v) => {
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
                Op::NullArray(which) => {
                    let vr = [0u32];
                    match which % 8 {
                        0 => fmi3GetFloat64(c, ptr::null(), 2, ptr::null_mut(), 2),
                        1 => fmi3GetInt32(c, vr.as_ptr(), 1, ptr::null_mut(), 1),
                        2 => fmi3SetFloat64(c, vr.as_ptr(), 1, ptr::null(), 1),
                        3 => fmi3SetString(c, ptr::null(), 1, ptr::null(), 1),
                        4 => fmi3SetDebugLogging(c, true, 3, ptr::null()),
                        5 => fmi3DeserializeFMUState(c, ptr::null(), 9, ptr::null_mut()),
                        6 => fmi3GetFMUState(c, ptr::null_mut()),
                        _ => fmi3SerializedFMUStateSize(c, self.handle(0), ptr::null_mut()),
                    }
                }
                Op::NullInstance(which) => {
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
                Op::OddInstantiation(which, token) => {
                    let token = token.as_ref().and_then(|t| CString::new(t.as_str()).ok());
                    let own =
                        CString::new(rehab_fmu::models::REGISTRY[self.model % 2].guid()).unwrap();
                    let models = rehab_fmu::models::REGISTRY;
                    let vr = [0u32];
                    let other = match which % 6 {
                        // a token the input chose (none: its own, a second instance of the model)
                        0 => instantiate(self.model, false, token.as_ref()),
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
                            models,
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
                            models,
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

fuzz_target!(|case: Case| {
    let model = usize::from(case.model);
    let c = instantiate(model, case.logging, None);
    assert!(
        !c.is_null(),
        "fmi3InstantiateCoSimulation refused model {model}"
    );
    let mut h = Harness {
        c,
        model,
        slots: [ptr::null_mut(); 4],
        pool: Vec::new(),
        now: 0.0,
    };
    let (mut event, mut terminate, mut early, mut last) = (false, false, false, 0.0);
    // SAFETY: `c` is live until fmi3FreeInstance at the end; out-pointers point to locals.
    unsafe {
        if case.initialized {
            check(
                fmi3EnterInitializationMode(c, false, 0.0, 0.0, false, 0.0),
                "enter",
            );
            check(fmi3ExitInitializationMode(c), "exit");
        }
        for op in case.ops.iter().take(64) {
            if let Op::Steps(n) = op {
                for _ in 0..(n % 64) {
                    check(h.run(&Op::Step(None, 1e-3, 0)), "fmi3DoStep");
                }
            } else {
                check(h.run(op), &format!("{op:?}"));
            }
        }
        // the instance is still usable
        assert_eq!(fmi3Reset(c), Status::Ok);
        assert_eq!(
            fmi3EnterInitializationMode(c, false, 0.0, 0.0, false, 0.0),
            Status::Ok
        );
        assert_eq!(fmi3ExitInitializationMode(c), Status::Ok);
        check(
            fmi3DoStep(
                c,
                0.0,
                1e-3,
                true,
                &mut event,
                &mut terminate,
                &mut early,
                &mut last,
            ),
            "fmi3DoStep after reset",
        );
        fmi3FreeInstance(c);
    }
});
