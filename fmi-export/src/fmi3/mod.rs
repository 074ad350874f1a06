//! The FMI 3.0 Co-Simulation layer: the same models, variable tables, value checks, FMU-state
//! bytes, logging categories and GUID (as `instantiationToken`) as the FMI 2.0 layer, behind
//! the FMI 3.0 C API and state machine.
//!
//! * the C types of the standard's headers, re-exported from `fmi-sys` (this module's
//!   `fmi3*` items, [`Functions`], [`FUNCTION_NAMES`]);
//! * [`export_fmi3!`](crate::export_fmi3) and the bodies of the functions it exports
//!   ([`functions`]), both from `fmi-sys`'s one list of the FMI 3.0 functions;
//! * modelDescription.xml for FMI 3.0 ([`model_description`]).
//!
//! One binary exports both versions: the product crate invokes `export_fmi2!` and
//! `export_fmi3!` once each, and the two sets of C names do not overlap.

pub use fmi_sys::fmi3::*;

mod describe;
pub mod functions;
mod instance;
mod state_machine;
mod values;

#[cfg(test)]
pub(crate) mod tests;

pub use describe::model_description;
pub(crate) use instance::{AnyInstance, Instance};

/// `fmi3Status` as this face answers: the shared [`Status`](crate::status::Status), whose C
/// values are FMI 3.0's ([`raw`](crate::status::Status::raw)).
pub type Fmi3Status = crate::status::Status;
