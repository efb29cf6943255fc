//! Pose regulation of a differential-drive robot in a user-chosen time, after
//! H. M. Becerra, J. A. Colunga, J. G. Romero (Int. J. Adv. Robotic Systems, 2018).
//!
//! An offline planner picks, among parabolic and cubic candidates, the path whose
//! tangent leads the heading to the goal orientation; a robust tracker (PIC or STC)
//! drives a virtual point at distance `l` from the axle along it, arriving at `tau`.
//! The mathematics and the paper's scenarios are in METHOD.md (shared with the project);
//! the names of the math (`tau`, `kp`, `z_d`, ...) are used as they are there.
//!
//! The method only, in layers that import downwards: `numerics` (and geometry), `robot`,
//! `planning`, `control`, `runtime` (the regulator and the native closed loop), and on
//! top `parameters` (the records, codes, errors and the checked entry points re-exported
//! here). Pure Rust: no FFI, no unsafe, no I/O, and the same bits on every platform.

#![forbid(unsafe_code)]

pub mod control;
pub mod numerics;
pub mod parameters;
pub mod planning;
pub mod robot;
pub mod runtime;

pub use control::controller::{Controller, ControllerKind, GainSet, Gains};
pub use control::estimator::{Estimator, EstimatorSpec};
pub use numerics::geometry::{Direction, Pose, Vec2};
pub use parameters::check::{plan, simulate, start};
pub use parameters::codes::Enumeration;
pub use parameters::error::Error;
pub use parameters::table::Parameter;
pub use planning::candidate::{Assessed, Candidate};
pub use planning::options::{DirectionMode, Options, PlannerKind, Target};
pub use planning::path::Family;
pub use planning::planner::Plan;
pub use planning::reference::TimeLaw;
pub use robot::command::Command;
pub use robot::limits::Limits;
pub use robot::plant::{Disturbance, Motion, Unicycle, PAPER_START};
pub use robot::sensor::{Reading, Sampler, Sensor};
pub use runtime::config::{Config, Replanning};
pub use runtime::regulator::Regulator;
pub use runtime::sim::{Outcome, Push, Scenario};
