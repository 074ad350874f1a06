//! Shared by the `reliability_*` tests: the two packaged
//! FMUs loaded through their shared library, instances driven to a given FMI state, and a
//! Gauss–Seidel loop in which a test can change what the controller reads.

use fmi_import::{
    Causality, Fmu, FmuState, Instance, Library, LogLine, ModelDescription, Status, VarType,
};

/// The communication step of every loop here, as in the paper's run.
pub const H: f64 = 1e-3;

/// Which of the two models.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Model {
    Controller,
    Leg,
}

impl Model {
    pub const BOTH: [Model; 2] = [Model::Controller, Model::Leg];

    pub fn identifier(self) -> &'static str {
        match self {
            Model::Controller => "RehabController",
            Model::Leg => "Leg2Dof",
        }
    }
}

/// Both FMUs, unpacked and loaded. Each test loads its own copy so that nothing outlives the
/// test (the unpacked files are removed when the last user is gone).
pub struct Fmus {
    pub controller: Fmu,
    pub leg: Fmu,
    pub controller_lib: Library,
    pub leg_lib: Library,
}

impl Fmus {
    pub fn load() -> Fmus {
        let controller = super::fmu("RehabController");
        let leg = super::fmu("Leg2Dof");
        let controller_lib = controller.load().expect("RehabController loads");
        let leg_lib = leg.load().expect("Leg2Dof loads");
        Fmus {
            controller,
            leg,
            controller_lib,
            leg_lib,
        }
    }

    pub fn fmu(&self, m: Model) -> &Fmu {
        match m {
            Model::Controller => &self.controller,
            Model::Leg => &self.leg,
        }
    }

    pub fn md(&self, m: Model) -> &ModelDescription {
        self.fmu(m).model_description()
    }

    pub fn lib(&self, m: Model) -> &Library {
        match m {
            Model::Controller => &self.controller_lib,
            Model::Leg => &self.leg_lib,
        }
    }

    /// A fresh instance with debug logging off (errors are logged regardless).
    pub fn instance(&self, m: Model, name: &str) -> Instance {
        let fmu = self.fmu(m);
        self.lib(m)
            .instantiate(
                name,
                &fmu.model_description().guid,
                Some(&fmu.resource_uri()),
                false,
            )
            .unwrap_or_else(|e| panic!("instantiating {}: {e}", m.identifier()))
    }

    /// The value reference of `name`, which must exist.
    pub fn vr(&self, m: Model, name: &str) -> u32 {
        self.md(m)
            .vr(name)
            .unwrap_or_else(|| panic!("{} has no variable {name}", m.identifier()))
            .0
    }

    /// Every variable of `m` with `causality`, by type.
    pub fn vrs(&self, m: Model, causality: Causality, var_type: VarType) -> Vec<u32> {
        self.md(m)
            .variables
            .iter()
            .filter(|v| v.causality == causality && v.var_type == var_type)
            .map(|v| v.value_reference)
            .collect()
    }

    /// Everything the instance shows a master (outputs, and for the leg its parameters too)
    /// as raw bits, for bit-for-bit comparisons.
    pub fn observe(&self, m: Model, inst: &Instance) -> Vec<u64> {
        let mut bits = Vec::new();
        for causality in [Causality::Output, Causality::Input, Causality::Parameter] {
            let reals = self.vrs(m, causality, VarType::Real);
            let mut r = vec![0.0; reals.len()];
            expect_ok(inst.get_real(&reals, &mut r), inst, "fmi2GetReal");
            bits.extend(r.iter().map(|v| v.to_bits()));
            let ints = self.vrs(m, causality, VarType::Integer);
            let mut i = vec![0; ints.len()];
            expect_ok(inst.get_integer(&ints, &mut i), inst, "fmi2GetInteger");
            bits.extend(i.iter().map(|&v| v as u64));
            let bools = self.vrs(m, causality, VarType::Boolean);
            let mut b = vec![false; bools.len()];
            expect_ok(inst.get_boolean(&bools, &mut b), inst, "fmi2GetBoolean");
            bits.extend(b.iter().map(|&v| v as u64));
        }
        bits
    }
}

