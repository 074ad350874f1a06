//! Unit tests of `state_machine.rs`, kept out of the production file; a child module of it
//! (`#[path]`), so they reach its private items.

use super::*;

#[test]
fn a_state_saved_in_error_or_fatal_or_mid_step_does_not_read_back() {
    for s in FmiState::ALL {
        let readable = FmiState::from_code(s.code()) == Some(s);
        assert_eq!(readable, Call::GetFMUstate.allowed_in(s), "{}", s.name());
    }
    for s in [FmiState::StepInProgress, FmiState::Error, FmiState::Fatal] {
        assert_eq!(FmiState::from_code(s.code()), None, "{}", s.name());
    }
}
