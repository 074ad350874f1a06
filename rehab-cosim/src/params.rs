//! Parameter assignments for either FMU: `--set NAME=VALUE` on the command line and
//! `--params FILE` (TOML or JSON), resolved against the two model descriptions before anything
//! is instantiated, so a typo or an unparsable value is reported with its origin and both model
//! names instead of as a refused `fmi2Set*` call.
//!
//! Names may be qualified (`controller.a`, `leg.scenario`). A bare name goes to whichever FMU
//! has a variable of that name, and is an error naming both if both do (`m1` is a parameter of
//! the controller's reference model and of the leg). A name both have that neither lets a user
//! set (FMI 3.0's independent variable `time`) is refused as such, not as ambiguous. Either
//! FMI version's descriptions are read through the importer's one view of both.

use crate::master::Value;
use fmi_import::{Causality, Description, Variability};
use std::path::Path;

/// Which FMU an assignment is for.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Target {
    Controller,
    Leg,
}

impl Target {
    pub fn name(self) -> &'static str {
        match self {
            Target::Controller => "controller",
            Target::Leg => "leg",
        }
    }
}

/// One assignment as the user wrote it.
#[derive(Debug, Clone, PartialEq)]
pub struct Assignment {
    /// `None` for a bare name, resolved against both FMUs.
    pub target: Option<Target>,
    pub name: String,
    /// The value as text; parsed as the variable's declared type when resolved.
    pub value: String,
    /// Where it came from, for error messages (`--set a=0.3`, `params.toml: a`).
    pub origin: String,
}

/// Split a possibly qualified name into its target and the variable name.
fn qualified(name: &str) -> (Option<Target>, &str) {
    if let Some(rest) = name.strip_prefix("controller.") {
        (Some(Target::Controller), rest)
    } else if let Some(rest) = name.strip_prefix("leg.") {
        (Some(Target::Leg), rest)
    } else {
        (None, name)
    }
}

/// `NAME=VALUE` from `--set`.
pub fn parse_set(arg: &str) -> Result<Assignment, String> {
    let Some((name, value)) = arg.split_once('=') else {
        return Err(format!("--set {arg}: expected NAME=VALUE"));
    };
    let name = name.trim();
    let (target, var) = qualified(name);
    if var.is_empty() {
        return Err(format!("--set {arg}: the variable name is empty"));
    }
    Ok(Assignment {
        target,
        name: var.to_string(),
        value: value.to_string(),
        origin: format!("--set {arg}"),
    })
}

/// A parameter file: TOML unless its name ends in `.json`.
pub fn parse_file(path: &Path) -> Result<Vec<Assignment>, String> {
    let text =
        std::fs::read_to_string(path).map_err(|e| format!("--params {}: {e}", path.display()))?;
    let json = path
        .extension()
        .is_some_and(|e| e.eq_ignore_ascii_case("json"));
    parse_text(&text, json, &path.display().to_string())
}

/// A scalar of either format, as text.
enum Scalar {
    Text(String),
    Nested,
}

fn toml_scalar(v: &toml::Value) -> Scalar {
    match v {
        toml::Value::String(s) => Scalar::Text(s.clone()),
        toml::Value::Integer(i) => Scalar::Text(i.to_string()),
        // Debug is the shortest text that reads back as the same f64 (`1e-5`, not `0.00001`).
        toml::Value::Float(f) => Scalar::Text(format!("{f:?}")),
        toml::Value::Boolean(b) => Scalar::Text(b.to_string()),
        _ => Scalar::Nested,
    }
}

fn json_scalar(v: &serde_json::Value) -> Scalar {
    match v {
        serde_json::Value::String(s) => Scalar::Text(s.clone()),
        serde_json::Value::Number(n) => Scalar::Text(n.to_string()),
        serde_json::Value::Bool(b) => Scalar::Text(b.to_string()),
        _ => Scalar::Nested,
    }
}