/// Panics with the instance's log if `status` is not fmi2OK.
#[track_caller]
pub fn expect_ok(status: Status, inst: &Instance, what: &str) {
    assert_eq!(
        status,
        Status::Ok,
        "{what} on {}: {:#?}",
        inst.name(),
        inst.log_lines()
    );
}

/// Whether a logged line contains every one of `parts`.
pub fn logged(lines: &[LogLine], parts: &[&str]) -> bool {
    lines
        .iter()
        .any(|l| parts.iter().all(|p| l.message.contains(p)))
}

/// Asserts that `status` is fmi2Error and that a line with status fmi2Error mentions every
/// one of `parts`; returns the log, which is cleared.
#[track_caller]
pub fn expect_error(status: Status, inst: &Instance, parts: &[&str]) -> Vec<LogLine> {
    let lines = inst.take_log();
    assert_eq!(status, Status::Error, "expected fmi2Error: {lines:#?}");
    assert!(
        lines
            .iter()
            .any(|l| l.status == Status::Error && parts.iter().all(|p| l.message.contains(p))),
        "no error line containing {parts:?}: {lines:#?}"
    );
    lines
}

/// fmi2SetupExperiment, fmi2EnterInitializationMode, fmi2ExitInitializationMode.
#[track_caller]
pub fn initialize(inst: &Instance) {
    expect_ok(
        inst.setup_experiment(None, 0.0, None),
        inst,
        "fmi2SetupExperiment",
    );
    expect_ok(
        inst.enter_initialization_mode(),
        inst,
        "fmi2EnterInitializationMode",
    );
    expect_ok(
        inst.exit_initialization_mode(),
        inst,
        "fmi2ExitInitializationMode",
    );
}

/// What the controller reads each step (q1 q2 dq1 dq2 Fh_x Fh_y, as the leg reports them) and
/// what the leg reads: the coupling's one list.
pub use rehab_cosim::contract::{CONTROLLER_TO_PLANT, PLANT_TO_CONTROLLER};

/// One communication step as the master saw it.
#[derive(Debug, Clone, Copy)]
pub struct Step {
    pub t: f64,
    /// what the controller's fmi2DoStep answered
    pub status: Status,
    /// what the controller was given (after any tampering)
    pub input: [f64; 6],
    pub tau: [f64; 2],
    pub mode: i32,
    pub e_norm: f64,
    pub beta: f64,
    pub supervisor_stop: bool,
    /// the leg's joint speeds at t
    pub dq: [f64; 2],
}

/// The controller and the leg, coupled Gauss–Seidel at `H` exactly as the shipped master
/// couples them, with communication points start + k·h.
pub struct CoSim<'a> {
    pub fmus: &'a Fmus,
    pub c: Instance,
    pub l: Instance,
    pub k: u64,
    pub start: f64,
    from_leg: [u32; 6],
    to_controller: [u32; 6],
    from_controller: [u32; 6],
    to_leg: [u32; 6],
    watch: [u32; 4],
    mode: u32,
    stop_flag: u32,
}

