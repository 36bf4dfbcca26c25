//! The scene's numbers are the library's results for the same inputs.

use crate::common::{TestResult, close, lwr4, paper_like_task, robot, search};
use vsa_kinematics::{JacobianFrame, TaskSpace, compute_jacobian, forward_kinematics};
use vsa_nullspace::bench_support::{objective_along, random_task};
use vsa_nullspace::{SelfMotionOptions, StiffnessFrame, StiffnessTask, self_motion_sweep};
use vsa_stiffness::{SolveOptions, StiffnessSolver, principal_axes};
use vsa_view::{
    OptimizeSceneOptions, Scene, SelfMotion, SliderKind, TaskFrame, ViewError, optimize_scene,
    posture_scene,
};

const Q: [f64; 7] = [0.1, 0.5, -0.2, -1.2, 0.3, 0.8, 0.0];

/// What `vsa stiffness` computes: the best joint stiffness at `q` for the task (global solve).
fn stiffness_at(
    chain: &vsa_kinematics::Chain,
    task: &StiffnessTask,
    q: &[f64],
) -> Result<vsa_stiffness::StiffnessSolution, Box<dyn std::error::Error>> {
    let frame = match task.frame {
        StiffnessFrame::Tool => JacobianFrame::Tool,
        StiffnessFrame::World => JacobianFrame::WorldAligned,
    };
    let mut data = chain.new_data();
    let j = TaskSpace::SPATIAL.jacobian(compute_jacobian(chain, &mut data, q, frame)?);
    Ok(StiffnessSolver::new().solve(
        &j,
        &task.stiffness,
        &task.weights,
        &task.bounds,
        &SolveOptions::default(),
    )?)
}

#[test]
fn posture_scene_carries_the_solver_result_at_that_posture() -> TestResult {
    let chain = lwr4()?;
    for frame in [StiffnessFrame::Tool, StiffnessFrame::World] {
        let task = paper_like_task(&chain, frame)?;
        let sol = stiffness_at(&chain, &task, &Q)?;
        let scene = posture_scene(&chain, &task, &Q, &sol.k)?;
        assert_eq!(scene.states.len(), 1);
        assert!(scene.sliders.is_empty());
        let s = &scene.states[0];
        assert_eq!(s.q, Q.to_vec());
        assert_eq!(s.k, sol.k.iter().map(|&k| Some(k)).collect::<Vec<_>>());
        assert!(close(s.b, sol.objective, 1e-9), "{} {}", s.b, sol.objective);
        let norm = task.weights.norm(task.stiffness.matrix())?;
        assert!(close(scene.desired_norm, norm, 1e-15));
        assert!(close(s.b_relative, sol.objective / norm, 1e-9));
        for r in 0..6 {
            for c in 0..6 {
                assert!(close(s.obtained.matrix[r][c], sol.cartesian[(r, c)], 1e-9));
                assert_eq!(scene.desired.matrix[r][c], task.stiffness.matrix()[(r, c)]);
            }
        }
        let e = sol.errors.ok_or("the solver gives the error vector")?;
        let close_opt = |a: Option<f64>, b: Option<f64>| match (a, b) {
            (Some(a), Some(b)) => close(a, b, 1e-7),
            (a, b) => a == b,
        };
        assert!(close_opt(s.errors.axis_t_deg, e.axis_t.angle_deg));
        assert!(close_opt(s.errors.axis_r_deg, e.axis_r.angle_deg));
        assert!(close(s.errors.rel_t, e.rel_t, 1e-9));
        assert!(close(s.errors.rel_r, e.rel_r, 1e-9));
        assert!(close(s.errors.coupling, e.coupling, 1e-9));
        let expected_frame = match frame {
            StiffnessFrame::Tool => TaskFrame::Tool,
            StiffnessFrame::World => TaskFrame::World,
        };
        assert_eq!(scene.frame, expected_frame);
    }
    Ok(())
}

