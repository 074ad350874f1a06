//! The `trajectory` parameter through the FMI 3.0 twin: an unsafe table is refused with
//! fmi3Error at fmi3ExitInitializationMode and a log line naming the file and where in it,
//! refused again after fmi3Reset, and a good table after it works; and `weak` on the shipped
//! gait.csv (read from the FMI 3.0 archive's resources) is the FMI 2.0 run, bit for bit.

use crate::common;
use crate::fmi3_import::{instantiate, unpack};

use fmi_import::fmi3::{Fmu3, Instance3, VarType3};
use fmi_import::{Fmu, Instance, Status};

const H: f64 = 1e-3;

fn vr3(fmu: &Fmu3, name: &str) -> u32 {
    fmu.model_description()
        .vr(name)
        .unwrap_or_else(|| panic!("no variable {name}"))
        .0
}

/// fmi3Error at the exit, with an error line holding every part.
fn refused(c: &Instance3, parts: &[&str]) -> String {
    assert_eq!(c.enter_initialization_mode(None, 0.0, None), Status::Ok);
    let s = c.exit_initialization_mode();
    let lines = c.take_log();
    assert_eq!(s, Status::Error, "{lines:#?}");
    let line = lines
        .iter()
        .find(|l| l.status == Status::Error && parts.iter().all(|p| l.message.contains(p)))
        .unwrap_or_else(|| panic!("no error line with {parts:?}: {lines:#?}"));
    line.message.clone()
}

#[test]
fn an_unsafe_table_is_refused_with_fmi3_error_and_a_good_one_after_it_works() {
    let fmu = unpack("RehabController");
    let dir = std::env::temp_dir().join(format!("rehab-traj-fmi3-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let bad = dir.join("bad.csv");
    std::fs::write(
        &bad,
        "t,q1,q2\n0,0.6,-1.1\n1,0.6,-1.1\n2,0.6,x\n3,0.6,-1.1\n4,0.6,-1.1\n5,0.6,-1.1\n\
         6,0.6,-1.1\n7,0.6,-1.1\n",
    )
    .unwrap();
    let bad = bad.to_str().unwrap();
    let trajectory = vr3(&fmu, "trajectory");
    let period = vr3(&fmu, "trajectory_period");
    let c = instantiate(&fmu, "controller", false);
    type Setup<'a> = (&'a str, f64, &'a [&'a str]);
    let cases: [Setup; 3] = [
        (
            bad,
            0.0,
            &["row 3 (line 4), column q2: `x` is not a number", "bad.csv"],
        ),
        ("missing.csv", 0.0, &["missing.csv: no such file"]),
        ("gait.csv", 1.5, &["gait.csv", "exceeds dq_max = 3 rad/s"]),
    ];
    for (name, scale, parts) in cases {
        let mut all = vec!["fmi3ExitInitializationMode", "parameter trajectory: "];
        all.extend_from_slice(parts);
        let setup = |c: &Instance3| {
            assert_eq!(c.set_string(&[trajectory], &[name]).unwrap(), Status::Ok);
            assert_eq!(c.set_float64(&[period], &[scale]), Status::Ok);
        };
        setup(&c);
        let first = refused(&c, &all);
        assert_eq!(c.reset(), Status::Ok);
        setup(&c);
        assert_eq!(refused(&c, &all), first, "refused again, the same way");
        assert_eq!(c.reset(), Status::Ok);
    }
    assert_eq!(
        c.set_string(&[trajectory], &["gait.csv"]).unwrap(),
        Status::Ok
    );
    assert_eq!(c.enter_initialization_mode(None, 0.0, None), Status::Ok);
    assert_eq!(
        c.exit_initialization_mode(),
        Status::Ok,
        "{:?}",
        c.log_lines()
    );
    assert!(c.do_step(0.0, H, true).status.is_success());
    std::fs::remove_dir_all(&dir).unwrap();
}

const TO_CONTROLLER: [&str; 6] = ["q1", "q2", "dq1", "dq2", "Fh_x", "Fh_y"];
const TO_LEG: [&str; 6] = ["tau1", "tau2", "q_des1", "q_des2", "dq_des1", "dq_des2"];

