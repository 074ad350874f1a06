//! Unpacking an `.fmu` archive.

use std::fs;
use std::io;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::Arc;
use std::time::{SystemTime, UNIX_EPOCH};

use crate::error::io_error;
use crate::loaded::{FunctionTable, Loaded, SharedLibrary};
use crate::{Error, Library, ModelDescription};

/// This build's row of the platforms the FMUs ship for (fmi-sys's one list of them).
const HOST: &fmi_sys::platform::Platform = match fmi_sys::platform::host() {
    Some(p) => p,
    None => panic!("fmi-import is built for a platform that fmi_sys::platform does not list"),
};

/// The FMI 2.0 platform directory under `binaries/` for this build (`linux64`, `win64`,
/// `darwin64`, …; aarch64 Linux, which FMI 2.0 names no folder for, looks in `aarch64-linux`,
/// the FMI 3.0 name).
pub const PLATFORM: &str = match HOST.fmi2 {
    Some(folder) => folder,
    None => HOST.fmi3,
};

/// The shared-library suffix on this platform (both FMI versions use the same).
pub const LIBRARY_EXTENSION: &str = HOST.os.library_extension();

/// The FMI 3.0 platform tuple of this build, the directory under `binaries/`.
pub const PLATFORM3: &str = HOST.fmi3;

/// A directory that is removed, with everything in it, on drop.
#[derive(Debug)]
pub(crate) struct TempDir {
    pub(crate) path: PathBuf,
}

impl TempDir {
    fn new(prefix: &str) -> Result<TempDir, Error> {
        static COUNTER: AtomicU64 = AtomicU64::new(0);
        let base = std::env::temp_dir();
        loop {
            let nanos = SystemTime::now()
                .duration_since(UNIX_EPOCH)
                .map_or(0, |d| d.subsec_nanos());
            let path = base.join(format!(
                "{prefix}-{}-{}-{nanos:08x}",
                std::process::id(),
                COUNTER.fetch_add(1, Ordering::Relaxed)
            ));
            // create_dir, unlike create_dir_all, fails on an existing
            // directory, so two unpackers never share one.
            match fs::create_dir(&path) {
                Ok(()) => return Ok(TempDir { path }),
                Err(e) if e.kind() == io::ErrorKind::AlreadyExists => continue,
                Err(e) => {
                    return Err(io_error(format!("creating {}", path.display()))(e));
                }
            }
        }
    }
}

impl Drop for TempDir {
    fn drop(&mut self) {
        // Nothing useful can be done about a failure here; the OS cleans the
        // temp directory eventually.
        let _ = fs::remove_dir_all(&self.path);
    }
}

/// An FMU unpacked into a fresh temporary directory, removed when it and every library and
/// instance loaded from it are gone: the core of both versions' archives ([`Fmu`] for
/// FMI 2.0, [`crate::fmi3::Fmu3`] for FMI 3.0, each this over its version's description),
/// which add their version's resources and loading.
///
/// Each unpack is a separate copy of the binary, which the dynamic loader maps
/// separately: two unpacks of one FMU do not share its global variables,
/// whereas two [`Library`]s loaded from the same file do.
#[derive(Debug)]
pub struct Unpacked<D> {
    dir: Arc<TempDir>,
    model_description: D,
    binary: PathBuf,
}

impl<D> Unpacked<D> {
    /// Unzips `path`, parses its `modelDescription.xml` with `parse` and works out where its
    /// binary for this platform should be: `binaries/<folder>/<modelIdentifier>.<ext>`.
    ///
    /// Entries whose names are absolute or contain `..` are refused rather than skipped:
    /// such an archive is broken or hostile. A missing binary is only reported when it is
    /// loaded, so a source-only FMU can still be inspected.
    pub(crate) fn unpack_with(
        path: &Path,
        parse: fn(&str) -> Result<D, Error>,
        folder: &str,
        model_identifier: fn(&D) -> &str,
    ) -> Result<Unpacked<D>, Error> {
        let (dir, xml) = unpack_archive(path)?;
        let model_description = parse(&xml)?;
        let binary = dir.path.join("binaries").join(folder).join(format!(
            "{}.{LIBRARY_EXTENSION}",
            model_identifier(&model_description)
        ));
        Ok(Unpacked {
            dir: Arc::new(dir),
            model_description,
            binary,
        })
    }

    /// The parsed `modelDescription.xml`.
    pub fn model_description(&self) -> &D {
        &self.model_description
    }

    /// Where the archive was unpacked.
    pub fn dir(&self) -> &Path {
        &self.dir.path
    }

    /// `binaries/<platform>/<modelIdentifier>.<ext>` inside [`Unpacked::dir`]; it may not
    /// exist.
    pub fn binary_path(&self) -> &Path {
        &self.binary
    }

    /// Loads the binary with one version's table. The library keeps the unpacked files
    /// alive, so the resources stay readable even if the archive is dropped first.
    pub(crate) fn load_table<F: FunctionTable>(&self) -> Result<SharedLibrary<F>, Error> {
        Loaded::unpacked(&self.binary, &self.dir).map(SharedLibrary::new)
    }
}

/// An FMI 2.0 FMU, unpacked.
pub type Fmu = Unpacked<ModelDescription>;

impl Fmu {
    /// Unzips `path`, parses its FMI 2.0 `modelDescription.xml` and works out where its
    /// binary for this platform should be (under `binaries/`[`PLATFORM`]); see
    /// [`Unpacked`] for what is refused.
    pub fn unpack(path: impl AsRef<Path>) -> Result<Fmu, Error> {
        Unpacked::unpack_with(path.as_ref(), ModelDescription::parse, PLATFORM, |md| {
            md.model_identifier.as_str()
        })
    }

