//! The FMI 2.0 functions, generic over the model. Each turns raw pointers into checked
//! Rust values, checks the call against the state table (`states`) and runs inside
//! `catch_unwind`: a panic becomes fmi2Fatal and leaves the instance unusable; an error
//! is logged, returns fmi2Error and puts the instance in the Error state, as FMI 2.0
//! section 2.1.3 prescribes.
//!
//! # Safety
//! Every function here is `unsafe`: the caller (an FMI importer) passes a component
//! from `instantiate::<M>` with the same `M`, not yet freed, and arrays at least as long
//! as it says. FMU states need no such trust: an instance reads only those it handed out.

#![allow(non_upper_case_globals)]
// The safety contract, the same for every function, is stated once above.
#![allow(clippy::missing_safety_doc)]

use crate::definition::Definition;
use crate::ffi::*;
use crate::instance::{Instance, Outcome, Refusal, State};
use crate::log::Category;
use crate::states::Function;
use crate::{Model, Severity};
use std::any::Any;
use std::ffi::{c_char, CStr, CString};
use std::panic::{catch_unwind, AssertUnwindSafe};
use std::ptr;
use std::sync::Arc;

/// The model's definition, built on first use (`export_fmi2!` keeps it in a `Slot`).
pub type DefinitionFn<M> = fn() -> Result<Arc<Definition<M>>, String>;

fn panic_text(payload: &(dyn Any + Send)) -> String {
    payload
        .downcast_ref::<&str>()
        .map(|s| s.to_string())
        .or_else(|| payload.downcast_ref::<String>().cloned())
        .unwrap_or_else(|| "unknown panic".into())
}

/// Runs `f` on the instance behind `c` if the state table allows `function`,
/// containing panics and recording failures. The common path, an allowed call that
/// succeeds, is all that is inline: every macro step makes several of these calls.
unsafe fn call<M: Model>(
    c: fmi2Component,
    function: Function,
    f: impl FnOnce(&mut Instance<M>) -> Outcome,
) -> fmi2Status {
    // SAFETY: a non-null component is an instance of this model (the safety contract).
    let Some(instance) = (unsafe { (c as *mut Instance<M>).as_mut() }) else { return fmi2Error };
    if !function.allowed_in(instance.now.state) {
        return not_allowed(instance, function);
    }
    // A refusal is recorded inside: only the 4-byte status leaves catch_unwind (an
    // Outcome did, stored and reloaded wider, a stall per call), and a panic while
    // recording one is contained too.
    let called = catch_unwind(AssertUnwindSafe(|| match f(&mut *instance) {
        Ok(status) => status,
        Err(refusal) => failure(instance, function, Ok(refusal)),
    }));
    called.unwrap_or_else(|payload| failure(instance, function, Err(payload)))
}

#[cold]
#[inline(never)]
fn not_allowed<M: Model>(instance: &mut Instance<M>, function: Function) -> fmi2Status {
    let name = function.name();
    if instance.now.state == State::Fatal {
        instance.emit(Category::Fatal, format_args!("{name}: the instance is unusable after a fatal error; free it"));
        return fmi2Fatal;
    }
    let refusal = format!("illegal call sequence: not allowed in state {:?}", instance.now.state).into();
    failure(instance, function, Ok(refusal))
}

/// Records a refused call (its severity decides the status and the next state) or a
/// caught panic (the instance becomes unusable), and logs why.
#[cold]
#[inline(never)]
fn failure<M: Model>(
    instance: &mut Instance<M>,
    function: Function,
    failed: Result<Refusal, Box<dyn Any + Send>>,
) -> fmi2Status {
    let name = function.name();
    match failed {
        Ok(refusal) => {
            let (category, state, status) = match refusal.severity {
                Severity::Discard => (Category::Discard, instance.now.state, fmi2Discard),
                Severity::Error => (Category::Error, State::Error, fmi2Error),
                Severity::Fatal => (Category::Fatal, State::Fatal, fmi2Fatal),
            };
            instance.now.state = state;
            instance.emit(category, format_args!("{name}: {}", refusal.message));
            status
        }
        Err(payload) => {
            instance.now.state = State::Fatal;
            instance.emit(Category::Fatal, format_args!("{name}: internal error: {}", panic_text(&*payload)));
            fmi2Fatal
        }
    }
}

