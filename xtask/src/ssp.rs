//! The closed loops as SSP 1.0 systems, each with its FMUs under resources/, its
//! connections with their units and its parameter sets, each set written twice: per
//! component (`<set>.<component>.ssv`, bound in each component: Ecos picks them with
//! `--parameterSet <set>`) and for the system (`<set>.ssv`, names prefixed with the
//! component: fmpy's `simulate_ssp(parameter_set=...)`). The sets' step sizes and stop
//! times, which SSP 1.0 has no place for, are in `<ssp>.json` beside each. Written:
//! - target/fmu/PoseRegulation.ssp: regulator and Unicycle, one set per scenario of the
//!   paper plus the default run, and that through waypoints beside an obstacle;
//! - target/fmu/PoseRegulationSensor.ssp: PoseSensor between Unicycle and regulator, the
//!   default run with the ideal sensor, motion capture and GPS + compass;
//! - target/fmu/vehicles/PoseRegulation<vehicle>.ssp: the regulator and a vehicle FMU
//!   (PythonFMU on Bullet), the default run.
//!
//! Only connected inputs are declared: fmpy's simulate_ssp gives an unconnected input
//! connector another connector's value.

use super::{pack, Result};
use evaluation::paper;
use model_description::ssp::{
    BaseUnit, Component, Connection, Connections, Connector, ConnectorKind, DefaultExperiment, Elements, Parameter,
    ParameterBindings, ParameterSet, RealConnector, System, SystemStructureDescription, Unit, Value,
};
use posereg::parameters::table::{self, Param, PLANT, REGULATOR, SENSOR, START_POSE};
use posereg::planning::course::{Course, Obstacle, Waypoint};
use posereg::{Gains, Pose, Scenario, Sensor, Vec2};
use std::fs;
use std::path::{Path, PathBuf};

/// The components' names in the SSPs (a vehicle is the `plant`).
const REGULATOR_NAME: &str = "regulator";
const PLANT_NAME: &str = "plant";
const SENSOR_NAME: &str = "sensor";

/// The vehicle FMUs that posereg.vehicles.build writes into target/fmu/vehicles/.
const VEHICLES: [&str; 2] = ["Husky", "Pioneer3DX"];

