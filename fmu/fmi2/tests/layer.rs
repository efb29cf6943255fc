//! The generic layer on a toy model, through its C entry points: GUID check, state
//! machine, panic containment, logging categories with the importer's environment,
//! FMU state serialization, and the description derived from the table.

use fmi2_export::ffi::*;
use fmi2_export::{self as api, About, Definition, Experiment, Log, Model, Outcome, Phase, UnitSpec, Variable};
use serde::{Deserialize, Serialize};
use std::ffi::{c_char, c_int, c_void, CStr, CString};
use std::ptr;

/// y = gain * u + offset; `steps` counts steps; `energy` sums y^2 h over the steps (a
/// state output, set by the step); u = 13 makes a step panic. `label` (fixed) and `note`
/// (tunable) are texts, "bad" refused; `offset` is tunable; `tunings` counts the calls of
/// `tuned`, which logs the names it hears.
#[derive(Clone, Default, Serialize, Deserialize)]
struct Toy {
    gain: f64,
    mode: i32,
    u: f64,
    y: f64,
    steps: i32,
    energy: f64,
    label: String,
    note: String,
    offset: f64,
    tunings: i32,
}

fn text(field: fn(&mut Toy) -> &mut String) -> impl Fn(&mut Toy, &str) -> Result<(), String> {
    move |m, text| match text {
        "bad" => Err("'bad' is refused".into()),
        _ => {
            *field(m) = text.to_string();
            Ok(())
        }
    }
}

impl Model for Toy {
    type Error = String;
    const NAME: &'static str = "Toy";
    const DESCRIPTION: &'static str = "a test model";
    const DEFAULT_EXPERIMENT: Experiment = Experiment { start_time: 0.0, stop_time: 1.0, step_size: 0.1 };
    const UNITS: &'static [UnitSpec] = &[
        UnitSpec { name: "1", m: 0, s: 0, rad: 0, display: None },
        UnitSpec { name: "m", m: 1, s: 0, rad: 0, display: None },
    ];
    const EVENTS: &'static str = "Log events: initialization";
    const ABOUT: About =
        About { author: "tests", version: "0", copyright: "none", license: "none", generation_tool: "layer tests" };

    fn variables() -> Vec<Variable<Self>> {
        type V = Variable<Toy>;
        vec![
            V::parameter("gain", "gain").real("1", |m: &Toy| m.gain, |m, v| m.gain = v),
            V::parameter("mode", "0 or 1")
                .integer(
                    |m: &Toy| m.mode,
                    |m, v| {
                        if !(0..=1).contains(&v) {
                            return Err(format!("mode {v} is not 0 or 1"));
                        }
                        m.mode = v;
                        Ok(())
                    },
                )
                .range(0, 1),
            V::input("u", "input").real("m", |m: &Toy| m.u, |m, v| m.u = v),
            V::output("y", "gain * u").real_output("m", |m: &Toy| m.y).feedthrough(),
            V::output("steps", "steps taken").integer_output(|m: &Toy| m.steps).discrete(),
            V::output("energy", "sum of y^2 h").real_output("m", |m: &Toy| m.energy),
            V::parameter("label", "a fixed text").text(|m: &Toy| m.label.clone(), text(|m| &mut m.label)),
            V::parameter("note", "a tunable text").text(|m: &Toy| m.note.clone(), text(|m| &mut m.note)).tunable(),
            V::parameter("offset", "added to y").real("m", |m: &Toy| m.offset, |m, v| m.offset = v).tunable(),
            V::output("tunings", "calls of tuned").integer_output(|m: &Toy| m.tunings),
        ]
    }
    fn exit_initialization(&mut self, _start: f64, log: &mut Log) -> Outcome<String> {
        log.event(format_args!("toy initialized"));
        Ok(())
    }
    fn calculate(&mut self, _time: f64, _phase: Phase, _log: &mut Log) -> Outcome<String> {
        self.y = self.gain * self.u + self.offset;
        Ok(())
    }
    fn tuned(&mut self, time: f64, changed: &[&'static str], log: &mut Log) -> Outcome<String> {
        self.tunings += 1;
        log.event(format_args!("tuned {changed:?} at {time}"));
        Ok(())
    }
    fn do_step(&mut self, _time: f64, h: f64, log: &mut Log) -> Outcome<String> {
        assert!(self.u != 13.0, "unlucky input");
        if self.u < 0.0 {
            log.warning(format_args!("negative input"));
        }
        if self.u == 7.0 {
            return Err(api::Failure { severity: api::Severity::Discard, error: "seven: step discarded".into() });
        }
        self.steps += 1;
        self.energy += self.y * self.y * h;
        Ok(())
    }
}

/// What the logger saw: (instance name, status, category, message).
#[derive(Default)]
struct Recorder {
    messages: Vec<(String, c_int, String, String)>,
}

impl Recorder {
    fn contains(&self, status: c_int, category: &str, fragment: &str) -> bool {
        self.messages.iter().any(|(_, s, c, m)| *s == status && c == category && m.contains(fragment))
    }
}