/// A C array as a slice; an empty one may be null.
unsafe fn slice<'a, T>(p: *const T, n: usize) -> Result<&'a [T], String> {
    match (n, p.is_null()) {
        (0, _) => Ok(&[]),
        (_, true) => Err(null_array(n)),
        // SAFETY: non-null and, by the safety contract, n elements long.
        _ => Ok(unsafe { std::slice::from_raw_parts(p, n) }),
    }
}

#[cold]
fn null_array(n: usize) -> String {
    format!("an array of {n} elements is a null pointer")
}

unsafe fn slice_mut<'a, T>(p: *mut T, n: usize) -> Result<&'a mut [T], String> {
    match (n, p.is_null()) {
        (0, _) => Ok(&mut []),
        (_, true) => Err(null_array(n)),
        // SAFETY: non-null and, by the safety contract, n writable elements long.
        _ => Ok(unsafe { std::slice::from_raw_parts_mut(p, n) }),
    }
}

/// A C string as UTF-8; `None` if null or not UTF-8.
unsafe fn text<'a>(s: fmi2String) -> Option<&'a str> {
    // SAFETY: the caller's string, under the same contract.
    unsafe { utf8(s) }.ok()
}

/// A C string as UTF-8, or why it is not one.
unsafe fn utf8<'a>(s: fmi2String) -> Result<&'a str, String> {
    if s.is_null() {
        return Err("a null pointer".into());
    }
    // SAFETY: a non-null fmi2String is NUL-terminated (the safety contract).
    let bytes = unsafe { CStr::from_ptr(s) };
    bytes.to_str().map_err(|e| format!("not UTF-8 (from byte {})", e.valid_up_to()))
}

/// Non-null out-pointer.
unsafe fn out<'a, T>(p: *mut T) -> Result<&'a mut T, String> {
    // SAFETY: a non-null out-pointer points to writable memory (the safety contract).
    unsafe { p.as_mut() }.ok_or_else(|| "the result pointer is null".to_string())
}

pub fn types_platform() -> *const c_char {
    c"default".as_ptr()
}

pub fn version() -> *const c_char {
    c"2.0".as_ptr()
}

/// A message to the importer before any instance exists.
unsafe fn early_log(functions: *const fmi2CallbackFunctions, name: fmi2String, message: &str) {
    // SAFETY: a non-null callback table is readable (the safety contract).
    let Some(f) = (unsafe { functions.as_ref() }) else { return };
    let Some(logger) = f.logger else { return };
    let text = CString::new(message.replace('\0', " ")).unwrap_or_default();
    let name = if name.is_null() { c"".as_ptr() } else { name };
    // SAFETY: the importer's logger with its environment, "%s" and one C string argument.
    unsafe {
        logger(f.componentEnvironment, name, fmi2Error, c"logStatusError".as_ptr(), c"%s".as_ptr(), text.as_ptr())
    };
}

#[allow(clippy::too_many_arguments)]
pub unsafe fn instantiate<M: Model>(
    definition: DefinitionFn<M>,
    name: fmi2String,
    fmu_type: fmi2Type,
    guid: fmi2String,
    _resource_location: fmi2String,
    functions: *const fmi2CallbackFunctions,
    _visible: fmi2Boolean,
    logging_on: fmi2Boolean,
) -> fmi2Component {
    let made = catch_unwind(|| -> Result<Box<Instance<M>>, String> {
        // SAFETY: name and guid are null or C strings (the safety contract).
        let (instance_name, given) = unsafe { (text(name), text(guid)) };
        let instance_name = instance_name.filter(|n| !n.is_empty()).ok_or("the instance name is missing")?;
        if fmu_type != fmi2CoSimulation {
            return Err(format!("{}: this FMU supports co-simulation only (fmuType {fmu_type})", M::NAME));
        }
        let definition = definition().map_err(|e| format!("{}: inconsistent variable table: {e}", M::NAME))?;
        let (given, own) = (given.unwrap_or(""), definition.guid().to_string());
        if given != own {
            return Err(format!(
                "GUID mismatch: the importer expects {given} but this binary of {} is {own}; \
                 the modelDescription.xml does not belong to this binary",
                M::NAME
            ));
        }
        // SAFETY: a non-null callback table is readable (the safety contract).
        let callbacks = unsafe { functions.as_ref() }.copied().ok_or("the callback functions are missing")?;
        let name = CString::new(instance_name).map_err(|e| e.to_string())?;
        Ok(Box::new(Instance::new(name, callbacks, logging_on != fmi2False, definition)))
    });
    let failure = match made {
        Ok(Ok(instance)) => return Box::into_raw(instance) as fmi2Component,
        Ok(Err(message)) => message,
        Err(payload) => format!("internal error: {}", panic_text(&*payload)),
    };
    // SAFETY: as above.
    unsafe { early_log(functions, name, &format!("fmi2Instantiate: {failure}")) };
    ptr::null_mut()
}

