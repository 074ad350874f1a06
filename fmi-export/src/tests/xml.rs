//! modelDescription.xml, parsed back: well-formed, indices and dependencies right, start
//! values equal to the getters; the GUID; documentation/index.html.

use super::fixture::{Broken, Gain, Lag, FIXTURE_TOOL};
use crate::describe::{check_variables, guid, model_description, Guid};
use crate::documentation_html;
use crate::model::FmuModel;
use crate::variables::{Access, Causality};
use crate::xml::format_real;
use quick_xml::events::{BytesStart, Event};
use quick_xml::Reader;
use std::collections::BTreeMap;

#[derive(Debug, Default)]
struct Node {
    name: String,
    attrs: BTreeMap<String, String>,
    children: Vec<Node>,
}

impl Node {
    fn from(e: &BytesStart<'_>) -> Node {
        let attrs = e
            .attributes()
            .map(|a| {
                let a = a.expect("well-formed attribute");
                (
                    String::from_utf8(a.key.as_ref().to_vec()).unwrap(),
                    a.unescape_value().expect("escaped value").into_owned(),
                )
            })
            .collect();
        Node {
            name: String::from_utf8(e.name().as_ref().to_vec()).unwrap(),
            attrs,
            children: Vec::new(),
        }
    }

    fn child(&self, name: &str) -> Option<&Node> {
        self.children.iter().find(|c| c.name == name)
    }

    fn attr(&self, name: &str) -> Option<&str> {
        self.attrs.get(name).map(String::as_str)
    }
}

/// Parses the whole document into a tree; panics on anything that is not well-formed.
fn parse(xml: &str) -> Node {
    let mut reader = Reader::from_str(xml);
    reader.config_mut().trim_text(true);
    let mut stack = vec![Node::default()];
    loop {
        match reader.read_event().expect("well-formed XML") {
            Event::Start(e) => stack.push(Node::from(&e)),
            Event::Empty(e) => stack.last_mut().unwrap().children.push(Node::from(&e)),
            Event::End(_) => {
                let done = stack.pop().unwrap();
                stack.last_mut().expect("balanced").children.push(done);
            }
            Event::Eof => break,
            Event::Decl(_) => {}
            other => panic!("unexpected content {other:?}"),
        }
    }
    assert_eq!(stack.len(), 1, "unclosed elements");
    let mut root = stack.pop().unwrap();
    assert_eq!(root.children.len(), 1, "one root element");
    root.children.pop().unwrap()
}

fn lag_xml() -> Node {
    parse(&model_description::<Lag>().expect("the fixture's table is valid"))
}

#[test]
fn header_and_capabilities() {
    let root = lag_xml();
    assert_eq!(root.name, "fmiModelDescription");
    assert_eq!(root.attr("fmiVersion"), Some("2.0"));
    assert_eq!(root.attr("guid"), Some(guid::<Lag>()));
    assert_eq!(root.attr("description"), Some(Lag::INFO.description));
    assert_eq!(root.attr("generationTool"), Some(FIXTURE_TOOL));
    assert_eq!(root.attr("variableNamingConvention"), Some("flat"));
    assert_eq!(root.attr("generationDateAndTime"), None);
    let cs = root.child("CoSimulation").unwrap();
    assert_eq!(cs.attr("modelIdentifier"), Some("Lag"));
    assert_eq!(cs.attr("canGetAndSetFMUstate"), Some("true"));
    assert_eq!(cs.attr("canNotUseMemoryManagementFunctions"), Some("true"));
    assert_eq!(
        cs.attr("canHandleVariableCommunicationStepSize"),
        Some("true")
    );
    let gain = parse(&model_description::<Gain>().unwrap());
    let cs = gain.child("CoSimulation").unwrap();
    assert_eq!(cs.attr("canGetAndSetFMUstate"), Some("false"));
    assert_eq!(
        cs.attr("canHandleVariableCommunicationStepSize"),
        Some("false")
    );
    assert!(
        gain.child("UnitDefinitions").is_none(),
        "no empty UnitDefinitions"
    );
}

#[test]
fn elements_come_in_schema_order() {
    let order: Vec<String> = lag_xml().children.iter().map(|c| c.name.clone()).collect();
    assert_eq!(
        order,
        [
            "CoSimulation",
            "UnitDefinitions",
            "LogCategories",
            "DefaultExperiment",
            "ModelVariables",
            "ModelStructure"
        ]
    );
}

