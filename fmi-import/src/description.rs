//! A model description in neither version's words: what a tool that checks, lists or sets an
//! FMU's variables by name needs, read the same from an FMI 2.0 [`ModelDescription`] and an
//! FMI 3.0 [`ModelDescription3`] ([`Description`], [`VariableView`]); and an archive of
//! either version, its version read from its `modelDescription.xml` ([`AnyFmu`]).

use std::io::Read;
use std::path::Path;

use quick_xml::events::Event;
use quick_xml::Reader;

use crate::fmi3::{Fmu3, ModelDescription3, VarType3, Variable3};
use crate::{
    Causality, DefaultExperiment, Error, Fmu, Kind, ModelDescription, ScalarVariable, VarType,
    Variability,
};

/// A variable's declared type, in neither version's words.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ValueType {
    /// FMI 2.0 `Real`, FMI 3.0 `Float64`.
    Float64,
    /// FMI 2.0 `Integer`, FMI 3.0 `Int32`.
    Int32,
    /// FMI 2.0 `Enumeration` (exchanged as an Integer). FMI 3.0's, whose values are Int64,
    /// is [`ValueType::Other`].
    Enumeration,
    /// `Boolean`.
    Boolean,
    /// `String`.
    String,
    /// Any other FMI 3.0 type (`Float32`, `Int8`, …, `Enumeration`, `Binary`, `Clock`).
    Other,
}

/// One variable, as either version's description declares it.
#[derive(Debug, Clone, PartialEq)]
pub struct VariableView<'a> {
    pub name: &'a str,
    pub value_reference: u32,
    /// FMI 3.0's `structuralParameter` reads as [`Causality::Parameter`].
    pub causality: Causality,
    pub variability: Variability,
    pub value_type: ValueType,
    /// How a master exchanges it ([`crate::CoSimFmu::lookup`]'s kind).
    pub kind: Kind,
    /// The type's name in the version's words: "Real", "Enumeration", "Float64", "UInt8", …
    pub type_name: &'a str,
    /// The start value, verbatim.
    pub start: Option<&'a str>,
    pub description: Option<&'a str>,
}

/// A model description of either version, read alike. `dyn`-compatible, so that a caller
/// need not be generic over the version.
pub trait Description {
    /// `fmiVersion`.
    fn fmi_version(&self) -> &str;
    /// `modelName`.
    fn model_name(&self) -> &str;
    /// `DefaultExperiment`, if present.
    fn default_experiment(&self) -> Option<DefaultExperiment>;
    /// Every variable, in document order.
    fn variables(&self) -> Vec<VariableView<'_>>;
    /// The variable called `name`.
    fn variable(&self, name: &str) -> Option<VariableView<'_>>;
    /// The version's name for a type, or `None` if the version has no type of it that a
    /// master exchanges as that (FMI 3.0 has no Integer-valued Enumeration).
    fn type_word(&self, t: ValueType) -> Option<&'static str>;
}

impl From<VarType> for Kind {
    fn from(t: VarType) -> Kind {
        match t {
            VarType::Real => Kind::Float64,
            VarType::Integer | VarType::Enumeration => Kind::Int32,
            VarType::Boolean => Kind::Boolean,
            VarType::String => Kind::String,
        }
    }
}

impl From<&VarType3> for Kind {
    fn from(t: &VarType3) -> Kind {
        match t {
            VarType3::Float64 => Kind::Float64,
            VarType3::Int32 => Kind::Int32,
            VarType3::Boolean => Kind::Boolean,
            VarType3::String => Kind::String,
            VarType3::Other(_) => Kind::Other,
        }
    }
}

fn view2(v: &ScalarVariable) -> VariableView<'_> {
    let (value_type, type_name) = match v.var_type {
        VarType::Real => (ValueType::Float64, "Real"),
        VarType::Integer => (ValueType::Int32, "Integer"),
        VarType::Enumeration => (ValueType::Enumeration, "Enumeration"),
        VarType::Boolean => (ValueType::Boolean, "Boolean"),
        VarType::String => (ValueType::String, "String"),
    };
    VariableView {
        name: &v.name,
        value_reference: v.value_reference,
        causality: v.causality,
        variability: v.variability,
        value_type,
        kind: v.var_type.into(),
        type_name,
        start: v.start.as_deref(),
        description: v.description.as_deref(),
    }
}

