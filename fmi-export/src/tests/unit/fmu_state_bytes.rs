//! Unit tests of `fmu_state_bytes.rs`, kept out of the production file; a child module of it
//! (`#[path]`), so they reach its private items.

use super::*;

const GUID: &str = "{00000000-0000-8000-8000-000000000000}";

/// A face's states: one that a state is saved in, one that it is never saved in.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Phase {
    Stepping,
    Broken,
}

impl StateCode for Phase {
    fn code(self) -> u8 {
        match self {
            Phase::Stepping => 2,
            Phase::Broken => 7,
        }
    }

    fn from_code(code: u8) -> Option<Self> {
        (code == 2).then_some(Phase::Stepping)
    }
}

fn sample() -> (LayerState<Phase>, Vec<u8>) {
    let layer = LayerState {
        fmi_state: Phase::Stepping,
        start_time: 0.0,
        time: 1.25,
        stop_time: Some(10.0),
        step_size: None,
    };
    (layer, vec![1, 2, 3, 4, 5])
}

#[test]
fn round_trip() {
    let (layer, model) = sample();
    let bytes = encode(GUID, &layer, &model);
    let (back, model_back) = decode::<Phase>(GUID, &bytes).unwrap();
    assert_eq!(back, layer);
    assert_eq!(model_back, &model[..]);
}

#[test]
fn every_truncation_is_refused() {
    let (layer, model) = sample();
    let bytes = encode(GUID, &layer, &model);
    for n in 0..bytes.len() {
        assert!(
            matches!(
                decode::<Phase>(GUID, &bytes[..n]),
                Err(e) if e.starts_with(&format!("truncated FMU state: {n} bytes end before the "))
            ),
            "accepted {n} bytes"
        );
    }
}

#[test]
fn every_single_bit_flip_is_refused() {
    let (layer, model) = sample();
    let bytes = encode(GUID, &layer, &model);
    for i in 0..bytes.len() {
        for bit in 0..8 {
            let mut damaged = bytes.clone();
            damaged[i] ^= 1 << bit;
            assert!(
                decode::<Phase>(GUID, &damaged).is_err(),
                "accepted flip at {i}.{bit}"
            );
        }
    }
}

#[test]
fn foreign_version_and_model_are_named() {
    let (layer, model) = sample();
    let mut bytes = encode(GUID, &layer, &model);
    let other = decode::<Phase>("{other}", &bytes).unwrap_err();
    assert_eq!(
        other,
        format!(
            "the FMU state belongs to the model with GUID {GUID}, not to this model ({{other}})"
        )
    );
    bytes[8..12].copy_from_slice(&7u32.to_le_bytes());
    // What the FMU's log says (the messages a user reads).
    assert_eq!(
        decode::<Phase>(GUID, &bytes).unwrap_err(),
        format!(
            "FMU state format version 7 is not supported (this build reads version {FORMAT_VERSION})"
        )
    );
}

#[test]
fn a_state_that_cannot_be_saved_is_refused() {
    let (mut layer, model) = sample();
    layer.fmi_state = Phase::Broken;
    let bytes = encode(GUID, &layer, &model);
    assert_eq!(
        decode::<Phase>(GUID, &bytes).unwrap_err(),
        format!(
            "corrupted FMU state: invalid FMI state code {}",
            Phase::Broken.code()
        )
    );
}
