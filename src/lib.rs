//! rehab-fmu: the multi-mode adaptive controller of Liang et al. (2024) for a lower-limb
//! rehabilitation robot, and the 2-DOF leg it is validated against, exported as FMI 2.0
//! Co-Simulation FMUs.
//!
//! | module | what it holds |
//! | --- | --- |
//! | [`dynamics`] | M, C, G, J of the leg (Eq 55), shared by controller and plant |
//! | [`trajectory`] | the desired trajectory (Eq 56) |
//! | [`controller`] | the paper's controller, one file per idea (Eq 3–25) |
//! | [`plant`] | the leg, the virtual patient, scenario files |
//! | [`sim`] | the closed loop in one process |
//! | [`report`] | mode timeline, per-cycle table, CSV |
//! | [`fmi`] | the FMI 2.0 Co-Simulation export layer |
//! | [`models`] | the exported models and the registry `fmi2Instantiate` searches by GUID |

pub mod controller;
pub mod dynamics;
pub mod fmi;
pub mod models;
pub mod plant;
pub mod report;
pub mod sim;
pub mod trajectory;
