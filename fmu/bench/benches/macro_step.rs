//! One macro step of the default closed loop through the FMUs' C ABI, as a compiled
//! master runs it (tests/c/timing.c): the libraries of PoseRegulator and Unicycle as packed
//! (profile fmu-release) loaded in-process, plant getReal pose -> regulator setReal pose -> regulator getReal
//! commands -> plant setReal commands -> doStep both; 3200 steps of 10 ms a run, the
//! instantiation and initialization outside the timed part. GUIDs and value references
//! come from the model descriptions the `<model>-description` binaries print.

use criterion::{criterion_group, criterion_main, Criterion};
use fmi2_export::ffi::*;
use libloading::{Library, Symbol};
use std::ffi::CString;
use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

const STEPS: u32 = 3200;
const STEP: f64 = 0.01;
const BUILD: &str = "cargo build --profile fmu-release -p pose-regulator-fmu -p unicycle-fmu";

type Instantiate = unsafe extern "C" fn(
    fmi2String,
    fmi2Type,
    fmi2String,
    fmi2String,
    *const fmi2CallbackFunctions,
    fmi2Boolean,
    fmi2Boolean,
) -> fmi2Component;
type Setup = unsafe extern "C" fn(fmi2Component, fmi2Boolean, fmi2Real, fmi2Real, fmi2Boolean, fmi2Real) -> fmi2Status;
type Plain = unsafe extern "C" fn(fmi2Component) -> fmi2Status;
type Free = unsafe extern "C" fn(fmi2Component);
type GetReal = unsafe extern "C" fn(fmi2Component, *const fmi2ValueReference, usize, *mut fmi2Real) -> fmi2Status;
type SetReal = unsafe extern "C" fn(fmi2Component, *const fmi2ValueReference, usize, *const fmi2Real) -> fmi2Status;
type DoStep = unsafe extern "C" fn(fmi2Component, fmi2Real, fmi2Real, fmi2Boolean) -> fmi2Status;

fn profile_dir() -> PathBuf {
    let target = std::env::var_os("CARGO_TARGET_DIR")
        .map_or_else(|| Path::new(env!("CARGO_MANIFEST_DIR")).join("../../target"), PathBuf::from);
    target.join("fmu-release")
}

/// One FMU: its library, GUID and description, and the functions the loop calls.
struct Fmu {
    _library: Library,
    xml: String,
    guid: CString,
    instantiate: Instantiate,
    setup: Setup,
    enter: Plain,
    exit: Plain,
    free: Free,
    get_real: GetReal,
    set_real: SetReal,
    do_step: DoStep,
}

/// The value of the first attribute `name` in `text`.
fn attribute<'a>(text: &'a str, name: &str) -> Option<&'a str> {
    let start = text.find(&format!(" {name}=\""))? + name.len() + 3;
    text[start..].split('"').next()
}

/// An FMI function of the library, typed `T` (the caller names its FMI 2.0 signature).
fn symbol<T: Copy>(library: &Library, name: &str) -> T {
    // SAFETY: every `T` used here is the signature fmi2FunctionTypes.h gives `name`.
    let symbol: Symbol<T> = unsafe { library.get(name.as_bytes()) }.unwrap_or_else(|_| panic!("no {name}"));
    *symbol
}

impl Fmu {
    fn load(library: &str, description: &str) -> Fmu {
        let dir = profile_dir();
        let missing = |what: &Path| -> ! { panic!("{} is missing: build it first with `{BUILD}`", what.display()) };
        let binary = dir.join(description);
        let output = std::process::Command::new(&binary).output().unwrap_or_else(|_| missing(&binary));
        let xml = String::from_utf8(output.stdout).expect("the model description is UTF-8");
        let guid = CString::new(attribute(&xml, "guid").expect("the model description has a GUID")).unwrap();
        let path = dir.join(library);
        // SAFETY: our own FMU library, whose initializers only set up Rust's runtime.
        let library = unsafe { Library::new(&path) }.unwrap_or_else(|_| missing(&path));
        Fmu {
            xml,
            guid,
            instantiate: symbol(&library, "fmi2Instantiate"),
            setup: symbol(&library, "fmi2SetupExperiment"),
            enter: symbol(&library, "fmi2EnterInitializationMode"),
            exit: symbol(&library, "fmi2ExitInitializationMode"),
            free: symbol(&library, "fmi2FreeInstance"),
            get_real: symbol(&library, "fmi2GetReal"),
            set_real: symbol(&library, "fmi2SetReal"),
            do_step: symbol(&library, "fmi2DoStep"),
            _library: library,
        }
    }

