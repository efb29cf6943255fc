//! One FMU instance: the state machine of FMI 2.0 co-simulation (section 4.2.4), its
//! logger (`log`), the variable dispatch (Real, Integer, String; tunable parameters) and
//! FMU state. Everything is per instance; the table is the model's `Definition`, built
//! once per process.

use crate::definition::Definition;
use crate::ffi::*;
use crate::log::{Category, Emitter, Log};
use crate::variables::{Access, Getter, Role, Setter, Variable};
use crate::{Failure, Model, Phase, Severity};
use serde::{Deserialize, Serialize};
use std::collections::HashSet;
use std::ffi::CString;
use std::fmt;
use std::sync::Arc;

#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum State {
    Instantiated,
    InitializationMode,
    StepComplete,
    Terminated,
    Error,
    /// After an internal error (a caught panic) or a fatal model error: only
    /// fmi2FreeInstance is allowed.
    Fatal,
}

/// A failed call: the status it returns and the message that says why.
pub(crate) struct Refusal {
    pub severity: Severity,
    pub message: String,
}

impl From<String> for Refusal {
    fn from(message: String) -> Self {
        Refusal { severity: Severity::Error, message }
    }
}

impl From<&str> for Refusal {
    fn from(message: &str) -> Self {
        message.to_string().into()
    }
}

pub(crate) type Outcome = Result<fmi2Status, Refusal>;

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
    /// The tunable parameters set in step mode that the model has not yet been told of
    /// (`Model::tuned`), by value reference, each once.
    pub tuned: Vec<fmi2ValueReference>,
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
            tuned: Vec::new(),
        }
    }
}

pub(crate) struct Instance<M: Model> {
    pub(crate) emitter: Emitter,
    pub(crate) definition: Arc<Definition<M>>,
    pub(crate) now: Snapshot<M>,
    /// The FMU states this instance handed out and has not freed: only these are read,
    /// and fmi2FreeInstance frees those the importer forgot.
    states: HashSet<usize>,
    /// The texts the last fmi2GetString pointed to: kept until the next one, as FMI 2.0
    /// requires them to outlive the call.
    strings: Vec<CString>,
}

impl<M: Model> Drop for Instance<M> {
    fn drop(&mut self) {
        for &state in &self.states {
            // SAFETY: every registered state is a live Box<Snapshot<M>> of this instance.
            drop(unsafe { Box::from_raw(state as *mut Snapshot<M>) });
        }
    }
}

/// Relative tolerance on communication points.
const TIME_TOLERANCE: f64 = 1e-9;

fn close(a: f64, b: f64) -> bool {
    (a - b).abs() <= TIME_TOLERANCE * a.abs().max(b.abs()).max(1.0)
}

/// A type of number the layer reads and writes (Real, Integer): where its accessors
/// are in a variable's access, and which values may reach a model.
trait Scalar<M: Model>: Copy + fmt::Display {
    const NAME: &'static str;
    /// The getter, or `None` for a variable of another type.
    fn getter(access: &Access<M>) -> Option<&Getter<M, Self>>;
    /// The setter, or `None` for a variable of another type or an output.
    fn setter(access: &Access<M>) -> Option<&Setter<M, Self>>;
    fn admissible(self) -> bool;
}

impl<M: Model> Scalar<M> for f64 {
    const NAME: &'static str = "Real";
    fn getter(access: &Access<M>) -> Option<&Getter<M, f64>> {
        match access {
            Access::Real { get, .. } => Some(get),
            _ => None,
        }
    }
    fn setter(access: &Access<M>) -> Option<&Setter<M, f64>> {
        match access {
            Access::Real { set, .. } => set.as_ref(),
            _ => None,
        }
    }
    /// No NaN or infinity may reach a model.
    fn admissible(self) -> bool {
        self.is_finite()
    }
}

