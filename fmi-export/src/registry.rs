//! The models a binary serves, as the product crate lists them for
//! [`export_fmi2!`](crate::export_fmi2) and [`export_fmi3!`](crate::export_fmi3). One shared
//! library may carry several FMUs, so instantiation picks the model by the GUID the importer
//! read from the archive's modelDescription.xml. The registry sits above both faces, beside
//! the C APIs (an entry makes either version's instance); the core below imports neither.

use super::boundary::c_str;
use super::describe::{self, DescribeError};
use super::instance::{AnyInstance, Instance};
use super::log::Logger;
use super::model::{FmuModel, ModelError};
use super::terminals::{self, TerminalGroup};
use libc::c_char;
use std::path::PathBuf;

type TerminalsAndIcons = fn(&[TerminalGroup]) -> Result<Vec<(String, Vec<u8>)>, String>;
type Instantiate = fn(Logger, Option<PathBuf>) -> Result<Box<dyn AnyInstance>, ModelError>;
type InstantiateFmi3 =
    fn(Logger, Option<PathBuf>) -> Result<Box<dyn crate::fmi3::AnyInstance>, ModelError>;

/// One model of the registry, built with [`entry`]. Everything the packager needs is reachable
/// from here without naming the model type.
pub struct ModelEntry {
    identifier: fn() -> &'static str,
    guid: fn() -> &'static str,
    model_description: fn() -> Result<String, DescribeError>,
    documentation_html: fn(&str) -> String,
    terminals_and_icons: TerminalsAndIcons,
    instantiate: Instantiate,
    model_description_fmi3: fn() -> Result<String, DescribeError>,
    instantiate_fmi3: InstantiateFmi3,
}

/// The registry entry of `M`; `const` so the registry can be a plain `static` array.
pub const fn entry<M: FmuModel>() -> ModelEntry {
    ModelEntry {
        identifier: || M::INFO.model_identifier,
        guid: describe::guid::<M>,
        model_description: describe::model_description::<M>,
        documentation_html: describe::documentation_html::<M>,
        terminals_and_icons: terminals::terminals_and_icons::<M>,
        instantiate: |log, resources| Ok(Box::new(Instance::<M>::new(log, resources)?)),
        model_description_fmi3: crate::fmi3::model_description::<M>,
        instantiate_fmi3: |log, resources| {
            Ok(Box::new(crate::fmi3::Instance::<M>::new(log, resources)?))
        },
    }
}

impl ModelEntry {
    /// `modelIdentifier`: the archive's name and the name of the binary inside it.
    pub fn identifier(&self) -> &'static str {
        (self.identifier)()
    }

    pub fn guid(&self) -> &'static str {
        (self.guid)()
    }

    /// See [`describe::model_description`].
    pub fn model_description(&self) -> Result<String, DescribeError> {
        (self.model_description)()
    }

    /// See [`describe::documentation_html`].
    pub fn documentation_html(&self, prose_html: &str) -> String {
        (self.documentation_html)(prose_html)
    }

    /// See [`terminals::terminals_and_icons`].
    pub fn terminals_and_icons(
        &self,
        groups: &[TerminalGroup],
    ) -> Result<Vec<(String, Vec<u8>)>, String> {
        (self.terminals_and_icons)(groups)
    }

    /// The FMI 3.0 modelDescription.xml; see [`fmi3::model_description`](crate::fmi3::model_description).
    pub fn model_description_fmi3(&self) -> Result<String, DescribeError> {
        (self.model_description_fmi3)()
    }

    pub(crate) fn instantiate_fmi3(
        &self,
        log: Logger,
        resources: Option<PathBuf>,
    ) -> Result<Box<dyn crate::fmi3::AnyInstance>, ModelError> {
        (self.instantiate_fmi3)(log, resources)
    }

    pub(crate) fn instantiate(
        &self,
        log: Logger,
        resources: Option<PathBuf>,
    ) -> Result<Box<dyn AnyInstance>, ModelError> {
        (self.instantiate)(log, resources)
    }
}

/// The checks both versions make of an instantiation's instance name and token (the argument
/// `argument`), and the model the token (`what`: the version's word for the GUID) picks; `Err`
/// is the message to log.
///
/// # Safety
///
/// `instance_name` and `token` are NULL or NUL-terminated.
pub(crate) unsafe fn pick(
    models: &'static [ModelEntry],
    instance_name: *const c_char,
    (argument, what): (&str, &str),
    token: *const c_char,
) -> Result<&'static ModelEntry, String> {
    // SAFETY: by this function's contract.
    match unsafe { c_str(instance_name) } {
        None => return Err("instanceName is NULL".into()),
        Some(n) if n.to_string_lossy().trim().is_empty() => {
            return Err("instanceName is empty".into())
        }
        Some(_) => {}
    }
    // SAFETY: as above.
    let Some(token) = (unsafe { c_str(token) }) else {
        return Err(format!("{argument} is NULL"));
    };
    let token = token.to_string_lossy();
    if let Some(entry) = models.iter().find(|m| m.guid() == token) {
        return Ok(entry);
    }
    let known: Vec<String> = models
        .iter()
        .map(|m| format!("{} {}", m.identifier(), m.guid()))
        .collect();
    let known = if known.is_empty() {
        "none".to_string()
    } else {
        known.join(", ")
    };
    Err(format!(
        "unknown {what} {token}; the models of this binary are: {known}"
    ))
}
