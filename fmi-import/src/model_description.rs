//! Reading `modelDescription.xml` (FMI 2.0, Co-Simulation part only).

use std::collections::{HashMap, HashSet};
use std::str::FromStr;

use quick_xml::events::{BytesStart, Event};
use quick_xml::Reader;

use crate::Error;

/// What an importer needs from an FMI 2.0 Co-Simulation `modelDescription.xml`.
#[derive(Debug, Clone, PartialEq)]
pub struct ModelDescription {
    /// `fmiVersion`; always starts with `2.`.
    pub fmi_version: String,
    /// `modelName`.
    pub model_name: String,
    /// `guid`, to be passed to `fmi2Instantiate`.
    pub guid: String,
    /// `description`.
    pub description: Option<String>,
    /// `generationTool`.
    pub generation_tool: Option<String>,
    /// `CoSimulation/@modelIdentifier`: the binary's file stem.
    pub model_identifier: String,
    /// `CoSimulation/@needsExecutionTool`.
    pub needs_execution_tool: bool,
    /// `CoSimulation/@canHandleVariableCommunicationStepSize`.
    pub can_handle_variable_communication_step_size: bool,
    /// `CoSimulation/@canInterpolateInputs`.
    pub can_interpolate_inputs: bool,
    /// `CoSimulation/@maxOutputDerivativeOrder`.
    pub max_output_derivative_order: u32,
    /// `CoSimulation/@canRunAsynchronuously` (sic, as the standard spells it).
    pub can_run_asynchronuously: bool,
    /// `CoSimulation/@canBeInstantiatedOnlyOncePerProcess`.
    pub can_be_instantiated_only_once_per_process: bool,
    /// `CoSimulation/@canNotUseMemoryManagementFunctions`.
    pub can_not_use_memory_management_functions: bool,
    /// `CoSimulation/@canGetAndSetFMUstate`.
    pub can_get_and_set_fmu_state: bool,
    /// `CoSimulation/@canSerializeFMUstate`.
    pub can_serialize_fmu_state: bool,
    /// `CoSimulation/@providesDirectionalDerivative`.
    pub provides_directional_derivative: bool,
    /// `LogCategories/Category/@name`, in document order.
    pub log_categories: Vec<String>,
    /// `DefaultExperiment`, if present.
    pub default_experiment: Option<DefaultExperiment>,
    /// `ModelVariables/ScalarVariable`, in document order (index `i` is the
    /// variable the `ModelStructure` calls `i + 1`).
    pub variables: Vec<ScalarVariable>,
}

/// `DefaultExperiment`: every attribute is optional in FMI 2.0.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct DefaultExperiment {
    /// `startTime`.
    pub start_time: Option<f64>,
    /// `stopTime`.
    pub stop_time: Option<f64>,
    /// `tolerance`.
    pub tolerance: Option<f64>,
    /// `stepSize`.
    pub step_size: Option<f64>,
}

/// One `ScalarVariable`.
#[derive(Debug, Clone, PartialEq)]
pub struct ScalarVariable {
    /// `name`; unique within the model.
    pub name: String,
    /// `valueReference`; aliases share one.
    pub value_reference: u32,
    /// `description`.
    pub description: Option<String>,
    /// `causality` (default `local`).
    pub causality: Causality,
    /// `variability` (default `continuous`).
    pub variability: Variability,
    /// `initial`, when given explicitly.
    pub initial: Option<Initial>,
    /// Which of `Real`, `Integer`, `Boolean`, `String`, `Enumeration` it is.
    pub var_type: VarType,
    /// The `start` attribute, verbatim.
    pub start: Option<String>,
    /// `unit` of a `Real`, falling back to the unit of its `declaredType`.
    pub unit: Option<String>,
    /// `declaredType`.
    pub declared_type: Option<String>,
}

pub use fmi_sys::{Causality, Initial, VarType, Variability};

impl ModelDescription {
    /// Parses the text of a `modelDescription.xml`.
    ///
    /// Only FMI 2.0 documents with a `CoSimulation` element are accepted; a
    /// Model-Exchange-only FMU cannot be driven by this importer.
    pub fn parse(xml: &str) -> Result<ModelDescription, Error> {
        Parser::default().run(xml)
    }

    /// The value reference and type of the variable called `name`.
    pub fn vr(&self, name: &str) -> Option<(u32, VarType)> {
        self.variable(name).map(|v| (v.value_reference, v.var_type))
    }

