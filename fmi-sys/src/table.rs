//! The function table of one FMI version, declared once for both: the struct of typed function
//! pointers, the list of their C names and the lookup that fills the one from a library.

/// `function_table!("FMI 2.0", "the FMI 2.0 common and Co-Simulation API", fmi2_table;
/// rows…)`, given the rows of a version's list (`fmi2_api!`), declares each row's `…TYPE`,
/// `Functions`, `FUNCTION_NAMES` and `Functions::resolve` in the module that invokes it, for
/// the version the first literal names, and the exported macro `fmi2_table!()`, the
/// `Functions` of the functions of those names where it is invoked (an exporter's own, so that
/// their signatures are checked against the standard's).
macro_rules! function_table {
    ($version:literal, $api:literal, $table:ident;
        $($field:ident: $ty:ident = $name:ident ($($sig:tt)*) $(-> $ret:ty)?;)*) => {
        $(
            #[doc = concat!("`", stringify!($name), "`.")]
            pub type $ty = unsafe extern "C" fn($($sig)*) $(-> $ret)?;
        )*

        #[doc = concat!("Every function of ", $api, ", resolved from one shared library.")]
        ///
        /// Calling any of them is `unsafe`: the pointers are only as good as the FMU behind
        #[doc = concat!("them, and the arguments must follow the ", $version, " rules.")]
        #[derive(Debug, Clone, Copy)]
        pub struct Functions {
            $(
                #[doc = concat!("`", stringify!($name), "`")]
                pub $field: $ty,
            )*
        }

        /// The C names of every function in [`Functions`], in declaration order.
        pub const FUNCTION_NAMES: &[&str] = &[$(stringify!($name)),*];

        #[doc = concat!("The ", $version, " [`Functions`] of the functions of the standard's")]
        /// names in the invoker's scope: an exporter's own table, its signatures checked.
        #[macro_export]
        macro_rules! $table {
            () => {
                Functions { $($field: $name,)* }
            };
        }

        impl Functions {
            /// Builds the table from `lookup`, which maps a symbol name to its address or to
            /// null when the library lacks it. Every missing name is reported, not just the
            /// first, so a broken FMU is diagnosed in one go.
            ///
            /// # Safety
            ///
            /// Every non-null address `lookup` returns must be a function with the
            #[doc = concat!($version, " signature of the name it was asked for, and must stay")]
            /// valid for as long as the table is used.
            pub unsafe fn resolve(
                mut lookup: impl FnMut(&::std::ffi::CStr) -> *mut ::std::ffi::c_void,
            ) -> Result<Self, Vec<&'static str>> {
                let mut missing = Vec::new();
                $(
                    let name = concat!(stringify!($name), "\0").as_bytes();
                    let name = ::std::ffi::CStr::from_bytes_with_nul(name)
                        .expect("FMI function names contain no NUL");
                    let $field = lookup(name);
                    if $field.is_null() {
                        missing.push(stringify!($name));
                    }
                )*
                if !missing.is_empty() {
                    return Err(missing);
                }
                Ok(Functions {
                    $(
                        // SAFETY: the address is non-null (checked above) and, by this
                        // function's contract, points to a function of exactly this type;
                        // data and function pointers have the same size and representation
                        // on every platform that has dlsym.
                        $field: unsafe {
                            std::mem::transmute::<*mut ::std::ffi::c_void, $ty>($field)
                        },
                    )*
                })
            }
        }
    };
}
