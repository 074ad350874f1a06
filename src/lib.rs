//! rehab-fmu: the multi-mode adaptive controller of Liang et al. (2024) for a lower-limb
//! rehabilitation robot, and the 2-DOF leg it is validated against, exported as FMI 2.0 and
//! FMI 3.0 Co-Simulation FMUs.
//!
//! | module | what it holds |
//! | --- | --- |
//! | [`dynamics`] | M, C, G, J of the leg (Eq 55), shared by controller and plant |
//! | [`trajectory`] | the desired trajectory (Eq 56) |
//! | [`controller`] | the paper's controller, one file per idea (Eq 3–25) |
//! | [`plant`] | the leg, the virtual patient, scenario files |
//! | [`param_spec`] | the declaration of one parameter, for the controller and the leg |
//! | [`range`] | the ranges parameters are declared with |
//! | [`sim`] | the closed loop in one process |
//! | [`report`] | mode timeline, per-cycle table, CSV |
//! | [`models`] | the exported models (their variable tables) and the registry both versions' instantiation functions search by GUID |
//!
//! The FMI 2.0 and FMI 3.0 Co-Simulation APIs themselves are the generic `fmi-export` crate's,
//! exported here for the models of [`models::REGISTRY`].

pub mod controller;
pub mod dynamics;
pub mod models;
pub mod param_spec;
pub mod plant;
pub mod range;
pub mod report;
pub mod sim;
pub mod trajectory;

// One binary serves both FMI versions: the fmi2* and fmi3* names do not clash, an importer
// resolves only its own version's, and one build per platform serves both archives.
fmi_export::export_fmi2!(models::REGISTRY);
fmi_export::export_fmi3!(models::REGISTRY);
