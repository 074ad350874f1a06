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
