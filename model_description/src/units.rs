//! The units the project's variables use, with their SI decomposition and display units.

use crate::{BaseUnit, DisplayUnit, Unit, UnitDefinitions};
use std::fmt;

/// A variable names a unit that has no definition here.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct UnknownUnit(pub String);

impl fmt::Display for UnknownUnit {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "unit '{}' has no definition", self.0)
    }
}

impl std::error::Error for UnknownUnit {}

fn definition(name: &str) -> Option<Unit> {
    let base = |m, s, rad| BaseUnit { m, s, rad };
    let (base_unit, display_units) = match name {
        "1" => (base(0, 0, 0), vec![]),
        "m" => (base(1, 0, 0), vec![]),
        "s" => (base(0, 1, 0), vec![]),
        "m/s" => (base(1, -1, 0), vec![]),
        "1/s" | "Hz" => (base(0, -1, 0), vec![]),
        "1/s2" => (base(0, -2, 0), vec![]),
        "rad" => (base(0, 0, 1), vec![DisplayUnit { name: "deg".into(), factor: 180.0 / std::f64::consts::PI }]),
        "rad/s" => (base(0, -1, 1), vec![DisplayUnit { name: "deg/s".into(), factor: 180.0 / std::f64::consts::PI }]),
        _ => return None,
    };
    Some(Unit { name: name.to_string(), base_unit, display_units })
}

/// Definitions of the named units, in first-use order, each once.
pub fn unit_definitions<'a>(names: impl IntoIterator<Item = &'a str>) -> Result<UnitDefinitions, UnknownUnit> {
    let mut units: Vec<Unit> = Vec::new();
    for name in names {
        if units.iter().all(|u| u.name != name) {
            units.push(definition(name).ok_or_else(|| UnknownUnit(name.to_string()))?);
        }
    }
    Ok(UnitDefinitions { units })
}

/// Whether `unit` defines the display unit `display`.
pub fn has_display_unit(unit: &str, display: &str) -> bool {
    definition(unit).is_some_and(|u| u.display_units.iter().any(|d| d.name == display))
}
