//! The built libraries, placed under each FMI version's folder names: FMI 3.0 one folder per
//! platform, FMI 2.0 one per folder of `fmi_sys::platform::fmi2_folders` (the two macOS
//! libraries joined into one universal binary for `darwin64`; aarch64 Linux, which FMI 2.0
//! names no folder for, only in the FMI 3.0 archive).

use crate::error::BuildError;
use crate::universal;
use fmi_sys::platform::{self, Platform};

/// One binary of an archive: `binaries/<folder>/<identifier>.<extension>`.
#[derive(Debug, Clone, PartialEq)]
pub struct Binary {
    pub folder: &'static str,
    pub extension: &'static str,
    pub bytes: Vec<u8>,
}

/// The library of each platform built, read into memory.
pub type Built = Vec<(&'static Platform, Vec<u8>)>;

/// The FMI 3.0 archive's binaries.
pub fn fmi3(built: &Built) -> Vec<Binary> {
    built
        .iter()
        .map(|(p, bytes)| Binary {
            folder: p.fmi3,
            extension: p.os.library_extension(),
            bytes: bytes.clone(),
        })
        .collect()
}

/// The FMI 2.0 archive's binaries. A folder is written only when every platform it serves
/// was built (with `FMU_PLATFORMS=host` only the host's is).
pub fn fmi2(built: &Built) -> Result<Vec<Binary>, BuildError> {
    let mut out = Vec::new();
    for (folder, members) in platform::fmi2_folders() {
        let slices: Option<Vec<&[u8]>> = members
            .iter()
            .map(|m| {
                built
                    .iter()
                    .find(|(p, _)| p == m)
                    .map(|(_, b)| b.as_slice())
            })
            .collect();
        let Some(slices) = slices else { continue };
        let bytes = match slices.as_slice() {
            [one] => one.to_vec(),
            many => universal::fat(many).map_err(|e| {
                BuildError::Other(format!("the universal binary for {folder}: {e}"))
            })?,
        };
        out.push(Binary {
            folder,
            extension: members[0].os.library_extension(),
            bytes,
        });
    }
    Ok(out)
}
