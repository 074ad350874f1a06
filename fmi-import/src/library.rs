//! Loading an FMU's shared library and resolving the FMI 2.0 functions.

use std::ffi::{c_void, CStr};
use std::path::{Path, PathBuf};
use std::sync::Arc;

use crate::dynlib;
use crate::ffi::Functions;
use crate::fmu::TempDir;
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
    inner: Arc<Inner>,
}

#[derive(Debug)]
struct Inner {
    /// NULL for the functions of this very process ([`Library::in_process`]).
    handle: *mut c_void,
    functions: Functions,
    path: PathBuf,
    /// Keeps an unpacked FMU's files (its resources in particular) on disk
    /// while instances may still read them.
    _unpacked: Option<Arc<TempDir>>,
}

// SAFETY: the handle is only passed to dynlib::close, once, on drop, and loader
// handles are not tied to a thread; the function pointers are plain code
// addresses. The FMI functions that take no instance (version, platform) are
// stateless, and everything instance-bound goes through `Instance`, which is
// not Sync.
unsafe impl Send for Inner {}
// SAFETY: see Send; a shared `&Inner` only reads immutable fields.
unsafe impl Sync for Inner {}

impl Drop for Inner {
    fn drop(&mut self) {
        if self.handle.is_null() {
            return;
        }
        // SAFETY: the handle came from a successful open and no instance
        // remains (each holds a clone of the Arc that owns this).
        unsafe { dynlib::close(self.handle) };
    }
}

impl Library {
    /// Loads a shared library directly (no FMU archive) and resolves every
    /// FMI 2.0 common and Co-Simulation function by name.
    ///
    /// A library missing any of them is refused with
    /// [`Error::MissingSymbols`] listing all that are missing.
    pub fn open(path: impl AsRef<Path>) -> Result<Library, Error> {
        Self::open_inner(path.as_ref(), None)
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
        Library {
            inner: Arc::new(Inner {
                handle: std::ptr::null_mut(),
                functions,
                path: PathBuf::from("<this process>"),
                _unpacked: None,
            }),
        }
    }

    pub(crate) fn open_inner(
        path: &Path,
        unpacked: Option<Arc<TempDir>>,
    ) -> Result<Library, Error> {
        if path.as_os_str().is_empty() {
            // dlopen("") would hand back the running program itself.
            return Err(Error::Load {
                path: path.to_path_buf(),
                message: "empty path".into(),
            });
        }
        let (path, handle) =
            dynlib::open(path).map_err(|(path, message)| Error::Load { path, message })?;
        let lookup = |name: &CStr| {
            // SAFETY: handle is live (closed only below or on drop).
            unsafe { dynlib::symbol(handle, name) }
        };
        // SAFETY: the names are the FMI 2.0 function names and the types their
        // FMI 2.0 signatures; a library exporting a symbol of that name with
        // another signature is not an FMU, which this type assumes it is. The
        // addresses stay valid until the library is closed, which only Inner's
        // drop does.
        match unsafe { Functions::resolve(lookup) } {
            Ok(functions) => Ok(Library {
                inner: Arc::new(Inner {
                    handle,
                    functions,
                    path,
                    _unpacked: unpacked,
                }),
            }),
            Err(symbols) => {
                // SAFETY: the handle came from open above and nothing else holds it.
                unsafe { dynlib::close(handle) };
                Err(Error::MissingSymbols { path, symbols })
            }
        }
    }

    /// The file that was loaded.
    pub fn path(&self) -> &Path {
        &self.inner.path
    }

    /// The raw function table, for calls the safe API does not offer
    /// (deliberately wrong arguments, NULL pointers, …).
    pub fn functions(&self) -> &Functions {
        &self.inner.functions
    }

    /// `fmi2GetVersion()`, or `None` if the FMU returns NULL.
    pub fn version(&self) -> Option<String> {
        // SAFETY: fmi2GetVersion takes no arguments and returns NULL or a
        // static NUL-terminated string.
        unsafe { c_str_to_string((self.inner.functions.get_version)()) }
    }

    /// `fmi2GetTypesPlatform()`, or `None` if the FMU returns NULL.
    pub fn types_platform(&self) -> Option<String> {
        // SAFETY: as for version().
        unsafe { c_str_to_string((self.inner.functions.get_types_platform)()) }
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

/// Copies a C string the FMU owns.
///
/// # Safety
///
/// `ptr` is NULL or points to a NUL-terminated string.
pub(crate) unsafe fn c_str_to_string(ptr: *const std::ffi::c_char) -> Option<String> {
    if ptr.is_null() {
        None
    } else {
        // SAFETY: non-null and NUL-terminated by this function's contract.
        Some(
            unsafe { CStr::from_ptr(ptr) }
                .to_string_lossy()
                .into_owned(),
        )
    }
}
