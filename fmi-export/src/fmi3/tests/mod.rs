//! Tests of the FMI 3.0 layer on the fixture models, through the real extern "C" bodies, with
//! a logger that records every line (FMI 3.0's logger is not variadic, so these run on every
//! platform).

mod calls;
mod describe;

use super::functions::*;
use super::state_machine::{Call, Fmi3};
use super::Fmi3Status as Status;
use super::*;
use crate::guid;
pub(crate) use crate::machine::State;
use crate::tests::fixture::Lag;
use std::ffi::{CStr, CString};
use std::ptr;
use std::sync::Mutex;

#[derive(Default)]
pub(crate) struct Recorder {
    lines: Mutex<Vec<(fmi3Status, String, String)>>,
}

unsafe extern "C" fn record(
    env: fmi3InstanceEnvironment,
    status: fmi3Status,
    category: fmi3String,
    message: fmi3String,
) {
    // SAFETY: `env` is the test's Recorder, alive as long as the instance; the strings are the
    // FMU's NUL-terminated ones.
    let recorder = unsafe { &*env.cast::<Recorder>() };
    let text = |p: fmi3String| {
        if p.is_null() {
            "<NULL>".to_string()
        } else {
            // SAFETY: see above.
            unsafe { CStr::from_ptr(p) }.to_string_lossy().into_owned()
        }
    };
    recorder
        .lines
        .lock()
        .unwrap()
        .push((status, text(category), text(message)));
}

/// One FMI 3.0 instance of a fixture model and what it logged.
pub(crate) struct Fmu {
    pub(crate) c: fmi3Instance,
    pub(crate) recorder: Box<Recorder>,
}

impl Fmu {
    pub(crate) fn try_new(token: &str) -> Fmu {
        let recorder = Box::<Recorder>::default();
        let token = CString::new(token).unwrap();
        // SAFETY: valid strings and callback; the recorder outlives the instance.
        let c = unsafe {
            fmi3InstantiateCoSimulation(
                c"test".as_ptr(),
                token.as_ptr(),
                ptr::null(),
                false,
                false,
                false,
                false,
                ptr::null(),
                0,
                (&*recorder as *const Recorder).cast_mut().cast(),
                Some(record),
                None,
                crate::tests::fixture::registry(),
            )
        };
        Fmu { c, recorder }
    }

    pub(crate) fn lag() -> Fmu {
        let f = Fmu::try_new(guid::<Lag>());
        assert!(!f.c.is_null(), "{:?}", f.messages());
        f
    }

    /// Lag in step mode at t = 0.
    pub(crate) fn lag_stepping() -> Fmu {
        let f = Fmu::lag();
        // SAFETY: a live instance.
        unsafe {
            assert_eq!(
                fmi3EnterInitializationMode(f.c, false, 0.0, 0.0, false, 0.0),
                Status::Ok
            );
            assert_eq!(fmi3ExitInitializationMode(f.c), Status::Ok);
        }
        f
    }

    pub(crate) fn messages(&self) -> Vec<String> {
        self.recorder
            .lines
            .lock()
            .unwrap()
            .iter()
            .map(|l| l.2.clone())
            .collect()
    }

    pub(crate) fn logged(&self, needle: &str) -> bool {
        self.messages().iter().any(|m| m.contains(needle))
    }

    pub(crate) fn clear(&self) {
        self.recorder.lines.lock().unwrap().clear();
    }

    /// Asserts that a refused call left the instance in Error (it accepts fmi3Reset, which
    /// also ends the test's use of it) or, after a panic, in Fatal (it refuses even that): the
    /// state as the master can tell it.
    pub(crate) fn assert_failed(&self, fatal: bool, what: &str) {
        // SAFETY: a live instance.
        let status = unsafe { fmi3Reset(self.c) };
        if fatal {
            assert_eq!(status, Status::Error, "{what}");
            assert!(
                self.logged("illegal call sequence: fmi3Reset in state Fatal"),
                "{what}: {:?}",
                self.messages()
            );
        } else {
            assert_eq!(status, Status::Ok, "{what}: {:?}", self.messages());
        }
    }

    pub(crate) fn step(&self, t: f64, h: f64) -> (Status, f64) {
        let (mut a, mut b, mut e, mut last) = (true, true, true, f64::NAN);
        // SAFETY: a live instance and writable locals.
        let status = unsafe { fmi3DoStep(self.c, t, h, false, &mut a, &mut b, &mut e, &mut last) };
        if status <= Status::Warning {
            assert!(!a && !b && !e, "the step's flags are all false");
        }
        (status, last)
    }