    /// The variable called `name`.
    pub fn variable(&self, name: &str) -> Option<&ScalarVariable> {
        self.variables.iter().find(|v| v.name == name)
    }
}

/// Attributes of one element, unescaped, with the element name for messages.
struct Attributes {
    element: String,
    values: HashMap<String, String>,
}

impl Attributes {
    fn read(start: &BytesStart<'_>) -> Result<Attributes, String> {
        let element = String::from_utf8_lossy(start.name().as_ref()).into_owned();
        let mut values = HashMap::new();
        for attr in start.attributes() {
            let attr = attr.map_err(|e| format!("bad attribute in <{element}>: {e}"))?;
            let key = String::from_utf8_lossy(attr.key.as_ref()).into_owned();
            let value = attr
                .unescape_value()
                .map_err(|e| format!("bad value of {key} in <{element}>: {e}"))?
                .into_owned();
            values.insert(key, value);
        }
        Ok(Attributes { element, values })
    }

    fn opt(&self, key: &str) -> Option<String> {
        self.values.get(key).cloned()
    }

    fn req(&self, key: &str) -> Result<String, String> {
        self.opt(key)
            .ok_or_else(|| format!("<{}> lacks required attribute {key}", self.element))
    }

    fn parsed<T: FromStr>(&self, key: &str) -> Result<Option<T>, String>
    where
        T::Err: std::fmt::Display,
    {
        self.values
            .get(key)
            .map(|v| {
                v.trim()
                    .parse::<T>()
                    .map_err(|e| format!("{key}={v:?} in <{}>: {e}", self.element))
            })
            .transpose()
    }

    /// `xs:boolean` also admits `1` and `0`.
    fn flag(&self, key: &str) -> Result<bool, String> {
        match self.values.get(key).map(|v| v.trim()) {
            None => Ok(false),
            Some("true" | "1") => Ok(true),
            Some("false" | "0") => Ok(false),
            Some(other) => Err(format!(
                "{key}={other:?} in <{}> is not a boolean",
                self.element
            )),
        }
    }
}

/// A `ScalarVariable` whose type element may not have been seen yet.
struct PendingVariable {
    attrs: Attributes,
    var_type: Option<(VarType, Attributes)>,
}

#[derive(Default)]
struct Parser {
    /// Names of the currently open elements, outermost first.
    open: Vec<Vec<u8>>,
    root: Option<Attributes>,
    co_simulation: Option<Attributes>,
    default_experiment: Option<Attributes>,
    log_categories: Vec<String>,
    /// `SimpleType` name → unit of its `Real`, to resolve `declaredType`.
    type_units: HashMap<String, String>,
    current_simple_type: Option<String>,
    current_variable: Option<PendingVariable>,
    variables: Vec<ScalarVariable>,
}

impl Parser {
    fn run(mut self, xml: &str) -> Result<ModelDescription, Error> {
        let mut reader = Reader::from_str(xml);
        loop {
            let position = reader.buffer_position();
            let event = reader.read_event().map_err(|e| {
                Error::ModelDescription(format!("XML error at byte {position}: {e}"))
            })?;
            let step = match event {
                Event::Start(start) => {
                    let result = self.element(&start);
                    self.open.push(start.name().as_ref().to_vec());
                    result
                }
                Event::Empty(start) => self
                    .element(&start)
                    .and_then(|()| self.close(start.name().as_ref())),
                Event::End(end) => {
                    self.open.pop();
                    self.close(end.name().as_ref())
                }
                Event::Eof => break,
                _ => Ok(()),
            };
            step.map_err(|msg| Error::ModelDescription(format!("{msg} (near byte {position})")))?;
        }
        if !self.open.is_empty() {
            return Err(Error::ModelDescription(
                "document ends inside an open element".into(),
            ));
        }
        self.finish().map_err(Error::ModelDescription)
    }

    fn parent(&self) -> Option<&[u8]> {
        self.open.last().map(Vec::as_slice)
    }

