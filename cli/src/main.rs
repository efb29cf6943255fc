//! `posereg plan|simulate|parameters [name=value ...] [--csv FILE]`, `posereg cases
//! PAIRS`: the core's planner and native closed loop, and the accuracy suite's runs,
//! taking the parameter names of PoseRegulator.fmu and Unicycle.fmu; the names, rules
//! and messages are the core's parameter descriptors.

use evaluation::cases::{self, value};
use posereg::parameters::table::{Kind, Param, Parameter, PLANT, REGULATOR, RUN, SENSOR, START_POSE};
use posereg::planning::candidate::Verdict;
use posereg::runtime::sim::GoalChange;
use posereg::{simulate, Candidate, Enumeration, Outcome, Plan, Pose, Push, Scenario, Vec2};
use serde_json::{json, Value};
use std::io::Write;
use std::process::ExitCode;

/// A descriptor table and where its struct lives in the scenario.
struct Group {
    /// The FMU whose parameters these are ("regulator" or "plant"), or "run".
    scope: &'static str,
    names: fn() -> Vec<Parameter>,
    apply: fn(&mut Scenario, &str, &str) -> Option<Result<(), posereg::Error>>,
}

fn find<S>(table: &'static [Param<S>], name: &str) -> Option<&'static Param<S>> {
    table.iter().find(|p| p.parameter.name() == name)
}

macro_rules! group {
    ($scope:literal, $table:expr, |$s:ident| $part:expr) => {
        Group {
            scope: $scope,
            names: || $table.iter().map(|p| p.parameter).collect(),
            apply: |$s, name, text| find($table, name).map(|p| p.parse($part, text)),
        }
    };
}

const GROUPS: [Group; 5] = [
    group!("regulator", REGULATOR, |s| &mut s.config),
    group!("plant", START_POSE, |s| &mut s.start),
    group!("plant", PLANT, |s| &mut s.plant),
    group!("sensor", SENSOR, |s| &mut s.sensor),
    group!("run", RUN, |s| s),
];

/// The names of a scope's parameters.
fn names(scope: &str) -> Vec<&'static str> {
    GROUPS.iter().filter(|g| g.scope == scope).flat_map(|g| (g.names)()).map(Parameter::name).collect()
}

fn usage() -> String {
    let list = |scope: &str| names(scope).join(" ");
    let plant = names("plant");
    let shared: Vec<&str> = names("regulator").into_iter().filter(|n| plant.contains(n)).collect();
    format!(
        "usage: posereg (plan | simulate | parameters) [name=value ...] [--csv FILE]
       posereg cases PAIRS

PoseRegulator parameters: {}
Unicycle parameters: {}
Sensor parameters (the pose the regulator gets; the default is exact): {}
Run: {} push=start:duration:vx:vy goal_change=t:x:y:theta:tau (repeatable;
tau counted from the start time)
A name both FMUs have ({}) sets both; regulator.NAME or plant.NAME sets one.
Angles in rad; enumerations by code. Texts (waypoints, obstacles) hold entries separated
by ';', which a shell must not see: quote the argument, 'waypoints=1,2,90,10; 2,0,0,20'. `plan` prints the candidates and the choice as JSON;
`simulate` prints a JSON summary and, with --csv, writes the sampled trajectory;
`parameters` prints every parameter with its unit, rule and default as JSON;
`cases` prints the runs of the accuracy suite's first PAIRS pairs with their parameters.",
        list("regulator"),
        list("plant"),
        list("sensor"),
        list("run"),
        shared.join(", ")
    )
}

/// The numbers of `name = text`, separated by ':'.
fn numbers(name: &str, text: &str) -> Result<Vec<f64>, String> {
    text.split(':').map(|p| p.trim().parse().map_err(|_| format!("{name} = '{text}': '{p}' is not a number"))).collect()
}

fn push(text: &str) -> Result<Push, String> {
    let [start, duration, vx, vy] = numbers("push", text)?[..] else {
        return Err(format!("push = '{text}' must be start:duration:vx:vy"));
    };
    Ok(Push { start, duration, velocity: Vec2::new(vx, vy) })
}

fn goal_change(text: &str) -> Result<GoalChange, String> {
    let [t, x, y, theta, tau] = numbers("goal_change", text)?[..] else {
        return Err(format!("goal_change = '{text}' must be t:x:y:theta:tau"));
    };
    Ok(GoalChange { t, goal: Pose::new(x, y, theta), tau })
}