    fn reference(&self, name: &str) -> fmi2ValueReference {
        let at = self.xml.find(&format!("name=\"{name}\"")).unwrap_or_else(|| panic!("no variable {name}"));
        attribute(&self.xml[at..], "valueReference").and_then(|v| v.parse().ok()).expect("a value reference")
    }

    /// An instance set up and initialized for the default experiment.
    fn start(&self, name: &str) -> fmi2Component {
        let callbacks = fmi2CallbackFunctions {
            logger: None,
            allocateMemory: None,
            freeMemory: None,
            stepFinished: None,
            componentEnvironment: std::ptr::null_mut(),
        };
        let name = CString::new(name).unwrap();
        // SAFETY: valid C strings and callbacks for the duration of the call; a component
        // this library returned.
        unsafe {
            let c = (self.instantiate)(
                name.as_ptr(),
                fmi2CoSimulation,
                self.guid.as_ptr(),
                std::ptr::null(),
                &callbacks,
                0,
                0,
            );
            // a GUID mismatch: `cargo xtask fmu` rebuilds the libraries here (--lib), not
            // the description binaries, which may then describe an older model
            assert!(
                !c.is_null(),
                "cannot instantiate {name:?}: its description binary may be older than its library: `{BUILD}`"
            );
            ok((self.setup)(c, 0, 0.0, 0.0, 0, 0.0));
            ok((self.enter)(c));
            c
        }
    }
}

fn ok(status: fmi2Status) {
    assert_eq!(status, fmi2OK, "an FMU call failed");
}

/// The pair, the value references of the loop and a run's timing.
struct Pair {
    regulator: Fmu,
    plant: Fmu,
    pose: ([fmi2ValueReference; 3], [fmi2ValueReference; 3]),
    command: ([fmi2ValueReference; 2], [fmi2ValueReference; 2]),
}

impl Pair {
    fn load() -> Pair {
        let regulator = Fmu::load("libpose_regulator_fmu.so", "pose-regulator-description");
        let plant = Fmu::load("libunicycle_fmu.so", "unicycle-description");
        let refs = |fmu: &Fmu, names: &[&str]| names.iter().map(|n| fmu.reference(n)).collect::<Vec<_>>();
        let (pose, command) = (["x", "y", "theta"], ["v", "omega"]);
        Pair {
            pose: (refs(&plant, &pose).try_into().unwrap(), refs(&regulator, &pose).try_into().unwrap()),
            command: (refs(&regulator, &command).try_into().unwrap(), refs(&plant, &command).try_into().unwrap()),
            regulator,
            plant,
        }
    }

    /// One closed loop of STEPS macro steps; the time of the steps alone.
    fn run(&self) -> Duration {
        let (reg, plant) = (&self.regulator, &self.plant);
        let (r, p) = (reg.start("regulator"), plant.start("plant"));
        let (mut pose, mut command) = ([0.0; 3], [0.0; 2]);
        // SAFETY: live components of these libraries, arrays as long as the counts.
        unsafe {
            ok((plant.get_real)(p, self.pose.0.as_ptr(), 3, pose.as_mut_ptr()));
            ok((reg.set_real)(r, self.pose.1.as_ptr(), 3, pose.as_ptr()));
            ok((plant.exit)(p));
            ok((reg.exit)(r));
            let start = Instant::now();
            for k in 0..STEPS {
                let t = k as f64 * STEP;
                ok((plant.get_real)(p, self.pose.0.as_ptr(), 3, pose.as_mut_ptr()));
                ok((reg.set_real)(r, self.pose.1.as_ptr(), 3, pose.as_ptr()));
                ok((reg.get_real)(r, self.command.0.as_ptr(), 2, command.as_mut_ptr()));
                ok((plant.set_real)(p, self.command.1.as_ptr(), 2, command.as_ptr()));
                ok((reg.do_step)(r, t, STEP, 1));
                ok((plant.do_step)(p, t, STEP, 1));
            }
            let elapsed = start.elapsed();
            (reg.free)(r);
            (plant.free)(p);
            elapsed
        }
    }
}

fn macro_step(c: &mut Criterion) {
    let pair = Pair::load();
    // an iteration is a macro step: the loops' step time over their steps
    c.bench_function("FMU pair: one macro step of the default loop (C ABI, Gauss-Seidel)", |b| {
        b.iter_custom(|iters| {
            let runs = iters.div_ceil(u64::from(STEPS));
            let total: Duration = (0..runs).map(|_| pair.run()).sum();
            total.mul_f64(iters as f64 / (runs * u64::from(STEPS)) as f64)
        })
    });
}

criterion_group!(benches, macro_step);
criterion_main!(benches);