impl<'a> CoSim<'a> {
    /// Both instances, initialized; `configure` runs on them before initialization.
    pub fn new(fmus: &'a Fmus, configure: impl FnOnce(&Instance, &Instance)) -> CoSim<'a> {
        let c = fmus.instance(Model::Controller, "controller");
        let l = fmus.instance(Model::Leg, "leg");
        configure(&c, &l);
        for inst in [&c, &l] {
            expect_ok(
                inst.setup_experiment(None, 0.0, None),
                inst,
                "fmi2SetupExperiment",
            );
            expect_ok(
                inst.enter_initialization_mode(),
                inst,
                "fmi2EnterInitializationMode",
            );
        }
        for inst in [&c, &l] {
            expect_ok(
                inst.exit_initialization_mode(),
                inst,
                "fmi2ExitInitializationMode",
            );
        }
        Self::from_instances(fmus, c, l, 0)
    }

    /// Two instances already at communication point k·H.
    pub fn from_instances(fmus: &'a Fmus, c: Instance, l: Instance, k: u64) -> CoSim<'a> {
        let names = |m: Model, list: &[&str; 6]| list.map(|n| fmus.vr(m, n));
        CoSim {
            from_leg: names(Model::Leg, &PLANT_TO_CONTROLLER),
            to_controller: names(Model::Controller, &PLANT_TO_CONTROLLER),
            from_controller: names(Model::Controller, &CONTROLLER_TO_PLANT),
            to_leg: names(Model::Leg, &CONTROLLER_TO_PLANT),
            watch: ["tau1", "tau2", "e_norm", "beta"].map(|n| fmus.vr(Model::Controller, n)),
            mode: fmus.vr(Model::Controller, "mode"),
            stop_flag: fmus.vr(Model::Controller, "supervisor_stop"),
            fmus,
            c,
            l,
            k,
            start: 0.0,
        }
    }

    pub fn time(&self) -> f64 {
        self.start + self.k as f64 * H
    }

    /// One step; `tamper` may change what the controller is given. Panics if the leg refuses
    /// its step or the controller answers anything but fmi2OK/fmi2Warning.
    pub fn step_with(&mut self, tamper: impl FnOnce(&mut [f64; 6])) -> Step {
        let t = self.time();
        let mut input = [0.0; 6];
        expect_ok(self.l.get_real(&self.from_leg, &mut input), &self.l, "get");
        let dq = [input[2], input[3]];
        tamper(&mut input);
        expect_ok(
            self.c.set_real(&self.to_controller, &input),
            &self.c,
            "set inputs",
        );
        let status = self.c.do_step(t, H, true);
        assert!(
            status.is_success(),
            "controller step at t = {t}: {status:?} {:#?}",
            self.c.log_lines()
        );
        let mut command = [0.0; 6];
        expect_ok(
            self.c.get_real(&self.from_controller, &mut command),
            &self.c,
            "get command",
        );
        let mut w = [0.0; 4];
        expect_ok(self.c.get_real(&self.watch, &mut w), &self.c, "get");
        let mut mode = [0];
        expect_ok(self.c.get_integer(&[self.mode], &mut mode), &self.c, "mode");
        let mut flag = [false];
        expect_ok(
            self.c.get_boolean(&[self.stop_flag], &mut flag),
            &self.c,
            "supervisor_stop",
        );
        expect_ok(self.l.set_real(&self.to_leg, &command), &self.l, "set");
        expect_ok(self.l.do_step(t, H, true), &self.l, "leg step");
        self.k += 1;
        Step {
            t,
            status,
            input,
            tau: [command[0], command[1]],
            mode: mode[0],
            e_norm: w[2],
            beta: w[3],
            supervisor_stop: flag[0],
            dq,
        }
    }

    pub fn step(&mut self) -> Step {
        self.step_with(|_| {})
    }

    /// Steps until the communication point reaches `t` (within half a step).
    pub fn run_until(&mut self, t: f64, mut each: impl FnMut(&Step)) {
        while self.time() < t - 0.5 * H {
            let s = self.step();
            each(&s);
        }
    }

    /// Saved FMU states of both instances.
    pub fn save(&self) -> (FmuState<'_>, FmuState<'_>) {
        let (s1, c) = self.c.get_fmu_state();
        expect_ok(s1, &self.c, "fmi2GetFMUstate");
        let (s2, l) = self.l.get_fmu_state();
        expect_ok(s2, &self.l, "fmi2GetFMUstate");
        (c.expect("a state"), l.expect("a state"))
    }

    /// Serialized FMU states of both instances.
    pub fn serialize(&self) -> (Vec<u8>, Vec<u8>) {
        let (c, l) = self.save();
        let (s1, cb) = self.c.serialize_fmu_state(&c);
        expect_ok(s1, &self.c, "fmi2SerializeFMUstate");
        let (s2, lb) = self.l.serialize_fmu_state(&l);
        expect_ok(s2, &self.l, "fmi2SerializeFMUstate");
        (cb, lb)
    }

    /// Everything both instances show, as bits.
    pub fn observe(&self) -> Vec<u64> {
        let mut bits = self.fmus.observe(Model::Controller, &self.c);
        bits.extend(self.fmus.observe(Model::Leg, &self.l));
        bits
    }

    /// One [`digest`] per step, of what both instances show and the step's status, from the
    /// current communication point to `until`.
    pub fn digests_until(&mut self, until: f64) -> Vec<u64> {
        let mut out = Vec::new();
        while self.time() < until - 0.5 * H {
            let s = self.step();
            let mut words = self.observe();
            words.push(s.status.to_raw() as u64);
            out.push(digest(&words));
        }
        out
    }
}

/// Words as little-endian bytes (a state's digest written for another process).
pub fn to_bytes(words: &[u64]) -> Vec<u8> {
    words.iter().flat_map(|w| w.to_le_bytes()).collect()
}

/// The words [`to_bytes`] wrote.
pub fn from_bytes(bytes: &[u8]) -> Vec<u64> {
    bytes
        .chunks_exact(8)
        .map(|c| u64::from_le_bytes(c.try_into().unwrap()))
        .collect()
}

/// Fresh instances restored from serialized states taken at communication point k·H.
pub fn restored<'a>(fmus: &'a Fmus, c_bytes: &[u8], l_bytes: &[u8], k: u64) -> CoSim<'a> {
    let c = fmus.instance(Model::Controller, "controller (restored)");
    let l = fmus.instance(Model::Leg, "leg (restored)");
    for (inst, bytes) in [(&c, c_bytes), (&l, l_bytes)] {
        let (s, state) = inst.deserialize_fmu_state(bytes);
        expect_ok(s, inst, "fmi2DeSerializeFMUstate");
        let state = state.expect("a state");
        expect_ok(inst.set_fmu_state(&state), inst, "fmi2SetFMUstate");
        expect_ok(state.free(), inst, "fmi2FreeFMUstate");
    }
    CoSim::from_instances(fmus, c, l, k)
}

