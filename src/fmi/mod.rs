//! The FMI 2.0 Co-Simulation export layer, generic over [`model::FmuModel`].
//!
//! modelDescription.xml ([`model_description`]), the GUID ([`guid`]), a table check
//! ([`check_variables`]) and documentation/index.html ([`documentation_html`]) are all written
//! from the same variable table the code uses.

pub mod describe;
mod documentation;
mod hash;
pub mod model;
pub mod variables;

pub use describe::{check_variables, documentation_html, guid, model_description};
