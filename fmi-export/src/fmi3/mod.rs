//! The FMI 3.0 Co-Simulation layer: the same models, variable tables, value checks, FMU-state
//! bytes, logging categories and GUID (as `instantiationToken`) as the FMI 2.0 layer, behind
//! the FMI 3.0 C API and state machine.
//!
//! * the C types of the standard's headers, re-exported from `fmi-sys` (this module's
//!   `fmi3*` items, [`Functions`], [`FUNCTION_NAMES`]);
//! * [`export_fmi3!`](crate::export_fmi3) and the bodies of the functions it exports
//!   ([`functions`]);
//! * modelDescription.xml for FMI 3.0 ([`model_description`]).
//!
//! A binary exports one version: the product crate invokes either `export_fmi2!` or
//! `export_fmi3!`.

pub use fmi_sys::fmi3::*;

mod describe;
mod export;
pub mod functions;
mod instance;
mod snapshots;
mod state;
mod values;

#[cfg(test)]
mod tests;

pub use describe::model_description;
pub(crate) use instance::{AnyInstance, Instance};
