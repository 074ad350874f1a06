//! A master for a controller FMU and a plant FMU that follow the rehab-fmu interface contract.
//! Gauss–Seidel (the default): at each communication point t it reads the plant's outputs, sets
//! them on the controller, steps the controller over [t, t+h], sets the controller's command on
//! the plant and steps the plant. Jacobi ([`Coupling::Jacobi`]): both FMUs step on the values
//! of the communication point, so the plant steps over [t, t+h] on the controller's outputs at
//! t, those of its step over [t−h, t] (at the start time, those of initialization).

use crate::contract::{CONTROLLER_TO_PLANT, PLANT_TO_CONTROLLER};
use fmi_import::{Error, Fmu, Instance, Library, ModelDescription, Status, VarType};

/// A value to set on a parameter before initialization.
#[derive(Debug, Clone, PartialEq)]
pub enum Value {
    Real(f64),
    Integer(i32),
    Boolean(bool),
    String(String),
}

impl Value {
    /// Parse `text` as the type the variable declares.
    pub fn parse(var_type: VarType, text: &str) -> Result<Value, String> {
        let bad = |e: &dyn std::fmt::Display| format!("`{text}` is not a valid {var_type:?}: {e}");
        Ok(match var_type {
            VarType::Real => Value::Real(text.trim().parse().map_err(|e| bad(&e))?),
            VarType::Integer | VarType::Enumeration => {
                Value::Integer(text.trim().parse().map_err(|e| bad(&e))?)
            }
            VarType::Boolean => match text.trim() {
                "true" | "1" => Value::Boolean(true),
                "false" | "0" => Value::Boolean(false),
                _ => return Err(bad(&"expected true/false")),
            },
            VarType::String => Value::String(text.to_string()),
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
    fn add(&mut self, column: usize, vr: u32, var_type: VarType) {
        match var_type {
            VarType::Real => {
                self.real_vr.push(vr);
                self.real_at.push(column);
                self.real.push(0.0);
            }
            VarType::Integer | VarType::Enumeration => {
                self.int_vr.push(vr);
                self.int_at.push(column);
                self.int.push(0);
            }
            VarType::Boolean => {
                self.bool_vr.push(vr);
                self.bool_at.push(column);
                self.boolean.push(false);
            }
            VarType::String => {}
        }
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

/// The two instances, coupled.
pub struct Master {
    // Instances before libraries and unpacked archives: they are freed first.
    pub controller: Instance,
    pub plant: Instance,
    _libraries: (Library, Library),
    plant_to_controller: Links,
    controller_to_plant: Links,
    groups: [Group; 2],
    buf_in: Vec<f64>,
    /// the controller's outputs at the communication point, for the plant under Jacobi
    held: Vec<f64>,
    pub options: Options,
    k: u64,
}

fn real_vr(md: &ModelDescription, name: &str, who: &str) -> Result<u32, Error> {
    match md.vr(name) {
        Some((vr, VarType::Real)) => Ok(vr),
        Some((_, t)) => Err(Error::Coupling(format!(
            "{who}: variable {name} is {t:?}, the contract needs Real"
        ))),
        None => Err(Error::Coupling(format!(
            "{who} ({}) has no variable {name} the contract needs",
            md.model_name
        ))),
    }
}

fn set_params(
    inst: &Instance,
    md: &ModelDescription,
    params: &[(String, String)],
) -> Result<(), Error> {
    for (name, text) in params {
        let var = md
            .variable(name)
            .ok_or_else(|| Error::Coupling(format!("{} has no variable {name}", md.model_name)))?;
        let vr = [var.value_reference];
        let value = Value::parse(var.var_type, text)
            .map_err(|e| Error::Coupling(format!("{}.{name}: {e}", md.model_name)))?;
        let status = match value {
            Value::Real(v) => inst.set_real(&vr, &[v]),
            Value::Integer(v) => inst.set_integer(&vr, &[v]),
            Value::Boolean(v) => inst.set_boolean(&vr, &[v]),
            Value::String(v) => inst.set_string(&vr, &[v.as_str()])?,
        };
        if !status.is_success() {
            let log: Vec<String> = inst.take_log().into_iter().map(|l| l.message).collect();
            return Err(Error::Coupling(format!(
                "{}.{name} = {text} refused ({status:?}): {}",
                md.model_name,
                log.join("; ")
            )));
        }
    }
    Ok(())
}

fn init_failure(inst: &Instance, what: &str, status: Status) -> Error {
    let log: Vec<String> = inst.take_log().into_iter().map(|l| l.message).collect();
    Error::Coupling(format!(
        "{}: {what} answered {status:?}: {}",
        inst.name(),
        log.join("; ")
    ))
}

impl Master {
    /// Load, instantiate, parameterise and initialise both FMUs. `columns` names the variables
    /// [`Master::step`] records (from either FMU; the controller's first).
    pub fn new(
        controller: &Fmu,
        plant: &Fmu,
        options: Options,
        columns: &[&str],
    ) -> Result<Master, Error> {
        let cmd = controller.model_description();
        let pmd = plant.model_description();
        let clib = controller.load()?;
        let plib = plant.load()?;
        let c = clib.instantiate(
            "controller",
            &cmd.guid,
            Some(&controller.resource_uri()),
            true,
        )?;
        let p = plib.instantiate("plant", &pmd.guid, Some(&plant.resource_uri()), true)?;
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
        if !options.log_all {
            // Instantiated with loggingOn, every category is on, and fmi2SetDebugLogging with a
            // list only switches the listed ones: switch all off first, so that only those
            // log (logAll traces every call, which costs more than the step itself).
            ok(c.set_debug_logging(false, &[])?, "fmi2SetDebugLogging")?;
            ok(p.set_debug_logging(false, &[])?, "fmi2SetDebugLogging")?;
            // ... and forget the call traces logged before, which nobody asked for.
            for inst in [&c, &p] {
                if let Ok(mut lines) = inst.log_handle().lock() {
                    lines.retain(|l| l.status != Status::Ok || l.category != "logAll");
                }
            }
        }
        ok(c.set_debug_logging(true, cats)?, "fmi2SetDebugLogging")?;
        ok(p.set_debug_logging(true, cats)?, "fmi2SetDebugLogging")?;

        let mut plant_to_controller = Links {
            from: Vec::new(),
            to: Vec::new(),
        };
        for name in PLANT_TO_CONTROLLER {
            plant_to_controller.from.push(real_vr(pmd, name, "plant")?);
            plant_to_controller
                .to
                .push(real_vr(cmd, name, "controller")?);
        }
        let mut controller_to_plant = Links {
            from: Vec::new(),
            to: Vec::new(),
        };
        for name in CONTROLLER_TO_PLANT {
            controller_to_plant
                .from
                .push(real_vr(cmd, name, "controller")?);
            controller_to_plant.to.push(real_vr(pmd, name, "plant")?);
        }
        let mut groups = [Group::default(), Group::default()];
        for (column, name) in columns.iter().enumerate() {
            let (side, md) = if cmd.variable(name).is_some() {
                (Side::Controller, cmd)
            } else {
                (Side::Plant, pmd)
            };
            let (vr, var_type) = md
                .vr(name)
                .ok_or_else(|| Error::Coupling(format!("neither FMU has a variable {name}")))?;
            groups[side as usize].add(column, vr, var_type);
        }

        set_params(&c, cmd, &options.controller_params)?;
        set_params(&p, pmd, &options.plant_params)?;
        for (inst, _) in [(&c, cmd), (&p, pmd)] {
            let s = inst.setup_experiment(None, options.start, Some(options.stop));
            if !s.is_success() {
                return Err(init_failure(inst, "fmi2SetupExperiment", s));
            }
            let s = inst.enter_initialization_mode();
            if !s.is_success() {
                return Err(init_failure(inst, "fmi2EnterInitializationMode", s));
            }
        }
        if options.coupling == Coupling::Jacobi {
            // The plant steps first on the controller's outputs at the start time: let them
            // answer the plant's initial outputs, as a master that applies its connections in
            // initialization mode does (libcosim).
            let mut buf = vec![0.0; plant_to_controller.from.len()];
            ok(
                p.get_real(&plant_to_controller.from, &mut buf),
                "fmi2GetReal",
            )?;
            ok(c.set_real(&plant_to_controller.to, &buf), "fmi2SetReal")?;
        }
        for inst in [&c, &p] {
            let s = inst.exit_initialization_mode();
            if !s.is_success() {
                return Err(init_failure(inst, "fmi2ExitInitializationMode", s));
            }
        }
        Ok(Master {
            controller: c,
            plant: p,
            _libraries: (clib, plib),
            plant_to_controller,
            controller_to_plant,
            groups,
            buf_in: vec![0.0; 6],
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
        ok(src.get_real(&links.from, &mut self.buf_in), "fmi2GetReal")?;
        ok(dst.set_real(&links.to, &self.buf_in), "fmi2SetReal")
    }

    /// One communication step. `row` receives the recorded columns: the plant's outputs at t
    /// and the controller's outputs after its step over [t, t+h] (under Jacobi the plant
    /// applies those over the next step). Returns the controller's step status (fmi2Warning
    /// when its supervisor stopped the robot).
    pub fn step(&mut self, row: &mut [f64]) -> Result<Status, Error> {
        let t = self.time();
        let h = self.options.step;
        let jacobi = self.options.coupling == Coupling::Jacobi;
        if jacobi {
            let from = &self.controller_to_plant.from;
            ok(
                self.controller.get_real(from, &mut self.held),
                "fmi2GetReal",
            )?;
        }
        self.transfer(false)?;
        let cs = self.controller.do_step(t, h, true);
        if !cs.is_success() {
            return Err(Error::Status {
                function: "fmi2DoStep (controller)",
                status: cs,
            });
        }
        self.record(Side::Controller, row)?;
        self.record(Side::Plant, row)?;
        if jacobi {
            let to = &self.controller_to_plant.to;
            ok(self.plant.set_real(to, &self.held), "fmi2SetReal")?;
        } else {
            self.transfer(true)?;
        }
        let ps = self.plant.do_step(t, h, true);
        if !ps.is_success() {
            return Err(Error::Status {
                function: "fmi2DoStep (plant)",
                status: ps,
            });
        }
        self.k += 1;
        Ok(cs)
    }

    fn record(&mut self, side: Side, row: &mut [f64]) -> Result<(), Error> {
        let inst = match side {
            Side::Controller => &self.controller,
            Side::Plant => &self.plant,
        };
        let g = &mut self.groups[side as usize];
        ok(inst.get_real(&g.real_vr, &mut g.real), "fmi2GetReal")?;
        ok(inst.get_integer(&g.int_vr, &mut g.int), "fmi2GetInteger")?;
        ok(
            inst.get_boolean(&g.bool_vr, &mut g.boolean),
            "fmi2GetBoolean",
        )?;
        for (&i, &v) in g.real_at.iter().zip(&g.real) {
            row[i] = v;
        }
        for (&i, &v) in g.int_at.iter().zip(&g.int) {
            row[i] = v as f64;
        }
        for (&i, &v) in g.bool_at.iter().zip(&g.boolean) {
            row[i] = v as i32 as f64;
        }
        Ok(())
    }

    /// Terminate both instances.
    pub fn terminate(&self) -> Result<(), Error> {
        ok(self.controller.terminate(), "fmi2Terminate")?;
        ok(self.plant.terminate(), "fmi2Terminate")
    }
}
