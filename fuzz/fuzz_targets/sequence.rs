//! What both call-sequence targets share, written once: the case (a model, logging, whether
//! to initialize first, up to 64 ops), the ops every version has (the life cycle's steps,
//! terminate and reset, debug logging, and the FMU-state calls with their slots and pool of
//! serialized bytes, stale and foreign handles included), the run of a case, the check of
//! every answer and the proof afterwards that the instance resets, initializes and steps
//! again. Each target supplies its version's face ([`Api`]): its calls, the answers a
//! synchronous FMU may give, and the ops only its version has.

use libfuzzer_sys::arbitrary::{self, Arbitrary};
use std::ffi::{c_char, c_void, CString};
use std::fmt::Debug;
use std::ptr;

/// An instance or an FMU state, of either version: both are opaque pointers.
pub type Handle = *mut c_void;

/// Past the last row of either model's table, so unknown value references are exercised.
pub const VR_RANGE: u8 = 120;

#[derive(Debug, Arbitrary)]
pub enum Op<Own> {
    Exit,
    Terminate,
    Reset,
    /// a step from where the last one ended (plus an offset), of size h
    Step(Option<f64>, f64),
    Steps(u8),
    GetState(u8),
    SetState(u8),
    FreeState(u8),
    Serialize(u8, bool),
    Deserialize(u8, Vec<(u16, u8)>, u8),
    Logging(bool, Vec<Option<String>>),
    /// what only this version has
    Own(Own),
}

#[derive(Debug, Arbitrary)]
pub struct Case<Own> {
    model: bool,
    logging: bool,
    initialized: bool,
    ops: Vec<Op<Own>>,
}

/// One FMI version's calls, as the shared harness makes them. Every `unsafe fn` has the
/// contract of the C function it forwards to.
pub trait Api: Sized {
    type Status: Copy + PartialEq + Debug;
    const OK: Self::Status;
    const WARNING: Self::Status;
    /// The C name of the step, for messages.
    const DO_STEP: &'static str;
    /// The ops only this version has.
    type Own: Debug;

