//! The extern "C" functions called in-process, the way an importer calls them.

mod fmu_states;
pub(crate) mod harness;
mod life_cycle;
mod stepping;
mod values;
