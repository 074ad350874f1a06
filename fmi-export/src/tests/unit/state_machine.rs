//! Unit tests of `state_machine.rs`, kept out of the production file; a child module of it
//! (`#[path]`), so they reach its private items.

use super::*;
use crate::fmu_state_bytes::{decode, encode, LayerState};
use crate::machine::Table;

/// Whether a state saved in `state` reads back through FMI 2.0.
fn reads_back(state: State) -> bool {
    let layer = LayerState {
        fmi_state: state,
        start_time: 0.0,
        time: 0.5,
        stop_time: None,
        step_size: None,
    };
    let bytes = encode("{guid}", &layer, &[1, 2, 3]);
    decode("{guid}", &bytes, Fmi2::savable).is_ok_and(|(back, _)| back == layer)
}

#[test]
fn a_state_saved_in_error_or_fatal_or_mid_step_does_not_read_back() {
    for s in State::ALL {
        let what = Fmi2::state_name(s);
        assert_eq!(reads_back(s), Call::GetFMUstate.allowed_in(s), "{what}");
    }
    for s in [State::StepInProgress, State::Error, State::Fatal] {
        assert!(!reads_back(s), "{}", Fmi2::state_name(s));
    }
    assert!(
        !reads_back(State::ConfigurationMode),
        "not an FMI 2.0 state"
    );
}

#[test]
fn fmi2_has_the_core_states_but_configuration_mode_under_its_own_names() {
    assert!(!Fmi2::STATES.contains(&State::ConfigurationMode));
    const { assert!(!Fmi2::CONFIGURES) };
    assert_eq!(Fmi2::STATES.len(), State::ALL.len() - 1);
    assert_eq!(Fmi2::state_name(State::StepMode), "StepComplete");
    assert_eq!(Fmi2::state_name(State::StepFailed), "StepFailed");
    // No FMI 2.0 call is allowed in a state only FMI 3.0 has.
    for call in Call::ALL {
        assert!(
            !call.allowed_in(State::ConfigurationMode),
            "{}",
            call.name()
        );
    }
}

/// The FMU-state bytes store a state's code; FMI 2.0 states written by earlier builds carry
/// their place in FMI 2.0's matrix, so those codes must not move.
#[test]
fn the_state_codes_are_fmi2_s_places_in_its_matrix() {
    for (place, &s) in Fmi2::STATES.iter().enumerate() {
        assert_eq!(usize::from(s.code()), place, "{}", Fmi2::state_name(s));
        assert_eq!(State::from_code(s.code()), Some(s));
    }
    assert_eq!(State::from_code(State::ALL.len() as u8), None);
}
