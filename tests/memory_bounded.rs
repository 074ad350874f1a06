//! Bounded memory: a controller instance holds what its learning buffers need for one task
//! period — sized once, from T and the sample time, at initialization — and nothing it holds
//! grows with the length of a run, saved FMU states included.
//!
//! Heap bytes are counted by a global allocator around the exported C functions, called in
//! process (see `alloc_ffi`). Run with `--nocapture` for the figures.

mod alloc_ffi;

use alloc_ffi::{live_bytes, take_peak_bytes, Fmu, CONTROLLER_TO_LEG, LEG_TO_CONTROLLER};
use std::ptr;

const H: f64 = 1e-3;
/// Bytes of one slot of the learning buffer: K, D (2×2) and τ_c (2), in f64.
const SLOT: i64 = 10 * 8;
const MIB: i64 = 1 << 20;

/// What an initialized instance holds: (bytes held, most bytes held on the way there).
fn instance_bytes(identifier: &str, params: &[(&str, f64)]) -> (Fmu, i64, i64) {
    let fmu = Fmu::instantiate(identifier, false);
    let (vr, v): (Vec<u32>, Vec<f64>) = params.iter().map(|(n, v)| (fmu.vr(n), *v)).unzip();
    let before = live_bytes();
    take_peak_bytes();
    fmu.set_real(&vr, &v);
    fmu.initialize(0.0, None);
    let held = fmu.instantiate_bytes + live_bytes() - before;
    let peak = fmu
        .instantiate_peak
        .max(fmu.instantiate_bytes + take_peak_bytes() - before);
    (fmu, held, peak)
}

#[test]
fn a_controller_instance_is_its_learning_buffer_and_a_few_kilobytes() {
    // The first instance of a model also builds the model's static variable table.
    drop(Fmu::instantiate("RehabController", false));
    drop(Fmu::instantiate("Leg2Dof", false));

    let (_c, paper, paper_peak) = instance_bytes("RehabController", &[]);
    // A 20 s task, with the trajectory slowed to one repetition per period.
    let (_c, long, _) = instance_bytes(
        "RehabController",
        &[("T", 20.0), ("qd_omega", 0.1 * std::f64::consts::PI)],
    );
    let (_c, fine, _) = instance_bytes("RehabController", &[("ts", 5e-4)]);
    let (_l, leg, leg_peak) = instance_bytes("Leg2Dof", &[]);
    println!("heap bytes per initialized instance (peak during instantiation and initialization):");
    println!("  RehabController, T = 10 s, ts = 1 ms:   {paper:>9} ({paper_peak})");
    println!("  RehabController, T = 20 s, ts = 1 ms:   {long:>9}");
    println!("  RehabController, T = 10 s, ts = 0.5 ms: {fine:>9}");
    println!("  Leg2Dof:                                {leg:>9} ({leg_peak})");

    // One slot per sample of the period, and the rest does not depend on T or ts.
    let buffer = 10_000 * SLOT;
    assert_eq!(
        long - paper,
        buffer,
        "T = 20 s holds one more period of slots"
    );
    assert_eq!(fine - paper, buffer, "ts = 0.5 ms holds twice the slots");
    let rest = paper - buffer;
    println!("  of which the learning buffer {buffer}, everything else {rest}");
    assert!(
        (0..16 * 1024).contains(&rest),
        "{rest} bytes besides the buffer"
    );
    assert!(paper <= MIB, "{paper} bytes > 1 MiB");
    assert!(paper_peak <= MIB, "{paper_peak} bytes at the peak > 1 MiB");
    assert!(leg < 64 * 1024, "{leg} bytes for the leg");
}

/// The serialized size of an FMU state taken now.
fn state_size(fmu: &Fmu) -> usize {
    let mut state = ptr::null_mut();
    let mut size = 0;
    // SAFETY: a live instance; the state is made, measured and freed here.
    unsafe {
        assert_eq!((fmu.fx().get_fmu_state)(fmu.c(), &mut state) as i32, 0);
        assert_eq!(
            (fmu.fx().serialized_fmu_state_size)(fmu.c(), state, &mut size) as i32,
            0
        );
        assert_eq!((fmu.fx().free_fmu_state)(fmu.c(), &mut state) as i32, 0);
    }
    size
}

#[test]
fn nothing_grows_with_the_length_of_a_run() {
    let ctrl = Fmu::instantiate("RehabController", false);
    let leg = Fmu::instantiate("Leg2Dof", false);
    ctrl.initialize(0.0, None);
    leg.initialize(0.0, None);
    let (leg_out, ctrl_in) = (leg.vrs(LEG_TO_CONTROLLER), ctrl.vrs(LEG_TO_CONTROLLER));
    let (ctrl_out, leg_in) = (ctrl.vrs(CONTROLLER_TO_LEG), leg.vrs(CONTROLLER_TO_LEG));
    let (mut x, mut u) = ([0.0; 6], [0.0; 6]);

    // The first saved state also sizes the table an instance keeps its states in.
    let sizes = (state_size(&ctrl), state_size(&leg));
    let held = live_bytes();
    assert_eq!((state_size(&ctrl), state_size(&leg)), sizes);
    assert_eq!(live_bytes(), held, "a freed FMU state gives back its bytes");
    let mut k = 0u64;
    // The paper's run twice over: long after its last event, every mode has been visited.
    // Printed at the end: captured output is kept on the heap of this thread.
    let stops = [10.0, 100.0, 280.0, 560.0];
    let mut seen = [(0i64, (0usize, 0usize)); 4];
    for (stop, seen) in stops.iter().zip(&mut seen) {
        while (k as f64) * H < stop - 0.5 * H {
            let t = k as f64 * H;
            leg.get_real(&leg_out, &mut x);
            ctrl.set_real(&ctrl_in, &x);
            let _ = ctrl.do_step(t, H); // checked inside
            ctrl.get_real(&ctrl_out, &mut u);
            leg.set_real(&leg_in, &u);
            let _ = leg.do_step(t, H); // checked inside
            k += 1;
        }
        *seen = (live_bytes() - held, (state_size(&ctrl), state_size(&leg)));
    }
    for (stop, (grown, now)) in stops.iter().zip(seen) {
        println!(
            "t = {stop:>5} s: {grown:+} heap bytes since initialization, FMU states of {} and {} bytes",
            now.0, now.1
        );
        assert_eq!(grown, 0, "heap grown by t = {stop} s");
        // A state's size varies by a few bytes (varint counters, optional fields set once
        // the run is under way, such as a stop's hold), never with the length of the run.
        assert!(
            now.0.abs_diff(sizes.0) <= 128 && now.1.abs_diff(sizes.1) <= 64,
            "FMU state sizes at t = {stop} s: {now:?}, at the start {sizes:?}"
        );
    }
}
