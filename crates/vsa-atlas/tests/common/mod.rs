//! Shared fixtures of the tests: the chains of `fixtures/robots` and the Table I task.

#![allow(dead_code, clippy::unwrap_used)]

use vsa_kinematics::{Chain, nalgebra::Rotation3, pose_from_xyz_rpy};
use vsa_nullspace::{StiffnessFrame, StiffnessTask};
use vsa_stiffness::{CartesianStiffness, JointStiffnessBounds, WeightMatrix};

/// A chain of `fixtures/robots`.
pub fn chain(file: &str) -> Chain {
    let path = format!(
        "{}/../../fixtures/robots/{file}",
        env!("CARGO_MANIFEST_DIR")
    );
    Chain::from_urdf_file(path, None, "lwr_flange").unwrap()
}

/// The 7-DoF arm.
pub fn lwr4() -> Chain {
    chain("lwr4.urdf")
}

/// The 10-DoF system: the arm on an x-y-yaw base (+-5 m, +-pi).
pub fn lwr4_on_base() -> Chain {
    chain("lwr4_on_base.urdf")
}

fn deg(v: [f64; 3]) -> [f64; 3] {
    v.map(f64::to_radians)
}

/// The desired stiffness of the Table I scenarios (fixtures/scenarios/*.toml) at `position`.
pub fn task(chain: &Chain, position: [f64; 3]) -> StiffnessTask {
    let axes = vsa_kinematics::rotation_from_rpy(deg([20.0, -30.0, 45.0]));
    StiffnessTask {
        pose: pose_from_xyz_rpy(position, deg([180.0, 0.0, 30.0])),
        stiffness: CartesianStiffness::from_principal_axes(
            &Rotation3::from_matrix_unchecked(*axes.matrix()),
            [2.0, 5.0, 10.0],
            [2.0, 5.0, 10.0],
        )
        .unwrap(),
        frame: StiffnessFrame::Tool,
        weights: WeightMatrix::paper_eq17(),
        bounds: JointStiffnessBounds::uniform(chain.dof(), 0.01, 100.0).unwrap(),
    }
}
