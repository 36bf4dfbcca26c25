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