/// A connection: (from, variable, to, variable, unit).
type Wire = (&'static str, &'static str, &'static str, &'static str, &'static str);

/// The pose (variable, its name measured by PoseSensor, unit) and the commands (variable, unit).
const POSE: [(&str, &str, &str); 3] = [("x", "x_meas", "m"), ("y", "y_meas", "m"), ("theta", "theta_meas", "rad")];
const COMMANDS: [(&str, &str); 2] = [("v", "m/s"), ("omega", "rad/s")];

/// The loop's connections: the plant's pose to the regulator, through the sensor with
/// `sensed`, and the regulator's commands to the plant.
fn wires(sensed: bool) -> Vec<Wire> {
    let mut wires = Vec::new();
    for (variable, measured, unit) in POSE {
        if sensed {
            wires.push((PLANT_NAME, variable, SENSOR_NAME, variable, unit));
            wires.push((SENSOR_NAME, measured, REGULATOR_NAME, variable, unit));
        } else {
            wires.push((PLANT_NAME, variable, REGULATOR_NAME, variable, unit));
        }
    }
    wires.extend(COMMANDS.map(|(variable, unit)| (REGULATOR_NAME, variable, PLANT_NAME, variable, unit)));
    wires
}

/// One parameter set: its parameters per component (in the system's order, unprefixed).
struct Set {
    name: String,
    step_size: f64,
    stop_time: f64,
    components: Vec<Vec<Parameter>>,
}

/// One SSP: its components (name, FMU) and connections.
struct Loop {
    name: String,
    components: Vec<(&'static str, PathBuf)>,
    wires: Vec<Wire>,
    sets: Vec<Set>,
}

/// The parameters of a group held in `s`; an empty text (every text's start value) is
/// left out, as fmpy's simulate_ssp sets every other parameter as a number.
fn parameters<S>(table: &[Param<S>], s: &S) -> Vec<Parameter> {
    table
        .iter()
        .filter_map(|p| {
            let value = match p.value(s) {
                table::Value::Real(value) => Value::Real { value },
                table::Value::Code(value) | table::Value::Integer(value) => Value::Integer { value },
                table::Value::Text(value) if value.is_empty() => return None,
                table::Value::Text(value) => Value::String { value },
            };
            Some(Parameter { name: p.parameter.name().to_string(), value })
        })
        .collect()
}

fn start_pose(pose: &Pose) -> Vec<Parameter> {
    parameters(START_POSE, pose)
}

/// The regulator's and the Unicycle's parameters of a scenario.
fn unicycle_loop(s: &Scenario) -> Vec<Vec<Parameter>> {
    let mut plant = start_pose(&s.start);
    plant.extend(parameters(PLANT, &s.plant));
    vec![parameters(REGULATOR, &s.config), plant]
}

fn set(name: &str, s: &Scenario, components: Vec<Vec<Parameter>>) -> Set {
    Set { name: name.into(), step_size: s.step_size, stop_time: s.stop_time, components }
}

/// PoseRegulation.ssp's sets: the paper's scenarios with PIC (the real robot without its
/// push, an input no SSP 1.0 file can drive), the default run and `course`.
fn paper_sets() -> Vec<Set> {
    let mut scenarios = Vec::new();
    for goal in paper::FOUR_GOALS_DEG {
        scenarios.push((format!("four_goals_{goal}"), paper::four_goals(goal, Gains::PAPER_PIC)));
    }
    for (k, start) in paper::FOUR_STARTS.into_iter().enumerate() {
        scenarios.push((format!("four_starts_{}", k + 1), paper::four_starts(start, Gains::PAPER_PIC)));
    }
    let mut robot = paper::real_robot(Gains::PAPER_PIC);
    robot.pushes.clear();
    scenarios.push(("real_robot_without_push".into(), robot));
    scenarios.push(("default".into(), Scenario::default()));
    scenarios.push(("course".into(), course()));
    scenarios.iter().map(|(name, s)| set(name, s, unicycle_loop(s))).collect()
}

/// The default run through two waypoints and beside an obstacle (docs/future_work.md): its
/// texts are `<ssv:String>` parameters, which Ecos sets and fmpy's simulate_ssp cannot.
fn course() -> Scenario {
    let mut s = Scenario::default();
    let waypoint = |x, y, theta_deg: f64, t| Waypoint { pose: Pose::new(x, y, theta_deg.to_radians()), t };
    s.config.course = Course {
        waypoints: vec![waypoint(0.7, -0.5, -90.0, 10.0), waypoint(2.5, 0.5, 0.0, 20.0)],
        obstacles: vec![Obstacle { centre: Vec2::new(1.5, 0.3), radius: 0.3 }],
        robot_radius: 0.26,
    };
    s
}

/// PoseRegulationSensor.ssp's sets: the default run with the ideal sensor (PoseSensor's
/// defaults), motion capture (1 mm, 0.1 deg, 100 Hz, 20 ms) and GPS + compass (1 cm,
/// 1 deg, 10 Hz, 50 ms).
fn sensor_sets() -> Vec<Set> {
    let motion_capture = Sensor {
        sigma_xy: 1e-3,
        sigma_theta: 0.1f64.to_radians(),
        period: 0.01,
        latency: 0.02,
        seed: 7,
        ..Sensor::default()
    };
    let gps_compass = Sensor {
        sigma_xy: 1e-2,
        sigma_theta: 1f64.to_radians(),
        period: 0.1,
        latency: 0.05,
        seed: 7,
        ..Sensor::default()
    };
    let s = Scenario::default();
    [("default", Sensor::default()), ("motion_capture", motion_capture), ("gps_compass", gps_compass)]
        .iter()
        .map(|(name, sensor)| {
            let mut components = unicycle_loop(&s);
            components.push(parameters(SENSOR, sensor));
            set(name, &s, components)
        })
        .collect()
}

/// A vehicle SSP's set: the default run's regulator and start pose (a vehicle has no
/// disturbance parameters; its own are its FMU's defaults).
/// The default run, and goal 150 deg, on which the Husky reaches the goal (goal 0 deg it
/// does not: README, the vehicle table).
fn vehicle_sets() -> Vec<Set> {
    let turned = |theta_deg: f64| {
        let mut s = Scenario::default();
        s.config.goal.theta = theta_deg.to_radians();
        s
    };
    [("default", Scenario::default()), ("goal_150", turned(150.0))]
        .iter()
        .map(|(name, s)| set(name, s, vec![parameters(REGULATOR, &s.config), start_pose(&s.start)]))
        .collect()
}

/// A component's parameters as the system names them (`regulator.theta_goal`).
fn prefixed(component: &str, list: &[Parameter]) -> Vec<Parameter> {
    list.iter().map(|p| Parameter { name: format!("{component}.{}", p.name), value: p.value.clone() }).collect()
}

fn xml(result: std::result::Result<String, quick_xml::SeError>) -> Result<Vec<u8>> {
    result.map(String::into_bytes).map_err(|e| e.to_string())
}

fn connectors(wires: &[Wire], component: &str) -> Vec<Connector> {
    let mut list = Vec::new();
    for &(from, from_var, to, to_var, unit) in wires {
        let real = || RealConnector { unit: Some(unit.into()) };
        if to == component {
            list.push(Connector { name: to_var.into(), kind: ConnectorKind::Input, real: real() });
        }
        if from == component {
            list.push(Connector { name: from_var.into(), kind: ConnectorKind::Output, real: real() });
        }
    }
    list
}

impl Loop {
    /// Writes `<dir>/<name>.ssp` and its `.json`.
    fn write(&self, dir: &Path) -> Result<PathBuf> {
        let mut entries = Vec::new();
        let mut manifest = Vec::new();
        for set in &self.sets {
            let name = &set.name;
            for ((component, _), list) in self.components.iter().zip(&set.components) {
                let ssv = ParameterSet::new(name.clone(), list.clone());
                entries.push((format!("resources/{name}.{component}.ssv"), xml(ssv.to_xml())?));
            }
            let system = self
                .components
                .iter()
                .zip(&set.components)
                .flat_map(|((component, _), list)| prefixed(component, list));
            let ssv = ParameterSet::new(name.clone(), system.collect());
            entries.push((format!("resources/{name}.ssv"), xml(ssv.to_xml())?));
            manifest.push(format!(
                "  {{\"name\": \"{name}\", \"step_size\": {:?}, \"stop_time\": {:?}}}",
                set.step_size, set.stop_time
            ));
        }
        let mut elements = Vec::new();
        for (component, path) in &self.components {
            let fmu = path.file_name().and_then(|f| f.to_str()).ok_or("an FMU without a name")?;
            let bindings = self.sets.iter().map(|set| format!("resources/{}.{component}.ssv", set.name)).collect();
            elements.push(Component::fmu(
                component.to_string(),
                format!("resources/{fmu}"),
                connectors(&self.wires, component),
                bindings,
            ));
            entries.push((format!("resources/{fmu}"), fs::read(path).map_err(|e| format!("{}: {e}", path.display()))?));
        }
        let connections = self
            .wires
            .iter()
            .map(|&(from, from_var, to, to_var, _)| Connection {
                start_element: from.into(),
                start_connector: from_var.into(),
                end_element: to.into(),
                end_connector: to_var.into(),
            })
            .collect();
        let system = System {
            name: "ClosedLoop".into(),
            parameter_bindings: ParameterBindings::default(),
            elements: Elements { components: elements },
            connections: Connections { connections },
        };
        let units = posereg_fmi::UNITS
            .iter()
            .filter(|u| self.wires.iter().any(|w| w.4 == u.name))
            .map(|u| Unit { name: u.name.into(), base_unit: BaseUnit { m: u.m, s: u.s, rad: u.rad } })
            .collect();
        let default = Scenario::default();
        let experiment = DefaultExperiment { start_time: default.start_time, stop_time: default.stop_time };
        let ssd = SystemStructureDescription::new(self.name.clone(), system, units, experiment);
        entries.insert(0, ("SystemStructure.ssd".into(), xml(ssd.to_xml())?));
        let path = dir.join(format!("{}.ssp", self.name));
        pack(&path, entries)?;
        fs::write(dir.join(format!("{}.json", self.name)), format!("[\n{}\n]\n", manifest.join(",\n")))
            .map_err(|e| e.to_string())?;
        Ok(path)
    }
}

fn find<'a>(fmus: &'a [PathBuf], name: &str) -> Result<&'a PathBuf> {
    fmus.iter().find(|p| p.file_name().is_some_and(|f| f == name)).ok_or(format!("no {name} to put in the SSP"))
}