pub unsafe fn free_instance<M: Model>(c: fmi2Component) {
    if !c.is_null() {
        // SAFETY: the component came from `instantiate::<M>`'s Box and is freed once.
        let _ = catch_unwind(|| drop(unsafe { Box::from_raw(c as *mut Instance<M>) }));
    }
}

pub unsafe fn set_debug_logging<M: Model>(
    c: fmi2Component,
    on: fmi2Boolean,
    n: usize,
    categories: *const fmi2String,
) -> fmi2Status {
    // SAFETY: the safety contract covers c and the n category names.
    unsafe {
        call::<M>(c, Function::SetDebugLogging, |i| {
            let names = slice(categories, n)?
                .iter()
                .map(|&s| text(s).ok_or_else(|| "a category name is null or not UTF-8".to_string()))
                .collect::<Result<Vec<_>, _>>()?;
            i.set_debug_logging(on != fmi2False, &names)
        })
    }
}

pub unsafe fn setup_experiment<M: Model>(
    c: fmi2Component,
    _tolerance_defined: fmi2Boolean,
    _tolerance: fmi2Real,
    start: fmi2Real,
    stop_defined: fmi2Boolean,
    stop: fmi2Real,
) -> fmi2Status {
    let stop = (stop_defined != fmi2False).then_some(stop);
    // SAFETY: the safety contract covers c.
    unsafe { call::<M>(c, Function::SetupExperiment, |i| i.setup_experiment(start, stop)) }
}

pub unsafe fn enter_initialization_mode<M: Model>(c: fmi2Component) -> fmi2Status {
    // SAFETY: the safety contract covers c.
    unsafe { call::<M>(c, Function::EnterInitializationMode, |i| i.enter_initialization()) }
}

pub unsafe fn exit_initialization_mode<M: Model>(c: fmi2Component) -> fmi2Status {
    // SAFETY: the safety contract covers c.
    unsafe { call::<M>(c, Function::ExitInitializationMode, |i| i.exit_initialization()) }
}

pub unsafe fn terminate<M: Model>(c: fmi2Component) -> fmi2Status {
    // SAFETY: the safety contract covers c.
    unsafe { call::<M>(c, Function::Terminate, |i| i.terminate()) }
}

pub unsafe fn reset<M: Model>(c: fmi2Component) -> fmi2Status {
    // SAFETY: the safety contract covers c.
    unsafe { call::<M>(c, Function::Reset, |i| i.reset()) }
}

pub unsafe fn get_real<M: Model>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    n: usize,
    v: *mut fmi2Real,
) -> fmi2Status {
    // SAFETY: the safety contract covers c and both arrays of n elements.
    unsafe { call::<M>(c, Function::GetReal, |i| i.get_real(slice(vr, n)?, slice_mut(v, n)?)) }
}

pub unsafe fn get_integer<M: Model>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    n: usize,
    v: *mut fmi2Integer,
) -> fmi2Status {
    // SAFETY: the safety contract covers c and both arrays of n elements.
    unsafe { call::<M>(c, Function::GetInteger, |i| i.get_integer(slice(vr, n)?, slice_mut(v, n)?)) }
}

pub unsafe fn get_boolean<M: Model>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    n: usize,
    _v: *mut fmi2Boolean,
) -> fmi2Status {
    // SAFETY: the safety contract covers c and the n value references.
    unsafe { call::<M>(c, Function::GetBoolean, |i| i.no_variables_of("Boolean", slice(vr, n)?)) }
}

