//! FNV-1a, 64 bit: small enough to write by hand, stable across Rust releases and platforms
//! (unlike `std`'s `DefaultHasher`), which is what a GUID and a stored checksum need. Not a
//! cryptographic hash: the GUID only has to change when the interface changes, the checksum
//! only has to catch damaged bytes.

const OFFSET_BASIS: u64 = 0xcbf2_9ce4_8422_2325;
const PRIME: u64 = 0x0000_0100_0000_01b3;

#[derive(Clone, Copy)]
pub(crate) struct Fnv1a(u64);

impl Fnv1a {
    pub(crate) const fn new() -> Self {
        Fnv1a(OFFSET_BASIS)
    }

    /// A second, independent-looking stream: start from the hash of a domain tag.
    pub(crate) const fn with_tag(tag: &[u8]) -> Self {
        let mut h = Fnv1a::new();
        h.write(tag);
        h
    }

    pub(crate) const fn write(&mut self, bytes: &[u8]) {
        let mut i = 0;
        while i < bytes.len() {
            self.0 ^= bytes[i] as u64;
            self.0 = self.0.wrapping_mul(PRIME);
            i += 1;
        }
    }

    /// Writes a length-prefixed field, so that ("ab", "c") and ("a", "bc") hash differently.
    pub(crate) const fn field(&mut self, bytes: &[u8]) {
        self.write(&(bytes.len() as u64).to_le_bytes());
        self.write(bytes);
    }

    pub(crate) const fn finish(self) -> u64 {
        self.0
    }
}

#[cfg(test)]
#[path = "tests/unit/hash.rs"]
mod tests;
