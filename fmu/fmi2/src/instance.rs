//! One FMU instance: the state machine of FMI 2.0 co-simulation (section 4.2.4), the
//! logger, the variable dispatch and FMU state. Everything is per instance.

use crate::ffi::*;
use crate::variables::{Access, Role, Variable};
use crate::{Model, Phase};
use serde::{Deserialize, Serialize};
use std::ffi::{CStr, CString};

#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum State {
    Instantiated,
    InitializationMode,
    StepComplete,
    Terminated,
    Error,
    /// After an internal error (a caught panic): only fmi2FreeInstance is allowed.
    Fatal,
}

/// The standard log categories, in the order of the model description.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Category {
    Events,
    Warning,
    Discard,
    Error,
    Fatal,
    Pending,
    All,
}

const CATEGORIES: [(Category, &CStr); 7] = [
    (Category::Events, c"logEvents"),
    (Category::Warning, c"logStatusWarning"),
    (Category::Discard, c"logStatusDiscard"),
    (Category::Error, c"logStatusError"),
    (Category::Fatal, c"logStatusFatal"),
    (Category::Pending, c"logStatusPending"),
    (Category::All, c"logAll"),
];

/// Messages a model hands back to the layer, which passes them to the importer.
#[derive(Default)]
pub struct Log {
    entries: Vec<(Category, String)>,
}

impl Log {
    /// An event worth knowing (logEvents, status OK).
    pub fn event(&mut self, message: impl Into<String>) {
        self.entries.push((Category::Events, message.into()));
    }
    /// Something the user should look at; the call returns fmi2Warning.
    pub fn warning(&mut self, message: impl Into<String>) {
        self.entries.push((Category::Warning, message.into()));
    }
}

/// What FMU state saves: everything but the importer's callbacks and logging settings.
#[derive(Clone, Serialize, Deserialize)]
#[serde(bound = "M: Model")]
pub(crate) struct Snapshot<M> {
    pub model: M,
    pub state: State,
    pub time: f64,
    pub start_time: f64,
    pub stop_time: Option<f64>,
    /// Outputs must be recalculated before they are read.
    pub dirty: bool,
    /// (h, n) while every step so far had size h: the time is then start + n h, free of
    /// the rounding a running sum collects.
    pub uniform: Option<(f64, u64)>,
}

impl<M: Model> Snapshot<M> {
    fn fresh() -> Self {
        Snapshot {
            model: M::default(),
            state: State::Instantiated,
            time: 0.0,
            start_time: 0.0,
            stop_time: None,
            dirty: true,
            uniform: None,
        }
    }
}

pub(crate) type Outcome = Result<fmi2Status, String>;

pub(crate) struct Instance<M: Model> {
    name: CString,
    callbacks: fmi2CallbackFunctions,
    /// Enabled categories, indexed as CATEGORIES.
    enabled: [bool; 7],
    table: Vec<Variable<M>>,
    pub(crate) guid: String,
    pub(crate) now: Snapshot<M>,
}

/// Every state but Fatal.
const ALIVE: [State; 5] =
    [State::Instantiated, State::InitializationMode, State::StepComplete, State::Terminated, State::Error];

/// Relative tolerance on communication points.
const TIME_TOLERANCE: f64 = 1e-9;

fn close(a: f64, b: f64) -> bool {
    (a - b).abs() <= TIME_TOLERANCE * a.abs().max(b.abs()).max(1.0)
}

/// Finds a variable's getter in its access; `None` for another type.
type Pick<M, T> = fn(&Access<M>) -> Option<fn(&M) -> T>;
/// Sets a variable through its access; `None` for another type.
type Apply<M, T> = fn(&Access<M>, &mut M, T) -> Option<Result<(), String>>;

fn variable<M>(table: &[Variable<M>], vr: fmi2ValueReference) -> Result<&Variable<M>, String> {
    table.get(vr as usize).ok_or_else(|| format!("no variable has value reference {vr}"))
}

/// Whether the variable may be set in this state.
fn settable<M>(v: &Variable<M>, state: State) -> Result<(), String> {
    match v.role {
        Role::Input => Ok(()),
        Role::Parameter if state != State::StepComplete => Ok(()),
        Role::Parameter => Err(format!("parameter '{}' is fixed: set it before fmi2ExitInitializationMode", v.name)),
        Role::Output { .. } => Err(format!("'{}' is an output: it cannot be set", v.name)),
    }
}

impl<M: Model> Instance<M> {
    pub fn new(name: CString, callbacks: fmi2CallbackFunctions, logging_on: bool, guid: String) -> Self {
        let mut enabled = [true; 7];
        if !logging_on {
            // without debug logging, still report every non-OK status
            enabled[Category::Events as usize] = false;
            enabled[Category::All as usize] = false;
        }
        Instance { name, callbacks, enabled, table: M::variables(), guid, now: Snapshot::fresh() }
    }

