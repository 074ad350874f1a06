//! `RehabSystem.ssp`: the closed loop as one SSP 1.0 package, so that SSP tools open it in one
//! file. It holds both FMUs in `resources/`, their connections per the interface contract (the
//! leg's `q* dq* Fh_*` to the controller, the controller's `tau* q_des* dq_des*` to the leg),
//! the signals worth watching as connectors of their components, the units, and the default
//! experiment (0–280 s). SSP 1.0 has no element for the step size or the coupling order, so two
//! annotations record them: OSP's `FixedStepAlgorithm` (`baseStepSize`, which libcosim needs to
//! run without a step size of the caller's) and ours, Gauss–Seidel, h = 1 ms, the controller
//! first.
//!
//! Every connection joins two components: the system has no connectors of its own. SSP allows
//! a connection to the system's boundary (no `startElement` or `endElement`), but libcosim
//! rejects any connection without both, and a boundary adds nothing an importer needs: every
//! tool reads and sets a component's connectors by `Component.name` (fmpy records them so,
//! libcosim observes any variable), and `resume` is an input of the controller that a master
//! sets there. Nor is `resume` a connector of the controller: every input connector is the end
//! of a connection, as fmpy 0.3.32's SSP master needs (it wires an input connector that has no
//! connection to the source of the input connector before it).
//!
//! A master that steps every component on the values of the last communication point (Jacobi,
//! as fmpy's `simulate_ssp` and libcosim's fixed-step algorithm) runs the same loop with one
//! more step of delay from the controller to the leg.

use crate::archive::{self, Entry};
use crate::error::BuildError;
use fmi_import::{ModelDescription, VarType};
use rehab_cosim::contract::{CONTROLLER_TO_PLANT, PLANT_TO_CONTROLLER};
use std::path::{Path, PathBuf};

pub const SYSTEM: &str = "RehabSystem";
pub const CONTROLLER: &str = "RehabController";
pub const LEG: &str = "Leg2Dof";

/// Controller outputs declared as connectors, to be watched.
const WATCH_CONTROLLER: [&str; 6] = [
    "mode",
    "cycle",
    "alpha",
    "beta",
    "e_norm",
    "supervisor_stop",
];
/// Leg outputs declared as connectors, to be watched.
const WATCH_LEG: [&str; 2] = ["x", "y"];

/// The namespace of OSP's SSP annotations, declared on the root: libcosim takes every attribute
/// of `osp:Algorithm`, a namespace declaration too, for an algorithm's name.
const OSP_NAMESPACE: &str = "http://opensimulationplatform.com/SSP/OSPAnnotations";

/// One model as the SSD needs it.
pub struct Model<'a> {
    pub name: &'a str,
    pub xml: &'a str,
    pub fmu: &'a [u8],
}

