//! The FMI 2.0 functions, generic over the model. Each turns raw pointers into checked
//! Rust values and runs inside `catch_unwind`: a panic becomes fmi2Fatal and leaves the
//! instance unusable; an error is logged, returns fmi2Error and puts the instance in the
//! Error state, as FMI 2.0 section 2.1.3 prescribes.
//!
//! # Safety
//! Every function here is `unsafe`: the caller (an FMI importer) passes a component
//! from `instantiate::<M>` with the same `M`, and arrays at least as long as it says.

#![allow(non_upper_case_globals)]
// The safety contract, the same for every function, is stated once above.
#![allow(clippy::missing_safety_doc)]

use crate::ffi::*;
use crate::instance::{Category, Instance, Outcome, Snapshot, State};
use crate::{variables, Model};
use std::any::Any;
use std::ffi::{c_char, CStr, CString};
use std::panic::{catch_unwind, AssertUnwindSafe};
use std::ptr;

fn panic_text(payload: &(dyn Any + Send)) -> String {
    payload
        .downcast_ref::<&str>()
        .map(|s| s.to_string())
        .or_else(|| payload.downcast_ref::<String>().cloned())
        .unwrap_or_else(|| "unknown panic".into())
}

/// Runs `f` on the instance behind `c`, containing panics and recording errors.
unsafe fn call<M: Model>(c: fmi2Component, function: &str, f: impl FnOnce(&mut Instance<M>) -> Outcome) -> fmi2Status {
    if c.is_null() {
        return fmi2Error;
    }
    let instance = &mut *(c as *mut Instance<M>);
    if instance.now.state == State::Fatal {
        instance
            .emit(Category::Fatal, &format!("{function}: the instance is unusable after an internal error; free it"));
        return fmi2Fatal;
    }
    match catch_unwind(AssertUnwindSafe(|| f(&mut *instance))) {
        Ok(Ok(status)) => status,
        Ok(Err(message)) => {
            instance.now.state = State::Error;
            instance.emit(Category::Error, &format!("{function}: {message}"));
            fmi2Error
        }
        Err(payload) => {
            instance.now.state = State::Fatal;
            instance.emit(Category::Fatal, &format!("{function}: internal error: {}", panic_text(&*payload)));
            fmi2Fatal
        }
    }
}

/// A C array as a slice; an empty one may be null.
unsafe fn slice<'a, T>(p: *const T, n: usize) -> Result<&'a [T], String> {
    match (n, p.is_null()) {
        (0, _) => Ok(&[]),
        (_, true) => Err(format!("an array of {n} elements is a null pointer")),
        _ => Ok(std::slice::from_raw_parts(p, n)),
    }
}

unsafe fn slice_mut<'a, T>(p: *mut T, n: usize) -> Result<&'a mut [T], String> {
    match (n, p.is_null()) {
        (0, _) => Ok(&mut []),
        (_, true) => Err(format!("an array of {n} elements is a null pointer")),
        _ => Ok(std::slice::from_raw_parts_mut(p, n)),
    }
}

unsafe fn text<'a>(s: fmi2String) -> Option<&'a str> {
    (!s.is_null()).then(|| CStr::from_ptr(s).to_str().ok()).flatten()
}

/// Non-null out-pointer.
unsafe fn out<'a, T>(p: *mut T) -> Result<&'a mut T, String> {
    p.as_mut().ok_or_else(|| "the result pointer is null".to_string())
}

pub fn types_platform() -> *const c_char {
    c"default".as_ptr()
}

pub fn version() -> *const c_char {
    c"2.0".as_ptr()
}

/// A message to the importer before any instance exists.
unsafe fn early_log(functions: *const fmi2CallbackFunctions, name: fmi2String, message: &str) {
    let Some(f) = functions.as_ref() else { return };
    let Some(logger) = f.logger else { return };
    let text = CString::new(message.replace('\0', " ")).unwrap_or_default();
    let name = if name.is_null() { c"".as_ptr() } else { name };
    logger(f.componentEnvironment, name, fmi2Error, c"logStatusError".as_ptr(), c"%s".as_ptr(), text.as_ptr());
}