    /// Passes a message to the importer's logger if its category is enabled. Errors and
    /// fatal errors always go out: they are the only account of why a call failed.
    pub fn emit(&self, category: Category, message: &str) {
        let Some(logger) = self.callbacks.logger else { return };
        let status = match category {
            Category::Events | Category::All => fmi2OK,
            Category::Warning => fmi2Warning,
            Category::Discard => fmi2Discard,
            Category::Error => fmi2Error,
            Category::Fatal => fmi2Fatal,
            Category::Pending => fmi2Pending,
        };
        let on = self.enabled[category as usize] || self.enabled[Category::All as usize] || status >= fmi2Error;
        if !on {
            return;
        }
        let text = CString::new(message.replace('\0', " ")).unwrap_or_default();
        let name = CATEGORIES[category as usize].1;
        // SAFETY: the importer supplied the logger with this environment; "%s" with one
        // NUL-terminated string argument matches the variadic call it expects.
        unsafe {
            logger(
                self.callbacks.componentEnvironment,
                self.name.as_ptr(),
                status,
                name.as_ptr(),
                c"%s".as_ptr(),
                text.as_ptr(),
            )
        };
    }

    /// Emits what the model logged; fmi2Warning if it warned.
    fn flush(&self, log: Log) -> fmi2Status {
        let mut status = fmi2OK;
        for (category, message) in &log.entries {
            self.emit(*category, message);
            if *category == Category::Warning {
                status = fmi2Warning;
            }
        }
        status
    }

    pub fn require(&self, allowed: &[State]) -> Result<(), String> {
        if allowed.contains(&self.now.state) {
            Ok(())
        } else {
            Err(format!("illegal call sequence: not allowed in state {:?}", self.now.state))
        }
    }

    pub fn set_debug_logging(&mut self, on: bool, categories: &[&str]) -> Outcome {
        self.require(&ALIVE)?;
        if categories.is_empty() {
            self.enabled = [on; 7];
        }
        for name in categories {
            let i = CATEGORIES
                .iter()
                .position(|(_, c)| c.to_str() == Ok(*name))
                .ok_or_else(|| format!("unknown log category '{name}'"))?;
            self.enabled[i] = on;
        }
        Ok(fmi2OK)
    }

    pub fn setup_experiment(&mut self, start: f64, stop: Option<f64>) -> Outcome {
        self.require(&[State::Instantiated])?;
        if !start.is_finite() {
            return Err(format!("start time {start} is not a finite number"));
        }
        if let Some(stop) = stop {
            if stop.is_nan() || stop < start {
                return Err(format!("stop time {stop} is before the start time {start}"));
            }
        }
        (self.now.start_time, self.now.time, self.now.stop_time) = (start, start, stop);
        Ok(fmi2OK)
    }

    pub fn enter_initialization(&mut self) -> Outcome {
        self.require(&[State::Instantiated])?;
        self.now.state = State::InitializationMode;
        self.now.dirty = true;
        Ok(fmi2OK)
    }

    pub fn exit_initialization(&mut self) -> Outcome {
        self.require(&[State::InitializationMode])?;
        let mut log = Log::default();
        let result = self.now.model.exit_initialization(self.now.start_time, &mut log);
        let status = self.flush(log);
        result?;
        self.now.state = State::StepComplete;
        self.now.dirty = true;
        Ok(status)
    }

    pub fn terminate(&mut self) -> Outcome {
        self.require(&[State::StepComplete])?;
        self.now.state = State::Terminated;
        Ok(fmi2OK)
    }

    pub fn reset(&mut self) -> Outcome {
        self.require(&ALIVE)?;
        self.now = Snapshot::fresh();
        Ok(fmi2OK)
    }

    /// Recalculates the outputs if anything they depend on changed.
    fn refresh(&mut self) -> Outcome {
        let phase = match self.now.state {
            State::InitializationMode => Phase::Initialization,
            State::StepComplete => Phase::Simulation,
            _ => return Ok(fmi2OK), // terminated or failed: the last values stand
        };
        if !self.now.dirty {
            return Ok(fmi2OK);
        }
        let mut log = Log::default();
        let result = self.now.model.calculate(self.now.time, phase, &mut log);
        let status = self.flush(log);
        result?;
        self.now.dirty = false;
        Ok(status)
    }

    fn mismatch(v: &Variable<M>, vr: fmi2ValueReference, wanted: &str) -> String {
        format!("value reference {vr} is {} '{}', not a {wanted} variable", v.type_name(), v.name)
    }

    const READABLE: [State; 4] = [State::InitializationMode, State::StepComplete, State::Terminated, State::Error];
    const WRITABLE: [State; 3] = [State::Instantiated, State::InitializationMode, State::StepComplete];

    /// Reads variables through the getter `pick` finds in their access (`None`: wrong type).
    fn read<T>(&mut self, vrs: &[fmi2ValueReference], values: &mut [T], wanted: &str, pick: Pick<M, T>) -> Outcome {
        self.require(&Self::READABLE)?;
        let status = self.refresh()?;
        for (&vr, value) in vrs.iter().zip(values) {
            let v = variable(&self.table, vr)?;
            let get = pick(&v.access).ok_or_else(|| Self::mismatch(v, vr, wanted))?;
            *value = get(&self.now.model);
        }
        Ok(status)
    }

