//! One record per user-settable parameter: its name, description, unit, rule and its
//! place in the core's structs. The FMUs' variable tables and model descriptions, the
//! command line and the error messages all come from these tables; a parameter is
//! declared nowhere else. Setting and checking values is `check`'s.

use crate::control::controller::ControllerKind;
use crate::control::identification::Identification;
use crate::numerics::geometry::Pose;
use crate::parameters::codes::{describe, Enumeration};
use crate::parameters::course::{Entry, Text};
use crate::parameters::rule::Rule;
use crate::planning::course::{Obstacle, Waypoint};
use crate::planning::options::{DirectionMode, PlannerKind, Target};
use crate::planning::reference::TimeLaw;
use crate::robot::plant::Unicycle;
use crate::robot::sensor::Sensor;
use crate::runtime::config::Config;
use crate::runtime::sim::{Push, Scenario};

/// What kind of value a parameter takes.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Kind {
    Real {
        unit: &'static str,
        display_unit: Option<&'static str>,
        rule: Rule,
    },
    /// An enumeration set by its code.
    Choice {
        choices: &'static [(i32, &'static str)],
    },
    /// An integer in [min, max].
    Integer {
        min: i32,
        max: i32,
    },
    /// Text: entries of the shape `format` ("x,y,r") separated by ';' (`course`).
    Text {
        format: &'static str,
    },
}

/// How a table entry reads and writes its value in the group's struct `S`.
pub enum Access<S> {
    Real {
        get: fn(&S) -> f64,
        set: fn(&mut S, f64),
    },
    Choice {
        get: fn(&S) -> i32,
        set: fn(&mut S, i32) -> Option<()>,
    },
    Integer {
        get: fn(&S) -> i32,
        set: fn(&mut S, i32),
    },
    /// `get` gives the canonical text, `set` parses it, `check` checks a value made in code.
    Text {
        get: fn(&S) -> String,
        set: fn(&mut S, &str) -> Result<(), Entry>,
        check: fn(&S) -> Result<(), Entry>,
    },
}

/// A parameter's value as `Param::value` reads it.
#[derive(Clone, Debug, PartialEq)]
pub enum Value {
    Real(f64),
    /// An enumeration's code.
    Code(i32),
    Integer(i32),
    /// The canonical text.
    Text(String),
}

/// A parameter and where it lives in `S`.
pub struct Param<S: 'static> {
    pub parameter: Parameter,
    pub access: Access<S>,
}

impl<S> Param<S> {
    /// The value held in `s`.
    pub fn value(&self, s: &S) -> Value {
        match self.access {
            Access::Real { get, .. } => Value::Real(get(s)),
            Access::Choice { get, .. } => Value::Code(get(s)),
            Access::Integer { get, .. } => Value::Integer(get(s)),
            Access::Text { get, .. } => Value::Text(get(s)),
        }
    }
}

macro_rules! kind {
    (real($unit:literal, $rule:ident)) => {
        Kind::Real { unit: $unit, display_unit: None, rule: Rule::$rule }
    };
    (real($unit:literal, $rule:ident, $display:literal)) => {
        Kind::Real { unit: $unit, display_unit: Some($display), rule: Rule::$rule }
    };
    (choice($ty:ty)) => {
        Kind::Choice { choices: <$ty as Enumeration>::CHOICES }
    };
    (integer($min:expr, $max:expr)) => {
        Kind::Integer { min: $min, max: $max }
    };
    (text($ty:ty)) => {
        Kind::Text { format: <$ty as Text>::FORMAT }
    };
}

macro_rules! access {
    ($s:ty, real $($field:ident).+) => {
        Access::Real { get: |s: &$s| s.$($field).+, set: |s: &mut $s, v| s.$($field).+ = v }
    };
    ($s:ty, choice $($field:ident).+) => {
        Access::Choice {
            get: |s: &$s| s.$($field).+.code(),
            set: |s: &mut $s, code| Some(s.$($field).+ = Enumeration::from_code(code)?),
        }
    };
    ($s:ty, integer $($field:ident).+) => {
        Access::Integer { get: |s: &$s| s.$($field).+, set: |s: &mut $s, v| s.$($field).+ = v }
    };
    ($s:ty, text $($field:ident).+) => {
        Access::Text {
            get: |s: &$s| s.$($field).+.format(),
            set: |s: &mut $s, text| Ok(s.$($field).+ = Text::parse(text)?),
            check: |s: &$s| s.$($field).+.check(),
        }
    };
}