pub unsafe fn instantiate<M: Model>(
    name: fmi2String,
    fmu_type: fmi2Type,
    guid: fmi2String,
    _resource_location: fmi2String,
    functions: *const fmi2CallbackFunctions,
    _visible: fmi2Boolean,
    logging_on: fmi2Boolean,
) -> fmi2Component {
    let made = catch_unwind(|| -> Result<Box<Instance<M>>, String> {
        let instance_name = text(name).filter(|n| !n.is_empty()).ok_or("the instance name is missing")?;
        if fmu_type != fmi2CoSimulation {
            return Err(format!("{}: this FMU supports co-simulation only (fmuType {fmu_type})", M::NAME));
        }
        let own = variables::model_description::<M>()?.guid;
        let given = text(guid).unwrap_or("");
        if given != own {
            return Err(format!(
                "GUID mismatch: the importer expects {given} but this binary of {} is {own}; \
                 the modelDescription.xml does not belong to this binary",
                M::NAME
            ));
        }
        let callbacks = functions.as_ref().copied().ok_or("the callback functions are missing")?;
        let name = CString::new(instance_name).map_err(|e| e.to_string())?;
        Ok(Box::new(Instance::new(name, callbacks, logging_on != fmi2False, own)))
    });
    match made {
        Ok(Ok(instance)) => Box::into_raw(instance) as fmi2Component,
        Ok(Err(message)) => {
            early_log(functions, name, &format!("fmi2Instantiate: {message}"));
            ptr::null_mut()
        }
        Err(payload) => {
            early_log(functions, name, &format!("fmi2Instantiate: internal error: {}", panic_text(&*payload)));
            ptr::null_mut()
        }
    }
}

pub unsafe fn free_instance<M: Model>(c: fmi2Component) {
    if !c.is_null() {
        let _ = catch_unwind(|| drop(Box::from_raw(c as *mut Instance<M>)));
    }
}

pub unsafe fn set_debug_logging<M: Model>(
    c: fmi2Component,
    on: fmi2Boolean,
    n: usize,
    categories: *const fmi2String,
) -> fmi2Status {
    call::<M>(c, "fmi2SetDebugLogging", |i| {
        let names = slice(categories, n)?
            .iter()
            .map(|&s| text(s).ok_or_else(|| "a category name is null or not UTF-8".to_string()))
            .collect::<Result<Vec<_>, _>>()?;
        i.set_debug_logging(on != fmi2False, &names)
    })
}

pub unsafe fn setup_experiment<M: Model>(
    c: fmi2Component,
    _tolerance_defined: fmi2Boolean,
    _tolerance: fmi2Real,
    start: fmi2Real,
    stop_defined: fmi2Boolean,
    stop: fmi2Real,
) -> fmi2Status {
    call::<M>(c, "fmi2SetupExperiment", |i| i.setup_experiment(start, (stop_defined != fmi2False).then_some(stop)))
}

pub unsafe fn enter_initialization_mode<M: Model>(c: fmi2Component) -> fmi2Status {
    call::<M>(c, "fmi2EnterInitializationMode", |i| i.enter_initialization())
}

pub unsafe fn exit_initialization_mode<M: Model>(c: fmi2Component) -> fmi2Status {
    call::<M>(c, "fmi2ExitInitializationMode", |i| i.exit_initialization())
}

pub unsafe fn terminate<M: Model>(c: fmi2Component) -> fmi2Status {
    call::<M>(c, "fmi2Terminate", |i| i.terminate())
}

pub unsafe fn reset<M: Model>(c: fmi2Component) -> fmi2Status {
    call::<M>(c, "fmi2Reset", |i| i.reset())
}

pub unsafe fn get_real<M: Model>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    n: usize,
    v: *mut fmi2Real,
) -> fmi2Status {
    call::<M>(c, "fmi2GetReal", |i| i.get_real(slice(vr, n)?, slice_mut(v, n)?))
}