/// The texts written stay valid until the next fmi2GetString on this instance.
pub unsafe fn get_string<M: Model>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    n: usize,
    v: *mut fmi2String,
) -> fmi2Status {
    // SAFETY: the safety contract covers c and both arrays of n elements.
    unsafe { call::<M>(c, Function::GetString, |i| i.get_string(slice(vr, n)?, slice_mut(v, n)?)) }
}

pub unsafe fn set_real<M: Model>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    n: usize,
    v: *const fmi2Real,
) -> fmi2Status {
    // SAFETY: the safety contract covers c and both arrays of n elements.
    unsafe { call::<M>(c, Function::SetReal, |i| i.set_real(slice(vr, n)?, slice(v, n)?)) }
}

pub unsafe fn set_integer<M: Model>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    n: usize,
    v: *const fmi2Integer,
) -> fmi2Status {
    // SAFETY: the safety contract covers c and both arrays of n elements.
    unsafe { call::<M>(c, Function::SetInteger, |i| i.set_integer(slice(vr, n)?, slice(v, n)?)) }
}

pub unsafe fn set_boolean<M: Model>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    n: usize,
    _v: *const fmi2Boolean,
) -> fmi2Status {
    // SAFETY: the safety contract covers c and the n value references.
    unsafe { call::<M>(c, Function::SetBoolean, |i| i.no_variables_of("Boolean", slice(vr, n)?)) }
}

/// The texts are read during the call only: the setters copy them.
pub unsafe fn set_string<M: Model>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    n: usize,
    v: *const fmi2String,
) -> fmi2Status {
    // SAFETY: the safety contract covers c, both arrays of n elements and the texts (each
    // null or NUL-terminated).
    unsafe {
        call::<M>(c, Function::SetString, |i| {
            let texts: Vec<Result<&str, String>> = slice(v, n)?.iter().map(|&s| utf8(s)).collect();
            i.set_string(slice(vr, n)?, &texts)
        })
    }
}

pub unsafe fn get_fmu_state<M: Model>(c: fmi2Component, state: *mut fmi2FMUstate) -> fmi2Status {
    // SAFETY: the safety contract covers c and the state slot.
    unsafe {
        call::<M>(c, Function::GetFMUstate, |i| {
            let snapshot = i.now.clone();
            i.save(out(state)?, snapshot)?;
            Ok(fmi2OK)
        })
    }
}

pub unsafe fn set_fmu_state<M: Model>(c: fmi2Component, state: fmi2FMUstate) -> fmi2Status {
    // SAFETY: the safety contract covers c; the state is only read if this instance made it.
    unsafe {
        call::<M>(c, Function::SetFMUstate, |i| {
            i.now = i.saved(state)?.clone();
            Ok(fmi2OK)
        })
    }
}

pub unsafe fn free_fmu_state<M: Model>(c: fmi2Component, state: *mut fmi2FMUstate) -> fmi2Status {
    // SAFETY: the safety contract covers c and the state slot.
    unsafe {
        call::<M>(c, Function::FreeFMUstate, |i| {
            i.release(out(state)?)?;
            Ok(fmi2OK)
        })
    }
}

pub unsafe fn serialized_fmu_state_size<M: Model>(
    c: fmi2Component,
    state: fmi2FMUstate,
    size: *mut usize,
) -> fmi2Status {
    // SAFETY: the safety contract covers c and the size pointer.
    unsafe {
        call::<M>(c, Function::SerializedFMUstateSize, |i| {
            *out(size)? = i.serialize_state(i.saved(state)?)?.len();
            Ok(fmi2OK)
        })
    }
}

pub unsafe fn serialize_fmu_state<M: Model>(
    c: fmi2Component,
    state: fmi2FMUstate,
    bytes: *mut fmi2Byte,
    size: usize,
) -> fmi2Status {
    // SAFETY: the safety contract covers c and the buffer of size bytes.
    unsafe {
        call::<M>(c, Function::SerializeFMUstate, |i| {
            let data = i.serialize_state(i.saved(state)?)?;
            if data.len() != size {
                return Err(format!("the buffer holds {size} bytes, the state needs {}", data.len()).into());
            }
            slice_mut(bytes as *mut u8, size)?.copy_from_slice(&data);
            Ok(fmi2OK)
        })
    }
}

