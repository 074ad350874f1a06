//! Memory through the real shared library: 10 000 instantiate/free cycles do not grow the
//! resident set, nor do instances that are freed with FMU states the master forgot, nor
//! loading and unloading the library again and again. The ignored test is the 20 s
//! co-simulation that `scripts/valgrind.sh` runs under memcheck.

mod common;

use common::reliability::*;
use fmi_import::Status;

/// Resident set size of this process, bytes (Linux: /proc/self/statm, in pages).
fn resident_bytes() -> u64 {
    let statm = std::fs::read_to_string("/proc/self/statm").expect("/proc/self/statm");
    let pages: u64 = statm.split_whitespace().nth(1).unwrap().parse().unwrap();
    // SAFETY: sysconf has no preconditions.
    let page = unsafe { libc::sysconf(libc::_SC_PAGESIZE) } as u64;
    pages * page
}

/// One instantiate/free cycle of each model; with `full`, a whole session in between: an
/// initialization, a few steps, a string read, and FMU states taken, serialized,
/// deserialized and left for fmi2FreeInstance to free.
fn cycle(f: &Fmus, full: bool) {
    for m in Model::BOTH {
        let inst = f.instance(m, "cycle");
        if full {
            initialize(&inst);
            for k in 0..5 {
                assert!(inst.do_step(k as f64 * H, H, true).is_success());
            }
            let (s, state) = inst.get_fmu_state();
            expect_ok(s, &inst, "fmi2GetFMUstate");
            let (s, bytes) = inst.serialize_fmu_state(state.as_ref().unwrap());
            expect_ok(s, &inst, "fmi2SerializeFMUstate");
            let (s, again) = inst.deserialize_fmu_state(&bytes);
            expect_ok(s, &inst, "fmi2DeSerializeFMUstate");
            // never freed by the master: fmi2FreeInstance must free them
            let _ = state.unwrap().into_raw();
            let _ = again.unwrap().into_raw();
            if m == Model::Leg {
                let mut v = [None];
                let s = inst.get_string(&[f.vr(m, "scenario")], &mut v);
                assert_eq!(s, Status::Ok);
            }
            // a refused call, whose message is built and logged
            assert_eq!(inst.do_step(0.0, H, true), Status::Error);
        }
        drop(inst);
    }
}

/// Runs `n` cycles after a warm-up and returns (resident before, resident after).
fn measure(f: &Fmus, full: bool, warm_up: usize, n: usize) -> (u64, u64) {
    for _ in 0..warm_up {
        cycle(f, full);
    }
    let before = resident_bytes();
    for _ in 0..n {
        cycle(f, full);
    }
    (before, resident_bytes())
}

/// A leak of even one small allocation per cycle would show: 10 000 × 2 instances × 100 bytes
/// is 2 MB, a forgotten learning buffer 800 kB per cycle. The slack allows for the allocator
/// keeping a few more pages in its free lists; the only test in this binary that runs by
/// default, so no other test allocates meanwhile.
#[test]
fn instantiate_free_cycles_do_not_grow_the_resident_set() {
    const SLACK: u64 = 1 << 20;
    let f = Fmus::load();
    let (before, after) = measure(&f, false, 1_000, 10_000);
    println!(
        "10 000 instantiate/free cycles of both models: resident {:.1} MB before, {:.1} MB after",
        before as f64 / 1e6,
        after as f64 / 1e6
    );
    assert!(
        after <= before + SLACK,
        "resident set grew by {} kB over 10 000 cycles",
        (after - before) / 1024
    );
    let (before, after) = measure(&f, true, 200, 2_000);
    println!(
        "2 000 full sessions with forgotten FMU states: resident {:.1} MB before, {:.1} MB after",
        before as f64 / 1e6,
        after as f64 / 1e6
    );
    assert!(
        after <= before + SLACK,
        "resident set grew by {} kB over 2 000 sessions",
        (after - before) / 1024
    );

    // Loading and unloading the library, as a master does that loads it per run: what the
    // library built for its whole life (variable tables, GUIDs) must go with it.
    let Fmus {
        controller,
        leg,
        controller_lib,
        leg_lib,
    } = Fmus::load();
    drop((controller_lib, leg_lib, leg));
    let binary = controller.binary_path().to_path_buf();
    let guid = controller.model_description().guid.clone();
    let reload = |n: usize| {
        for _ in 0..n {
            let lib = fmi_import::Library::open(&binary).unwrap();
            drop(lib.instantiate("reload", &guid, None, false).unwrap());
        }
    };
    reload(50);
    let before = resident_bytes();
    reload(500);
    let after = resident_bytes();
    println!(
        "500 loads and unloads of the library: resident {:.1} MB before, {:.1} MB after",
        before as f64 / 1e6,
        after as f64 / 1e6
    );
    assert!(
        after <= before + SLACK,
        "resident set grew by {} kB over 500 loads and unloads",
        (after - before) / 1024
    );
}

/// 20 s of the paper's co-simulation through both FMUs, with FMU states saved, serialized,
/// restored and freed, a reset and a few refused calls on the way: what `scripts/valgrind.sh`
/// runs under memcheck (too slow under valgrind for the default run).
#[test]
#[ignore = "run by scripts/valgrind.sh under valgrind memcheck"]
fn a_20_s_cosimulation_for_valgrind() {
    let f = Fmus::load();
    let mut sim = CoSim::new(&f, |c, l| {
        let s = c.set_debug_logging(true, &["logEvents"]).unwrap();
        expect_ok(s, c, "fmi2SetDebugLogging");
        let s = l
            .set_string(&[f.vr(Model::Leg, "scenario")], &["paper"])
            .unwrap();
        expect_ok(s, l, "scenario");
    });
    sim.run_until(10.0, |_| {});
    let (c_bytes, l_bytes) = sim.serialize();
    let reference: Vec<u64> = (0..200)
        .map(|_| {
            sim.step();
            digest(&sim.observe())
        })
        .collect();
    let k = sim.k - 200;
    let mut again = restored(&f, &c_bytes, &l_bytes, k);
    for want in &reference {
        again.step();
        assert_eq!(digest(&again.observe()), *want);
    }
    assert_eq!(sim.c.do_step(0.0, H, true), Status::Error);
    expect_ok(sim.c.reset(), &sim.c, "fmi2Reset");
    drop(sim);
    // with a supervisor stop (a NaN speed for 10 ms) on the way
    while again.time() < 20.0 - 0.5 * H {
        let glitch = (15.0..15.01).contains(&again.time());
        again.step_with(|x| {
            if glitch {
                x[2] = f64::NAN;
            }
        });
    }
    assert!(again.time() >= 20.0 - H);
}
