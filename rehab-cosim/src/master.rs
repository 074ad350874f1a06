//! A master for a controller FMU and a plant FMU that follow the rehab-fmu interface contract.
//! Gauss–Seidel (the default): at each communication point t it reads the plant's outputs, sets
//! them on the controller, steps the controller over [t, t+h], sets the controller's command on
//! the plant and steps the plant. Jacobi ([`Coupling::Jacobi`]): both FMUs step on the values
//! of the communication point, so the plant steps over [t, t+h] on the controller's outputs at
//! t, those of its step over [t−h, t] (at the start time, those of initialization).
//!
//! One master for both FMI versions: it drives the importer's version-neutral face
//! ([`CoSimFmu`], [`CoSimInstance`]), so a pair of FMI 3.0 FMUs ([`Master3`]) makes the same
//! calls in the same order as its FMI 2.0 twins ([`Master`]).

use crate::contract::{CONTROLLER_TO_PLANT, PLANT_TO_CONTROLLER};
use fmi_import::{CoSimFmu, CoSimInstance, Error, Kind, Status, VarType};

/// A value to set on a parameter before initialization.
#[derive(Debug, Clone, PartialEq)]
pub enum Value {
    Real(f64),
    Integer(i32),
    Boolean(bool),
    String(String),
}

impl Value {
    /// Parse `text` as the type the FMI 2.0 variable declares.
    pub fn parse(var_type: VarType, text: &str) -> Result<Value, String> {
        Value::parse_kind(var_type.into(), &format!("{var_type:?}"), text)
    }

    /// Parse `text` as a value of `kind` (either FMI version's); `type_name` is the declared
    /// type, for the message.
    pub fn parse_kind(kind: Kind, type_name: &str, text: &str) -> Result<Value, String> {
        let bad = |e: &dyn std::fmt::Display| format!("`{text}` is not a valid {type_name}: {e}");
        Ok(match kind {
            Kind::Float64 => Value::Real(text.trim().parse().map_err(|e| bad(&e))?),
            Kind::Int32 => Value::Integer(text.trim().parse().map_err(|e| bad(&e))?),
            Kind::Boolean => match text.trim() {
                "true" | "1" => Value::Boolean(true),
                "false" | "0" => Value::Boolean(false),
                _ => return Err(bad(&"expected true/false")),
            },
            Kind::String => Value::String(text.to_string()),
            Kind::Other => return Err(format!("a {type_name} parameter cannot be set here")),
        })
    }
}

/// Which side a recorded column comes from.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Side {
    Controller = 0,
    Plant = 1,
}

/// The recorded variables of one FMU, grouped by type so each step reads them in one call
/// per type; `*_at` are the columns they go to.
#[derive(Debug, Default)]
struct Group {
    real_vr: Vec<u32>,
    real_at: Vec<usize>,
    real: Vec<f64>,
    int_vr: Vec<u32>,
    int_at: Vec<usize>,
    int: Vec<i32>,
    bool_vr: Vec<u32>,
    bool_at: Vec<usize>,
    boolean: Vec<bool>,
}

impl Group {
    fn add(&mut self, column: usize, name: &str, vr: u32, kind: Kind) -> Result<(), Error> {
        match kind {
            Kind::Float64 => {
                self.real_vr.push(vr);
                self.real_at.push(column);
                self.real.push(0.0);
            }
            Kind::Int32 => {
                self.int_vr.push(vr);
                self.int_at.push(column);
                self.int.push(0);
            }
            Kind::Boolean => {
                self.bool_vr.push(vr);
                self.bool_at.push(column);
                self.boolean.push(false);
            }
            // A String column stays 0: a row holds numbers.
            Kind::String => {}
            Kind::Other => {
                return Err(Error::Coupling(format!(
                    "column {column} ({name}): a variable of this type is not recorded"
                )))
            }
        }
        Ok(())
    }