#[test]
fn units_and_log_categories() {
    let root = lag_xml();
    let units = root.child("UnitDefinitions").unwrap();
    let newton = units
        .children
        .iter()
        .find(|u| u.attr("name") == Some("N"))
        .unwrap();
    let base = newton.child("BaseUnit").unwrap();
    assert_eq!(base.attrs.len(), 3);
    assert_eq!(
        (base.attr("kg"), base.attr("m"), base.attr("s")),
        (Some("1"), Some("1"), Some("-2"))
    );
    let one = units
        .children
        .iter()
        .find(|u| u.attr("name") == Some("1"))
        .unwrap();
    assert!(one.child("BaseUnit").unwrap().attrs.is_empty());
    let categories: Vec<&str> = root
        .child("LogCategories")
        .unwrap()
        .children
        .iter()
        .map(|c| c.attr("name").unwrap())
        .collect();
    assert_eq!(
        categories,
        [
            "logEvents",
            "logStatusWarning",
            "logStatusError",
            "logStatusFatal",
            "logAll"
        ]
    );
    // The events are the model's to describe; the statuses are said in neither version's
    // names, since the FMI 3.0 description lists the same categories.
    let descriptions: Vec<&str> = root
        .child("LogCategories")
        .unwrap()
        .children
        .iter()
        .map(|c| c.attr("description").unwrap())
        .collect();
    assert_eq!(descriptions[0], Lag::INFO.events);
    assert!(
        descriptions.iter().all(|d| !d.contains("fmi2")),
        "{descriptions:?}"
    );
}

#[test]
fn variables_have_index_order_value_references_and_exact_start_values() {
    let root = lag_xml();
    let svs = &root.child("ModelVariables").unwrap().children;
    let table = Lag::VARIABLES;
    assert_eq!(svs.len(), table.len());
    let model = Lag::instantiate(None).unwrap();
    for (i, (sv, var)) in svs.iter().zip(table).enumerate() {
        assert_eq!(sv.attr("name"), Some(var.name));
        assert_eq!(sv.attr("valueReference"), Some(i.to_string().as_str()));
        assert_eq!(sv.attr("causality"), Some(var.causality.xml_name()));
        assert_eq!(sv.attr("variability"), Some(var.variability.xml_name()));
        assert_eq!(sv.attr("initial"), var.initial.map(|x| x.xml_name()));
        let typed = &sv.children[0];
        assert_eq!(typed.name, var.var_type().xml_name());
        assert_eq!(typed.attr("unit"), var.unit);
        let start = typed.attr("start");
        assert_eq!(start.is_some(), var.has_start(), "{}", var.name);
        let Some(start) = start else { continue };
        match &var.access {
            Access::Real(get, _) => {
                let parsed: f64 = start.parse().unwrap();
                assert_eq!(parsed.to_bits(), get(&model).to_bits(), "{}", var.name);
            }
            Access::Integer(get, _) => assert_eq!(start.parse::<i32>().unwrap(), get(&model)),
            Access::Boolean(get, _) => {
                assert_eq!(start, if get(&model) { "true" } else { "false" })
            }
            Access::String(get, _) => assert_eq!(start, get(&model)),
        }
    }
    let u = &svs[0];
    assert_eq!(
        u.attr("description"),
        Some("input \"u\" & <friends>\nsecond line")
    );
    let n_sub = &svs[4].children[0];
    assert_eq!(
        (n_sub.attr("min"), n_sub.attr("max")),
        (Some("1"), Some("100"))
    );
}

#[test]
fn outputs_list_every_output_with_its_direct_dependencies() {
    let root = lag_xml();
    let structure = root.child("ModelStructure").unwrap();
    let outputs = &structure.child("Outputs").unwrap().children;
    let table = Lag::VARIABLES;
    let expected: Vec<String> = table
        .iter()
        .enumerate()
        .filter(|(_, v)| v.causality == Causality::Output)
        .map(|(i, _)| (i + 1).to_string())
        .collect();
    let indices: Vec<&str> = outputs.iter().map(|u| u.attr("index").unwrap()).collect();
    assert_eq!(indices, expected);
    let by_name = |name: &str| {
        let index = table.iter().position(|v| v.name == name).unwrap() + 1;
        outputs
            .iter()
            .find(|u| u.attr("index") == Some(index.to_string().as_str()))
            .unwrap()
    };
    let y = by_name("y");
    assert_eq!(
        y.attr("dependencies"),
        Some(""),
        "y depends on no input directly"
    );
    assert_eq!(y.attr("dependenciesKind"), None);
    let y_ff = by_name("y_ff");
    assert_eq!(
        y_ff.attr("dependencies"),
        Some("1"),
        "u is ModelVariables index 1"
    );
    assert_eq!(y_ff.attr("dependenciesKind"), Some("dependent"));
    let count = by_name("count");
    assert_eq!(
        count.attr("dependencies"),
        None,
        "undeclared: depends on all"
    );

    let gain = parse(&model_description::<Gain>().unwrap());
    let outputs = &gain
        .child("ModelStructure")
        .unwrap()
        .child("Outputs")
        .unwrap()
        .children;
    assert_eq!(outputs[0].attr("index"), Some("2"));
    assert_eq!(outputs[0].attr("dependencies"), Some("1"));
}

