//! The models this crate exports as FMUs, and the registry `fmi2Instantiate` searches by GUID.

pub mod controller;
pub mod leg;
mod table;
pub mod terminals;

use crate::fmi::ModelEntry;

/// Every model the shared library serves. Each entry is `crate::fmi::entry::<Model>()`.
pub fn registry() -> &'static [ModelEntry] {
    static REGISTRY: &[ModelEntry] = &[
        crate::fmi::entry::<controller::RehabController>(),
        crate::fmi::entry::<leg::Leg2Dof>(),
    ];
    REGISTRY
}
