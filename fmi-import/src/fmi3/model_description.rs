//! Reading an FMI 3.0 `modelDescription.xml`, minimally: what instantiating a Co-Simulation
//! FMU and addressing its variables needs.

use quick_xml::events::{BytesStart, Event};
use quick_xml::Reader;

use crate::{DefaultExperiment, Error};

/// The type element of an FMI 3.0 variable.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum VarType3 {
    /// `<Float64>`.
    Float64,
    /// `<Int32>`.
    Int32,
    /// `<Boolean>`.
    Boolean,
    /// `<String>`.
    String,
    /// Any other type element (`Float32`, `Int8`, …, `Enumeration`, `Binary`, `Clock`), by name.
    Other(String),
}

impl VarType3 {
    fn from_element(name: &str) -> VarType3 {
        match name {
            "Float64" => VarType3::Float64,
            "Int32" => VarType3::Int32,
            "Boolean" => VarType3::Boolean,
            "String" => VarType3::String,
            other => VarType3::Other(other.to_owned()),
        }
    }
}

/// One variable of `ModelVariables`.
#[derive(Debug, Clone, PartialEq)]
pub struct Variable3 {
    /// `name`.
    pub name: String,
    /// `valueReference`.
    pub value_reference: u32,
    /// The element's name, as a type.
    pub var_type: VarType3,
    /// `causality`, as written (`local` when absent, as the standard defaults it).
    pub causality: String,
    /// `variability`, as written (when absent, as the standard defaults it: `continuous` for
    /// `Float32` and `Float64`, `discrete` for every other type).
    pub variability: String,
    /// `description`.
    pub description: Option<String>,
    /// The `start` attribute, verbatim; for a `String` or `Binary`, which give theirs in
    /// `<Start value="…"/>` elements, the first one's value.
    pub start: Option<String>,
}

/// What an importer needs from an FMI 3.0 Co-Simulation `modelDescription.xml`.
#[derive(Debug, Clone, PartialEq)]
pub struct ModelDescription3 {
    /// `fmiVersion`; always starts with `3.`.
    pub fmi_version: String,
    /// `modelName`.
    pub model_name: String,
    /// `instantiationToken`, to be passed to `fmi3InstantiateCoSimulation`.
    pub instantiation_token: String,
    /// `CoSimulation/@modelIdentifier`: the binary's file stem.
    pub model_identifier: String,
    /// `DefaultExperiment`, if present.
    pub default_experiment: Option<DefaultExperiment>,
    /// `ModelVariables`, in document order.
    pub variables: Vec<Variable3>,
}

fn bad(message: impl Into<String>) -> Error {
    Error::ModelDescription(message.into())
}

/// The attributes of an element, unescaped, as (name, value).
fn attributes(start: &BytesStart<'_>) -> Result<Vec<(String, String)>, Error> {
    start
        .attributes()
        .map(|a| {
            let a = a.map_err(|e| bad(e.to_string()))?;
            let key = String::from_utf8_lossy(a.key.as_ref()).into_owned();
            let value = a.unescape_value().map_err(|e| bad(e.to_string()))?;
            Ok((key, value.into_owned()))
        })
        .collect()
}

fn find<'a>(attrs: &'a [(String, String)], key: &str) -> Option<&'a str> {
    attrs
        .iter()
        .find(|(k, _)| k == key)
        .map(|(_, v)| v.as_str())
}

fn required(attrs: &[(String, String)], element: &str, key: &str) -> Result<String, Error> {
    find(attrs, key)
        .map(str::to_owned)
        .ok_or_else(|| bad(format!("<{element}> lacks {key}")))
}

fn number<T: std::str::FromStr>(
    attrs: &[(String, String)],
    element: &str,
    key: &str,
) -> Result<Option<T>, Error> {
    find(attrs, key)
        .map(|v| {
            v.trim()
                .parse()
                .map_err(|_| bad(format!("<{element}> {key}=\"{v}\" is not a number")))
        })
        .transpose()
}

