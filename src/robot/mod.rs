//! Layer 2, the robot model: the perturbed unicycle (the plant) with its actuators and
//! wheels, the virtual point at distance l from its axle with the input matrix M, and
//! the pose sensor. Imports numerics only.

pub mod actuators;
pub mod command;
pub mod limits;
pub mod plant;
pub mod sensor;
pub mod virtual_point;
pub mod wheels;
