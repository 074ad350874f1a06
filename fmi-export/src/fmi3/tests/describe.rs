//! The FMI 3.0 modelDescription.xml of the fixtures.

use crate::fmi3::model_description;
use crate::tests::fixture::{Gain, Lag};

#[test]
fn the_description_is_fmi3_with_the_token_time_and_typed_elements() {
    let xml = model_description::<Lag>().unwrap();
    assert!(xml.contains(r#"fmiVersion="3.0""#), "{xml}");
    let token = format!(r#"instantiationToken="{}""#, crate::guid::<Lag>());
    assert!(xml.contains(&token), "{xml}");
    let tool = format!(
        r#"generationTool="{}""#,
        crate::tests::fixture::FIXTURE_TOOL
    );
    assert!(xml.contains(&tool), "{xml}");
    assert!(
        xml.contains(r#"<CoSimulation modelIdentifier="Lag""#),
        "{xml}"
    );
    assert!(xml.contains(r#"hasEventMode="false""#), "{xml}");
    assert!(
        xml.contains(r#"providesIntermediateUpdate="false""#),
        "{xml}"
    );
    let n = crate::tests::fixture::registry().len();
    assert!(n > 0);
    let time = format!(
        r#"<Float64 name="time" valueReference="{}""#,
        <Lag as crate::model::FmuModel>::VARIABLES.len()
    );
    assert!(xml.contains(&time), "{xml}");
    assert!(xml.contains(r#"causality="independent" variability="continuous""#));
    assert!(xml.contains("<Start value=\"lag\"/>"), "{xml}");
    assert!(xml.contains("<Int32 "), "{xml}");
    assert!(xml.contains("<Boolean "), "{xml}");
    assert!(xml.contains("<Output valueReference="), "{xml}");
    assert!(!xml.contains("ScalarVariable"), "{xml}");
    assert!(model_description::<Gain>().is_ok());
}

#[test]
fn the_description_parses_and_every_value_reference_is_unique() {
    let xml = model_description::<Lag>().unwrap();
    let mut reader = quick_xml::Reader::from_str(&xml);
    let mut vrs = std::collections::BTreeSet::new();
    let mut in_variables = false;
    loop {
        match reader.read_event().unwrap() {
            quick_xml::events::Event::Eof => break,
            quick_xml::events::Event::Start(e) | quick_xml::events::Event::Empty(e) => {
                let name = String::from_utf8_lossy(e.name().as_ref()).into_owned();
                if name == "ModelVariables" {
                    in_variables = true;
                }
                if in_variables && name != "Start" && name != "ModelVariables" {
                    let vr = e
                        .try_get_attribute("valueReference")
                        .unwrap()
                        .unwrap_or_else(|| panic!("{name} has no valueReference"));
                    assert!(
                        vrs.insert(vr.value.into_owned()),
                        "a duplicate value reference"
                    );
                }
            }
            quick_xml::events::Event::End(e) if e.name().as_ref() == b"ModelVariables" => {
                in_variables = false;
            }
            _ => {}
        }
    }
    assert_eq!(
        vrs.len(),
        <Lag as crate::model::FmuModel>::VARIABLES.len() + 1
    );
}
