//! Unit tests of `hash.rs`, kept out of the production file; a child module of it
//! (`#[path]`), so they reach its private items.

use super::*;

fn fnv1a(bytes: &[u8]) -> u64 {
    let mut h = Fnv1a::new();
    h.write(bytes);
    h.finish()
}

#[test]
fn matches_published_test_vectors() {
    assert_eq!(fnv1a(b""), 0xcbf2_9ce4_8422_2325);
    assert_eq!(fnv1a(b"a"), 0xaf63_dc4c_8601_ec8c);
    assert_eq!(fnv1a(b"foobar"), 0x8594_4171_f739_67e8);
}

#[test]
fn length_prefix_separates_fields() {
    let mut a = Fnv1a::new();
    a.field(b"ab");
    a.field(b"c");
    let mut b = Fnv1a::new();
    b.field(b"a");
    b.field(b"bc");
    assert_ne!(a.finish(), b.finish());
}
