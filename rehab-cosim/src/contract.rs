//! The interface contract both FMUs must follow (README, "Interface contract"), checked on the
//! model descriptions before anything is loaded, so a wrong FMU, or the two swapped, is refused
//! with every missing or mis-declared variable listed. The check reads either FMI version's
//! description through the importer's one view of both ([`Description`]), and names types in
//! the description's own words (an FMI 2.0 `Real` is an FMI 3.0 `Float64`).

use fmi_import::{Causality, Description, ValueType};

/// Plant outputs that feed controller inputs of the same name: the coupling's one list, for
/// the masters, the SSP, the contract's check and the tests.
pub const PLANT_TO_CONTROLLER: [&str; 6] = ["q1", "q2", "dq1", "dq2", "Fh_x", "Fh_y"];
/// Controller outputs that feed plant inputs of the same name.
pub const CONTROLLER_TO_PLANT: [&str; 6] =
    ["tau1", "tau2", "q_des1", "q_des2", "dq_des1", "dq_des2"];

/// Controller outputs the summary is computed from (besides `tau1`, `tau2`).
pub const SUMMARY_OUTPUTS: [&str; 3] = ["mode", "cycle", "e_norm"];
/// An optional controller output: true while the safety supervisor holds the robot.
pub const SUPERVISOR_STOP: &str = "supervisor_stop";

/// A causality as a sentence names it.
pub fn role(c: Causality) -> &'static str {
    match c {
        Causality::Parameter => "a parameter",
        Causality::CalculatedParameter => "a calculated parameter",
        Causality::Input => "an input",
        Causality::Output => "an output",
        Causality::Local => "a local variable",
        Causality::Independent => "the independent variable",
    }
}

fn need(
    md: &dyn Description,
    name: &str,
    causality: Causality,
    types: &[ValueType],
    problems: &mut Vec<String>,
) {
    match md.variable(name) {
        None => problems.push(format!("{name} is missing")),
        Some(v) => {
            if v.causality != causality {
                problems.push(format!(
                    "{name} is {}; the contract needs {}",
                    role(v.causality),
                    role(causality)
                ));
            }
            if !types.contains(&v.value_type) {
                problems.push(format!(
                    "{name} is {}; the contract needs {}",
                    v.type_name,
                    types
                        .iter()
                        .filter_map(|&t| md.type_word(t))
                        .collect::<Vec<_>>()
                        .join(" or ")
                ));
            }
        }
    }
}

const REAL: &[ValueType] = &[ValueType::Float64];
const NUMBER: &[ValueType] = &[ValueType::Int32, ValueType::Enumeration, ValueType::Float64];

/// What keeps `md` from being the controller of a coupling (empty: nothing).
pub fn controller_problems(md: &dyn Description) -> Vec<String> {
    let mut p = Vec::new();
    for name in PLANT_TO_CONTROLLER {
        need(md, name, Causality::Input, REAL, &mut p);
    }
    for name in CONTROLLER_TO_PLANT {
        need(md, name, Causality::Output, REAL, &mut p);
    }
    need(md, "mode", Causality::Output, NUMBER, &mut p);
    need(md, "cycle", Causality::Output, NUMBER, &mut p);
    need(md, "e_norm", Causality::Output, REAL, &mut p);
    if md.variable(SUPERVISOR_STOP).is_some() {
        need(
            md,
            SUPERVISOR_STOP,
            Causality::Output,
            &[ValueType::Boolean, ValueType::Int32, ValueType::Float64],
            &mut p,
        );
    }
    p
}

/// What keeps `md` from being the leg of a coupling (empty: nothing).
pub fn leg_problems(md: &dyn Description) -> Vec<String> {
    let mut p = Vec::new();
    for name in PLANT_TO_CONTROLLER {
        need(md, name, Causality::Output, REAL, &mut p);
    }
    for name in CONTROLLER_TO_PLANT {
        need(md, name, Causality::Input, REAL, &mut p);
    }
    p
}

fn report(flag: &str, path: &str, md: &dyn Description, side: &str, p: &[String]) -> String {
    format!(
        "{flag} {path} ({}) does not follow the {side} side of the interface contract:\n  - {}",
        md.model_name(),
        p.join("\n  - ")
    )
}

/// Both FMUs checked; the error lists every problem and says when the two look swapped.
pub fn check(
    controller: &dyn Description,
    controller_path: &str,
    leg: &dyn Description,
    leg_path: &str,
) -> Result<(), String> {
    let cp = controller_problems(controller);
    let lp = leg_problems(leg);
    let mut msgs = Vec::new();
    if !cp.is_empty() {
        msgs.push(report(
            "--controller",
            controller_path,
            controller,
            "controller",
            &cp,
        ));
    }
    if !lp.is_empty() {
        msgs.push(report("--leg", leg_path, leg, "leg", &lp));
    }
    if msgs.is_empty() {
        return Ok(());
    }
    if controller_problems(leg).is_empty() && leg_problems(controller).is_empty() {
        msgs.push("(the two follow the contract the other way round: were --controller and --leg swapped?)".into());
    } else if !cp.is_empty() && leg_problems(controller).is_empty() {
        msgs.push(format!(
            "({controller_path} looks like a leg FMU, not a controller)"
        ));
    } else if !lp.is_empty() && controller_problems(leg).is_empty() {
        msgs.push(format!(
            "({leg_path} looks like a controller FMU, not a leg)"
        ));
    }
    Err(msgs.join("\n"))
}