pub unsafe fn get_integer<M: Model>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    n: usize,
    v: *mut fmi2Integer,
) -> fmi2Status {
    call::<M>(c, "fmi2GetInteger", |i| i.get_integer(slice(vr, n)?, slice_mut(v, n)?))
}

pub unsafe fn get_boolean<M: Model>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    n: usize,
    _v: *mut fmi2Boolean,
) -> fmi2Status {
    call::<M>(c, "fmi2GetBoolean", |i| i.no_variables_of("Boolean", slice(vr, n)?, true))
}

pub unsafe fn get_string<M: Model>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    n: usize,
    _v: *mut fmi2String,
) -> fmi2Status {
    call::<M>(c, "fmi2GetString", |i| i.no_variables_of("String", slice(vr, n)?, true))
}

pub unsafe fn set_real<M: Model>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    n: usize,
    v: *const fmi2Real,
) -> fmi2Status {
    call::<M>(c, "fmi2SetReal", |i| i.set_real(slice(vr, n)?, slice(v, n)?))
}

pub unsafe fn set_integer<M: Model>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    n: usize,
    v: *const fmi2Integer,
) -> fmi2Status {
    call::<M>(c, "fmi2SetInteger", |i| i.set_integer(slice(vr, n)?, slice(v, n)?))
}

pub unsafe fn set_boolean<M: Model>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    n: usize,
    _v: *const fmi2Boolean,
) -> fmi2Status {
    call::<M>(c, "fmi2SetBoolean", |i| i.no_variables_of("Boolean", slice(vr, n)?, false))
}

pub unsafe fn set_string<M: Model>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    n: usize,
    _v: *const fmi2String,
) -> fmi2Status {
    call::<M>(c, "fmi2SetString", |i| i.no_variables_of("String", slice(vr, n)?, false))
}

/// Puts a snapshot into the importer's slot: a state it passes back is overwritten in
/// place (FMI 2.0 section 2.1.8), a null one gets a new allocation.
unsafe fn store<M: Model>(slot: &mut fmi2FMUstate, snapshot: Snapshot<M>) {
    match (*slot as *mut Snapshot<M>).as_mut() {
        Some(existing) => *existing = snapshot,
        None => *slot = Box::into_raw(Box::new(snapshot)) as fmi2FMUstate,
    }
}

pub unsafe fn get_fmu_state<M: Model>(c: fmi2Component, state: *mut fmi2FMUstate) -> fmi2Status {
    call::<M>(c, "fmi2GetFMUstate", |i| {
        i.require_any_but_fatal()?;
        store(out(state)?, i.now.clone());
        Ok(fmi2OK)
    })
}

pub unsafe fn set_fmu_state<M: Model>(c: fmi2Component, state: fmi2FMUstate) -> fmi2Status {
    call::<M>(c, "fmi2SetFMUstate", |i| {
        i.require_any_but_fatal()?;
        let saved = (state as *const Snapshot<M>).as_ref().ok_or("the FMU state is null")?;
        i.now = saved.clone();
        Ok(fmi2OK)
    })
}

pub unsafe fn free_fmu_state<M: Model>(c: fmi2Component, state: *mut fmi2FMUstate) -> fmi2Status {
    call::<M>(c, "fmi2FreeFMUstate", |_| {
        let slot = out(state)?;
        if !slot.is_null() {
            drop(Box::from_raw(*slot as *mut Snapshot<M>));
            *slot = ptr::null_mut();
        }
        Ok(fmi2OK)
    })
}

pub unsafe fn serialized_fmu_state_size<M: Model>(
    c: fmi2Component,
    state: fmi2FMUstate,
    size: *mut usize,
) -> fmi2Status {
    call::<M>(c, "fmi2SerializedFMUstateSize", |i| {
        let saved = (state as *const Snapshot<M>).as_ref().ok_or("the FMU state is null")?;
        *out(size)? = i.serialize_state(saved)?.len();
        Ok(fmi2OK)
    })
}

