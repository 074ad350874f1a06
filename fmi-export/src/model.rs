//! What a model gives the export layer: its description, its variable table and a handful of
//! life-cycle hooks. Everything FMI-specific (states, pointers, value-reference checks, the
//! logger) stays in the layer; a model only does its own work.

use super::describe::Guid;
use super::variables::{LogCategory, Unit, Variable};
use std::path::Path;

/// Static facts about a model that go into modelDescription.xml and the archive.
pub struct ModelInfo {
    pub model_name: &'static str,
    pub model_identifier: &'static str,
    pub description: &'static str,
    pub units: &'static [Unit],
    /// (startTime, stopTime, stepSize) of `DefaultExperiment`.
    pub default_experiment: (f64, f64, f64),
    pub can_handle_variable_communication_step_size: bool,
    pub can_get_and_set_fmu_state: bool,
    pub can_serialize_fmu_state: bool,
}

/// Where a step's log lines go. The layer filters by category before anything is formatted,
/// so a step that logs nothing allocates nothing.
pub trait EventSink {
    fn enabled(&self, category: LogCategory) -> bool;
    fn log(&mut self, category: LogCategory, message: std::fmt::Arguments<'_>);
}

/// How a step ended.
#[derive(Debug, Clone, PartialEq)]
pub enum StepOutcome {
    Ok,
    /// The step was taken, but something the master should know about happened (for the
    /// controller: a supervisor stop). The message has been logged already.
    Warning,
    /// The step could not be taken; the instance keeps its state from before the call.
    Error(String),
}

/// A model the FMI layer can export.
pub trait FmuModel: Sized + Send + 'static {
    const INFO: &'static ModelInfo;

    /// The variable table; a variable's value reference is its index. A constant, so that
    /// nothing about a model's interface is built at run time (a shared library that is
    /// loaded and unloaded over and over keeps nothing on the heap).
    const VARIABLES: &'static [Variable<Self>];

    /// The GUID, derived from the interface at compile time ([`Guid::of`]).
    const GUID: Guid = Guid::of(Self::INFO.model_identifier, Self::VARIABLES);

    /// A new instance with every start value. `resources` is the FMU's `resources/` folder,
    /// when the importer gave one.
    fn instantiate(resources: Option<&Path>) -> Result<Self, String>;

    /// Recompute the outputs from the current inputs and parameters (initialization mode:
    /// outputs are `calculated`, the interface contract).
    fn refresh_outputs(&mut self);

    /// Validate the parameters and prepare for stepping from `start_time`. An `Err` names the
    /// parameter and the rule it breaks.
    fn exit_initialization(&mut self, start_time: f64) -> Result<(), String>;

    /// Check a tunable parameter change made after initialization; `Err` means the layer puts
    /// the old value back.
    fn validate_tunable(&self) -> Result<(), String> {
        Ok(())
    }

    /// One communication step from `t` to `t + h`.
    fn do_step(&mut self, t: f64, h: f64, log: &mut dyn EventSink) -> StepOutcome;

    /// Everything the next step depends on, as bytes.
    fn snapshot(&self) -> Vec<u8>;

    /// Restore what `snapshot` wrote; on `Err` the instance is unchanged.
    fn restore(&mut self, bytes: &[u8]) -> Result<(), String>;

    /// Restore a state saved before initialization ended. There the master may have left the
    /// parameters half-set (exit_initialization checks them), so a model that checks its
    /// parameters in `restore` must not refuse such a state here.
    fn restore_before_initialization(&mut self, bytes: &[u8]) -> Result<(), String> {
        self.restore(bytes)
    }
}