impl Description for ModelDescription {
    fn fmi_version(&self) -> &str {
        &self.fmi_version
    }
    fn model_name(&self) -> &str {
        &self.model_name
    }
    fn default_experiment(&self) -> Option<DefaultExperiment> {
        self.default_experiment
    }
    fn variables(&self) -> Vec<VariableView<'_>> {
        self.variables.iter().map(view2).collect()
    }
    fn variable(&self, name: &str) -> Option<VariableView<'_>> {
        ModelDescription::variable(self, name).map(view2)
    }
    fn type_word(&self, t: ValueType) -> Option<&'static str> {
        Some(match t {
            ValueType::Float64 => "Real",
            ValueType::Int32 => "Integer",
            ValueType::Enumeration => "Enumeration",
            ValueType::Boolean => "Boolean",
            ValueType::String => "String",
            ValueType::Other => return None,
        })
    }
}

fn view3(v: &Variable3) -> VariableView<'_> {
    let (value_type, type_name) = match &v.var_type {
        VarType3::Float64 => (ValueType::Float64, "Float64"),
        VarType3::Int32 => (ValueType::Int32, "Int32"),
        VarType3::Boolean => (ValueType::Boolean, "Boolean"),
        VarType3::String => (ValueType::String, "String"),
        VarType3::Other(element) => (ValueType::Other, element.as_str()),
    };
    let causality = match v.causality.as_str() {
        "structuralParameter" => Causality::Parameter,
        other => other.parse().unwrap_or(Causality::Local),
    };
    VariableView {
        name: &v.name,
        value_reference: v.value_reference,
        causality,
        variability: v.variability.parse().unwrap_or(Variability::Continuous),
        value_type,
        kind: (&v.var_type).into(),
        type_name,
        start: v.start.as_deref(),
        description: v.description.as_deref(),
    }
}

impl Description for ModelDescription3 {
    fn fmi_version(&self) -> &str {
        &self.fmi_version
    }
    fn model_name(&self) -> &str {
        &self.model_name
    }
    fn default_experiment(&self) -> Option<DefaultExperiment> {
        self.default_experiment
    }
    fn variables(&self) -> Vec<VariableView<'_>> {
        self.variables.iter().map(view3).collect()
    }
    fn variable(&self, name: &str) -> Option<VariableView<'_>> {
        ModelDescription3::variable(self, name).map(view3)
    }
    fn type_word(&self, t: ValueType) -> Option<&'static str> {
        Some(match t {
            ValueType::Float64 => "Float64",
            ValueType::Int32 => "Int32",
            ValueType::Boolean => "Boolean",
            ValueType::String => "String",
            ValueType::Enumeration | ValueType::Other => return None,
        })
    }
}

/// The `fmiVersion` of the archive at `path`, read from its `modelDescription.xml` without
/// unpacking the rest.
pub fn archive_fmi_version(path: &Path) -> Result<String, Error> {
    let file = std::fs::File::open(path).map_err(crate::error::io_error(format!(
        "opening {}",
        path.display()
    )))?;
    let mut archive = zip::ZipArchive::new(std::io::BufReader::new(file))?;
    let mut xml = String::new();
    archive
        .by_name("modelDescription.xml")?
        .read_to_string(&mut xml)
        .map_err(crate::error::io_error(format!(
            "reading modelDescription.xml of {}",
            path.display()
        )))?;
    fmi_version(&xml)
}

/// The `fmiVersion` attribute of a description's root element.
fn fmi_version(xml: &str) -> Result<String, Error> {
    let bad = |m: String| Error::ModelDescription(m);
    let mut reader = Reader::from_str(xml);
    loop {
        match reader.read_event().map_err(|e| bad(e.to_string()))? {
            Event::Start(root) | Event::Empty(root) => {
                let attr = root
                    .try_get_attribute("fmiVersion")
                    .map_err(|e| bad(e.to_string()))?
                    .ok_or_else(|| bad("the root element has no fmiVersion".into()))?;
                let value = attr.unescape_value().map_err(|e| bad(e.to_string()))?;
                return Ok(value.into_owned());
            }
            Event::Eof => return Err(bad("modelDescription.xml has no root element".into())),
            _ => {}
        }
    }
}

/// An FMU of either version, unpacked by the version its description declares.
#[derive(Debug)]
pub enum AnyFmu {
    /// `fmiVersion` 2.x.
    Fmi2(Fmu),
    /// `fmiVersion` 3.x.
    Fmi3(Fmu3),
}

