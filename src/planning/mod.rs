//! Layer 3, planning: the four candidate families (`path`), the reference they become in
//! time with its time law and nominal peaks (`reference`; the law shaped by the limits in
//! `profile`), the candidates' assessment and cost (`candidate`), the planner that picks
//! one (`planner`), the route of legs through waypoints (`route`), the obstacle check of
//! the robot's circle (`obstacles`) and the via-pose search around obstacles (`detour`).
//! Imports numerics and the robot model.

pub mod candidate;
pub mod course;
pub mod detour;
pub mod error;
pub mod obstacles;
pub mod options;
pub mod path;
pub mod planner;
pub mod profile;
pub mod reference;
pub mod route;