macro_rules! parameters {
    ($(
        $(#[$doc:meta])*
        $group:ident: $s:ty {
            $($variant:ident $name:literal: $kind:ident($($args:tt)*) = $($field:ident).+, $description:literal;)+
        }
    )+) => {
        /// Every parameter a user can set, named as in the FMUs and the command-line tool.
        #[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
        pub enum Parameter {
            $($($variant,)+)+
        }

        impl Parameter {
            /// The name users set it by.
            pub fn name(self) -> &'static str {
                match self {
                    $($(Parameter::$variant => $name,)+)+
                }
            }
            /// What it is, without the admitted range (see `description`).
            pub fn meaning(self) -> &'static str {
                match self {
                    $($(Parameter::$variant => $description,)+)+
                }
            }
            pub fn kind(self) -> Kind {
                match self {
                    $($(Parameter::$variant => kind!($kind($($args)*)),)+)+
                }
            }
        }

        $(
            $(#[$doc])*
            pub const $group: &[Param<$s>] = &[
                $(Param { parameter: Parameter::$variant, access: access!($s, $kind $($field).+) },)+
            ];
        )+
    };
}

parameters! {
    /// PoseRegulator's parameters, in the FMU's order.
    REGULATOR: Config {
        Controller "controller": choice(ControllerKind) = controller, "Controller";
        Planner "planner": choice(PlannerKind) = planner.kind, "Planner";
        Kp "kp": real("1/s", GAIN) = gains.kp, "PIC proportional gain";
        Ki "ki": real("1/s2", GAIN) = gains.ki, "PIC integral gain";
        K1 "k1": real("", GAIN) = gains.k1, "STC gain k1 (m^1/2/s)";
        K2 "k2": real("", GAIN) = gains.k2, "STC gain k2 (m/s2)";
        Kx "kx": real("1/s", GAIN) = gains.kx, "Tracker gain K_x (Kanayama)";
        Ky "ky": real("1/m2", GAIN) = gains.ky, "Tracker gain K_y (Kanayama)";
        Ktheta "ktheta": real("1/m", GAIN) = gains.ktheta, "Tracker gain K_theta (Kanayama)";
        Gamma "gamma": real("1/s", GAIN) = gains.gamma, "Stabiliser gain gamma (Aicardi)";
        KAlpha "k_alpha": real("1/s", GAIN) = gains.k_alpha, "Stabiliser gain k on alpha (Aicardi)";
        HTheta "h_theta": real("1", GAIN) = gains.h_theta, "Stabiliser weight h of the goal-heading error (Aicardi)";
        L "l": real("m", OFFSET) = l, "Distance of the virtual point from the axle";
        Tau "tau": real("s", ARRIVAL) = tau,
            "Arrival time after the start time, 0 = as early as the limits allow (time_law 2)";
        XGoal "x_goal": real("m", POSITION) = goal.x, "Goal x";
        YGoal "y_goal": real("m", POSITION) = goal.y, "Goal y";
        ThetaGoal "theta_goal": real("rad", ANGLE, "deg") = goal.theta, "Goal heading";
        DirectionMode "direction_mode": choice(DirectionMode) = planner.direction_mode, "Motion direction";
        Target "target": choice(Target) = planner.target, "Point that ends on the goal";
        TimeLaw "time_law": choice(TimeLaw) = planner.time_law, "Time law of the reference";
        PhiStep "phi_step": real("rad", PHI_STEP, "deg") = planner.phi_step, "Step of the cubics' start-angle grid";
        Lookahead "lookahead": real("1", FRACTION) = planner.lookahead,
            "Fraction of the path left where the slope error is taken";
        LengthFactor "length_factor": real("1", LENGTH_FACTOR) = planner.length_factor,
            "Longest admissible path over the straight distance";
        VMax "v_max": real("m/s", LIMIT) = planner.limits.v_max,
            "Limit of |v|: the commands keep within it, the plan within 80 %, 0 = none";
        OmegaMax "omega_max": real("rad/s", LIMIT) = planner.limits.omega_max,
            "Limit of |omega|: the commands keep within it, the plan within 80 %, 0 = none";
        WheelRadius "wheel_radius": real("m", DIMENSION) = wheels.radius, "Wheel radius, for omega_left and omega_right";
        Track "track": real("m", DIMENSION) = wheels.track,
            "Distance between the wheels, for omega_left and omega_right";
        AMax "a_max": real("m/s2", LIMIT) = planner.limits.a_max,
            "Limit of |dv/dt|: the commands change within it per step, the plan within 80 %, 0 = none";
        OmegaRateMax "alpha_max": real("rad/s2", LIMIT) = planner.limits.alpha_max,
            "Limit of |d omega/dt|: the commands change within it per step, the plan within 80 %, 0 = none";
        WheelSpeedLimit "wheel_speed_max": real("rad/s", LIMIT) = planner.limits.wheel_speed_max,
            "Limit of both wheel speeds (v and omega scaled together): the commands keep within it, the plan \
             within 80 %, 0 = none";
        ReplanPeriod "replan_period": real("s", REPLAN_PERIOD) = replan.period,
            "Time between replans from the measured pose, 0 = never";
        ReplanError "replan_error": real("m", TRACKING_ERROR) = replan.error,
            "Tracking error that triggers a replan, 0 = never";
        PosePeriod "pose_period": real("s", PERIOD) = estimator.period,
            "Time between the pose inputs' samples (held in between), for the estimate, 0 = every point";
        PoseLatency "pose_latency": real("s", LATENCY) = estimator.latency,
            "Delay of the pose inputs behind the robot, for the estimate, 0 = none";
        PoseSigmaXy "pose_sigma_xy": real("m", NOISE) = estimator.sigma_xy,
            "Noise standard deviation of the x and y inputs, for the estimate, 0 = exact";
        PoseSigmaTheta "pose_sigma_theta": real("rad", ANGLE_NOISE, "deg") = estimator.sigma_theta,
            "Noise standard deviation of the theta input, for the estimate, 0 = exact";
        Identify "identify": choice(Identification) = identify,
            "Identify the point the vehicle turns about and its omega gain, and track with them once significant \
             (heading-exact planner); a vehicle so identified ends with a straight run-in and parks at the goal";
        Waypoints "waypoints": text(Vec<Waypoint>) = course.waypoints,
            "Poses to reach at their times before the goal (m, m, deg, absolute s; empty = none)";
        Obstacles "obstacles": text(Vec<Obstacle>) = course.obstacles,
            "Round obstacles the robot's circle keeps clear of (centre m, radius m; empty = none)";
        RobotRadius "robot_radius": real("m", ROBOT_RADIUS) = course.robot_radius,
            "Radius of the robot's circle about the axle centre, for the obstacles, 0 = a point";
    }
    /// The measured pose PoseRegulator plans from and tracks with (its inputs).
    MEASURED_POSE: Pose {
        X "x": real("m", POSITION) = x, "Measured x of the axle centre";
        Y "y": real("m", POSITION) = y, "Measured y of the axle centre";
        Theta "theta": real("rad", ANGLE, "deg") = theta, "Measured heading";
    }
    /// The Unicycle's start pose.
    START_POSE: Pose {
        X0 "x0": real("m", POSITION) = x, "Initial x";
        Y0 "y0": real("m", POSITION) = y, "Initial y";
        Theta0 "theta0": real("rad", ANGLE, "deg") = theta, "Initial heading";
    }
    /// The Unicycle's parameters, in the FMU's order.
    PLANT: Unicycle {
        D1 "d1": real("m/s", DISTURBANCE) = d1.offset, "Constant disturbance on v";
        D2 "d2": real("rad/s", DISTURBANCE) = d2.offset, "Constant disturbance on omega";
        D1Amp "d1_amp": real("m/s", AMPLITUDE) = d1.amplitude, "Amplitude of the sinusoid added to d1";
        D1Freq "d1_freq": real("Hz", FREQUENCY) = d1.frequency, "Frequency of the sinusoid added to d1";
        D2Amp "d2_amp": real("rad/s", AMPLITUDE) = d2.amplitude, "Amplitude of the sinusoid added to d2";
        D2Freq "d2_freq": real("Hz", FREQUENCY) = d2.frequency, "Frequency of the sinusoid added to d2";
        SaturationV "v_max": real("m/s", LIMIT) = v_max, "Saturation of |v|, 0 = none";
        SaturationOmega "omega_max": real("rad/s", LIMIT) = omega_max, "Saturation of |omega|, 0 = none";
        LagV "lag_v": real("s", TIME_CONSTANT) = actuators.lag_v, "Time constant of the lag on v, 0 = none";
        LagOmega "lag_omega": real("s", TIME_CONSTANT) = actuators.lag_omega,
            "Time constant of the lag on omega, 0 = none";
        AccelMax "accel_max": real("m/s2", LIMIT) = actuators.accel_max, "Limit of |dv/dt|, 0 = none";
        AlphaMax "alpha_max": real("rad/s2", LIMIT) = actuators.alpha_max, "Limit of |d omega/dt|, 0 = none";
        PlantWheelRadius "wheel_radius": real("m", DIMENSION) = actuators.wheels.radius,
            "Wheel radius, for the wheel-speed saturation";
        PlantTrack "track": real("m", DIMENSION) = actuators.wheels.track,
            "Distance between the wheels, for the wheel-speed saturation";
        WheelSpeedMax "wheel_speed_max": real("rad/s", LIMIT) = actuators.wheel_speed_max,
            "Saturation of both wheel speeds (v and omega scaled together), 0 = none";
    }
    /// The native closed loop's time grid (the command line's run options).
    RUN: Scenario {
        StartTime "start_time": real("s", TIME) = start_time, "Start time t0";
        StopTime "stop_time": real("s", TIME) = stop_time, "Stop time";
        StepSize "step_size": real("s", STEP) = step_size, "Control and communication step";
    }
    /// The pose sensor's true pose (its inputs).
    TRUE_POSE: Pose {
        XTrue "x": real("m", POSITION) = x, "True x of the axle centre";
        YTrue "y": real("m", POSITION) = y, "True y of the axle centre";
        ThetaTrue "theta": real("rad", ANGLE, "deg") = theta, "True heading";
    }
    /// The pose sensor's parameters, in the FMU's order; the defaults are the ideal sensor.
    SENSOR: Sensor {
        SigmaXy "sigma_xy": real("m", NOISE) = sigma_xy, "Noise standard deviation per position axis";
        SigmaTheta "sigma_theta": real("rad", ANGLE_NOISE, "deg") = sigma_theta,
            "Noise standard deviation of the heading";
        Period "period": real("s", PERIOD) = period,
            "Time between samples, 0 = a sample at every communication point";
        Latency "latency": real("s", LATENCY) = latency, "Delay from a sample to its output";
        BiasX "bias_x": real("m", BIAS) = bias.x, "Bias added to x";
        BiasY "bias_y": real("m", BIAS) = bias.y, "Bias added to y";
        BiasTheta "bias_theta": real("rad", ANGLE_BIAS, "deg") = bias.theta, "Bias added to theta";
        Dropout "dropout": real("1", PROBABILITY) = dropout,
            "Probability that a sample is missed (the last value held)";
        Seed "seed": integer(0, i32::MAX) = seed, "Seed of the noise and dropout streams";
    }
    /// A push of the native closed loop.
    PUSH: Push {
        PushStart "push start": real("s", TIME) = start, "When the push begins";
        PushDuration "push duration": real("s", DURATION) = duration, "How long it lasts";
        PushVx "push_vx": real("m/s", PUSH) = velocity.x, "World-frame push velocity, x";
        PushVy "push_vy": real("m/s", PUSH) = velocity.y, "World-frame push velocity, y";
    }
}