impl AnyFmu {
    /// Reads the archive's `fmiVersion`, then unpacks it with [`Fmu::unpack`] (2.x) or
    /// [`Fmu3::unpack`] (3.x); any other version is an [`Error::ModelDescription`].
    pub fn unpack(path: impl AsRef<Path>) -> Result<AnyFmu, Error> {
        let path = path.as_ref();
        match archive_fmi_version(path)? {
            v if v.starts_with("2.") => Fmu::unpack(path).map(AnyFmu::Fmi2),
            v if v.starts_with("3.") => Fmu3::unpack(path).map(AnyFmu::Fmi3),
            v => Err(Error::ModelDescription(format!(
                "fmiVersion {v:?} is neither FMI 2.0 nor FMI 3.0"
            ))),
        }
    }

    /// Its model description.
    pub fn description(&self) -> &dyn Description {
        match self {
            AnyFmu::Fmi2(f) => f.model_description(),
            AnyFmu::Fmi3(f) => f.model_description(),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const XML2: &str = r#"<?xml version="1.0"?>
<fmiModelDescription fmiVersion="2.0" modelName="M" guid="{g}">
  <CoSimulation modelIdentifier="m"/>
  <ModelVariables>
    <ScalarVariable name="x" valueReference="0" causality="parameter" variability="fixed" description="an x"><Real start="1.5"/></ScalarVariable>
    <ScalarVariable name="n" valueReference="1" causality="output"><Enumeration declaredType="E"/></ScalarVariable>
  </ModelVariables>
</fmiModelDescription>"#;

    const XML3: &str = r#"<?xml version="1.0"?>
<fmiModelDescription fmiVersion="3.0" modelName="M" instantiationToken="{g}">
  <CoSimulation modelIdentifier="m"/>
  <ModelVariables>
    <Float64 name="time" valueReference="9" causality="independent"/>
    <Float64 name="x" valueReference="0" causality="parameter" variability="fixed" description="an x" start="1.5"/>
    <Int32 name="k" valueReference="2" causality="structuralParameter" start="3"/>
    <String name="s" valueReference="3" causality="input"><Start value="a"/></String>
    <UInt8 name="u" valueReference="4" causality="output"/>
  </ModelVariables>
</fmiModelDescription>"#;

    #[test]
    fn both_versions_read_alike() {
        let md2 = ModelDescription::parse(XML2).unwrap();
        let md3 = ModelDescription3::parse(XML3).unwrap();
        let (d2, d3): (&dyn Description, &dyn Description) = (&md2, &md3);
        let (x2, x3) = (d2.variable("x").unwrap(), d3.variable("x").unwrap());
        assert_eq!(x2.type_name, "Real");
        assert_eq!(x3.type_name, "Float64");
        assert_eq!(
            VariableView {
                type_name: "Float64",
                ..x2
            },
            x3
        );
        assert_eq!(x3.causality, Causality::Parameter);
        assert_eq!(x3.variability, Variability::Fixed);
        assert_eq!((x3.start, x3.description), (Some("1.5"), Some("an x")));
        assert_eq!(
            (x3.value_type, x3.kind),
            (ValueType::Float64, Kind::Float64)
        );

        let n = d2.variable("n").unwrap();
        assert_eq!(
            (n.value_type, n.kind),
            (ValueType::Enumeration, Kind::Int32)
        );
        let time = d3.variable("time").unwrap();
        assert_eq!(time.causality, Causality::Independent);
        assert_eq!(time.variability, Variability::Continuous);
        let k = d3.variable("k").unwrap();
        assert_eq!(
            (k.causality, k.variability),
            (Causality::Parameter, Variability::Discrete)
        );
        assert_eq!(d3.variable("s").unwrap().start, Some("a"));
        let u = d3.variable("u").unwrap();
        assert_eq!(
            (u.value_type, u.kind, u.type_name),
            (ValueType::Other, Kind::Other, "UInt8")
        );
        let names: Vec<&str> = d3.variables().iter().map(|v| v.name).collect();
        assert_eq!(names, ["time", "x", "k", "s", "u"]);

        assert_eq!(d2.type_word(ValueType::Int32), Some("Integer"));
        assert_eq!(d3.type_word(ValueType::Int32), Some("Int32"));
        assert_eq!(d3.type_word(ValueType::Enumeration), None);
        assert_eq!((d2.fmi_version(), d3.fmi_version()), ("2.0", "3.0"));
    }

    #[test]
    fn the_version_is_the_root_elements() {
        assert_eq!(fmi_version(XML2).unwrap(), "2.0");
        assert_eq!(fmi_version(XML3).unwrap(), "3.0");
        assert!(fmi_version("<fmiModelDescription modelName=\"M\"/>").is_err());
        assert!(fmi_version("").is_err());
    }
}
