//! The models this crate exports as FMUs, and the registry `fmi2Instantiate` searches by GUID.

pub mod controller;
pub mod leg;
mod table;
pub mod terminals;

use fmi_export::{entry, ModelEntry};

/// Every model the shared library serves, by the identifier that names its FMU.
pub static REGISTRY: &[ModelEntry] = &[
    entry::<controller::RehabController>(),
    entry::<leg::Leg2Dof>(),
];

/// The registry entry of the model whose FMU is `identifier`.
pub fn find(identifier: &str) -> Option<&'static ModelEntry> {
    REGISTRY.iter().find(|m| m.identifier() == identifier)
}
