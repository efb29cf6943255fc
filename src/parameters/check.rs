//! Values checked against their parameters' rules, and the checked entry points of the
//! crate: the layers below take their values as they are, these refuse what a rule
//! refuses before planning or running anything.

use crate::numerics::geometry::Pose;
use crate::parameters::error::{Conflict, Error};
use crate::parameters::table::{Access, Kind, Param, Parameter, MEASURED_POSE, PLANT, PUSH, REGULATOR, RUN, SENSOR};
use crate::planning::options::PlannerKind;
use crate::planning::planner::{self, Plan};
use crate::planning::reference::TimeLaw;
use crate::runtime::config::Config;
use crate::runtime::regulator::Regulator;
use crate::runtime::sim::{self, Outcome, Scenario};

impl Parameter {
    /// `Ok(value)` when the value obeys the parameter's rule.
    pub fn check(self, value: f64) -> Result<f64, Error> {
        match self.rule() {
            Some(rule) if rule.admits(value) => Ok(value),
            Some(_) => Err(Error::InvalidParameter { parameter: self, value }),
            None => Err(Error::NotReal { parameter: self }),
        }
    }
}

impl<S> Param<S> {
    /// Sets a Real parameter if its rule admits the value.
    pub fn set_real(&self, s: &mut S, value: f64) -> Result<(), Error> {
        match self.access {
            Access::Real { set, .. } => {
                set(s, self.parameter.check(value)?);
                Ok(())
            }
            Access::Choice { .. } | Access::Integer { .. } | Access::Text { .. } => {
                Err(Error::NotReal { parameter: self.parameter })
            }
        }
    }

    /// Sets an enumeration parameter from its code.
    pub fn set_code(&self, s: &mut S, code: i32) -> Result<(), Error> {
        let invalid = Error::InvalidOption { parameter: self.parameter, value: code.into() };
        match self.access {
            Access::Choice { set, .. } => set(s, code).ok_or(invalid),
            Access::Real { .. } | Access::Integer { .. } | Access::Text { .. } => Err(invalid),
        }
    }

    /// Sets an Integer parameter if it lies in its range.
    pub fn set_integer(&self, s: &mut S, value: i32) -> Result<(), Error> {
        match (self.parameter.kind(), &self.access) {
            (Kind::Integer { min, max }, &Access::Integer { set, .. }) if (min..=max).contains(&value) => {
                set(s, value);
                Ok(())
            }
            _ => Err(Error::InvalidParameter { parameter: self.parameter, value: value.into() }),
        }
    }

    /// Sets a text parameter from its text (`parameters::course`); a bad entry changes nothing.
    pub fn set_text(&self, s: &mut S, text: &str) -> Result<(), Error> {
        match self.access {
            Access::Text { set, .. } => {
                set(s, text).map_err(|entry| Error::InvalidEntry { parameter: self.parameter, entry })
            }
            _ => Err(Error::NotText { parameter: self.parameter }),
        }
    }

    /// Sets the parameter from text, as the command line gives it.
    pub fn parse(&self, s: &mut S, text: &str) -> Result<(), Error> {
        let not_a_number = || Error::NotANumber { parameter: self.parameter, text: text.to_string() };
        match self.access {
            Access::Real { .. } => self.set_real(s, text.trim().parse().map_err(|_| not_a_number())?),
            Access::Choice { .. } => self.set_code(s, text.trim().parse().map_err(|_| not_a_number())?),
            Access::Integer { .. } => self.set_integer(s, text.trim().parse().map_err(|_| not_a_number())?),
            Access::Text { .. } => self.set_text(s, text),
        }
    }

