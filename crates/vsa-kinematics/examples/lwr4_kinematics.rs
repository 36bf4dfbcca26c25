//! Load the LWR4 fixture from its URDF, evaluate FK, the Jacobian and its nullspace, then solve IK.
//!
//! Run with `cargo run -p vsa-kinematics --example lwr4_kinematics`.

use vsa_kinematics::{
    Chain, IkOptions, JacobianFrame, RankTolerance, SvdWorkspace, TaskSpace, compute_jacobian,
    forward_kinematics, solve_ik,
};

fn main() -> Result<(), vsa_kinematics::KinematicsError> {
    let urdf = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../fixtures/robots/lwr4.urdf"
    );
    let arm = Chain::from_urdf_file(urdf, None, "lwr_flange")?;
    println!(
        "{}: {} joints {:?}",
        arm.name(),
        arm.dof(),
        arm.joint_names()
    );

    let mut data = arm.new_data();
    let q = [0.1, 0.5, -0.2, -1.2, 0.3, 0.8, 0.0];
    let j = compute_jacobian(&arm, &mut data, &q, JacobianFrame::WorldAligned)?;
    let jt = TaskSpace::SPATIAL.jacobian(j);
    let tool = *data.tool_pose();
    println!("tool position {:.4?} m", tool.translation.vector.as_slice());

    let mut svd = SvdWorkspace::new(6, 7);
    svd.decompose(&jt)?;
    println!("singular values {:.4?}", svd.singular_values());
    println!(
        "self-motion direction {:.4?}",
        svd.nullspace(RankTolerance::Default).as_slice()
    );

    // IK back to the same pose from a perturbed seed.
    let mut seed: Vec<f64> = q.iter().map(|x| x + 0.2).collect();
    let report = solve_ik(&arm, &mut data, &tool, &mut seed, &IkOptions::default())?;
    let back = forward_kinematics(&arm, &mut data, &seed)?;
    println!(
        "IK: {} iterations, position error {:.1e} m, rotation error {:.1e} rad, |p - p_d| = {:.1e} m",
        report.iterations,
        report.position_error,
        report.rotation_error,
        (back.translation.vector - tool.translation.vector).norm()
    );
    Ok(())
}
