//! Layer 3, planning: the four candidate families (`path`), the reference they become in
//! time with its time law and nominal peaks (`reference`), the candidates' assessment and
//! cost (`candidate`), the planner that picks one (`planner`) and the route of legs
//! through waypoints (`route`). Imports numerics and the robot model.

pub mod candidate;
pub mod course;
pub mod error;
pub mod options;
pub mod path;
pub mod planner;
pub mod reference;
pub mod route;