#[test]
fn geometry_is_forward_kinematics_and_axes_are_the_principal_axes() -> TestResult {
    let chain = lwr4()?;
    let task = paper_like_task(&chain, StiffnessFrame::Tool)?;
    let k = [300.0, 800.0, 120.0, 2500.0, 40.0, 90.0, 15.0];
    let scene = posture_scene(&chain, &task, &Q, &k)?;
    let s = &scene.states[0];
    let mut data = chain.new_data();
    let tool = *forward_kinematics(&chain, &mut data, &Q)?;
    for (i, jv) in s.joints.iter().enumerate() {
        let o = data.joint_origin(i).ok_or("origin")?;
        let a = data.joint_axis(i).ok_or("axis")?;
        assert_eq!(jv.origin, [o.x, o.y, o.z]);
        assert_eq!(jv.axis, [a.x, a.y, a.z]);
    }
    let p = tool.translation.vector;
    assert_eq!(s.tool.position, [p.x, p.y, p.z]);
    for r in 0..3 {
        for c in 0..3 {
            assert_eq!(s.tool.rotation[r][c], tool.rotation.matrix()[(r, c)]);
        }
    }
    // Principal axes and values of both blocks of the desired and the obtained stiffness.
    let blocks = task.stiffness.blocks().ok_or("6 x 6")?;
    let pd = principal_axes(&blocks.k_t);
    assert_eq!(scene.desired.translational.values, pd.values);
    assert!(close(scene.desired.translational.values[0], 500.0, 1e-9));
    assert!(close(scene.desired.rotational.values[2], 150.0, 1e-9));
    let obtained = nalgebra::Matrix3::from_fn(|i, j| s.obtained.matrix[3 + i][3 + j]);
    let po = principal_axes(&obtained);
    assert_eq!(s.obtained.rotational.values, po.values);
    for (i, axis) in s.obtained.rotational.axes.iter().enumerate() {
        let v = nalgebra::Vector3::from(*axis);
        // K a = lambda a along each listed axis.
        assert!(((obtained * v) - po.values[i] * v).norm() <= 1e-9 * po.values[2]);
    }
    assert_eq!(s.k, k.iter().map(|&x| Some(x)).collect::<Vec<_>>());
    Ok(())
}

#[test]
fn optimize_scene_has_the_best_posture_and_the_sorted_local_optima() -> TestResult {
    let chain = lwr4()?;
    let task = paper_like_task(&chain, StiffnessFrame::Tool)?;
    let result = search(&chain, &task)?;
    let opts = OptimizeSceneOptions {
        self_motion: SelfMotion::Skip,
    };
    let scene = optimize_scene(&chain, &task, &result, &opts)?;
    let best = &scene.states[scene.initial];
    assert_eq!(best.q, result.best.q);
    assert!(close(best.b, result.best.objective, 1e-9));
    assert!(close(best.b, result.solution.objective, 1e-9));
    for r in 0..6 {
        for c in 0..6 {
            assert!(close(
                best.obtained.matrix[r][c],
                result.solution.cartesian[(r, c)],
                1e-9
            ));
        }
    }
    assert_eq!(scene.sliders.len(), 1);
    let optima = &scene.sliders[0];
    assert_eq!(optima.kind, SliderKind::LocalOptima);
    assert_eq!(optima.states.len(), result.searches.len());
    assert_eq!(optima.states[optima.initial], scene.initial);
    let mut expected: Vec<f64> = result.searches.iter().map(|s| s.objective).collect();
    expected.sort_by(f64::total_cmp);
    let got: Vec<f64> = optima.states.iter().map(|&i| scene.states[i].b).collect();
    for (g, e) in got.iter().zip(&expected) {
        assert!(close(*g, *e, 1e-7), "{got:?} vs {expected:?}");
    }
    // Every optimum keeps the task's tool pose.
    for &i in &optima.states {
        let p = scene.states[i].tool.position;
        let t = task.pose.translation.vector;
        assert!((nalgebra::Vector3::from(p) - t).norm() < 1e-8);
    }
    assert!(
        scene.notes.iter().all(|n| !n.contains("self-motion")),
        "Skip adds no note"
    );
    Ok(())
}

