//! A small, safe importer for FMI 3.0 Co-Simulation FMUs, the counterpart of the crate's
//! FMI 2.0 one: the same unpacking ([`Fmu3::unpack`]), a [`Library3`] that `dlopen`s the
//! binary under `binaries/<platform tuple>/` (or drives this process's own functions,
//! [`Library3::in_process`]), and an [`Instance3`] whose wrappers return the FMU's raw status.
//!
//! ```no_run
//! use fmi_import::fmi3::Fmu3;
//!
//! # fn main() -> Result<(), fmi_import::Error> {
//! let fmu = Fmu3::unpack("model.fmu")?;
//! let md = fmu.model_description();
//! let library = fmu.load()?;
//! let resources = fmu.resource_path();
//! let instance = library.instantiate_co_simulation(
//!     "m1",
//!     &md.instantiation_token,
//!     Some(&resources),
//!     false,
//! )?;
//! instance.enter_initialization_mode(None, 0.0, None).check("fmi3EnterInitializationMode")?;
//! instance.exit_initialization_mode().check("fmi3ExitInitializationMode")?;
//! let (vr, _) = md.vr("y").expect("model has an output y");
//! let mut y = [0.0];
//! for step in 0..10 {
//!     instance.do_step(step as f64 * 0.1, 0.1, true).status.check("fmi3DoStep")?;
//!     instance.get_float64(&[vr], &mut y).check("fmi3GetFloat64")?;
//! }
//! # Ok(())
//! # }
//! ```

/// The FMI 3.0 C types and signatures, shared with the exporter.
pub use fmi_sys::fmi3 as ffi;

mod instance;
mod library;
mod model_description;

pub use instance::{status3, DoStep, FmuState3, Instance3};
pub use library::{Fmu3, Library3, PLATFORM3};
pub use model_description::{ModelDescription3, VarType3, Variable3};