    pub(crate) fn get_f64(&self, vr: u32) -> f64 {
        let mut v = f64::NAN;
        // SAFETY: a live instance, one value reference, one slot.
        assert_eq!(
            unsafe { fmi3GetFloat64(self.c, &vr, 1, &mut v, 1) },
            Status::Ok
        );
        v
    }

    pub(crate) fn set_f64(&self, vr: u32, v: f64) -> Status {
        // SAFETY: as above.
        unsafe { fmi3SetFloat64(self.c, &vr, 1, &v, 1) }
    }

    pub(crate) fn get_state(&self) -> fmi3FMUState {
        let mut s = ptr::null_mut();
        // SAFETY: a live instance and a writable slot.
        assert_eq!(unsafe { fmi3GetFMUState(self.c, &mut s) }, Status::Ok);
        s
    }

    pub(crate) fn serialize(&self, s: fmi3FMUState) -> Vec<u8> {
        let mut n = 0;
        // SAFETY: a live instance; the buffer has the size the FMU gave.
        unsafe {
            assert_eq!(fmi3SerializedFMUStateSize(self.c, s, &mut n), Status::Ok);
            let mut bytes = vec![0u8; n];
            assert_eq!(
                fmi3SerializeFMUState(self.c, s, bytes.as_mut_ptr(), n),
                Status::Ok
            );
            bytes
        }
    }

    pub(crate) fn deserialize(&self, bytes: &[u8]) -> (Status, fmi3FMUState) {
        let mut s = ptr::null_mut();
        // SAFETY: a live instance, the bytes and a writable slot.
        let status =
            unsafe { fmi3DeserializeFMUState(self.c, bytes.as_ptr(), bytes.len(), &mut s) };
        (status, s)
    }
}

impl Drop for Fmu {
    fn drop(&mut self) {
        // SAFETY: a live instance (or NULL), freed once.
        unsafe { fmi3FreeInstance(self.c) }
    }
}