#[test]
fn self_motion_slider_follows_the_sweep_and_its_step() -> TestResult {
    let chain = lwr4()?;
    let task = paper_like_task(&chain, StiffnessFrame::Tool)?;
    let result = search(&chain, &task)?;
    let sweep = |step: f64| -> Result<Scene, ViewError> {
        let opts = OptimizeSceneOptions {
            self_motion: SelfMotion::Sweep {
                step,
                max_samples_per_side: 8,
            },
        };
        optimize_scene(&chain, &task, &result, &opts)
    };
    let scene = sweep(0.1)?;
    let slider = scene
        .sliders
        .iter()
        .find(|s| s.kind == SliderKind::SelfMotion)
        .ok_or("a 7-DoF arm gets a self-motion slider")?;
    let opts = SelfMotionOptions {
        step: 0.1,
        ..SelfMotionOptions::default()
    };
    let (samples, at) = self_motion_sweep(&chain, &task.pose, &result.best.q, 8, &opts)?;
    assert_eq!(slider.states.len(), samples.len());
    assert_eq!(slider.initial, at);
    assert_eq!(slider.states[at], scene.initial);
    let b = objective_along(&chain, &task, &samples)?;
    for (i, &s) in slider.states.iter().enumerate() {
        assert_eq!(scene.states[s].q, samples[i]);
        assert!(close(scene.states[s].b, b[i], 1e-7), "{i}");
    }
    // A finer step gives other samples: the option is used.
    let fine = sweep(0.03)?;
    let fine_slider = fine
        .sliders
        .iter()
        .find(|s| s.kind == SliderKind::SelfMotion)
        .ok_or("slider")?;
    let path = |sc: &Scene, states: &[usize]| -> Vec<Vec<f64>> {
        states.iter().map(|&i| sc.states[i].q.clone()).collect()
    };
    assert_ne!(
        path(&fine, &fine_slider.states),
        path(&scene, &slider.states)
    );
    assert!(matches!(
        sweep(0.0),
        Err(ViewError::InvalidInput { what, .. }) if what == "self-motion sweep"
    ));
    Ok(())
}

#[test]
fn six_joint_arm_gets_a_note_instead_of_a_self_motion_slider() -> TestResult {
    let chain = robot("ur5.urdf", "ur_tool")?;
    let task = random_task(&chain, 2)?;
    let result = search(&chain, &task)?;
    let scene = optimize_scene(&chain, &task, &result, &OptimizeSceneOptions::default())?;
    assert!(
        scene
            .sliders
            .iter()
            .all(|s| s.kind != SliderKind::SelfMotion)
    );
    assert!(scene.notes.iter().any(|n| n.contains("7-joint arm")));
    Ok(())
}

#[test]
fn json_round_trips_and_uses_the_documented_names() -> TestResult {
    let chain = lwr4()?;
    let task = paper_like_task(&chain, StiffnessFrame::Tool)?;
    let sol = stiffness_at(&chain, &task, &Q)?;
    let scene = posture_scene(&chain, &task, &Q, &sol.k)?;
    let text = scene.to_json()?;
    assert_eq!(Scene::from_json(&text)?, scene);
    let v: serde_json::Value = serde_json::from_str(&text)?;
    assert_eq!(v["frame"], "tool");
    assert_eq!(v["robot"]["joint_kinds"][0], "revolute");
    assert_eq!(v["states"][0]["b"].as_f64(), Some(scene.states[0].b));
    assert!(v["states"][0]["errors"]["rel_t"].is_number());
    assert!(v["desired"]["translational"]["axes"][2].is_array());
    Ok(())
}

#[test]
fn bad_inputs_are_errors_that_say_what_is_wrong() -> TestResult {
    let chain = lwr4()?;
    let task = paper_like_task(&chain, StiffnessFrame::Tool)?;
    let e = posture_scene(&chain, &task, &Q[..6], &[100.0; 7]).err();
    assert!(
        matches!(e, Some(ViewError::InvalidInput { what: "state", .. })),
        "{e:?}"
    );
    let msg = e.map(|e| e.to_string()).unwrap_or_default();
    assert!(
        msg.contains("6 joint values") && msg.contains("7 joints"),
        "{msg}"
    );
    let mut planar = task.clone();
    planar.stiffness = vsa_stiffness::CartesianStiffness::diagonal(&[1.0, 2.0, 3.0])?;
    let e = posture_scene(&chain, &planar, &Q, &[100.0; 7]).err();
    assert!(
        matches!(e, Some(ViewError::InvalidInput { what: "task", .. })),
        "{e:?}"
    );
    // A stretched, singular arm: the stiffness map's rank loss comes through.
    let e = posture_scene(&chain, &task, &[0.0; 7], &[100.0; 7]).err();
    assert!(matches!(e, Some(ViewError::Stiffness(_))), "{e:?}");
    Ok(())
}

#[test]
fn rigid_joints_are_none_and_the_colour_range_is_the_bounds() -> TestResult {
    let chain = lwr4()?;
    let mut task = paper_like_task(&chain, StiffnessFrame::Tool)?;
    task.bounds = vsa_stiffness::JointStiffnessBounds::uniform(7, 20.0, 5000.0)?.with_rigid(6);
    let k = [300.0, 800.0, 120.0, 2500.0, 40.0, 90.0, f64::INFINITY];
    let scene = posture_scene(&chain, &task, &Q, &k)?;
    assert_eq!(scene.states[0].k[6], None);
    assert_eq!(scene.k_range, [20.0, 5000.0]);
    Ok(())
}
