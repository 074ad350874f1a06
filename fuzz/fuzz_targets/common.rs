//! What the FMI 2.0 fuzz targets share: the callbacks an importer passes, instantiation of either
//! model by its GUID, and the check every answer must pass.

use fmi_export::functions::{fmi2FreeInstance, fmi2Instantiate};
use fmi_export::types::{
    fmi2CallbackFunctions, fmi2CoSimulation, fmi2Component, fmi2ComponentEnvironment, fmi2Status,
    fmi2String, Fmi2Status,
};
use std::ffi::{c_void, CString};
use std::ptr;

/// Discards every line; the layer has formatted the message before it calls.
unsafe extern "C" fn logger(
    _env: fmi2ComponentEnvironment,
    _instance: fmi2String,
    _status: fmi2Status,
    _category: fmi2String,
    _format: fmi2String,
    _args: ...
) {
}

unsafe extern "C" fn allocate(n: libc::size_t, size: libc::size_t) -> *mut c_void {
    // SAFETY: plain calloc.
    unsafe { libc::calloc(n, size) }
}

unsafe extern "C" fn free(p: *mut c_void) {
    // SAFETY: `p` came from `allocate` (or is NULL).
    unsafe { libc::free(p) }
}

/// The layer copies the struct at instantiation, so a temporary one will do.
fn callbacks() -> fmi2CallbackFunctions {
    fmi2CallbackFunctions {
        logger: Some(logger),
        allocate_memory: Some(allocate),
        free_memory: Some(free),
        step_finished: None,
        component_environment: ptr::null_mut(),
    }
}

/// A new instance of model `which` (0 the controller, 1 the leg), with debug logging as given
/// so that the formatting of every log line is exercised too.
pub fn instantiate(which: usize, logging: bool) -> fmi2Component {
    let models = rehab_fmu::models::REGISTRY;
    let entry = &models[which % models.len()];
    let guid = CString::new(entry.guid()).unwrap();
    let callbacks = callbacks();
    // SAFETY: NUL-terminated strings and a callback struct that outlive the call.
    let c = unsafe {
        fmi2Instantiate(
            c"fuzz".as_ptr(),
            fmi2CoSimulation,
            guid.as_ptr(),
            ptr::null(),
            &callbacks,
            0,
            i32::from(logging),
            rehab_fmu::models::REGISTRY,
        )
    };
    assert!(
        !c.is_null(),
        "fmi2Instantiate refused {}",
        entry.identifier()
    );
    c
}

pub fn free_instance(c: fmi2Component) {
    // SAFETY: a live component, freed once.
    unsafe { fmi2FreeInstance(c) }
}

/// The answers a synchronous FMU may give; fmi2Fatal means a panic was caught.
pub fn check(status: Fmi2Status, what: &str) {
    assert!(
        matches!(
            status,
            Fmi2Status::Ok | Fmi2Status::Warning | Fmi2Status::Discard | Fmi2Status::Error
        ),
        "{what} answered {status:?}"
    );
}
