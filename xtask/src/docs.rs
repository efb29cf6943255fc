//! What a published FMU carries besides its binaries: `documentation/index.html`, made
//! from the model description the library returns (so it lists exactly the variables,
//! units and ranges the FMU has), the closed-loop plot, the license, and `model.png`;
//! and, next to the FMU, `<Model>_ref.csv` + `<Model>_ref.opt`, the reference result of
//! its default experiment computed by the core (fmpy's cross-check reads them).

use super::{root, Result};
use posereg::{plan, Command, Config, Motion, Regulator, Sampler, Scenario, Sensor, Vec2, PAPER_START};
use serde::Deserialize;
use std::fs;
use std::path::Path;

#[derive(Deserialize)]
struct Description {
    #[serde(rename = "@modelName")]
    name: String,
    #[serde(rename = "@description")]
    description: String,
    #[serde(rename = "@version", default)]
    version: String,
    #[serde(rename = "ModelVariables")]
    variables: Variables,
}

#[derive(Deserialize)]
struct Variables {
    #[serde(rename = "ScalarVariable")]
    list: Vec<ScalarVariable>,
}

#[derive(Deserialize)]
struct ScalarVariable {
    #[serde(rename = "@name")]
    name: String,
    #[serde(rename = "@description", default)]
    description: String,
    #[serde(rename = "@causality", default)]
    causality: String,
    #[serde(rename = "Real")]
    real: Option<Attributes>,
    #[serde(rename = "Integer")]
    integer: Option<Attributes>,
    #[serde(rename = "String")]
    string: Option<Attributes>,
}

#[derive(Deserialize)]
struct Attributes {
    #[serde(rename = "@unit")]
    unit: Option<String>,
    #[serde(rename = "@displayUnit")]
    display_unit: Option<String>,
    #[serde(rename = "@min")]
    min: Option<String>,
    #[serde(rename = "@max")]
    max: Option<String>,
    #[serde(rename = "@start")]
    start: Option<String>,
}

/// The method in brief, per model.
fn summary(name: &str) -> &'static str {
    match name {
        "PoseRegulator" => {
            "Reaches a goal position and orientation at a chosen time tau despite disturbances on the robot's \
             velocities (H. M. Becerra, J. A. Colunga, J. G. Romero, IJARS 2018). An offline planner chooses, among \
             parabolic and cubic candidate paths built in six frames, the one whose tangent leads the heading to the \
             goal orientation; by default the heading-exact planner shapes the axle centre's path and gives the \
             controlled point z_d = p_d + l T, so the heading ends on the goal's. A proportional-integral (PIC) or \
             super-twisting (STC) tracker drives the point at distance l ahead of or behind the axle along it. Inputs: \
             the measured pose; outputs: the velocity commands and diagnostics. It plans when initialization ends and \
             again at the first communication point if the pose inputs differ there."
        }
        "PoseSensor" => {
            "A pose sensor between the plant and the regulator (GPS and compass, motion capture): it samples the \
             true pose every period (0: at every communication point), delivers each sample latency later, adds a \
             bias and seeded Gaussian noise (the same bits on every platform; sample k's noise and dropout come \
             from random stream k, so a period that is a multiple of the step gives the same samples whatever the \
             step) and misses a sample with probability dropout, holding the last value. The defaults are the ideal \
             sensor: its outputs equal its inputs at the same communication point. Connect the Unicycle's pose to \
             its inputs and its outputs to PoseRegulator's."
        }
        _ => {
            "The perturbed unicycle: x' = (v + d1) cos theta + push_vx, y' = (v + d1) sin theta + push_vy, theta' = \
             omega + d2, with constant or sinusoidal disturbances d1, d2 and optional saturation of the commands. \
             Connect its pose to PoseRegulator's inputs and PoseRegulator's commands to its v, omega."
        }
    }
}

fn escape(text: &str) -> String {
    text.replace('&', "&amp;").replace('<', "&lt;").replace('>', "&gt;").replace('"', "&quot;")
}