impl<M: Model> Scalar<M> for i32 {
    const NAME: &'static str = "Integer";
    fn getter(access: &Access<M>) -> Option<&Getter<M, i32>> {
        match access {
            Access::Integer { get, .. } => Some(get),
            _ => None,
        }
    }
    fn setter(access: &Access<M>) -> Option<&Setter<M, i32>> {
        match access {
            Access::Integer { set, .. } => set.as_ref(),
            _ => None,
        }
    }
    fn admissible(self) -> bool {
        true
    }
}

/// Whether the variable may be set in this state: inputs always, tunable parameters
/// too, other parameters before initialization ends.
fn settable<M: Model>(v: &Variable<M>, state: State) -> Result<(), String> {
    match v.role {
        Role::Input => Ok(()),
        Role::Parameter { tunable } if tunable || state != State::StepComplete => Ok(()),
        Role::Parameter { .. } => {
            Err(format!("parameter '{}' is fixed: set it before fmi2ExitInitializationMode", v.name))
        }
        Role::Output { .. } => Err(format!("'{}' is an output: it cannot be set", v.name)),
    }
}

/// A value is read only if it is admissible (finite): a model that ran out of range is an
/// error naming the variable, never a NaN or an infinity returned with fmi2OK.
fn out_of_range<M: Model, T: Scalar<M>>(v: &Variable<M>, value: T) -> Result<(), String> {
    match value.admissible() {
        true => Ok(()),
        false => Err(left_range(v, value)),
    }
}

#[cold]
fn left_range<M: Model, T: Scalar<M>>(v: &Variable<M>, value: T) -> String {
    format!("'{}' would be {value}: the model left its admitted range", v.name)
}

/// A model failure as the layer reports it.
fn refusal<E: fmt::Display>(failure: Failure<E>) -> Refusal {
    Refusal { severity: failure.severity, message: failure.error.to_string() }
}

impl<M: Model> Instance<M> {
    pub fn new(
        name: CString,
        callbacks: fmi2CallbackFunctions,
        logging_on: bool,
        definition: Arc<Definition<M>>,
    ) -> Self {
        Instance {
            emitter: Emitter::new(name, callbacks, logging_on),
            definition,
            now: Snapshot::fresh(),
            states: HashSet::new(),
            strings: Vec::new(),
        }
    }

    /// Runs a model call with a log; fmi2Warning if the model warned.
    fn with_log(&mut self, f: impl FnOnce(&mut M, &mut Log) -> crate::Outcome<M::Error>) -> Outcome {
        let mut log = Log::new(&self.emitter);
        f(&mut self.now.model, &mut log).map_err(refusal)?;
        Ok(if log.warned() { fmi2Warning } else { fmi2OK })
    }

    pub fn set_debug_logging(&mut self, on: bool, categories: &[&str]) -> Outcome {
        self.emitter.enable(on, categories)?;
        Ok(fmi2OK)
    }

    pub fn setup_experiment(&mut self, start: f64, stop: Option<f64>) -> Outcome {
        if !start.is_finite() {
            return Err(format!("start time {start} is not a finite number").into());
        }
        if let Some(stop) = stop {
            if !(stop.is_finite() && stop >= start) {
                return Err(format!("stop time {stop} is not a finite time at or after the start time {start}").into());
            }
        }
        (self.now.start_time, self.now.time, self.now.stop_time) = (start, start, stop);
        Ok(fmi2OK)
    }

    pub fn enter_initialization(&mut self) -> Outcome {
        self.now.state = State::InitializationMode;
        self.now.dirty = true;
        Ok(fmi2OK)
    }

    pub fn exit_initialization(&mut self) -> Outcome {
        let start = self.now.start_time;
        let status = self.with_log(|m, log| m.exit_initialization(start, log))?;
        self.now.state = State::StepComplete;
        self.now.dirty = true;
        Ok(status)
    }

    pub fn terminate(&mut self) -> Outcome {
        self.now.state = State::Terminated;
        Ok(fmi2OK)
    }

    pub fn reset(&mut self) -> Outcome {
        self.now = Snapshot::fresh();
        Ok(fmi2OK)
    }

