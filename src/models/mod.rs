//! The models this crate exports as FMUs, and the registry `fmi2Instantiate` searches by GUID.

use crate::fmi::ModelEntry;

/// Every model the shared library serves. Each entry is `crate::fmi::entry::<Model>()`.
pub fn registry() -> &'static [ModelEntry] {
    static REGISTRY: &[ModelEntry] = &[
        // RehabController and Leg2Dof are registered here
    ];
    REGISTRY
}