    /// Writes variables through `apply`, which returns `None` for the wrong type.
    fn write<T: Copy>(
        &mut self,
        vrs: &[fmi2ValueReference],
        values: &[T],
        wanted: &str,
        apply: Apply<M, T>,
    ) -> Outcome {
        self.require(&Self::WRITABLE)?;
        for (&vr, &value) in vrs.iter().zip(values) {
            let v = variable(&self.table, vr)?;
            settable(v, self.now.state)?;
            apply(&v.access, &mut self.now.model, value)
                .ok_or_else(|| Self::mismatch(v, vr, wanted))?
                .map_err(|e| format!("'{}': {e}", v.name))?;
            self.now.dirty = true;
        }
        Ok(fmi2OK)
    }

    pub fn get_real(&mut self, vrs: &[fmi2ValueReference], values: &mut [f64]) -> Outcome {
        self.read(vrs, values, "Real", |a| match a {
            Access::Real { get, .. } => Some(*get),
            Access::Integer { .. } => None,
        })
    }

    pub fn get_integer(&mut self, vrs: &[fmi2ValueReference], values: &mut [i32]) -> Outcome {
        self.read(vrs, values, "Integer", |a| match a {
            Access::Integer { get, .. } => Some(*get),
            Access::Real { .. } => None,
        })
    }

    /// Refuses non-finite values: no NaN may reach a model.
    pub fn set_real(&mut self, vrs: &[fmi2ValueReference], values: &[f64]) -> Outcome {
        self.write(vrs, values, "Real", |a, m, x| match a {
            Access::Real { set: Some(set), .. } if x.is_finite() => {
                set(m, x);
                Some(Ok(()))
            }
            Access::Real { set: Some(_), .. } => Some(Err(format!("{x} is not a finite number"))),
            _ => None,
        })
    }

    pub fn set_integer(&mut self, vrs: &[fmi2ValueReference], values: &[i32]) -> Outcome {
        self.write(vrs, values, "Integer", |a, m, x| match a {
            Access::Integer { set: Some(set), .. } => Some(set(m, x)),
            _ => None,
        })
    }

    /// The model has neither Boolean nor String variables: any reference is an error.
    pub fn no_variables_of(&mut self, type_name: &str, vrs: &[fmi2ValueReference], readable: bool) -> Outcome {
        self.require(if readable { &Self::READABLE } else { &Self::WRITABLE })?;
        match vrs.first() {
            None => Ok(fmi2OK),
            Some(&vr) => Err(Self::mismatch(variable(&self.table, vr)?, vr, type_name)),
        }
    }

    pub fn do_step(&mut self, t: f64, h: f64) -> Outcome {
        self.require(&[State::StepComplete])?;
        if !(h > 0.0 && h.is_finite()) {
            return Err(format!("communication step size {h} must be a positive finite number"));
        }
        if !close(t, self.now.time) {
            return Err(format!("communication point {t} is not the instance's time {}", self.now.time));
        }
        if let Some(stop) = self.now.stop_time {
            if t + h > stop && !close(t + h, stop) {
                return Err(format!("a step to {} would pass the stop time {stop}", t + h));
            }
        }
        let mut log = Log::default();
        let result = self.now.model.do_step(t, h, &mut log);
        let status = self.flush(log);
        result?;
        let steps = match self.now.uniform {
            Some((step, n)) if step == h => Some(n + 1),
            None if t == self.now.start_time => Some(1),
            _ => None,
        };
        self.now.uniform = steps.map(|n| (h, n));
        self.now.time = steps.map_or(t + h, |n| self.now.start_time + n as f64 * h);
        self.now.dirty = true;
        Ok(status)
    }

    pub fn time(&self) -> f64 {
        self.now.time
    }

    /// Logs a request the FMU does not support and reports it as fmi2Discard.
    pub fn discard(&self, message: &str) -> fmi2Status {
        self.emit(Category::Discard, message);
        fmi2Discard
    }

    pub fn require_any_but_fatal(&self) -> Result<(), String> {
        self.require(&ALIVE)
    }

    // FMU state: a full copy of the snapshot; serialized with a header naming this FMU.
    const MAGIC: &'static [u8; 8] = b"FMI2STAT";

    pub fn serialize_state(&self, snapshot: &Snapshot<M>) -> Result<Vec<u8>, String> {
        let mut bytes = Self::MAGIC.to_vec();
        bytes.extend_from_slice(self.guid.as_bytes());
        postcard::to_extend(snapshot, bytes).map_err(|e| format!("cannot serialize the FMU state: {e}"))
    }

    pub fn deserialize_state(&self, bytes: &[u8]) -> Result<Snapshot<M>, String> {
        let header = Self::MAGIC.len() + self.guid.len();
        if bytes.len() < header || &bytes[..8] != Self::MAGIC || &bytes[8..header] != self.guid.as_bytes() {
            return Err("the serialized state does not belong to this FMU (wrong header or GUID)".into());
        }
        postcard::from_bytes(&bytes[header..]).map_err(|e| format!("the serialized state is corrupt: {e}"))
    }
}