    /// Recalculates the outputs if anything they depend on changed (a set, a step).
    /// Inline: most calls find nothing to do (a step's second read, the step after a read).
    #[inline]
    fn refresh(&mut self) -> Outcome {
        match self.now.dirty {
            true => self.recalculate(),
            false => Ok(fmi2OK),
        }
    }

    fn recalculate(&mut self) -> Outcome {
        let phase = match self.now.state {
            State::InitializationMode => Phase::Initialization,
            State::StepComplete => Phase::Simulation,
            _ => return Ok(fmi2OK), // terminated or failed: the last values stand
        };
        let time = self.now.time;
        let told = if self.now.tuned.is_empty() { fmi2OK } else { self.tell_tuned(time)? };
        let status = self.with_log(|m, log| m.calculate(time, phase, log))?;
        self.now.dirty = false;
        Ok(told.max(status))
    }

    /// Tells the model which tunable parameters were set since it last heard (table
    /// order). Out of line: it is rare, and `refresh` runs at every communication point.
    #[cold]
    #[inline(never)]
    fn tell_tuned(&mut self, time: f64) -> Outcome {
        let mut tuned = std::mem::take(&mut self.now.tuned);
        tuned.sort_unstable();
        let names: Vec<&'static str> = tuned.iter().map(|&vr| self.definition.table[vr as usize].name).collect();
        self.with_log(|m, log| m.tuned(time, &names, log))
    }

    /// Every Real variable of a decoded `model` is finite.
    fn check_finite(&self, model: &M) -> Result<(), String> {
        for v in &self.definition.table {
            if let Access::Real { get, .. } = &v.access {
                out_of_range(v, get(model))?;
            }
        }
        Ok(())
    }

    /// The variable of a value reference (in a definition the caller holds while it
    /// changes the model).
    fn variable(definition: &Definition<M>, vr: fmi2ValueReference) -> Result<&Variable<M>, String> {
        definition.table.get(vr as usize).ok_or_else(|| Self::no_variable(vr))
    }

    #[cold]
    fn no_variable(vr: fmi2ValueReference) -> String {
        format!("no variable has value reference {vr}")
    }

    #[cold]
    fn mismatch(v: &Variable<M>, vr: fmi2ValueReference, wanted: &str) -> String {
        format!("value reference {vr} is {} '{}', not a {wanted} variable", v.type_name(), v.name)
    }

    /// Reads variables of type `T`.
    fn read<T: Scalar<M>>(&mut self, vrs: &[fmi2ValueReference], values: &mut [T]) -> Outcome {
        let status = self.refresh()?;
        for (&vr, value) in vrs.iter().zip(values) {
            let v = Self::variable(&self.definition, vr)?;
            let get = T::getter(&v.access).ok_or_else(|| Self::mismatch(v, vr, T::NAME))?;
            *value = get(&self.now.model);
            out_of_range(v, *value)?;
        }
        Ok(status)
    }

    /// Writes `values` in turn, each once its variable may be set in this state, through
    /// `apply` (which finds the setter of its type and calls it); a tunable parameter set
    /// in step mode is recorded for `Model::tuned`.
    #[inline]
    fn write_each<V>(
        &mut self,
        vrs: &[fmi2ValueReference],
        values: impl IntoIterator<Item = V>,
        apply: impl Fn(&Variable<M>, fmi2ValueReference, &mut M, V) -> Result<(), String>,
    ) -> Outcome {
        let Instance { definition, now, .. } = self; // the table read while the model changes
        for (&vr, value) in vrs.iter().zip(values) {
            let v = Self::variable(definition, vr)?;
            settable(v, now.state)?; // outputs are refused here: they have no setter
            apply(v, vr, &mut now.model, value)?;
            now.dirty = true;
            if now.state == State::StepComplete && matches!(v.role, Role::Parameter { .. }) {
                // settable: tunable; told to the model once
                Self::note_tuned(&mut now.tuned, vr);
            }
        }
        Ok(fmi2OK)
    }

    #[cold]
    #[inline(never)]
    fn note_tuned(tuned: &mut Vec<fmi2ValueReference>, vr: fmi2ValueReference) {
        if !tuned.contains(&vr) {
            tuned.push(vr);
        }
    }

