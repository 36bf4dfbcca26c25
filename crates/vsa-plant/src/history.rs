//! Recording a simulation.

use crate::{Plant, Result};

/// A recording of a simulation: time, link positions, tool position and total energy per sample.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct History {
    /// Sample times (s).
    pub time: Vec<f64>,
    /// Link positions per sample.
    pub q: Vec<Vec<f64>>,
    /// Tool positions (base frame, m) per sample.
    pub tool_position: Vec<[f64; 3]>,
    /// Total energy per sample (J), see [`Plant::energy`].
    pub energy: Vec<f64>,
}

impl History {
    /// Appends the plant's current state.
    pub fn record(&mut self, plant: &mut Plant<'_>) -> Result<()> {
        let p = plant.tool_pose()?.translation.vector;
        let e = plant.energy()?;
        let s = plant.state();
        self.time.push(s.time);
        self.q.push(s.q.clone());
        self.tool_position.push([p.x, p.y, p.z]);
        self.energy.push(e);
        Ok(())
    }
}