/// Calls `call` with harmless arguments: NULL arrays of length 0, NULL out-pointers.
pub(crate) unsafe fn invoke(call: Call, c: fmi3Instance) -> Status {
    // SAFETY: every pointer is NULL with a length of 0 or an out-pointer the FMU checks.
    unsafe {
        match call {
            Call::SetDebugLogging => fmi3SetDebugLogging(c, false, 0, ptr::null()),
            Call::FreeInstance => {
                fmi3FreeInstance(c);
                Status::Ok
            }
            Call::EnterInitializationMode => {
                fmi3EnterInitializationMode(c, false, 0.0, 0.0, false, 0.0)
            }
            Call::ExitInitializationMode => fmi3ExitInitializationMode(c),
            Call::EnterEventMode => fmi3EnterEventMode(c),
            Call::Terminate => fmi3Terminate(c),
            Call::Reset => fmi3Reset(c),
            Call::GetFloat32 => fmi3GetFloat32(c, ptr::null(), 0, ptr::null_mut(), 0),
            Call::GetFloat64 => fmi3GetFloat64(c, ptr::null(), 0, ptr::null_mut(), 0),
            Call::GetInt8 => fmi3GetInt8(c, ptr::null(), 0, ptr::null_mut(), 0),
            Call::GetUInt8 => fmi3GetUInt8(c, ptr::null(), 0, ptr::null_mut(), 0),
            Call::GetInt16 => fmi3GetInt16(c, ptr::null(), 0, ptr::null_mut(), 0),
            Call::GetUInt16 => fmi3GetUInt16(c, ptr::null(), 0, ptr::null_mut(), 0),
            Call::GetInt32 => fmi3GetInt32(c, ptr::null(), 0, ptr::null_mut(), 0),
            Call::GetUInt32 => fmi3GetUInt32(c, ptr::null(), 0, ptr::null_mut(), 0),
            Call::GetInt64 => fmi3GetInt64(c, ptr::null(), 0, ptr::null_mut(), 0),
            Call::GetUInt64 => fmi3GetUInt64(c, ptr::null(), 0, ptr::null_mut(), 0),
            Call::GetBoolean => fmi3GetBoolean(c, ptr::null(), 0, ptr::null_mut(), 0),
            Call::GetString => fmi3GetString(c, ptr::null(), 0, ptr::null_mut(), 0),
            Call::GetBinary => {
                fmi3GetBinary(c, ptr::null(), 0, ptr::null_mut(), ptr::null_mut(), 0)
            }
            Call::GetClock => fmi3GetClock(c, ptr::null(), 0, ptr::null_mut()),
            Call::SetFloat32 => fmi3SetFloat32(c, ptr::null(), 0, ptr::null(), 0),
            Call::SetFloat64 => fmi3SetFloat64(c, ptr::null(), 0, ptr::null(), 0),
            Call::SetInt8 => fmi3SetInt8(c, ptr::null(), 0, ptr::null(), 0),
            Call::SetUInt8 => fmi3SetUInt8(c, ptr::null(), 0, ptr::null(), 0),
            Call::SetInt16 => fmi3SetInt16(c, ptr::null(), 0, ptr::null(), 0),
            Call::SetUInt16 => fmi3SetUInt16(c, ptr::null(), 0, ptr::null(), 0),
            Call::SetInt32 => fmi3SetInt32(c, ptr::null(), 0, ptr::null(), 0),
            Call::SetUInt32 => fmi3SetUInt32(c, ptr::null(), 0, ptr::null(), 0),
            Call::SetInt64 => fmi3SetInt64(c, ptr::null(), 0, ptr::null(), 0),
            Call::SetUInt64 => fmi3SetUInt64(c, ptr::null(), 0, ptr::null(), 0),
            Call::SetBoolean => fmi3SetBoolean(c, ptr::null(), 0, ptr::null(), 0),
            Call::SetString => fmi3SetString(c, ptr::null(), 0, ptr::null(), 0),
            Call::SetBinary => fmi3SetBinary(c, ptr::null(), 0, ptr::null(), ptr::null(), 0),
            Call::SetClock => fmi3SetClock(c, ptr::null(), 0, ptr::null()),
            Call::GetNumberOfVariableDependencies => {
                fmi3GetNumberOfVariableDependencies(c, 0, ptr::null_mut())
            }
            Call::GetVariableDependencies => fmi3GetVariableDependencies(
                c,
                0,
                ptr::null_mut(),
                ptr::null_mut(),
                ptr::null_mut(),
                ptr::null_mut(),
                0,
            ),
            Call::GetFMUState => fmi3GetFMUState(c, ptr::null_mut()),
            Call::SetFMUState => fmi3SetFMUState(c, ptr::null_mut()),
            Call::FreeFMUState => fmi3FreeFMUState(c, ptr::null_mut()),
            Call::SerializedFMUStateSize => {
                fmi3SerializedFMUStateSize(c, ptr::null_mut(), ptr::null_mut())
            }
            Call::SerializeFMUState => {
                fmi3SerializeFMUState(c, ptr::null_mut(), ptr::null_mut(), 0)
            }
            Call::DeserializeFMUState => {
                fmi3DeserializeFMUState(c, ptr::null(), 0, ptr::null_mut())
            }
            Call::GetDirectionalDerivative => fmi3GetDirectionalDerivative(
                c,
                ptr::null(),
                0,
                ptr::null(),
                0,
                ptr::null(),
                0,
                ptr::null_mut(),
                0,
            ),
            Call::GetAdjointDerivative => fmi3GetAdjointDerivative(
                c,
                ptr::null(),
                0,
                ptr::null(),
                0,
                ptr::null(),
                0,
                ptr::null_mut(),
                0,
            ),
            Call::EnterConfigurationMode => fmi3EnterConfigurationMode(c),
            Call::ExitConfigurationMode => fmi3ExitConfigurationMode(c),
            Call::GetIntervalDecimal => {
                fmi3GetIntervalDecimal(c, ptr::null(), 0, ptr::null_mut(), ptr::null_mut())
            }
            Call::GetIntervalFraction => fmi3GetIntervalFraction(
                c,
                ptr::null(),
                0,
                ptr::null_mut(),
                ptr::null_mut(),
                ptr::null_mut(),
            ),
            Call::GetShiftDecimal => fmi3GetShiftDecimal(c, ptr::null(), 0, ptr::null_mut()),
            Call::GetShiftFraction => {
                fmi3GetShiftFraction(c, ptr::null(), 0, ptr::null_mut(), ptr::null_mut())
            }
            Call::SetIntervalDecimal => fmi3SetIntervalDecimal(c, ptr::null(), 0, ptr::null()),
            Call::SetIntervalFraction => {
                fmi3SetIntervalFraction(c, ptr::null(), 0, ptr::null(), ptr::null())
            }
            Call::SetShiftDecimal => fmi3SetShiftDecimal(c, ptr::null(), 0, ptr::null()),
            Call::SetShiftFraction => {
                fmi3SetShiftFraction(c, ptr::null(), 0, ptr::null(), ptr::null())
            }
            Call::EvaluateDiscreteStates => fmi3EvaluateDiscreteStates(c),
            Call::UpdateDiscreteStates => fmi3UpdateDiscreteStates(
                c,
                ptr::null_mut(),
                ptr::null_mut(),
                ptr::null_mut(),
                ptr::null_mut(),
                ptr::null_mut(),
                ptr::null_mut(),
            ),
            Call::EnterContinuousTimeMode => fmi3EnterContinuousTimeMode(c),
            Call::CompletedIntegratorStep => {
                fmi3CompletedIntegratorStep(c, false, ptr::null_mut(), ptr::null_mut())
            }
            Call::SetTime => fmi3SetTime(c, 0.0),
            Call::SetContinuousStates => fmi3SetContinuousStates(c, ptr::null(), 0),
            Call::GetContinuousStateDerivatives => {
                fmi3GetContinuousStateDerivatives(c, ptr::null_mut(), 0)
            }
            Call::GetEventIndicators => fmi3GetEventIndicators(c, ptr::null_mut(), 0),
            Call::GetContinuousStates => fmi3GetContinuousStates(c, ptr::null_mut(), 0),
            Call::GetNominalsOfContinuousStates => {
                fmi3GetNominalsOfContinuousStates(c, ptr::null_mut(), 0)
            }
            Call::GetNumberOfEventIndicators => fmi3GetNumberOfEventIndicators(c, ptr::null_mut()),
            Call::GetNumberOfContinuousStates => {
                fmi3GetNumberOfContinuousStates(c, ptr::null_mut())
            }
            Call::EnterStepMode => fmi3EnterStepMode(c),
            Call::GetOutputDerivatives => {
                fmi3GetOutputDerivatives(c, ptr::null(), 0, ptr::null(), ptr::null_mut(), 0)
            }
            Call::DoStep => fmi3DoStep(
                c,
                0.0,
                0.0,
                false,
                ptr::null_mut(),
                ptr::null_mut(),
                ptr::null_mut(),
                ptr::null_mut(),
            ),
            Call::ActivateModelPartition => fmi3ActivateModelPartition(c, 0, 0.0),
        }
    }
}

