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

/// `bytes` as the archives hold them: a Windows DLL without its link time. zig's linker stamps
/// the COFF header's `TimeDateStamp` with the time it linked (and takes no option to stop:
/// `--no-insert-timestamp` is refused), so every fresh build would give new bytes; Windows reads
/// the field for nothing a DLL loaded by name needs. The PE checksum, which would cover it, is
/// 0 (not computed) in these DLLs, and must stay so.
pub fn reproducible(p: &Platform, mut bytes: Vec<u8>) -> Result<Vec<u8>, String> {
    if p.os != fmi_sys::platform::Os::Windows {
        return Ok(bytes);
    }
    let word = |b: &[u8], at: usize| {
        b.get(at..at + 4)
            .map(|w| u32::from_le_bytes([w[0], w[1], w[2], w[3]]))
    };
    let pe = word(&bytes, 0x3c).ok_or("not a PE: no e_lfanew")? as usize;
    if bytes.get(pe..pe + 4) != Some(b"PE\0\0") {
        return Err("not a PE: no signature".into());
    }
    // the optional header follows the 20-byte COFF header; its CheckSum is at offset 64 in
    // both PE32 and PE32+
    if word(&bytes, pe + 24 + 64) != Some(0) {
        return Err("the PE has a checksum, which a changed TimeDateStamp would break".into());
    }
    bytes[pe + 8..pe + 12].copy_from_slice(&0u32.to_le_bytes());
    Ok(bytes)
}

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

#[cfg(test)]
mod tests {
    use super::*;
    use fmi_sys::platform::PLATFORMS;

    fn pe(stamp: u32, checksum: u32) -> Vec<u8> {
        let mut b = vec![0u8; 0x200];
        b[0x3c..0x40].copy_from_slice(&0x80u32.to_le_bytes());
        b[0x80..0x84].copy_from_slice(b"PE\0\0");
        b[0x88..0x8c].copy_from_slice(&stamp.to_le_bytes());
        b[0x80 + 24 + 64..0x80 + 24 + 68].copy_from_slice(&checksum.to_le_bytes());
        b
    }

    #[test]
    fn a_dll_loses_its_link_time_and_nothing_else() {
        let windows = PLATFORMS
            .iter()
            .find(|p| p.fmi3 == "x86_64-windows")
            .unwrap();
        let before = pe(0x6b25_3a0a, 0);
        let after = reproducible(windows, before.clone()).unwrap();
        assert_eq!(&after[0x88..0x8c], &[0, 0, 0, 0]);
        let changed = before.iter().zip(&after).filter(|(a, b)| a != b).count();
        assert_eq!(changed, 4);
        assert!(
            reproducible(windows, pe(1, 0x1234)).is_err(),
            "a checksummed PE"
        );
        assert!(reproducible(windows, b"MZ".to_vec()).is_err());
        let linux = PLATFORMS.iter().find(|p| p.fmi3 == "x86_64-linux").unwrap();
        assert_eq!(reproducible(linux, pe(7, 0)).unwrap(), pe(7, 0));
    }
}