    /// A new instance of model `which` (0 the controller, 1 the leg); never NULL.
    fn instantiate(which: usize, logging: bool) -> Handle;
    /// The answers a synchronous FMU may give: a caught panic (Fatal) fails here.
    fn check(status: Self::Status, what: &str);
    /// The calls that initialize from time 0 without a stop time, each named and answered.
    unsafe fn initialize(c: Handle) -> Vec<(&'static str, Self::Status)>;
    unsafe fn free_instance(c: Handle);
    unsafe fn exit_initialization_mode(c: Handle) -> Self::Status;
    unsafe fn terminate(c: Handle) -> Self::Status;
    unsafe fn reset(c: Handle) -> Self::Status;
    unsafe fn do_step(c: Handle, t: f64, h: f64) -> Self::Status;
    unsafe fn set_debug_logging(
        c: Handle,
        on: bool,
        n: usize,
        categories: *const *const c_char,
    ) -> Self::Status;
    unsafe fn get_state(c: Handle, state: *mut Handle) -> Self::Status;
    unsafe fn set_state(c: Handle, state: Handle) -> Self::Status;
    unsafe fn free_state(c: Handle, state: *mut Handle) -> Self::Status;
    unsafe fn serialized_size(c: Handle, state: Handle, size: *mut usize) -> Self::Status;
    unsafe fn serialize(c: Handle, state: Handle, bytes: *mut u8, size: usize) -> Self::Status;
    unsafe fn deserialize(
        c: Handle,
        bytes: *const u8,
        size: usize,
        state: *mut Handle,
    ) -> Self::Status;
    /// One op of this version's own.
    unsafe fn own(h: &mut Harness, op: &Self::Own) -> Self::Status;
}

/// One instance under test and what the ops have kept of it.
pub struct Harness {
    pub c: Handle,
    /// which model `c` is; only the faces that make a second instance of it read it
    #[allow(dead_code)]
    pub model: usize,
    slots: [Handle; 4],
    pool: Vec<Vec<u8>>,
    /// where the next step starts
    pub now: f64,
}

/// The texts as C strings (None, or one with a NUL inside, is passed as NULL), and the
/// pointers to them.
pub fn cstrings(texts: &[Option<String>]) -> (Vec<Option<CString>>, Vec<*const c_char>) {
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

pub fn vrs(v: &[u8]) -> Vec<u32> {
    v.iter().map(|&x| u32::from(x % VR_RANGE)).collect()
}

impl Harness {
    /// A state handle: one of the harness's slots (NULL when empty or freed), or an address
    /// no state ever had.
    pub fn handle(&self, i: u8) -> Handle {
        match i % 6 {
            4 => ptr::null_mut(),
            5 => 0x5eed_0000usize as Handle,
            k => self.slots[usize::from(k)],
        }
    }

    fn slot(&mut self, i: u8) -> Option<&mut Handle> {
        self.slots.get_mut(usize::from(i % 6))
    }

    /// Keeps `state` in slot `i` (if `i` names one) when the call that made it succeeded.
    fn keep<A: Api>(&mut self, i: u8, status: A::Status, state: Handle) -> A::Status {
        if status == A::OK {
            if let Some(slot) = self.slot(i) {
                *slot = state;
            }
        }
        status
    }

    // SAFETY (the whole function): `self.c` is live; arrays hold the number of elements
    // passed with them; out-pointers point to locals or to the harness's slots.
    unsafe fn run<A: Api>(&mut self, op: &Op<A::Own>) -> A::Status {
        let c = self.c;
        unsafe {
            match op {
                Op::Exit => A::exit_initialization_mode(c),
                Op::Terminate => A::terminate(c),
                Op::Reset => {
                    let s = A::reset(c);
                    if s == A::OK {
                        self.now = 0.0;
                    }
                    s
                }
                Op::Step(offset, h) => {
                    let t = self.now + offset.unwrap_or(0.0);
                    let s = A::do_step(c, t, *h);
                    if s == A::OK || s == A::WARNING {
                        self.now = t + h;
                    }
                    s
                }
                Op::Steps(_) => unreachable!("expanded by the caller"),
                Op::GetState(i) => {
                    let mut st = self.handle(*i);
                    let s = A::get_state(c, &mut st);
                    self.keep::<A>(*i, s, st)
                }
                Op::SetState(i) => A::set_state(c, self.handle(*i)),
                Op::FreeState(i) => {
                    let mut st = self.handle(*i);
                    let s = A::free_state(c, &mut st);
                    self.keep::<A>(*i, s, st)
                }
                Op::Serialize(i, wrong_size) => {
                    let st = self.handle(*i);
                    let mut n = 0;
                    let s = A::serialized_size(c, st, &mut n);
                    if s != A::OK {
                        return s;
                    }
                    let n = n + usize::from(*wrong_size);
                    let mut out = vec![0u8; n];
                    let s = A::serialize(c, st, out.as_mut_ptr(), n);
                    if s == A::OK && self.pool.len() < 8 {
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
                    let s = A::deserialize(c, bytes.as_ptr(), bytes.len(), &mut st);
                    self.keep::<A>(*into, s, st)
                }
                Op::Logging(on, cats) => {
                    let (_owned, v) = cstrings(cats);
                    A::set_debug_logging(c, *on, v.len(), v.as_ptr())
                }
                Op::Own(op) => A::own(self, op),
            }
        }
    }
}

/// Runs one case: every answer must pass [`Api::check`], and afterwards the instance
/// resets, initializes (every call answering OK) and steps again.
pub fn run<A: Api>(case: Case<A::Own>) {
    let model = usize::from(case.model);
    let c = A::instantiate(model, case.logging);
    let mut h = Harness {
        c,
        model,
        slots: [ptr::null_mut(); 4],
        pool: Vec::new(),
        now: 0.0,
    };
    // SAFETY: `c` is live until it is freed at the end.
    unsafe {
        if case.initialized {
            for (what, s) in A::initialize(c) {
                A::check(s, what);
            }
        }
        for op in case.ops.iter().take(64) {
            if let Op::Steps(n) = op {
                for _ in 0..(n % 64) {
                    A::check(h.run::<A>(&Op::Step(None, 1e-3)), A::DO_STEP);
                }
            } else {
                A::check(h.run::<A>(op), &format!("{op:?}"));
            }
        }
        // the instance is still usable
        assert_eq!(A::reset(c), A::OK);
        for (what, s) in A::initialize(c) {
            assert_eq!(s, A::OK, "{what} after reset");
        }
        A::check(
            A::do_step(c, 0.0, 1e-3),
            &format!("{} after reset", A::DO_STEP),
        );
        A::free_instance(c);
    }
}
