//! Loading an FMU's shared library and resolving the FMI 2.0 functions.

use std::ffi::{c_void, CStr};
use std::path::{Path, PathBuf};
use std::sync::Arc;

use crate::ffi::Functions;
use crate::loaded::{c_str_to_string, FunctionTable, Loaded};
use crate::{Error, Instance};

/// A loaded FMU binary with every FMI 2.0 Co-Simulation function resolved.
///
/// Cloning is cheap and shares the one `dlopen` handle; the library is
/// closed when the last clone and the last [`Instance`] made from it are gone.
///
/// Loading runs the library's initialisers, and every later call trusts it
/// to implement the FMI 2.0 C API as specified: only load FMUs you trust.
#[derive(Clone, Debug)]
pub struct Library {
    inner: Arc<Loaded<Functions>>,
}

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
    /// Loads a shared library directly (no FMU archive) and resolves every
    /// FMI 2.0 common and Co-Simulation function by name.
    ///
    /// A library missing any of them is refused with
    /// [`Error::MissingSymbols`] listing all that are missing.
    pub fn open(path: impl AsRef<Path>) -> Result<Library, Error> {
        Loaded::open(path.as_ref(), None).map(Library::new)
    }

    /// The FMI functions of this very process, driven like a loaded library:
    /// the same wrappers, logger and records, with nothing to `dlopen`. For
    /// an exporter testing its own functions in-process (its function table,
    /// for example what `fmi_export::export_fmi2!` builds), where a test must
    /// see the process's own allocations or cannot load a packaged binary.
    ///
    /// # Safety
    ///
    /// Every pointer in `functions` must be a function of this process with
    /// the FMI 2.0 signature of its field, and must implement the FMI 2.0 C
    /// API as [`Library`] assumes of any FMU.
    pub unsafe fn in_process(functions: Functions) -> Library {
        Library::new(Loaded::in_process(functions))
    }

    pub(crate) fn new(loaded: Loaded<Functions>) -> Library {
        Library {
            inner: Arc::new(loaded),
        }
    }

    /// The file that was loaded.
    pub fn path(&self) -> &Path {
        self.inner.path()
    }

    /// The raw function table, for calls the safe API does not offer
    /// (deliberately wrong arguments, NULL pointers, …).
    pub fn functions(&self) -> &Functions {
        self.inner.functions()
    }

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