fn escape(text: &str) -> String {
    text.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

/// `<ssc:Real unit="…"/>` and the like for a variable.
fn type_element(md: &ModelDescription, name: &str) -> Result<String, String> {
    let v = md
        .variable(name)
        .ok_or_else(|| format!("{} has no variable {name}", md.model_name))?;
    Ok(match v.var_type {
        VarType::Real => match &v.unit {
            Some(u) => format!("<ssc:Real unit=\"{}\"/>", escape(u)),
            None => "<ssc:Real/>".into(),
        },
        VarType::Integer | VarType::Enumeration => "<ssc:Integer/>".into(),
        VarType::Boolean => "<ssc:Boolean/>".into(),
        VarType::String => "<ssc:String/>".into(),
    })
}

fn connector(indent: usize, name: &str, kind: &str, ty: &str) -> String {
    format!(
        "{:indent$}<ssd:Connector name=\"{name}\" kind=\"{kind}\">{ty}</ssd:Connector>\n",
        ""
    )
}

/// The `BaseUnit` attributes of each `Unit` in a modelDescription.xml, in order.
fn unit_definitions(xml: &str) -> Vec<(String, String)> {
    let mut units = Vec::new();
    let mut rest = xml;
    while let Some(i) = rest.find("<Unit name=\"") {
        rest = &rest[i + 12..];
        let Some(end) = rest.find('"') else { break };
        let name = rest[..end].to_string();
        let attrs = rest
            .find("<BaseUnit")
            .and_then(|b| {
                let tail = &rest[b + 9..];
                tail.find("/>").map(|e| tail[..e].trim().to_string())
            })
            .unwrap_or_default();
        units.push((name, attrs));
    }
    units
}

/// The SystemStructure.ssd text.
pub fn ssd(controller: &Model, leg: &Model) -> Result<String, String> {
    let cmd = ModelDescription::parse(controller.xml).map_err(|e| e.to_string())?;
    let lmd = ModelDescription::parse(leg.xml).map_err(|e| e.to_string())?;
    let exp = cmd.default_experiment.unwrap_or_default();
    let (start, stop, step) = (
        exp.start_time.unwrap_or(0.0),
        exp.stop_time.unwrap_or(280.0),
        exp.step_size.unwrap_or(1e-3),
    );
    let mut used_units: Vec<String> = Vec::new();
    let mut typed = |md: &ModelDescription, name: &str| -> Result<String, String> {
        if let Some(u) = md.variable(name).and_then(|v| v.unit.clone()) {
            if !used_units.contains(&u) {
                used_units.push(u);
            }
        }
        type_element(md, name)
    };

    let mut s = String::new();
    s.push_str("<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n");
    s.push_str(&format!(
        "<ssd:SystemStructureDescription \
         xmlns:ssc=\"http://ssp-standard.org/SSP1/SystemStructureCommon\" \
         xmlns:ssd=\"http://ssp-standard.org/SSP1/SystemStructureDescription\" \
         xmlns:osp=\"{OSP_NAMESPACE}\" version=\"1.0\" name=\"{SYSTEM}\" generationTool=\"rehab-fmu {}\" \
         description=\"The paper's closed loop: RehabController coupled to Leg2Dof as the \
         interface contract says\">\n",
        env!("CARGO_PKG_VERSION")
    ));
    s.push_str(&format!(
        "  <ssd:System name=\"{SYSTEM}\" description=\"RehabController and Leg2Dof, \
         Gauss-Seidel at h = {step} s: the leg's outputs at t go to the controller, the \
         controller steps, its command goes to the leg, the leg steps\">\n"
    ));

    s.push_str("    <ssd:Elements>\n");
    for (model, md, inputs, outputs) in [
        (
            controller,
            &cmd,
            PLANT_TO_CONTROLLER.to_vec(),
            [&CONTROLLER_TO_PLANT[..], &WATCH_CONTROLLER[..]].concat(),
        ),
        (
            leg,
            &lmd,
            CONTROLLER_TO_PLANT.to_vec(),
            [&PLANT_TO_CONTROLLER[..], &WATCH_LEG[..]].concat(),
        ),
    ] {
        s.push_str(&format!(
            "      <ssd:Component name=\"{0}\" type=\"application/x-fmu-sharedlibrary\" \
             source=\"resources/{0}.fmu\">\n        <ssd:Connectors>\n",
            model.name
        ));
        for n in inputs {
            s.push_str(&connector(10, n, "input", &typed(md, n)?));
        }
        for n in outputs {
            s.push_str(&connector(10, n, "output", &typed(md, n)?));
        }
        s.push_str("        </ssd:Connectors>\n      </ssd:Component>\n");
    }
    s.push_str("    </ssd:Elements>\n");

    s.push_str("    <ssd:Connections>\n");
    let link = |from: &str, fc: &str, to: &str, tc: &str| {
        format!(
            "      <ssd:Connection startElement=\"{from}\" startConnector=\"{fc}\" \
             endElement=\"{to}\" endConnector=\"{tc}\"/>\n"
        )
    };
    for n in PLANT_TO_CONTROLLER {
        s.push_str(&link(leg.name, n, controller.name, n));
    }
    for n in CONTROLLER_TO_PLANT {
        s.push_str(&link(controller.name, n, leg.name, n));
    }
    s.push_str("    </ssd:Connections>\n  </ssd:System>\n");

    // The units the connectors use, as the FMUs define them.
    let defs = unit_definitions(controller.xml)
        .into_iter()
        .chain(unit_definitions(leg.xml))
        .collect::<Vec<_>>();
    s.push_str("  <ssd:Units>\n");
    for u in &used_units {
        let attrs = defs
            .iter()
            .find(|(n, _)| n == u)
            .map(|(_, a)| a.clone())
            .ok_or_else(|| format!("unit {u} is not defined by either FMU"))?;
        let attrs = if attrs.is_empty() {
            String::new()
        } else {
            format!(" {attrs}")
        };
        s.push_str(&format!(
            "    <ssc:Unit name=\"{}\"><ssc:BaseUnit{attrs}/></ssc:Unit>\n",
            escape(u)
        ));
    }
    s.push_str("  </ssd:Units>\n");

    s.push_str(&format!(
        "  <ssd:DefaultExperiment startTime=\"{start}\" stopTime=\"{stop}\">\n\
         \x20   <ssd:Annotations>\n\
         \x20     <ssc:Annotation type=\"com.opensimulationplatform\">\n\
         \x20       <osp:Algorithm>\n\
         \x20         <osp:FixedStepAlgorithm baseStepSize=\"{step}\"/>\n\
         \x20       </osp:Algorithm>\n\
         \x20     </ssc:Annotation>\n\
         \x20     <ssc:Annotation type=\"org.rehab-fmu.coupling\">\n\
         \x20       <rf:Coupling xmlns:rf=\"urn:rehab-fmu:coupling\" algorithm=\"Gauss-Seidel\" \
         stepSize=\"{step}\" stepOrder=\"{} {}\"/>\n\
         \x20     </ssc:Annotation>\n\
         \x20   </ssd:Annotations>\n\
         \x20 </ssd:DefaultExperiment>\n",
        controller.name, leg.name
    ));
    s.push_str("</ssd:SystemStructureDescription>\n");
    Ok(s)
}

/// The .ssp archive bytes (deterministic: the same FMUs give the same bytes).
pub fn ssp_bytes(controller: &Model, leg: &Model) -> Result<Vec<u8>, BuildError> {
    let files: Vec<Entry> = vec![
        (
            "SystemStructure.ssd".into(),
            ssd(controller, leg)?.into_bytes(),
            false,
        ),
        (
            format!("resources/{}.fmu", controller.name),
            controller.fmu.to_vec(),
            false,
        ),
        (
            format!("resources/{}.fmu", leg.name),
            leg.fmu.to_vec(),
            false,
        ),
    ];
    // The FMUs are zip archives already: store them as they are.
    archive::zip_bytes(files, |name| name.ends_with(".fmu"))
}

/// Write `<out>/RehabSystem.ssp` from the packaged FMUs in `out`.
pub fn write(out: &Path) -> Result<PathBuf, BuildError> {
    let read = |p: PathBuf| std::fs::read(&p).map_err(BuildError::io(&p));
    let c_fmu = read(out.join(format!("{CONTROLLER}.fmu")))?;
    let l_fmu = read(out.join(format!("{LEG}.fmu")))?;
    let xml = |id: &str| -> Result<String, BuildError> {
        rehab_fmu::models::find(id)
            .ok_or_else(|| format!("no model {id}"))?
            .model_description()
            .map_err(BuildError::Model)
    };
    let (c_xml, l_xml) = (xml(CONTROLLER)?, xml(LEG)?);
    let bytes = ssp_bytes(
        &Model {
            name: CONTROLLER,
            xml: &c_xml,
            fmu: &c_fmu,
        },
        &Model {
            name: LEG,
            xml: &l_xml,
            fmu: &l_fmu,
        },
    )?;
    let path = out.join(format!("{SYSTEM}.ssp"));
    std::fs::write(&path, bytes).map_err(BuildError::io(&path))?;
    Ok(path)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn models() -> (String, String) {
        let xml = |id: &str| {
            rehab_fmu::models::find(id)
                .unwrap()
                .model_description()
                .unwrap()
        };
        (xml(CONTROLLER), xml(LEG))
    }

    #[test]
    fn connects_every_contract_signal_once() {
        let (c, l) = models();
        let m = |name, xml| Model {
            name,
            xml,
            fmu: b"",
        };
        let text = ssd(&m(CONTROLLER, &c), &m(LEG, &l)).unwrap();
        for n in PLANT_TO_CONTROLLER {
            let conn = format!(
                "startElement=\"Leg2Dof\" startConnector=\"{n}\" endElement=\"RehabController\" \
                 endConnector=\"{n}\""
            );
            assert_eq!(text.matches(&conn).count(), 1, "{n}");
        }
        for n in CONTROLLER_TO_PLANT {
            let conn = format!(
                "startElement=\"RehabController\" startConnector=\"{n}\" \
                 endElement=\"Leg2Dof\" endConnector=\"{n}\""
            );
            assert_eq!(text.matches(&conn).count(), 1, "{n}");
        }
        // the contract's twelve and nothing else: no connection to the system's boundary,
        // which libcosim refuses
        assert_eq!(text.matches("<ssd:Connection ").count(), 12);
        let system =
            &text[text.find("<ssd:System ").unwrap()..text.find("<ssd:Elements>").unwrap()];
        assert!(!system.contains("<ssd:Connectors>"), "{system}");
        assert!(text.contains("<ssd:DefaultExperiment startTime=\"0\" stopTime=\"280\">"));
        assert!(text.contains("<osp:FixedStepAlgorithm baseStepSize=\"0.001\"/>"));
        assert!(text.contains("<ssc:Unit name=\"rad/s\"><ssc:BaseUnit s=\"-1\" rad=\"1\"/>"));
        assert!(
            text.contains("<ssd:Connector name=\"tau1\" kind=\"output\"><ssc:Real unit=\"N.m\"/>")
        );
    }

    #[test]
    fn the_same_fmus_give_the_same_bytes() {
        let (c, l) = models();
        let a = ssp_bytes(
            &Model {
                name: CONTROLLER,
                xml: &c,
                fmu: b"controller",
            },
            &Model {
                name: LEG,
                xml: &l,
                fmu: b"leg",
            },
        )
        .unwrap();
        let b = ssp_bytes(
            &Model {
                name: CONTROLLER,
                xml: &c,
                fmu: b"controller",
            },
            &Model {
                name: LEG,
                xml: &l,
                fmu: b"leg",
            },
        )
        .unwrap();
        assert_eq!(a, b);
    }
}
