//! The result documents: stable spellings, the keys the command prints, and identical bytes from identical
//! inputs.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use vsa_io::names::{AxisDefined, JointBound, SolverStop, wire_name};
use vsa_io::{AnalyzeDocument, FkDocument, StiffnessDocument, StiffnessRun, TaskFile, to_json};
use vsa_kinematics::{Chain, TaskSpace};

fn fixture(rel: &str) -> std::path::PathBuf {
    std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../fixtures")
        .join(rel)
}

fn lwr() -> Chain {
    Chain::from_urdf_file(fixture("robots/lwr4.urdf"), None, "lwr_flange").unwrap()
}

const Q: [f64; 7] = [0.3, 0.8, -0.4, -1.3, 0.5, 0.9, -0.2];

#[test]
fn enum_spellings_are_explicit_and_unified() {
    assert_eq!(wire_name(&SolverStop::MaxIterations), "max-iterations");
    assert_eq!(
        wire_name(&vsa_io::names::SearchStopName::MaxIterations),
        "max-iterations"
    );
    assert_eq!(wire_name(&AxisDefined::UniqueAxisOnly), "unique-axis-only");
    assert_eq!(wire_name(&JointBound::Lower), "k_min");
    assert_eq!(
        wire_name(&vsa_io::names::FkFrame::WorldAligned),
        "world-aligned"
    );
    assert_eq!(
        wire_name(&vsa_io::names::SolverMethod::Global),
        "stiffness-space-global"
    );
}

#[test]
fn stiffness_document_is_deterministic_and_has_the_contract_keys() {
    let chain = lwr();
    let task = TaskFile::load(&fixture("tasks/lwr4_paper_like.toml"))
        .unwrap()
        .resolve(&chain)
        .unwrap();
    let a = StiffnessDocument::compute(&chain, &Q, &task, StiffnessRun::default()).unwrap();
    let b = StiffnessDocument::compute(&chain, &Q, &task, StiffnessRun::default()).unwrap();
    assert_eq!(to_json(&a).unwrap(), to_json(&b).unwrap());
    let v: serde_json::Value = serde_json::from_str(&to_json(&a).unwrap()).unwrap();
    for key in [
        "k",
        "joint_names",
        "objective",
        "cartesian_stiffness",
        "errors",
        "method",
        "active_bounds",
        "starts",
        "iterations",
        "stopped_because",
        "kkt_residual",
        "frame",
    ] {
        assert!(v.get(key).is_some(), "{key}");
    }
    for key in [
        "axis_t_deg",
        "axis_r_deg",
        "axis_t_defined",
        "axis_r_defined",
        "rel_t",
        "rel_r",
        "coupling",
    ] {
        assert!(v["errors"].get(key).is_some(), "errors.{key}");
    }
    // A different seed with explicit starts is a different run (the option reaches the solver).
    let c =
        StiffnessDocument::compute(&chain, &Q, &task, StiffnessRun { starts: 3, seed: 9 }).unwrap();
    assert_eq!(c.starts, 3);
}

#[test]
fn fk_document_matches_the_library() {
    let chain = lwr();
    let d = FkDocument::compute(&chain, &Q, vsa_io::names::FkFrame::Tool).unwrap();
    let mut data = chain.new_data();
    let j = vsa_kinematics::compute_jacobian(
        &chain,
        &mut data,
        &Q,
        vsa_kinematics::JacobianFrame::Tool,
    )
    .unwrap();
    assert_eq!(d.jacobian[2][3], j[(2, 3)]);
    assert_eq!(d.position[0], data.tool_pose().translation.vector.x);
    assert!(FkDocument::compute(&chain, &Q[..3], vsa_io::names::FkFrame::Tool).is_err());
}