/// Adds a push or a goal change, or sets a parameter (`set`).
fn apply(scenario: &mut Scenario, name: &str, text: &str) -> Result<(), String> {
    match name {
        "push" => scenario.pushes.push(push(text)?),
        "goal_change" => scenario.goal_changes.push(goal_change(text)?),
        _ => return set(scenario, name, text),
    }
    Ok(())
}

/// Sets the parameter `name` (optionally `regulator.`, `plant.` or `sensor.` scoped) in
/// every group that has it.
fn set(scenario: &mut Scenario, name: &str, text: &str) -> Result<(), String> {
    let (scope, bare) = match name.split_once('.') {
        Some((scope @ ("regulator" | "plant" | "sensor"), bare)) => (Some(scope), bare),
        _ => (None, name),
    };
    let mut found = false;
    for group in GROUPS.iter().filter(|g| scope.is_none_or(|s| s == g.scope)) {
        if let Some(result) = (group.apply)(scenario, bare, text) {
            result.map_err(|e| e.to_string())?;
            found = true;
        }
    }
    found.then_some(()).ok_or_else(|| format!("unknown parameter '{name}'\n\n{}", usage()))
}

fn parse(args: &[String]) -> Result<(String, Scenario, Option<String>), String> {
    let (command, rest) = args.split_first().ok_or_else(usage)?;
    let mut scenario = Scenario::default();
    let mut csv = None;
    let mut rest = rest.iter();
    while let Some(arg) = rest.next() {
        if arg == "--csv" {
            csv = Some(rest.next().ok_or("--csv needs a file name")?.clone());
        } else if arg == "--help" || arg == "-h" {
            return Err(usage());
        } else {
            let (name, value) =
                arg.split_once('=').ok_or_else(|| format!("'{arg}' is not name=value\n\n{}", usage()))?;
            apply(&mut scenario, name, value)?;
        }
    }
    Ok((command.clone(), scenario, csv))
}

fn chosen_json(plan: &Plan) -> Value {
    let chosen = &plan.chosen;
    json!({"index": plan.selected, "family": chosen.spec.family.label(), "family_code": chosen.spec.family.code(),
           "phi": chosen.start_angle(), "frame": chosen.spec.frame, "direction": chosen.spec.pass,
           "path_length": chosen.length, "slope_error": chosen.slope_error, "mismatch": chosen.mismatch,
           "peak_curvature": chosen.bends.map(|b| b.peak_curvature),
           "late_turn": chosen.bends.map(|b| b.late_turn), "cost": chosen.cost, "goal_of_shaped_point": plan.reference.goal,
           // the reference run in time, curve included: what a tracker needs to follow the plan without planning
           "reference": plan.reference})
}

fn plan_json(plan: &Plan) -> Value {
    let candidates: Vec<Value> = plan
        .candidates
        .iter()
        .map(|c| {
            let spec = c.spec();
            let (verdict, assessed, slope_error) = match c {
                Candidate::Singular { why, .. } => (format!("singular: {}", why.describe()), None, None),
                Candidate::Assessed(a) => {
                    let verdict = match a.verdict {
                        Verdict::WrongDirection => "wrong direction".to_string(),
                        Verdict::TooLong => "too long".to_string(),
                        Verdict::NearCusp => "near-cusp".to_string(),
                        Verdict::OverLimits { minimum_tau, bound } => {
                            format!("over {} (fits from tau = {minimum_tau:.3} s)", bound.name())
                        },
                        Verdict::Admissible => "admissible".to_string(),
                        Verdict::Collides { obstacle } => format!("collides with obstacle {}", obstacle + 1),
                    };
                    (verdict, Some(a), Some(a.slope_error))
                }
            };
            json!({"family": spec.family.label(), "phi": spec.phi, "frame": spec.frame, "pass": spec.pass,
                   "verdict": verdict, "length": assessed.map(|a| a.length), "slope_error": slope_error,
                   "mismatch": assessed.and_then(|a| a.mismatch), "peak_curvature": assessed.and_then(|a| a.bends).map(|b| b.peak_curvature),
                   "late_turn": assessed.and_then(|a| a.bends).map(|b| b.late_turn),
                   "cost": assessed.map(|a| a.cost)})
        })
        .collect();
    json!({"chosen": chosen_json(plan), "candidates": candidates})
}