/// Receives the layer's ("%s", message) calls. Declared without the C variadic tail
/// (stable Rust cannot define one); on x86-64 System V the call through the variadic
/// pointer type passes the same registers.
unsafe extern "C" fn record(
    env: *mut c_void,
    name: fmi2String,
    status: c_int,
    category: fmi2String,
    format: fmi2String,
    message: fmi2String,
) {
    assert_eq!(CStr::from_ptr(format).to_str().unwrap(), "%s");
    let text = |p: fmi2String| CStr::from_ptr(p).to_string_lossy().into_owned();
    (*(env as *mut Recorder)).messages.push((text(name), status, text(category), text(message)));
}

fn callbacks(recorder: &mut Recorder) -> fmi2CallbackFunctions {
    type Fixed = unsafe extern "C" fn(*mut c_void, fmi2String, c_int, fmi2String, fmi2String, fmi2String);
    type Variadic = unsafe extern "C" fn(*mut c_void, fmi2String, c_int, fmi2String, fmi2String, ...);
    fmi2CallbackFunctions {
        logger: Some(unsafe { std::mem::transmute::<Fixed, Variadic>(record) }),
        allocateMemory: None,
        freeMemory: None,
        stepFinished: None,
        componentEnvironment: recorder as *mut Recorder as *mut c_void,
    }
}

static DEFINITION: api::Slot<Toy> = api::Slot::new();

fn definition() -> Result<std::sync::Arc<Definition<Toy>>, String> {
    DEFINITION.get()
}

fn guid() -> CString {
    CString::new(definition().unwrap().guid()).unwrap()
}

unsafe fn instance(cb: &fmi2CallbackFunctions, logging_on: bool) -> fmi2Component {
    let c = api::instantiate::<Toy>(
        definition,
        c"toy".as_ptr(),
        fmi2CoSimulation,
        guid().as_ptr(),
        ptr::null(),
        cb,
        0,
        logging_on as c_int,
    );
    assert!(!c.is_null());
    c
}

unsafe fn set_real(c: fmi2Component, vr: u32, v: f64) -> fmi2Status {
    api::set_real::<Toy>(c, &vr, 1, &v)
}

unsafe fn get_real(c: fmi2Component, vr: u32) -> (fmi2Status, f64) {
    let mut v = f64::NAN;
    (api::get_real::<Toy>(c, &vr, 1, &mut v), v)
}

/// Gain 2, input 3, initialized at t = 0 for a run to 1.
unsafe fn initialize(c: fmi2Component) {
    assert_eq!(api::setup_experiment::<Toy>(c, 0, 0.0, 0.0, 1, 1.0), fmi2OK);
    assert_eq!(set_real(c, 0, 2.0), fmi2OK);
    assert_eq!(api::enter_initialization_mode::<Toy>(c), fmi2OK);
    assert_eq!(set_real(c, 2, 3.0), fmi2OK);
    assert_eq!(api::exit_initialization_mode::<Toy>(c), fmi2OK);
}

unsafe fn initialized(cb: &fmi2CallbackFunctions, logging_on: bool) -> fmi2Component {
    let c = instance(cb, logging_on);
    initialize(c);
    c
}

#[test]
fn a_wrong_guid_gets_no_instance_and_a_message() {
    let mut rec = Recorder::default();
    let cb = callbacks(&mut rec);
    let c = unsafe {
        api::instantiate::<Toy>(
            definition,
            c"toy".as_ptr(),
            fmi2CoSimulation,
            c"{nope}".as_ptr(),
            ptr::null(),
            &cb,
            0,
            0,
        )
    };
    assert!(c.is_null());
    assert!(rec.contains(fmi2Error, "logStatusError", "GUID mismatch"), "{:?}", rec.messages);
    let c = unsafe { api::instantiate::<Toy>(definition, c"toy".as_ptr(), 0, guid().as_ptr(), ptr::null(), &cb, 0, 0) };
    assert!(c.is_null(), "model exchange is refused");
}

#[test]
fn outputs_follow_inputs_and_steps_count() {
    let mut rec = Recorder::default();
    let cb = callbacks(&mut rec);
    unsafe {
        let c = initialized(&cb, false);
        assert_eq!(get_real(c, 3), (fmi2OK, 6.0));
        assert_eq!(set_real(c, 2, -1.0), fmi2OK);
        assert_eq!(get_real(c, 3), (fmi2OK, -2.0));
        assert_eq!(api::do_step::<Toy>(c, 0.0, 0.1, 1), fmi2Warning, "a model warning makes the call a warning");
        assert!(rec.contains(fmi2Warning, "logStatusWarning", "negative input"));
        let mut steps = 0;
        assert_eq!(api::get_integer::<Toy>(c, &4, 1, &mut steps), fmi2OK);
        assert_eq!(steps, 1);
        let mut t = 0.0;
        assert_eq!(api::get_real_status::<Toy>(c, fmi2LastSuccessfulTime, &mut t), fmi2OK);
        assert_eq!(t, 0.1);
        api::free_instance::<Toy>(c);
    }
    assert!(rec.messages.iter().all(|(name, ..)| name == "toy"));
}

