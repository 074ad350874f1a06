//! The operating system's loader: `dlopen`/`dlsym`/`dlclose` on Unix, `LoadLibraryW`/
//! `GetProcAddress`/`FreeLibrary` on Windows, behind one small interface, so that the FMI 2.0
//! and FMI 3.0 libraries load the same way on every platform the FMUs ship for.

use std::ffi::{c_void, CStr};
use std::path::{Path, PathBuf};

/// A loaded library's handle (never NULL).
pub(crate) type Handle = *mut c_void;

/// A bare file name is searched for on the loader's path; a caller naming a file means the
/// file, so it is given a directory.
fn as_given(path: &Path) -> PathBuf {
    if path.components().count() == 1 && !path.is_absolute() {
        Path::new(".").join(path)
    } else {
        path.to_path_buf()
    }
}

#[cfg(unix)]
mod os {
    use super::Handle;
    use std::ffi::{c_void, CStr, CString};
    use std::os::unix::ffi::OsStrExt;
    use std::path::Path;

    /// The thread's pending `dlerror()` message, if any.
    fn dlerror_message() -> Option<String> {
        // SAFETY: dlerror returns NULL or a NUL-terminated string that stays valid until the
        // next dl* call on this thread; it is copied at once.
        unsafe {
            let message = libc::dlerror();
            (!message.is_null()).then(|| CStr::from_ptr(message).to_string_lossy().into_owned())
        }
    }

    pub(super) fn open(path: &Path) -> Result<Handle, String> {
        let c_path = CString::new(path.as_os_str().as_bytes())
            .map_err(|_| "the path contains a NUL byte".to_string())?;
        // Clear a stale message so the one read after a failure is ours.
        dlerror_message();
        // SAFETY: c_path is NUL-terminated. Loading runs the library's initialisers; trusting
        // them is the documented premise of the libraries. RTLD_LOCAL keeps one FMU's symbols
        // from satisfying another's.
        let handle = unsafe { libc::dlopen(c_path.as_ptr(), libc::RTLD_NOW | libc::RTLD_LOCAL) };
        if handle.is_null() {
            Err(dlerror_message().unwrap_or_else(|| "dlopen failed".into()))
        } else {
            Ok(handle)
        }
    }

    /// # Safety
    /// `handle` is live.
    pub(super) unsafe fn symbol(handle: Handle, name: &CStr) -> *mut c_void {
        // SAFETY: a live handle (the caller's promise) and a NUL-terminated name.
        unsafe { libc::dlsym(handle, name.as_ptr()) }
    }

    /// # Safety
    /// `handle` is live and used no more.
    pub(super) unsafe fn close(handle: Handle) {
        // SAFETY: the caller's promise.
        unsafe {
            libc::dlclose(handle);
        }
    }
}

#[cfg(windows)]
mod os {
    use super::Handle;
    use std::ffi::{c_char, c_void, CStr};
    use std::os::windows::ffi::OsStrExt;
    use std::path::Path;

    #[link(name = "kernel32")]
    extern "system" {
        fn LoadLibraryW(name: *const u16) -> Handle;
        fn GetProcAddress(module: Handle, name: *const c_char) -> *mut c_void;
        fn FreeLibrary(module: Handle) -> i32;
    }

    pub(super) fn open(path: &Path) -> Result<Handle, String> {
        let wide: Vec<u16> = path.as_os_str().encode_wide().chain([0]).collect();
        if wide[..wide.len() - 1].contains(&0) {
            return Err("the path contains a NUL character".into());
        }
        // SAFETY: a NUL-terminated UTF-16 path. Loading runs the library's initialisers, as on
        // Unix. A path with a directory loads that file (and its dependencies from its folder
        // and the system's).
        let handle = unsafe { LoadLibraryW(wide.as_ptr()) };
        if handle.is_null() {
            Err(format!(
                "LoadLibraryW failed: {}",
                std::io::Error::last_os_error()
            ))
        } else {
            Ok(handle)
        }
    }

    /// # Safety
    /// `handle` is live.
    pub(super) unsafe fn symbol(handle: Handle, name: &CStr) -> *mut c_void {
        // SAFETY: a live module handle (the caller's promise) and a NUL-terminated name.
        unsafe { GetProcAddress(handle, name.as_ptr()) }
    }

    /// # Safety
    /// `handle` is live and used no more.
    pub(super) unsafe fn close(handle: Handle) {
        // SAFETY: the caller's promise.
        unsafe {
            FreeLibrary(handle);
        }
    }
}

/// Loads the library at `path` (a bare file name is taken as one in the current directory);
/// returns the path as loaded and the handle, or the loader's message.
pub(crate) fn open(path: &Path) -> Result<(PathBuf, Handle), (PathBuf, String)> {
    let path = as_given(path);
    match os::open(&path) {
        Ok(handle) => Ok((path, handle)),
        Err(message) => Err((path, message)),
    }
}

/// The address of the exported `name`, or NULL.
///
/// # Safety
/// `handle` came from [`open`] and has not been closed.
pub(crate) unsafe fn symbol(handle: Handle, name: &CStr) -> *mut c_void {
    // SAFETY: the caller's promise.
    unsafe { os::symbol(handle, name) }
}

/// Unloads the library.
///
/// # Safety
/// `handle` came from [`open`], and nothing resolved from it is used afterwards.
pub(crate) unsafe fn close(handle: Handle) {
    // SAFETY: the caller's promise.
    unsafe { os::close(handle) }
}
