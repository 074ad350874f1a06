//! Both FMUs through the packaged shared library, loaded with `dlopen` as an importer loads
//! it (see `common::reliability`): the calling-sequence matrix, bad input, FMU states, the
//! supervisor, threads, trajectory tables and random call sequences. One test binary, so that
//! the crate is linked once for all of them and their tests run side by side; the resident-set
//! measurements (`tests/reliability_memory.rs`) keep a process of their own.

#[path = "../common/mod.rs"]
mod common;

mod calls;
mod fuzz;
mod input;
mod state;
mod supervisor;
mod threads;
mod trajectory;