    /// Handles an opening (or self-closing) tag; `self.open` does not include it yet.
    fn element(&mut self, start: &BytesStart<'_>) -> Result<(), String> {
        let name = start.name();
        let name = name.as_ref();
        if self.open.is_empty() {
            if self.root.is_some() {
                return Err("more than one root element".into());
            }
            if name != b"fmiModelDescription" {
                return Err(format!(
                    "root element is <{}>, not <fmiModelDescription>",
                    String::from_utf8_lossy(name)
                ));
            }
            self.root = Some(Attributes::read(start)?);
            return Ok(());
        }
        let parent = self.parent().unwrap_or_default().to_vec();
        match (parent.as_slice(), name) {
            (b"fmiModelDescription", b"CoSimulation") => {
                self.co_simulation = Some(Attributes::read(start)?);
            }
            (b"fmiModelDescription", b"DefaultExperiment") => {
                self.default_experiment = Some(Attributes::read(start)?);
            }
            (b"LogCategories", b"Category") => {
                self.log_categories
                    .push(Attributes::read(start)?.req("name")?);
            }
            (b"TypeDefinitions", b"SimpleType") => {
                self.current_simple_type = Some(Attributes::read(start)?.req("name")?);
            }
            (b"SimpleType", b"Real") => {
                if let (Some(type_name), Some(unit)) = (
                    self.current_simple_type.clone(),
                    Attributes::read(start)?.opt("unit"),
                ) {
                    self.type_units.insert(type_name, unit);
                }
            }
            (b"ModelVariables", b"ScalarVariable") => {
                self.current_variable = Some(PendingVariable {
                    attrs: Attributes::read(start)?,
                    var_type: None,
                });
            }
            (b"ScalarVariable", type_name) => {
                let var_type = match type_name {
                    b"Real" => VarType::Real,
                    b"Integer" => VarType::Integer,
                    b"Boolean" => VarType::Boolean,
                    b"String" => VarType::String,
                    b"Enumeration" => VarType::Enumeration,
                    // Annotations and vendor extensions carry nothing we use.
                    _ => return Ok(()),
                };
                let pending = self
                    .current_variable
                    .as_mut()
                    .ok_or("type element outside a ScalarVariable")?;
                if pending.var_type.is_some() {
                    return Err(format!(
                        "ScalarVariable {:?} has more than one type element",
                        pending.attrs.opt("name").unwrap_or_default()
                    ));
                }
                pending.var_type = Some((var_type, Attributes::read(start)?));
            }
            _ => {}
        }
        Ok(())
    }

    /// Handles a closing tag; `self.open` no longer includes it.
    fn close(&mut self, name: &[u8]) -> Result<(), String> {
        match (self.parent(), name) {
            (Some(b"ModelVariables"), b"ScalarVariable") => {
                let pending = self
                    .current_variable
                    .take()
                    .ok_or("unbalanced ScalarVariable")?;
                let variable = self.variable(pending)?;
                self.variables.push(variable);
            }
            (Some(b"TypeDefinitions"), b"SimpleType") => self.current_simple_type = None,
            _ => {}
        }
        Ok(())
    }

    fn variable(&self, pending: PendingVariable) -> Result<ScalarVariable, String> {
        let attrs = pending.attrs;
        let name = attrs.req("name")?;
        let (var_type, type_attrs) = pending
            .var_type
            .ok_or_else(|| format!("ScalarVariable {name:?} has no type element"))?;
        let value_reference = attrs
            .parsed::<u32>("valueReference")?
            .ok_or_else(|| format!("ScalarVariable {name:?} lacks valueReference"))?;
        let declared_type = type_attrs.opt("declaredType");
        let unit = match var_type {
            VarType::Real => type_attrs.opt("unit").or_else(|| {
                declared_type
                    .as_ref()
                    .and_then(|t| self.type_units.get(t).cloned())
            }),
            _ => None,
        };
        let in_variable = |e: String| format!("ScalarVariable {name:?}: {e}");
        Ok(ScalarVariable {
            value_reference,
            description: attrs.opt("description"),
            causality: attrs
                .parsed("causality")
                .map_err(in_variable)?
                .unwrap_or(Causality::Local),
            variability: attrs
                .parsed("variability")
                .map_err(in_variable)?
                .unwrap_or(Variability::Continuous),
            initial: attrs.parsed("initial").map_err(in_variable)?,
            var_type,
            start: type_attrs.opt("start"),
            unit,
            declared_type,
            name,
        })
    }

