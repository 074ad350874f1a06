//! fmi2GetFMUstate & co.: round trips, and refusal of damaged or foreign bytes with the
//! instance left as it was.

use super::harness::{gain_guid, lag_guid, Fmu};
use crate::fmu_state_bytes::{self, LayerState};
use crate::functions::*;
use crate::machine::State;
use crate::tests::fixture::vr;
use crate::types::*;
use std::ptr;

/// u = 1 and a few steps, so that y, count and time all differ from their start.
fn stepped() -> Fmu {
    let f = Fmu::lag_running();
    f.ok(f.set_real(vr::U, 1.0));
    for k in 0..3 {
        f.ok(f.step(f64::from(k) * 0.1, 0.1));
    }
    f
}

fn observe(f: &Fmu) -> (f64, f64, i32, f64) {
    (
        f.get_real(vr::Y),
        f.get_real(vr::Y_FF),
        f.get_int(vr::COUNT),
        f.last_time(),
    )
}

#[test]
fn get_and_set_roll_back_a_step() {
    let f = stepped();
    let saved = f.get_state();
    let before = observe(&f);
    f.ok(f.step(0.3, 0.1));
    let first_run = observe(&f);
    f.ok(f.step(0.4, 0.1));
    assert_ne!(observe(&f), before);
    f.ok(f.set_state(saved));
    assert_eq!(observe(&f), before);
    f.ok(f.step(0.3, 0.1));
    assert_eq!(
        observe(&f),
        first_run,
        "the repeated step gives the same result"
    );
}

#[test]
fn a_saved_state_is_reused_in_place_and_freed_to_null() {
    let f = stepped();
    let mut s = f.get_state();
    let same = s;
    f.ok(f.step(0.3, 0.1));
    // SAFETY: live component, a state of this instance.
    unsafe {
        f.ok(fmi2GetFMUstate(f.c(), &mut s));
        assert_eq!(s, same, "the FMU may reuse the state it was given");
        f.ok(fmi2FreeFMUstate(f.c(), &mut s));
        assert!(s.is_null());
        f.ok(fmi2FreeFMUstate(f.c(), &mut s));
    }
    let g = stepped();
    assert_eq!(
        g.set_state(same),
        Fmi2Status::Error,
        "freed states are unknown"
    );
}

#[test]
fn serialized_states_restore_the_same_point() {
    let f = stepped();
    let saved = f.get_state();
    let bytes = f.serialize(saved);
    let before = observe(&f);
    f.ok(f.step(0.3, 0.1));

    // Into another instance, as a resumed session would.
    let g = Fmu::lag_running();
    let (status, restored) = g.deserialize(&bytes);
    g.ok(status);
    g.ok(g.set_state(restored));
    assert_eq!(observe(&g), before);
    assert_eq!(
        g.serialize(restored),
        bytes,
        "byte-identical when serialized again"
    );
}

#[test]
fn damaged_or_foreign_bytes_are_refused_and_change_nothing() {
    let source = stepped();
    let bytes = source.serialize(source.get_state());
    let layer = LayerState {
        fmi_state: State::StepMode,
        start_time: 0.0,
        time: 0.3,
        stop_time: None,
        step_size: None,
    };
    let other_model = fmu_state_bytes::encode(gain_guid(), &layer, &[0; 8]);
    let mut foreign_version = bytes.clone();
    foreign_version[8..12].copy_from_slice(&99u32.to_le_bytes());
    let mut corrupted = bytes.clone();
    // Inside the model's part, past every header field.
    let model_byte = bytes.len() - 20;
    corrupted[model_byte] ^= 0x10;
    let mut longer = bytes.clone();
    longer.push(0);
    let cases: Vec<(&str, Vec<u8>, &str)> = vec![
        ("truncated", bytes[..bytes.len() - 3].to_vec(), "truncated"),
        ("cut in the header", bytes[..10].to_vec(), "truncated"),
        ("empty", Vec::new(), "truncated"),
        ("corrupted", corrupted, "checksum"),
        ("trailing bytes", longer, "after the end of the state"),
        (
            "foreign version",
            foreign_version,
            "format version 99 is not supported",
        ),
        ("other model", other_model, "belongs to the model with GUID"),
        (
            "not a state",
            b"hello, world, this is not a state".to_vec(),
            "unknown format tag",
        ),
    ];
    for (what, damaged, needle) in cases {
        let f = stepped();
        let good = f.get_state();
        let before = observe(&f);
        let (status, s) = f.deserialize(&damaged);
        assert_eq!(status, Fmi2Status::Error, "{what}");
        assert!(s.is_null(), "{what}: no state made");
        assert!(f.logged(needle), "{what}: {:#?}", f.lines());
        // Values as before, and the instance recovers through a good state.
        assert_eq!(
            (
                f.get_real(vr::Y),
                f.get_real(vr::Y_FF),
                f.get_int(vr::COUNT)
            ),
            (before.0, before.1, before.2),
            "{what}"
        );
        f.ok(f.set_state(good));
        assert_eq!(observe(&f), before, "{what}");
        f.ok(f.step(0.3, 0.1));
    }
}

#[test]
fn states_belong_to_their_instance() {
    let a = stepped();
    let b = stepped();
    let s = a.get_state();
    assert_eq!(b.set_state(s), Fmi2Status::Error);
    assert!(b.logged("not a state of this instance"));
    let mut s2 = s;
    let c = stepped();
    // SAFETY: live component; a pointer it did not make, which it must refuse.
    assert_eq!(
        unsafe { fmi2FreeFMUstate(c.c(), &mut s2) },
        Fmi2Status::Error
    );
    a.ok(a.set_state(s));
}

#[test]
fn a_state_saved_in_initialization_mode_brings_the_mode_back() {
    let f = Fmu::lag();
    f.ok(f.enter_init());
    f.ok(f.set_real(vr::U, 2.0));
    let s = f.get_state();
    f.ok(f.exit_init());
    f.ok(f.step(0.0, 0.1));
    f.ok(f.set_state(s));
    f.ok(f.set_real(vr::T, 1.0));
    f.ok(f.exit_init());
}

#[test]
fn serialize_needs_the_exact_size() {
    let f = stepped();
    let s = f.get_state();
    let size = f.serialize(s).len();
    let mut small = vec![0u8; size - 1];
    // SAFETY: live component; the buffer has the length passed.
    let status = unsafe { fmi2SerializeFMUstate(f.c(), s, small.as_mut_ptr().cast(), small.len()) };
    assert_eq!(status, Fmi2Status::Error);
    assert!(f.logged("differs from the"));
}

#[test]
fn a_model_without_fmu_states_refuses_them() {
    let f = Fmu::new(gain_guid());
    let mut s: fmi2FMUstate = ptr::null_mut();
    // SAFETY: live component, local out-pointer.
    assert_eq!(unsafe { fmi2GetFMUstate(f.c(), &mut s) }, Fmi2Status::Error);
    assert!(f.logged("canGetAndSetFMUstate = false"));
    assert!(s.is_null());
    assert_ne!(lag_guid(), gain_guid());
}
