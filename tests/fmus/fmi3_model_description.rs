//! The committed modelDescription/fmi3/ files are the generated FMI 3.0 descriptions, from the
//! same variable tables as the FMI 2.0 ones. Regenerate with
//! `UPDATE_MODEL_DESCRIPTIONS=1 cargo test --test fmus committed_fmi3_model_descriptions`.

use rehab_fmu::models::REGISTRY;
use std::path::Path;

#[test]
fn committed_fmi3_model_descriptions_are_the_generated_ones() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("modelDescription")
        .join("fmi3");
    let update = std::env::var_os("UPDATE_MODEL_DESCRIPTIONS").is_some();
    let mut stale = Vec::new();
    for entry in REGISTRY {
        let xml = entry
            .model_description_fmi3()
            .expect("the table is consistent");
        let path = dir.join(format!("{}.xml", entry.identifier()));
        if update {
            std::fs::create_dir_all(&dir).unwrap();
            std::fs::write(&path, &xml).unwrap();
        }
        let committed = std::fs::read_to_string(&path).unwrap_or_default();
        if committed != xml {
            stale.push(path.display().to_string());
        }
    }
    assert!(
        stale.is_empty(),
        "out of date: {stale:?}; regenerate with UPDATE_MODEL_DESCRIPTIONS=1 cargo test --test fmus committed_fmi3_model_descriptions"
    );
}

#[test]
fn both_versions_share_the_token_and_the_value_references() {
    for entry in REGISTRY {
        let two = entry.model_description().unwrap();
        let three = entry.model_description_fmi3().unwrap();
        assert!(three.contains(&format!("instantiationToken=\"{}\"", entry.guid())));
        assert!(two.contains(&format!("guid=\"{}\"", entry.guid())));
        // Every FMI 2.0 variable appears in FMI 3.0 with its value reference.
        for line in two.lines().filter(|l| l.contains("<ScalarVariable")) {
            let attr = |name: &str| {
                let start = line.find(&format!("{name}=\"")).unwrap() + name.len() + 2;
                line[start..].split('"').next().unwrap().to_string()
            };
            let needle = format!(
                "name=\"{}\" valueReference=\"{}\"",
                attr("name"),
                attr("valueReference")
            );
            assert!(three.contains(&needle), "{}: {needle}", entry.identifier());
        }
    }
}
