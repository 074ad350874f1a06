//! The FMI 2.0 Co-Simulation export layer, generic over [`model::FmuModel`].

pub mod model;
pub mod variables;
