//! A shared library loaded with one FMI version's function table resolved: the core of both
//! faces ([`crate::Library`], [`crate::fmi3::Library3`], each a [`SharedLibrary`] of its
//! version's table), so that opening, refusing a library that lacks functions, driving this
//! process's own table, sharing the handle and the one close on drop are written once.

use std::ffi::{c_void, CStr};
use std::path::{Path, PathBuf};
use std::sync::Arc;

use crate::dynlib;
use crate::fmu::TempDir;
use crate::Error;

/// One FMI version's function table, as a [`SharedLibrary`] resolves it: implemented for
/// the FMI 2.0 and the FMI 3.0 tables of `fmi-sys`.
pub trait FunctionTable: Sized {
    /// The version's `Functions::resolve`.
    ///
    /// # Safety
    ///
    /// As for `Functions::resolve`: every non-null address `lookup` returns is a function
    /// with the signature of the name it was asked for, valid while the table is used.
    unsafe fn resolve(
        lookup: &mut dyn FnMut(&CStr) -> *mut c_void,
    ) -> Result<Self, Vec<&'static str>>;

    /// The version's error for a library at `path` that lacks `symbols`.
    fn missing(path: PathBuf, symbols: Vec<&'static str>) -> Error;
}

#[derive(Debug)]
pub(crate) struct Loaded<F> {
    /// NULL for the functions of this very process ([`Loaded::in_process`]).
    handle: *mut c_void,
    functions: F,
    path: PathBuf,
    /// Keeps an unpacked FMU's files (its resources in particular) on disk
    /// while instances may still read them.
    _unpacked: Option<Arc<TempDir>>,
}

// SAFETY: the handle is only passed to dynlib::close, once, on drop, and loader handles are
// not tied to a thread; the function pointers are plain code addresses. The FMI functions
// that take no instance (version, platform) are stateless, and everything instance-bound goes
// through the faces' instances, which are not Sync.
unsafe impl<F: Send> Send for Loaded<F> {}
// SAFETY: see Send; a shared `&Loaded` only reads immutable fields.
unsafe impl<F: Sync> Sync for Loaded<F> {}

impl<F> Drop for Loaded<F> {
    fn drop(&mut self) {
        if self.handle.is_null() {
            return;
        }
        // SAFETY: the handle came from a successful open and no instance remains (each holds
        // a clone of the Arc that owns this).
        unsafe { dynlib::close(self.handle) };
    }
}

impl<F: FunctionTable> Loaded<F> {
    /// The functions of this very process: nothing to open or close.
    pub(crate) fn in_process(functions: F) -> Loaded<F> {
        Loaded {
            handle: std::ptr::null_mut(),
            functions,
            path: PathBuf::from("<this process>"),
            _unpacked: None,
        }
    }

    /// Opens `path` and resolves every function of the version by name; a library missing
    /// any is closed again and refused with the version's error listing all it lacks.
    pub(crate) fn open(path: &Path, unpacked: Option<Arc<TempDir>>) -> Result<Loaded<F>, Error> {
        if path.as_os_str().is_empty() {
            // dlopen("") would hand back the running program itself.
            return Err(Error::Load {
                path: path.to_path_buf(),
                message: "empty path".into(),
            });
        }
        let (path, handle) =
            dynlib::open(path).map_err(|(path, message)| Error::Load { path, message })?;
        let mut lookup = |name: &CStr| {
            // SAFETY: handle is live (closed only below or on drop).
            unsafe { dynlib::symbol(handle, name) }
        };
        // SAFETY: the names are the version's function names and the types their signatures;
        // a library exporting a symbol of that name with another signature is not an FMU,
        // which the faces assume it is. The addresses stay valid until the library is
        // closed, which only the drop above does.
        match unsafe { F::resolve(&mut lookup) } {
            Ok(functions) => Ok(Loaded {
                handle,
                functions,
                path,
                _unpacked: unpacked,
            }),
            Err(symbols) => {
                // SAFETY: the handle came from open above and nothing else holds it.
                unsafe { dynlib::close(handle) };
                Err(F::missing(path, symbols))
            }
        }
    }

    /// Loads the binary of an FMU unpacked into `dir`, which the library keeps alive, so the
    /// resources stay readable even if the unpacked FMU is dropped first.
    pub(crate) fn unpacked(binary: &Path, dir: &Arc<TempDir>) -> Result<Loaded<F>, Error> {
        if !binary.is_file() {
            return Err(Error::MissingBinary(binary.to_path_buf()));
        }
        Loaded::open(binary, Some(Arc::clone(dir)))
    }
}

impl<F> Loaded<F> {
    /// The file that was loaded.
    pub(crate) fn path(&self) -> &Path {
        &self.path
    }

    pub(crate) fn functions(&self) -> &F {
        &self.functions
    }
}

/// A loaded FMU binary with one FMI version's functions resolved: [`crate::Library`] (FMI 2.0)
/// and [`crate::fmi3::Library3`] (FMI 3.0) are this over their version's table, and each adds
/// its version's calls.
///
/// Cloning is cheap and shares the one `dlopen` handle; the library is closed when the last
/// clone and the last instance made from it are gone.
///
/// Loading runs the library's initialisers, and every later call trusts it to implement its
/// version's C API as specified: only load FMUs you trust.
#[derive(Debug)]
pub struct SharedLibrary<F> {
    inner: Arc<Loaded<F>>,
}

impl<F> Clone for SharedLibrary<F> {
    fn clone(&self) -> Self {
        SharedLibrary {
            inner: Arc::clone(&self.inner),
        }
    }
}

impl<F: FunctionTable> SharedLibrary<F> {
    /// Loads a shared library directly (no FMU archive) and resolves every function of the
    /// version by name; a library missing any of them is refused with the version's error
    /// ([`Error::MissingSymbols`], [`Error::MissingFmi3Symbols`]) listing all that are missing.
    pub fn open(path: impl AsRef<Path>) -> Result<SharedLibrary<F>, Error> {
        Loaded::open(path.as_ref(), None).map(SharedLibrary::new)
    }

    /// The FMI functions of this very process, driven like a loaded library: the same
    /// wrappers, logger and records, with nothing to `dlopen`. For an exporter testing its
    /// own functions in-process (for example the tables `fmi_export::export_fmi2!` and
    /// `export_fmi3!` build), where a test must see the process's own allocations or cannot
    /// load a packaged binary.
    ///
    /// # Safety
    ///
    /// Every pointer in `functions` must be a function of this process with the signature of
    /// its field, and must implement the version's C API as a loaded library is assumed to.
    pub unsafe fn in_process(functions: F) -> SharedLibrary<F> {
        SharedLibrary::new(Loaded::in_process(functions))
    }
}

impl<F> SharedLibrary<F> {
    pub(crate) fn new(loaded: Loaded<F>) -> SharedLibrary<F> {
        SharedLibrary {
            inner: Arc::new(loaded),
        }
    }

    /// The file that was loaded.
    pub fn path(&self) -> &Path {
        self.inner.path()
    }

    /// The raw function table, for calls the safe API does not offer (deliberately wrong
    /// arguments, NULL pointers, …).
    pub fn functions(&self) -> &F {
        self.inner.functions()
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

/// The check every array call of both versions makes before it calls the FMU: one value per
/// value reference.
#[track_caller]
pub(crate) fn same_length(what: &str, vrs: usize, values: usize) {
    assert_eq!(
        vrs, values,
        "{what}: {vrs} value references but {values} values"
    );
}
