//! A typed FMI 2.0 co-simulation `modelDescription.xml`: the structs follow the XSD
//! (fmi2ModelDescription.xsd) in element order, so what serde writes is valid by
//! construction; `to_xml` stamps a GUID derived from the rest of the content. The `ssp`
//! module writes SSP 1.0 system structures and parameter sets the same way.

pub mod ssp;

use serde::Serialize;
use sha2::{Digest, Sha256};

/// An XML document: the declaration, then `value` indented by two spaces.
fn document<T: Serialize>(value: &T) -> Result<String, quick_xml::SeError> {
    let mut body = String::new();
    let mut ser = quick_xml::se::Serializer::new(&mut body);
    ser.indent(' ', 2);
    value.serialize(ser)?;
    Ok(format!("<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n{body}\n"))
}

#[derive(Clone, Debug, PartialEq, Serialize)]
#[serde(rename = "fmiModelDescription")]
pub struct ModelDescription {
    #[serde(rename = "@fmiVersion")]
    pub fmi_version: &'static str,
    #[serde(rename = "@modelName")]
    pub model_name: String,
    #[serde(rename = "@guid")]
    pub guid: String,
    #[serde(rename = "@description")]
    pub description: String,
    #[serde(rename = "@author")]
    pub author: String,
    #[serde(rename = "@version")]
    pub version: String,
    #[serde(rename = "@copyright")]
    pub copyright: String,
    #[serde(rename = "@license")]
    pub license: String,
    #[serde(rename = "@generationTool")]
    pub generation_tool: String,
    #[serde(rename = "@variableNamingConvention")]
    pub variable_naming_convention: &'static str,
    #[serde(rename = "@numberOfEventIndicators")]
    pub number_of_event_indicators: u32,
    #[serde(rename = "CoSimulation")]
    pub co_simulation: CoSimulation,
    #[serde(rename = "UnitDefinitions", skip_serializing_if = "UnitDefinitions::is_empty")]
    pub unit_definitions: UnitDefinitions,
    #[serde(rename = "LogCategories")]
    pub log_categories: LogCategories,
    #[serde(rename = "DefaultExperiment")]
    pub default_experiment: DefaultExperiment,
    #[serde(rename = "ModelVariables")]
    pub model_variables: ModelVariables,
    #[serde(rename = "ModelStructure")]
    pub model_structure: ModelStructure,
}

#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct CoSimulation {
    #[serde(rename = "@modelIdentifier")]
    pub model_identifier: String,
    #[serde(rename = "@needsExecutionTool")]
    pub needs_execution_tool: bool,
    #[serde(rename = "@canHandleVariableCommunicationStepSize")]
    pub can_handle_variable_communication_step_size: bool,
    #[serde(rename = "@canInterpolateInputs")]
    pub can_interpolate_inputs: bool,
    #[serde(rename = "@maxOutputDerivativeOrder")]
    pub max_output_derivative_order: u32,
    #[serde(rename = "@canRunAsynchronuously")]
    pub can_run_asynchronuously: bool,
    #[serde(rename = "@canBeInstantiatedOnlyOncePerProcess")]
    pub can_be_instantiated_only_once_per_process: bool,
    #[serde(rename = "@canNotUseMemoryManagementFunctions")]
    pub can_not_use_memory_management_functions: bool,
    #[serde(rename = "@canGetAndSetFMUstate")]
    pub can_get_and_set_fmu_state: bool,
    #[serde(rename = "@canSerializeFMUstate")]
    pub can_serialize_fmu_state: bool,
    #[serde(rename = "@providesDirectionalDerivative")]
    pub provides_directional_derivative: bool,
}

#[derive(Clone, Debug, Default, PartialEq, Serialize)]
pub struct UnitDefinitions {
    #[serde(rename = "Unit")]
    pub units: Vec<Unit>,
}

impl UnitDefinitions {
    fn is_empty(&self) -> bool {
        self.units.is_empty()
    }
}

#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Unit {
    #[serde(rename = "@name")]
    pub name: String,
    #[serde(rename = "BaseUnit")]
    pub base_unit: BaseUnit,
    #[serde(rename = "DisplayUnit", skip_serializing_if = "Vec::is_empty")]
    pub display_units: Vec<DisplayUnit>,
}

/// Exponents of the SI base units (only those this project needs).
#[derive(Clone, Debug, Default, PartialEq, Serialize)]
pub struct BaseUnit {
    #[serde(rename = "@m", skip_serializing_if = "is_zero")]
    pub m: i32,
    #[serde(rename = "@s", skip_serializing_if = "is_zero")]
    pub s: i32,
    #[serde(rename = "@rad", skip_serializing_if = "is_zero")]
    pub rad: i32,
}

fn is_zero(x: &i32) -> bool {
    *x == 0
}

#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct DisplayUnit {
    #[serde(rename = "@name")]
    pub name: String,
    #[serde(rename = "@factor")]
    pub factor: f64,
}

#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct LogCategories {
    #[serde(rename = "Category")]
    pub categories: Vec<Category>,
}

#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Category {
    #[serde(rename = "@name")]
    pub name: String,
    #[serde(rename = "@description")]
    pub description: String,
}