/// Every parameter of the FMUs and the run, as the descriptors define them, with the
/// defaults (the FMUs' start values).
fn parameters_json() -> Value {
    let defaults = Scenario::default();
    let entry = |scope: &str, p: Parameter, default: Value| {
        let mut v = json!({"scope": scope, "name": p.name(), "description": p.description(), "default": default});
        match p.kind() {
            Kind::Real { unit, display_unit, rule } => {
                let (min, max) = rule.bounds();
                v["type"] = "Real".into();
                v["unit"] = json!((!unit.is_empty()).then_some(unit));
                v["display_unit"] = json!(display_unit);
                v["min"] = json!(min);
                v["max"] = json!(max);
                v["min_open"] = json!(rule.min_open);
                v["max_open"] = json!(rule.max_open);
            }
            Kind::Choice { choices } => {
                v["type"] = "Integer".into();
                v["choices"] = json!(choices);
            }
            Kind::Integer { min, max } => {
                v["type"] = "Integer".into();
                v["min"] = json!(min);
                v["max"] = json!(max);
            }
            Kind::Text { format } => {
                v["type"] = "String".into();
                v["format"] = json!(format);
            }
        }
        v["tunable"] = json!(p.tunable());
        v
    };
    fn table<S>(scope: &str, t: &[Param<S>], s: &S, entry: &dyn Fn(&str, Parameter, Value) -> Value) -> Vec<Value> {
        t.iter().map(|p| entry(scope, p.parameter, value(p, s))).collect()
    }
    let mut all = table("regulator", REGULATOR, &defaults.config, &entry);
    all.extend(table("plant", START_POSE, &defaults.start, &entry));
    all.extend(table("plant", PLANT, &defaults.plant, &entry));
    all.extend(table("sensor", SENSOR, &defaults.sensor, &entry));
    all.extend(table("run", RUN, &defaults, &entry));
    Value::Array(all)
}

fn write_csv(path: &str, outcome: &Outcome) -> Result<(), String> {
    let mut text = String::from("t,x,y,theta,z1,z2,x_ref,y_ref,e1,e2,v,omega,x_est,y_est,theta_est\n");
    for r in &outcome.trajectory {
        let row = [
            r.t,
            r.pose.x,
            r.pose.y,
            r.pose.theta,
            r.z.x,
            r.z.y,
            r.z_d.x,
            r.z_d.y,
            r.e.x,
            r.e.y,
            r.command.v,
            r.command.omega,
            r.estimate.x,
            r.estimate.y,
            r.estimate.theta,
        ];
        text += &row.map(|v| v.to_string()).join(",");
        text.push('\n');
    }
    std::fs::write(path, text).map_err(|e| format!("cannot write {path}: {e}"))
}

fn execute(args: &[String]) -> Result<Value, String> {
    if let [command, pairs] = args {
        if command == "cases" {
            let pairs = pairs.parse().map_err(|_| format!("cases: '{pairs}' is not a number of pairs"))?;
            return Ok(cases::export(pairs));
        }
    }
    let (command, scenario, csv) = parse(args)?;
    match command.as_str() {
        "plan" => {
            let (_, plans) =
                posereg::start(&scenario.config, scenario.start, scenario.start_time).map_err(|e| e.to_string())?;
            match &plans[..] {
                [] => Err("the stabiliser (controller 4) plans nothing: there is no path to print".into()),
                [plan] => Ok(plan_json(plan)),
                legs => Ok(json!({"legs": legs.iter().map(plan_json).collect::<Vec<_>>()})),
            }
        }
        "simulate" => {
            let outcome = simulate(&scenario).map_err(|e| e.to_string())?;
            if let Some(path) = &csv {
                write_csv(path, &outcome)?;
            }
            let last = outcome.trajectory.last().ok_or("the run has no samples")?;
            let mut summary = json!({"summary": outcome.summary, "final_time": last.t, "final_pose": last.pose,
                                     "plan": outcome.plan.as_ref().map(chosen_json)});
            if !outcome.later_legs.is_empty() {
                summary["later_legs"] = outcome.later_legs.iter().map(chosen_json).collect();
            }
            Ok(summary)
        }
        "parameters" => Ok(parameters_json()),
        _ => Err(usage()),
    }
}

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    match execute(&args) {
        Ok(value) => {
            let text = serde_json::to_string_pretty(&value).expect("JSON values serialize");
            match writeln!(std::io::stdout().lock(), "{text}") {
                Ok(()) => ExitCode::SUCCESS,
                // a reader that stopped early (`| head`) wanted no more
                Err(e) if e.kind() == std::io::ErrorKind::BrokenPipe => ExitCode::SUCCESS,
                Err(e) => {
                    eprintln!("posereg: cannot write the output: {e}");
                    ExitCode::FAILURE
                }
            }
        }
        Err(e) => {
            eprintln!("posereg: {e}");
            ExitCode::FAILURE
        }
    }
}
