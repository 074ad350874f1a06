//! The FMUs through the C ABI, as an importer calls them: the packaged archives in
//! `target/fmu/` are unpacked and their shared library is opened with `dlopen` (fmi-import),
//! next to the same work done in process (`rehab_fmu::sim`), which gives the cost of the FFI
//! layer.
//!
//! Build the FMUs first: `cargo run --release -p fmu-build -- --no-cosim && cargo bench`.
//!
//! The controller's step is also timed through the FMI 3.0 archive (`target/fmu/fmi3/`,
//! `<mode>/fmi3` next to `<mode>/fmi` in `controller_step`), with fmi-import's FMI 3.0
//! importer: one run compares the two versions' C ABI on the same steps.
//!
//! A step in a given mode is measured on the paper's own closed loop: the run is taken to a
//! stretch where the controller stays in that mode, the FMU state is saved there and the
//! inputs of the stretch are recorded; each timed chunk restores the state (untimed) and
//! replays the recorded inputs, so every timed step is a real step in that mode.

mod common;

use common::fresh;
use criterion::{criterion_group, criterion_main, BatchSize, Criterion, SamplingMode};
use fmi_import::fmi3::{Fmu3, FmuState3, Instance3};
use fmi_import::{Fmu, FmuState, Instance, Library, Status};
use rehab_cosim::master::{Master, Options};
use rehab_fmu::controller::modes::Mode;
use rehab_fmu::controller::params::Params;
use rehab_fmu::controller::sample::Sample;
use rehab_fmu::controller::MultiModeController;
use rehab_fmu::plant::leg::Leg;
use rehab_fmu::plant::patient::Target;
use rehab_fmu::plant::scenario::Scenario;
use rehab_fmu::report::{Row, COLUMNS};
use rehab_fmu::sim::{simulate, ClosedLoop};
use std::hint::black_box;
use std::time::{Duration, Instant};

const H: f64 = 1e-3;
const PAPER_STOP: f64 = 280.0;
const LEG_TO_CONTROLLER: [&str; 6] = ["q1", "q2", "dq1", "dq2", "Fh_x", "Fh_y"];
const CONTROLLER_TO_LEG: [&str; 6] = ["tau1", "tau2", "q_des1", "q_des2", "dq_des1", "dq_des2"];

/// The stretches of the paper run the per-mode benchmarks replay: (name, mode, first step,
/// number of steps). Safety-stop: the start, before the exit at 4.435 s. Robot-dominant:
/// cycle 5, with the learning of Eq 16 running. Patient-dominant: cycle 13.
const WINDOWS: [(&str, Mode, u64, usize); 3] = [
    ("safety_stop", Mode::SafetyStop, 100, 4000),
    ("robot_dominant", Mode::RobotDominant, 40_000, 4000),
    ("patient_dominant", Mode::PatientDominant, 120_000, 4000),
];