    fn finish(self) -> Result<ModelDescription, String> {
        let root = self.root.ok_or("document has no root element")?;
        let fmi_version = root.req("fmiVersion")?;
        if !fmi_version.starts_with("2.") {
            return Err(format!(
                "fmiVersion {fmi_version:?} is not FMI 2.x; this importer reads only FMI 2.0"
            ));
        }
        let cs = self
            .co_simulation
            .ok_or("no <CoSimulation> element: not a Co-Simulation FMU")?;
        let default_experiment = self
            .default_experiment
            .map(|de| -> Result<_, String> {
                Ok(DefaultExperiment {
                    start_time: de.parsed("startTime")?,
                    stop_time: de.parsed("stopTime")?,
                    tolerance: de.parsed("tolerance")?,
                    step_size: de.parsed("stepSize")?,
                })
            })
            .transpose()?;
        let mut seen = HashSet::new();
        for v in &self.variables {
            if !seen.insert(v.name.as_str()) {
                return Err(format!("variable name {:?} is used twice", v.name));
            }
        }
        Ok(ModelDescription {
            fmi_version,
            model_name: root.req("modelName")?,
            guid: root.req("guid")?,
            description: root.opt("description"),
            generation_tool: root.opt("generationTool"),
            model_identifier: cs.req("modelIdentifier")?,
            needs_execution_tool: cs.flag("needsExecutionTool")?,
            can_handle_variable_communication_step_size: cs
                .flag("canHandleVariableCommunicationStepSize")?,
            can_interpolate_inputs: cs.flag("canInterpolateInputs")?,
            max_output_derivative_order: cs.parsed("maxOutputDerivativeOrder")?.unwrap_or(0),
            can_run_asynchronuously: cs.flag("canRunAsynchronuously")?,
            can_be_instantiated_only_once_per_process: cs
                .flag("canBeInstantiatedOnlyOncePerProcess")?,
            can_not_use_memory_management_functions: cs
                .flag("canNotUseMemoryManagementFunctions")?,
            can_get_and_set_fmu_state: cs.flag("canGetAndSetFMUstate")?,
            can_serialize_fmu_state: cs.flag("canSerializeFMUstate")?,
            provides_directional_derivative: cs.flag("providesDirectionalDerivative")?,
            log_categories: self.log_categories,
            default_experiment,
            variables: self.variables,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const FULL: &str = r#"<?xml version="1.0" encoding="UTF-8"?>
<!-- comments and annotations are ignored -->
<fmiModelDescription fmiVersion="2.0" modelName="Knee &amp; hip"
    guid="{8c4e810f-3df3-4a00-8276-176fa3c9f000}" description="Two joints"
    generationTool="hand" variableNamingConvention="structured" numberOfEventIndicators="0">
  <CoSimulation modelIdentifier="knee_hip" needsExecutionTool="false"
      canHandleVariableCommunicationStepSize="true" canInterpolateInputs="1"
      maxOutputDerivativeOrder="2" canRunAsynchronuously="false"
      canBeInstantiatedOnlyOncePerProcess="true" canNotUseMemoryManagementFunctions="0"
      canGetAndSetFMUstate="true" canSerializeFMUstate="true"
      providesDirectionalDerivative="false">
    <SourceFiles><File name="ignored.c"/></SourceFiles>
  </CoSimulation>
  <UnitDefinitions><Unit name="rad"><BaseUnit rad="1"/></Unit></UnitDefinitions>
  <TypeDefinitions>
    <SimpleType name="Angle"><Real quantity="Angle" unit="rad"/></SimpleType>
    <SimpleType name="Mode"><Enumeration><Item name="a" value="1"/></Enumeration></SimpleType>
  </TypeDefinitions>
  <LogCategories>
    <Category name="logEvents" description="events"/>
    <Category name="logStatusError"/>
  </LogCategories>
  <DefaultExperiment startTime="0" stopTime="10.5" tolerance="1e-6" stepSize="0.001"/>
  <VendorAnnotations><Tool name="x"><Real unit="not a variable"/></Tool></VendorAnnotations>
  <ModelVariables>
    <ScalarVariable name="q" valueReference="0" description="knee angle"
        causality="output" variability="continuous" initial="exact">
      <Real declaredType="Angle" start="0.25"/>
      <Annotations><Tool name="t"><Integer/></Tool></Annotations>
    </ScalarVariable>
    <ScalarVariable name="tau" valueReference="1" causality="input">
      <Real unit="N.m" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="k" valueReference="2" causality="parameter" variability="fixed" initial="approx">
      <Integer start="-3"/>
    </ScalarVariable>
    <ScalarVariable name="on" valueReference="3" causality="parameter" variability="tunable">
      <Boolean start="true"/>
    </ScalarVariable>
    <ScalarVariable name="label" valueReference="4" causality="calculatedParameter" variability="constant" initial="calculated">
      <String start="a &lt;b&gt;"/>
    </ScalarVariable>
    <ScalarVariable name="mode" valueReference="5" variability="discrete">
      <Enumeration declaredType="Mode" start="1"/>
    </ScalarVariable>
    <ScalarVariable name="time" valueReference="6" causality="independent"><Real/></ScalarVariable>
    <ScalarVariable name="q_alias" valueReference="0" causality="local"><Real declaredType="Angle" unit="deg"/></ScalarVariable>
  </ModelVariables>
  <ModelStructure><Outputs><Unknown index="1"/></Outputs></ModelStructure>
</fmiModelDescription>
"#;

    #[test]
    fn reads_every_attribute() {
        let md = ModelDescription::parse(FULL).unwrap();
        assert_eq!(md.fmi_version, "2.0");
        assert_eq!(md.model_name, "Knee & hip");
        assert_eq!(md.guid, "{8c4e810f-3df3-4a00-8276-176fa3c9f000}");
        assert_eq!(md.description.as_deref(), Some("Two joints"));
        assert_eq!(md.generation_tool.as_deref(), Some("hand"));
        assert_eq!(md.model_identifier, "knee_hip");
        assert!(!md.needs_execution_tool);
        assert!(md.can_handle_variable_communication_step_size);
        assert!(md.can_interpolate_inputs);
        assert_eq!(md.max_output_derivative_order, 2);
        assert!(!md.can_run_asynchronuously);
        assert!(md.can_be_instantiated_only_once_per_process);
        assert!(!md.can_not_use_memory_management_functions);
        assert!(md.can_get_and_set_fmu_state);
        assert!(md.can_serialize_fmu_state);
        assert!(!md.provides_directional_derivative);
        assert_eq!(md.log_categories, ["logEvents", "logStatusError"]);
        assert_eq!(
            md.default_experiment,
            Some(DefaultExperiment {
                start_time: Some(0.0),
                stop_time: Some(10.5),
                tolerance: Some(1e-6),
                step_size: Some(0.001),
            })
        );

        let names: Vec<_> = md.variables.iter().map(|v| v.name.as_str()).collect();
        assert_eq!(
            names,
            ["q", "tau", "k", "on", "label", "mode", "time", "q_alias"]
        );
        assert_eq!(
            md.variables[0],
            ScalarVariable {
                name: "q".into(),
                value_reference: 0,
                description: Some("knee angle".into()),
                causality: Causality::Output,
                variability: Variability::Continuous,
                initial: Some(Initial::Exact),
                var_type: VarType::Real,
                start: Some("0.25".into()),
                unit: Some("rad".into()),
                declared_type: Some("Angle".into()),
            }
        );
        let tau = md.variable("tau").unwrap();
        assert_eq!(tau.causality, Causality::Input);
        assert_eq!(tau.unit.as_deref(), Some("N.m"));
        assert_eq!(tau.initial, None);
        let k = md.variable("k").unwrap();
        assert_eq!(
            (k.var_type, k.causality, k.variability, k.initial),
            (
                VarType::Integer,
                Causality::Parameter,
                Variability::Fixed,
                Some(Initial::Approx)
            )
        );
        assert_eq!(k.start.as_deref(), Some("-3"));
        assert_eq!(k.unit, None);
        let on = md.variable("on").unwrap();
        assert_eq!(
            (on.var_type, on.variability),
            (VarType::Boolean, Variability::Tunable)
        );
        let label = md.variable("label").unwrap();
        assert_eq!(
            (
                label.var_type,
                label.causality,
                label.variability,
                label.initial
            ),
            (
                VarType::String,
                Causality::CalculatedParameter,
                Variability::Constant,
                Some(Initial::Calculated)
            )
        );
        assert_eq!(label.start.as_deref(), Some("a <b>"));
        let mode = md.variable("mode").unwrap();
        assert_eq!(
            (mode.var_type, mode.causality, mode.variability),
            (
                VarType::Enumeration,
                Causality::Local,
                Variability::Discrete
            )
        );
        assert_eq!(mode.declared_type.as_deref(), Some("Mode"));
        let time = md.variable("time").unwrap();
        assert_eq!(
            (time.causality, time.start.as_deref(), time.unit.as_deref()),
            (Causality::Independent, None, None)
        );
        // An explicit unit wins over the declared type's.
        assert_eq!(md.variable("q_alias").unwrap().unit.as_deref(), Some("deg"));

        assert_eq!(md.vr("tau"), Some((1, VarType::Real)));
        assert_eq!(md.vr("label"), Some((4, VarType::String)));
        assert_eq!(md.vr("q_alias"), Some((0, VarType::Real)));
        assert_eq!(md.vr("nope"), None);
    }

    #[test]
    fn optional_parts_may_be_absent() {
        let md = ModelDescription::parse(
            r#"<fmiModelDescription fmiVersion="2.0" modelName="m" guid="g">
                 <CoSimulation modelIdentifier="m"/>
                 <DefaultExperiment stopTime="2"/>
               </fmiModelDescription>"#,
        )
        .unwrap();
        assert_eq!(md.description, None);
        assert!(!md.can_get_and_set_fmu_state);
        assert_eq!(md.max_output_derivative_order, 0);
        assert!(md.variables.is_empty() && md.log_categories.is_empty());
        assert_eq!(
            md.default_experiment,
            Some(DefaultExperiment {
                stop_time: Some(2.0),
                ..DefaultExperiment::default()
            })
        );
    }

    fn error_of(xml: &str) -> String {
        match ModelDescription::parse(xml) {
            Err(Error::ModelDescription(msg)) => msg,
            other => panic!("expected a model description error, got {other:?}"),
        }
    }

    /// `FULL` with one piece of text replaced, which must really be there.
    fn full_with(from: &str, to: &str) -> String {
        assert!(FULL.contains(from), "{from:?} not in the fixture");
        FULL.replacen(from, to, 1)
    }

    #[test]
    fn malformed_xml_is_an_error() {
        assert!(
            error_of("<fmiModelDescription fmiVersion=\"2.0\"><CoSimulation>")
                .contains("ends inside")
        );
        assert!(
            error_of(&full_with("</ModelVariables>", "</ModelVariable>")).contains("XML error")
        );
        assert!(error_of(&full_with("guid=\"{", "guid={")).contains("XML error"));
        assert!(error_of("").contains("no root element"));
    }

    #[test]
    fn fmi_violations_are_errors() {
        let cases = [
            (
                full_with("<fmiModelDescription", "<fmiModel"),
                "root element",
            ),
            (
                full_with("fmiVersion=\"2.0\"", "fmiVersion=\"3.0\""),
                "not FMI 2",
            ),
            (full_with(" guid=", " guide="), "guid"),
            (
                full_with(
                    "<CoSimulation modelIdentifier",
                    "<ModelExchange modelIdentifier",
                )
                .replacen("</CoSimulation>", "</ModelExchange>", 1),
                "not a Co-Simulation FMU",
            ),
            (
                full_with("modelIdentifier=\"knee_hip\"", ""),
                "modelIdentifier",
            ),
            (
                full_with(
                    "canSerializeFMUstate=\"true\"",
                    "canSerializeFMUstate=\"yes\"",
                ),
                "not a boolean",
            ),
            (
                full_with(
                    "maxOutputDerivativeOrder=\"2\"",
                    "maxOutputDerivativeOrder=\"-1\"",
                ),
                "maxOutputDerivativeOrder",
            ),
            (
                full_with("stopTime=\"10.5\"", "stopTime=\"soon\""),
                "stopTime",
            ),
            (
                full_with("causality=\"input\"", "causality=\"inputs\""),
                "unknown causality",
            ),
            (
                full_with("variability=\"fixed\"", "variability=\"frozen\""),
                "unknown variability",
            ),
            (
                full_with("initial=\"approx\"", "initial=\"guess\""),
                "unknown initial",
            ),
            (
                full_with("name=\"tau\" valueReference=\"1\"", "name=\"tau\""),
                "valueReference",
            ),
            (
                full_with("valueReference=\"1\"", "valueReference=\"one\""),
                "valueReference",
            ),
            (full_with("<Integer start=\"-3\"/>", ""), "no type element"),
            (
                full_with("<Boolean start=\"true\"/>", "<Boolean/><Integer/>"),
                "more than one type",
            ),
            (full_with("name=\"label\"", "name=\"k\""), "used twice"),
            (
                full_with("<Category name=\"logStatusError\"/>", "<Category/>"),
                "name",
            ),
        ];
        for (xml, expected) in cases {
            let msg = error_of(&xml);
            assert!(
                msg.contains(expected),
                "{msg:?} should mention {expected:?}"
            );
        }
    }
}
