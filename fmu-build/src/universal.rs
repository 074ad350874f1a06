//! A universal (fat) Mach-O: the x86_64 and arm64 dylibs in one file, for FMI 2.0's `darwin64`
//! folder, which an Intel Mac and an Apple-silicon Mac both load from.
//!
//! The format is Apple's `<mach-o/fat.h>`: a big-endian header (`FAT_MAGIC`, the number of
//! slices), one `fat_arch` per slice (CPU type and subtype, offset, size, alignment as a power
//! of two), then each slice unchanged at its aligned offset. Unchanged matters: the arm64
//! slice's ad-hoc code signature covers its own bytes, which stay as zig signed them. `lipo`
//! writes the same layout; this needs no Apple tool and gives the same bytes every time.

const FAT_MAGIC: u32 = 0xcafe_babe;
/// 16 KiB, the page size of arm64 macOS (and a multiple of x86_64's 4 KiB): each slice can be
/// mapped straight from the file.
const ALIGN_LOG2: u32 = 14;
/// `MH_MAGIC_64`, as a little-endian 64-bit Mach-O starts.
const MH_MAGIC_64: u32 = 0xfeed_facf;

/// The CPU type and subtype of a thin 64-bit little-endian Mach-O.
fn cpu(slice: &[u8]) -> Result<(u32, u32), String> {
    let word = |at: usize| {
        slice
            .get(at..at + 4)
            .map(|b| u32::from_le_bytes([b[0], b[1], b[2], b[3]]))
    };
    match (word(0), word(4), word(8)) {
        (Some(MH_MAGIC_64), Some(cputype), Some(subtype)) => Ok((cputype, subtype)),
        _ => Err("not a thin 64-bit little-endian Mach-O".into()),
    }
}

/// The universal binary of `slices`, in the order given.
pub fn fat(slices: &[&[u8]]) -> Result<Vec<u8>, String> {
    let align = 1usize << ALIGN_LOG2;
    let header_len = 8 + 20 * slices.len();
    let mut out = Vec::new();
    out.extend_from_slice(&FAT_MAGIC.to_be_bytes());
    out.extend_from_slice(&(slices.len() as u32).to_be_bytes());
    let mut offset = header_len.next_multiple_of(align);
    let mut placed = Vec::new();
    for (i, slice) in slices.iter().enumerate() {
        let (cputype, subtype) = cpu(slice).map_err(|e| format!("slice {i}: {e}"))?;
        let too_big = |_| format!("slice {i} does not fit a 32-bit fat header");
        out.extend_from_slice(&cputype.to_be_bytes());
        out.extend_from_slice(&subtype.to_be_bytes());
        out.extend_from_slice(&u32::try_from(offset).map_err(too_big)?.to_be_bytes());
        out.extend_from_slice(&u32::try_from(slice.len()).map_err(too_big)?.to_be_bytes());
        out.extend_from_slice(&ALIGN_LOG2.to_be_bytes());
        placed.push(offset);
        offset = (offset + slice.len()).next_multiple_of(align);
    }
    for (slice, at) in slices.iter().zip(placed) {
        out.resize(at, 0);
        out.extend_from_slice(slice);
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn thin(cputype: u32, subtype: u32, len: usize) -> Vec<u8> {
        let mut v = vec![0xab; len];
        v[0..4].copy_from_slice(&MH_MAGIC_64.to_le_bytes());
        v[4..8].copy_from_slice(&cputype.to_le_bytes());
        v[8..12].copy_from_slice(&subtype.to_le_bytes());
        v
    }

    fn be(bytes: &[u8], at: usize) -> u32 {
        u32::from_be_bytes(bytes[at..at + 4].try_into().unwrap())
    }

    #[test]
    fn each_slice_is_kept_whole_at_an_aligned_offset_named_by_its_header() {
        let x86 = thin(0x0100_0007, 3, 20_000);
        let arm = thin(0x0100_000c, 0, 5_000);
        let fat = fat(&[&x86, &arm]).unwrap();
        assert_eq!(be(&fat, 0), FAT_MAGIC);
        assert_eq!(be(&fat, 4), 2);
        for (i, (slice, cputype)) in [(&x86, 0x0100_0007), (&arm, 0x0100_000c)]
            .into_iter()
            .enumerate()
        {
            let arch = 8 + 20 * i;
            assert_eq!(be(&fat, arch), cputype);
            let (offset, size) = (be(&fat, arch + 8) as usize, be(&fat, arch + 12) as usize);
            assert_eq!(offset % (1 << ALIGN_LOG2), 0);
            assert_eq!(size, slice.len());
            assert_eq!(&fat[offset..offset + size], &slice[..]);
            assert_eq!(be(&fat, arch + 16), ALIGN_LOG2);
        }
        assert_eq!(
            be(&fat, 16),
            16384,
            "the first slice after the header's page"
        );
        assert_eq!(
            be(&fat, 8 + 20 + 8),
            49152,
            "the second after the first's 20,000 bytes (16,384 + 20,000), rounded up to 16 KiB"
        );
    }

    #[test]
    fn a_slice_that_is_not_a_thin_mach_o_is_refused() {
        let err = fat(&[b"\x7fELF................"]).unwrap_err();
        assert!(err.contains("slice 0"), "{err}");
    }
}
