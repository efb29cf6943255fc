//! A generic FMI 2.0 co-simulation export layer, knowing nothing of any particular model.
//!
//! A model implements [`Model`]: it declares its variables once ([`Variable`]) and
//! says what happens when initialization ends, when outputs are read and when a step is
//! taken. [`export_fmi2!`] then defines the 34 C functions of an FMI 2.0 co-simulation
//! FMU for it. The layer supplies the rest: the per-instance state machine, panic
//! containment (no unwinding crosses the C boundary), the importer's logger with the
//! standard categories, the GUID check (the GUID is a digest of the model description),
//! the value-reference dispatch, and FMU state get/set/serialize.

mod api;
mod export;
pub mod ffi;
mod instance;
pub mod variables;

pub use api::*;
pub use instance::{Log, State};
pub use variables::{model_description, model_description_xml, print_description, Experiment, Variable};

use serde::{de::DeserializeOwned, Serialize};

/// When outputs are requested.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Phase {
    /// In initialization mode: from the parameters and the inputs of that moment.
    Initialization,
    /// After initialization: at a communication point.
    Simulation,
}

/// A model an FMU runs. `Default` gives the start values of every variable.
/// All its state lives in `self` (it is what FMU state saves and restores).
pub trait Model: Default + Clone + Serialize + DeserializeOwned + 'static {
    /// modelName and modelIdentifier (the shared library's name).
    const NAME: &'static str;
    const DESCRIPTION: &'static str;
    const DEFAULT_EXPERIMENT: Experiment;

    /// The variable table, in value-reference order.
    fn variables() -> Vec<Variable<Self>>;

    /// Initialization ends; the experiment starts at `start_time`.
    fn exit_initialization(&mut self, start_time: f64, log: &mut Log) -> Result<(), String>;

    /// Brings the outputs up to date with the parameters and inputs at `time`.
    fn calculate(&mut self, time: f64, phase: Phase, log: &mut Log) -> Result<(), String>;

    /// Advances from `time` to `time + h`, the inputs held.
    fn do_step(&mut self, time: f64, h: f64, log: &mut Log) -> Result<(), String>;
}
