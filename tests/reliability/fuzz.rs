//! Property tests through the real shared library: random sequences of FMI calls with random
//! arguments (NULL pointers, stale and foreign FMU states, odd numbers and strings included),
//! and random or mutated bytes for fmi2DeSerializeFMUstate. Whatever comes in, every answer is
//! an fmi2Status a synchronous FMU may give (never fmi2Fatal: that would mean a panic was
//! caught), every fmi2Error comes with a logged reason, nothing hangs, and afterwards the
//! instance resets to a working one and frees.

use crate::common;

use common::reliability::*;
use fmi_import::{ffi, Instance, LogLine, Status};
use proptest::prelude::*;
use proptest::test_runner::{Config, TestRunner};
use std::cell::Cell;
use std::ffi::CString;
use std::ptr;
use std::time::Instant;

/// Cases per property; each is one instance and one sequence of calls.
const CALL_CASES: u32 = 10_000;
const BYTE_CASES: u32 = 10_000;

fn real() -> impl Strategy<Value = f64> {
    prop_oneof![
        4 => -2.0..2.0f64,
        2 => prop::sample::select(vec![
            0.0, -0.0, 1.0, -1.0, 1e-3, 0.1, 10.0, 200.0, 1e-300, 1e300, f64::MAX,
            f64::MIN_POSITIVE, 3.5, 0.26, f64::NAN, f64::INFINITY, f64::NEG_INFINITY,
        ]),
        1 => any::<f64>(),
    ]
}

fn step_size() -> impl Strategy<Value = f64> {
    prop_oneof![
        6 => Just(1e-3),
        2 => 1e-5..0.05f64,
        1 => prop::sample::select(vec![
            0.0, -1e-3, f64::NAN, f64::INFINITY, f64::NEG_INFINITY, 1e300, 1e12, 10.0, 10.5,
            1.0, f64::MIN_POSITIVE,
        ]),
    ]
}

fn vr() -> impl Strategy<Value = u32> {
    prop_oneof![8 => 0..110u32, 1 => Just(u32::MAX), 1 => any::<u32>()]
}

fn boolean() -> impl Strategy<Value = i32> {
    prop_oneof![4 => 0..2i32, 1 => any::<i32>()]
}

fn text() -> impl Strategy<Value = Option<&'static str>> {
    prop::sample::select(vec![
        Some("paper"),
        Some("weak"),
        Some("strong"),
        Some("passive"),
        Some(""),
        Some("no such scenario"),
        Some("/nonexistent/scenario"),
        Some("100% %s %n"),
        Some("ü"),
        Some("logEvents"),
        Some("logAll"),
        None,
    ])
}

/// Which saved-state handle a call uses: one the harness holds (maybe freed already), NULL,
/// an address no state ever had, or a state of another instance.
#[derive(Debug, Clone, Copy)]
enum Handle {
    Slot(usize),
    Null,
    Bogus,
    Foreign,
}

fn handle() -> impl Strategy<Value = Handle> {
    prop_oneof![
        8 => (0..4usize).prop_map(Handle::Slot),
        1 => Just(Handle::Null),
        1 => Just(Handle::Bogus),
        1 => Just(Handle::Foreign),
    ]
}

#[derive(Debug, Clone)]
enum Mutation {
    None,
    Flip(usize, u8),
    Truncate(usize),
    Set(usize, u8),
    /// a byte changed after the header, with the checksum made to fit again
    Reseal(usize, u8),
    Random(Vec<u8>),
}

fn mutation() -> impl Strategy<Value = Mutation> {
    prop_oneof![
        2 => Just(Mutation::None),
        2 => (any::<usize>(), 0..8u8).prop_map(|(i, b)| Mutation::Flip(i, b)),
        1 => any::<usize>().prop_map(Mutation::Truncate),
        1 => (any::<usize>(), any::<u8>()).prop_map(|(i, v)| Mutation::Set(i, v)),
        2 => (any::<usize>(), any::<u8>()).prop_map(|(i, v)| Mutation::Reseal(i, v)),
        1 => prop::collection::vec(any::<u8>(), 0..200).prop_map(Mutation::Random),
    ]
}