impl ModelDescription3 {
    /// Parses the XML text. Fails on malformed XML, on an `fmiVersion` other than 3.x, and on
    /// a missing `instantiationToken`, `CoSimulation` element or variable attribute.
    pub fn parse(xml: &str) -> Result<ModelDescription3, Error> {
        let mut reader = Reader::from_str(xml);
        let mut open: Vec<String> = Vec::new();
        let mut md: Option<ModelDescription3> = None;
        let mut model_identifier = None;
        loop {
            let event = reader.read_event().map_err(|e| bad(e.to_string()))?;
            let (start, empty) = match &event {
                Event::Start(s) => (s, false),
                Event::Empty(s) => (s, true),
                Event::End(_) => {
                    open.pop();
                    continue;
                }
                Event::Eof => break,
                _ => continue,
            };
            let name = String::from_utf8_lossy(start.name().as_ref()).into_owned();
            let attrs = attributes(start)?;
            let parent = open.last().map(String::as_str);
            match (parent, name.as_str()) {
                (None, "fmiModelDescription") => {
                    let fmi_version = required(&attrs, &name, "fmiVersion")?;
                    if !fmi_version.starts_with("3.") {
                        return Err(bad(format!(
                            "fmiVersion {fmi_version} is not FMI 3.0 (an FMI 2.0 FMU is read \
                             with Fmu::unpack)"
                        )));
                    }
                    md = Some(ModelDescription3 {
                        fmi_version,
                        model_name: required(&attrs, &name, "modelName")?,
                        instantiation_token: required(&attrs, &name, "instantiationToken")?,
                        model_identifier: String::new(),
                        default_experiment: None,
                        variables: Vec::new(),
                    });
                }
                (None, other) => {
                    return Err(bad(format!(
                        "the root element is <{other}>, not <fmiModelDescription>"
                    )))
                }
                (Some("fmiModelDescription"), "CoSimulation") => {
                    model_identifier = Some(required(&attrs, &name, "modelIdentifier")?);
                }
                (Some("fmiModelDescription"), "DefaultExperiment") => {
                    let experiment = DefaultExperiment {
                        start_time: number(&attrs, &name, "startTime")?,
                        stop_time: number(&attrs, &name, "stopTime")?,
                        tolerance: number(&attrs, &name, "tolerance")?,
                        step_size: number(&attrs, &name, "stepSize")?,
                    };
                    if let Some(md) = md.as_mut() {
                        md.default_experiment = Some(experiment);
                    }
                }
                (Some("ModelVariables"), element) => {
                    let variable = Variable3 {
                        name: required(&attrs, element, "name")?,
                        value_reference: number(&attrs, element, "valueReference")?
                            .ok_or_else(|| bad(format!("<{element}> lacks valueReference")))?,
                        var_type: VarType3::from_element(element),
                        causality: find(&attrs, "causality").unwrap_or("local").to_owned(),
                        variability: find(&attrs, "variability")
                            .unwrap_or(match element {
                                "Float32" | "Float64" => "continuous",
                                _ => "discrete",
                            })
                            .to_owned(),
                        description: find(&attrs, "description").map(str::to_owned),
                        start: find(&attrs, "start").map(str::to_owned),
                    };
                    if let Some(md) = md.as_mut() {
                        md.variables.push(variable);
                    }
                }
                // A String's or a Binary's start: `<Start value>` inside the variable.
                (Some(_), "Start")
                    if open.len() >= 2 && open[open.len() - 2] == "ModelVariables" =>
                {
                    let last = md.as_mut().and_then(|md| md.variables.last_mut());
                    if let Some(v) = last.filter(|v| v.start.is_none()) {
                        v.start = find(&attrs, "value").map(str::to_owned);
                    }
                }
                _ => {}
            }
            if !empty {
                open.push(name);
            }
        }
        let mut md = md.ok_or_else(|| bad("no <fmiModelDescription> element"))?;
        md.model_identifier = model_identifier
            .ok_or_else(|| bad("no <CoSimulation> element: not a Co-Simulation FMU"))?;
        Ok(md)
    }

