//! The Gauss–Seidel master of [`crate::master`] through the FMI 3.0 functions: the same calls
//! in the same order (the plant's outputs onto the controller, the controller's step, the
//! recorded columns, the command onto the plant, the plant's step), so that a pair of FMI 3.0
//! FMUs runs as its FMI 2.0 twins do.

use crate::contract::{CONTROLLER_TO_PLANT, PLANT_TO_CONTROLLER};
use crate::master::Options;
use fmi_import::fmi3::{Fmu3, Instance3, Library3, ModelDescription3, VarType3};
use fmi_import::{Error, Status};

/// The recorded variables of one FMU by type, and the columns they go to.
#[derive(Debug, Default)]
struct Group {
    float_vr: Vec<u32>,
    float_at: Vec<usize>,
    float: Vec<f64>,
    int_vr: Vec<u32>,
    int_at: Vec<usize>,
    int: Vec<i32>,
    bool_vr: Vec<u32>,
    bool_at: Vec<usize>,
    boolean: Vec<bool>,
}

impl Group {
    fn add(&mut self, column: usize, vr: u32, var_type: VarType3) -> Result<(), Error> {
        match var_type {
            VarType3::Float64 => {
                self.float_vr.push(vr);
                self.float_at.push(column);
                self.float.push(0.0);
            }
            VarType3::Int32 => {
                self.int_vr.push(vr);
                self.int_at.push(column);
                self.int.push(0);
            }
            VarType3::Boolean => {
                self.bool_vr.push(vr);
                self.bool_at.push(column);
                self.boolean.push(false);
            }
            other => {
                return Err(Error::Coupling(format!(
                    "column {column}: a {other:?} variable is not recorded"
                )))
            }
        }
        Ok(())
    }

