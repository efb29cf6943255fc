//! A model's variables, declared once: name, role, unit and accessors. The
//! modelDescription.xml, the value references (the position in the table) and the
//! get/set dispatch are all derived from this table.

use crate::Model;
use model_description::{
    has_display_unit, standard_log_categories, unit_definitions, Causality, CoSimulation, DefaultExperiment, Initial,
    IntegerType, ModelDescription, ModelStructure, ModelVariables, RealType, ScalarVariable, Unknown, Unknowns,
    Variability, VariableType,
};
use std::marker::PhantomData;

/// Sets an Integer variable, or says why the value is refused.
pub type IntegerSetter<M> = fn(&mut M, i32) -> Result<(), String>;

/// How a variable is read and written.
pub enum Access<M> {
    Real {
        get: fn(&M) -> f64,
        set: Option<fn(&mut M, f64)>,
        unit: Option<&'static str>,
        display_unit: Option<&'static str>,
    },
    /// Integer setters may refuse a value (e.g. an enumeration code out of range).
    Integer { get: fn(&M) -> i32, set: Option<IntegerSetter<M>>, min: Option<i32>, max: Option<i32> },
}

/// The role of a variable.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Role {
    /// Set before initialization ends (causality parameter, variability fixed).
    Parameter,
    Input,
    /// Calculated; `feedthrough`: depends on the inputs at the same communication point;
    /// `discrete`: changes only at initialization or events.
    Output {
        feedthrough: bool,
        discrete: bool,
    },
}

pub struct Variable<M> {
    pub name: &'static str,
    pub description: &'static str,
    pub role: Role,
    pub access: Access<M>,
    min: Option<f64>,
    max: Option<f64>,
}

/// A variable whose role is chosen and whose type is not yet.
pub struct Declared<M> {
    name: &'static str,
    description: &'static str,
    role: Role,
    model: PhantomData<M>,
}

impl<M> Declared<M> {
    /// A Real parameter or input.
    pub fn real(self, unit: &'static str, get: fn(&M) -> f64, set: fn(&mut M, f64)) -> Variable<M> {
        self.with(Access::Real { get, set: Some(set), unit: unit_option(unit), display_unit: None })
    }
    /// An Integer parameter or input.
    pub fn integer(self, get: fn(&M) -> i32, set: IntegerSetter<M>) -> Variable<M> {
        self.with(Access::Integer { get, set: Some(set), min: None, max: None })
    }
    /// A Real output.
    pub fn real_output(self, unit: &'static str, get: fn(&M) -> f64) -> Variable<M> {
        self.with(Access::Real { get, set: None, unit: unit_option(unit), display_unit: None })
    }
    /// An Integer output.
    pub fn integer_output(self, get: fn(&M) -> i32) -> Variable<M> {
        self.with(Access::Integer { get, set: None, min: None, max: None })
    }
    fn with(self, access: Access<M>) -> Variable<M> {
        Variable { name: self.name, description: self.description, role: self.role, access, min: None, max: None }
    }
}

fn unit_option(unit: &'static str) -> Option<&'static str> {
    (!unit.is_empty()).then_some(unit)
}

impl<M> Variable<M> {
    pub fn parameter(name: &'static str, description: &'static str) -> Declared<M> {
        Declared { name, description, role: Role::Parameter, model: PhantomData }
    }
    pub fn input(name: &'static str, description: &'static str) -> Declared<M> {
        Declared { name, description, role: Role::Input, model: PhantomData }
    }
    /// An output that does not depend on the inputs at the same instant.
    pub fn output(name: &'static str, description: &'static str) -> Declared<M> {
        Declared { name, description, role: Role::Output { feedthrough: false, discrete: false }, model: PhantomData }
    }

    /// The output depends directly on the inputs (direct feedthrough).
    pub fn feedthrough(mut self) -> Self {
        if let Role::Output { discrete, .. } = self.role {
            self.role = Role::Output { feedthrough: true, discrete };
        }
        self
    }
    /// The output changes only when initialization ends.
    pub fn discrete(mut self) -> Self {
        if let Role::Output { feedthrough, .. } = self.role {
            self.role = Role::Output { feedthrough, discrete: true };
        }
        self
    }
    pub fn display_unit(mut self, display: &'static str) -> Self {
        if let Access::Real { display_unit, .. } = &mut self.access {
            *display_unit = Some(display);
        }
        self
    }
    /// Inclusive bounds advertised in the description (Real).
    pub fn bounds(mut self, min: Option<f64>, max: Option<f64>) -> Self {
        (self.min, self.max) = (min, max);
        self
    }
    /// Inclusive range advertised in the description (Integer).
    pub fn range(mut self, lo: i32, hi: i32) -> Self {
        if let Access::Integer { min, max, .. } = &mut self.access {
            (*min, *max) = (Some(lo), Some(hi));
        }
        self
    }

    pub fn type_name(&self) -> &'static str {
        match self.access {
            Access::Real { .. } => "Real",
            Access::Integer { .. } => "Integer",
        }
    }

    fn scalar(&self, value_reference: u32, start: &M) -> ScalarVariable {
        let has_start = !matches!(self.role, Role::Output { .. });
        let (causality, variability, initial) = match self.role {
            Role::Parameter => (Causality::Parameter, Variability::Fixed, Some(Initial::Exact)),
            Role::Input => (Causality::Input, self.natural_variability(false), None),
            Role::Output { discrete, .. } => {
                (Causality::Output, self.natural_variability(discrete), Some(Initial::Calculated))
            }
        };
        let kind = match self.access {
            Access::Real { get, unit, display_unit, .. } => VariableType::Real(RealType {
                unit: unit.map(String::from),
                display_unit: display_unit.map(String::from),
                min: self.min,
                max: self.max,
                start: has_start.then(|| get(start)),
            }),
            Access::Integer { get, min, max, .. } => {
                VariableType::Integer(IntegerType { min, max, start: has_start.then(|| get(start)) })
            }
        };
        ScalarVariable {
            name: self.name.to_string(),
            value_reference,
            description: self.description.to_string(),
            causality,
            variability,
            initial,
            kind,
        }
    }

    fn natural_variability(&self, discrete: bool) -> Variability {
        match self.access {
            Access::Real { .. } if !discrete => Variability::Continuous,
            _ => Variability::Discrete,
        }
    }
}