/// A 64-bit FNV-1a digest, to compare long runs without keeping them.
pub fn digest(words: &[u64]) -> u64 {
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    for w in words {
        for b in w.to_le_bytes() {
            h ^= u64::from(b);
            h = h.wrapping_mul(0x0000_0100_0000_01b3);
        }
    }
    h
}

/// Where the fields of a serialized FMU state lie (the layout the export layer documents:
/// tag, version, GUID, FMI state, start time, time, stop time, step size, model bytes, and a
/// checksum of everything before it).
pub struct StateLayout {
    pub version: std::ops::Range<usize>,
    pub guid: std::ops::Range<usize>,
    pub fmi_state: usize,
    pub time: std::ops::Range<usize>,
    pub model: std::ops::Range<usize>,
}

impl StateLayout {
    pub fn of(bytes: &[u8]) -> StateLayout {
        let u32_at = |i: usize| u32::from_le_bytes(bytes[i..i + 4].try_into().unwrap()) as usize;
        let guid_len = u32_at(12);
        let guid = 16..16 + guid_len;
        let fmi_state = guid.end;
        let start = fmi_state + 1;
        let time = start + 8..start + 16;
        let model_len_at = time.end + 9 + 9;
        let model_len =
            u64::from_le_bytes(bytes[model_len_at..model_len_at + 8].try_into().unwrap()) as usize;
        let model = model_len_at + 8..model_len_at + 8 + model_len;
        assert_eq!(model.end + 8, bytes.len(), "unexpected FMU state layout");
        StateLayout {
            version: 8..12,
            guid,
            fmi_state,
            time,
            model,
        }
    }
}

/// Recomputes the trailing checksum, so that a deliberately changed field is read as written
/// instead of being refused as damaged.
pub fn reseal(bytes: &mut [u8]) {
    let body = bytes.len() - 8;
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    for &b in &bytes[..body] {
        h ^= u64::from(b);
        h = h.wrapping_mul(0x0000_0100_0000_01b3);
    }
    bytes[body..].copy_from_slice(&h.to_le_bytes());
}