/// The packaged FMI 2.0 FMU, fresh.
fn packaged(name: &str) -> Fmu {
    let path = fresh(format!("fmu/{name}.fmu"));
    Fmu::unpack(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

/// The packaged FMI 3.0 FMU, fresh.
fn packaged_fmi3(name: &str) -> Fmu3 {
    let path = fresh(format!("fmu/fmi3/{name}.fmu"));
    Fmu3::unpack(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

/// Both FMUs loaded once; instances are made from the libraries as needed.
struct Fmus {
    ctrl: Fmu,
    leg: Fmu,
    ctrl_lib: Library,
    leg_lib: Library,
}

/// Value references of the coupling.
struct Vrs {
    leg_out: [u32; 6],
    ctrl_in: [u32; 6],
    ctrl_out: [u32; 6],
    leg_in: [u32; 6],
    mode: [u32; 1],
}

fn vrs_of(fmu: &Fmu, names: [&str; 6]) -> [u32; 6] {
    let md = fmu.model_description();
    names.map(|n| md.vr(n).unwrap_or_else(|| panic!("no variable {n}")).0)
}

impl Fmus {
    fn load() -> Fmus {
        let ctrl = packaged("RehabController");
        let leg = packaged("Leg2Dof");
        let ctrl_lib = ctrl.load().unwrap();
        let leg_lib = leg.load().unwrap();
        Fmus {
            ctrl,
            leg,
            ctrl_lib,
            leg_lib,
        }
    }

    fn vrs(&self) -> Vrs {
        Vrs {
            leg_out: vrs_of(&self.leg, LEG_TO_CONTROLLER),
            ctrl_in: vrs_of(&self.ctrl, LEG_TO_CONTROLLER),
            ctrl_out: vrs_of(&self.ctrl, CONTROLLER_TO_LEG),
            leg_in: vrs_of(&self.leg, CONTROLLER_TO_LEG),
            mode: [self.ctrl.model_description().vr("mode").unwrap().0],
        }
    }

    /// Instantiated with logging off, the default an importer gets.
    fn instantiate(&self, controller: bool) -> Instance {
        let (fmu, lib, name) = if controller {
            (&self.ctrl, &self.ctrl_lib, "controller")
        } else {
            (&self.leg, &self.leg_lib, "leg")
        };
        lib.instantiate(
            name,
            &fmu.model_description().guid,
            Some(&fmu.resource_uri()),
            false,
        )
        .unwrap()
    }

    fn initialized(&self, controller: bool) -> Instance {
        let i = self.instantiate(controller);
        initialize(&i);
        i
    }
}

fn initialize(i: &Instance) {
    ok(i.setup_experiment(None, 0.0, None));
    ok(i.enter_initialization_mode());
    ok(i.exit_initialization_mode());
}

#[inline(always)]
fn ok(s: Status) {
    if s != Status::Ok {
        panic!("answered {s:?}");
    }
}

/// One Gauss–Seidel communication step of the interface contract; `x` receives the leg's
/// outputs at t, `u` the controller's command.
#[inline(always)]
fn couple(c: &Instance, l: &Instance, v: &Vrs, t: f64, x: &mut [f64; 6], u: &mut [f64; 6]) {
    ok(l.get_real(&v.leg_out, x));
    ok(c.set_real(&v.ctrl_in, x));
    ok(c.do_step(t, H, true));
    ok(c.get_real(&v.ctrl_out, u));
    ok(l.set_real(&v.leg_in, u));
    ok(l.do_step(t, H, true));
}

/// The FMI 3.0 pair, initialized, with the value references of the coupling.
struct Pair3 {
    ctrl: Instance3,
    leg: Instance3,
    v: Vrs,
}

fn instantiate3(fmu: &Fmu3, name: &str) -> Instance3 {
    let i = fmu
        .load()
        .unwrap()
        .instantiate_co_simulation(
            name,
            &fmu.model_description().instantiation_token,
            Some(&fmu.resource_path()),
            false,
        )
        .unwrap();
    ok(i.enter_initialization_mode(None, 0.0, None));
    ok(i.exit_initialization_mode());
    i
}

impl Pair3 {
    fn load() -> Pair3 {
        let (ctrl, leg) = (packaged_fmi3("RehabController"), packaged_fmi3("Leg2Dof"));
        let vrs = |fmu: &Fmu3, names: [&str; 6]| {
            names.map(|n| {
                let md = fmu.model_description();
                md.vr(n).unwrap_or_else(|| panic!("no variable {n}")).0
            })
        };
        let v = Vrs {
            leg_out: vrs(&leg, LEG_TO_CONTROLLER),
            ctrl_in: vrs(&ctrl, LEG_TO_CONTROLLER),
            ctrl_out: vrs(&ctrl, CONTROLLER_TO_LEG),
            leg_in: vrs(&leg, CONTROLLER_TO_LEG),
            mode: [ctrl.model_description().vr("mode").unwrap().0],
        };
        Pair3 {
            ctrl: instantiate3(&ctrl, "controller"),
            leg: instantiate3(&leg, "leg"),
            v,
        }
    }

    /// [`couple`] through FMI 3.0.
    #[inline(always)]
    fn couple(&self, t: f64, x: &mut [f64; 6], u: &mut [f64; 6]) {
        let (c, l, v) = (&self.ctrl, &self.leg, &self.v);
        ok(l.get_float64(&v.leg_out, x));
        ok(c.set_float64(&v.ctrl_in, x));
        ok(c.do_step(t, H, true).status);
        ok(c.get_float64(&v.ctrl_out, u));
        ok(l.set_float64(&v.leg_in, u));
        ok(l.do_step(t, H, true).status);
    }

    /// The controller's state at the first step of each window, reached on the paper run
    /// through the FMI 3.0 pair; `windows` (recorded through FMI 2.0) must see the same
    /// inputs there, which the `fmi3_cosim` test pins bit for bit.
    fn record(&self, windows: &[Window<'_>]) -> Vec<FmuState3<'_>> {
        let (mut x, mut u) = ([0.0; 6], [0.0; 6]);
        let mut k = 0u64;
        let mut states = Vec::new();
        for w in windows {
            while k < w.k0 {
                self.couple(k as f64 * H, &mut x, &mut u);
                k += 1;
            }
            states.push(self.ctrl.get_fmu_state().1.unwrap());
            ok(self.leg.get_float64(&self.v.leg_out, &mut x));
            assert_eq!(x, w.x[0], "{}: FMI 3.0 and FMI 2.0 inputs differ", w.name);
        }
        states
    }
}

/// A stretch of the paper run: the states at its first step and every coupling value in it.
struct Window<'a> {
    name: &'static str,
    k0: u64,
    ctrl_state: FmuState<'a>,
    leg_state: FmuState<'a>,
    /// controller inputs (leg outputs) per step
    x: Vec<[f64; 6]>,
    /// leg inputs (controller outputs) per step
    u: Vec<[f64; 6]>,
    /// the in-process controller and leg at the first step
    ctrl: MultiModeController,
    leg: Leg,
}

/// Runs the paper's closed loop through the FMUs and in process side by side up to the end
/// of the last window, keeping what each window needs.
fn record<'a>(c: &'a Instance, l: &'a Instance, v: &Vrs) -> Vec<Window<'a>> {
    let mut sim =
        ClosedLoop::new(Params::default(), Scenario::built_in("paper").unwrap(), H).unwrap();
    let mut out = Vec::new();
    let (mut x, mut u, mut mode) = ([0.0; 6], [0.0; 6], [0]);
    let mut k = 0u64;
    for (name, want, k0, len) in WINDOWS {
        while k < k0 {
            couple(c, l, v, k as f64 * H, &mut x, &mut u);
            sim.step();
            k += 1;
        }
        let mut w = Window {
            name,
            k0,
            ctrl_state: c.get_fmu_state().1.unwrap(),
            leg_state: l.get_fmu_state().1.unwrap(),
            x: Vec::with_capacity(len),
            u: Vec::with_capacity(len),
            ctrl: sim.controller.clone(),
            leg: sim.leg.clone(),
        };
        for _ in 0..len {
            couple(c, l, v, k as f64 * H, &mut x, &mut u);
            ok(c.get_integer(&v.mode, &mut mode));
            assert_eq!(mode[0], want as i32, "{name}: mode at step {k}");
            let rec = sim.step();
            assert!(
                (rec.cmd.tau[0] - u[0]).abs() <= 1e-12 * u[0].abs().max(1.0),
                "{name}: in process and through the FMU differ at step {k}"
            );
            w.x.push(x);
            w.u.push(u);
            k += 1;
        }
        out.push(w);
    }
    out
}

/// Times `iters` steps of `step(s, i)` over a window of `len` steps, rewinding `s` with
/// `rewind` (untimed) at the start and whenever the window runs out.
fn replay<S>(
    iters: u64,
    len: usize,
    s: &mut S,
    mut rewind: impl FnMut(&mut S),
    mut step: impl FnMut(&mut S, usize),
) -> Duration {
    let mut total = Duration::ZERO;
    let mut done = 0u64;
    while done < iters {
        rewind(s);
        let n = (iters - done).min(len as u64) as usize;
        let start = Instant::now();
        for i in 0..n {
            step(s, i);
        }
        total += start.elapsed();
        done += n as u64;
    }
    total
}

fn sample(x: &[f64; 6]) -> Sample {
    Sample {
        q: [x[0], x[1]].into(),
        dq: [x[2], x[3]].into(),
        fh: [x[4], x[5]].into(),
        resume: false,
    }
}

fn steps(cr: &mut Criterion) {
    let fmus = Fmus::load();
    let v = fmus.vrs();
    let c = fmus.initialized(true);
    let l = fmus.initialized(false);
    let windows = record(&c, &l, &v);

    let pair3 = Pair3::load();
    let states3 = pair3.record(&windows);

    let mut g = cr.benchmark_group("controller_step");
    for (w, state3) in windows.iter().zip(&states3) {
        g.bench_function(format!("{}/fmi", w.name), |b| {
            let mut u = [0.0; 6];
            b.iter_custom(|iters| {
                replay(
                    iters,
                    w.x.len(),
                    &mut u,
                    |_| ok(c.set_fmu_state(&w.ctrl_state)),
                    |u, i| {
                        let t = (w.k0 + i as u64) as f64 * H;
                        ok(c.set_real(&v.ctrl_in, black_box(&w.x[i])));
                        ok(c.do_step(t, H, true));
                        ok(c.get_real(&v.ctrl_out, u));
                        black_box(u);
                    },
                )
            })
        });
        g.bench_function(format!("{}/fmi3", w.name), |b| {
            let c3 = &pair3.ctrl;
            let mut u = [0.0; 6];
            b.iter_custom(|iters| {
                replay(
                    iters,
                    w.x.len(),
                    &mut u,
                    |_| ok(c3.set_fmu_state(state3)),
                    |u, i| {
                        let t = (w.k0 + i as u64) as f64 * H;
                        ok(c3.set_float64(&pair3.v.ctrl_in, black_box(&w.x[i])));
                        ok(c3.do_step(t, H, true).status);
                        ok(c3.get_float64(&pair3.v.ctrl_out, u));
                        black_box(u);
                    },
                )
            })
        });
        g.bench_function(format!("{}/in_process", w.name), |b| {
            let mut ctrl = w.ctrl.clone();
            b.iter_custom(|iters| {
                replay(
                    iters,
                    w.x.len(),
                    &mut ctrl,
                    |ctrl| ctrl.clone_from(&w.ctrl),
                    |ctrl, i| {
                        let t = (w.k0 + i as u64) as f64 * H;
                        black_box(ctrl.step(t, H, &sample(black_box(&w.x[i]))));
                    },
                )
            })
        });
    }
    g.finish();

    let mut g = cr.benchmark_group("leg_step");
    // The leg in robot-dominant mode: the patient pushes and the learned torque varies.
    let w = &windows[1];
    g.bench_function("fmi", |b| {
        let mut x = [0.0; 6];
        b.iter_custom(|iters| {
            replay(
                iters,
                w.u.len(),
                &mut x,
                |_| ok(l.set_fmu_state(&w.leg_state)),
                |x, i| {
                    let t = (w.k0 + i as u64) as f64 * H;
                    ok(l.set_real(&v.leg_in, black_box(&w.u[i])));
                    ok(l.do_step(t, H, true));
                    ok(l.get_real(&v.leg_out, x));
                    black_box(x);
                },
            )
        })
    });
    g.bench_function("in_process", |b| {
        let mut leg = w.leg.clone();
        b.iter_custom(|iters| {
            replay(
                iters,
                w.u.len(),
                &mut leg,
                |leg| leg.clone_from(&w.leg),
                |leg, i| {
                    let u = black_box(&w.u[i]);
                    leg.tau = [u[0], u[1]].into();
                    leg.target = Target {
                        q: [u[2], u[3]].into(),
                        dq: [u[4], u[5]].into(),
                    };
                    leg.t = (w.k0 + i as u64) as f64 * H;
                    leg.step(H);
                    black_box((&leg.q, &leg.dq, &leg.fh));
                },
            )
        })
    });
    g.finish();

    // A learned robot-dominant state: the buffers hold a profile, not zeros.
    let mut g = cr.benchmark_group("fmu_state");
    let state = &windows[1].ctrl_state;
    let (s, size) = c.serialized_fmu_state_size(state);
    ok(s);
    let mut bytes = vec![0u8; size];
    g.throughput(criterion::Throughput::Bytes(size as u64));
    g.bench_function("get", |b| {
        let (s, mut slot) = c.get_fmu_state();
        ok(s);
        let slot = slot.as_mut().unwrap();
        b.iter(|| ok(c.update_fmu_state(slot)))
    });
    g.bench_function("serialize", |b| {
        b.iter(|| {
            let mut n = 0;
            // SAFETY: the state is live and belongs to `c`; `bytes` has `n` writable bytes.
            unsafe {
                let f = c.functions();
                ok(Status::from_raw((f.serialized_fmu_state_size)(
                    c.component(),
                    state.as_raw(),
                    &mut n,
                )));
                assert_eq!(n, bytes.len());
                ok(Status::from_raw((f.serialize_fmu_state)(
                    c.component(),
                    state.as_raw(),
                    bytes.as_mut_ptr().cast(),
                    n,
                )));
            }
            black_box(&bytes);
        })
    });
    g.bench_function("deserialize", |b| {
        b.iter(|| {
            let (s, restored) = c.deserialize_fmu_state(black_box(&bytes));
            ok(s);
            restored
        })
    });
    g.bench_function("set", |b| b.iter(|| ok(c.set_fmu_state(state))));
    g.finish();
    println!("serialized controller state: {size} bytes");
}

fn lifecycle(cr: &mut Criterion) {
    let fmus = Fmus::load();
    let mut g = cr.benchmark_group("instantiate_initialize");
    for (name, controller) in [("controller", true), ("leg", false)] {
        g.bench_function(name, |b| {
            // The instance is dropped (fmi2FreeInstance) outside the timing.
            b.iter_batched(
                || (),
                |()| fmus.initialized(controller),
                BatchSize::NumIterations(8),
            )
        });
    }
    g.finish();
}

/// The paper's 280 s through both FMUs with the leanest master the contract allows.
fn paper_lean(fmus: &Fmus, v: &Vrs) -> f64 {
    let c = fmus.initialized(true);
    let l = fmus.initialized(false);
    let (mut x, mut u) = ([0.0; 6], [0.0; 6]);
    let n = (PAPER_STOP / H).round() as u64;
    for k in 0..n {
        couple(&c, &l, v, k as f64 * H, &mut x, &mut u);
    }
    u[0]
}

/// The paper's 280 s as `fmu-build` runs it: rehab-cosim's master recording every column,
/// with logEvents on, reading the controller's log after each step.
fn paper_master(ctrl: &Fmu, leg: &Fmu) -> f64 {
    let options = Options {
        stop: PAPER_STOP,
        ..Options::default()
    };
    let mut m = Master::new(ctrl, leg, options, &COLUMNS[1..]).unwrap();
    let mut row: Row = [0.0; 32];
    let mut lines = 0;
    while !m.done() {
        ok(m.step(&mut row[1..]).unwrap());
        lines += m.controller.take_log().len();
    }
    black_box(lines);
    row[1]
}

fn paper(cr: &mut Criterion) {
    let fmus = Fmus::load();
    let v = fmus.vrs();
    let scenario = Scenario::built_in("paper").unwrap();
    let mut g = cr.benchmark_group("paper_280s");
    g.sampling_mode(SamplingMode::Flat)
        .sample_size(10)
        .measurement_time(Duration::from_secs(8));
    g.bench_function("fmi_lean", |b| b.iter(|| paper_lean(&fmus, &v)));
    g.bench_function("fmi_master", |b| {
        b.iter(|| paper_master(&fmus.ctrl, &fmus.leg))
    });
    g.bench_function("in_process_closed_loop", |b| {
        b.iter(|| {
            let mut sim = ClosedLoop::new(Params::default(), scenario.clone(), H).unwrap();
            sim.run_until(PAPER_STOP, |r| {
                black_box(r);
            });
            sim.leg.q
        })
    });
    g.bench_function("in_process_simulate", |b| {
        b.iter(|| simulate(Params::default(), scenario.clone(), H, PAPER_STOP).unwrap())
    });
    g.finish();
}

fn config() -> Criterion {
    Criterion::default()
        .warm_up_time(Duration::from_secs(1))
        .measurement_time(Duration::from_secs(3))
        .sample_size(30)
}

criterion_group! {
    name = benches;
    config = config();
    targets = steps, lifecycle, paper
}
criterion_main!(benches);