pub unsafe fn serialize_fmu_state<M: Model>(
    c: fmi2Component,
    state: fmi2FMUstate,
    bytes: *mut fmi2Byte,
    size: usize,
) -> fmi2Status {
    call::<M>(c, "fmi2SerializeFMUstate", |i| {
        let saved = (state as *const Snapshot<M>).as_ref().ok_or("the FMU state is null")?;
        let data = i.serialize_state(saved)?;
        if data.len() != size {
            return Err(format!("the buffer holds {size} bytes, the state needs {}", data.len()));
        }
        slice_mut(bytes as *mut u8, size)?.copy_from_slice(&data);
        Ok(fmi2OK)
    })
}

pub unsafe fn deserialize_fmu_state<M: Model>(
    c: fmi2Component,
    bytes: *const fmi2Byte,
    size: usize,
    state: *mut fmi2FMUstate,
) -> fmi2Status {
    call::<M>(c, "fmi2DeSerializeFMUstate", |i| {
        let snapshot = i.deserialize_state(slice(bytes as *const u8, size)?)?;
        store(out(state)?, snapshot);
        Ok(fmi2OK)
    })
}

pub unsafe fn get_directional_derivative<M: Model>(c: fmi2Component) -> fmi2Status {
    call::<M>(c, "fmi2GetDirectionalDerivative", |_| Err("not provided (providesDirectionalDerivative = false)".into()))
}

pub unsafe fn set_real_input_derivatives<M: Model>(c: fmi2Component) -> fmi2Status {
    call::<M>(c, "fmi2SetRealInputDerivatives", |_| Err("not provided (canInterpolateInputs = false)".into()))
}

pub unsafe fn get_real_output_derivatives<M: Model>(c: fmi2Component) -> fmi2Status {
    call::<M>(c, "fmi2GetRealOutputDerivatives", |_| Err("not provided (maxOutputDerivativeOrder = 0)".into()))
}

pub unsafe fn do_step<M: Model>(c: fmi2Component, t: fmi2Real, h: fmi2Real, _no_prior: fmi2Boolean) -> fmi2Status {
    call::<M>(c, "fmi2DoStep", |i| i.do_step(t, h))
}

pub unsafe fn cancel_step<M: Model>(c: fmi2Component) -> fmi2Status {
    call::<M>(c, "fmi2CancelStep", |i| {
        Err(format!("illegal call sequence: no asynchronous step is running (state {:?})", i.now.state))
    })
}

/// Status queries: only the last successful time and the terminate flag are meaningful
/// for a synchronous FMU; other kinds are discarded with a log message.
/// `write` gets the instance's time and says whether it answered.
pub unsafe fn get_status<M: Model>(
    c: fmi2Component,
    function: &str,
    kind: fmi2StatusKind,
    write: impl FnOnce(f64) -> bool,
) -> fmi2Status {
    call::<M>(c, function, |i| {
        i.require(&[State::StepComplete, State::Terminated, State::Error])?;
        Ok(if write(i.time()) {
            fmi2OK
        } else {
            i.discard(&format!("{function}: status kind {kind} is not available (no asynchronous steps)"))
        })
    })
}

pub unsafe fn get_real_status<M: Model>(c: fmi2Component, kind: fmi2StatusKind, value: *mut fmi2Real) -> fmi2Status {
    get_status::<M>(c, "fmi2GetRealStatus", kind, |time| match (kind, value.as_mut()) {
        (fmi2LastSuccessfulTime, Some(v)) => {
            *v = time;
            true
        }
        _ => false,
    })
}

pub unsafe fn get_boolean_status<M: Model>(
    c: fmi2Component,
    kind: fmi2StatusKind,
    value: *mut fmi2Boolean,
) -> fmi2Status {
    get_status::<M>(c, "fmi2GetBooleanStatus", kind, |_| match (kind, value.as_mut()) {
        (fmi2Terminated, Some(v)) => {
            *v = fmi2False; // the FMU never asks to end the simulation
            true
        }
        _ => false,
    })
}
