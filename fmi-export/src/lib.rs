//! The FMI 2.0 and FMI 3.0 Co-Simulation export layer, generic over [`model::FmuModel`]. It
//! knows nothing of the models it exports.
//!
//! A model adapter implements [`model::FmuModel`] (its variable table and life-cycle hooks);
//! the product crate lists its models with [`entry`] in a `static` slice and invokes
//! [`export_fmi2!`] and [`export_fmi3!`] with it once each. The layer then provides:
//!
//! * the exported C API ([`export_fmi2!`], bodies in [`functions`]), dispatching to the model
//!   whose GUID the importer passes to `fmi2Instantiate` — one shared library serves every
//!   listed model; the symbols and their bodies are expanded from `fmi-sys`'s one list per
//!   version, a row per C function (name, arguments), each body chosen by the C name (the
//!   core call, or "not supported" with the reason the state machine's table gives);
//! * one version-neutral core (`instance_core.rs`, `machine.rs`, `fmu_state_api.rs`): the
//!   instance over a version's state machine, its life cycle and step, value checks, logging
//!   and FMU states; it speaks neither version (a call ends in one [`status::Status`], which
//!   each version maps to its own C status), and each version is a thin face on it;
//! * modelDescription.xml ([`model_description`]), the GUID ([`guid`]), a table check
//!   ([`check_variables`]) and documentation/index.html ([`documentation_html`]), all from the
//!   same variable table the code uses;
//! * `terminalsAndIcons/` ([`terminals`]): terminals over the table's variables and the icons;
//! * the same models as FMI 3.0 Co-Simulation FMUs ([`fmi3`], [`export_fmi3!`]): the FMI 3.0
//!   state machine and C API over the same tables, values, FMU-state bytes and logging, and
//!   the FMI 3.0 modelDescription.xml.

mod assign;
mod boundary;
pub mod describe;
mod documentation;
mod export;
pub mod fmi3;
mod fmu_state_api;
mod fmu_state_bytes;
pub mod functions;
mod guid;
mod hash;
mod instance;
mod instance_core;
mod instantiate;
mod log;
mod machine;
pub mod model;
mod png;
mod registry;
mod state_machine;
pub mod status;
mod table_check;
pub mod terminals;
mod time;
pub mod types;
mod uri;
mod values;
pub mod variables;
mod xml;

#[cfg(test)]
mod tests;

/// The function tables of the exported functions, for `export_fmi2!` and `export_fmi3!`.
#[doc(hidden)]
pub use boundary::ToC as __ToC;
/// The FMI 2.0 C types, shared with importers.
pub use fmi_sys::fmi2;
#[doc(hidden)]
pub use fmi_sys::{fmi2_api as __fmi2_api, fmi2_table, fmi3_api as __fmi3_api, fmi3_table};

pub use describe::{check_variables, documentation_html, guid, model_description};
pub use registry::{entry, ModelEntry};
