//! Instances are independent: eight co-simulations on eight threads through one loaded shared
//! library give, step for step and bit for bit, what the same eight give one after another.

use crate::common;

use common::reliability::*;
use fmi_import::Instance;
use std::sync::Barrier;

/// Eight different sessions: each scenario of the virtual patient, with the paper's
/// parameters and with a stiffer initial assistance and a lower torque limit.
fn sessions() -> Vec<(&'static str, f64, f64)> {
    let mut v = Vec::new();
    for scenario in ["paper", "weak", "strong", "passive"] {
        v.push((scenario, 4.0, 200.0));
        v.push((scenario, 6.0, 150.0));
    }
    v
}

/// One digest per step of everything both instances show, over 12 s (a cycle boundary
/// included), for session `i`; `start` lines the threads up before their first step.
fn run(f: &Fmus, i: usize, start: Option<&Barrier>) -> Vec<u64> {
    let (scenario, l0, tau_max) = sessions()[i];
    let configure = |c: &Instance, l: &Instance| {
        let c_vrs = [
            f.vr(Model::Controller, "L0_11"),
            f.vr(Model::Controller, "L0_22"),
            f.vr(Model::Controller, "tau_max"),
        ];
        expect_ok(c.set_real(&c_vrs, &[l0, l0, tau_max]), c, "parameters");
        let s = l
            .set_string(&[f.vr(Model::Leg, "scenario")], &[scenario])
            .unwrap();
        expect_ok(s, l, "scenario");
    };
    let mut sim = CoSim::new(f, configure);
    if let Some(b) = start {
        b.wait();
    }
    sim.digests_until(12.0)
}

#[test]
fn eight_instances_on_eight_threads_equal_sequential_runs() {
    let f = Fmus::load();
    let n = sessions().len();
    assert_eq!(n, 8);
    let sequential: Vec<Vec<u64>> = (0..n).map(|i| run(&f, i, None)).collect();
    // The sessions differ, so a mix-up between instances could not go unseen.
    for i in 0..n {
        for j in 0..i {
            assert_ne!(
                sequential[i], sequential[j],
                "sessions {i} and {j} are alike"
            );
        }
    }
    let barrier = Barrier::new(n);
    let parallel: Vec<Vec<u64>> = std::thread::scope(|s| {
        let handles: Vec<_> = (0..n)
            .map(|i| {
                let (f, barrier) = (&f, &barrier);
                s.spawn(move || run(f, i, Some(barrier)))
            })
            .collect();
        handles.into_iter().map(|h| h.join().unwrap()).collect()
    });
    for i in 0..n {
        assert_eq!(parallel[i].len(), sequential[i].len());
        if let Some(k) = (0..parallel[i].len()).find(|&k| parallel[i][k] != sequential[i][k]) {
            panic!(
                "session {i} ({:?}) on its thread differs from its sequential run at t = {} s",
                sessions()[i],
                k as f64 * H
            );
        }
    }
}

/// Two instances of one model stepped alternately on one thread do not see each other.
#[test]
fn interleaved_instances_on_one_thread_do_not_interfere() {
    let f = Fmus::load();
    let alone: Vec<u64> = run(&f, 3, None);
    let mut a = CoSim::new(&f, |_, _| {});
    let configure = |c: &Instance, l: &Instance| {
        let c_vrs = [
            f.vr(Model::Controller, "L0_11"),
            f.vr(Model::Controller, "L0_22"),
            f.vr(Model::Controller, "tau_max"),
        ];
        expect_ok(c.set_real(&c_vrs, &[6.0, 6.0, 150.0]), c, "parameters");
        let s = l
            .set_string(&[f.vr(Model::Leg, "scenario")], &["weak"])
            .unwrap();
        expect_ok(s, l, "scenario");
    };
    let mut b = CoSim::new(&f, configure);
    let mut together = Vec::new();
    while b.time() < 12.0 - 0.5 * H {
        a.step();
        let s = b.step();
        let mut words = b.observe();
        words.push(s.status.to_raw() as u64);
        together.push(digest(&words));
    }
    assert!(alone == together);
}