#[test]
fn calls_out_of_sequence_and_bad_references_are_errors() {
    let mut rec = Recorder::default();
    let cb = callbacks(&mut rec);
    unsafe {
        let c = instance(&cb, false);
        assert_eq!(api::do_step::<Toy>(c, 0.0, 0.1, 1), fmi2Error);
        assert!(rec.contains(
            fmi2Error,
            "logStatusError",
            "fmi2DoStep: illegal call sequence: not allowed in state Instantiated"
        ));
        assert_eq!(api::do_step::<Toy>(c, 0.0, 0.1, 1), fmi2Error, "the Error state allows no step");
        assert_eq!(api::reset::<Toy>(c), fmi2OK, "reset leaves the Error state");
        assert_eq!(api::set_integer::<Toy>(c, &1, 1, &7), fmi2Error);
        assert!(rec.contains(fmi2Error, "logStatusError", "'mode': mode 7 is not 0 or 1"));
        api::reset::<Toy>(c);
        assert_eq!(set_real(c, 1, 1.0), fmi2Error);
        assert!(rec.contains(fmi2Error, "logStatusError", "value reference 1 is Integer 'mode', not a Real variable"));
        api::reset::<Toy>(c);
        assert_eq!(set_real(c, 99, 1.0), fmi2Error);
        assert!(rec.contains(fmi2Error, "logStatusError", "no variable has value reference 99"));
        api::reset::<Toy>(c);
        assert_eq!(
            api::get_boolean::<Toy>(c, ptr::null(), 0, ptr::null_mut()),
            fmi2Error,
            "no reads before initialization"
        );
        api::reset::<Toy>(c);
        assert_eq!(api::set_boolean::<Toy>(c, ptr::null(), 0, ptr::null()), fmi2OK, "an empty set is fine");
        assert_eq!(api::set_real::<Toy>(c, ptr::null(), 2, ptr::null()), fmi2Error);
        assert!(rec.contains(fmi2Error, "logStatusError", "an array of 2 elements is a null pointer"));
        api::free_instance::<Toy>(c);
        assert_eq!(api::do_step::<Toy>(ptr::null_mut(), 0.0, 0.1, 1), fmi2Error, "a null instance is refused");
    }
}

#[test]
fn a_panic_becomes_fatal_and_never_unwinds_into_the_caller() {
    let mut rec = Recorder::default();
    let cb = callbacks(&mut rec);
    unsafe {
        let c = initialized(&cb, false);
        assert_eq!(set_real(c, 2, 13.0), fmi2OK);
        assert_eq!(api::do_step::<Toy>(c, 0.0, 0.1, 1), fmi2Fatal);
        assert!(
            rec.contains(fmi2Fatal, "logStatusFatal", "fmi2DoStep: internal error: unlucky input"),
            "{:?}",
            rec.messages
        );
        assert_eq!(get_real(c, 3).0, fmi2Fatal, "the instance is unusable");
        assert_eq!(api::reset::<Toy>(c), fmi2Fatal);
        api::free_instance::<Toy>(c);
    }
}

#[test]
fn logging_honours_categories_but_always_reports_errors() {
    let mut rec = Recorder::default();
    let cb = callbacks(&mut rec);
    unsafe {
        let c = initialized(&cb, false);
        assert!(!rec.contains(fmi2OK, "logEvents", "toy initialized"), "events are off without loggingOn");
        api::free_instance::<Toy>(c);
        let c = instance(&cb, false);
        let names = [c"logEvents".as_ptr()];
        assert_eq!(api::set_debug_logging::<Toy>(c, 1, 1, names.as_ptr()), fmi2OK);
        api::enter_initialization_mode::<Toy>(c);
        api::exit_initialization_mode::<Toy>(c);
        assert!(rec.contains(fmi2OK, "logEvents", "toy initialized"));
        assert_eq!(api::set_debug_logging::<Toy>(c, 0, 0, ptr::null()), fmi2OK, "everything off");
        assert_eq!(api::do_step::<Toy>(c, 0.5, 0.1, 1), fmi2Error);
        assert!(rec.contains(fmi2Error, "logStatusError", "communication point 0.5 is not the instance's time 0"));
        api::free_instance::<Toy>(c);
        let c = instance(&cb, false);
        let bad = [c"logEverything".as_ptr()];
        assert_eq!(api::set_debug_logging::<Toy>(c, 1, 1, bad.as_ptr()), fmi2Error);
        assert!(rec.contains(fmi2Error, "logStatusError", "unknown log category 'logEverything'"));
        api::free_instance::<Toy>(c);
    }
}

