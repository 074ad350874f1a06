//! The one error type of the crate.

use std::ffi::NulError;
use std::fmt;
use std::io;
use std::path::PathBuf;

use crate::{LogLine, Status};

/// Everything that can go wrong while unpacking, loading or driving an FMU.
#[derive(Debug)]
#[non_exhaustive]
pub enum Error {
    /// A file-system operation failed; `context` says which one and on what.
    Io {
        /// What was being done, with the path involved.
        context: String,
        /// The underlying error.
        source: io::Error,
    },
    /// The FMU is not a readable zip archive.
    Zip(zip::result::ZipError),
    /// A zip entry would land outside the extraction directory (absolute
    /// path, `..` component, drive letter or NUL byte).
    UnsafeZipEntry(String),
    /// `modelDescription.xml` is malformed or violates FMI 2.0 (or FMI 3.0, for
    /// [`crate::fmi3::Fmu3`]).
    ModelDescription(String),
    /// The two FMUs cannot be coupled or set up as asked (a missing contract variable, a
    /// refused parameter, an initialization that failed).
    Coupling(String),
    /// The FMU has no binary for this platform.
    MissingBinary(PathBuf),
    /// `dlopen` refused the library.
    Load {
        /// The library that was being opened.
        path: PathBuf,
        /// `dlerror()`'s explanation.
        message: String,
    },
    /// The library lacks FMI 2.0 functions; every missing name is listed.
    MissingSymbols {
        /// The library that was opened.
        path: PathBuf,
        /// The C names of the functions that were not found.
        symbols: Vec<&'static str>,
    },
    /// `fmi2Instantiate` returned NULL.
    Instantiate {
        /// The instance name that was asked for.
        instance_name: String,
        /// What the FMU logged before giving up; usually the reason.
        log: Vec<LogLine>,
    },
    /// The library lacks FMI 3.0 functions; every missing name is listed.
    MissingFmi3Symbols {
        /// The library that was opened.
        path: PathBuf,
        /// The C names of the functions that were not found.
        symbols: Vec<&'static str>,
    },
    /// `fmi3InstantiateCoSimulation` returned NULL.
    Instantiate3 {
        /// The instance name that was asked for.
        instance_name: String,
        /// What the FMU logged before giving up; usually the reason.
        log: Vec<LogLine>,
    },
    /// A string handed to the FMU contained a NUL byte.
    Nul(NulError),
    /// An FMI call answered something other than `fmi2OK` or `fmi2Warning`.
    Status {
        /// The C name of the function.
        function: &'static str,
        /// What it answered.
        status: Status,
    },
}

impl fmt::Display for Error {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Error::Io { context, source } => write!(f, "{context}: {source}"),
            Error::Zip(e) => write!(f, "cannot read FMU archive: {e}"),
            Error::UnsafeZipEntry(name) => {
                write!(f, "FMU archive entry {name:?} points outside the archive")
            }
            Error::ModelDescription(msg) => write!(f, "invalid modelDescription.xml: {msg}"),
            Error::Coupling(msg) => write!(f, "{msg}"),
            Error::MissingBinary(path) => {
                write!(f, "FMU has no binary for this platform: {}", path.display())
            }
            Error::Load { path, message } => {
                write!(f, "cannot load {}: {message}", path.display())
            }
            Error::MissingSymbols { path, symbols } => write!(
                f,
                "{} lacks FMI 2.0 functions: {}",
                path.display(),
                symbols.join(", ")
            ),
            Error::Instantiate { instance_name, log } => {
                write!(f, "fmi2Instantiate failed for {instance_name:?}")?;
                if let Some(last) = log.last() {
                    write!(f, " (last log message: {})", last.message)?;
                }
                Ok(())
            }
            Error::MissingFmi3Symbols { path, symbols } => write!(
                f,
                "{} lacks FMI 3.0 functions: {}",
                path.display(),
                symbols.join(", ")
            ),
            Error::Instantiate3 { instance_name, log } => {
                write!(
                    f,
                    "fmi3InstantiateCoSimulation failed for {instance_name:?}"
                )?;
                if let Some(last) = log.last() {
                    write!(f, " (last log message: {})", last.message)?;
                }
                Ok(())
            }
            Error::Nul(e) => write!(f, "string passed to the FMU contains NUL: {e}"),
            // An FMI 3.0 function answered an fmi3Status: named as such.
            Error::Status { function, status } if function.starts_with("fmi3") => {
                match status.shared() {
                    Some(status) => write!(f, "{function} returned fmi3{}", status.name()),
                    None => write!(
                        f,
                        "{function} returned invalid fmi3Status {}",
                        status.to_raw()
                    ),
                }
            }
            Error::Status { function, status } => write!(f, "{function} returned {status}"),
        }
    }
}

impl std::error::Error for Error {
    fn source(&self) -> Option<&(dyn std::error::Error + 'static)> {
        match self {
            Error::Io { source, .. } => Some(source),
            Error::Zip(e) => Some(e),
            Error::Nul(e) => Some(e),
            _ => None,
        }
    }
}

impl From<zip::result::ZipError> for Error {
    fn from(e: zip::result::ZipError) -> Self {
        Error::Zip(e)
    }
}

impl From<NulError> for Error {
    fn from(e: NulError) -> Self {
        Error::Nul(e)
    }
}

/// Wraps an I/O error with what was being attempted.
pub(crate) fn io_error(context: impl Into<String>) -> impl FnOnce(io::Error) -> Error {
    let context = context.into();
    move |source| Error::Io { context, source }
}
