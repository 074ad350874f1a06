//! FMU states of both models through the real shared library: everything the next step depends
//! on is saved (rollback and resume are bit-identical), the format is versioned and checked,
//! and damaged or foreign bytes are refused without touching the instance.

use crate::common;

use common::reliability::*;
use fmi_import::{ffi, Status};
use std::sync::mpsc;
use std::time::Duration;

#[test]
fn both_models_declare_fmu_states_in_their_xml() {
    let f = Fmus::load();
    for m in Model::BOTH {
        let md = f.md(m);
        assert!(md.can_get_and_set_fmu_state, "{}", m.identifier());
        assert!(md.can_serialize_fmu_state, "{}", m.identifier());
    }
}

/// Runs `n` steps and returns everything both instances show after each.
fn record(sim: &mut CoSim<'_>, n: usize) -> Vec<(Step, Vec<u64>)> {
    (0..n)
        .map(|_| {
            let s = sim.step();
            (s, sim.observe())
        })
        .collect()
}

fn assert_same(first: &[(Step, Vec<u64>)], again: &[(Step, Vec<u64>)], what: &str) {
    assert_eq!(first.len(), again.len());
    for ((s1, a), (s2, b)) in first.iter().zip(again) {
        assert_eq!(s1.t.to_bits(), s2.t.to_bits(), "{what}");
        assert_eq!(s1.status, s2.status, "{what}: status at t = {}", s1.t);
        assert!(a == b, "{what}: outputs differ at t = {}", s1.t);
    }
}

/// Rollback across each kind of event of the paper's run: the exit from the first stop
/// (β smoothing), a cycle boundary in robot-dominant mode (evaluation, η, γ, the learning
/// buffers), the switch to patient-dominant (α smoothing, q̇_h) and the push that stops the
/// robot (brake, supervisor state, the virtual patient's push).
#[test]
fn rollback_replays_bit_for_bit_across_every_kind_of_event() {
    let f = Fmus::load();
    let mut sim = CoSim::new(&f, |_, _| {});
    let windows = [
        (4.0, "leaving the first stop"),
        (29.5, "a cycle boundary with learning"),
        (80.6, "the switch to patient-dominant"),
        (272.9, "the push that stops the robot"),
    ];
    for (t, what) in windows {
        sim.run_until(t, |_| {});
        let k = sim.k;
        let (c_state, l_state) = {
            let (c, l) = sim.save();
            (c.into_raw(), l.into_raw())
        };
        let first = record(&mut sim, 1000);
        let modes: Vec<i32> = first.iter().map(|(s, _)| s.mode).collect();
        let changed = modes.windows(2).any(|w| w[0] != w[1]);
        let cycle_vr = f.vr(Model::Controller, "cycle");
        let mut cycle = [0];
        // The window must contain the event it is about, or the test proves little.
        assert!(
            changed || what.contains("cycle"),
            "{what}: no mode change in the window"
        );

        // SAFETY: the raw states are live states of these instances, set and then freed once.
        unsafe {
            let fc = sim.c.functions();
            assert_eq!((fc.set_fmu_state)(sim.c.component(), c_state), ffi::fmi2OK);
            let fl = sim.l.functions();
            assert_eq!((fl.set_fmu_state)(sim.l.component(), l_state), ffi::fmi2OK);
        }
        sim.k = k;
        expect_ok(sim.c.get_integer(&[cycle_vr], &mut cycle), &sim.c, "cycle");
        let cycle_before = cycle[0];
        let again = record(&mut sim, 1000);
        assert_same(&first, &again, what);
        expect_ok(sim.c.get_integer(&[cycle_vr], &mut cycle), &sim.c, "cycle");
        if what.contains("cycle") {
            assert_eq!(cycle[0], cycle_before + 1, "{what}: no cycle boundary");
        }
        // SAFETY: as above; each state is freed exactly once.
        unsafe {
            let mut c = c_state;
            let mut l = l_state;
            assert_eq!(
                (sim.c.functions().free_fmu_state)(sim.c.component(), &mut c),
                ffi::fmi2OK
            );
            assert_eq!(
                (sim.l.functions().free_fmu_state)(sim.l.component(), &mut l),
                ffi::fmi2OK
            );
            assert!(c.is_null() && l.is_null());
        }
    }
}

