//! `posereg plan|simulate [name=value ...] [--csv FILE]`: the core's planner and native
//! closed loop, taking the parameter names of PoseRegulator.fmu and Unicycle.fmu.

use posereg::planner::Verdict;
use posereg::sim::Outcome;
use posereg::Parameter;
use posereg::{
    simulate, ControllerKind, DirectionMode, Error, GainSet, Plan, Push, Regulator, Scenario, Target, TimeLaw, Vec2,
};
use serde_json::{json, Value};
use std::process::ExitCode;

const USAGE: &str = "usage: posereg (plan | simulate) [name=value ...] [--csv FILE]

PoseRegulator parameters: controller kp ki k1 k2 l tau x_goal y_goal theta_goal
  direction_mode target time_law phi_step lookahead length_factor
Unicycle parameters: x0 y0 theta0 d1 d2 d1_amp d1_freq d2_amp d2_freq
Both: v_max omega_max (0 = none; regulator.v_max / plant.v_max etc. set one only)
Run: start_time (0) stop_time (32) step_size (0.01) push=start:duration:vx:vy (repeatable)
Angles in rad. `plan` prints the candidates and the choice as JSON; `simulate` prints
a JSON summary and, with --csv, writes the sampled trajectory.";

/// What the arguments set; the gains stay apart until the controller is known.
struct Settings {
    scenario: Scenario,
    controller: ControllerKind,
    gains: GainSet,
    stop_time: f64,
    csv: Option<String>,
}

fn number(name: &str, text: &str) -> Result<f64, String> {
    text.parse().map_err(|_| format!("{name} = '{text}' is not a number"))
}

fn integer(name: &str, text: &str) -> Result<i32, String> {
    text.parse().map_err(|_| format!("{name} = '{text}' is not an integer"))
}

fn push(text: &str) -> Result<Push, String> {
    let parts: Vec<f64> = text.split(':').map(|p| number("push", p)).collect::<Result<_, _>>()?;
    let [start, duration, vx, vy] = parts[..] else {
        return Err(format!("push = '{text}' must be start:duration:vx:vy"));
    };
    Ok(Push { start, duration, velocity: Vec2::new(vx, vy) })
}

/// v_max / omega_max: both FMUs have them; a `regulator.` or `plant.` prefix picks one.
fn apply_limit(sc: &mut Scenario, name: &str, text: &str) -> Result<(), String> {
    let (scope, limit) = name.split_once('.').unwrap_or(("", name));
    let parameter = match limit {
        "v_max" => Parameter::VMax,
        "omega_max" => Parameter::OmegaMax,
        _ => return Err(format!("unknown parameter '{name}'\n\n{USAGE}")),
    };
    let value = parameter.limit(number(name, text)?).map_err(|e| e.to_string())?;
    let (planner, plant) = match parameter {
        Parameter::VMax => (&mut sc.config.planner.v_max, &mut sc.plant.v_max),
        _ => (&mut sc.config.planner.omega_max, &mut sc.plant.omega_max),
    };
    match scope {
        "" => (*planner, *plant) = (value, value),
        "regulator" => *planner = value,
        "plant" => *plant = value,
        _ => return Err(format!("unknown parameter '{name}'\n\n{USAGE}")),
    }
    Ok(())
}

fn apply(s: &mut Settings, name: &str, text: &str) -> Result<(), String> {
    let sc = &mut s.scenario;
    let code = |text: &str| integer(name, text);
    let err = |e: Error| e.to_string();
    let x = || number(name, text);
    match name {
        "controller" => s.controller = ControllerKind::from_code(code(text)?).map_err(err)?,
        "kp" => s.gains.kp = x()?,
        "ki" => s.gains.ki = x()?,
        "k1" => s.gains.k1 = x()?,
        "k2" => s.gains.k2 = x()?,
        "l" => sc.config.l = x()?,
        "tau" => sc.config.tau = x()?,
        "x_goal" => sc.goal.x = x()?,
        "y_goal" => sc.goal.y = x()?,
        "theta_goal" => sc.goal.theta = x()?,
        "direction_mode" => sc.config.planner.direction_mode = DirectionMode::from_code(code(text)?).map_err(err)?,
        "target" => sc.config.planner.target = Target::from_code(code(text)?).map_err(err)?,
        "time_law" => sc.config.planner.time_law = TimeLaw::from_code(code(text)?).map_err(err)?,
        "phi_step" => sc.config.planner.phi_step = x()?,
        "lookahead" => sc.config.planner.lookahead = x()?,
        "length_factor" => sc.config.planner.length_factor = x()?,
        "x0" => sc.start.x = x()?,
        "y0" => sc.start.y = x()?,
        "theta0" => sc.start.theta = x()?,
        "d1" => sc.plant.d1.offset = x()?,
        "d2" => sc.plant.d2.offset = x()?,
        "d1_amp" => sc.plant.d1.amplitude = x()?,
        "d1_freq" => sc.plant.d1.frequency = x()?,
        "d2_amp" => sc.plant.d2.amplitude = x()?,
        "d2_freq" => sc.plant.d2.frequency = x()?,
        "start_time" => sc.t0 = x()?,
        "stop_time" => s.stop_time = x()?,
        "step_size" => sc.step = x()?,
        "push" => sc.pushes.push(push(text)?),
        _ => apply_limit(sc, name, text)?,
    }
    Ok(())
}