/// Brings a fresh Lag instance into `state`.
pub(crate) fn lag_in(state: State) -> Fmu {
    let f = Fmu::lag();
    // SAFETY: a live instance.
    unsafe {
        match state {
            State::Instantiated => {}
            State::ConfigurationMode => {
                assert_eq!(fmi3EnterConfigurationMode(f.c), Status::Ok);
            }
            State::InitializationMode => {
                assert_eq!(
                    fmi3EnterInitializationMode(f.c, false, 0.0, 0.0, false, 0.0),
                    Status::Ok
                );
            }
            State::StepMode | State::Terminated => {
                assert_eq!(
                    fmi3EnterInitializationMode(f.c, false, 0.0, 0.0, false, 0.0),
                    Status::Ok
                );
                assert_eq!(fmi3ExitInitializationMode(f.c), Status::Ok);
                if state == State::Terminated {
                    assert_eq!(fmi3Terminate(f.c), Status::Ok);
                }
            }
            State::Error => {
                assert_eq!(fmi3ExitInitializationMode(f.c), Status::Error);
            }
            State::Fatal => {
                assert_eq!(
                    fmi3EnterInitializationMode(f.c, false, 0.0, 0.0, false, 0.0),
                    Status::Ok
                );
                assert_eq!(fmi3ExitInitializationMode(f.c), Status::Ok);
                let vr = crate::tests::fixture::vr::U;
                assert_eq!(
                    f.set_f64(vr, crate::tests::fixture::PANIC_INPUT),
                    Status::Ok
                );
                assert_eq!(f.step(0.0, 0.1).0, Status::Fatal);
            }
            other => panic!("{other:?} is not an FMI 3.0 state"),
        }
    }
    f.clear();
    f
}

/// The fixtures exported through the macro into this test binary: every signature checked
/// against the standard's by building the importer's table.
mod exported {
    crate::export_fmi3!(crate::tests::fixture::registry());

    #[test]
    fn the_macro_exports_every_fmi3_function_with_the_standard_signature() {
        let f = fmi3_functions();
        // SAFETY: the table's functions are this binary's own exports.
        unsafe {
            let version = std::ffi::CStr::from_ptr((f.get_version)());
            assert_eq!(version.to_str(), Ok("3.0"));
            assert_eq!(
                (f.do_step)(
                    std::ptr::null_mut(),
                    0.0,
                    0.1,
                    false,
                    std::ptr::null_mut(),
                    std::ptr::null_mut(),
                    std::ptr::null_mut(),
                    std::ptr::null_mut()
                ),
                crate::fmi3::fmi3Error
            );
        }
    }
}