/// documentation/index.html of the FMU whose model description is `xml`.
pub fn index_html(xml: &str) -> Result<String> {
    let d: Description = quick_xml::de::from_str(xml).map_err(|e| format!("reading the model description: {e}"))?;
    let mut rows = String::new();
    for v in &d.variables.list {
        let (kind, a) = match (&v.real, &v.integer, &v.string) {
            (Some(a), _, _) => ("Real", Some(a)),
            (_, Some(a), _) => ("Integer", Some(a)),
            (_, _, Some(a)) => ("String", Some(a)),
            _ => ("", None),
        };
        let field = |f: fn(&Attributes) -> &Option<String>| a.and_then(|a| f(a).clone()).unwrap_or_default();
        let unit = match (field(|a| &a.unit), field(|a| &a.display_unit)) {
            (u, d) if d.is_empty() => u,
            (u, d) => format!("{u} ({d})"),
        };
        rows += &format!(
            "<tr><td><code>{}</code></td><td>{}</td><td>{kind}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td></tr>\n",
            escape(&v.name),
            escape(&v.causality),
            escape(&unit),
            escape(&field(|a| &a.min)),
            escape(&field(|a| &a.max)),
            escape(&field(|a| &a.start)),
            escape(&v.description)
        );
    }
    Ok(format!(
        "<!DOCTYPE html>\n<html lang=\"en\">\n<head><meta charset=\"utf-8\"><title>{name}</title>\n\
         <style>body{{font-family:sans-serif;max-width:60em;margin:2em auto}}table{{border-collapse:collapse}}\
         td,th{{border:1px solid #ccc;padding:2px 6px;text-align:left}}</style></head>\n<body>\n\
         <h1>{name} {version}</h1>\n<p>{description}</p>\n<p>{summary}</p>\n\
         <p><img src=\"closed_loop.png\" alt=\"The default closed loop: path and errors\" width=\"640\"></p>\n\
         <h2>Variables</h2>\n<p>Angles in rad (displayed in deg). Value references are the order below, from 0.</p>\n\
         <table>\n<tr><th>name</th><th>causality</th><th>type</th><th>unit</th><th>min</th><th>max</th><th>start</th>\
         <th>description</th></tr>\n{rows}</table>\n\
         <p>License: MIT, see <a href=\"licenses/LICENSE.txt\">licenses/LICENSE.txt</a>.</p>\n</body>\n</html>\n",
        name = escape(&d.name),
        version = escape(&d.version),
        description = escape(&d.description),
        summary = escape(summary(&d.name)),
    ))
}

/// The documentation entries and the icon of model `id`.
pub fn entries(id: &str, xml: &str) -> Result<Vec<(String, Vec<u8>)>> {
    let read = |path: &Path| fs::read(path).map_err(|e| format!("{}: {e}", path.display()));
    Ok(vec![
        ("documentation/index.html".into(), index_html(xml)?.into_bytes()),
        ("documentation/closed_loop.png".into(), read(&root().join("docs/closed_loop.png"))?),
        ("documentation/licenses/LICENSE.txt".into(), read(&root().join("LICENSE"))?),
        ("model.png".into(), read(&root().join(format!("docs/{id}.png")))?),
    ])
}

/// `<id>_ref.csv` and `<id>_ref.opt` in `dir`: the default experiment of the FMU alone,
/// its inputs at their start values, computed by the core.
pub fn reference(dir: &Path, id: &str) -> Result {
    let s = Scenario::default();
    let steps = ((s.stop_time - s.start_time) / s.step_size).round() as usize;
    let time = |k: usize| s.start_time + k as f64 * s.step_size;
    let (header, rows): (&str, Vec<Vec<f64>>) = match id {
        "PoseRegulator" => {
            // the pose inputs hold the Unicycle's start: the commands of a plan made there
            let config = Config::default();
            let plan = plan(PAPER_START, &config, s.start_time).map_err(|e| e.to_string())?;
            let mut regulator = Regulator::new(&config, &plan);
            let rows = (0..=steps)
                .map(|k| {
                    let tracking = regulator.track(time(k), &PAPER_START);
                    let w = regulator.command(&tracking);
                    regulator.advance(&tracking, s.step_size);
                    vec![time(k), w.v, w.omega]
                })
                .collect();
            ("\"time\",\"v\",\"omega\"", rows)
        }
        "PoseSensor" => {
            // the ideal sensor reads its inputs' start values (the Unicycle's start)
            let (sensor, mut sampler) = (Sensor::default(), Sampler::new(s.start_time));
            let rows = (0..=steps)
                .map(|k| {
                    let reading = sampler.read(&sensor, time(k), PAPER_START);
                    sampler.commit(&sensor, time(k), PAPER_START, reading);
                    let p = reading.pose;
                    vec![time(k), p.x, p.y, p.theta]
                })
                .collect();
            ("\"time\",\"x_meas\",\"y_meas\",\"theta_meas\"", rows)
        }
        _ => {
            // no commands: the disturbances alone move it
            let mut motion = Motion::at_rest(s.start);
            let rows = (0..=steps)
                .map(|k| {
                    let pose = motion.pose;
                    let row = vec![time(k), pose.x, pose.y, pose.theta];
                    motion = s.plant.step(motion, time(k), s.step_size, Command::default(), Vec2::ZERO);
                    row
                })
                .collect();
            ("\"time\",\"x\",\"y\",\"theta\"", rows)
        }
    };
    let mut csv = format!("{header}\n");
    for row in rows {
        csv += &row.iter().map(|v| format!("{v:e}")).collect::<Vec<_>>().join(",");
        csv.push('\n');
    }
    let opt =
        format!("StartTime, {}\nStopTime, {}\nStepSize, {}\nRelTol, 1e-4\n", s.start_time, s.stop_time, s.step_size);
    let write = |name: String, text: String| fs::write(dir.join(&name), text).map_err(|e| format!("{name}: {e}"));
    write(format!("{id}_ref.csv"), csv)?;
    write(format!("{id}_ref.opt"), opt)
}