    fn record(&mut self, inst: &Instance3, row: &mut [f64]) -> Result<(), Error> {
        ok(
            inst.get_float64(&self.float_vr, &mut self.float),
            "fmi3GetFloat64",
        )?;
        ok(inst.get_int32(&self.int_vr, &mut self.int), "fmi3GetInt32")?;
        ok(
            inst.get_boolean(&self.bool_vr, &mut self.boolean),
            "fmi3GetBoolean",
        )?;
        for (&i, &v) in self.float_at.iter().zip(&self.float) {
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

fn ok(status: Status, function: &'static str) -> Result<(), Error> {
    status.check(function).map(|_| ())
}

fn float_vr(md: &ModelDescription3, name: &str) -> Result<u32, Error> {
    match md.vr(name) {
        Some((vr, VarType3::Float64)) => Ok(vr),
        other => Err(Error::Coupling(format!(
            "{}: {name} is {other:?}, the contract needs Float64",
            md.model_name
        ))),
    }
}

fn init_failure(inst: &Instance3, what: &str, status: Status) -> Error {
    let log: Vec<String> = inst.take_log().into_iter().map(|l| l.message).collect();
    Error::Coupling(format!(
        "{}: {what} answered {status:?}: {}",
        inst.name(),
        log.join("; ")
    ))
}

/// The two FMI 3.0 instances, coupled.
pub struct Master3 {
    // Instances before libraries: they are freed first.
    pub controller: Instance3,
    pub plant: Instance3,
    _libraries: (Library3, Library3),
    plant_to_controller: (Vec<u32>, Vec<u32>),
    controller_to_plant: (Vec<u32>, Vec<u32>),
    groups: [Group; 2],
    buf: Vec<f64>,
    pub options: Options,
    k: u64,
}

impl Master3 {
    /// Load, instantiate and initialise both FMUs with `logEvents` and the status categories
    /// on; `columns` names the variables [`Master3::step`] records (the controller's first).
    /// Parameters of `options` are not supported here: the run is the FMUs' defaults.
    pub fn new(
        controller: &Fmu3,
        plant: &Fmu3,
        options: Options,
        columns: &[&str],
    ) -> Result<Master3, Error> {
        if !(options.controller_params.is_empty() && options.plant_params.is_empty()) {
            return Err(Error::Coupling(
                "the FMI 3.0 master runs the FMUs' defaults: it sets no parameters".into(),
            ));
        }
        let (cmd, pmd) = (controller.model_description(), plant.model_description());
        let (clib, plib) = (controller.load()?, plant.load()?);
        let c = clib.instantiate_co_simulation(
            "controller",
            &cmd.instantiation_token,
            Some(&controller.resource_path()),
            true,
        )?;
        let p = plib.instantiate_co_simulation(
            "plant",
            &pmd.instantiation_token,
            Some(&plant.resource_path()),
            true,
        )?;
        let cats = [
            "logEvents",
            "logStatusWarning",
            "logStatusError",
            "logStatusFatal",
        ];
        // As the FMI 2.0 master: every category off, the call traces forgotten, then only
        // the listed ones on.
        for inst in [&c, &p] {
            ok(inst.set_debug_logging(false, &[])?, "fmi3SetDebugLogging")?;
            if let Ok(mut lines) = inst.log_handle().lock() {
                lines.retain(|l| l.status != Status::Ok || l.category != "logAll");
            }
            ok(inst.set_debug_logging(true, &cats)?, "fmi3SetDebugLogging")?;
        }
        let names = |names: [&str; 6], md: &ModelDescription3| {
            names
                .iter()
                .map(|n| float_vr(md, n))
                .collect::<Result<Vec<u32>, Error>>()
        };
        let plant_to_controller = (
            names(PLANT_TO_CONTROLLER, pmd)?,
            names(PLANT_TO_CONTROLLER, cmd)?,
        );
        let controller_to_plant = (
            names(CONTROLLER_TO_PLANT, cmd)?,
            names(CONTROLLER_TO_PLANT, pmd)?,
        );
        let mut groups = [Group::default(), Group::default()];
        for (column, name) in columns.iter().enumerate() {
            let (side, md) = if cmd.variable(name).is_some() {
                (0, cmd)
            } else {
                (1, pmd)
            };
            let (vr, var_type) = md
                .vr(name)
                .ok_or_else(|| Error::Coupling(format!("neither FMU has a variable {name}")))?;
            groups[side].add(column, vr, var_type)?;
        }
        for inst in [&c, &p] {
            let s = inst.enter_initialization_mode(None, options.start, Some(options.stop));
            if !s.is_success() {
                return Err(init_failure(inst, "fmi3EnterInitializationMode", s));
            }
        }
        for inst in [&c, &p] {
            let s = inst.exit_initialization_mode();
            if !s.is_success() {
                return Err(init_failure(inst, "fmi3ExitInitializationMode", s));
            }
        }
        Ok(Master3 {
            controller: c,
            plant: p,
            _libraries: (clib, plib),
            plant_to_controller,
            controller_to_plant,
            groups,
            buf: vec![0.0; 6],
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
        let (src, dst, (from, to)) = if from_controller {
            (&self.controller, &self.plant, &self.controller_to_plant)
        } else {
            (&self.plant, &self.controller, &self.plant_to_controller)
        };
        ok(src.get_float64(from, &mut self.buf), "fmi3GetFloat64")?;
        ok(dst.set_float64(to, &self.buf), "fmi3SetFloat64")?;
        Ok(())
    }

    /// One communication step, as [`crate::master::Master::step`]: `row` receives the
    /// recorded columns; returns the controller's step status.
    pub fn step(&mut self, row: &mut [f64]) -> Result<Status, Error> {
        let (t, h) = (self.time(), self.options.step);
        self.transfer(false)?;
        let cs = self.controller.do_step(t, h, true);
        ok(cs.status, "fmi3DoStep (controller)")?;
        if cs.terminate_simulation || cs.early_return || cs.event_handling_needed {
            return Err(Error::Coupling(format!(
                "the controller's fmi3DoStep at t = {t} asked for what a co-simulation of \
                 fixed steps does not do: {cs:?}"
            )));
        }
        self.groups[0].record(&self.controller, row)?;
        self.groups[1].record(&self.plant, row)?;
        self.transfer(true)?;
        ok(self.plant.do_step(t, h, true).status, "fmi3DoStep (plant)")?;
        self.k += 1;
        Ok(cs.status)
    }

    /// Terminate both instances.
    pub fn terminate(&self) -> Result<(), Error> {
        ok(self.controller.terminate(), "fmi3Terminate")?;
        ok(self.plant.terminate(), "fmi3Terminate")?;
        Ok(())
    }
}
