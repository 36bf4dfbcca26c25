//! The paper's posture search on the LWR4 fixture: sample the self-motion manifold of a tool pose, pick
//! representatives by farthest-point sampling, run the finite-difference search from each, keep the best.
//!
//! Run with `cargo run --release -p vsa-nullspace --example posture_search`.

use nalgebra::{Rotation3, Unit, Vector3};
use vsa_kinematics::{Chain, forward_kinematics};
use vsa_nullspace::{
    Evaluator, LocalSearchOptions, StiffnessFrame, StiffnessTask, farthest_point_representatives,
    local_search_paper, sample_manifold,
};
use vsa_stiffness::{CartesianStiffness, JointStiffnessBounds, WeightMatrix};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let urdf = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../fixtures/robots/lwr4.urdf"
    );
    let arm = Chain::from_urdf_file(urdf, None, "lwr_flange")?;
    let mut data = arm.new_data();
    let pose = *forward_kinematics(&arm, &mut data, &[0.3, 0.8, -0.4, -1.3, 0.5, 0.9, -0.2])?;
    let axes = Rotation3::from_axis_angle(&Unit::new_normalize(Vector3::new(0.3, -0.5, 0.8)), 0.7);
    let task = StiffnessTask {
        pose,
        stiffness: CartesianStiffness::from_principal_axes(
            &axes,
            [500.0, 1500.0, 3000.0],
            [20.0, 60.0, 150.0],
        )?,
        frame: StiffnessFrame::Tool,
        weights: WeightMatrix::paper_eq17(),
        bounds: JointStiffnessBounds::uniform(7, 10.0, 1e4)?,
    };
    let samples = sample_manifold(&arm, &task.pose, 60, 7)?;
    let reps = farthest_point_representatives(&samples, 10)?;
    let mut eval = Evaluator::new(&arm, &task)?;
    let mut best: Option<vsa_nullspace::LocalSearchResult> = None;
    for &i in &reps {
        let r = local_search_paper(&mut eval, &samples[i], &LocalSearchOptions::default())?;
        println!(
            "representative {i:>2}: B {:>10.2} -> {:>10.2} ({} iterations)",
            r.start_objective, r.objective, r.iterations
        );
        if best.as_ref().is_none_or(|b| r.objective < b.objective) {
            best = Some(r);
        }
    }
    if let Some(b) = best {
        println!(
            "best B = {:.2} at q = {:.3?}, k = {:.1?}",
            b.objective, b.q, b.k
        );
        println!(
            "pose error {:.1e} m / {:.1e} rad",
            b.position_error, b.rotation_error
        );
    }
    Ok(())
}
