//! fmi2Instantiate: check what the importer passed, pick the model by GUID, build the
//! instance. Refusals answer NULL and, when there is a logger to tell, say why.

use super::boundary::c_str;
use super::log::{LogSink, Logger};
use super::registry::{self, ModelEntry};
use super::status::Status;
use super::types::*;
use super::uri::resource_path;
use libc::{c_char, c_int};
use std::ffi::CStr;
use std::ptr;
use std::rc::Rc;

/// FMI 2.0's variadic logger, with the environment it is handed back.
struct Fmi2Log {
    callback: fmi2CallbackLogger,
    environment: fmi2ComponentEnvironment,
}

impl LogSink for Fmi2Log {
    fn emit(&self, instance_name: &CStr, status: Status, category: &CStr, message: &CStr) {
        // SAFETY: the callback is the non-NULL logger the importer gave to fmi2Instantiate,
        // which must stay callable until fmi2FreeInstance. The message goes in as the
        // argument of a constant "%s" format, so a '%' in it is never interpreted; every
        // pointer passed points to a NUL-terminated string alive for the whole call.
        unsafe {
            (self.callback)(
                self.environment,
                instance_name.as_ptr(),
                status.raw(),
                category.as_ptr(),
                c"%s".as_ptr(),
                message.as_ptr(),
            );
        }
    }
}

/// The logger an instance would use, if the importer gave one.
pub(super) unsafe fn logger_from(
    name: *const c_char,
    functions: *const fmi2CallbackFunctions,
    logging_on: bool,
) -> Option<Logger> {
    // SAFETY: `functions` is NULL or points to the importer's callback struct.
    let callbacks = unsafe { functions.as_ref() }?;
    // SAFETY: NULL or NUL-terminated, by the functions module's contract.
    let name = unsafe { c_str(name) }.map(|n| n.to_string_lossy().into_owned());
    let sink = Fmi2Log {
        callback: callbacks.logger?,
        environment: callbacks.component_environment,
    };
    Some(Logger::new(
        name.as_deref().unwrap_or(""),
        Some(Rc::new(sink)),
        logging_on,
    ))
}

pub(super) unsafe fn instantiate(
    instance_name: fmi2String,
    fmu_type: c_int,
    guid: fmi2String,
    resource_location: fmi2String,
    functions: *const fmi2CallbackFunctions,
    logging_on: bool,
    models: &'static [ModelEntry],
) -> fmi2Component {
    // Without a logger nothing can be reported; NULL is the whole answer.
    // SAFETY: forwarded contract of fmi2Instantiate's arguments.
    let Some(log) = (unsafe { logger_from(instance_name, functions, logging_on) }) else {
        return ptr::null_mut();
    };
    let refuse = |message: &str| {
        log.error(&format!("fmi2Instantiate: {message}"));
        ptr::null_mut()
    };
    // SAFETY: logger_from succeeded, so `functions` is non-NULL; the struct is copied, since
    // the importer need not keep it alive.
    let callbacks = unsafe { *functions };
    if callbacks.allocate_memory.is_none() || callbacks.free_memory.is_none() {
        return refuse("functions->allocateMemory and functions->freeMemory must not be NULL");
    }
    if fmu_type != fmi2CoSimulation {
        return if fmu_type == fmi2ModelExchange {
            refuse("this FMU supports Co-Simulation only, not fmuType = fmi2ModelExchange")
        } else {
            refuse(&format!("unknown fmuType {fmu_type}"))
        };
    }
    // SAFETY: NULL or NUL-terminated (contract), as for every string below.
    let entry = match unsafe { registry::pick(models, instance_name, ("fmuGUID", "GUID"), guid) } {
        Ok(entry) => entry,
        Err(message) => return refuse(&message),
    };
    // SAFETY: as above.
    let resources = match unsafe { c_str(resource_location) } {
        None => None,
        Some(uri) => match resource_path(&uri.to_string_lossy()) {
            Ok(path) => Some(path),
            Err(message) => {
                log.warning(&format!(
                    "fmi2Instantiate: {message}; continuing without the resources folder"
                ));
                None
            }
        },
    };
    match entry.instantiate(log.clone(), resources) {
        Ok(instance) => Box::into_raw(Box::new(instance)).cast(),
        Err(message) => refuse(&format!("{}: {message}", entry.identifier())),
    }
}
