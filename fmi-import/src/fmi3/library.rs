//! An FMI 3.0 archive and its shared library, with the FMI 3.0 functions resolved.

use std::ffi::{c_void, CStr};
use std::path::{Path, PathBuf};
use std::sync::Arc;

use super::ffi::{fmi3InstanceEnvironment, fmi3LogMessageCallback, Functions};
use super::{Instance3, ModelDescription3};
use crate::fmu::{unpack_archive, TempDir};
use crate::loaded::{c_str_to_string, FunctionTable, Loaded};
use crate::{Error, LIBRARY_EXTENSION};

pub use crate::fmu::PLATFORM3;

/// An FMI 3.0 FMU unpacked into a fresh temporary directory (the same unpacking as
/// [`crate::Fmu`]), removed when the `Fmu3` and every [`Library3`] and [`Instance3`] loaded
/// from it are gone.
#[derive(Debug)]
pub struct Fmu3 {
    dir: Arc<TempDir>,
    model_description: ModelDescription3,
    binary: PathBuf,
}

impl Fmu3 {
    /// Unzips `path`, parses its FMI 3.0 `modelDescription.xml` and works out where its
    /// binary for this platform should be: `binaries/<platform tuple>/<modelIdentifier>.so`.
    pub fn unpack(path: impl AsRef<Path>) -> Result<Fmu3, Error> {
        let (dir, xml) = unpack_archive(path.as_ref())?;
        let model_description = ModelDescription3::parse(&xml)?;
        let binary = dir.path.join("binaries").join(PLATFORM3).join(format!(
            "{}.{LIBRARY_EXTENSION}",
            model_description.model_identifier
        ));
        Ok(Fmu3 {
            dir: Arc::new(dir),
            model_description,
            binary,
        })
    }

    /// The parsed `modelDescription.xml`.
    pub fn model_description(&self) -> &ModelDescription3 {
        &self.model_description
    }

    /// Where the archive was unpacked.
    pub fn dir(&self) -> &Path {
        &self.dir.path
    }

    /// `binaries/<platform tuple>/<modelIdentifier>.<ext>` inside [`Fmu3::dir`]; it may not
    /// exist.
    pub fn binary_path(&self) -> &Path {
        &self.binary
    }

    /// The `resources` directory inside [`Fmu3::dir`], as FMI 3.0 passes it: a native path
    /// ending with a separator. It may not exist.
    pub fn resource_path(&self) -> PathBuf {
        let mut path = self.dir.path.join("resources").into_os_string();
        path.push("/");
        PathBuf::from(path)
    }

    /// Loads the binary; the library keeps the unpacked files alive.
    pub fn load(&self) -> Result<Library3, Error> {
        Loaded::unpacked(&self.binary, &self.dir).map(Library3::new)
    }
}

/// A loaded FMI 3.0 binary with every function of the FMI 3.0 header resolved.
///
/// Cloning shares the one `dlopen` handle, closed when the last clone and the last
/// [`Instance3`] are gone. As with [`crate::Library`], loading runs the library's
/// initialisers and every call trusts it to implement the C API: only load FMUs you trust.
#[derive(Clone, Debug)]
pub struct Library3 {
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
        Error::MissingFmi3Symbols { path, symbols }
    }
}

impl Library3 {
    /// Loads a shared library directly (no archive) and resolves every FMI 3.0 function by
    /// name; a library missing any is refused with [`Error::MissingFmi3Symbols`].
    pub fn open(path: impl AsRef<Path>) -> Result<Library3, Error> {
        Loaded::open(path.as_ref(), None).map(Library3::new)
    }

    /// The FMI 3.0 functions of this very process (for example the table
    /// `fmi_export::export_fmi3!` builds, `fmi3_functions()`), driven like a loaded library.
    ///
    /// # Safety
    ///
    /// Every pointer in `functions` must be a function of this process with the FMI 3.0
    /// signature of its field, implementing the FMI 3.0 C API.
    pub unsafe fn in_process(functions: Functions) -> Library3 {
        Library3::new(Loaded::in_process(functions))
    }

    fn new(loaded: Loaded<Functions>) -> Library3 {
        Library3 {
            inner: Arc::new(loaded),
        }
    }

    /// The file that was loaded.
    pub fn path(&self) -> &Path {
        self.inner.path()
    }

    /// The raw function table, for calls the safe API does not offer.
    pub fn functions(&self) -> &Functions {
        self.inner.functions()
    }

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
