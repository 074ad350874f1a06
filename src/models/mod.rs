//! The models this crate exports as FMUs, and the registry `fmi2Instantiate` searches by GUID.

pub mod controller;
pub mod leg;
mod table;
pub mod terminals;

use fmi_export::{entry, ModelEntry};

/// The product that generates these FMUs: their `generationTool`, and part of their GUIDs (the
/// export layer is generic and takes the name from here).
pub(crate) const GENERATION_TOOL: &str = "rehab-fmu";

/// Every model the shared library serves, by the identifier that names its FMU.
pub static REGISTRY: &[ModelEntry] = &[
    entry::<controller::RehabController>(),
    entry::<leg::Leg2Dof>(),
];

/// The registry entry of the model whose FMU is `identifier`.
pub fn find(identifier: &str) -> Option<&'static ModelEntry> {
    REGISTRY.iter().find(|m| m.identifier() == identifier)
}
