//! The paper's run through the packaged shared libraries equals the in-process simulator's.

use crate::common;

use rehab_cosim::master::{Master, Options};
use rehab_fmu::controller::params::Params;
use rehab_fmu::plant::scenario::Scenario;
use rehab_fmu::report::{Row, COLUMNS};
use rehab_fmu::sim::simulate;

#[test]
fn the_fmu_cosimulation_equals_the_in_process_run() {
    let stop = 280.0;
    let expected = simulate(
        Params::default(),
        Scenario::built_in("paper").unwrap(),
        1e-3,
        stop,
    )
    .unwrap();
    let (c, l) = (common::fmu("RehabController"), common::fmu("Leg2Dof"));
    let options = Options {
        stop,
        ..Options::default()
    };
    let mut m = Master::new(&c, &l, options, &COLUMNS[1..]).unwrap();
    let mut row: Row = [0.0; 32];
    let mut k = 0;
    let mut worst = (0.0f64, "", 0.0);
    while !m.done() {
        let t = m.time();
        let status = m.step(&mut row[1..]).unwrap();
        assert_eq!(status, fmi_import::Status::Ok, "t = {t}");
        row[0] = t;
        let want = expected[k].row();
        for (i, name) in COLUMNS.iter().enumerate() {
            if *name == "resume" {
                continue;
            }
            let d = (row[i] - want[i]).abs();
            assert!(
                d <= 1e-12 * want[i].abs().max(1.0),
                "t = {t}: {name} = {} through the FMUs, {} in process",
                row[i],
                want[i]
            );
            if d > worst.0 {
                worst = (d, name, t);
            }
        }
        k += 1;
    }
    assert_eq!(k, expected.len());
    println!(
        "largest difference {:e} in {} at t = {}",
        worst.0, worst.1, worst.2
    );
}
