//! Layer 5, run time: the regulator that composes a plan and a controller
//! (`regulator`; what it is configured with, `config`; its route's legs and run-in,
//! `legs`; the end of its run, `settling`), and the native closed loop of regulator and
//! plant (`sim`). Imports every layer below.

pub mod config;
pub mod legs;
pub mod regulator;
pub mod settling;
pub mod sim;
