//! Pose regulation of a differential-drive robot in a user-chosen time, after
//! H. M. Becerra, J. A. Colunga, J. G. Romero (Int. J. Adv. Robotic Systems, 2018).
//!
//! An offline planner picks, among parabolic and cubic candidates, the path whose
//! tangent leads the heading to the goal orientation; a robust tracker (PIC or STC)
//! drives a virtual point at distance `l` from the axle along it, arriving at `tau`.
//! The mathematics and the paper's scenarios are in METHOD.md (shared with the project);
//! the names of the math (`tau`, `kp`, `z_d`, ...) are used as they are there.
//!
//! Pure Rust: no FFI, no unsafe, no I/O, and the same bits on every platform (`math`).

#![forbid(unsafe_code)]

pub mod baseline;
pub mod codes;
pub mod comparison;
pub mod controller;
pub mod error;
pub mod geometry;
pub mod math;
pub mod ode;
pub mod paper;
pub mod parameters;
pub mod peak;
pub mod planner;
pub mod plant;
pub mod readme;
pub mod reference;
pub mod regulator;
pub mod sim;
pub mod suite;
pub mod virtual_point;

pub use codes::Enumeration;
pub use controller::{Controller, ControllerKind, GainSet, Gains};
pub use error::Error;
pub use geometry::{Direction, Pose, Vec2};
pub use parameters::Parameter;
pub use planner::path::Family;
pub use planner::{plan, Assessed, Candidate, DirectionMode, Options, Plan, PlannerKind, Target};
pub use plant::{Command, Disturbance, Unicycle};
pub use reference::TimeLaw;
pub use regulator::{Config, Regulator};
pub use sim::{simulate, Outcome, Push, Scenario};
