//! The full posture + stiffness optimisation on the LWR4 fixture: sample the self-motion manifold of a tool
//! pose, pick representatives by farthest-point sampling, run a local search from each (both methods), keep
//! the best.
//!
//! Run with `cargo run --release -p vsa-nullspace --example posture_search`.

use nalgebra::{Rotation3, Unit, Vector3};
use vsa_kinematics::{Chain, forward_kinematics};
use vsa_nullspace::{OptimizeOptions, SearchMethod, StiffnessFrame, StiffnessTask, optimize};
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
    for method in [SearchMethod::paper(), SearchMethod::default()] {
        for n in [10, 100] {
            let t = std::time::Instant::now();
            let r = optimize(
                &arm,
                &task,
                &match method {
                    SearchMethod::Paper(_) => OptimizeOptions::paper(n),
                    SearchMethod::Analytic(_) => OptimizeOptions {
                        representatives: n,
                        ..OptimizeOptions::default()
                    },
                },
            )?;
            let evals: usize = r.searches.iter().map(|s| s.evaluations).sum();
            println!(
                "{:>8}, N = {n:>3}: best B = {:>9.3} (representative {}), {} evaluations, {:.1} ms",
                method.name(),
                r.best.objective,
                r.best_index,
                evals,
                t.elapsed().as_secs_f64() * 1e3
            );
        }
    }
    let r = optimize(&arm, &task, &OptimizeOptions::default())?;
    println!("q = {:.3?}\nk = {:.1?}", r.best.q, r.best.k);
    println!(
        "pose error {:.1e} m / {:.1e} rad, stopped: {:?}",
        r.best.position_error, r.best.rotation_error, r.best.stop
    );
    if let Some(e) = r.solution.errors {
        println!("error vector: {e:?}");
    }
    Ok(())
}
