//! The committed modelDescription/ files are the generated ones (one source of truth: the
//! variable tables). The test only compares; it never makes a stale file pass.
//!
//! Regenerate after changing a variable table:
//!
//! ```sh
//! UPDATE_MODEL_DESCRIPTIONS=1 cargo test --release --test fmus committed_model_descriptions
//! ```
//!
//! With `UPDATE_MODEL_DESCRIPTIONS` set the test writes every stale file and then fails all the
//! same, naming the files it rewrote: a run in CI that sets the variable can never pass by
//! rewriting what it was meant to check. Run the plain test again to see it pass, and commit the
//! files.

use rehab_fmu::models::REGISTRY;
use std::path::Path;

#[test]
fn committed_model_descriptions_are_the_generated_ones() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("modelDescription");
    let update = std::env::var_os("UPDATE_MODEL_DESCRIPTIONS").is_some();
    let mut stale = Vec::new();
    for entry in REGISTRY {
        let xml = entry.model_description().expect("the table is consistent");
        let path = dir.join(format!("{}.xml", entry.identifier()));
        let committed = std::fs::read_to_string(&path).unwrap_or_default();
        if committed != xml {
            stale.push(path.display().to_string());
            if update {
                std::fs::create_dir_all(&dir).unwrap();
                std::fs::write(&path, &xml).unwrap();
            }
        }
    }
    if update {
        // Fails even when nothing was stale: a run that may rewrite the files it checks is not
        // a check, whatever it found.
        panic!(
            "UPDATE_MODEL_DESCRIPTIONS is set, so this run fails: rewrote {} stale file(s) {stale:?}. \
             Run the test again without the variable and commit the files.",
            stale.len()
        );
    }
    assert!(
        stale.is_empty(),
        "out of date: {stale:?}; regenerate with UPDATE_MODEL_DESCRIPTIONS=1 cargo test --test fmus \
         committed_model_descriptions (which rewrites them and fails), then run it again without the variable"
    );
}

#[test]
fn the_contract_names_are_declared() {
    let contract: [(&str, &[&str]); 2] = [
        (
            "RehabController",
            &[
                "q1", "q2", "dq1", "dq2", "Fh_x", "Fh_y", "resume", "tau1", "tau2", "q_des1",
                "q_des2", "dq_des1", "dq_des2", "alpha", "beta", "mode", "cycle", "r_par", "r_ort",
                "eta", "gamma", "e_norm",
            ],
        ),
        (
            "Leg2Dof",
            &[
                "tau1", "tau2", "q_des1", "q_des2", "dq_des1", "dq_des2", "q1", "q2", "dq1", "dq2",
                "Fh_x", "Fh_y",
            ],
        ),
    ];
    for (id, names) in contract {
        let entry = REGISTRY.iter().find(|e| e.identifier() == id).unwrap();
        let xml = entry.model_description().unwrap();
        for n in names {
            assert!(xml.contains(&format!("name=\"{n}\"")), "{id} lacks {n}");
        }
    }
}

#[test]
fn the_variable_tables_pass_every_check() {
    fmi_export::check_variables::<rehab_fmu::models::controller::RehabController>().unwrap();
    fmi_export::check_variables::<rehab_fmu::models::leg::Leg2Dof>().unwrap();
}
