//! What a model's FMU is, built once per process from the model's declarations: the
//! variable table, the model description with its content GUID, and its XML.

use crate::log::{Category, CATEGORIES};
use crate::variables::{Access, Role, Variable};
use crate::Model;
use model_description::{
    BaseUnit, Causality, CoSimulation, DefaultExperiment, DisplayUnit, Initial, IntegerType, LogCategories,
    ModelDescription, ModelStructure, ModelVariables, RealType, ScalarVariable, StringType, Unit, UnitDefinitions,
    Unknown, Unknowns, Variability, VariableType,
};
use std::ffi::CString;
use std::sync::{Arc, Mutex};

/// The time range a master runs by default.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Experiment {
    pub start_time: f64,
    pub stop_time: f64,
    pub step_size: f64,
}

/// A unit a model's variables may name: exponents of m, s and rad, and an optional
/// display unit (name, factor from the unit).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct UnitSpec {
    pub name: &'static str,
    pub m: i32,
    pub s: i32,
    pub rad: i32,
    pub display: Option<(&'static str, f64)>,
}

/// Who made the model, its version and terms, and the tool that wrote the FMU: the
/// model description's author, version, copyright, license and generationTool.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct About {
    pub author: &'static str,
    pub version: &'static str,
    pub copyright: &'static str,
    pub license: &'static str,
    pub generation_tool: &'static str,
}

/// The co-simulation capability flags of the model description.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Capabilities {
    pub variable_step: bool,
    pub get_and_set_state: bool,
    pub serialize_state: bool,
}

impl Capabilities {
    /// What the layer provides: variable steps, FMU state with serialization (no input
    /// interpolation, output derivatives, directional derivatives or asynchronous steps).
    pub const LAYER: Capabilities =
        Capabilities { variable_step: true, get_and_set_state: true, serialize_state: true };
}

/// A model's FMU, built once: its table, its description and the XML.
pub struct Definition<M: Model> {
    pub table: Vec<Variable<M>>,
    pub description: ModelDescription,
    pub xml: CString,
}

impl<M: Model> Definition<M> {
    /// Builds the table and derives the description; an inconsistent table is an error
    /// that names the variable.
    pub fn build() -> Result<Self, String> {
        let table = M::variables();
        check_table::<M>(&table)?;
        let description = describe::<M>(&table)?;
        let xml = description.to_xml().map_err(|e| e.to_string())?;
        let xml = CString::new(xml).map_err(|e| e.to_string())?;
        Ok(Definition { table, description, xml })
    }

    pub fn guid(&self) -> &str {
        &self.description.guid
    }

    pub fn xml(&self) -> &str {
        self.xml.to_str().unwrap_or_default()
    }
}

/// The body of a model crate's `<crate>-description` binary: prints the model
/// description that `cargo xtask fmu` packs as modelDescription.xml, or names what makes
/// the table inconsistent.
pub fn print_description<M: Model>() -> std::process::ExitCode {
    match Definition::<M>::build() {
        Ok(definition) => {
            print!("{}", definition.xml());
            std::process::ExitCode::SUCCESS
        }
        Err(e) => {
            eprintln!("{}: {e}", M::NAME);
            std::process::ExitCode::FAILURE
        }
    }
}

/// Where `export_fmi2!` keeps a model's definition: built on first use and shared by
/// the instances; emptied when the library is unloaded, so that a master that loads and
/// unloads the FMU leaks nothing.
pub struct Slot<M: Model>(Mutex<Option<Arc<Definition<M>>>>);

impl<M: Model> Slot<M> {
    #[allow(clippy::new_without_default)] // a static needs a const constructor
    pub const fn new() -> Self {
        Slot(Mutex::new(None))
    }

    /// The definition, built now if this is its first use.
    pub fn get(&self) -> Result<Arc<Definition<M>>, String> {
        let mut slot = self.0.lock().unwrap_or_else(|poisoned| poisoned.into_inner());
        if let Some(d) = slot.as_ref() {
            return Ok(Arc::clone(d));
        }
        let d = Arc::new(Definition::build()?);
        *slot = Some(Arc::clone(&d));
        Ok(d)
    }

    /// Drops the definition (the instances keep theirs alive).
    pub fn clear(&self) {
        self.0.lock().unwrap_or_else(|poisoned| poisoned.into_inner()).take();
    }
}

fn unit_spec<M: Model>(name: &str) -> Option<&'static UnitSpec> {
    M::UNITS.iter().find(|u| u.name == name)
}

/// Names unique and plain, units declared, display units defined for their unit, the
/// start values of Real parameters and inputs finite (after that, only their setters
/// change them), start texts free of NUL (C strings cannot hold one).
fn check_table<M: Model>(table: &[Variable<M>]) -> Result<(), String> {
    let start = M::default();
    for (i, v) in table.iter().enumerate() {
        if v.name.is_empty() || v.name.chars().any(|c| !(c.is_ascii_alphanumeric() || c == '_')) {
            return Err(format!("variable name '{}' is not a plain identifier", v.name));
        }
        if table[..i].iter().any(|w| w.name == v.name) {
            return Err(format!("variable '{}' is declared twice", v.name));
        }
        if let Access::Real { unit: Some(unit), display_unit, .. } = v.access {
            let spec =
                unit_spec::<M>(unit).ok_or_else(|| format!("variable '{}': unit '{unit}' is not declared", v.name))?;
            if display_unit.is_some_and(|d| spec.display.map(|(name, _)| name) != Some(d)) {
                return Err(format!(
                    "variable '{}': display unit {display_unit:?} is not defined for '{unit}'",
                    v.name
                ));
            }
        }
        if let Access::Real { get, set: Some(_), .. } = &v.access {
            if !get(&start).is_finite() {
                return Err(format!("variable '{}': the start value {} is not finite", v.name, get(&start)));
            }
        }
        if let Access::String { get, .. } = &v.access {
            if get(&start).contains('\0') {
                return Err(format!("variable '{}': the start text holds a NUL byte", v.name));
            }
        }
    }
    Ok(())
}