    /// Writes variables of type `T` through their setters, which may refuse a value. The
    /// common case, an admissible value for an input or for a parameter before stepping
    /// (nothing to record), goes straight to the setter: the pose and command inputs are
    /// set at every step. Anything else takes the checked path from there on, which
    /// names the problem or records the tuning.
    fn write<T: Scalar<M>>(&mut self, vrs: &[fmi2ValueReference], values: &[T]) -> Outcome {
        let stepping = self.now.state == State::StepComplete;
        let Instance { definition, now, .. } = self;
        for (i, (&vr, &value)) in vrs.iter().zip(values).enumerate() {
            let direct = definition.table.get(vr as usize).filter(|v| match v.role {
                Role::Input => value.admissible(),
                Role::Parameter { .. } => !stepping && value.admissible(),
                Role::Output { .. } => false,
            });
            let Some((v, set)) = direct.and_then(|v| Some((v, T::setter(&v.access)?))) else {
                return self.write_checked(&vrs[i..], &values[i..]);
            };
            set(&mut now.model, value).map_err(|e| Self::refused(v, e))?;
            now.dirty = true;
        }
        Ok(fmi2OK)
    }

    fn write_checked<T: Scalar<M>>(&mut self, vrs: &[fmi2ValueReference], values: &[T]) -> Outcome {
        self.write_each(vrs, values.iter().copied(), |v, vr, model, value: T| {
            let set = T::setter(&v.access).ok_or_else(|| Self::mismatch(v, vr, T::NAME))?;
            if !value.admissible() {
                return Err(format!("'{}': {value} is not a finite number", v.name));
            }
            set(model, value).map_err(|e| Self::refused(v, e))
        })
    }

    #[cold]
    fn refused(v: &Variable<M>, e: M::Error) -> String {
        format!("'{}': {e}", v.name)
    }

    /// Writes String variables from the importer's texts (or why one is unreadable: a
    /// null pointer, not UTF-8), which the setters copy.
    pub fn set_string(&mut self, vrs: &[fmi2ValueReference], texts: &[Result<&str, String>]) -> Outcome {
        self.write_each(vrs, texts, |v, vr, model, text| {
            let Access::String { set: Some(set), .. } = &v.access else { return Err(Self::mismatch(v, vr, "String")) };
            let text = text.as_deref().map_err(|why| format!("'{}': the text is {why}", v.name))?;
            set(model, text).map_err(|e| Self::refused(v, e))
        })
    }

    /// Reads String variables: the pointers written stay valid until the next
    /// fmi2GetString, as the instance keeps the texts.
    pub fn get_string(&mut self, vrs: &[fmi2ValueReference], values: &mut [fmi2String]) -> Outcome {
        let status = self.refresh()?;
        let mut texts = Vec::with_capacity(vrs.len());
        for &vr in vrs {
            let v = Self::variable(&self.definition, vr)?;
            let Access::String { get, .. } = &v.access else { return Err(Self::mismatch(v, vr, "String").into()) };
            texts.push(CString::new(get(&self.now.model)).map_err(|_| format!("'{}' holds a NUL byte", v.name))?);
        }
        for (value, text) in values.iter_mut().zip(&texts) {
            *value = text.as_ptr();
        }
        self.strings = texts; // the heap buffers the pointers name do not move
        Ok(status)
    }

    pub fn get_real(&mut self, vrs: &[fmi2ValueReference], values: &mut [f64]) -> Outcome {
        self.read(vrs, values)
    }

    pub fn get_integer(&mut self, vrs: &[fmi2ValueReference], values: &mut [i32]) -> Outcome {
        self.read(vrs, values)
    }

    /// Refuses non-finite values: no NaN may reach a model.
    pub fn set_real(&mut self, vrs: &[fmi2ValueReference], values: &[f64]) -> Outcome {
        self.write(vrs, values)
    }

    pub fn set_integer(&mut self, vrs: &[fmi2ValueReference], values: &[i32]) -> Outcome {
        self.write(vrs, values)
    }

