//! The velocities a differential drive is commanded, and limits where 0 means none.

use serde::{Deserialize, Serialize};

/// Commanded velocities w = (v, omega): m/s and rad/s.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Command {
    pub v: f64,
    pub omega: f64,
}

/// A limit where 0 means none.
pub fn limit(value: f64) -> Option<f64> {
    (value > 0.0).then_some(value)
}
