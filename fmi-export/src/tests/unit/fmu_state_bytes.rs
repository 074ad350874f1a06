//! Unit tests of `fmu_state_bytes.rs`, kept out of the production file; a child module of it
//! (`#[path]`), so they reach its private items.

use super::*;

const GUID: &str = "{00000000-0000-8000-8000-000000000000}";

/// The states a face saves in, here only between steps.
fn savable(state: State) -> bool {
    state == State::StepMode
}

fn sample() -> (LayerState, Vec<u8>) {
    let layer = LayerState {
        fmi_state: State::StepMode,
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
    let (back, model_back) = decode(GUID, &bytes, savable).unwrap();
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
                decode(GUID, &bytes[..n], savable),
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
                decode(GUID, &damaged, savable).is_err(),
                "accepted flip at {i}.{bit}"
            );
        }
    }
}

#[test]
fn foreign_version_and_model_are_named() {
    let (layer, model) = sample();
    let mut bytes = encode(GUID, &layer, &model);
    let other = decode("{other}", &bytes, savable).unwrap_err();
    assert_eq!(
        other,
        format!(
            "the FMU state belongs to the model with GUID {GUID}, not to this model ({{other}})"
        )
    );
    bytes[8..12].copy_from_slice(&7u32.to_le_bytes());
    // What the FMU's log says (the messages a user reads).
    assert_eq!(
        decode(GUID, &bytes, savable).unwrap_err(),
        format!(
            "FMU state format version 7 is not supported (this build reads version {FORMAT_VERSION})"
        )
    );
}

#[test]
fn a_state_that_cannot_be_saved_is_refused() {
    let (mut layer, model) = sample();
    layer.fmi_state = State::Error;
    let bytes = encode(GUID, &layer, &model);
    assert_eq!(
        decode(GUID, &bytes, savable).unwrap_err(),
        format!(
            "corrupted FMU state: invalid FMI state code {}",
            State::Error.code()
        )
    );
}