#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct DefaultExperiment {
    #[serde(rename = "@startTime")]
    pub start_time: f64,
    #[serde(rename = "@stopTime")]
    pub stop_time: f64,
    #[serde(rename = "@stepSize")]
    pub step_size: f64,
}

#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct ModelVariables {
    #[serde(rename = "ScalarVariable")]
    pub variables: Vec<ScalarVariable>,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "camelCase")]
pub enum Causality {
    Parameter,
    CalculatedParameter,
    Input,
    Output,
    Local,
    Independent,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "camelCase")]
pub enum Variability {
    Constant,
    Fixed,
    Tunable,
    Discrete,
    Continuous,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "camelCase")]
pub enum Initial {
    Exact,
    Approx,
    Calculated,
}

#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct ScalarVariable {
    #[serde(rename = "@name")]
    pub name: String,
    #[serde(rename = "@valueReference")]
    pub value_reference: u32,
    #[serde(rename = "@description", skip_serializing_if = "String::is_empty")]
    pub description: String,
    #[serde(rename = "@causality")]
    pub causality: Causality,
    #[serde(rename = "@variability")]
    pub variability: Variability,
    #[serde(rename = "@initial", skip_serializing_if = "Option::is_none")]
    pub initial: Option<Initial>,
    #[serde(rename = "$value")]
    pub kind: VariableType,
}

/// The type element of a scalar variable.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub enum VariableType {
    Real(RealType),
    Integer(IntegerType),
    String(StringType),
}

#[derive(Clone, Debug, Default, PartialEq, Serialize)]
pub struct RealType {
    #[serde(rename = "@unit", skip_serializing_if = "Option::is_none")]
    pub unit: Option<String>,
    #[serde(rename = "@displayUnit", skip_serializing_if = "Option::is_none")]
    pub display_unit: Option<String>,
    #[serde(rename = "@min", skip_serializing_if = "Option::is_none")]
    pub min: Option<f64>,
    #[serde(rename = "@max", skip_serializing_if = "Option::is_none")]
    pub max: Option<f64>,
    #[serde(rename = "@start", skip_serializing_if = "Option::is_none")]
    pub start: Option<f64>,
}

#[derive(Clone, Debug, Default, PartialEq, Serialize)]
pub struct IntegerType {
    #[serde(rename = "@min", skip_serializing_if = "Option::is_none")]
    pub min: Option<i32>,
    #[serde(rename = "@max", skip_serializing_if = "Option::is_none")]
    pub max: Option<i32>,
    #[serde(rename = "@start", skip_serializing_if = "Option::is_none")]
    pub start: Option<i32>,
}

/// A String variable's type element: its start text (FMI 2.0 has no min, max or unit for text).
#[derive(Clone, Debug, Default, PartialEq, Serialize)]
pub struct StringType {
    #[serde(rename = "@start", skip_serializing_if = "Option::is_none")]
    pub start: Option<String>,
}

#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct ModelStructure {
    #[serde(rename = "Outputs", skip_serializing_if = "Unknowns::is_empty")]
    pub outputs: Unknowns,
    #[serde(rename = "InitialUnknowns", skip_serializing_if = "Unknowns::is_empty")]
    pub initial_unknowns: Unknowns,
}

#[derive(Clone, Debug, Default, PartialEq, Serialize)]
pub struct Unknowns {
    #[serde(rename = "Unknown")]
    pub unknowns: Vec<Unknown>,
}

impl Unknowns {
    fn is_empty(&self) -> bool {
        self.unknowns.is_empty()
    }
}

#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Unknown {
    /// 1-based index into ModelVariables.
    #[serde(rename = "@index")]
    pub index: usize,
    /// `None`: depends on all knowns; `Some(empty)`: on none.
    #[serde(rename = "@dependencies", skip_serializing_if = "Option::is_none", serialize_with = "space_separated")]
    pub dependencies: Option<Vec<usize>>,
}

fn space_separated<S: serde::Serializer>(deps: &Option<Vec<usize>>, s: S) -> Result<S::Ok, S::Error> {
    let list: Vec<String> = deps.iter().flatten().map(|d| d.to_string()).collect();
    s.serialize_str(&list.join(" "))
}

impl ModelDescription {
    fn serialize(&self) -> Result<String, quick_xml::SeError> {
        document(self)
    }

    /// The GUID of this description: a digest of its content with the GUID left empty,
    /// so any change to the description changes the GUID.
    pub fn content_guid(&self) -> Result<String, quick_xml::SeError> {
        let unstamped = ModelDescription { guid: String::new(), ..self.clone() };
        let digest = Sha256::digest(unstamped.serialize()?.as_bytes());
        let hex: String = digest[..16].iter().map(|b| format!("{b:02x}")).collect();
        Ok(format!("{{{}-{}-{}-{}-{}}}", &hex[..8], &hex[8..12], &hex[12..16], &hex[16..20], &hex[20..32]))
    }

    /// Stamps the content GUID and writes the XML document.
    pub fn to_xml(&self) -> Result<String, quick_xml::SeError> {
        ModelDescription { guid: self.content_guid()?, ..self.clone() }.serialize()
    }
}