    /// Whether the value held in `s` obeys the rule.
    pub fn check(&self, s: &S) -> Result<(), Error> {
        match self.access {
            Access::Real { get, .. } => self.parameter.check(get(s)).map(|_| ()),
            Access::Choice { .. } => Ok(()), // a typed enumeration holds no invalid value
            Access::Integer { get, .. } => match self.parameter.kind() {
                Kind::Integer { min, max } if (min..=max).contains(&get(s)) => Ok(()),
                _ => Err(Error::InvalidParameter { parameter: self.parameter, value: get(s).into() }),
            },
            Access::Text { check, .. } => {
                check(s).map_err(|entry| Error::InvalidEntry { parameter: self.parameter, entry })
            }
        }
    }
}

/// Checks every parameter of a group held in `s`.
pub fn validate<S>(table: &[Param<S>], s: &S) -> Result<(), Error> {
    table.iter().try_for_each(|p| p.check(s))
}

/// Checks the regulator's parameters, a start pose and a start time t0 (s); waypoints
/// and obstacles need a controller that plans (the waypoints' times are the route's to
/// check: `plan_route`).
fn validate_start(config: &Config, start: &Pose, t0: f64) -> Result<(), Error> {
    validate(MEASURED_POSE, start)?;
    validate(REGULATOR, config)?;
    if !config.controller.plans() && !config.course.waypoints.is_empty() {
        return Err(Error::WaypointsUnplanned);
    }
    if !config.controller.plans() && !config.course.obstacles.is_empty() {
        return Err(Error::ObstaclesUnplanned);
    }
    check_time_law(config).map_err(Error::TimeLaw)?;
    Parameter::StartTime.check(t0).map(|_| ())
}

/// Whether the time law can run with tau, the planner and the limits: tau = 0 only with
/// the shaped law, which needs a limit that bounds the speed along every path (omega and
/// its rate leave a straight one free) and shapes axle paths only (the paper's planner
/// shapes the controlled point's for PIC and STC).
pub fn check_time_law(config: &Config) -> Result<(), Conflict> {
    let (options, shaped) = (&config.planner, config.planner.time_law == TimeLaw::Shaped);
    let limits = &options.limits;
    let bounded = [limits.v_max, limits.a_max, limits.wheel_speed_max].iter().any(|&x| x > 0.0);
    if config.tau == 0.0 && !shaped {
        Err(Conflict::EarliestUnshaped)
    } else if shaped && !bounded {
        Err(Conflict::ShapedUnbounded)
    } else if shaped && options.kind == PlannerKind::Paper && config.controller.steers_virtual_point() {
        Err(Conflict::ShapedControlledPoint)
    } else {
        Ok(())
    }
}

/// Plans from `start` at time `t0` to `config.goal`, arriving `config.tau` seconds after
/// `t0` (with tau = 0 as early as the limits allow), once every value is checked.
pub fn plan(start: Pose, config: &Config, t0: f64) -> Result<Plan, Error> {
    validate_start(config, &start, t0)?;
    Ok(planner::plan(&config.request(start, t0))?)
}

/// The regulator of `config` from `start` at `t0` (with the plans of its route's legs,
/// if its controller follows one), once every value is checked.
pub fn start(config: &Config, start: Pose, t0: f64) -> Result<(Regulator, Vec<Plan>), Error> {
    validate_start(config, &start, t0)?;
    Ok(Regulator::start(config, start, t0)?)
}