pub unsafe fn deserialize_fmu_state<M: Model>(
    c: fmi2Component,
    bytes: *const fmi2Byte,
    size: usize,
    state: *mut fmi2FMUstate,
) -> fmi2Status {
    // SAFETY: the safety contract covers c, the buffer of size bytes and the state slot.
    unsafe {
        call::<M>(c, Function::DeSerializeFMUstate, |i| {
            let snapshot = i.deserialize_state(slice(bytes as *const u8, size)?)?;
            i.save(out(state)?, snapshot)?;
            Ok(fmi2OK)
        })
    }
}

/// A function the model description says the FMU does not provide.
unsafe fn not_provided<M: Model>(c: fmi2Component, function: Function, flag: &'static str) -> fmi2Status {
    // SAFETY: the safety contract covers c.
    unsafe { call::<M>(c, function, |_| Err(format!("not provided ({flag})").into())) }
}

pub unsafe fn get_directional_derivative<M: Model>(c: fmi2Component) -> fmi2Status {
    // SAFETY: the safety contract covers c.
    unsafe { not_provided::<M>(c, Function::GetDirectionalDerivative, "providesDirectionalDerivative = false") }
}

pub unsafe fn set_real_input_derivatives<M: Model>(c: fmi2Component) -> fmi2Status {
    // SAFETY: the safety contract covers c.
    unsafe { not_provided::<M>(c, Function::SetRealInputDerivatives, "canInterpolateInputs = false") }
}

pub unsafe fn get_real_output_derivatives<M: Model>(c: fmi2Component) -> fmi2Status {
    // SAFETY: the safety contract covers c.
    unsafe { not_provided::<M>(c, Function::GetRealOutputDerivatives, "maxOutputDerivativeOrder = 0") }
}

pub unsafe fn do_step<M: Model>(c: fmi2Component, t: fmi2Real, h: fmi2Real, _no_prior: fmi2Boolean) -> fmi2Status {
    // SAFETY: the safety contract covers c.
    unsafe { call::<M>(c, Function::DoStep, |i| i.do_step(t, h)) }
}

pub unsafe fn cancel_step<M: Model>(c: fmi2Component) -> fmi2Status {
    // the state table allows it in no state this layer reaches: no step is ever pending
    // SAFETY: the safety contract covers c.
    unsafe { call::<M>(c, Function::CancelStep, |_| Ok(fmi2OK)) }
}

/// Status queries: only the last successful time and the terminate flag are meaningful
/// for a synchronous FMU; other kinds are discarded with a log message.
/// `write` gets the instance's time and says whether it answered.
pub unsafe fn get_status<M: Model>(
    c: fmi2Component,
    function: Function,
    kind: fmi2StatusKind,
    write: impl FnOnce(f64) -> bool,
) -> fmi2Status {
    // SAFETY: the safety contract covers c.
    unsafe {
        call::<M>(c, function, |i| {
            Ok(if write(i.time()) {
                fmi2OK
            } else {
                i.discard(format_args!(
                    "{}: status kind {kind} is not available (no asynchronous steps)",
                    function.name()
                ))
            })
        })
    }
}

pub unsafe fn get_real_status<M: Model>(c: fmi2Component, kind: fmi2StatusKind, value: *mut fmi2Real) -> fmi2Status {
    // SAFETY: the safety contract covers c and the value pointer.
    unsafe {
        get_status::<M>(c, Function::GetRealStatus, kind, |time| match (kind, value.as_mut()) {
            (fmi2LastSuccessfulTime, Some(v)) => {
                *v = time;
                true
            }
            _ => false,
        })
    }
}

pub unsafe fn get_boolean_status<M: Model>(
    c: fmi2Component,
    kind: fmi2StatusKind,
    value: *mut fmi2Boolean,
) -> fmi2Status {
    // SAFETY: the safety contract covers c and the value pointer.
    unsafe {
        get_status::<M>(c, Function::GetBooleanStatus, kind, |_| match (kind, value.as_mut()) {
            (fmi2Terminated, Some(v)) => {
                *v = fmi2False; // the FMU never asks to end the simulation
                true
            }
            _ => false,
        })
    }
}
