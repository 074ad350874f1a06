//! Tests of the export layer, on fixture models: the XML writer directly, everything else
//! through the extern "C" functions the macro exports into this test binary, driven by the
//! importer the product's tests use.

pub(crate) mod fixture;
mod xml;

pub(crate) mod c_api;
// Where the FMI 2.0 harness's variadic logger can be written in Rust.
#[cfg(all(
    any(target_arch = "x86_64", target_arch = "aarch64"),
    not(target_vendor = "apple"),
    not(windows)
))]
mod cross_version;

/// The fixtures exported the way a product exports its models: through the macro, into this
/// test binary.
mod exported {
    crate::export_fmi2!(crate::tests::fixture::registry());

    #[test]
    fn the_macro_exports_a_model_the_importer_table_can_drive() {
        use crate::fmi2::*;
        use crate::tests::fixture::Lag;
        let f = fmi2_functions();
        // SAFETY: the table's functions are this binary's own exports.
        unsafe {
            let version = std::ffi::CStr::from_ptr((f.get_version)());
            assert_eq!(version.to_str(), Ok("2.0"));
            // Without callbacks an FMU cannot log, so it must refuse to instantiate.
            let guid = std::ffi::CString::new(crate::guid::<Lag>()).unwrap();
            let c = (f.instantiate)(
                c"lag".as_ptr(),
                fmi2CoSimulation,
                guid.as_ptr(),
                std::ptr::null(),
                std::ptr::null(),
                fmi2False,
                fmi2False,
            );
            assert!(c.is_null());
            assert_eq!(
                (f.do_step)(std::ptr::null_mut(), 0.0, 0.1, fmi2True),
                fmi2Error
            );
        }
    }
}