#[test]
fn analyze_reports_a_negative_stiffness_dof_and_limits() {
    let chain = Chain::from_urdf_file(fixture("robots/planar2.urdf"), None, "tip").unwrap();
    let d =
        AnalyzeDocument::compute(&chain, &[0.3, 1.2], &[10.0, 10.0], &TaskSpace::SPATIAL).unwrap();
    assert_eq!(d.stiffness_dof, -2);
    let chain = lwr();
    let mut q = Q;
    q[1] = 28.0;
    let d = AnalyzeDocument::compute(&chain, &q, &[100.0; 7], &TaskSpace::SPATIAL).unwrap();
    assert!(
        d.warnings.iter().any(|w| w.contains("outside its limits")),
        "{:?}",
        d.warnings
    );
    assert!(d.distance_to_limits[1].unwrap() < 0.0);
}

/// A task file with a rigid joint, for documents whose `k` holds `+inf` (`null` in JSON).
fn with_rigid_wrist(chain: &Chain) -> (vsa_io::Task, vsa_kinematics::Pose) {
    let text = std::fs::read_to_string(fixture("tasks/lwr4_paper_like.toml")).unwrap();
    let text = text.replacen("[joints]", "[joints]\nrigid = [\"lwr_joint_7\"]", 1);
    assert!(text.contains("rigid"), "the task file has a [joints] table");
    let file = TaskFile::parse(&text, "rigid.toml").unwrap();
    (file.resolve(chain).unwrap(), file.pose().unwrap())
}

#[test]
fn documents_read_back_from_their_json_are_identical() {
    use vsa_io::{OptimizeDocument, OptimizeRun, from_json};
    let chain = lwr();
    let (task, pose) = with_rigid_wrist(&chain);
    let s = StiffnessDocument::compute(&chain, &Q, &task, StiffnessRun::default()).unwrap();
    assert_eq!(s.k[6], f64::INFINITY);
    let text = to_json(&s).unwrap();
    assert!(text.contains("null"), "+inf is written as null");
    let back: StiffnessDocument = from_json(&text).unwrap();
    assert_eq!(back, s);
    assert_eq!(to_json(&back).unwrap(), text);
    // Every number of an optimize document comes back to the last bit (line form too).
    let run = OptimizeRun {
        representatives: 8,
        ..OptimizeRun::default()
    };
    let o = optimize(&chain, &task, pose, run).unwrap();
    let line = vsa_io::to_json_line(&o).unwrap();
    let back: OptimizeDocument = from_json(&line).unwrap();
    assert_eq!(back, o);
    for (a, b) in back
        .cartesian_stiffness
        .iter()
        .flatten()
        .zip(o.cartesian_stiffness.iter().flatten())
    {
        assert_eq!(a.to_bits(), b.to_bits());
    }
}

#[test]
fn a_json_text_that_is_not_the_document_names_it_and_the_place() {
    let err = vsa_io::from_json::<StiffnessDocument>("{\"q\": [1.0,\n \"x\"]}").unwrap_err();
    let msg = err.to_string();
    assert!(
        msg.contains("StiffnessDocument") && msg.contains("line 2"),
        "{msg}"
    );
    let err = vsa_io::from_json::<vsa_io::ConfidenceDocument>(
        "{\"stop\": \"never\", \"representatives\": 1, \"converged_searches\": 1, \"distinct_optima\": 1, \"best_hits\": 1}",
    )
    .unwrap_err();
    assert!(err.to_string().contains("never"), "{err}");
}