/// Writes PoseRegulation.ssp and PoseRegulationSensor.ssp next to the FMUs (`fmus`:
/// PoseRegulator.fmu, Unicycle.fmu and PoseSensor.fmu).
pub fn write(dir: &Path, fmus: &[PathBuf]) -> Result<Vec<PathBuf>> {
    let pair = vec![
        (REGULATOR_NAME, find(fmus, "PoseRegulator.fmu")?.clone()),
        (PLANT_NAME, find(fmus, "Unicycle.fmu")?.clone()),
    ];
    let mut sensed = pair.clone();
    sensed.push((SENSOR_NAME, find(fmus, "PoseSensor.fmu")?.clone()));
    let loops = [
        Loop { name: "PoseRegulation".into(), components: pair, wires: wires(false), sets: paper_sets() },
        Loop { name: "PoseRegulationSensor".into(), components: sensed, wires: wires(true), sets: sensor_sets() },
    ];
    loops.iter().map(|l| l.write(dir)).collect()
}

/// Writes PoseRegulation<vehicle>.ssp next to each vehicle FMU in `dir`.
pub fn write_vehicles(dir: &Path, fmus: &[PathBuf]) -> Result<Vec<PathBuf>> {
    let regulator = find(fmus, "PoseRegulator.fmu")?;
    VEHICLES
        .iter()
        .map(|vehicle| {
            let components =
                vec![(REGULATOR_NAME, regulator.clone()), (PLANT_NAME, dir.join(format!("{vehicle}.fmu")))];
            let name = format!("PoseRegulation{vehicle}");
            Loop { name, components, wires: wires(false), sets: vehicle_sets() }.write(dir)
        })
        .collect()
}
