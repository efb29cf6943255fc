//! A generic FMI 2.0 co-simulation export layer, knowing nothing of any particular model.
//!
//! A model implements [`Model`]: it declares its variables once ([`Variable`]), its
//! units and what its events log, and says what happens when initialization ends, when
//! outputs are read and when a step is taken. [`export_fmi2!`] then defines the 34 C
//! functions of an FMI 2.0 co-simulation FMU for it, and builds the variable table, the
//! model description and its GUID once per process. The layer supplies the rest: the
//! per-instance state machine (one table, [`states`]), panic containment (no unwinding
//! crosses the C boundary), the importer's logger with the standard categories, the GUID
//! check (the GUID is a digest of the model description), the value-reference dispatch
//! (Real, Integer and String), tunable parameters (set between steps, the model told
//! through [`Model::tuned`]), and FMU state get/set/serialize.

#![deny(unsafe_op_in_unsafe_fn)]

mod api;
mod definition;
mod export;
pub mod ffi;
mod instance;
mod log;
pub mod states;
pub mod variables;

pub use api::*;
pub use definition::{print_description, About, Capabilities, Definition, Experiment, Slot, UnitSpec};
pub use instance::State;
pub use log::Log;
pub use variables::Variable;

use serde::{de::DeserializeOwned, Serialize};
use std::fmt;

/// When outputs are requested.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Phase {
    /// In initialization mode: from the parameters and the inputs of that moment.
    Initialization,
    /// After initialization: at a communication point.
    Simulation,
}

/// The status a failed model call returns (FMI 2.0 section 2.1.3).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Severity {
    /// The call's result is to be thrown away; the instance stays usable.
    Discard,
    /// The instance goes to the Error state until fmi2Reset.
    Error,
    /// The instance is unusable: only fmi2FreeInstance remains.
    Fatal,
}

/// Why a model call failed: its own error, with the status the call returns.
#[derive(Clone, Debug, PartialEq)]
pub struct Failure<E> {
    pub severity: Severity,
    pub error: E,
}

impl<E> Failure<E> {
    pub fn fatal(error: E) -> Self {
        Failure { severity: Severity::Fatal, error }
    }
}

/// A model's errors are fmi2Error unless it says otherwise.
impl<E> From<E> for Failure<E> {
    fn from(error: E) -> Self {
        Failure { severity: Severity::Error, error }
    }
}

/// What a model call returns.
pub type Outcome<E> = Result<(), Failure<E>>;

/// A model an FMU runs. `Default` gives the start values of every variable.
/// All its state lives in `self` (it is what FMU state saves and restores).
/// `calculate` and `do_step` change outputs and internal state only: parameters and
/// inputs change through their setters, which is where the layer checks them.
pub trait Model: Default + Clone + Serialize + DeserializeOwned + Send + Sync + 'static {
    /// The model's own error, logged with its `Display`.
    type Error: fmt::Display;

    /// modelName and modelIdentifier (the shared library's name).
    const NAME: &'static str;
    const DESCRIPTION: &'static str;
    const DEFAULT_EXPERIMENT: Experiment;
    /// The units its variables may name, with their SI decomposition.
    const UNITS: &'static [UnitSpec];
    /// What the logEvents category reports.
    const EVENTS: &'static str;
    /// Author, version, copyright, license and generation tool of the model description.
    const ABOUT: About;
    /// The capability flags of the model description; the layer's by default.
    const CAPABILITIES: Capabilities = Capabilities::LAYER;

    /// The variable table, in value-reference order.
    fn variables() -> Vec<Variable<Self>>;

    /// Initialization ends; the experiment starts at `start_time`.
    fn exit_initialization(&mut self, start_time: f64, log: &mut Log) -> Outcome<Self::Error>;

    /// Brings the outputs up to date with the parameters and inputs at `time`.
    fn calculate(&mut self, time: f64, phase: Phase, log: &mut Log) -> Outcome<Self::Error>;

    /// Tunable parameters were set in step mode: `changed` names them (table order, each
    /// once), their new values already in `self`. The layer calls it once, at the next
    /// calculation (the next output read or fmi2DoStep, whichever comes first, at `time`),
    /// before `calculate`, so the model reacts at that communication point. By default
    /// nothing happens.
    fn tuned(&mut self, time: f64, changed: &[&'static str], log: &mut Log) -> Outcome<Self::Error> {
        let _ = (time, changed, log);
        Ok(())
    }

    /// Advances from `time` to `time + h`, the inputs held. The layer calls `calculate`
    /// for `time` first, so the outputs and anything it computed are current.
    fn do_step(&mut self, time: f64, h: f64, log: &mut Log) -> Outcome<Self::Error>;
}
