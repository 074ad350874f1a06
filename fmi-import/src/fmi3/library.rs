//! An FMI 3.0 archive and its shared library, with the FMI 3.0 functions resolved.

use std::ffi::{c_void, CStr};
use std::path::{Path, PathBuf};

use super::ffi::{fmi3InstanceEnvironment, fmi3LogMessageCallback, Functions};
use super::{Instance3, ModelDescription3};
use crate::fmu::Unpacked;
use crate::loaded::{c_str_to_string, FunctionTable, SharedLibrary};
use crate::Error;

pub use crate::fmu::PLATFORM3;

/// An FMI 3.0 FMU unpacked (the same unpacking as [`crate::Fmu`]).
pub type Fmu3 = Unpacked<ModelDescription3>;

impl Fmu3 {
    /// Unzips `path`, parses its FMI 3.0 `modelDescription.xml` and works out where its
    /// binary for this platform should be: `binaries/<platform tuple>/<modelIdentifier>.so`.
    pub fn unpack(path: impl AsRef<Path>) -> Result<Fmu3, Error> {
        Unpacked::unpack_with(path.as_ref(), ModelDescription3::parse, PLATFORM3, |md| {
            md.model_identifier.as_str()
        })
    }

    /// The `resources` directory inside [`Unpacked::dir`], as FMI 3.0 passes it: a native
    /// path ending with a separator. It may not exist.
    pub fn resource_path(&self) -> PathBuf {
        let mut path = self.dir().join("resources").into_os_string();
        path.push("/");
        PathBuf::from(path)
    }

    /// Loads the binary; the library keeps the unpacked files alive.
    pub fn load(&self) -> Result<Library3, Error> {
        self.load_table()
    }
}

/// A loaded FMI 3.0 binary with every function of the FMI 3.0 header resolved
/// ([`SharedLibrary::open`], [`SharedLibrary::in_process`]; a library missing any is refused
/// with [`Error::MissingFmi3Symbols`]).
pub type Library3 = SharedLibrary<Functions>;

impl FunctionTable for Functions {
    unsafe fn resolve(
        lookup: &mut dyn FnMut(&CStr) -> *mut c_void,
    ) -> Result<Functions, Vec<&'static str>> {
        // SAFETY: forwarded contract.
        unsafe { Functions::resolve(lookup) }
    }

    fn missing(path: PathBuf, symbols: Vec<&'static str>) -> Error {
        Error::MissingFmi3Symbols { path, symbols }
    }
}

impl Library3 {
    /// `fmi3GetVersion()`, or `None` if the FMU returns NULL.
    pub fn version(&self) -> Option<String> {
        // SAFETY: no arguments; NULL or a static NUL-terminated string.
        unsafe { c_str_to_string((self.functions().get_version)()) }
    }

    /// `fmi3InstantiateCoSimulation` with `visible`, `eventModeUsed` and
    /// `earlyReturnAllowed` false, no required intermediate variables, and a logger that
    /// records every message in the instance ([`Instance3::log_lines`]).
    ///
    /// `resource_path` is the FMU's resources directory ([`Fmu3::resource_path`]); `None`
    /// passes NULL. On failure the error carries what the FMU logged while refusing.
    pub fn instantiate_co_simulation(
        &self,
        instance_name: &str,
        instantiation_token: &str,
        resource_path: Option<&Path>,
        logging_on: bool,
    ) -> Result<Instance3, Error> {
        Instance3::new(
            self.clone(),
            instance_name,
            instantiation_token,
            resource_path,
            logging_on,
            None,
        )
    }

    /// [`Library3::instantiate_co_simulation`] with the caller's own logger and environment
    /// (the instance's own record stays empty): for a caller that must see exactly what the
    /// FMU does, such as a logger that allocates nothing.
    ///
    /// # Safety
    ///
    /// `log_message` must be safe to call with `instance_environment` for as long as the
    /// instance lives.
    pub unsafe fn instantiate_co_simulation_with_logger(
        &self,
        instance_name: &str,
        instantiation_token: &str,
        resource_path: Option<&Path>,
        logging_on: bool,
        instance_environment: fmi3InstanceEnvironment,
        log_message: fmi3LogMessageCallback,
    ) -> Result<Instance3, Error> {
        Instance3::new(
            self.clone(),
            instance_name,
            instantiation_token,
            resource_path,
            logging_on,
            Some((instance_environment, log_message)),
        )
    }
}