/// Runs the native closed loop of `scenario` once the run, the plant, the sensor, the
/// pushes and the regulator are checked: a run of at least one step, every value within its rule.
pub fn simulate(scenario: &Scenario) -> Result<Outcome, Error> {
    validate(RUN, scenario)?;
    validate(PLANT, &scenario.plant)?;
    validate(SENSOR, &scenario.sensor)?;
    for push in &scenario.pushes {
        validate(PUSH, push)?;
    }
    // a goal change's values obey the goal's and tau's rules, its time the start time's
    for change in &scenario.goal_changes {
        let changed = Config { goal: change.goal, tau: change.tau, ..scenario.config.clone() };
        validate(REGULATOR, &changed)?;
        Parameter::StartTime.check(change.t)?;
    }
    if scenario.steps() < 1.0 {
        return Err(Error::EmptyRun { start_time: scenario.start_time, stop_time: scenario.stop_time });
    }
    validate_start(&scenario.config, &scenario.start, scenario.start_time)?;
    Ok(sim::run(scenario)?)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::control::controller::ControllerKind;
    use crate::parameters::table::Value;
    use crate::robot::plant::{Disturbance, Unicycle};

    #[test]
    fn tables_set_check_and_parse() {
        let mut config = Config::default();
        let l = REGULATOR.iter().find(|p| p.parameter == Parameter::L).unwrap();
        assert_eq!(l.parse(&mut config, "0.2"), Ok(()));
        assert_eq!(config.l, 0.2);
        let e = l.set_real(&mut config, 0.0).unwrap_err();
        assert_eq!(e.to_string(), "invalid parameter l = 0: it must be a number in [1e-4, 100] m");
        assert_eq!(config.l, 0.2, "a refused value changes nothing");
        assert!(matches!(l.parse(&mut config, "x"), Err(Error::NotANumber { .. })));
        let controller = &REGULATOR[0];
        controller.set_code(&mut config, 2).unwrap();
        assert_eq!(config.controller, ControllerKind::Stc);
        let e = controller.set_code(&mut config, 5).unwrap_err();
        assert_eq!(
            e.to_string(),
            "invalid option controller = 5: allowed are 1 PIC, 2 STC, 3 Kanayama tracker (baseline), 4 Aicardi \
             stabiliser (baseline)"
        );
        config.l = f64::NAN;
        assert!(matches!(validate(REGULATOR, &config), Err(Error::InvalidParameter { parameter: Parameter::L, .. })));
    }

    #[test]
    fn text_parameters_set_check_and_name_a_bad_entry() {
        let mut config = Config::default();
        let waypoints = REGULATOR.iter().find(|p| p.parameter == Parameter::Waypoints).unwrap();
        assert_eq!(waypoints.value(&config), Value::Text(String::new()));
        waypoints.parse(&mut config, "1,2,90,10;").unwrap();
        assert_eq!(waypoints.value(&config), Value::Text("1,2,90,10".into()));
        let e = waypoints.set_text(&mut config, "1,2,90,10; 1,2,x,5").unwrap_err();
        assert_eq!(e.to_string(), "waypoints entry 2 ('1,2,x,5'): theta_deg 'x' is not a number");
        assert_eq!(config.course.waypoints.len(), 1, "a refused text changes nothing");
        assert_eq!(waypoints.set_real(&mut config, 1.0), Err(Error::NotReal { parameter: Parameter::Waypoints }));
        let radius = REGULATOR.iter().find(|p| p.parameter == Parameter::RobotRadius).unwrap();
        assert!(radius.set_real(&mut config, -0.1).is_err());
        assert_eq!(radius.set_text(&mut config, "1"), Err(Error::NotText { parameter: Parameter::RobotRadius }));
        config.course.obstacles.push(crate::planning::course::Obstacle { centre: Default::default(), radius: 0.0 });
        assert_eq!(
            validate(REGULATOR, &config).unwrap_err().to_string(),
            "obstacles entry 1 ('0,0,0'): r = 0: it must be a number in (0, 1e6] m"
        );
    }

    #[test]
    fn rejects_bad_plant_parameters() {
        let bad = Unicycle { d2: Disturbance { frequency: -1.0, ..Default::default() }, ..Default::default() };
        assert_eq!(validate(PLANT, &bad), Err(Error::InvalidParameter { parameter: Parameter::D2Freq, value: -1.0 }));
        let bad = Unicycle { v_max: -1.0, ..Default::default() };
        assert!(matches!(
            validate(PLANT, &bad),
            Err(Error::InvalidParameter { parameter: Parameter::SaturationV, .. })
        ));
    }
}