#[test]
fn hard_decimal_numbers_and_non_finite_stiffnesses() {
    use vsa_io::{PoseErrorDocument, from_json};
    // Numbers whose shortest decimal form a plain (not correctly rounding) parser reads one bit off.
    for x in [
        0.09144338512092887,
        1.5777777777770001,
        2.2250738585072014e-308,
        5e-324,
    ] {
        let d = PoseErrorDocument {
            position_m: x,
            rotation_rad: -x,
        };
        let back: PoseErrorDocument = from_json(&to_json(&d).unwrap()).unwrap();
        assert_eq!(back.position_m.to_bits(), x.to_bits(), "{x:e}");
        assert_eq!(back.rotation_rad.to_bits(), (-x).to_bits(), "{x:e}");
    }
    // A NaN stiffness is not written as a null that would read back as +inf (rigid).
    let chain = lwr();
    let task = TaskFile::load(&fixture("tasks/lwr4_paper_like.toml"))
        .unwrap()
        .resolve(&chain)
        .unwrap();
    let mut s = StiffnessDocument::compute(&chain, &Q, &task, StiffnessRun::default()).unwrap();
    s.k[2] = f64::NAN;
    let err = to_json(&s).unwrap_err().to_string();
    assert!(err.contains("k[2] is NaN"), "{err}");
    assert_eq!(
        vsa_io::names::SearchEndName::Confirmed.to_string(),
        vsa_io::names::wire_name(&vsa_io::names::SearchEndName::Confirmed)
    );
}

/// `patience` reaches the library's stopping rule; 0, or a patience for the paper's search (which runs all N),
/// is refused with the value named.
#[test]
fn optimize_run_patience_reaches_the_stopping_rule_and_bad_values_are_refused() {
    use vsa_io::names::SearchMethodName;
    use vsa_io::{OptimizeDocument, OptimizeRun};
    use vsa_nullspace::Stopping;
    let patience_of = |run: &OptimizeRun| match OptimizeDocument::options(run).unwrap().stopping {
        Stopping::Stall { patience, .. } => Some(patience),
        Stopping::All => None,
    };
    let run = |method, patience| OptimizeRun {
        representatives: 8,
        method,
        patience,
        ..OptimizeRun::default()
    };
    let analytic = SearchMethodName::Analytic;
    assert_eq!(patience_of(&run(analytic, Some(5))), Some(5));
    assert_eq!(patience_of(&run(analytic, None)), Some(2));
    assert_eq!(patience_of(&run(SearchMethodName::Paper, None)), None);
    assert!(run(analytic, Some(1)).check().is_ok());
    let zero = run(analytic, Some(0)).check().unwrap_err().to_string();
    assert!(zero.contains("patience = 0"), "{zero}");
    let paper = run(SearchMethodName::Paper, Some(3))
        .check()
        .unwrap_err()
        .to_string();
    assert!(
        paper.contains("patience = 3") && paper.contains("analytic"),
        "{paper}"
    );
    // The exhaustive search runs all N to convergence: no patience, no screening, no stopping rule.
    let exhaustive = SearchMethodName::Exhaustive;
    assert_eq!(patience_of(&run(exhaustive, None)), None);
    assert_eq!(run(exhaustive, None).effective_patience(), None);
    let options = OptimizeDocument::options(&run(exhaustive, None)).unwrap();
    assert_eq!(options, vsa_nullspace::OptimizeOptions::exhaustive(8));
    assert_eq!(options.screen_iterations, 0);
    let refused = run(exhaustive, Some(2)).check().unwrap_err().to_string();
    assert!(
        refused.contains("patience = 2") && refused.contains("the exhaustive search runs all N"),
        "{refused}"
    );
    // The document computes nothing for a refused run.
    let chain = lwr();
    let (task, pose) = with_rigid_wrist(&chain);
    assert!(optimize(&chain, &task, pose, run(analytic, Some(0))).is_err());
}

/// The optimize run of `vsa_io::commands` for `task` at `pose` (which is the task's own).
fn optimize(
    chain: &vsa_kinematics::Chain,
    task: &vsa_io::Task,
    pose: vsa_kinematics::Pose,
    run: vsa_io::OptimizeRun,
) -> vsa_io::Result<vsa_io::OptimizeDocument> {
    assert_eq!(task.pose, Some(pose), "the resolved task carries its pose");
    let request = vsa_io::commands::OptimizeRequest {
        task: task.clone(),
        run,
        limits: vsa_io::LimitPolicy::Refuse,
        threads: None,
        progress: Default::default(),
    };
    Ok(vsa_io::commands::optimize(chain, &request)?.document)
}