/// A serialized state deserialized into the same instance, and into fresh ones, continues
/// exactly as the original did.
#[test]
fn serialized_states_continue_bit_for_bit_in_the_same_and_in_fresh_instances() {
    let f = Fmus::load();
    let mut sim = CoSim::new(&f, |_, _| {});
    sim.run_until(35.0, |_| {});
    let k = sim.k;
    let (c_bytes, l_bytes) = sim.serialize();
    let first = record(&mut sim, 800);

    for (inst, bytes) in [(&sim.c, &c_bytes), (&sim.l, &l_bytes)] {
        let (s, state) = inst.deserialize_fmu_state(bytes);
        expect_ok(s, inst, "fmi2DeSerializeFMUstate");
        let state = state.unwrap();
        expect_ok(inst.set_fmu_state(&state), inst, "fmi2SetFMUstate");
    }
    sim.k = k;
    let same = record(&mut sim, 800);
    assert_same(&first, &same, "same instances");

    let mut fresh = restored(&f, &c_bytes, &l_bytes, k);
    let other = record(&mut fresh, 800);
    assert_same(&first, &other, "fresh instances");
}

const CHILD_ENV: &str = "REHAB_FMU_RESUME_DIR";

/// A therapy session resumes where the last one stopped. The controller and the leg
/// are serialized at t = 140 s of the paper's run; another process deserializes them into
/// fresh instances and runs on to 280 s; every step of that run equals the uninterrupted one.
#[test]
fn a_session_serialized_at_140_s_resumes_in_another_process_bit_for_bit() {
    let f = Fmus::load();
    if let Some(dir) = std::env::var_os(CHILD_ENV) {
        let dir = std::path::PathBuf::from(dir);
        let c = std::fs::read(dir.join("controller.state")).unwrap();
        let l = std::fs::read(dir.join("leg.state")).unwrap();
        let mut sim = restored(&f, &c, &l, 140_000);
        let digests = run_digests(&mut sim);
        std::fs::write(dir.join("digests"), to_bytes(&digests)).unwrap();
        return;
    }

    let mut sim = CoSim::new(&f, |_, _| {});
    sim.run_until(140.0, |_| {});
    assert_eq!(sim.k, 140_000);
    let (c, l) = sim.serialize();
    let dir = std::env::temp_dir().join(format!("rehab-fmu-resume-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    std::fs::write(dir.join("controller.state"), &c).unwrap();
    std::fs::write(dir.join("leg.state"), &l).unwrap();
    let child = std::process::Command::new(std::env::current_exe().unwrap())
        .args([
            "--exact",
            &common::test_name(
                module_path!(),
                "a_session_serialized_at_140_s_resumes_in_another_process_bit_for_bit",
            ),
            "--test-threads=1",
        ])
        .env(CHILD_ENV, &dir)
        .stdout(std::process::Stdio::piped())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    let expected = run_digests(&mut sim);
    let child = child.wait_with_output().unwrap();
    let resumed = std::fs::read(dir.join("digests"));
    let _ = std::fs::remove_dir_all(&dir);
    assert!(
        child.status.success(),
        "the resuming process failed: {}\n{}",
        String::from_utf8_lossy(&child.stdout),
        String::from_utf8_lossy(&child.stderr)
    );
    let resumed = from_bytes(&resumed.unwrap());
    assert_eq!(resumed.len(), expected.len());
    assert_eq!(expected.len(), 140_000);
    if let Some(i) = (0..expected.len()).find(|&i| expected[i] != resumed[i]) {
        panic!(
            "the resumed run differs from t = {} s on",
            140.0 + i as f64 * H
        );
    }
}

/// One digest per step from here to 280 s of everything both instances show.
fn run_digests(sim: &mut CoSim<'_>) -> Vec<u64> {
    let mut out = Vec::new();
    while sim.time() < 280.0 - 0.5 * H {
        let s = sim.step();
        let mut words = sim.observe();
        words.push(s.status.to_raw() as u64);
        out.push(digest(&words));
    }
    out
}

/// Deserializes `bytes` into an existing saved state `slot` of `inst` (raw, because the safe
/// wrapper always asks for a new one); returns the status and the slot afterwards.
fn deserialize_into(
    inst: &fmi_import::Instance,
    bytes: &[u8],
    slot: ffi::fmi2FMUstate,
) -> (Status, ffi::fmi2FMUstate) {
    let mut slot = slot;
    // SAFETY: `bytes` is readable for its length and `slot` is a live state of `inst` (or
    // NULL); the component is live.
    let raw = unsafe {
        (inst.functions().deserialize_fmu_state)(
            inst.component(),
            bytes.as_ptr().cast(),
            bytes.len(),
            &mut slot,
        )
    };
    (Status::from_raw(raw), slot)
}

/// Every kind of bad byte string, for both models: each answers fmi2Error with a message
/// saying what is wrong, overwrites no saved state and changes nothing the instance shows;
/// afterwards a saved state still brings the instance back and it steps as before.
#[test]
fn damaged_foreign_and_other_version_bytes_are_refused_and_change_nothing() {
    let f = Fmus::load();
    let mut sim = CoSim::new(&f, |_, _| {});
    sim.run_until(31.0, |_| {});
    let k = sim.k;
    let (c_bytes, l_bytes) = sim.serialize();
    let reference = record(&mut sim, 50);

    for (m, good, other) in [
        (Model::Controller, &c_bytes, &l_bytes),
        (Model::Leg, &l_bytes, &c_bytes),
    ] {
        let inst = match m {
            Model::Controller => &sim.c,
            Model::Leg => &sim.l,
        };
        let who = m.identifier();
        let (s, keep) = inst.deserialize_fmu_state(good);
        expect_ok(s, inst, "fmi2DeSerializeFMUstate");
        let keep = keep.unwrap();
        let before = f.observe(m, inst);
        let layout = StateLayout::of(good);

        let mut cases: Vec<(String, Vec<u8>, &str)> = Vec::new();
        cases.push(("empty".into(), Vec::new(), "truncated FMU state"));
        let mut cuts: Vec<usize> = (1..layout.model.start + 16).collect();
        cuts.extend((layout.model.start..good.len()).step_by(good.len() / 50 + 1));
        cuts.push(good.len() - 1);
        for n in cuts {
            let expect = if n < 8 {
                "truncated FMU state"
            } else {
                // a cut inside the tag or GUID reads as a foreign state; anywhere else
                // the length or the checksum no longer fits
                ""
            };
            cases.push((format!("truncated to {n}"), good[..n].to_vec(), expect));
        }
        let mut flips: Vec<usize> = (0..layout.model.start + 32).collect();
        flips.extend((layout.model.start..good.len()).step_by(good.len() / 200 + 1));
        for i in flips {
            let mut b = good.clone();
            b[i] ^= 0x10;
            cases.push((format!("byte {i} changed"), b, ""));
        }
        let mut longer = good.clone();
        longer.push(0);
        cases.push(("one byte too many".into(), longer, ""));
        let mut version = good.clone();
        version[layout.version.clone()].copy_from_slice(&99u32.to_le_bytes());
        reseal(&mut version);
        cases.push((
            "format version 99".into(),
            version,
            "FMU state format version 99 is not supported",
        ));
        cases.push((
            "the other model's state".into(),
            other.clone(),
            "belongs to the model with GUID",
        ));
        let mut tag = good.clone();
        tag[..8].copy_from_slice(b"NOTSTATE");
        cases.push(("another format".into(), tag, "unknown format tag"));
        let mut error_state = good.clone();
        error_state[layout.fmi_state] = 7;
        reseal(&mut error_state);
        cases.push((
            "a state saved in Error".into(),
            error_state,
            "invalid FMI state code",
        ));
        let mut nan_time = good.clone();
        nan_time[layout.time.clone()].copy_from_slice(&f64::NAN.to_le_bytes());
        reseal(&mut nan_time);
        cases.push(("a NaN time".into(), nan_time, "not finite"));

        for (what, bytes, expect) in &cases {
            let (status, slot) = deserialize_into(inst, bytes, keep.as_raw());
            let lines = inst.take_log();
            assert_eq!(status, Status::Error, "{who}, {what}: accepted");
            assert_eq!(slot, keep.as_raw(), "{who}, {what}: the slot was replaced");
            let message = lines
                .iter()
                .find(|l| l.status == Status::Error)
                .map(|l| l.message.clone())
                .unwrap_or_else(|| panic!("{who}, {what}: no error logged"));
            assert!(
                message.starts_with("fmi2DeSerializeFMUstate: ") && message.contains(expect),
                "{who}, {what}: {message}"
            );
            assert!(
                f.observe(m, inst) == before,
                "{who}, {what}: values changed"
            );
        }

        // Model bytes that pass the layer's checks but do not decode are refused when set.
        let mut inner = good.clone();
        for b in &mut inner[layout.model.start..layout.model.start + 64] {
            *b = 0xff;
        }
        reseal(&mut inner);
        let (s, odd) = inst.deserialize_fmu_state(&inner);
        expect_ok(s, inst, "fmi2DeSerializeFMUstate of resealed bytes");
        let odd = odd.unwrap();
        let s = inst.set_fmu_state(&odd);
        expect_error(s, inst, &["fmi2SetFMUstate", who, "state"]);
        assert!(
            f.observe(m, inst) == before,
            "{who}: a refused state changed values"
        );
        drop(odd);

        // The state saved before every refusal still restores the instance.
        expect_ok(inst.set_fmu_state(&keep), inst, "fmi2SetFMUstate");
    }
    sim.k = k;
    let again = record(&mut sim, 50);
    assert_same(&reference, &again, "after the refusals");
}

/// A state saved before initialization ended restores that stage, even while the master has
/// left the parameters in a state that does not validate yet (it sets them one at a time);
/// states saved in StepComplete and Terminated bring those back.
#[test]
fn a_state_saved_in_each_fmi_state_brings_that_state_back() {
    let f = Fmus::load();
    for m in Model::BOTH {
        let inst = f.instance(m, "states");
        let who = m.identifier();
        // Half-set parameters: b above a, or a sub-step of zero, until the next set.
        let (name, bad) = match m {
            Model::Controller => ("b", 0.5),
            Model::Leg => ("max_substep", 0.0),
        };
        let vr = f.vr(m, name);
        let mut value = [0.0];
        let default: f64 = f
            .md(m)
            .variable(name)
            .unwrap()
            .start
            .as_ref()
            .unwrap()
            .parse()
            .unwrap();
        expect_ok(inst.set_real(&[vr], &[bad]), &inst, "set");
        let (s, in_inst) = inst.get_fmu_state();
        expect_ok(s, &inst, "fmi2GetFMUstate in Instantiated");
        let in_inst = in_inst.unwrap();
        expect_ok(inst.set_real(&[vr], &[default]), &inst, "set");
        expect_ok(
            inst.set_fmu_state(&in_inst),
            &inst,
            "fmi2SetFMUstate (Instantiated)",
        );
        // back in Instantiated, with the half-set value: setup is allowed, and the value
        // must be fixed before initialization can end
        expect_ok(
            inst.setup_experiment(None, 0.0, None),
            &inst,
            "fmi2SetupExperiment",
        );
        expect_ok(
            inst.enter_initialization_mode(),
            &inst,
            "fmi2EnterInitializationMode",
        );
        expect_ok(inst.get_real(&[vr], &mut value), &inst, "get");
        assert_eq!(value[0], bad, "{who}");
        expect_ok(inst.set_real(&[vr], &[default]), &inst, "set");
        let (s, in_init) = inst.get_fmu_state();
        expect_ok(s, &inst, "fmi2GetFMUstate in InitializationMode");
        let in_init = in_init.unwrap();
        expect_ok(
            inst.exit_initialization_mode(),
            &inst,
            "fmi2ExitInitializationMode",
        );
        expect_ok(inst.do_step(0.0, H, true), &inst, "fmi2DoStep");
        let (s, in_done) = inst.get_fmu_state();
        expect_ok(s, &inst, "fmi2GetFMUstate in StepComplete");
        let in_done = in_done.unwrap();
        let after_one_step = f.observe(m, &inst);
        expect_ok(inst.do_step(H, H, true), &inst, "fmi2DoStep");
        expect_ok(inst.terminate(), &inst, "fmi2Terminate");
        let (s, in_term) = inst.get_fmu_state();
        expect_ok(s, &inst, "fmi2GetFMUstate in Terminated");
        let in_term = in_term.unwrap();

        expect_ok(
            inst.set_fmu_state(&in_init),
            &inst,
            "fmi2SetFMUstate (Init)",
        );
        expect_ok(
            inst.exit_initialization_mode(),
            &inst,
            "fmi2ExitInitializationMode after restoring InitializationMode",
        );
        expect_ok(
            inst.set_fmu_state(&in_done),
            &inst,
            "fmi2SetFMUstate (Done)",
        );
        assert!(f.observe(m, &inst) == after_one_step, "{who}");
        expect_ok(inst.do_step(H, H, true), &inst, "a step after restoring");
        expect_ok(
            inst.set_fmu_state(&in_term),
            &inst,
            "fmi2SetFMUstate (Term)",
        );
        expect_error(
            inst.do_step(2.0 * H, H, true),
            &inst,
            &["illegal call sequence: fmi2DoStep in state Terminated"],
        );
        // after that refusal the instance is in Error, from which a saved state leads back
        expect_ok(
            inst.set_fmu_state(&in_done),
            &inst,
            "fmi2SetFMUstate from Error",
        );
        expect_ok(
            inst.do_step(H, H, true),
            &inst,
            "a step after leaving Error",
        );
        drop((in_inst, in_init, in_done, in_term));
    }
}

/// A state whose bytes pass every check of the format but whose time lies far from the
/// controller's cycle (a crafted file, say) is refused at the next step instead of making it
/// close 10¹¹ cycles one by one.
#[test]
fn a_crafted_state_far_in_time_is_refused_at_once() {
    let f = Fmus::load();
    let c = f.instance(Model::Controller, "crafted");
    initialize(&c);
    expect_ok(c.do_step(0.0, H, true), &c, "fmi2DoStep");
    let (s, state) = c.get_fmu_state();
    expect_ok(s, &c, "fmi2GetFMUstate");
    let (s, mut bytes) = c.serialize_fmu_state(&state.unwrap());
    expect_ok(s, &c, "fmi2SerializeFMUstate");
    let layout = StateLayout::of(&bytes);
    bytes[layout.time.clone()].copy_from_slice(&1e12f64.to_le_bytes());
    reseal(&mut bytes);
    let (s, crafted) = c.deserialize_fmu_state(&bytes);
    expect_ok(s, &c, "fmi2DeSerializeFMUstate");
    expect_ok(c.set_fmu_state(&crafted.unwrap()), &c, "fmi2SetFMUstate");

    let (tx, rx) = mpsc::channel();
    std::thread::spawn(move || {
        let status = c.do_step(1e12, H, true);
        let _ = tx.send((status, c.take_log()));
    });
    let (status, lines) = rx
        .recv_timeout(Duration::from_secs(20))
        .expect("fmi2DoStep did not return within 20 s");
    assert_eq!(status, Status::Error);
    assert!(
        logged(&lines, &["fmi2DoStep", "task periods into cycle"]),
        "{lines:#?}"
    );
}
