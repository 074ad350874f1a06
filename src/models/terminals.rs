//! The contract's terminals: the same three groups on both models, inputs of one and outputs of
//! the other, so that a tool connects the controller to any leg that follows the contract with
//! three plugs instead of twelve wires.

use fmi_export::terminals::TerminalGroup;

/// What the leg reports and the controller reads: its joint state and the interaction force;
/// what the controller commands and the leg reads.
pub const CONTRACT: &[TerminalGroup] = &[
    TerminalGroup {
        name: "legState",
        description: "the leg's joint angles q1 q2 (rad) and speeds dq1 dq2 (rad/s)",
        members: &["q1", "q2", "dq1", "dq2"],
        color: [0, 92, 200],
    },
    TerminalGroup {
        name: "interactionForce",
        description: "the patient's force at the robot end, Fh_x Fh_y (N, sagittal plane)",
        members: &["Fh_x", "Fh_y"],
        color: [214, 96, 0],
    },
    TerminalGroup {
        name: "command",
        description: "the controller's command: torques tau1 tau2 (N.m), the desired angles \
                      q_des1 q_des2 (rad) and speeds dq_des1 dq_des2 (rad/s)",
        members: &["tau1", "tau2", "q_des1", "q_des2", "dq_des1", "dq_des2"],
        color: [0, 140, 70],
    },
];

#[cfg(test)]
mod tests {
    use super::*;
    use crate::models::REGISTRY;

    #[test]
    fn every_model_places_the_contract_terminals() {
        for entry in REGISTRY {
            let files = entry.terminals_and_icons(CONTRACT).unwrap();
            let xml = String::from_utf8(files[0].1.clone()).unwrap();
            for g in CONTRACT {
                assert!(xml.contains(&format!("<Terminal name=\"{}\"", g.name)));
                for m in g.members {
                    assert!(xml.contains(&format!("variableName=\"{m}\"")), "{m}");
                }
            }
            // the icon is a PNG, and the same one every time
            assert!(files[1].1.starts_with(b"\x89PNG\r\n\x1a\n"));
            assert_eq!(files, entry.terminals_and_icons(CONTRACT).unwrap());
        }
    }

    #[test]
    fn a_terminal_over_a_missing_or_mixed_variable_is_refused() {
        let c = &REGISTRY[0];
        let missing = [TerminalGroup {
            name: "bad",
            description: "",
            members: &["q1", "no_such_variable"],
            color: [0, 0, 0],
        }];
        let err = c.terminals_and_icons(&missing).unwrap_err();
        assert!(err.contains("no variable no_such_variable"), "{err}");
        let mixed = [TerminalGroup {
            name: "mixed",
            description: "",
            members: &["q1", "tau1"],
            color: [0, 0, 0],
        }];
        let err = c.terminals_and_icons(&mixed).unwrap_err();
        assert!(err.contains("mixes inputs and outputs"), "{err}");
    }
}