    /// Reads the group's variables of `inst` into their columns of `row`.
    fn record<I: CoSimInstance>(&mut self, inst: &I, row: &mut [f64]) -> Result<(), Error> {
        ok(
            inst.get_f64(&self.real_vr, &mut self.real),
            I::CALLS.get_f64,
        )?;
        ok(inst.get_i32(&self.int_vr, &mut self.int), I::CALLS.get_i32)?;
        ok(
            inst.get_bool(&self.bool_vr, &mut self.boolean),
            I::CALLS.get_bool,
        )?;
        for (&i, &v) in self.real_at.iter().zip(&self.real) {
            row[i] = v;
        }
        for (&i, &v) in self.int_at.iter().zip(&self.int) {
            row[i] = v as f64;
        }
        for (&i, &v) in self.bool_at.iter().zip(&self.boolean) {
            row[i] = v as i32 as f64;
        }
        Ok(())
    }
}

/// How the master passes values between the two FMUs at a communication point.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Coupling {
    /// the plant steps on the controller's outputs of the step just taken
    #[default]
    GaussSeidel,
    /// both step on the values of the communication point: the plant on the controller's
    /// outputs before the controller's step (at the start time, those of initialization, for
    /// which the plant's initial outputs are set on the controller in initialization mode), as
    /// a master that steps every FMU on the last point's values does
    Jacobi,
}

/// Settings of one co-simulation.
#[derive(Debug, Clone)]
pub struct Options {
    pub start: f64,
    pub stop: f64,
    pub step: f64,
    /// (name, value) set on the controller before initialization
    pub controller_params: Vec<(String, String)>,
    /// (name, value) set on the plant before initialization
    pub plant_params: Vec<(String, String)>,
    /// log every category (logEvents is always on)
    pub log_all: bool,
    pub coupling: Coupling,
}

impl Default for Options {
    fn default() -> Self {
        Options {
            start: 0.0,
            stop: 280.0,
            step: 1e-3,
            controller_params: Vec::new(),
            plant_params: Vec::new(),
            log_all: false,
            coupling: Coupling::GaussSeidel,
        }
    }
}

/// The value references of one direction of the coupling, index for index.
struct Links {
    from: Vec<u32>,
    to: Vec<u32>,
}

fn ok(status: Status, function: &'static str) -> Result<(), Error> {
    status.check(function).map(|_| ())
}

/// The two instances of one FMI version, coupled: [`Master`] for FMI 2.0 (the default),
/// [`Master3`] for FMI 3.0.
pub struct Master<I: CoSimInstance = fmi_import::Instance> {
    // Instances before libraries: they are freed first.
    pub controller: I,
    pub plant: I,
    _libraries: (I::Library, I::Library),
    plant_to_controller: Links,
    controller_to_plant: Links,
    groups: [Group; 2],
    buf_in: Vec<f64>,
    /// the controller's outputs at the communication point, for the plant under Jacobi
    held: Vec<f64>,
    pub options: Options,
    k: u64,
}

/// The master of a pair of FMI 3.0 FMUs.
pub type Master3 = Master<fmi_import::fmi3::Instance3>;

fn real_vr(fmu: &impl CoSimFmu, name: &str, who: &str) -> Result<u32, Error> {
    match fmu.lookup(name) {
        Some((vr, Kind::Float64)) => Ok(vr),
        Some(_) => Err(Error::Coupling(format!(
            "{who}: variable {name} is {}, the contract needs Real (Float64)",
            fmu.type_name(name).unwrap_or_default()
        ))),
        None => Err(Error::Coupling(format!(
            "{who} ({}) has no variable {name} the contract needs",
            fmu.model_name()
        ))),
    }
}

fn set_params<F: CoSimFmu>(
    inst: &F::Instance,
    fmu: &F,
    params: &[(String, String)],
) -> Result<(), Error> {
    let model = fmu.model_name();
    for (name, text) in params {
        let (vr, kind) = fmu
            .lookup(name)
            .ok_or_else(|| Error::Coupling(format!("{model} has no variable {name}")))?;
        let type_name = fmu.type_name(name).unwrap_or_default();
        let vr = [vr];
        let value = Value::parse_kind(kind, &type_name, text)
            .map_err(|e| Error::Coupling(format!("{model}.{name}: {e}")))?;
        let status = match value {
            Value::Real(v) => inst.set_f64(&vr, &[v]),
            Value::Integer(v) => inst.set_i32(&vr, &[v]),
            Value::Boolean(v) => inst.set_bool(&vr, &[v]),
            Value::String(v) => inst.set_str(&vr, &[v.as_str()])?,
        };
        if !status.is_success() {
            let log: Vec<String> = inst.take_log().into_iter().map(|l| l.message).collect();
            return Err(Error::Coupling(format!(
                "{model}.{name} = {text} refused ({status:?}): {}",
                log.join("; ")
            )));
        }
    }
    Ok(())
}

