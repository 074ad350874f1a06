//! Loading an FMU's shared library and resolving the FMI 2.0 functions.

use std::ffi::{c_void, CStr};
use std::path::PathBuf;

use crate::ffi::Functions;
use crate::loaded::{c_str_to_string, FunctionTable, SharedLibrary};
use crate::{Error, Instance};

/// A loaded FMU binary with every FMI 2.0 Co-Simulation function resolved
/// ([`SharedLibrary::open`], [`SharedLibrary::in_process`]; a library missing any function is
/// refused with [`Error::MissingSymbols`] listing all that are missing).
pub type Library = SharedLibrary<Functions>;

impl FunctionTable for Functions {
    unsafe fn resolve(
        lookup: &mut dyn FnMut(&CStr) -> *mut c_void,
    ) -> Result<Functions, Vec<&'static str>> {
        // SAFETY: forwarded contract.
        unsafe { Functions::resolve(lookup) }
    }

    fn missing(path: PathBuf, symbols: Vec<&'static str>) -> Error {
        Error::MissingSymbols { path, symbols }
    }
}

impl Library {
    /// `fmi2GetVersion()`, or `None` if the FMU returns NULL.
    pub fn version(&self) -> Option<String> {
        // SAFETY: fmi2GetVersion takes no arguments and returns NULL or a
        // static NUL-terminated string.
        unsafe { c_str_to_string((self.functions().get_version)()) }
    }

    /// `fmi2GetTypesPlatform()`, or `None` if the FMU returns NULL.
    pub fn types_platform(&self) -> Option<String> {
        // SAFETY: as for version().
        unsafe { c_str_to_string((self.functions().get_types_platform)()) }
    }

    /// Calls `fmi2Instantiate` for Co-Simulation with `visible = false`.
    ///
    /// `resource_uri` is the `file://` URI of the FMU's `resources` directory
    /// (see [`crate::Fmu::resource_uri`]); `None` passes NULL. On failure the
    /// error carries whatever the FMU logged while refusing.
    pub fn instantiate(
        &self,
        instance_name: &str,
        guid: &str,
        resource_uri: Option<&str>,
        logging_on: bool,
    ) -> Result<Instance, Error> {
        Instance::new(
            self.clone(),
            instance_name,
            guid,
            resource_uri,
            logging_on,
            None,
        )
    }

    /// [`Library::instantiate`] with the caller's own callbacks: the FMU logs to their logger
    /// (the instance's own record stays empty) and allocates through their functions. For a
    /// caller that must see exactly what the FMU does, such as a logger that allocates nothing.
    ///
    /// # Safety
    ///
    /// Every pointer in `callbacks` must be valid, with the FMI 2.0 signature of its field,
    /// for as long as the instance lives; so must `component_environment` for the logger.
    pub unsafe fn instantiate_with_callbacks(
        &self,
        instance_name: &str,
        guid: &str,
        resource_uri: Option<&str>,
        logging_on: bool,
        callbacks: crate::ffi::fmi2CallbackFunctions,
    ) -> Result<Instance, Error> {
        Instance::new(
            self.clone(),
            instance_name,
            guid,
            resource_uri,
            logging_on,
            Some(callbacks),
        )
    }
}