fn mutate(bytes: &[u8], m: &Mutation) -> Vec<u8> {
    let mut b = bytes.to_vec();
    match m {
        Mutation::None => {}
        Mutation::Flip(i, bit) if !b.is_empty() => {
            let n = b.len();
            b[i % n] ^= 1 << bit;
        }
        Mutation::Truncate(n) => b.truncate(n % (bytes.len() + 1)),
        Mutation::Set(i, v) if !b.is_empty() => {
            let n = b.len();
            b[i % n] = *v;
        }
        Mutation::Reseal(i, v) if b.len() > 80 => {
            // past the tag, version and GUID, before the checksum
            let span = b.len() - 8 - 64;
            b[64 + i % span] = *v;
            reseal(&mut b);
        }
        Mutation::Random(r) => b = r.clone(),
        _ => {}
    }
    b
}

#[derive(Debug, Clone)]
enum Op {
    Setup(f64, Option<f64>),
    Enter,
    Exit,
    Terminate,
    Reset,
    /// a step from where the last one ended, plus an offset (mostly none)
    Step(f64, f64),
    /// that many steps of 1 ms, each checked
    Steps(u32),
    GetReal(Vec<u32>),
    GetInteger(Vec<u32>),
    GetBoolean(Vec<u32>),
    GetString(Vec<u32>),
    SetReal(Vec<(u32, f64)>),
    SetInteger(Vec<(u32, i32)>),
    SetBoolean(Vec<(u32, i32)>),
    SetString(Vec<(u32, Option<&'static str>)>),
    GetState(Handle),
    SetState(Handle),
    FreeState(Handle),
    StateSize(Handle),
    Serialize(Handle, usize),
    Deserialize(usize, Mutation, Handle),
    Logging(bool, Vec<Option<&'static str>>),
    StatusQuery(u8, i32),
    Unsupported(u8),
    /// one of the calls that take arrays, with a NULL array and a length > 0
    NullArray(u8),
}

fn op() -> impl Strategy<Value = Op> {
    let offset = prop_oneof![
        8 => Just(0.0),
        1 => prop::sample::select(vec![1e-3, -1e-3, 1e-12, 1.0, f64::NAN, -1e300]),
    ];
    prop_oneof![
        2 => (real(), prop::option::of(real())).prop_map(|(s, e)| Op::Setup(s, e)),
        3 => Just(Op::Enter),
        3 => Just(Op::Exit),
        1 => Just(Op::Terminate),
        1 => Just(Op::Reset),
        12 => (offset, step_size()).prop_map(|(o, h)| Op::Step(o, h)),
        4 => (1..40u32).prop_map(Op::Steps),
        2 => prop::collection::vec(vr(), 0..6).prop_map(Op::GetReal),
        1 => prop::collection::vec(vr(), 0..4).prop_map(Op::GetInteger),
        1 => prop::collection::vec(vr(), 0..4).prop_map(Op::GetBoolean),
        1 => prop::collection::vec(vr(), 0..4).prop_map(Op::GetString),
        // value references 0 to 5 are the Real inputs of both models
        6 => prop::collection::vec((prop_oneof![3 => 0..6u32, 1 => vr()], real()), 0..5)
            .prop_map(Op::SetReal),
        1 => prop::collection::vec((vr(), any::<i32>()), 0..3).prop_map(Op::SetInteger),
        2 => prop::collection::vec((vr(), boolean()), 0..3).prop_map(Op::SetBoolean),
        1 => prop::collection::vec((vr(), text()), 0..3).prop_map(Op::SetString),
        3 => handle().prop_map(Op::GetState),
        3 => handle().prop_map(Op::SetState),
        2 => handle().prop_map(Op::FreeState),
        1 => handle().prop_map(Op::StateSize),
        2 => (handle(), 0..3usize).prop_map(|(h, i)| Op::Serialize(h, i)),
        3 => (0..4usize, mutation(), handle()).prop_map(|(i, m, h)| Op::Deserialize(i, m, h)),
        1 => (any::<bool>(), prop::collection::vec(text(), 0..3))
            .prop_map(|(on, c)| Op::Logging(on, c)),
        1 => (0..5u8, -1..5i32).prop_map(|(f, k)| Op::StatusQuery(f, k)),
        1 => (0..4u8).prop_map(Op::Unsupported),
        1 => (0..8u8).prop_map(Op::NullArray),
    ]
}

/// What the harness keeps beside the instance.
struct Harness<'a> {
    inst: &'a Instance,
    /// state handles, with the time the instance had when each was taken
    slots: [(ffi::fmi2FMUstate, f64); 4],
    /// serialized bytes, and a few made elsewhere (the other model's state)
    pool: Vec<Vec<u8>>,
    foreign: ffi::fmi2FMUstate,
    /// where the next step must start, as far as the harness can tell
    now: f64,
    calls: u64,
}

impl Harness<'_> {
    fn resolve(&self, h: Handle) -> ffi::fmi2FMUstate {
        match h {
            Handle::Slot(i) => self.slots[i].0,
            Handle::Null => ptr::null_mut(),
            Handle::Bogus => 0x5eed_0000usize as ffi::fmi2FMUstate,
            Handle::Foreign => self.foreign,
        }
    }

    /// Runs one call; returns its raw status.
    fn run(&mut self, op: &Op) -> ffi::fmi2Status {
        let fx = *self.inst.functions();
        let c = self.inst.component();
        self.calls += 1;
        // SAFETY: `c` is live; every array holds the number of elements passed with it (or
        // is NULL with that number > 0, which is what NullArray tests); out-pointers point to
        // locals; state handles are passed by value except to the functions that write them,
        // which get a pointer to a slot of the harness.
        unsafe {
            match op {
                Op::Setup(start, stop) => {
                    let r = (fx.setup_experiment)(
                        c,
                        0,
                        0.0,
                        *start,
                        i32::from(stop.is_some()),
                        stop.unwrap_or(0.0),
                    );
                    if r == ffi::fmi2OK {
                        self.now = *start;
                    }
                    r
                }
                Op::Enter => (fx.enter_initialization_mode)(c),
                Op::Exit => (fx.exit_initialization_mode)(c),
                Op::Terminate => (fx.terminate)(c),
                Op::Reset => {
                    let r = (fx.reset)(c);
                    if r == ffi::fmi2OK {
                        self.now = 0.0;
                    }
                    r
                }
                Op::Step(offset, h) => {
                    let t = self.now + offset;
                    let r = (fx.do_step)(c, t, *h, 1);
                    if r == ffi::fmi2OK || r == ffi::fmi2Warning {
                        self.now = t + h;
                    }
                    r
                }
                Op::Steps(_) => unreachable!("run by run_all"),
                Op::GetReal(vrs) => {
                    let mut v = vec![0.0; vrs.len()];
                    (fx.get_real)(c, vrs.as_ptr(), vrs.len(), v.as_mut_ptr())
                }
                Op::GetInteger(vrs) => {
                    let mut v = vec![0; vrs.len()];
                    (fx.get_integer)(c, vrs.as_ptr(), vrs.len(), v.as_mut_ptr())
                }
                Op::GetBoolean(vrs) => {
                    let mut v = vec![0; vrs.len()];
                    (fx.get_boolean)(c, vrs.as_ptr(), vrs.len(), v.as_mut_ptr())
                }
                Op::GetString(vrs) => {
                    let mut v = vec![ptr::null(); vrs.len()];
                    let r = (fx.get_string)(c, vrs.as_ptr(), vrs.len(), v.as_mut_ptr());
                    if r == ffi::fmi2OK {
                        for p in v {
                            assert!(!p.is_null(), "fmi2GetString gave NULL");
                            let _ = std::ffi::CStr::from_ptr(p).to_bytes().len();
                        }
                    }
                    r
                }
                Op::SetReal(pairs) => {
                    let (vrs, v): (Vec<u32>, Vec<f64>) = pairs.iter().copied().unzip();
                    (fx.set_real)(c, vrs.as_ptr(), vrs.len(), v.as_ptr())
                }
                Op::SetInteger(pairs) => {
                    let (vrs, v): (Vec<u32>, Vec<i32>) = pairs.iter().copied().unzip();
                    (fx.set_integer)(c, vrs.as_ptr(), vrs.len(), v.as_ptr())
                }
                Op::SetBoolean(pairs) => {
                    let (vrs, v): (Vec<u32>, Vec<i32>) = pairs.iter().copied().unzip();
                    (fx.set_boolean)(c, vrs.as_ptr(), vrs.len(), v.as_ptr())
                }
                Op::SetString(pairs) => {
                    let owned: Vec<Option<CString>> = pairs
                        .iter()
                        .map(|(_, s)| s.map(|s| CString::new(s).unwrap()))
                        .collect();
                    let vrs: Vec<u32> = pairs.iter().map(|(v, _)| *v).collect();
                    let v: Vec<ffi::fmi2String> = owned
                        .iter()
                        .map(|s| s.as_ref().map_or(ptr::null(), |s| s.as_ptr()))
                        .collect();
                    (fx.set_string)(c, vrs.as_ptr(), vrs.len(), v.as_ptr())
                }
                Op::GetState(h) => {
                    let mut st = self.resolve(*h);
                    let r = (fx.get_fmu_state)(c, &mut st);
                    if r == ffi::fmi2OK {
                        assert!(!st.is_null());
                        if let Handle::Slot(i) = h {
                            self.slots[*i] = (st, self.now);
                        }
                    }
                    r
                }
                Op::SetState(h) => {
                    let r = (fx.set_fmu_state)(c, self.resolve(*h));
                    if r == ffi::fmi2OK {
                        if let Handle::Slot(i) = h {
                            self.now = self.slots[*i].1;
                        }
                    }
                    r
                }
                Op::FreeState(h) => {
                    let mut st = self.resolve(*h);
                    let r = (fx.free_fmu_state)(c, &mut st);
                    if r == ffi::fmi2OK {
                        assert!(st.is_null());
                        if let Handle::Slot(i) = h {
                            self.slots[*i].0 = ptr::null_mut();
                        }
                    }
                    r
                }
                Op::StateSize(h) => {
                    let mut n = 0;
                    (fx.serialized_fmu_state_size)(c, self.resolve(*h), &mut n)
                }
                Op::Serialize(h, extra) => {
                    let st = self.resolve(*h);
                    let mut n = 0;
                    let r = (fx.serialized_fmu_state_size)(c, st, &mut n);
                    if r != ffi::fmi2OK {
                        return r;
                    }
                    // mostly the size given, sometimes a wrong one
                    let len = n + extra % 2;
                    let mut out = vec![0u8; len];
                    let r = (fx.serialize_fmu_state)(c, st, out.as_mut_ptr().cast(), len);
                    if r == ffi::fmi2OK {
                        self.pool.push(out);
                    }
                    r
                }
                Op::Deserialize(from, m, into) => {
                    let bytes = mutate(&self.pool[from % self.pool.len()], m);
                    let mut st = self.resolve(*into);
                    let r =
                        (fx.deserialize_fmu_state)(c, bytes.as_ptr().cast(), bytes.len(), &mut st);
                    if r == ffi::fmi2OK {
                        assert!(!st.is_null());
                        if let Handle::Slot(i) = into {
                            self.slots[*i] = (st, f64::NAN);
                            if let Some(t) = layer_time(&bytes) {
                                self.slots[*i].1 = t;
                            }
                        }
                    }
                    r
                }
                Op::Logging(on, cats) => {
                    let owned: Vec<Option<CString>> = cats
                        .iter()
                        .map(|s| s.map(|s| CString::new(s).unwrap()))
                        .collect();
                    let v: Vec<ffi::fmi2String> = owned
                        .iter()
                        .map(|s| s.as_ref().map_or(ptr::null(), |s| s.as_ptr()))
                        .collect();
                    (fx.set_debug_logging)(c, i32::from(*on), v.len(), v.as_ptr())
                }
                Op::StatusQuery(which, kind) => {
                    let (mut i, mut r, mut s) = (0, 0.0, ptr::null());
                    match which {
                        0 => (fx.get_status)(c, *kind, &mut i),
                        1 => (fx.get_real_status)(c, *kind, &mut r),
                        2 => (fx.get_integer_status)(c, *kind, &mut i),
                        3 => (fx.get_boolean_status)(c, *kind, &mut i),
                        _ => (fx.get_string_status)(c, *kind, &mut s),
                    }
                }
                Op::Unsupported(which) => {
                    let (vr, order, mut out) = (0u32, 1, 0.0);
                    match which {
                        0 => (fx.get_directional_derivative)(c, &vr, 1, &vr, 1, &1.0, &mut out),
                        1 => (fx.set_real_input_derivatives)(c, &vr, 1, &order, &1.0),
                        2 => (fx.get_real_output_derivatives)(c, &vr, 1, &order, &mut out),
                        _ => (fx.cancel_step)(c),
                    }
                }
                Op::NullArray(which) => {
                    let vr = [0u32];
                    match which {
                        0 => (fx.get_real)(c, ptr::null(), 2, ptr::null_mut()),
                        1 => (fx.get_integer)(c, vr.as_ptr(), 1, ptr::null_mut()),
                        2 => (fx.get_boolean)(c, ptr::null(), 1, [0].as_mut_ptr()),
                        3 => (fx.get_string)(c, vr.as_ptr(), 1, ptr::null_mut()),
                        4 => (fx.set_real)(c, vr.as_ptr(), 1, ptr::null()),
                        5 => (fx.set_integer)(c, ptr::null(), 3, [0].as_ptr()),
                        6 => (fx.set_boolean)(c, vr.as_ptr(), 1, ptr::null()),
                        _ => (fx.set_string)(c, ptr::null(), 1, ptr::null()),
                    }
                }
            }
        }
    }
}

/// The time field of a state's bytes, if they are long enough to have one.
fn layer_time(bytes: &[u8]) -> Option<f64> {
    let guid_len = u32::from_le_bytes(bytes.get(12..16)?.try_into().ok()?) as usize;
    let at = 16 + guid_len + 1 + 8;
    Some(f64::from_le_bytes(bytes.get(at..at + 8)?.try_into().ok()?))
}

/// The answer must be one a synchronous FMU gives, and an fmi2Error must come with a reason.
fn check(raw: ffi::fmi2Status, lines: &[LogLine], op: &Op) -> Result<(), TestCaseError> {
    let status = Status::from_raw(raw);
    prop_assert!(
        matches!(
            status,
            Status::Ok | Status::Warning | Status::Discard | Status::Error
        ),
        "{op:?} answered {status:?}: {lines:#?}"
    );
    for l in lines {
        prop_assert!(
            !matches!(
                l.status,
                Status::Unknown(_) | Status::Pending | Status::Fatal
            ),
            "{op:?}: {l:?}"
        );
        prop_assert!(!l.message.is_empty(), "{op:?}: an empty log line");
    }
    if status == Status::Error {
        prop_assert!(
            lines
                .iter()
                .any(|l| l.status == Status::Error && !l.message.is_empty()),
            "{op:?} answered fmi2Error without a reason"
        );
    }
    Ok(())
}

/// After any sequence the instance resets to its defaults and runs again.
fn still_usable(inst: &Instance) -> Result<(), TestCaseError> {
    inst.take_log();
    prop_assert_eq!(inst.reset(), Status::Ok, "{:#?}", inst.log_lines());
    prop_assert_eq!(inst.setup_experiment(None, 0.0, None), Status::Ok);
    prop_assert_eq!(inst.enter_initialization_mode(), Status::Ok);
    prop_assert_eq!(
        inst.exit_initialization_mode(),
        Status::Ok,
        "{:#?}",
        inst.log_lines()
    );
    let s = inst.do_step(0.0, H, true);
    prop_assert!(s.is_success(), "{s:?} {:#?}", inst.log_lines());
    Ok(())
}

fn config(cases: u32) -> Config {
    Config {
        cases,
        failure_persistence: None,
        max_shrink_iters: 2_000,
        ..Config::default()
    }
}

#[test]
fn random_call_sequences_answer_valid_statuses_and_leave_a_usable_instance() {
    let f = Fmus::load();
    // A small controller state and a leg state, so that the pool always has bytes.
    let seeds: Vec<Vec<u8>> = Model::BOTH
        .iter()
        .map(|&m| {
            let inst = f.instance(m, "seed");
            initialize(&inst);
            let (s, st) = inst.get_fmu_state();
            expect_ok(s, &inst, "fmi2GetFMUstate");
            let (s, bytes) = inst.serialize_fmu_state(&st.unwrap());
            expect_ok(s, &inst, "fmi2SerializeFMUstate");
            bytes
        })
        .collect();
    let foreign_owner = f.instance(Model::Controller, "foreign");
    let (_, foreign) = foreign_owner.get_fmu_state();
    let foreign = foreign.unwrap();

    let started = Instant::now();
    let calls = Cell::new(0u64);
    let steps = Cell::new(0u64);
    let strategy = (
        prop::sample::select(Model::BOTH.to_vec()),
        any::<bool>(),
        prop::collection::vec(op(), 1..24),
    );
    let mut runner = TestRunner::new(config(CALL_CASES));
    runner
        .run(&strategy, |(m, initialized, ops)| {
            let inst = f.instance(m, "fuzz");
            // Half the sequences start from StepComplete, where most of the model runs.
            if initialized {
                initialize(&inst);
            }
            let mut h = Harness {
                inst: &inst,
                slots: [(ptr::null_mut(), 0.0); 4],
                pool: seeds.clone(),
                foreign: foreign.as_raw(),
                now: 0.0,
                calls: 0,
            };
            for op in &ops {
                let single;
                let each: &[Op] = match op {
                    Op::Steps(n) => {
                        single = vec![Op::Step(0.0, H); *n as usize];
                        &single
                    }
                    other => std::slice::from_ref(other),
                };
                for op in each {
                    let raw = h.run(op);
                    check(raw, &inst.take_log(), op)?;
                    if matches!(op, Op::Step(..)) && raw <= ffi::fmi2Warning {
                        steps.set(steps.get() + 1);
                    }
                }
            }
            calls.set(calls.get() + h.calls);
            still_usable(&inst)
        })
        .unwrap();
    println!(
        "{CALL_CASES} random call sequences, {} calls ({} steps taken), in {:.1} s",
        calls.get(),
        steps.get(),
        started.elapsed().as_secs_f64()
    );
}

/// Random bytes, and genuine states of both models with a byte flipped, set, cut off, or
/// changed under a recomputed checksum: deserializing answers fmi2OK only for bytes that
/// pass every check, a state that is accepted can be set or is refused with a reason, and
/// the instance steps (or refuses to) without crashing or hanging.
#[test]
fn random_and_mutated_bytes_for_deserialize_never_crash_or_hang() {
    let f = Fmus::load();
    // Genuine states: the controller with a short period (small buffers, the same format),
    // and the leg, each after some steps so that every part of them is in use.
    let genuine: Vec<(Model, Vec<u8>)> = Model::BOTH
        .iter()
        .map(|&m| {
            let inst = f.instance(m, "genuine");
            if m == Model::Controller {
                expect_ok(inst.set_real(&[f.vr(m, "T")], &[0.05]), &inst, "T");
            }
            initialize(&inst);
            for k in 0..200 {
                assert!(inst.do_step(k as f64 * H, H, true).is_success());
            }
            let (s, st) = inst.get_fmu_state();
            expect_ok(s, &inst, "fmi2GetFMUstate");
            let (s, bytes) = inst.serialize_fmu_state(&st.unwrap());
            expect_ok(s, &inst, "fmi2SerializeFMUstate");
            (m, bytes)
        })
        .collect();
    let accepted = Cell::new(0u64);
    let set = Cell::new(0u64);
    let started = Instant::now();
    let strategy = (0..2usize, mutation(), 0..3usize);
    let mut runner = TestRunner::new(config(BYTE_CASES));
    runner
        .run(&strategy, |(which, m, steps)| {
            let (model, good) = &genuine[which];
            let bytes = mutate(good, &m);
            let inst = f.instance(*model, "deserialize");
            initialize(&inst);
            inst.take_log();
            let (s, state) = inst.deserialize_fmu_state(&bytes);
            let lines = inst.take_log();
            let op = Op::Deserialize(0, m.clone(), Handle::Null);
            check(s.to_raw(), &lines, &op)?;
            let intact = bytes == *good;
            if intact {
                prop_assert_eq!(s, Status::Ok, "{:#?}", lines);
            }
            if let Some(state) = state {
                accepted.set(accepted.get() + 1);
                let s = inst.set_fmu_state(&state);
                check(s.to_raw(), &inst.take_log(), &op)?;
                if s == Status::Ok {
                    set.set(set.get() + 1);
                    let t = layer_time(&bytes).unwrap();
                    for k in 0..steps {
                        let s = inst.do_step(t + k as f64 * H, H, true);
                        check(s.to_raw(), &inst.take_log(), &Op::Step(0.0, H))?;
                    }
                    let all: Vec<u32> = (0..f.md(*model).variables.len() as u32).collect();
                    let mut v = vec![0.0; all.len()];
                    // Reals only; the other types answer fmi2Error for their references
                    let reals: Vec<u32> = all
                        .into_iter()
                        .filter(|&r| {
                            f.md(*model).variables[r as usize].var_type == fmi_import::VarType::Real
                        })
                        .collect();
                    v.truncate(reals.len());
                    let s = inst.get_real(&reals, &mut v);
                    check(s.to_raw(), &inst.take_log(), &Op::GetReal(reals.clone()))?;
                }
                drop(state);
            } else {
                prop_assert!(!intact);
            }
            still_usable(&inst)
        })
        .unwrap();
    println!(
        "{BYTE_CASES} byte strings: {} accepted by fmi2DeSerializeFMUstate, {} set, in {:.1} s",
        accepted.get(),
        set.get(),
        started.elapsed().as_secs_f64()
    );
}