fn init_failure(inst: &impl CoSimInstance, what: &str, status: Status) -> Error {
    let log: Vec<String> = inst.take_log().into_iter().map(|l| l.message).collect();
    Error::Coupling(format!(
        "{}: {what} answered {status:?}: {}",
        inst.name(),
        log.join("; ")
    ))
}

/// The links of `names` from the FMU `from` (`who_from`) to the FMU `to` (`who_to`).
fn links(
    names: &[&str],
    (from, who_from): (&impl CoSimFmu, &str),
    (to, who_to): (&impl CoSimFmu, &str),
) -> Result<Links, Error> {
    let mut links = Links {
        from: Vec::new(),
        to: Vec::new(),
    };
    for name in names {
        links.from.push(real_vr(from, name, who_from)?);
        links.to.push(real_vr(to, name, who_to)?);
    }
    Ok(links)
}

impl<I: CoSimInstance> Master<I> {
    /// Load, instantiate, parameterise and initialise both FMUs (of one version: [`fmi_import::Fmu`] or
    /// [`fmi_import::fmi3::Fmu3`]). `columns` names the variables [`Master::step`] records (from either FMU;
    /// the controller's first).
    pub fn new<F: CoSimFmu<Instance = I>>(
        controller: &F,
        plant: &F,
        options: Options,
        columns: &[&str],
    ) -> Result<Master<I>, Error> {
        let (clib, c) = controller.instantiate("controller")?;
        let (plib, p) = plant.instantiate("plant")?;
        let cats: &[&str] = if options.log_all {
            &[]
        } else {
            &[
                "logEvents",
                "logStatusWarning",
                "logStatusError",
                "logStatusFatal",
            ]
        };
        let set_debug_logging = I::CALLS.set_debug_logging;
        if !options.log_all {
            // Instantiated with loggingOn, every category is on, and SetDebugLogging with a
            // list only switches the listed ones: switch all off first, so that only those
            // log (logAll traces every call, which costs more than the step itself).
            ok(c.set_debug_logging(false, &[])?, set_debug_logging)?;
            ok(p.set_debug_logging(false, &[])?, set_debug_logging)?;
            // ... and forget the call traces logged before, which nobody asked for.
            for inst in [&c, &p] {
                if let Ok(mut lines) = inst.log_handle().lock() {
                    lines.retain(|l| l.status != Status::Ok || l.category != "logAll");
                }
            }
        }
        ok(c.set_debug_logging(true, cats)?, set_debug_logging)?;
        ok(p.set_debug_logging(true, cats)?, set_debug_logging)?;

        let (cside, pside) = ((controller, "controller"), (plant, "plant"));
        let plant_to_controller = links(&PLANT_TO_CONTROLLER, pside, cside)?;
        let controller_to_plant = links(&CONTROLLER_TO_PLANT, cside, pside)?;
        let mut groups = [Group::default(), Group::default()];
        for (column, name) in columns.iter().enumerate() {
            let (side, found) = match controller.lookup(name) {
                Some(found) => (Side::Controller, Some(found)),
                None => (Side::Plant, plant.lookup(name)),
            };
            let (vr, kind) = found
                .ok_or_else(|| Error::Coupling(format!("neither FMU has a variable {name}")))?;
            groups[side as usize].add(column, name, vr, kind)?;
        }

        set_params(&c, controller, &options.controller_params)?;
        set_params(&p, plant, &options.plant_params)?;
        for inst in [&c, &p] {
            if let Err((what, s)) =
                inst.enter_initialization_mode(options.start, Some(options.stop))
            {
                return Err(init_failure(inst, what, s));
            }
        }
        if options.coupling == Coupling::Jacobi {
            // The plant steps first on the controller's outputs at the start time: let them
            // answer the plant's initial outputs, as a master that applies its connections in
            // initialization mode does (libcosim).
            let mut buf = vec![0.0; plant_to_controller.from.len()];
            ok(
                p.get_f64(&plant_to_controller.from, &mut buf),
                I::CALLS.get_f64,
            )?;
            ok(c.set_f64(&plant_to_controller.to, &buf), I::CALLS.set_f64)?;
        }
        for inst in [&c, &p] {
            let s = inst.exit_initialization_mode();
            if !s.is_success() {
                return Err(init_failure(inst, I::CALLS.exit_initialization_mode, s));
            }
        }
        Ok(Master {
            controller: c,
            plant: p,
            _libraries: (clib, plib),
            plant_to_controller,
            controller_to_plant,
            groups,
            buf_in: vec![0.0; PLANT_TO_CONTROLLER.len().max(CONTROLLER_TO_PLANT.len())],
            held: vec![0.0; CONTROLLER_TO_PLANT.len()],
            options,
            k: 0,
        })
    }