#[test]
fn fmu_state_round_trips_through_bytes() {
    let mut rec = Recorder::default();
    let cb = callbacks(&mut rec);
    unsafe {
        let c = initialized(&cb, false);
        api::do_step::<Toy>(c, 0.0, 0.1, 1);
        let mut state: fmi2FMUstate = ptr::null_mut();
        assert_eq!(api::get_fmu_state::<Toy>(c, &mut state), fmi2OK);
        let mut size = 0;
        assert_eq!(api::serialized_fmu_state_size::<Toy>(c, state, &mut size), fmi2OK);
        let mut bytes = vec![0 as c_char; size];
        assert_eq!(api::serialize_fmu_state::<Toy>(c, state, bytes.as_mut_ptr(), size), fmi2OK);
        api::do_step::<Toy>(c, 0.1, 0.1, 1);
        set_real(c, 2, 5.0);
        let mut restored: fmi2FMUstate = ptr::null_mut();
        assert_eq!(api::deserialize_fmu_state::<Toy>(c, bytes.as_ptr(), size, &mut restored), fmi2OK);
        assert_eq!(api::set_fmu_state::<Toy>(c, restored), fmi2OK);
        assert_eq!(get_real(c, 3), (fmi2OK, 6.0), "input and output as saved");
        let mut t = 0.0;
        api::get_real_status::<Toy>(c, fmi2LastSuccessfulTime, &mut t);
        assert_eq!(t, 0.1, "time as saved");
        assert_eq!(api::do_step::<Toy>(c, 0.1, 0.1, 1), fmi2OK);
        bytes[3] ^= 1;
        assert_eq!(api::deserialize_fmu_state::<Toy>(c, bytes.as_ptr(), size, &mut restored), fmi2Error);
        assert!(rec.contains(fmi2Error, "logStatusError", "does not belong to this FMU"));
        api::free_fmu_state::<Toy>(c, &mut state);
        api::free_fmu_state::<Toy>(c, &mut restored);
        assert!(state.is_null() && restored.is_null());
        api::free_instance::<Toy>(c);
    }
}

