//! Best joint stiffness for the LWR4 fixture at one posture: compares the baselines with the bounded optimum.
//!
//! Run with `cargo run --release -p vsa-stiffness --example best_stiffness`.

use nalgebra::{Rotation3, Unit, Vector3};
use vsa_kinematics::{Chain, JacobianFrame, TaskSpace, compute_jacobian};
use vsa_stiffness::{
    CartesianStiffness, JointStiffnessBounds, SolveMethod, SolveOptions, StiffnessSolver,
    WeightMatrix, cartesian_stiffness, diagonal_baseline,
};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let urdf = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../fixtures/robots/lwr4.urdf"
    );
    let arm = Chain::from_urdf_file(urdf, None, "lwr_flange")?;
    let mut data = arm.new_data();
    let q = [0.3, 0.8, -0.4, -1.3, 0.5, 0.9, -0.2];
    let j =
        TaskSpace::SPATIAL.jacobian(compute_jacobian(&arm, &mut data, &q, JacobianFrame::Tool)?);

    // Desired: principal axes rotated 0.7 rad about (0.3, -0.5, 0.8); 500/1500/3000 N/m, 20/60/150 Nm/rad.
    let axes = Rotation3::from_axis_angle(&Unit::new_normalize(Vector3::new(0.3, -0.5, 0.8)), 0.7);
    let target = CartesianStiffness::from_principal_axes(
        &axes,
        [500.0, 1500.0, 3000.0],
        [20.0, 60.0, 150.0],
    )?;
    let g = WeightMatrix::paper_eq17();
    let bounds = JointStiffnessBounds::uniform(7, 10.0, 1e4)?;

    let diag: Vec<f64> = diagonal_baseline(&j, &target)?
        .iter()
        .map(|k| k.clamp(10.0, 1e4))
        .collect();
    let kc = cartesian_stiffness(&j, &diag)?;
    println!(
        "diag(J^T K J) baseline (clamped): objective {:.3}",
        g.norm(&(kc.matrix() - target.matrix()))?
    );

    let mut solver = StiffnessSolver::new();
    for method in [
        SolveMethod::ComplianceFit,
        SolveMethod::Local,
        SolveMethod::Global,
    ] {
        let sol = solver.solve(
            &j,
            &target,
            &g,
            &bounds,
            &SolveOptions {
                method,
                ..SolveOptions::default()
            },
        )?;
        println!(
            "{:?}: objective {:.3}, {} iterations, {} evaluations, {} starts, stop {:?}, KKT {:.1e}",
            sol.method,
            sol.objective,
            sol.iterations,
            sol.evaluations,
            sol.starts,
            sol.stop,
            sol.kkt_residual
        );
        println!("   k = {:.1?}, bounds {:?}", sol.k, sol.bounds);
        if let Some(e) = sol.errors {
            println!(
                "   axis errors {:?} / {:?} deg, relative {:.3} / {:.3}, coupling {:.3}",
                e.axis_t.angle_deg, e.axis_r.angle_deg, e.rel_t, e.rel_r, e.coupling
            );
        }
    }
    Ok(())
}