/// The parameters that may also change between steps (FMI variability tunable): a model
/// that has one hears of its changes (`fmi2_export::Model::tuned`) and reacts. The goal
/// and its arrival: PoseRegulator plans to them from the pose at the change
/// (`Regulator::retarget`).
pub const TUNABLE: &[Parameter] = &[Parameter::XGoal, Parameter::YGoal, Parameter::ThetaGoal, Parameter::Tau];

impl Parameter {
    /// Whether it may change between steps (`TUNABLE`).
    pub fn tunable(self) -> bool {
        TUNABLE.contains(&self)
    }

    /// The description users read: the meaning, and the admitted choices or an open interval.
    pub fn description(self) -> String {
        let meaning = self.meaning();
        let range = match self.kind() {
            Kind::Choice { choices } => Some(describe(choices)),
            Kind::Real { unit, display_unit, rule } => rule.has_open_bound().then(|| match rule.or_zero {
                true => format!("0 or {}", rule.interval(unit, display_unit)),
                false => rule.interval(unit, display_unit),
            }),
            Kind::Integer { .. } => None,
            Kind::Text { format } => Some(format!("\"{format}; ...\"")),
        };
        match (meaning.is_empty(), range) {
            (_, None) => meaning.to_string(),
            (true, Some(range)) => range,
            (false, Some(range)) if matches!(self.kind(), Kind::Choice { .. } | Kind::Text { .. }) => {
                format!("{meaning}: {range}")
            }
            (false, Some(range)) => format!("{meaning}, {range}"),
        }
    }

