//! The in-process closed loop (`rehab_fmu::sim`): the paper's behaviour and the README's
//! figures, other sample rates, trajectory tables, the way out of a stop, and the controller
//! on legs and loops that are not its own. One test binary, so that the crate is linked once
//! for all of them and the long runs (`any_leg`, `slow_loops`) run side by side with the rest.

#[path = "../common/mod.rs"]
mod common;

mod any_leg;
mod paper_behaviour;
mod readme_claims;
mod recovery;
mod sampling;
mod slow_loops;
mod trajectory_table;