fn parse(args: &[String]) -> Result<(String, Settings), String> {
    let (command, rest) = args.split_first().ok_or(USAGE)?;
    let scenario = Scenario::default();
    let mut s = Settings {
        stop_time: scenario.t0 + scenario.duration,
        scenario,
        controller: ControllerKind::Pic,
        gains: GainSet::PAPER,
        csv: None,
    };
    let mut rest = rest.iter();
    while let Some(arg) = rest.next() {
        if arg == "--csv" {
            s.csv = Some(rest.next().ok_or("--csv needs a file name")?.clone());
        } else if arg == "--help" || arg == "-h" {
            return Err(USAGE.into());
        } else {
            let (name, value) = arg.split_once('=').ok_or_else(|| format!("'{arg}' is not name=value\n\n{USAGE}"))?;
            apply(&mut s, name, value)?;
        }
    }
    s.scenario.config.gains = s.gains.select(s.controller);
    s.scenario.duration = s.stop_time - s.scenario.t0;
    Ok((command.clone(), s))
}

fn chosen_json(plan: &Plan) -> Value {
    let chosen = plan.chosen();
    json!({"index": plan.selected, "family": chosen.family.name(), "family_code": chosen.family.code(),
           "phi": plan.phi, "direction": plan.direction, "path_length": plan.length,
           "slope_error": chosen.slope_error, "goal_of_controlled_point": plan.reference.goal})
}

fn plan_json(plan: &Plan) -> Value {
    let candidates: Vec<Value> = plan
        .candidates
        .iter()
        .map(|c| {
            let verdict = match c.verdict {
                Verdict::Singular(why) => format!("singular: {}", why.describe()),
                Verdict::WrongDirection => "wrong direction".into(),
                Verdict::TooLong => "too long".into(),
                Verdict::Admissible => "admissible".into(),
            };
            json!({"family": c.family.name(), "phi": c.phi, "pass": c.pass, "verdict": verdict,
                   "length": c.length, "slope_error": c.slope_error})
        })
        .collect();
    json!({
        "chosen": chosen_json(plan),
        "candidates": candidates,
    })
}

fn write_csv(path: &str, outcome: &Outcome) -> Result<(), String> {
    let mut text = String::from("t,x,y,theta,z1,z2,x_ref,y_ref,e1,e2,v,omega\n");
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
        ];
        text += &row.map(|v| v.to_string()).join(",");
        text.push('\n');
    }
    std::fs::write(path, text).map_err(|e| format!("cannot write {path}: {e}"))
}

fn execute(args: &[String]) -> Result<Value, String> {
    let (command, s) = parse(args)?;
    let sc = &s.scenario;
    match command.as_str() {
        "plan" => {
            let (_, plan) = Regulator::new(&sc.config, sc.start, sc.goal, sc.t0).map_err(|e| e.to_string())?;
            Ok(plan_json(&plan))
        }
        "simulate" => {
            let outcome = simulate(sc).map_err(|e| e.to_string())?;
            if let Some(path) = &s.csv {
                write_csv(path, &outcome)?;
            }
            let last = outcome.trajectory.last().expect("a run has samples");
            Ok(
                json!({"summary": outcome.summary, "final_time": last.t, "final_pose": last.pose, "plan": chosen_json(&outcome.plan)}),
            )
        }
        _ => Err(USAGE.into()),
    }
}

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    match execute(&args) {
        Ok(value) => {
            println!("{}", serde_json::to_string_pretty(&value).expect("JSON values serialize"));
            ExitCode::SUCCESS
        }
        Err(e) => {
            eprintln!("posereg: {e}");
            ExitCode::FAILURE
        }
    }
}
