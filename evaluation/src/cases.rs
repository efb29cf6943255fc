//! The accuracy suite's runs as the FMUs' parameters (`posereg cases`), with the native
//! loop's end, so that other masters (the Dask campaign) run exactly the suite's
//! scenarios and check their results against it.

use crate::suite;
use posereg::parameters::table::{Param, Value as ParamValue, PLANT, REGULATOR, RUN, START_POSE};
use posereg::{simulate, Enumeration};
use serde_json::{json, Value};

/// The value `p` reads in `s`: a number, an enumeration's code, an integer or a text.
pub fn value<S>(p: &Param<S>, s: &S) -> Value {
    match p.value(s) {
        ParamValue::Real(x) => json!(x),
        ParamValue::Code(c) | ParamValue::Integer(c) => json!(c),
        ParamValue::Text(text) => json!(text),
    }
}

/// Name -> value of every parameter of `table` in `s`.
pub fn values<S>(table: &[Param<S>], s: &S) -> serde_json::Map<String, Value> {
    table.iter().map(|p| (p.parameter.name().to_string(), value(p, s))).collect()
}

/// The first `pairs` pairs' runs, each with its scenario as the FMUs' parameters and the
/// native loop's final pose (or its error).
pub fn export(pairs: usize) -> Value {
    let cases = suite::cases(pairs)
        .iter()
        .map(|c| {
            let s = c.scenario();
            let mut plant = values(START_POSE, &s.start);
            plant.extend(values(PLANT, &s.plant));
            // the native loop's end, which an FMU run of the same case must reproduce
            let native = match simulate(&s) {
                Ok(o) => {
                    let last = o.trajectory.last().map(|r| r.pose);
                    json!({"final_pose": last, "summary": o.summary.end, "mse": o.summary.mse})
                }
                Err(e) => json!({"error": e.to_string()}),
            };
            json!({"run": c.run, "pair": c.pair.index, "seed": suite::SEED.wrapping_add(c.pair.index as u64),
                   "draw": c.pair.draw.label(), "targeted": c.targeted(), "planner": c.planner.code(),
                   "controller": c.controller.label(), "regulator": values(REGULATOR, &s.config), "plant": plant,
                   "run_parameters": values(RUN, &s), "native": native})
        })
        .collect();
    Value::Array(cases)
}