/// The text of a parameter file. Top-level tables `controller` and `leg` hold qualified
/// assignments; other top-level keys are names like `--set` takes (bare or qualified).
///
/// ```toml
/// m1 = 4.0            # an error: both FMUs have m1
/// [controller]
/// a = 0.3
/// [leg]
/// scenario = "weak"
/// ```
pub fn parse_text(text: &str, json: bool, origin: &str) -> Result<Vec<Assignment>, String> {
    // Both formats become (key, value-or-table) pairs (in key order: a name given twice, as
    // `[controller] a` and as `"controller.a"`, is ambiguous in the file and not relied on).
    type Entries = Vec<(String, Result<Scalar, Vec<(String, Scalar)>>)>;
    let entries: Entries = if json {
        let v: serde_json::Value =
            serde_json::from_str(text).map_err(|e| format!("{origin}: not valid JSON: {e}"))?;
        let serde_json::Value::Object(map) = v else {
            return Err(format!("{origin}: expected a JSON object of parameters"));
        };
        map.into_iter()
            .map(|(k, v)| match v {
                serde_json::Value::Object(inner) => (
                    k,
                    Err(inner
                        .iter()
                        .map(|(k, v)| (k.clone(), json_scalar(v)))
                        .collect()),
                ),
                other => (k, Ok(json_scalar(&other))),
            })
            .collect()
    } else {
        let table: toml::Table =
            toml::from_str(text).map_err(|e| format!("{origin}: not valid TOML: {e}"))?;
        table
            .into_iter()
            .map(|(k, v)| match v {
                toml::Value::Table(inner) => (
                    k,
                    Err(inner
                        .iter()
                        .map(|(k, v)| (k.clone(), toml_scalar(v)))
                        .collect()),
                ),
                other => (k, Ok(toml_scalar(&other))),
            })
            .collect()
    };

    let mut out = Vec::new();
    let scalar = |key: &str, s: Scalar| match s {
        Scalar::Text(t) => Ok(t),
        Scalar::Nested => Err(format!(
            "{origin}: {key} must be a number, a boolean or a string"
        )),
    };
    for (key, value) in entries {
        match value {
            Ok(s) => {
                let (target, name) = qualified(&key);
                out.push(Assignment {
                    target,
                    name: name.to_string(),
                    value: scalar(&key, s)?,
                    origin: format!("{origin}: {key}"),
                });
            }
            Err(inner) => {
                let target = match key.as_str() {
                    "controller" => Target::Controller,
                    "leg" => Target::Leg,
                    _ => {
                        return Err(format!(
                            "{origin}: unknown table [{key}] (expected [controller] or [leg])"
                        ))
                    }
                };
                for (name, s) in inner {
                    let full = format!("{key}.{name}");
                    out.push(Assignment {
                        target: Some(target),
                        value: scalar(&full, s)?,
                        name,
                        origin: format!("{origin}: {full}"),
                    });
                }
            }
        }
    }
    Ok(out)
}

fn settable(md: &dyn Description, name: &str) -> Result<(), String> {
    let v = md
        .variable(name)
        .expect("only called for a variable that exists");
    let ok_causality = matches!(v.causality, Causality::Parameter | Causality::Input);
    if !ok_causality || v.variability == Variability::Constant {
        let what = if v.variability == Variability::Constant {
            "a constant"
        } else {
            crate::contract::role(v.causality)
        };
        return Err(format!(
            "{}'s {name} is {what} and cannot be set; parameters and inputs can",
            md.model_name()
        ));
    }
    Ok(())
}

/// The (name, value) pairs for the controller and for the leg, each checked to exist, to be
/// settable and to parse as the declared type. A later assignment to the same variable wins.
pub type Resolved = (Vec<(String, String)>, Vec<(String, String)>);