    /// The rule of a Real parameter (an enumeration admits its codes only).
    pub fn rule(self) -> Option<Rule> {
        match self.kind() {
            Kind::Real { rule, .. } => Some(rule),
            Kind::Choice { .. } | Kind::Integer { .. } | Kind::Text { .. } => None,
        }
    }

    /// What an admitted value is, for error messages: "a number in [0.0001, 100] m".
    pub fn admitted(self) -> String {
        match self.kind() {
            Kind::Real { unit, display_unit, rule } => rule.admitted(unit, display_unit),
            Kind::Choice { choices } => format!("one of {}", describe(choices)),
            Kind::Integer { min, max } => format!("an integer in [{min}, {max}]"),
            Kind::Text { format } => format!("text of entries {format} separated by ';'"),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn descriptions_state_choices_and_open_bounds() {
        assert_eq!(
            Parameter::Controller.description(),
            "Controller: 1 PIC, 2 STC, 3 Kanayama tracker (baseline), 4 Aicardi stabiliser (baseline)"
        );
        assert_eq!(
            Parameter::TimeLaw.description(),
            "Time law of the reference: 0 quintic, 1 linear, 2 shaped by the limits (fastest within them, \
             stretched to tau)"
        );
        assert_eq!(Parameter::Theta.admitted(), "a number in [-1e6, 1e6] deg");
        assert_eq!(Parameter::L.description(), "Distance of the virtual point from the axle");
        assert_eq!(
            Parameter::Lookahead.description(),
            "Fraction of the path left where the slope error is taken, (0, 1)"
        );
        assert_eq!(Parameter::Lookahead.rule().unwrap().bounds(), (Some(0.0), Some(1.0)));
        assert_eq!(Parameter::PhiStep.admitted(), "a number in [2, 90] deg");
        assert_eq!(Parameter::L.admitted(), "a number in [1e-4, 100] m");
        assert_eq!(Parameter::XGoal.admitted(), "a number in [-1e6, 1e6] m");
        assert_eq!(
            Parameter::Obstacles.description(),
            "Round obstacles the robot's circle keeps clear of (centre m, radius m; empty = none): \"x,y,r; ...\""
        );
        assert_eq!(Parameter::Waypoints.admitted(), "text of entries x,y,theta_deg,t separated by ';'");
    }

    #[test]
    fn names_are_unique_within_a_group() {
        fn unique<S>(table: &[Param<S>]) {
            for (i, p) in table.iter().enumerate() {
                assert!(table[..i].iter().all(|q| q.parameter.name() != p.parameter.name()), "{:?}", p.parameter);
            }
        }
        unique(REGULATOR);
        unique(MEASURED_POSE);
        unique(START_POSE);
        unique(PLANT);
        unique(TRUE_POSE);
        unique(SENSOR);
        unique(RUN);
        unique(PUSH);
    }
}
