//! The exported symbols of both versions. A product crate invokes
//! [`export_fmi2!`](crate::export_fmi2) and [`export_fmi3!`](crate::export_fmi3) once each,
//! naming its models; each writes every function of its version's header with the exact
//! name and signature, one per row of the version's list in `fmi-sys` (`fmi2_api!`,
//! `fmi3_api!`), where each signature is written once. Every exported function forwards to
//! the Rust body of the same name, which this crate generates from the same rows
//! ([`functions`](crate::functions), [`fmi3::functions`](crate::fmi3::functions)) and which
//! knows no model: only the instantiation function is handed the models to pick from.

/// Exports the FMI 2.0 Co-Simulation API from the crate that invokes it, serving the given
/// models (an expression of type `&'static [fmi_export::ModelEntry]`).
///
/// It also defines `fmi2_functions()`, the exported functions as the importer's table
/// ([`Functions`](crate::fmi2::Functions)): building it checks every exported signature
/// against the standard's at compile time, and tests use it to call the functions in-process.
///
/// Invoke it once per binary: the symbols are unmangled.
#[macro_export]
macro_rules! export_fmi2 {
    ($models:expr) => {
        $crate::__export!(
            __fmi2_exports,
            __fmi2_models,
            fmi2_functions,
            __fmi2_api,
            fmi2_table,
            fmi2,
            functions,
            $models
        );
    };
}

/// Exports the FMI 3.0 API from the crate that invokes it, serving the given models (an
/// expression of type `&'static [fmi_export::ModelEntry]`) as Co-Simulation FMUs; the Model
/// Exchange and Scheduled Execution functions are exported too, since importers resolve them
/// all.
///
/// It also defines `fmi3_functions()`, the exported functions as the importer's table
/// ([`Functions`](crate::fmi3::Functions)): building it checks every exported signature
/// against the standard's at compile time, and tests use it to call them in-process.
///
/// Invoke it once per binary: the symbols are unmangled. It may stand beside `export_fmi2!`
/// (the names do not clash), so that one binary serves an FMI 2.0 and an FMI 3.0 archive.
#[macro_export]
macro_rules! export_fmi3 {
    ($models:expr) => {
        $crate::__export!(
            __fmi3_exports,
            __fmi3_models,
            fmi3_functions,
            __fmi3_api,
            fmi3_table,
            fmi3,
            fmi3::functions,
            $models
        );
    };
}

/// Both versions' export: a module of the exported functions (of its own, so that the rows
/// can name the C types unqualified) and the function that lists them as the importer's
/// table.
#[doc(hidden)]
#[macro_export]
macro_rules! __export {
    ($module:ident, $models_fn:ident, $table_fn:ident, $api:ident, $table:ident,
        $types:ident, $($bodies:ident)::+, $models:expr) => {
        /// The models served: the invoker's expression, evaluated where it wrote it, each
        /// time an instantiation function runs.
        #[doc(hidden)]
        fn $models_fn() -> &'static [$crate::ModelEntry] {
            $models
        }

        #[doc(hidden)]
        #[allow(non_snake_case, clippy::too_many_arguments, clippy::missing_safety_doc)]
        mod $module {
            use super::$models_fn as __models;
            use ::std::ffi::c_char;
            use $crate::$($bodies)::+ as __bodies;
            use $crate::$types::*;

            $crate::$api!($crate::__extern);

            /// The exported functions, as the importer's function table.
            pub fn $table_fn() -> Functions {
                $crate::$table!()
            }
        }
        pub use $module::*;
    };
}

/// One `extern "C"` function per row of a version's list, forwarding to the body of the same
/// name; the instantiation functions that serve the models are handed them too.
#[doc(hidden)]
#[macro_export]
macro_rules! __extern {
    (; $($field:ident: $t:ident = $name:ident $sig:tt $(-> $ret:ty)?;)*) => {
        $($crate::__extern!(@fn $name $sig $(-> $ret)?);)*
    };
    (@fn fmi2Instantiate $($f:tt)*) => { $crate::__extern!(@models fmi2Instantiate $($f)*); };
    (@fn fmi3InstantiateCoSimulation $($f:tt)*) => {
        $crate::__extern!(@models fmi3InstantiateCoSimulation $($f)*);
    };
    (@models $name:ident ($($arg:ident: $ty:ty),*) -> $ret:ty) => {
        #[no_mangle]
        pub unsafe extern "C" fn $name($($arg: $ty),*) -> $ret {
            // SAFETY: forwarded; the importer keeps the FMI contract.
            unsafe { __bodies::$name($($arg,)* __models()) }
        }
    };
    (@fn $name:ident ($($arg:ident: $ty:ty),*) $(-> $ret:ty)?) => {
        #[no_mangle]
        #[allow(unused_unsafe)]
        pub unsafe extern "C" fn $name($($arg: $ty),*) $(-> $ret)? {
            // SAFETY: forwarded; the importer keeps the FMI contract.
            $crate::__ToC::to_c(unsafe { __bodies::$name($($arg),*) })
        }
    };
}