#[test]
fn the_description_comes_from_the_table() {
    let definition = definition().unwrap();
    let xml = definition.xml();
    assert!(xml.contains(r#"<ScalarVariable name="mode" valueReference="1" description="0 or 1" causality="parameter" variability="fixed" initial="exact">"#));
    assert!(xml.contains(r#"<Integer min="0" max="1" start="0"/>"#));
    assert!(xml.contains(r#"<ScalarVariable name="y" valueReference="3" description="gain * u" causality="output" variability="continuous" initial="calculated">"#));
    assert!(xml.contains(r#"<Unknown index="4" dependencies="3"/>"#), "y depends on u");
    assert!(xml.contains(r#"<Unknown index="5" dependencies=""/>"#), "steps on no input");
    assert!(xml.contains(r#"<Unit name="m">"#) && xml.contains(r#"<Unit name="1">"#));
    let guid = definition.guid();
    assert!(xml.contains(&format!("guid=\"{guid}\"")));
    assert!(xml.contains(r#"<Category name="logEvents" description="Log events: initialization"/>"#));
}

#[test]
fn a_discard_keeps_the_instance_usable() {
    let mut rec = Recorder::default();
    let cb = callbacks(&mut rec);
    unsafe {
        let c = initialized(&cb, false);
        assert_eq!(set_real(c, 2, 7.0), fmi2OK);
        assert_eq!(api::do_step::<Toy>(c, 0.0, 0.1, 1), fmi2Discard);
        assert!(
            rec.contains(fmi2Discard, "logStatusDiscard", "fmi2DoStep: seven: step discarded"),
            "{:?}",
            rec.messages
        );
        assert_eq!(set_real(c, 2, 1.0), fmi2OK, "still in stepComplete");
        assert_eq!(api::do_step::<Toy>(c, 0.0, 0.1, 1), fmi2OK);
        api::free_instance::<Toy>(c);
    }
}

#[test]
fn states_follow_the_standards_table() {
    let mut rec = Recorder::default();
    let cb = callbacks(&mut rec);
    unsafe {
        let c = initialized(&cb, false);
        let mut t = 0.0;
        assert_eq!(api::terminate::<Toy>(c), fmi2OK);
        assert_eq!(api::get_real_status::<Toy>(c, fmi2LastSuccessfulTime, &mut t), fmi2OK, "allowed when terminated");
        assert_eq!(set_real(c, 2, 1.0), fmi2Error, "no inputs after fmi2Terminate");
        assert!(rec.contains(
            fmi2Error,
            "logStatusError",
            "fmi2SetReal: illegal call sequence: not allowed in state Terminated"
        ));
        assert_eq!(api::get_real_status::<Toy>(c, fmi2LastSuccessfulTime, &mut t), fmi2Error, "not in the Error state");
        assert_eq!(api::cancel_step::<Toy>(c), fmi2Error, "no step is ever pending");
        assert_eq!(api::reset::<Toy>(c), fmi2OK);
        assert_eq!(api::terminate::<Toy>(c), fmi2Error, "nothing to terminate before initialization");
        api::free_instance::<Toy>(c);
    }
}

/// A table whose builder is misused.
macro_rules! misuse {
    ($test:ident, $message:literal, $variable:expr) => {
        #[test]
        #[should_panic(expected = $message)]
        fn $test() {
            type V = Variable<Toy>;
            let _: V = $variable;
        }
    };
}

misuse!(feedthrough_on_a_parameter, "only outputs can be feedthrough", {
    V::parameter("gain", "").real("1", |m: &Toy| m.gain, |m, v| m.gain = v).feedthrough()
});
misuse!(range_on_a_real, "an Integer range on a Real", {
    V::parameter("gain", "").real("1", |m: &Toy| m.gain, |m, v| m.gain = v).range(0, 1)
});
misuse!(bounds_on_an_integer, "Real bounds on an Integer", {
    V::output("steps", "").integer_output(|m: &Toy| m.steps).bounds(Some(0.0), None)
});
misuse!(a_setter_on_an_output, "an output cannot be set", {
    V::output("y", "").real("m", |m: &Toy| m.y, |m, v| m.y = v)
});
misuse!(a_tunable_input, "only parameters can be tunable", {
    V::input("u", "").real("m", |m: &Toy| m.u, |m, v| m.u = v).tunable()
});
misuse!(display_unit_without_unit, "a display unit needs a Real with a unit", {
    V::output("y", "").real_output("", |m: &Toy| m.y).display_unit("deg")
});

#[test]
fn a_non_finite_result_is_an_error_naming_the_variable() {
    let mut rec = Recorder::default();
    let cb = callbacks(&mut rec);
    unsafe {
        let c = initialized(&cb, false);
        assert_eq!(set_real(c, 2, 1e308), fmi2OK);
        assert_eq!(get_real(c, 3).0, fmi2Error, "gain 2 * u 1e308 overflows");
        assert!(rec.contains(fmi2Error, "logStatusError", "fmi2GetReal: 'y' would be inf"), "{:?}", rec.messages);
        api::free_instance::<Toy>(c);
    }
}

#[test]
fn an_output_a_step_left_non_finite_is_an_error_when_it_is_read() {
    let mut rec = Recorder::default();
    let cb = callbacks(&mut rec);
    let energy = 5;
    unsafe {
        for terminated in [false, true] {
            let c = initialized(&cb, false);
            assert_eq!(set_real(c, 2, 1e200), fmi2OK);
            assert_eq!(get_real(c, 3), (fmi2OK, 2e200), "y itself is finite");
            assert_eq!(api::do_step::<Toy>(c, 0.0, 0.1, 1), fmi2OK);
            if terminated {
                assert_eq!(api::terminate::<Toy>(c), fmi2OK);
            }
            // every value read is checked: the finite ones pass, the infinite one is an error
            assert_eq!(get_real(c, 3), (fmi2OK, 2e200));
            assert_eq!(get_real(c, energy).0, fmi2Error, "terminated: {terminated}");
            assert!(
                rec.contains(fmi2Error, "logStatusError", "fmi2GetReal: 'energy' would be inf"),
                "{:?}",
                rec.messages
            );
            api::free_instance::<Toy>(c);
        }
    }
}

#[test]
fn non_finite_times_are_refused() {
    let mut rec = Recorder::default();
    let cb = callbacks(&mut rec);
    unsafe {
        for (t, h) in [(f64::INFINITY, 0.1), (f64::NAN, 0.1), (0.0, f64::INFINITY), (f64::MAX, f64::MAX)] {
            let c = instance(&cb, false);
            assert_eq!(api::setup_experiment::<Toy>(c, 0, 0.0, 0.0, 0, 0.0), fmi2OK);
            api::enter_initialization_mode::<Toy>(c);
            api::exit_initialization_mode::<Toy>(c);
            assert_eq!(api::do_step::<Toy>(c, t, h, 1), fmi2Error, "t = {t}, h = {h}");
            api::free_instance::<Toy>(c);
        }
        let c = instance(&cb, false);
        assert_eq!(api::setup_experiment::<Toy>(c, 0, 0.0, 0.0, 1, f64::INFINITY), fmi2Error);
        api::free_instance::<Toy>(c);
    }
}

/// A serialized state of `c` after one step.
unsafe fn serialized(c: fmi2Component) -> Vec<c_char> {
    let mut state: fmi2FMUstate = ptr::null_mut();
    assert_eq!(api::get_fmu_state::<Toy>(c, &mut state), fmi2OK);
    let mut size = 0;
    assert_eq!(api::serialized_fmu_state_size::<Toy>(c, state, &mut size), fmi2OK);
    let mut bytes = vec![0 as c_char; size];
    assert_eq!(api::serialize_fmu_state::<Toy>(c, state, bytes.as_mut_ptr(), size), fmi2OK);
    assert_eq!(api::free_fmu_state::<Toy>(c, &mut state), fmi2OK);
    bytes
}

#[test]
fn fmu_states_are_checked() {
    let mut rec = Recorder::default();
    let cb = callbacks(&mut rec);
    unsafe {
        let c = initialized(&cb, false);
        let other = initialized(&cb, false);
        let mut theirs: fmi2FMUstate = ptr::null_mut();
        assert_eq!(api::get_fmu_state::<Toy>(other, &mut theirs), fmi2OK);
        assert_eq!(api::set_fmu_state::<Toy>(c, theirs), fmi2Error, "another instance's state");
        assert!(rec.contains(fmi2Error, "logStatusError", "was not handed out by this instance"));
        api::reset::<Toy>(c);
        let bogus = 0x1234usize as fmi2FMUstate;
        assert_eq!(api::set_fmu_state::<Toy>(c, bogus), fmi2Error, "a made-up pointer is never read");
        api::reset::<Toy>(c);
        let mut mine: fmi2FMUstate = ptr::null_mut();
        api::get_fmu_state::<Toy>(c, &mut mine);
        let freed = mine;
        assert_eq!(api::free_fmu_state::<Toy>(c, &mut mine), fmi2OK);
        assert_eq!(api::set_fmu_state::<Toy>(c, freed), fmi2Error, "a freed state");
        api::reset::<Toy>(c);

        api::setup_experiment::<Toy>(c, 0, 0.0, 0.0, 0, 0.0);
        api::enter_initialization_mode::<Toy>(c);
        api::exit_initialization_mode::<Toy>(c);
        let bytes = serialized(c);
        let mut restored: fmi2FMUstate = ptr::null_mut();
        let mut longer = bytes.clone();
        longer.push(0);
        assert_eq!(api::deserialize_fmu_state::<Toy>(c, longer.as_ptr(), longer.len(), &mut restored), fmi2Error);
        assert!(rec.contains(fmi2Error, "logStatusError", "1 bytes more than its content"), "{:?}", rec.messages);
        api::reset::<Toy>(c);
        let shorter = &bytes[..bytes.len() - 1];
        assert_eq!(api::deserialize_fmu_state::<Toy>(c, shorter.as_ptr(), shorter.len(), &mut restored), fmi2Error);
        api::reset::<Toy>(c);
        // the last bytes are the snapshot's tail: flip every byte in turn; each result is
        // refused or a state whose values pass every check
        for i in 0..bytes.len() {
            let mut mutated = bytes.clone();
            mutated[i] ^= 0x5a;
            let status = api::deserialize_fmu_state::<Toy>(c, mutated.as_ptr(), mutated.len(), &mut restored);
            if status == fmi2OK {
                assert_eq!(api::set_fmu_state::<Toy>(c, restored), fmi2OK);
                let (status, y) = get_real(c, 3);
                assert!(status == fmi2Error || y.is_finite(), "byte {i}");
            }
            api::reset::<Toy>(c);
        }
        api::free_fmu_state::<Toy>(c, &mut restored);
        // states the importer forgets are freed with the instance (valgrind checks it)
        let mut forgotten: fmi2FMUstate = ptr::null_mut();
        api::get_fmu_state::<Toy>(c, &mut forgotten);
        api::free_instance::<Toy>(c);
        api::free_fmu_state::<Toy>(other, &mut theirs);
        api::free_instance::<Toy>(other);
    }
}

#[test]
fn a_state_recording_a_fatal_error_is_refused() {
    let mut rec = Recorder::default();
    let cb = callbacks(&mut rec);
    unsafe {
        let c = initialized(&cb, false);
        let bytes = serialized(c);
        // the state is the snapshot's second field, a one-byte variant index after the model
        let fatal = fmi2_export::State::Fatal as u8;
        let step_complete = fmi2_export::State::StepComplete as u8;
        let found = (0..bytes.len()).filter(|&i| bytes[i] as u8 == step_complete).collect::<Vec<_>>();
        let mut refused = 0;
        for i in found {
            let mut mutated = bytes.clone();
            mutated[i] = fatal as c_char;
            let mut restored: fmi2FMUstate = ptr::null_mut();
            if api::deserialize_fmu_state::<Toy>(c, mutated.as_ptr(), mutated.len(), &mut restored) == fmi2Error {
                refused += 1;
                api::reset::<Toy>(c);
            } else {
                api::free_fmu_state::<Toy>(c, &mut restored);
            }
        }
        assert!(rec.contains(fmi2Error, "logStatusError", "it records a fatal error"), "{:?}", rec.messages);
        assert!(refused > 0);
        api::free_instance::<Toy>(c);
    }
}

/// Value references of the texts, the tunable offset and the tunings count.
const LABEL: u32 = 6;
const NOTE: u32 = 7;
const OFFSET: u32 = 8;
const TUNINGS: u32 = 9;

unsafe fn set_text(c: fmi2Component, vr: u32, text: &CStr) -> fmi2Status {
    api::set_string::<Toy>(c, &vr, 1, &text.as_ptr())
}

/// The texts of `vrs`, copied out.
unsafe fn get_texts(c: fmi2Component, vrs: &[u32]) -> (fmi2Status, Vec<String>) {
    let mut out = vec![ptr::null(); vrs.len()];
    let status = api::get_string::<Toy>(c, vrs.as_ptr(), vrs.len(), out.as_mut_ptr());
    (
        status,
        out.iter()
            .map(|&p| if p.is_null() { String::new() } else { CStr::from_ptr(p).to_str().unwrap().into() })
            .collect(),
    )
}

unsafe fn get_integer(c: fmi2Component, vr: u32) -> i32 {
    let mut v = -1;
    assert_eq!(api::get_integer::<Toy>(c, &vr, 1, &mut v), fmi2OK);
    v
}

#[test]
fn texts_are_copied_in_and_read_back_from_the_instance() {
    let mut rec = Recorder::default();
    let cb = callbacks(&mut rec);
    unsafe {
        let c = instance(&cb, false);
        let mut buffer = CString::new("1,2,90,10; 3,4,0,20 \u{e9}").unwrap();
        assert_eq!(set_text(c, LABEL, &buffer), fmi2OK);
        buffer = CString::new("overwritten").unwrap(); // the master's buffer is not kept
        assert_eq!(set_text(c, NOTE, &buffer), fmi2OK);
        api::enter_initialization_mode::<Toy>(c);
        let vrs = [LABEL, NOTE];
        let mut out = [ptr::null(); 2];
        assert_eq!(api::get_string::<Toy>(c, vrs.as_ptr(), 2, out.as_mut_ptr()), fmi2OK);
        // the pointers stay valid after the call, through other calls, until the next fmi2GetString
        assert_eq!(set_real(c, 2, 1.0), fmi2OK);
        assert_eq!(get_real(c, 3), (fmi2OK, 0.0));
        assert_eq!(CStr::from_ptr(out[0]).to_str().unwrap(), "1,2,90,10; 3,4,0,20 \u{e9}");
        assert_eq!(CStr::from_ptr(out[1]).to_str().unwrap(), "overwritten");
        assert_eq!(set_text(c, NOTE, c""), fmi2OK);
        assert_eq!(get_texts(c, &[NOTE, LABEL]).1, ["", "1,2,90,10; 3,4,0,20 \u{e9}"]);
        assert_eq!(set_text(c, LABEL, c"bad"), fmi2Error);
        assert!(rec.contains(fmi2Error, "logStatusError", "fmi2SetString: 'label': 'bad' is refused"));
        api::reset::<Toy>(c);
        api::enter_initialization_mode::<Toy>(c);
        assert_eq!(get_texts(c, &[LABEL]), (fmi2OK, vec![String::new()]), "reset: the start text");
        assert_eq!(get_texts(c, &[OFFSET]).0, fmi2Error);
        assert!(rec.contains(fmi2Error, "logStatusError", "value reference 8 is Real 'offset', not a String variable"));
        api::reset::<Toy>(c);
        assert_eq!(set_text(c, 2, c"1"), fmi2Error);
        assert!(rec.contains(fmi2Error, "logStatusError", "value reference 2 is Real 'u', not a String variable"));
        api::free_instance::<Toy>(c);
    }
}

#[test]
fn null_and_invalid_utf8_texts_are_errors_naming_the_variable() {
    let mut rec = Recorder::default();
    let cb = callbacks(&mut rec);
    unsafe {
        let c = instance(&cb, false);
        assert_eq!(api::set_string::<Toy>(c, &LABEL, 1, &ptr::null()), fmi2Error);
        assert!(rec.contains(fmi2Error, "logStatusError", "fmi2SetString: 'label': the text is a null pointer"));
        api::reset::<Toy>(c);
        let invalid = [b'a' as c_char, 0xff_u8 as c_char, 0];
        assert_eq!(api::set_string::<Toy>(c, &NOTE, 1, &invalid.as_ptr()), fmi2Error);
        assert!(
            rec.contains(fmi2Error, "logStatusError", "fmi2SetString: 'note': the text is not UTF-8 (from byte 1)"),
            "{:?}",
            rec.messages
        );
        api::reset::<Toy>(c);
        assert_eq!(api::set_string::<Toy>(c, &LABEL, 1, ptr::null()), fmi2Error, "a null array");
        api::reset::<Toy>(c);
        api::enter_initialization_mode::<Toy>(c);
        assert_eq!(get_texts(c, &[LABEL, NOTE]), (fmi2OK, vec![String::new(), String::new()]), "nothing was taken");
        api::free_instance::<Toy>(c);
    }
}

#[test]
fn tunable_parameters_change_between_steps_and_the_model_hears_once() {
    let mut rec = Recorder::default();
    let cb = callbacks(&mut rec);
    unsafe {
        let c = instance(&cb, true);
        assert_eq!(set_real(c, OFFSET, 0.5), fmi2OK, "before initialization ends: not a tuning");
        initialize(c);
        assert_eq!(api::do_step::<Toy>(c, 0.0, 0.1, 1), fmi2OK);
        assert_eq!(get_integer(c, TUNINGS), 0);
        assert_eq!(set_real(c, OFFSET, 1.0), fmi2OK);
        assert_eq!(set_text(c, NOTE, c"later"), fmi2OK);
        assert_eq!(set_real(c, OFFSET, 2.0), fmi2OK);
        assert_eq!(get_real(c, 3), (fmi2OK, 8.0), "y = 2 * 3 + 2 at once");
        assert!(rec.contains(fmi2OK, "logEvents", r#"tuned ["note", "offset"] at 0.1"#), "{:?}", rec.messages);
        assert_eq!(get_integer(c, TUNINGS), 1, "told once, in table order");
        assert_eq!(api::do_step::<Toy>(c, 0.1, 0.1, 1), fmi2OK);
        assert_eq!(get_integer(c, TUNINGS), 1, "a step without a change tells nothing");
        assert_eq!(set_text(c, NOTE, c"again"), fmi2OK);
        assert_eq!(api::do_step::<Toy>(c, 0.2, 0.1, 1), fmi2OK, "told at the step when no output was read");
        assert_eq!(get_integer(c, TUNINGS), 2);
        assert_eq!(set_text(c, LABEL, c"fixed"), fmi2Error);
        assert!(rec.contains(fmi2Error, "logStatusError", "fmi2SetString: parameter 'label' is fixed"));
        api::reset::<Toy>(c);
        let c2 = initialized(&cb, false);
        assert_eq!(set_real(c2, 0, 1.0), fmi2Error);
        assert!(rec.contains(fmi2Error, "logStatusError", "fmi2SetReal: parameter 'gain' is fixed"));
        api::free_instance::<Toy>(c);
        api::free_instance::<Toy>(c2);
    }
}

#[test]
fn fmu_state_keeps_texts_and_untold_tunings() {
    let mut rec = Recorder::default();
    let cb = callbacks(&mut rec);
    unsafe {
        let c = instance(&cb, false);
        assert_eq!(set_text(c, LABEL, c"saved label"), fmi2OK);
        api::enter_initialization_mode::<Toy>(c);
        api::exit_initialization_mode::<Toy>(c);
        assert_eq!(api::do_step::<Toy>(c, 0.0, 0.1, 1), fmi2OK);
        assert_eq!(set_text(c, NOTE, c"saved note"), fmi2OK);
        assert_eq!(set_real(c, OFFSET, 1.0), fmi2OK);
        let bytes = serialized(c); // the tuning not yet told
        assert_eq!(get_integer(c, TUNINGS), 1);
        assert_eq!(set_text(c, NOTE, c"changed"), fmi2OK);
        let mut restored: fmi2FMUstate = ptr::null_mut();
        assert_eq!(api::deserialize_fmu_state::<Toy>(c, bytes.as_ptr(), bytes.len(), &mut restored), fmi2OK);
        assert_eq!(api::set_fmu_state::<Toy>(c, restored), fmi2OK);
        assert_eq!(get_texts(c, &[LABEL, NOTE]), (fmi2OK, vec!["saved label".into(), "saved note".into()]));
        assert_eq!(get_integer(c, TUNINGS), 1, "the restored state tells its tuning again");
        assert_eq!(get_real(c, 3), (fmi2OK, 1.0));
        api::free_fmu_state::<Toy>(c, &mut restored);
        api::free_instance::<Toy>(c);
    }
}

#[test]
fn the_description_declares_texts_and_tunable_parameters() {
    let definition = definition().unwrap();
    let xml = definition.xml();
    assert!(xml.contains(r#"<ScalarVariable name="label" valueReference="6" description="a fixed text" causality="parameter" variability="fixed" initial="exact">"#), "{xml}");
    assert!(xml.contains(r#"<String start=""/>"#));
    assert!(xml.contains(r#"<ScalarVariable name="note" valueReference="7" description="a tunable text" causality="parameter" variability="tunable" initial="exact">"#));
    assert!(xml.contains(r#"<ScalarVariable name="offset" valueReference="8" description="added to y" causality="parameter" variability="tunable" initial="exact">"#));
}

#[test]
fn values_are_set_in_turn_until_one_is_refused() {
    let mut rec = Recorder::default();
    let cb = callbacks(&mut rec);
    unsafe {
        let c = initialized(&cb, true);
        // an input then a tunable parameter, while stepping: the tuning is recorded
        assert_eq!(api::set_real::<Toy>(c, [2, OFFSET].as_ptr(), 2, [4.0, 1.0].as_ptr()), fmi2OK);
        assert_eq!(get_real(c, 3), (fmi2OK, 9.0), "y = 2 * 4 + 1");
        assert!(rec.contains(fmi2OK, "logEvents", r#"tuned ["offset"]"#), "{:?}", rec.messages);
        // an input then a fixed parameter: the input is set, the parameter refused by name
        assert_eq!(api::set_real::<Toy>(c, [2, 0].as_ptr(), 2, [5.0, 3.0].as_ptr()), fmi2Error);
        assert!(rec.contains(fmi2Error, "logStatusError", "fmi2SetReal: parameter 'gain' is fixed"));
        api::reset::<Toy>(c);
        initialize(c);
        // a good input, then a NaN for it, then an output
        assert_eq!(api::set_real::<Toy>(c, [2, 2].as_ptr(), 2, [1.0, f64::NAN].as_ptr()), fmi2Error);
        assert!(rec.contains(fmi2Error, "logStatusError", "fmi2SetReal: 'u': NaN is not a finite number"));
        api::reset::<Toy>(c);
        initialize(c);
        assert_eq!(api::set_real::<Toy>(c, [2, 3].as_ptr(), 2, [1.0, 1.0].as_ptr()), fmi2Error);
        assert!(rec.contains(fmi2Error, "logStatusError", "fmi2SetReal: 'y' is an output: it cannot be set"));
        api::free_instance::<Toy>(c);
    }
}
