//! The models a binary serves, as the product crate lists them for
//! [`export_fmi2!`](crate::export_fmi2). One shared library may carry several FMUs, so
//! fmi2Instantiate picks the model by the GUID the importer read from the archive's
//! modelDescription.xml.

use super::describe::{self, DescribeError};
use super::instance::{AnyInstance, Instance};
use super::log::Logger;
use super::model::{FmuModel, ModelError};
use super::terminals::{self, TerminalGroup};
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

fn model_identifier<M: FmuModel>() -> &'static str {
    M::INFO.model_identifier
}

fn instantiate<M: FmuModel>(
    log: Logger,
    resources: Option<PathBuf>,
) -> Result<Box<dyn AnyInstance>, ModelError> {
    Ok(Box::new(Instance::<M>::new(log, resources)?))
}

fn instantiate_fmi3<M: FmuModel>(
    log: Logger,
    resources: Option<PathBuf>,
) -> Result<Box<dyn crate::fmi3::AnyInstance>, ModelError> {
    Ok(Box::new(crate::fmi3::Instance::<M>::new(log, resources)?))
}

/// The registry entry of `M`; `const` so the registry can be a plain `static` array.
pub const fn entry<M: FmuModel>() -> ModelEntry {
    ModelEntry {
        identifier: model_identifier::<M>,
        guid: describe::guid::<M>,
        model_description: describe::model_description::<M>,
        documentation_html: describe::documentation_html::<M>,
        terminals_and_icons: terminals::terminals_and_icons::<M>,
        instantiate: instantiate::<M>,
        model_description_fmi3: crate::fmi3::model_description::<M>,
        instantiate_fmi3: instantiate_fmi3::<M>,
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

/// The model of `models` whose GUID is `guid`; else why not, naming the models there are
/// (`what` is how the version calls the GUID).
pub(crate) fn find(
    models: &'static [ModelEntry],
    what: &str,
    guid: &str,
) -> Result<&'static ModelEntry, String> {
    if let Some(entry) = models.iter().find(|m| m.guid() == guid) {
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
        "unknown {what} {guid}; the models of this binary are: {known}"
    ))
}
