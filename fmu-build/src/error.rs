//! What can stop a build, with the facts (paths, programs, exit statuses) a caller can match
//! on; `main` prints it after "fmu-build: ".

use fmi_export::describe::DescribeError;
use std::fmt;
use std::path::{Path, PathBuf};
use std::process::ExitStatus;

#[derive(Debug)]
pub enum BuildError {
    /// Reading, writing or creating `path` failed.
    Io {
        path: PathBuf,
        source: std::io::Error,
    },
    /// The program could not be started at all.
    Run {
        program: PathBuf,
        source: std::io::Error,
    },
    /// A tool ran and failed: `what` (a command or a script) and its exit status.
    Tool { what: String, status: ExitStatus },
    /// A file a step should have made is not there.
    Missing { path: PathBuf },
    /// A model's description cannot be written (the error names the model).
    Model(DescribeError),
    /// Writing an archive failed (`entry`: the file being added, if any).
    Zip {
        entry: Option<String>,
        source: zip::result::ZipError,
    },
    /// Anything else: a bad argument, an FMU that answers an error in a run, … said in words.
    Other(String),
}

impl BuildError {
    /// An I/O failure on `path`.
    pub fn io(path: &Path) -> impl FnOnce(std::io::Error) -> BuildError + '_ {
        move |source| BuildError::Io {
            path: path.to_path_buf(),
            source,
        }
    }

    /// `program` could not be started.
    pub fn run(program: &Path) -> impl FnOnce(std::io::Error) -> BuildError + '_ {
        move |source| BuildError::Run {
            program: program.to_path_buf(),
            source,
        }
    }
}

impl fmt::Display for BuildError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            BuildError::Io { path, source } => write!(f, "{}: {source}", path.display()),
            BuildError::Run { program, source } => {
                write!(f, "cannot run {}: {source}", program.display())
            }
            BuildError::Tool { what, status } => write!(f, "{what} failed ({status})"),
            BuildError::Missing { path } => write!(f, "{} was not built", path.display()),
            BuildError::Model(source) => write!(f, "{source}"),
            BuildError::Zip {
                entry: Some(name),
                source,
            } => write!(f, "zip {name}: {source}"),
            BuildError::Zip {
                entry: None,
                source,
            } => write!(f, "zip: {source}"),
            BuildError::Other(message) => f.write_str(message),
        }
    }
}

impl std::error::Error for BuildError {
    fn source(&self) -> Option<&(dyn std::error::Error + 'static)> {
        match self {
            BuildError::Io { source, .. } | BuildError::Run { source, .. } => Some(source),
            BuildError::Model(source) => Some(source),
            BuildError::Zip { source, .. } => Some(source),
            _ => None,
        }
    }
}

impl From<String> for BuildError {
    fn from(message: String) -> BuildError {
        BuildError::Other(message)
    }
}

impl From<&str> for BuildError {
    fn from(message: &str) -> BuildError {
        BuildError::Other(message.to_string())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_messages_are_the_ones_main_prints() {
        let missing = Path::new("/nonexistent/fmu-build/x");
        let e = std::fs::read(missing)
            .map_err(BuildError::io(missing))
            .unwrap_err();
        assert!(
            matches!(&e, BuildError::Io { path, .. } if path == missing),
            "{e}"
        );
        assert!(
            e.to_string().starts_with("/nonexistent/fmu-build/x: "),
            "{e}"
        );
        let e = std::process::Command::new(missing)
            .status()
            .map_err(BuildError::run(missing))
            .unwrap_err();
        assert!(matches!(&e, BuildError::Run { program, .. } if program == missing));
        assert!(e
            .to_string()
            .starts_with("cannot run /nonexistent/fmu-build/x: "));
        let e = BuildError::from("--stop needs a value");
        assert!(matches!(&e, BuildError::Other(m) if m == "--stop needs a value"));
    }
}
