//! What passes between the two faces: nothing but refusals. A state saved by one version is
//! refused by the other, by name.

use crate::fmi3::tests::Fmu as Fmu3;
use crate::fmi3::Fmi3Status;
use crate::tests::c_api::harness::Fmu as Fmu2;
use crate::types::Fmi2Status;

/// FMI 2.0 and FMI 3.0 states of the same model are refused by the other version.
#[test]
fn an_fmi2_state_is_refused_by_fmi3_and_an_fmi3_state_by_fmi2() {
    let two = Fmu2::lag_running();
    let s2 = two.get_state();
    let bytes2 = two.serialize(s2);
    let three = Fmu3::lag_stepping();
    let (status, _) = three.deserialize(&bytes2);
    assert_eq!(status, Fmi3Status::Error);
    assert!(
        three.logged("this is an FMI 2.0 FMU state of this model"),
        "{:?}",
        three.messages()
    );

    let three = Fmu3::lag_stepping();
    let s3 = three.get_state();
    let bytes3 = three.serialize(s3);
    let (status, _) = two.deserialize(&bytes3);
    assert_eq!(status, Fmi2Status::Error);
    assert!(
        two.logged("belongs to the model with GUID FMI 3.0"),
        "{:?}",
        two.lines()
    );
}