/// The units the table uses, in first-use order, each once.
fn unit_definitions<M: Model>(table: &[Variable<M>]) -> UnitDefinitions {
    let mut units: Vec<Unit> = Vec::new();
    for spec in table.iter().filter_map(|v| v.unit()).filter_map(unit_spec::<M>) {
        if units.iter().all(|u| u.name != spec.name) {
            units.push(Unit {
                name: spec.name.to_string(),
                base_unit: BaseUnit { m: spec.m, s: spec.s, rad: spec.rad },
                display_units: spec
                    .display
                    .iter()
                    .map(|&(name, factor)| DisplayUnit { name: name.to_string(), factor })
                    .collect(),
            });
        }
    }
    UnitDefinitions { units }
}

fn scalar<M: Model>(v: &Variable<M>, value_reference: u32, start: &M) -> ScalarVariable {
    let has_start = !matches!(v.role, Role::Output { .. });
    let continuous = |discrete: bool| match v.access {
        Access::Real { .. } if !discrete => Variability::Continuous,
        _ => Variability::Discrete,
    };
    let (causality, variability, initial) = match v.role {
        Role::Parameter { tunable: false } => (Causality::Parameter, Variability::Fixed, Some(Initial::Exact)),
        Role::Parameter { tunable: true } => (Causality::Parameter, Variability::Tunable, Some(Initial::Exact)),
        Role::Input => (Causality::Input, continuous(false), None),
        Role::Output { discrete, .. } => (Causality::Output, continuous(discrete), Some(Initial::Calculated)),
    };
    let kind = match &v.access {
        Access::Real { get, unit, display_unit, min, max, .. } => VariableType::Real(RealType {
            unit: unit.map(String::from),
            display_unit: display_unit.map(String::from),
            min: *min,
            max: *max,
            start: has_start.then(|| get(start)),
        }),
        Access::Integer { get, min, max, .. } => {
            VariableType::Integer(IntegerType { min: *min, max: *max, start: has_start.then(|| get(start)) })
        }
        Access::String { get, .. } => VariableType::String(StringType { start: has_start.then(|| get(start)) }),
    };
    ScalarVariable {
        name: v.name.to_string(),
        value_reference,
        description: v.description.clone(),
        causality,
        variability,
        initial,
        kind,
    }
}

fn log_categories<M: Model>() -> LogCategories {
    let categories = CATEGORIES
        .iter()
        .map(|&(category, name, description)| model_description::Category {
            name: name.to_str().unwrap_or_default().to_string(),
            description: if category == Category::Events { M::EVENTS } else { description }.to_string(),
        })
        .collect();
    LogCategories { categories }
}

fn describe<M: Model>(table: &[Variable<M>]) -> Result<ModelDescription, String> {
    let start = M::default();
    let inputs: Vec<usize> = (0..table.len()).filter(|&i| table[i].role == Role::Input).map(|i| i + 1).collect();
    let outputs: Vec<(usize, bool)> = table
        .iter()
        .enumerate()
        .filter_map(|(i, v)| match v.role {
            Role::Output { feedthrough, .. } => Some((i + 1, feedthrough)),
            _ => None,
        })
        .collect();
    let (experiment, flags) = (M::DEFAULT_EXPERIMENT, M::CAPABILITIES);
    let description = ModelDescription {
        fmi_version: "2.0",
        model_name: M::NAME.to_string(),
        guid: String::new(),
        description: M::DESCRIPTION.to_string(),
        author: M::ABOUT.author.to_string(),
        version: M::ABOUT.version.to_string(),
        copyright: M::ABOUT.copyright.to_string(),
        license: M::ABOUT.license.to_string(),
        generation_tool: M::ABOUT.generation_tool.to_string(),
        variable_naming_convention: "flat",
        number_of_event_indicators: 0,
        co_simulation: CoSimulation {
            model_identifier: M::NAME.to_string(),
            needs_execution_tool: false,
            can_handle_variable_communication_step_size: flags.variable_step,
            can_interpolate_inputs: false,
            max_output_derivative_order: 0,
            can_run_asynchronuously: false,
            can_be_instantiated_only_once_per_process: false,
            can_not_use_memory_management_functions: true,
            can_get_and_set_fmu_state: flags.get_and_set_state,
            can_serialize_fmu_state: flags.serialize_state,
            provides_directional_derivative: false,
        },
        unit_definitions: unit_definitions(table),
        log_categories: log_categories::<M>(),
        default_experiment: DefaultExperiment {
            start_time: experiment.start_time,
            stop_time: experiment.stop_time,
            step_size: experiment.step_size,
        },
        model_variables: ModelVariables {
            variables: table.iter().enumerate().map(|(i, v)| scalar(v, i as u32, &start)).collect(),
        },
        model_structure: ModelStructure {
            outputs: Unknowns {
                unknowns: outputs
                    .iter()
                    .map(|&(index, feedthrough)| Unknown {
                        index,
                        dependencies: Some(if feedthrough { inputs.clone() } else { Vec::new() }),
                    })
                    .collect(),
            },
            initial_unknowns: Unknowns {
                unknowns: outputs.iter().map(|&(index, _)| Unknown { index, dependencies: None }).collect(),
            },
        },
    };
    let guid = description.content_guid().map_err(|e| e.to_string())?;
    Ok(ModelDescription { guid, ..description })
}
