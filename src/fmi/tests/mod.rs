//! Tests of the export layer, on fixture models: the XML writer directly, everything else
//! through the real extern "C" functions.

pub(crate) mod fixture;
mod xml;

// The recording logger reads the variadic message as a fixed parameter, which holds for the
// register-based variadic conventions of x86_64 System V and Linux AAPCS64 only.
#[cfg(all(
    any(target_arch = "x86_64", target_arch = "aarch64"),
    not(target_vendor = "apple"),
    not(windows)
))]
mod c_api;