pub fn resolve(
    assignments: &[Assignment],
    controller: &dyn Description,
    leg: &dyn Description,
) -> Result<Resolved, String> {
    let mut out: Resolved = (Vec::new(), Vec::new());
    for a in assignments {
        let target = match a.target {
            Some(t) => t,
            None => match (
                controller.variable(&a.name).is_some(),
                leg.variable(&a.name).is_some(),
            ) {
                (true, false) => Target::Controller,
                (false, true) => Target::Leg,
                (true, true) => {
                    if let (Err(e), Err(_)) =
                        (settable(controller, &a.name), settable(leg, &a.name))
                    {
                        return Err(format!("{}: {e}", a.origin));
                    }
                    return Err(format!(
                        "{}: both {} and {} have a variable {}; write controller.{} or leg.{}",
                        a.origin,
                        controller.model_name(),
                        leg.model_name(),
                        a.name,
                        a.name,
                        a.name
                    ));
                }
                (false, false) => {
                    return Err(format!(
                        "{}: neither {} nor {} has a variable {}",
                        a.origin,
                        controller.model_name(),
                        leg.model_name(),
                        a.name
                    ))
                }
            },
        };
        let md = match target {
            Target::Controller => controller,
            Target::Leg => leg,
        };
        let Some(var) = md.variable(&a.name) else {
            return Err(format!(
                "{}: the {} ({}) has no variable {}",
                a.origin,
                target.name(),
                md.model_name(),
                a.name
            ));
        };
        settable(md, &a.name).map_err(|e| format!("{}: {e}", a.origin))?;
        Value::parse_kind(var.kind, var.type_name, &a.value)
            .map_err(|e| format!("{}: {}.{}: {e}", a.origin, md.model_name(), a.name))?;
        let list = match target {
            Target::Controller => &mut out.0,
            Target::Leg => &mut out.1,
        };
        list.retain(|(n, _)| *n != a.name);
        list.push((a.name.clone(), a.value.clone()));
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn set_takes_qualified_and_bare_names() {
        let a = parse_set("controller.a=0.3").unwrap();
        assert_eq!(
            (a.target, a.name.as_str(), a.value.as_str()),
            (Some(Target::Controller), "a", "0.3")
        );
        let a = parse_set("leg.scenario=x=y.toml").unwrap();
        assert_eq!(
            (a.target, a.name.as_str(), a.value.as_str()),
            (Some(Target::Leg), "scenario", "x=y.toml")
        );
        let a = parse_set("c=-0.2").unwrap();
        assert_eq!((a.target, a.name.as_str()), (None, "c"));
        assert!(parse_set("c").unwrap_err().contains("NAME=VALUE"));
        assert!(parse_set("leg.=3").unwrap_err().contains("empty"));
    }

    #[test]
    fn toml_and_json_files_give_the_same_assignments() {
        let toml = "m1 = 4\n\"leg.l1\" = 0.5\n[controller]\na = 0.25\nD_learning_consistent = true\n[leg]\nscenario = \"weak\"\n";
        let json = r#"{"m1": 4, "leg.l1": 0.5, "controller": {"a": 0.25, "D_learning_consistent": true}, "leg": {"scenario": "weak"}}"#;
        let key = |v: Vec<Assignment>| {
            let mut v: Vec<_> = v.into_iter().map(|a| (a.target, a.name, a.value)).collect();
            v.sort_by(|a, b| (&a.1, &a.2).cmp(&(&b.1, &b.2)));
            v
        };
        let t = key(parse_text(toml, false, "p.toml").unwrap());
        let j = key(parse_text(json, true, "p.json").unwrap());
        assert_eq!(t, j);
        assert!(t.contains(&(Some(Target::Controller), "a".into(), "0.25".into())));
        assert!(t.contains(&(None, "m1".into(), "4".into())));
        assert!(t.contains(&(Some(Target::Leg), "l1".into(), "0.5".into())));
    }

    #[test]
    fn bad_files_say_what_is_wrong() {
        let e = parse_text("[plant]\na = 1\n", false, "p.toml").unwrap_err();
        assert!(e.contains("[plant]"), "{e}");
        let e = parse_text("a = [1, 2]\n", false, "p.toml").unwrap_err();
        assert!(e.contains("a must be a number"), "{e}");
        let e = parse_text("[1]", true, "p.json").unwrap_err();
        assert!(e.contains("JSON object"), "{e}");
        let e = parse_text("a = = 1", false, "p.toml").unwrap_err();
        assert!(e.contains("not valid TOML"), "{e}");
    }

    #[test]
    fn floats_keep_every_digit() {
        let a = parse_text("x = 0.1\ny = 1e-20\n", false, "f").unwrap();
        assert_eq!(a[0].value.parse::<f64>().unwrap(), 0.1);
        assert_eq!(a[1].value.parse::<f64>().unwrap(), 1e-20);
    }
}