    /// The model has no Boolean variables: any reference is an error.
    pub fn no_variables_of(&mut self, type_name: &str, vrs: &[fmi2ValueReference]) -> Outcome {
        match vrs.first() {
            None => Ok(fmi2OK),
            Some(&vr) => Err(Self::mismatch(Self::variable(&self.definition, vr)?, vr, type_name).into()),
        }
    }

    pub fn do_step(&mut self, t: f64, h: f64) -> Outcome {
        // comparisons, each false for a NaN: h > 0 and t + h finite make h finite
        if !(h > 0.0 && (t + h).abs() < f64::INFINITY && t.abs() < f64::INFINITY) {
            return Err(Self::bad_step(t, h).into());
        }
        if !close(t, self.now.time) {
            return Err(self.off_time(t).into());
        }
        if let Some(stop) = self.now.stop_time {
            if t + h > stop && !close(t + h, stop) {
                return Err(Self::past_stop(t + h, stop).into());
            }
        }
        let calculated = self.refresh()?;
        // the step's outputs are checked by the refresh that must come before they are read
        let stepped = self.with_log(|m, log| m.do_step(t, h, log))?;
        let steps = match self.now.uniform {
            Some((step, n)) if step == h => Some(n + 1),
            None if t == self.now.start_time => Some(1),
            _ => None,
        };
        self.now.uniform = steps.map(|n| (h, n));
        self.now.time = steps.map_or(t + h, |n| self.now.start_time + n as f64 * h);
        self.now.dirty = true;
        Ok(calculated.max(stepped))
    }

    #[cold]
    fn off_time(&self, t: f64) -> String {
        format!("communication point {t} is not the instance's time {}", self.now.time)
    }

    #[cold]
    fn past_stop(end: f64, stop: f64) -> String {
        format!("a step to {end} would pass the stop time {stop}")
    }

    #[cold]
    fn bad_step(t: f64, h: f64) -> String {
        match h > 0.0 && h.is_finite() {
            false => format!("communication step size {h} must be a positive finite number"),
            true => format!("communication point {t} with step {h} is not a finite time"),
        }
    }

    pub fn time(&self) -> f64 {
        self.now.time
    }

    /// Logs a request the FMU does not support and reports it as fmi2Discard.
    pub fn discard(&self, message: fmt::Arguments) -> fmi2Status {
        self.emitter.emit(Category::Discard, message);
        fmi2Discard
    }

    pub(crate) fn emit(&self, category: Category, message: fmt::Arguments) {
        self.emitter.emit(category, message);
    }

    /// The snapshot behind a state this instance handed out.
    pub fn saved(&self, state: fmi2FMUstate) -> Result<&Snapshot<M>, String> {
        if state.is_null() {
            return Err("the FMU state is null".into());
        }
        if !self.states.contains(&(state as usize)) {
            return Err("the FMU state was not handed out by this instance, or was freed".into());
        }
        // SAFETY: registered states are live Box<Snapshot<M>>s of this instance.
        Ok(unsafe { &*(state as *const Snapshot<M>) })
    }

    /// Puts a snapshot into the importer's slot: a state it passes back is overwritten in
    /// place (FMI 2.0 section 2.1.8), a null one gets a new allocation.
    pub fn save(&mut self, slot: &mut fmi2FMUstate, snapshot: Snapshot<M>) -> Result<(), String> {
        if slot.is_null() {
            let state = Box::into_raw(Box::new(snapshot));
            self.states.insert(state as usize);
            *slot = state as fmi2FMUstate;
        } else {
            self.saved(*slot)?;
            // SAFETY: `saved` found it registered: a live Box<Snapshot<M>> of this instance.
            unsafe { *(*slot as *mut Snapshot<M>) = snapshot };
        }
        Ok(())
    }

