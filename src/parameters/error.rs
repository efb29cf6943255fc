//! The one error type of the crate's checked entry points: bad configuration and the
//! planning failures (METHOD.md section 10). Every message names the cause and what to
//! change.

use crate::parameters::codes::describe;
use crate::parameters::course::Entry;
use crate::parameters::table::{Kind, Parameter};
use crate::planning::error::Error as PlanError;
use std::fmt;

/// Why configuring or planning failed.
#[derive(Clone, Debug, PartialEq)]
pub enum Error {
    /// A parameter breaks its rule.
    InvalidParameter { parameter: Parameter, value: f64 },
    /// An enumeration code outside its choices.
    InvalidOption { parameter: Parameter, value: i64 },
    /// A real number given to an enumeration or an integer.
    NotReal { parameter: Parameter },
    /// Text that does not parse as the parameter's value.
    NotANumber { parameter: Parameter, text: String },
    /// A bad entry of a text parameter.
    InvalidEntry { parameter: Parameter, entry: Entry },
    /// A number given to a text parameter, or text to a number.
    NotText { parameter: Parameter },
    /// The run's stop time is not after its start time.
    EmptyRun { start_time: f64, stop_time: f64 },
    /// Waypoints given to the stabiliser, which plans nothing.
    WaypointsUnplanned,
    /// Obstacles given to the stabiliser, which plans nothing to keep clear of them.
    ObstaclesUnplanned,
    /// Values the time law cannot run with.
    TimeLaw(Conflict),
    /// No plan could be made.
    Plan(PlanError),
}

/// A combination of tau, time_law, the planner and the limits that makes no plan.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Conflict {
    /// tau = 0 (as early as the limits allow) with a time law other than the shaped one.
    EarliestUnshaped,
    /// The shaped law without a limit on the speed along the path.
    ShapedUnbounded,
    /// The shaped law for the paper's planner's paths of the controlled point.
    ShapedControlledPoint,
}

impl fmt::Display for Conflict {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            Conflict::EarliestUnshaped => {
                "tau = 0 (arrive as early as the limits allow) needs time_law = 2 (shaped by the limits): the \
                 quintic and linear laws take the arrival time as given; set tau > 0 or time_law = 2"
            }
            Conflict::ShapedUnbounded => {
                "time_law = 2 (shaped by the limits) needs a limit on the speed along the path: v_max, a_max or \
                 wheel_speed_max (omega_max and alpha_max do not bound a straight path), and so does tau = 0"
            }
            Conflict::ShapedControlledPoint => {
                "time_law = 2 (shaped by the limits) shapes the motion of the axle along its path; the paper's \
                 planner (planner = 0) plans the path of the controlled point, whose v and omega follow from the \
                 heading's zero dynamics: use planner = 1, the tracker (controller = 3) or time_law 0 or 1"
            }
        })
    }
}

impl From<PlanError> for Error {
    fn from(e: PlanError) -> Self {
        Error::Plan(e)
    }
}

impl fmt::Display for Error {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match *self {
            Error::InvalidParameter { parameter, value } => {
                write!(f, "invalid parameter {} = {value}: it must be {}", parameter.name(), parameter.admitted())
            }
            Error::InvalidOption { parameter, value } => {
                let allowed = match parameter.kind() {
                    Kind::Choice { choices } => describe(choices),
                    Kind::Real { .. } | Kind::Integer { .. } | Kind::Text { .. } => "numbers, not codes".into(),
                };
                write!(f, "invalid option {} = {value}: allowed are {allowed}", parameter.name())
            }
            Error::NotReal { parameter } => match parameter.kind() {
                Kind::Integer { .. } => {
                    write!(f, "{} is an integer: set it as one, not as a real number", parameter.name())
                }
                Kind::Text { .. } => write!(f, "{} is a text: set it as a String", parameter.name()),
                _ => write!(f, "{} is an enumeration: set it by its code, not a real number", parameter.name()),
            },
            Error::NotANumber { parameter, ref text } => {
                write!(f, "{} = '{text}' is not a number", parameter.name())
            }
            Error::InvalidEntry { parameter, ref entry } => write!(f, "{} {entry}", parameter.name()),
            Error::NotText { parameter } => {
                write!(f, "{} is a number: set it as one, not as a text", parameter.name())
            }
            Error::EmptyRun { start_time, stop_time } => {
                write!(f, "the stop time {stop_time} s must be after the start time {start_time} s")
            }
            Error::WaypointsUnplanned => write!(
                f,
                "waypoints need a controller that follows a plan (PIC, STC or the tracker): the stabiliser \
                 (controller 4) steers to the goal without one"
            ),
            Error::ObstaclesUnplanned => write!(
                f,
                "obstacles need a controller that follows a plan (PIC, STC or the tracker): the stabiliser \
                 (controller 4) steers straight to the goal, with no path to keep clear of them"
            ),
            Error::TimeLaw(ref conflict) => write!(f, "{conflict}"),
            Error::Plan(ref e) => write!(f, "{e}"),
        }
    }
}

impl std::error::Error for Error {}
