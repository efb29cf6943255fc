//! Layer 1, numerics and geometry: the transcendental functions (the same bits on every
//! platform), the one integrator, peak search, plane vectors, poses and angles, small
//! matrices, and seeded random numbers. Imports nothing of the crate.

pub mod geometry;
pub mod math;
pub mod matrix;
pub mod ode;
pub mod peak;
pub mod random;
