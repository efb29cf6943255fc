//! Layer 4, control: the robust trackers PIC and STC (METHOD.md 4), the two baselines of
//! section 13, the sample they read, and the pose estimate (an EKF) for a late, held,
//! noisy pose sensor, and the online identification of a vehicle that is no ideal
//! unicycle. Imports numerics and the robot model.

pub mod baseline;
pub mod controller;
pub mod ekf;
pub mod estimator;
pub mod identification;
pub mod sample;
