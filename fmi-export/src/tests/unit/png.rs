//! Unit tests of `png.rs`, kept out of the production file; a child module of it
//! (`#[path]`), so they reach its private items.

use super::*;

#[test]
fn checksums_match_their_standard_check_values() {
    // the check values of CRC-32 and Adler-32 for "123456789"
    assert_eq!(crc32(&[b"1234", b"56789"]), 0xcbf4_3926);
    assert_eq!(adler32(b"123456789"), 0x091e_01de);
}

#[test]
fn a_large_image_is_split_into_stored_blocks() {
    let z = zlib_stored(&vec![7u8; 70_000]);
    // header, two blocks (5 bytes each plus data), checksum
    assert_eq!(z.len(), 2 + 5 + 65_535 + 5 + 4_465 + 4);
    assert_eq!(z[2], 0, "the first block is not the last");
    assert_eq!(z[2 + 5 + 65_535], 1, "the second block is the last");
}