    /// The `resources` directory inside [`Fmu::dir`]; it may not exist.
    pub fn resources_dir(&self) -> PathBuf {
        self.dir().join("resources")
    }

    /// The `file://` URI of [`Fmu::resources_dir`], as `fmi2Instantiate`
    /// expects it.
    pub fn resource_uri(&self) -> String {
        file_uri(&self.resources_dir())
    }

    /// Loads the binary. The library keeps the unpacked files alive, so the
    /// resources stay readable even if this `Fmu` is dropped first.
    pub fn load(&self) -> Result<Library, Error> {
        self.load_table()
    }
}

/// Unzips `path` into a fresh temporary directory and reads its `modelDescription.xml`; shared
/// by the FMI 2.0 [`Fmu`] and the FMI 3.0 [`crate::fmi3::Fmu3`].
pub(crate) fn unpack_archive(path: &Path) -> Result<(TempDir, String), Error> {
    let file = fs::File::open(path).map_err(io_error(format!("opening {}", path.display())))?;
    let mut archive = zip::ZipArchive::new(io::BufReader::new(file))?;
    let dir = TempDir::new("fmi-import")?;
    extract(&mut archive, &dir.path)?;
    let md_path = dir.path.join("modelDescription.xml");
    let xml = fs::read_to_string(&md_path).map_err(io_error(format!(
        "reading modelDescription.xml of {}",
        path.display()
    )))?;
    Ok((dir, xml))
}

/// Whether a zip entry name stays inside the extraction directory.
///
/// Checked on the raw name rather than with the zip crate's own sanitising,
/// because a suspicious name should fail the unpack, not be rewritten.
pub(crate) fn is_safe_entry_name(name: &str) -> bool {
    if name.is_empty() || name.contains('\0') || name.starts_with(['/', '\\']) {
        return false;
    }
    // "C:foo" and "C:\foo" are absolute or drive-relative on Windows.
    let bytes = name.as_bytes();
    if bytes.len() >= 2 && bytes[1] == b':' && bytes[0].is_ascii_alphabetic() {
        return false;
    }
    name.split(['/', '\\']).all(|part| part != "..")
}

fn extract<R: io::Read + io::Seek>(
    archive: &mut zip::ZipArchive<R>,
    dest: &Path,
) -> Result<(), Error> {
    for index in 0..archive.len() {
        let mut entry = archive.by_index(index)?;
        let name = entry.name().to_owned();
        if !is_safe_entry_name(&name) {
            return Err(Error::UnsafeZipEntry(name));
        }
        let relative: PathBuf = name
            .split(['/', '\\'])
            .filter(|part| !part.is_empty() && *part != ".")
            .collect();
        let target = dest.join(&relative);
        if entry.is_dir() {
            fs::create_dir_all(&target)
                .map_err(io_error(format!("creating {}", target.display())))?;
            continue;
        }
        if let Some(parent) = target.parent() {
            fs::create_dir_all(parent)
                .map_err(io_error(format!("creating {}", parent.display())))?;
        }
        // create_new: an archive listing one name twice is refused instead of
        // silently keeping the last copy.
        let mut out = fs::OpenOptions::new()
            .write(true)
            .create_new(true)
            .open(&target)
            .map_err(io_error(format!("creating {}", target.display())))?;
        io::copy(&mut entry, &mut out).map_err(io_error(format!(
            "extracting {name} to {}",
            target.display()
        )))?;
    }
    Ok(())
}

/// A `file://` URI for an absolute path, percent-encoding what RFC 3986
/// does not allow in a path segment.
pub(crate) fn file_uri(path: &Path) -> String {
    let mut uri = String::from("file://");
    // Windows: C:\dir → /C:/dir (RFC 8089's file:///C:/dir); a path that is not Unicode is
    // not one Windows programs name.
    #[cfg(windows)]
    let text = format!("/{}", path.to_string_lossy().replace('\\', "/"));
    #[cfg(windows)]
    let bytes = text.as_bytes();
    #[cfg(unix)]
    let bytes = std::os::unix::ffi::OsStrExt::as_bytes(path.as_os_str());
    for &byte in bytes {
        let keep = byte.is_ascii_alphanumeric() || b"/-._~!$&'()*+,;=:@".contains(&byte);
        if keep {
            uri.push(byte as char);
        } else {
            uri.push_str(&format!("%{byte:02X}"));
        }
    }
    uri
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn entry_names() {
        for ok in [
            "modelDescription.xml",
            "binaries/linux64/m.so",
            "resources/",
            "./resources/a..b.txt",
            "documentation/index.html",
        ] {
            assert!(is_safe_entry_name(ok), "{ok} should be accepted");
        }
        for bad in [
            "",
            "/etc/passwd",
            "\\windows\\x",
            "../up.txt",
            "resources/../../up.txt",
            "resources\\..\\up.txt",
            "..",
            "C:/x",
            "c:x",
            "a\0b",
        ] {
            assert!(!is_safe_entry_name(bad), "{bad:?} should be refused");
        }
    }

    #[test]
    fn uri_encoding() {
        assert_eq!(
            file_uri(Path::new("/tmp/a b/ü%/res")),
            "file:///tmp/a%20b/%C3%BC%25/res"
        );
    }

    #[test]
    fn temp_dirs_are_fresh_and_removed() {
        let a = TempDir::new("fmi-import-test").unwrap();
        let b = TempDir::new("fmi-import-test").unwrap();
        assert_ne!(a.path, b.path);
        fs::write(a.path.join("f"), b"x").unwrap();
        let path = a.path.clone();
        drop(a);
        assert!(!path.exists());
    }
}