    /// The variable called `name`.
    pub fn variable(&self, name: &str) -> Option<&Variable3> {
        self.variables.iter().find(|v| v.name == name)
    }

    /// The value reference and type of the variable called `name`.
    pub fn vr(&self, name: &str) -> Option<(u32, VarType3)> {
        self.variable(name)
            .map(|v| (v.value_reference, v.var_type.clone()))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const XML: &str = r#"<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="3.0" modelName="M" instantiationToken="{abc}">
  <CoSimulation modelIdentifier="m_id" canGetAndSetFMUState="true"/>
  <LogCategories><Category name="logEvents"/></LogCategories>
  <DefaultExperiment startTime="0" stopTime="2.5" stepSize="0.001"/>
  <ModelVariables>
    <Float64 name="time" valueReference="4" causality="independent"/>
    <Float64 name="x" valueReference="0" causality="input" start="1"/>
    <Int32 name="n" valueReference="1" causality="output"/>
    <Boolean name="b" valueReference="2"/>
    <String name="s" valueReference="3" causality="parameter"><Start value="a&amp;b"/></String>
    <UInt8 name="u" valueReference="5"/>
  </ModelVariables>
  <ModelStructure><Output valueReference="1"/></ModelStructure>
</fmiModelDescription>"#;

    #[test]
    fn reads_the_token_the_identifier_and_the_variables() {
        let md = ModelDescription3::parse(XML).unwrap();
        assert_eq!(md.fmi_version, "3.0");
        assert_eq!(md.model_name, "M");
        assert_eq!(md.instantiation_token, "{abc}");
        assert_eq!(md.model_identifier, "m_id");
        let exp = md.default_experiment.unwrap();
        assert_eq!((exp.stop_time, exp.step_size), (Some(2.5), Some(0.001)));
        let names: Vec<&str> = md.variables.iter().map(|v| v.name.as_str()).collect();
        assert_eq!(names, ["time", "x", "n", "b", "s", "u"]);
        assert_eq!(md.vr("x"), Some((0, VarType3::Float64)));
        assert_eq!(md.vr("n"), Some((1, VarType3::Int32)));
        assert_eq!(md.vr("b"), Some((2, VarType3::Boolean)));
        assert_eq!(md.vr("s"), Some((3, VarType3::String)));
        assert_eq!(md.vr("u"), Some((5, VarType3::Other("UInt8".into()))));
        assert_eq!(md.variable("b").unwrap().causality, "local");
        assert_eq!(md.variable("time").unwrap().causality, "independent");
        assert_eq!(md.vr("nope"), None);
        let x = md.variable("x").unwrap();
        assert_eq!(
            (x.variability.as_str(), x.start.as_deref()),
            ("continuous", Some("1"))
        );
        let s = md.variable("s").unwrap();
        assert_eq!(
            (s.variability.as_str(), s.start.as_deref()),
            ("discrete", Some("a&b"))
        );
        assert_eq!(md.variable("time").unwrap().description, None);
        assert_eq!(md.variable("n").unwrap().start, None);
    }

    #[test]
    fn refuses_what_is_not_an_fmi3_co_simulation_description() {
        let fmi2 = XML.replace("fmiVersion=\"3.0\"", "fmiVersion=\"2.0\"");
        assert!(ModelDescription3::parse(&fmi2).is_err());
        let no_cs = XML.replace(
            "<CoSimulation modelIdentifier",
            "<ModelExchange modelIdentifier",
        );
        assert!(ModelDescription3::parse(&no_cs).is_err());
        let no_vr = XML.replace("valueReference=\"2\"", "");
        assert!(ModelDescription3::parse(&no_vr).is_err());
        let no_token = XML.replace("instantiationToken", "guid");
        assert!(ModelDescription3::parse(&no_token).is_err());
        assert!(ModelDescription3::parse("<fmiModelDescription").is_err());
    }
}
