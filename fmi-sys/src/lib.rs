//! One declaration of what both sides of an FMI boundary must agree on: the C types and
//! function signatures of the standard's headers ([`fmi2`], [`fmi3`]), the status both
//! versions share ([`Status`]) and the keywords of `modelDescription.xml` that describe a
//! variable ([`Causality`], [`Variability`], [`Initial`], [`VarType`]). The exporter (`fmi-export`) and the importer (`fmi-import`)
//! both use these, so a mismatch between them cannot compile.

#[macro_use]
mod table;

pub mod fmi2;
pub mod fmi3;
mod keywords;
pub mod platform;
mod status;

pub use keywords::{Causality, Initial, UnknownKeyword, VarType, Variability};
pub use status::Status;

/// `a == b` in a `const fn`, which `str` does not offer: for the tables looked up at compile
/// time (the platforms here, an exporter's calls by their C names).
#[doc(hidden)]
pub const fn str_eq(a: &str, b: &str) -> bool {
    let (a, b) = (a.as_bytes(), b.as_bytes());
    if a.len() != b.len() {
        return false;
    }
    let mut i = 0;
    while i < a.len() {
        if a[i] != b[i] {
            return false;
        }
        i += 1;
    }
    true
}
