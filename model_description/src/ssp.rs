//! A typed SSP 1.0 system structure (`SystemStructure.ssd`) and parameter sets (`.ssv`):
//! the structs follow the SSP 1.0 schemas (SystemStructureDescription.xsd,
//! SystemStructureCommon.xsd, SystemStructureParameterValues.xsd) in element order.

pub use crate::BaseUnit;
use serde::Serialize;

const SSD: &str = "http://ssp-standard.org/SSP1/SystemStructureDescription";
const SSC: &str = "http://ssp-standard.org/SSP1/SystemStructureCommon";
const SSV: &str = "http://ssp-standard.org/SSP1/SystemStructureParameterValues";

#[derive(Clone, Debug, PartialEq, Serialize)]
#[serde(rename = "ssd:SystemStructureDescription")]
pub struct SystemStructureDescription {
    #[serde(rename = "@xmlns:ssd")]
    ssd: &'static str,
    #[serde(rename = "@xmlns:ssc")]
    ssc: &'static str,
    #[serde(rename = "@version")]
    version: &'static str,
    #[serde(rename = "@name")]
    pub name: String,
    #[serde(rename = "ssd:System")]
    pub system: System,
    #[serde(rename = "ssd:Units")]
    pub units: Units,
    #[serde(rename = "ssd:DefaultExperiment")]
    pub default_experiment: DefaultExperiment,
}

impl SystemStructureDescription {
    pub fn new(name: String, system: System, units: Vec<Unit>, default_experiment: DefaultExperiment) -> Self {
        SystemStructureDescription {
            ssd: SSD,
            ssc: SSC,
            version: "1.0",
            name,
            system,
            units: Units { units },
            default_experiment,
        }
    }

    pub fn to_xml(&self) -> Result<String, quick_xml::SeError> {
        crate::document(self)
    }
}

#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct System {
    #[serde(rename = "@name")]
    pub name: String,
    #[serde(rename = "ssd:ParameterBindings", skip_serializing_if = "ParameterBindings::is_empty")]
    pub parameter_bindings: ParameterBindings,
    #[serde(rename = "ssd:Elements")]
    pub elements: Elements,
    #[serde(rename = "ssd:Connections")]
    pub connections: Connections,
}

#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Elements {
    #[serde(rename = "ssd:Component")]
    pub components: Vec<Component>,
}

#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Component {
    #[serde(rename = "@name")]
    pub name: String,
    #[serde(rename = "@type")]
    kind: &'static str,
    /// The FMU's path inside the SSP.
    #[serde(rename = "@source")]
    pub source: String,
    #[serde(rename = "ssd:Connectors")]
    pub connectors: Connectors,
    #[serde(rename = "ssd:ParameterBindings", skip_serializing_if = "ParameterBindings::is_empty")]
    pub parameter_bindings: ParameterBindings,
}

impl Component {
    /// An FMU component.
    pub fn fmu(name: String, source: String, connectors: Vec<Connector>, bindings: Vec<String>) -> Self {
        Component {
            name,
            kind: "application/x-fmu-sharedlibrary",
            source,
            connectors: Connectors { connectors },
            parameter_bindings: ParameterBindings::from_sources(bindings),
        }
    }
}

#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Connectors {
    #[serde(rename = "ssd:Connector")]
    pub connectors: Vec<Connector>,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum ConnectorKind {
    Input,
    Output,
}

#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Connector {
    #[serde(rename = "@name")]
    pub name: String,
    #[serde(rename = "@kind")]
    pub kind: ConnectorKind,
    #[serde(rename = "ssc:Real")]
    pub real: RealConnector,
}

#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct RealConnector {
    #[serde(rename = "@unit", skip_serializing_if = "Option::is_none")]
    pub unit: Option<String>,
}

#[derive(Clone, Debug, Default, PartialEq, Serialize)]
pub struct ParameterBindings {
    #[serde(rename = "ssd:ParameterBinding")]
    pub bindings: Vec<ParameterBinding>,
}

impl ParameterBindings {
    pub fn from_sources(sources: Vec<String>) -> Self {
        ParameterBindings { bindings: sources.into_iter().map(|source| ParameterBinding { source }).collect() }
    }
    fn is_empty(&self) -> bool {
        self.bindings.is_empty()
    }
}

#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct ParameterBinding {
    /// The .ssv's path inside the SSP.
    #[serde(rename = "@source")]
    pub source: String,
}

#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Connections {
    #[serde(rename = "ssd:Connection")]
    pub connections: Vec<Connection>,
}

#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Connection {
    #[serde(rename = "@startElement")]
    pub start_element: String,
    #[serde(rename = "@startConnector")]
    pub start_connector: String,
    #[serde(rename = "@endElement")]
    pub end_element: String,
    #[serde(rename = "@endConnector")]
    pub end_connector: String,
}

#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Units {
    #[serde(rename = "ssc:Unit")]
    pub units: Vec<Unit>,
}

#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Unit {
    #[serde(rename = "@name")]
    pub name: String,
    /// The same exponents as the model description's (ssc:BaseUnit's attributes).
    #[serde(rename = "ssc:BaseUnit")]
    pub base_unit: BaseUnit,
}

#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct DefaultExperiment {
    #[serde(rename = "@startTime")]
    pub start_time: f64,
    #[serde(rename = "@stopTime")]
    pub stop_time: f64,
}

/// A parameter set (`.ssv`).
#[derive(Clone, Debug, PartialEq, Serialize)]
#[serde(rename = "ssv:ParameterSet")]
pub struct ParameterSet {
    #[serde(rename = "@xmlns:ssv")]
    ssv: &'static str,
    #[serde(rename = "@version")]
    version: &'static str,
    #[serde(rename = "@name")]
    pub name: String,
    #[serde(rename = "ssv:Parameters")]
    pub parameters: Parameters,
}

impl ParameterSet {
    pub fn new(name: String, parameters: Vec<Parameter>) -> Self {
        ParameterSet { ssv: SSV, version: "1.0", name, parameters: Parameters { parameters } }
    }

    pub fn to_xml(&self) -> Result<String, quick_xml::SeError> {
        crate::document(self)
    }
}

#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Parameters {
    #[serde(rename = "ssv:Parameter")]
    pub parameters: Vec<Parameter>,
}

#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Parameter {
    #[serde(rename = "@name")]
    pub name: String,
    #[serde(rename = "$value")]
    pub value: Value,
}

#[derive(Clone, Debug, PartialEq, Serialize)]
pub enum Value {
    #[serde(rename = "ssv:Real")]
    Real {
        #[serde(rename = "@value")]
        value: f64,
    },
    #[serde(rename = "ssv:Integer")]
    Integer {
        #[serde(rename = "@value")]
        value: i32,
    },
    #[serde(rename = "ssv:String")]
    String {
        #[serde(rename = "@value")]
        value: String,
    },
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_text_parameter_is_an_ssv_string() {
        let set = ParameterSet::new(
            "s".into(),
            vec![
                Parameter { name: "waypoints".into(), value: Value::String { value: "1,2,90,10; 2,0,0,20".into() } },
                Parameter { name: "tau".into(), value: Value::Real { value: 30.0 } },
            ],
        );
        let xml = set.to_xml().unwrap();
        assert!(xml.contains(r#"<ssv:Parameter name="waypoints">"#), "{xml}");
        assert!(xml.contains(r#"<ssv:String value="1,2,90,10; 2,0,0,20"/>"#), "{xml}");
    }
}
