//! The command a controller produces and an actuator (the simulator of `vsa-plant`, or a driver for real
//! joints) executes.

/// What the actuators execute (per joint) until the next command: spring equilibrium (motor position
/// command), stiffness command, and an extra torque in parallel to the spring.
#[derive(Debug, Clone, PartialEq)]
pub struct ActuatorCommand {
    /// Motor position commands `theta_cmd` (rad or m).
    pub equilibrium: Vec<f64>,
    /// Stiffness commands (an actuator clamps them to its range).
    pub stiffness: Vec<f64>,
    /// Extra joint torques (Nm or N), held constant until the next command.
    pub torque: Vec<f64>,
    /// Optional software stiffness `K_s` (n x n, row-major; empty for none): adds `K_s (theta_cmd - q)` to
    /// the joint torques at the joint rate (a low-level joint controller evaluates it with the current `q`).
    pub coupling: Vec<f64>,
}

impl ActuatorCommand {
    /// Hold `q` with stiffness `k`, no extra torque and no software stiffness.
    pub fn hold(q: &[f64], k: &[f64]) -> Self {
        ActuatorCommand {
            equilibrium: q.to_vec(),
            stiffness: k.to_vec(),
            torque: vec![0.0; q.len()],
            coupling: Vec::new(),
        }
    }
}