    /// Frees a state and empties the slot.
    pub fn release(&mut self, slot: &mut fmi2FMUstate) -> Result<(), String> {
        if !slot.is_null() {
            self.saved(*slot)?;
            self.states.remove(&(*slot as usize));
            // SAFETY: registered, so a live Box<Snapshot<M>>; unregistered now, freed once.
            drop(unsafe { Box::from_raw(*slot as *mut Snapshot<M>) });
            *slot = std::ptr::null_mut();
        }
        Ok(())
    }

    // Serialized FMU state: a header (magic, layout version, model name, GUID), then the
    // snapshot; decoding checks the header, the length and every value.
    const MAGIC: &'static [u8; 8] = b"FMI2STAT";
    /// Raised whenever the snapshot or a model's state changes shape (2: the posereg models' states of issue 15;
    /// 3: the actuators of issue 16; 5: the regulator's identification; 7: the tunable parameters not yet told;
    /// 8: the regulator's count of failed replans).
    const LAYOUT: u8 = 8;

    fn header(&self) -> Vec<u8> {
        let mut bytes = Self::MAGIC.to_vec();
        bytes.push(Self::LAYOUT);
        for part in [M::NAME, self.definition.guid()] {
            bytes.push(part.len() as u8);
            bytes.extend_from_slice(part.as_bytes());
        }
        bytes
    }

    pub fn serialize_state(&self, snapshot: &Snapshot<M>) -> Result<Vec<u8>, String> {
        postcard::to_extend(snapshot, self.header()).map_err(|e| format!("cannot serialize the FMU state: {e}"))
    }

    pub fn deserialize_state(&self, bytes: &[u8]) -> Result<Snapshot<M>, String> {
        let header = self.header();
        let body = bytes.strip_prefix(header.as_slice()).ok_or_else(|| {
            format!(
                "the serialized state does not belong to this FMU ({} {}, layout {})",
                M::NAME,
                self.definition.guid(),
                Self::LAYOUT
            )
        })?;
        let (snapshot, rest): (Snapshot<M>, _) =
            postcard::take_from_bytes(body).map_err(|e| format!("the serialized state is corrupt: {e}"))?;
        if !rest.is_empty() {
            return Err(format!("the serialized state has {} bytes more than its content", rest.len()));
        }
        self.validate(&snapshot).map_err(|e| format!("the serialized state is refused: {e}"))?;
        Ok(snapshot)
    }

    /// A decoded state passes the rules fmi2Set* and the layer apply: a phase the layer may
    /// enter, finite times, and every variable's value admitted by its setter.
    fn validate(&self, snapshot: &Snapshot<M>) -> Result<(), String> {
        if snapshot.state == State::Fatal {
            return Err("it records a fatal error".into());
        }
        let times = [snapshot.time, snapshot.start_time, snapshot.stop_time.unwrap_or(0.0)];
        if times.iter().any(|t| !t.is_finite()) || snapshot.uniform.is_some_and(|(h, _)| !(h > 0.0 && h.is_finite())) {
            return Err("its times are not finite".into());
        }
        for v in &self.definition.table {
            let mut trial = snapshot.model.clone();
            let result = match &v.access {
                Access::Real { get, set: Some(set), .. } => {
                    set(&mut trial, get(&snapshot.model)).map_err(|e| e.to_string())
                }
                Access::Integer { get, set: Some(set), .. } => {
                    set(&mut trial, get(&snapshot.model)).map_err(|e| e.to_string())
                }
                Access::String { get, set: Some(set) } => {
                    set(&mut trial, &get(&snapshot.model)).map_err(|e| e.to_string())
                }
                _ => Ok(()),
            };
            result.map_err(|e| format!("'{}': {e}", v.name))?;
        }
        let table = &self.definition.table;
        for (i, &vr) in snapshot.tuned.iter().enumerate() {
            let tunable = table.get(vr as usize).is_some_and(|v| v.role == (Role::Parameter { tunable: true }));
            if !tunable || snapshot.tuned[..i].contains(&vr) {
                return Err(format!("its changed tunable parameters name value reference {vr} wrongly"));
            }
        }
        // decoded bytes may hold anything: every Real, outputs too
        self.check_finite(&snapshot.model)
    }
}