    /// The current communication point.
    pub fn time(&self) -> f64 {
        self.options.start + self.k as f64 * self.options.step
    }

    pub fn done(&self) -> bool {
        self.time() >= self.options.stop - 0.5 * self.options.step
    }

    fn transfer(&mut self, from_controller: bool) -> Result<(), Error> {
        let (src, dst, links) = if from_controller {
            (&self.controller, &self.plant, &self.controller_to_plant)
        } else {
            (&self.plant, &self.controller, &self.plant_to_controller)
        };
        let buf = &mut self.buf_in[..links.from.len()];
        ok(src.get_f64(&links.from, buf), I::CALLS.get_f64)?;
        ok(dst.set_f64(&links.to, buf), I::CALLS.set_f64)
    }

    /// One communication step. `row` receives the recorded columns: the plant's outputs at t
    /// and the controller's outputs after its step over [t, t+h] (under Jacobi the plant
    /// applies those over the next step). Returns the controller's step status (a Warning
    /// when its supervisor stopped the robot).
    pub fn step(&mut self, row: &mut [f64]) -> Result<Status, Error> {
        let t = self.time();
        let h = self.options.step;
        let jacobi = self.options.coupling == Coupling::Jacobi;
        if jacobi {
            let from = &self.controller_to_plant.from;
            ok(
                self.controller.get_f64(from, &mut self.held),
                I::CALLS.get_f64,
            )?;
        }
        self.transfer(false)?;
        let cs = self.controller.do_step(t, h)?;
        if !cs.is_success() {
            return Err(Error::Status {
                function: step_call::<I>(Side::Controller),
                status: cs,
            });
        }
        self.groups[Side::Controller as usize].record(&self.controller, row)?;
        self.groups[Side::Plant as usize].record(&self.plant, row)?;
        if jacobi {
            let to = &self.controller_to_plant.to;
            ok(self.plant.set_f64(to, &self.held), I::CALLS.set_f64)?;
        } else {
            self.transfer(true)?;
        }
        let ps = self.plant.do_step(t, h)?;
        if !ps.is_success() {
            return Err(Error::Status {
                function: step_call::<I>(Side::Plant),
                status: ps,
            });
        }
        self.k += 1;
        Ok(cs)
    }

    /// Terminate both instances.
    pub fn terminate(&self) -> Result<(), Error> {
        ok(self.controller.terminate(), I::CALLS.terminate)?;
        ok(self.plant.terminate(), I::CALLS.terminate)
    }
}

/// "fmi2DoStep (controller)" and its kin, as static text for [`Error::Status`].
fn step_call<I: CoSimInstance>(side: Side) -> &'static str {
    match (I::CALLS.do_step.starts_with("fmi3"), side) {
        (false, Side::Controller) => "fmi2DoStep (controller)",
        (false, Side::Plant) => "fmi2DoStep (plant)",
        (true, Side::Controller) => "fmi3DoStep (controller)",
        (true, Side::Plant) => "fmi3DoStep (plant)",
    }
}