/// `weak` on gait.csv for 20 s through both FMI versions, Gauss–Seidel: every value passed
/// between the FMUs, and the controller's e_norm and mode, the same bits at every step.
#[test]
fn weak_on_gait_csv_through_fmi3_is_the_fmi2_run_bit_for_bit() {
    // FMI 2.0
    let c2f = common::fmu("RehabController");
    let l2f = common::fmu("Leg2Dof");
    let (c2l, l2l) = (c2f.load().unwrap(), l2f.load().unwrap());
    let inst2 = |f: &Fmu, lib: &fmi_import::Library, n: &str| -> Instance {
        lib.instantiate(
            n,
            &f.model_description().guid,
            Some(&f.resource_uri()),
            false,
        )
        .unwrap()
    };
    let (c2, l2) = (inst2(&c2f, &c2l, "c2"), inst2(&l2f, &l2l, "l2"));
    let vr2 = |f: &Fmu, n: &str| f.model_description().vr(n).unwrap().0;
    let s = c2
        .set_string(&[vr2(&c2f, "trajectory")], &["gait.csv"])
        .unwrap();
    assert_eq!(s, Status::Ok);
    assert_eq!(
        l2.set_string(&[vr2(&l2f, "scenario")], &["weak"]).unwrap(),
        Status::Ok
    );
    for i in [&c2, &l2] {
        assert_eq!(i.setup_experiment(None, 0.0, None), Status::Ok);
        assert_eq!(i.enter_initialization_mode(), Status::Ok);
        assert_eq!(
            i.exit_initialization_mode(),
            Status::Ok,
            "{:?}",
            i.log_lines()
        );
    }
    // FMI 3.0
    let (c3f, l3f) = (unpack("RehabController"), unpack("Leg2Dof"));
    let (c3, l3) = (
        instantiate(&c3f, "c3", false),
        instantiate(&l3f, "l3", false),
    );
    assert_eq!(
        c3.set_string(&[vr3(&c3f, "trajectory")], &["gait.csv"])
            .unwrap(),
        Status::Ok
    );
    assert_eq!(
        l3.set_string(&[vr3(&l3f, "scenario")], &["weak"]).unwrap(),
        Status::Ok
    );
    for i in [&c3, &l3] {
        assert_eq!(i.enter_initialization_mode(None, 0.0, None), Status::Ok);
        assert_eq!(
            i.exit_initialization_mode(),
            Status::Ok,
            "{:?}",
            i.log_lines()
        );
    }
    assert_eq!(
        c3f.model_description().vr("trajectory").unwrap().1,
        VarType3::String
    );

    let names = |f: &dyn Fn(&str) -> u32, list: &[&str; 6]| list.map(f);
    let (l2_out, c2_in) = (
        names(&|n| vr2(&l2f, n), &TO_CONTROLLER),
        names(&|n| vr2(&c2f, n), &TO_CONTROLLER),
    );
    let (c2_out, l2_in) = (
        names(&|n| vr2(&c2f, n), &TO_LEG),
        names(&|n| vr2(&l2f, n), &TO_LEG),
    );
    let (l3_out, c3_in) = (
        names(&|n| vr3(&l3f, n), &TO_CONTROLLER),
        names(&|n| vr3(&c3f, n), &TO_CONTROLLER),
    );
    let (c3_out, l3_in) = (
        names(&|n| vr3(&c3f, n), &TO_LEG),
        names(&|n| vr3(&l3f, n), &TO_LEG),
    );
    let (e2, e3) = (vr2(&c2f, "e_norm"), vr3(&c3f, "e_norm"));
    let (m2, m3) = (vr2(&c2f, "mode"), vr3(&c3f, "mode"));
    let mut modes = Vec::new();
    for k in 0..20_000u32 {
        let t = f64::from(k) * H;
        let (mut x2, mut x3, mut u2, mut u3) = ([0.0; 6], [0.0; 6], [0.0; 6], [0.0; 6]);
        assert_eq!(l2.get_real(&l2_out, &mut x2), Status::Ok);
        assert_eq!(l3.get_float64(&l3_out, &mut x3), Status::Ok);
        assert_eq!(c2.set_real(&c2_in, &x2), Status::Ok);
        assert_eq!(c3.set_float64(&c3_in, &x3), Status::Ok);
        assert_eq!(c2.do_step(t, H, true), Status::Ok);
        assert_eq!(c3.do_step(t, H, true).status, Status::Ok);
        assert_eq!(c2.get_real(&c2_out, &mut u2), Status::Ok);
        assert_eq!(c3.get_float64(&c3_out, &mut u3), Status::Ok);
        let (mut a, mut b) = ([0.0], [0.0]);
        assert_eq!(c2.get_real(&[e2], &mut a), Status::Ok);
        assert_eq!(c3.get_float64(&[e3], &mut b), Status::Ok);
        let (mut i2, mut i3) = ([0], [0]);
        assert_eq!(c2.get_integer(&[m2], &mut i2), Status::Ok);
        assert_eq!(c3.get_int32(&[m3], &mut i3), Status::Ok);
        let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
        assert_eq!(bits(&x2), bits(&x3), "the leg's outputs at t = {t}");
        assert_eq!(bits(&u2), bits(&u3), "the command at t = {t}");
        assert_eq!((a[0].to_bits(), i2[0]), (b[0].to_bits(), i3[0]), "t = {t}");
        if modes.last() != Some(&i2[0]) {
            modes.push(i2[0]);
        }
        assert_eq!(l2.set_real(&l2_in, &u2), Status::Ok);
        assert_eq!(l3.set_float64(&l3_in, &u3), Status::Ok);
        assert_eq!(l2.do_step(t, H, true), Status::Ok);
        assert_eq!(l3.do_step(t, H, true).status, Status::Ok);
    }
    assert_eq!(modes, [0, 1], "the initial stop, then robot-dominant");
}
