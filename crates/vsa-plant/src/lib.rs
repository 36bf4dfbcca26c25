//! # vsa-plant (planned)
//!
//! A simulated variable-stiffness-actuator robot: rigid-body dynamics of the chain, elastic transmissions with
//! adjustable stiffness, motor and stiffness-actuator dynamics, external wrenches and fixed-step integration.
//! See issue 5; nothing is implemented yet.
