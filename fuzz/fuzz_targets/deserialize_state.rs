//! fmi2DeSerializeFMUstate on arbitrary bytes. With the first byte's low bit set, the rest is
//! taken as the model's own part of a state and wrapped in a valid header and checksum, so
//! that the fuzzer reaches the models' decoding and what an accepted state does to the next
//! steps; otherwise the bytes go in as they are.
#![no_main]
#![feature(c_variadic)]

#[path = "common.rs"]
mod common;

use libfuzzer_sys::fuzz_target;
use fmi_export::functions::*;
use fmi_export::types::Fmi2Status;
use std::ptr;

const MAGIC: &[u8; 8] = b"RHBFMUST";
const VERSION: u32 = 1;

fn fnv1a(bytes: &[u8]) -> u64 {
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    for &b in bytes {
        h ^= u64::from(b);
        h = h.wrapping_mul(0x0000_0100_0000_01b3);
    }
    h
}

/// A state in the layer's format around `model`, in StepComplete at t = 0.
fn wrap(guid: &str, model: &[u8]) -> Vec<u8> {
    let mut out = Vec::new();
    out.extend_from_slice(MAGIC);
    out.extend_from_slice(&VERSION.to_le_bytes());
    out.extend_from_slice(&(guid.len() as u32).to_le_bytes());
    out.extend_from_slice(guid.as_bytes());
    out.push(2); // StepComplete
    out.extend_from_slice(&0f64.to_le_bytes());
    out.extend_from_slice(&0f64.to_le_bytes());
    for _ in 0..2 {
        out.push(0);
        out.extend_from_slice(&0f64.to_le_bytes());
    }
    out.extend_from_slice(&(model.len() as u64).to_le_bytes());
    out.extend_from_slice(model);
    let sum = fnv1a(&out);
    out.extend_from_slice(&sum.to_le_bytes());
    out
}

fuzz_target!(|data: &[u8]| {
    let Some((&mode, rest)) = data.split_first() else {
        return;
    };
    let which = usize::from(mode >> 1 & 1);
    let logging = mode & 4 != 0;
    let c = common::instantiate(which, logging);
    let guid = rehab_fmu::models::REGISTRY[which].guid();
    let bytes = if mode & 1 != 0 {
        wrap(guid, rest)
    } else {
        rest.to_vec()
    };
    // SAFETY: `c` is live; the byte buffer and the out-pointers are locals of the right size.
    unsafe {
        common::check(fmi2SetupExperiment(c, 0, 0.0, 0.0, 0, 0.0), "setup");
        common::check(fmi2EnterInitializationMode(c), "enter");
        common::check(fmi2ExitInitializationMode(c), "exit");
        let mut state = ptr::null_mut();
        let s = fmi2DeSerializeFMUstate(c, bytes.as_ptr().cast(), bytes.len(), &mut state);
        common::check(s, "fmi2DeSerializeFMUstate");
        if s == Fmi2Status::Ok {
            let s = fmi2SetFMUstate(c, state);
            common::check(s, "fmi2SetFMUstate");
            if s == Fmi2Status::Ok {
                let mut t = 0.0;
                let _ = fmi2GetRealStatus(c, 2, &mut t);
                for k in 0..3 {
                    common::check(fmi2DoStep(c, t + k as f64 * 1e-3, 1e-3, 1), "fmi2DoStep");
                }
                let vrs: Vec<u32> = (0..6).collect();
                let mut v = [0.0; 6];
                common::check(
                    fmi2GetReal(c, vrs.as_ptr(), 6, v.as_mut_ptr()),
                    "fmi2GetReal",
                );
                let mut size = 0;
                if fmi2SerializedFMUstateSize(c, state, &mut size) == Fmi2Status::Ok {
                    let mut out = vec![0u8; size];
                    let s = fmi2SerializeFMUstate(c, state, out.as_mut_ptr().cast(), size);
                    common::check(s, "fmi2SerializeFMUstate");
                }
            }
            common::check(fmi2FreeFMUstate(c, &mut state), "fmi2FreeFMUstate");
        }
        // whatever happened, a reset gives a working instance
        common::check(fmi2Reset(c), "fmi2Reset");
    }
    common::free_instance(c);
});
