//! The plant the controller is validated against: the leg of Eq 55 and a virtual patient
//! driven by a scenario file.

pub mod joints;
pub mod leg;
pub mod patient;
pub mod scenario;
pub mod sensor;
