//! A small, safe importer for FMI 2.0 Co-Simulation FMUs, and for FMI 3.0 ones in [`fmi3`].
//!
//! ```no_run
//! use fmi_import::{Fmu, Status};
//!
//! # fn main() -> Result<(), fmi_import::Error> {
//! let fmu = Fmu::unpack("model.fmu")?;
//! let md = fmu.model_description();
//! let library = fmu.load()?;
//! let instance = library.instantiate("m1", &md.guid, Some(&fmu.resource_uri()), false)?;
//! instance.setup_experiment(None, 0.0, None).check("fmi2SetupExperiment")?;
//! instance.enter_initialization_mode().check("fmi2EnterInitializationMode")?;
//! instance.exit_initialization_mode().check("fmi2ExitInitializationMode")?;
//! let (vr, _) = md.vr("y").expect("model has an output y");
//! let mut y = [0.0];
//! for step in 0..10 {
//!     assert_eq!(instance.do_step(step as f64 * 0.1, 0.1, true), Status::Ok);
//!     instance.get_real(&[vr], &mut y).check("fmi2GetReal")?;
//! }
//! # Ok(())
//! # }
//! ```
//!
//! The safe wrappers return the FMU's raw [`Status`] for every call, errors
//! included; [`Status::check`] turns it into a `Result` where that is more
//! convenient. For deliberately invalid calls, [`Instance::functions`] and
//! [`Instance::component`] give the raw function table and component.
//!
//! [`CoSimFmu`] and [`CoSimInstance`] are the one face both versions wear for a master of
//! fixed steps, so that a master is written once for FMI 2.0 and FMI 3.0; [`Description`] is
//! the one view of both versions' model descriptions (names, causality, variability, type,
//! value reference, start), and [`AnyFmu`] unpacks an archive of either version.
//!
//! Every message the FMU logs is recorded per instance
//! ([`Instance::log_lines`]); setting the environment variable named by
//! [`ECHO_ENV_VAR`] also echoes them to stderr.

mod cosim;
mod description;
mod dynlib;
mod error;
pub mod fmi3;
/// The FMI 2.0 C types and signatures, shared with the exporter.
pub use fmi_sys::fmi2 as ffi;
mod fmu;
mod fmu_state;
mod instance;
mod library;
mod loaded;
mod logging;
mod model_description;
mod status;

pub use cosim::{Calls, CoSimFmu, CoSimInstance, Kind};
pub use description::{archive_fmi_version, AnyFmu, Description, ValueType, VariableView};
pub use error::Error;
pub use fmu::{Fmu, Unpacked, LIBRARY_EXTENSION, PLATFORM};
pub use fmu_state::{FmuStateCalls, State};
pub use instance::{FmuState, Instance};
pub use library::Library;
pub use loaded::{FunctionTable, SharedLibrary};
pub use logging::{LogLine, LogSink, ECHO_ENV_VAR};
pub use model_description::{
    Causality, DefaultExperiment, Initial, ModelDescription, ScalarVariable, VarType, Variability,
};
pub use status::{Status, StatusKind};