#[test]
fn initial_unknowns_are_what_fmi_2_and_fmpy_demand() {
    let root = lag_xml();
    let unknowns = &root
        .child("ModelStructure")
        .unwrap()
        .child("InitialUnknowns")
        .unwrap()
        .children;
    let names: Vec<&str> = unknowns
        .iter()
        .map(|u| Lag::VARIABLES[u.attr("index").unwrap().parse::<usize>().unwrap() - 1].name)
        .collect();
    // Outputs with initial calculated (y explicitly, y_ff and count by default) and the
    // calculated parameter; not the constant output `order` (initial exact).
    assert_eq!(names, ["y", "y_ff", "count", "rate"]);
}

#[test]
fn the_description_is_deterministic() {
    assert_eq!(model_description::<Lag>(), model_description::<Lag>());
}

#[test]
fn reals_are_written_so_they_parse_back_exactly() {
    for v in [
        0.1,
        -0.0,
        1e-7,
        123456.789,
        1e300,
        -2.5e-300,
        5e-324,
        f64::MAX,
        std::f64::consts::PI,
        7.0 * std::f64::consts::PI / 36.0,
    ] {
        let text = format_real(v);
        assert_eq!(
            text.parse::<f64>().unwrap().to_bits(),
            v.to_bits(),
            "{text}"
        );
        assert!(!text.contains("inf") && !text.contains("NaN"));
    }
}

#[test]
fn guids_are_well_formed_stable_and_distinct() {
    let g = guid::<Lag>();
    assert_eq!(g.len(), 38);
    let inner = &g[1..37];
    assert!(g.starts_with('{') && g.ends_with('}'));
    let groups: Vec<usize> = inner.split('-').map(str::len).collect();
    assert_eq!(groups, [8, 4, 4, 4, 12]);
    assert!(inner
        .chars()
        .all(|c| c == '-' || c.is_ascii_hexdigit() && !c.is_ascii_uppercase()));
    assert_eq!(&inner[14..15], "8", "version 8 UUID");
    assert_eq!(guid::<Lag>(), g);
    assert_ne!(guid::<Gain>(), g);
    assert_ne!(guid::<Broken>(), g);
    // The product's name is part of the GUID: another product's model with the same
    // interface gets another GUID.
    let other = Guid::of("another product", "Lag", Lag::VARIABLES);
    assert_ne!(other.as_str(), g);
    let same = Guid::of(FIXTURE_TOOL, "Lag", Lag::VARIABLES);
    assert_eq!(same.as_str(), g);
}

#[test]
fn a_broken_table_is_refused_with_every_problem_named() {
    let problems = check_variables::<Broken>().unwrap_err();
    for needle in [
        "modelIdentifier \"Broken model\" is not a C identifier",
        "DefaultExperiment",
        "\"dup\" is not unique",
        "\"dup\": causality input with variability fixed is not allowed",
        "\"int_continuous\": a non-Real variable cannot be continuous",
        "\"unknown_unit\": unit \"furlong\" is not in the model's unit table",
        "\"param_calculated\": initial=\"calculated\" is not allowed",
        "\"input_without_setter\": causality input needs a setter",
        "\"min_above_max\": min 2 > max 1",
        "depends_on names \"dup_missing\", which is not an input",
    ] {
        assert!(
            problems.contains(needle),
            "missing {needle:?} in {problems}"
        );
    }
    assert!(model_description::<Broken>().is_err());
    assert!(check_variables::<Lag>().is_ok());
    assert!(check_variables::<Gain>().is_ok());
}

#[test]
fn documentation_lists_every_variable_escaped() {
    let html = documentation_html::<Lag>("<p>Prose by the <em>model</em> author.</p>");
    assert!(html.starts_with("<!DOCTYPE html>"));
    assert!(
        html.contains("<p>Prose by the <em>model</em> author.</p>"),
        "prose as given"
    );
    assert!(html.contains("First-order lag &lt;test fixture&gt; &amp; friends"));
    assert!(html.contains("input &quot;u&quot; &amp; &lt;friends&gt;"));
    for var in Lag::VARIABLES {
        assert!(
            html.contains(&format!("<tr><td>{}</td>", var.name)),
            "{}",
            var.name
        );
    }
    assert!(html.contains("<td class=\"num\">0.5</td>"), "start of T");
    assert!(html.contains(guid::<Lag>()));
}
