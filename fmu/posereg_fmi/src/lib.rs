//! What the posereg FMUs share: their FMI variables built from the core's parameter
//! descriptors (`posereg::parameters`), so that a parameter's name, description, unit,
//! bounds and rule are written once, in the core; and the units they use.

use fmi2_export::{About, Experiment, Model, UnitSpec, Variable};
use posereg::parameters::table::{Access, Kind, Param};

const DEG: f64 = 180.0 / std::f64::consts::PI;

/// The posereg FMUs' author, version (the workspace's), terms and generation tool.
pub const ABOUT: About = About {
    author: "the posereg authors",
    version: env!("CARGO_PKG_VERSION"),
    copyright: "Copyright (c) 2026 the posereg authors",
    license: "MIT (documentation/licenses/LICENSE.txt)",
    generation_tool: concat!("posereg ", env!("CARGO_PKG_VERSION")),
};

/// The posereg FMUs' default experiment: the paper's runs, 32 s at 10 ms.
pub const EXPERIMENT: Experiment = Experiment { start_time: 0.0, stop_time: 32.0, step_size: 0.01 };

/// Every unit the posereg FMUs' variables name.
pub const UNITS: &[UnitSpec] = &[
    UnitSpec { name: "1", m: 0, s: 0, rad: 0, display: None },
    UnitSpec { name: "m", m: 1, s: 0, rad: 0, display: None },
    UnitSpec { name: "s", m: 0, s: 1, rad: 0, display: None },
    UnitSpec { name: "m/s", m: 1, s: -1, rad: 0, display: None },
    UnitSpec { name: "1/s", m: 0, s: -1, rad: 0, display: None },
    UnitSpec { name: "Hz", m: 0, s: -1, rad: 0, display: None },
    UnitSpec { name: "1/s2", m: 0, s: -2, rad: 0, display: None },
    UnitSpec { name: "m/s2", m: 1, s: -2, rad: 0, display: None },
    UnitSpec { name: "1/m", m: -1, s: 0, rad: 0, display: None },
    UnitSpec { name: "1/m2", m: -2, s: 0, rad: 0, display: None },
    UnitSpec { name: "rad", m: 0, s: 0, rad: 1, display: Some(("deg", DEG)) },
    UnitSpec { name: "rad/s", m: 0, s: -1, rad: 1, display: Some(("deg/s", DEG)) },
    UnitSpec { name: "rad/s2", m: 0, s: -2, rad: 1, display: Some(("deg/s2", DEG)) },
];

/// Whether the variables are parameters or inputs.
#[derive(Clone, Copy)]
pub enum Causality {
    Parameter,
    Input,
}

/// The FMI variables of a descriptor table whose struct `S` the model reaches through
/// `part` / `part_mut`. Setters refuse what the rule refuses (also an open bound, which
/// the description states and min/max cannot, and a text's bad entry), with the core's
/// error. A parameter the core marks tunable (`Parameter::tunable`) is tunable.
pub fn variables<M, S, P, Q>(
    table: &'static [Param<S>],
    causality: Causality,
    part: P,
    part_mut: Q,
) -> impl Iterator<Item = Variable<M>>
where
    M: Model,
    M::Error: From<posereg::Error>,
    // closures, not function pointers, so that each accessor inlines them
    P: Fn(&M) -> &S + Copy + Send + Sync + 'static,
    Q: Fn(&mut M) -> &mut S + Copy + Send + Sync + 'static,
{
    table.iter().map(move |p| {
        let parameter = p.parameter;
        let declared = match causality {
            Causality::Parameter => Variable::<M>::parameter(parameter.name(), parameter.description()),
            Causality::Input => Variable::<M>::input(parameter.name(), parameter.description()),
        };
        let variable = match (parameter.kind(), &p.access) {
            (Kind::Real { unit, display_unit, rule }, &Access::Real { get, set }) => {
                let (min, max) = rule.bounds();
                // the rule looked up once, here: pose inputs are set at every step
                let checked = move |m: &mut M, v| match rule.admits(v) {
                    true => {
                        set(part_mut(m), v);
                        Ok(())
                    }
                    false => refuse(p, part_mut(m), v),
                };
                let variable = declared.real_checked(unit, move |m| get(part(m)), checked).bounds(min, max);
                match display_unit {
                    Some(display) => variable.display_unit(display),
                    None => variable,
                }
            }
            (Kind::Choice { choices }, &Access::Choice { get, .. }) => {
                let codes = choices.iter().map(|c| c.0);
                let (lo, hi) = (codes.clone().min().unwrap_or(0), codes.max().unwrap_or(0));
                declared.integer(move |m| get(part(m)), move |m, v| Ok(p.set_code(part_mut(m), v)?)).range(lo, hi)
            }
            (Kind::Integer { min, max }, &Access::Integer { get, .. }) => {
                declared.integer(move |m| get(part(m)), move |m, v| Ok(p.set_integer(part_mut(m), v)?)).range(min, max)
            }
            (Kind::Text { .. }, &Access::Text { get, .. }) => {
                declared.text(move |m| get(part(m)), move |m, text| Ok(p.set_text(part_mut(m), text)?))
            }
            _ => panic!("parameter '{}': its kind and its access disagree", parameter.name()),
        };
        match (causality, parameter.tunable()) {
            (Causality::Parameter, true) => variable.tunable(),
            _ => variable,
        }
    })
}

/// The core's error for a value the rule refuses: out of line, so that the setters'
/// common path stays short.
#[cold]
#[inline(never)]
fn refuse<S, E: From<posereg::Error>>(p: &Param<S>, part: &mut S, v: f64) -> Result<(), E> {
    Ok(p.set_real(part, v)?)
}