/// The time range a master runs by default.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Experiment {
    pub start_time: f64,
    pub stop_time: f64,
    pub step_size: f64,
}

/// The model description derived from the model's table, with its content GUID.
pub fn model_description<M: Model>() -> Result<ModelDescription, String> {
    let table = M::variables();
    check_table(&table)?;
    let start = M::default();
    let units = table.iter().filter_map(|v| match v.access {
        Access::Real { unit, .. } => unit,
        Access::Integer { .. } => None,
    });
    let unit_definitions = unit_definitions(units).map_err(|e| e.to_string())?;
    let inputs: Vec<usize> = (0..table.len()).filter(|&i| table[i].role == Role::Input).map(|i| i + 1).collect();
    let outputs: Vec<(usize, bool)> = table
        .iter()
        .enumerate()
        .filter_map(|(i, v)| match v.role {
            Role::Output { feedthrough, .. } => Some((i + 1, feedthrough)),
            _ => None,
        })
        .collect();
    let experiment = M::DEFAULT_EXPERIMENT;
    let description = ModelDescription {
        fmi_version: "2.0",
        model_name: M::NAME.to_string(),
        guid: String::new(),
        description: M::DESCRIPTION.to_string(),
        generation_tool: format!("fmi2-export {}", env!("CARGO_PKG_VERSION")),
        variable_naming_convention: "flat",
        number_of_event_indicators: 0,
        co_simulation: CoSimulation::new(M::NAME),
        unit_definitions,
        log_categories: standard_log_categories(),
        default_experiment: DefaultExperiment {
            start_time: experiment.start_time,
            stop_time: experiment.stop_time,
            step_size: experiment.step_size,
        },
        model_variables: ModelVariables {
            variables: table.iter().enumerate().map(|(i, v)| v.scalar(i as u32, &start)).collect(),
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

/// The modelDescription.xml document.
pub fn model_description_xml<M: Model>() -> Result<String, String> {
    model_description::<M>()?.to_xml().map_err(|e| e.to_string())
}

/// Names unique and well-formed, display units defined.
fn check_table<M>(table: &[Variable<M>]) -> Result<(), String> {
    for (i, v) in table.iter().enumerate() {
        if v.name.is_empty() || v.name.chars().any(|c| !(c.is_ascii_alphanumeric() || c == '_')) {
            return Err(format!("variable name '{}' is not a plain identifier", v.name));
        }
        if table[..i].iter().any(|w| w.name == v.name) {
            return Err(format!("variable '{}' is declared twice", v.name));
        }
        if let Access::Real { unit, display_unit: Some(display), .. } = v.access {
            if !unit.is_some_and(|u| has_display_unit(u, display)) {
                return Err(format!("variable '{}': display unit '{display}' is not defined for its unit", v.name));
            }
        }
    }
    Ok(())
}

/// Writes the model description to standard output (for a model's description binary).
pub fn print_description<M: Model>() -> std::process::ExitCode {
    match model_description_xml::<M>() {
        Ok(xml) => {
            print!("{xml}");
            std::process::ExitCode::SUCCESS
        }
        Err(e) => {
            eprintln!("{}: {e}", M::NAME);
            std::process::ExitCode::FAILURE
        }
    }
}
