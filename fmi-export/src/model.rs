//! What a model gives the export layer: its description, its variable table and a handful of
//! life-cycle hooks. Everything FMI-specific (states, pointers, value-reference checks, the
//! logger) stays in the layer; a model only does its own work.

use super::guid::Guid;
use super::variables::{LogCategory, Unit, Variable};
use std::fmt;
use std::path::Path;

/// Why a model refused a life-cycle call (instantiate, exit_initialization, a tunable change,
/// a restore). `message` is the whole text the layer logs after the function's name;
/// `variable` names the offending variable when there is one, so a caller can tell which.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{message}")]
pub struct ModelError {
    pub message: String,
    pub variable: Option<String>,
}

impl ModelError {
    /// An error that names no variable.
    pub fn new(message: impl Into<String>) -> ModelError {
        ModelError {
            message: message.into(),
            variable: None,
        }
    }

    /// A parameter that breaks `rule`: logged as "parameter {name}: {rule}".
    pub fn parameter(name: &str, rule: impl fmt::Display) -> ModelError {
        ModelError {
            message: format!("parameter {name}: {rule}"),
            variable: Some(name.to_string()),
        }
    }

    /// The same error with `context` said first ("{context}: {message}"), naming the same
    /// variable.
    pub fn context(self, context: impl fmt::Display) -> ModelError {
        ModelError {
            message: format!("{context}: {}", self.message),
            variable: self.variable,
        }
    }
}

impl From<String> for ModelError {
    fn from(message: String) -> ModelError {
        ModelError::new(message)
    }
}

impl From<&str> for ModelError {
    fn from(message: &str) -> ModelError {
        ModelError::new(message)
    }
}

/// Static facts about a model that go into modelDescription.xml and the archive.
pub struct ModelInfo {
    /// The product that generates the FMU, written as `generationTool` and hashed into the
    /// GUID. The product names itself here because this layer is generic: it exports any
    /// product's models and must not claim them as its own.
    pub generation_tool: &'static str,
    pub model_name: &'static str,
    pub model_identifier: &'static str,
    pub description: &'static str,
    /// What the model's `logEvents` lines report: the category's description in
    /// modelDescription.xml, since this layer knows no model's events.
    pub events: &'static str,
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
    const GUID: Guid = Guid::of(
        Self::INFO.generation_tool,
        Self::INFO.model_identifier,
        Self::VARIABLES,
    );

    /// A new instance with every start value. `resources` is the FMU's `resources/` folder,
    /// when the importer gave one.
    fn instantiate(resources: Option<&Path>) -> Result<Self, ModelError>;

    /// Recompute the outputs from the current inputs and parameters (initialization mode:
    /// outputs are `calculated`, the interface contract).
    fn refresh_outputs(&mut self);

    /// Validate the parameters and prepare for stepping from `start_time`. An `Err` names the
    /// parameter and the rule it breaks.
    fn exit_initialization(&mut self, start_time: f64) -> Result<(), ModelError>;

    /// Check a tunable parameter change made after initialization; `Err` means the layer puts
    /// the old value back.
    fn validate_tunable(&self) -> Result<(), ModelError> {
        Ok(())
    }

    /// One communication step from `t` to `t + h`.
    fn do_step(&mut self, t: f64, h: f64, log: &mut dyn EventSink) -> StepOutcome;

    /// Everything the next step depends on, as bytes.
    fn snapshot(&self) -> Vec<u8>;

    /// Restore what `snapshot` wrote; on `Err` the instance is unchanged.
    fn restore(&mut self, bytes: &[u8]) -> Result<(), ModelError>;

    /// Restore a state saved before initialization ended. There the master may have left the
    /// parameters half-set (exit_initialization checks them), so a model that checks its
    /// parameters in `restore` must not refuse such a state here.
    fn restore_before_initialization(&mut self, bytes: &[u8]) -> Result<(), ModelError> {
        self.restore(bytes)
    }

    /// Copies everything `snapshot` would write into `copy`, reusing the memory `copy` already
    /// holds, for an FMU state that stays in memory: GetFMUstate then costs a copy of the
    /// model, not its encoding and checksum, and SetFMUstate ([`FmuModel::restore_copy`]) a
    /// copy back. The bytes are only written if the master serializes the state. Returns
    /// `false`, the default, for a model that keeps its states as `snapshot`'s bytes only.
    /// `&mut self` so that a model may lend out its own buffers while it copies the rest; it
    /// is as it was when this returns.
    fn save_copy(&mut self, copy: &mut Option<Self>) -> bool {
        let _ = copy;
        false
    }

    /// Restores a copy [`FmuModel::save_copy`] made: exactly what `restore` (or, for a state
    /// saved before initialization ended, `restore_before_initialization`) does with the bytes
    /// `snapshot` writes of `copy`, which is what the default does; on `Err` the instance is
    /// unchanged. `copy` is left as it was.
    fn restore_copy(
        &mut self,
        copy: &mut Self,
        before_initialization: bool,
    ) -> Result<(), ModelError> {
        let bytes = copy.snapshot();
        if before_initialization {
            self.restore_before_initialization(&bytes)
        } else {
            self.restore(&bytes)
        }
    }
}
