//! fmi2DoStep: step sizes, communication points, start and stop time, refused steps.

use super::harness::{gain_guid, Fmu};
use crate::tests::fixture::{vr, REFUSED_INPUT};
use crate::time::time_tolerance;
use crate::types::Fmi2Status;

#[test]
fn bad_step_sizes_and_points_are_refused() {
    for (t, h) in [
        (0.0, 0.0),
        (0.0, -0.1),
        (0.0, f64::NAN),
        (0.0, f64::INFINITY),
        (f64::NAN, 0.1),
        (f64::NEG_INFINITY, 0.1),
    ] {
        let f = Fmu::lag_running();
        assert_eq!(f.step(t, h), Fmi2Status::Error, "t = {t}, h = {h}");
        assert!(
            f.lines()
                .iter()
                .any(|l| l.message.starts_with("fmi2DoStep: ")),
            "{t} {h}"
        );
    }
}

#[test]
fn each_step_must_start_where_the_last_ended() {
    let f = Fmu::lag_running();
    f.ok(f.step(0.0, 0.1));
    assert_eq!(f.step(0.3, 0.1), Fmi2Status::Error, "skipped a step");
    assert!(f.logged("currentCommunicationPoint = 0.3 is not where the last step ended (0.1)"));

    let f = Fmu::lag_running();
    f.ok(f.step(0.0, 0.1));
    assert_eq!(f.step(0.0, 0.1), Fmi2Status::Error, "repeated a step");
}

#[test]
fn communication_points_are_compared_with_a_tolerance() {
    // A master summing h and one computing k·h disagree in the last bits.
    let f = Fmu::lag_running();
    let h = 0.1;
    let mut t: f64 = 0.0;
    for k in 0..1000 {
        let master_t = f64::from(k) * h;
        assert!((master_t - t).abs() < time_tolerance(t));
        f.ok(f.step(master_t, h));
        t += h;
    }
    assert_eq!(f.last_time(), 999.0 * h + h);
    // But not beyond the tolerance.
    let off = f.last_time() + 10.0 * time_tolerance(f.last_time());
    assert_eq!(f.step(off, h), Fmi2Status::Error);
}

#[test]
fn variable_step_sizes_are_accepted_when_declared() {
    let f = Fmu::lag_running();
    let mut t = 0.0;
    for h in [0.01, 0.02, 0.005, 0.5, 1e-6] {
        f.ok(f.step(t, h));
        t += h;
    }
    assert_eq!(f.last_time(), t);
    assert_eq!(f.get_int(vr::COUNT), 5);
}

#[test]
fn a_model_without_variable_steps_refuses_a_change() {
    let f = Fmu::new(gain_guid());
    f.ok(f.setup(0.0, None));
    f.ok(f.enter_init());
    f.ok(f.exit_init());
    f.ok(f.step(0.0, 0.1));
    f.ok(f.step(0.1, 0.1));
    assert_eq!(f.step(0.2, 0.05), Fmi2Status::Error);
    assert!(f.logged("needs a constant step size"));
}

#[test]
fn setup_experiment_sets_where_stepping_starts_and_ends() {
    let f = Fmu::lag();
    f.ok(f.setup(2.5, Some(2.7)));
    f.ok(f.enter_init());
    f.ok(f.exit_init());
    assert_eq!(f.last_time(), 2.5);
    assert_eq!(f.step(0.0, 0.1), Fmi2Status::Error, "start time ignored");

    let f = Fmu::lag();
    f.ok(f.setup(2.5, Some(2.7)));
    f.ok(f.enter_init());
    f.ok(f.exit_init());
    f.ok(f.step(2.5, 0.1));
    f.ok(f.step(2.6, 0.1));
    assert_eq!(f.step(2.7, 0.1), Fmi2Status::Error);
    assert!(f.logged("past stopTime = 2.7"));

    let f = Fmu::lag();
    assert_eq!(f.setup(1.0, Some(0.5)), Fmi2Status::Error);
    let f = Fmu::lag();
    assert_eq!(f.setup(f64::NAN, None), Fmi2Status::Error);
}

#[test]
fn a_step_the_model_refuses_does_not_advance_anything() {
    let f = Fmu::lag_running();
    f.ok(f.set_real(vr::U, 1.0));
    f.ok(f.step(0.0, 0.1));
    let (y, count) = (f.get_real(vr::Y), f.get_int(vr::COUNT));
    f.ok(f.set_real(vr::U, REFUSED_INPUT * 2.0));
    assert_eq!(f.step(0.1, 0.1), Fmi2Status::Error);
    assert!(f.logged("fmi2DoStep: input u = 2000000 is out of range"));
    assert_eq!(f.get_real(vr::Y), y);
    assert_eq!(f.get_int(vr::COUNT), count);
}

#[test]
fn the_model_sees_the_masters_time_and_step() {
    let f = Fmu::lag_running();
    f.ok(f.set_real(vr::U, 1.0));
    f.ok(f.step(0.0, 0.5));
    let k = 2.0;
    let expected = k * (1.0 - (-0.5_f64 / 0.5).exp());
    assert_eq!(f.get_real(vr::Y), expected);
    assert_eq!(f.get_real(vr::Y_FF), expected + 1.0);
}
