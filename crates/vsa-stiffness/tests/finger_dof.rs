//! The 2-DoF finger analysis (section III.A) and the stiffness-DoF count and local rank (section III.B.2).
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use proptest::prelude::*;
use vsa_kinematics::{
    Chain, JacobianFrame, RankTolerance, SvdWorkspace, TaskSpace, compute_jacobian,
    compute_jacobian_derivative,
};
use vsa_stiffness::{
    cartesian_stiffness, finger_stiffness, local_stiffness_rank, stiffness_dof_count,
};

fn robot(name: &str, tip: &str) -> Chain {
    let path = format!(
        "{}/../../fixtures/robots/{name}.urdf",
        env!("CARGO_MANIFEST_DIR")
    );
    Chain::from_urdf_file(path, None, tip).unwrap()
}

proptest! {
    #[test]
    fn finger_matches_the_general_maps_on_the_urdf(q1 in -3.0..3.0f64, q2 in 0.2..2.9f64, k1 in 1.0..100.0f64, k2 in 1.0..100.0f64) {
        let chain = robot("planar2", "tip");
        let mut data = chain.new_data();
        let j = TaskSpace::PLANAR_XY.jacobian(compute_jacobian(&chain, &mut data, &[q1, q2], JacobianFrame::WorldAligned).unwrap());
        let general = cartesian_stiffness(&j, &[k1, k2]).unwrap();
        let f = finger_stiffness(1.0, 1.0, q1, q2, k1, k2).unwrap();
        for a in 0..2 {
            for b in 0..2 {
                prop_assert!((general.matrix()[(a, b)] - f.matrix[(a, b)]).abs() < 1e-9 * f.eigenvalues[1]);
            }
        }
        // The smaller eigenvalue's axis really is at theta.
        let t = f.theta_deg.to_radians();
        let v = nalgebra::Vector2::new(t.cos(), t.sin());
        prop_assert!((f.matrix * v - v * f.eigenvalues[0]).norm() < 1e-9 * f.eigenvalues[1]);
        prop_assert!(f.theta_deg > -90.0 && f.theta_deg <= 90.0);
    }

    #[test]
    fn alpha_scales_eigenvalues_and_keeps_the_axes(q1 in -3.0..3.0f64, q2 in 0.2..2.9f64, beta in 0.01..100.0f64, alpha in 0.01..100.0f64) {
        let a = finger_stiffness(0.7, 0.5, q1, q2, 1.0, beta).unwrap();
        let b = finger_stiffness(0.7, 0.5, q1, q2, alpha, alpha * beta).unwrap();
        prop_assert!((b.eigenvalues[0] - alpha * a.eigenvalues[0]).abs() < 1e-9 * b.eigenvalues[1]);
        prop_assert!((b.eigenvalues[1] - alpha * a.eigenvalues[1]).abs() < 1e-9 * b.eigenvalues[1]);
        let dtheta = (b.theta_deg - a.theta_deg).abs();
        prop_assert!(dtheta.min(180.0 - dtheta) < 1e-6);
        prop_assert!((b.ratio - a.ratio).abs() < 1e-9 * a.ratio);
    }
}

/// Each theta-slice of the reachable set (lambda_1, lambda_2, theta) is a ray from the origin: theta depends
/// on beta only, so all points of one slice are alpha times one point. Checked by sweeping beta finely:
/// theta(beta) is strictly monotonic, so a theta value picks one beta (one ray).
#[test]
fn theta_slices_are_rays() {
    let (l1, l2, q1, q2) = (1.0, 1.0, 0.4, 1.3);
    let mut prev: Option<f64> = None;
    let mut sign = 0.0;
    for i in 0..2000 {
        let beta = 10f64.powf(-3.0 + 6.0 * i as f64 / 1999.0);
        let t = finger_stiffness(l1, l2, q1, q2, 1.0, beta)
            .unwrap()
            .theta_deg;
        if let Some(p) = prev {
            let mut d = t - p;
            if d > 90.0 {
                d -= 180.0;
            } else if d < -90.0 {
                d += 180.0;
            }
            if sign == 0.0 {
                sign = d.signum();
            }
            assert!(
                d * sign > 0.0,
                "theta(beta) not monotonic at beta = {beta}: {p} -> {t}"
            );
        }
        prev = Some(t);
    }
}

#[test]
fn finger_bad_input() {
    assert!(finger_stiffness(1.0, 1.0, 0.3, 0.0, 1.0, 1.0).is_err()); // stretched: singular
    assert!(finger_stiffness(1.0, 1.0, 0.3, 1.0, 0.0, 1.0).is_err());
    assert!(finger_stiffness(1.0, f64::NAN, 0.3, 1.0, 1.0, 1.0).is_err());
}

fn rank_at(chain: &Chain, q: &[f64]) -> (usize, usize) {
    let n = chain.dof();
    let mut data = chain.new_data();
    compute_jacobian_derivative(chain, &mut data, q, JacobianFrame::Tool).unwrap();
    let j = TaskSpace::SPATIAL.jacobian(data.jacobian());
    let mut ws = SvdWorkspace::new(6, n);
    ws.decompose(&j).unwrap();
    let nb = ws.nullspace(RankTolerance::Default);
    let k: Vec<f64> = (0..n).map(|i| 100.0 + 37.0 * i as f64).collect();
    let r = local_stiffness_rank(&j, data.dj_dq_tensor(), &TaskSpace::SPATIAL, &nb, &k).unwrap();
    (r.rank, stiffness_dof_count(n, 6).max_rank)
}

#[test]
fn local_rank_reaches_the_count_2n_minus_6() {
    let cases = [
        (
            robot("ur5", "ur_tool"),
            vec![0.3, -1.2, 1.4, -0.8, 1.2, 0.4],
        ),
        (
            robot("lwr4", "lwr_flange"),
            vec![0.3, 0.8, -0.4, -1.3, 0.5, 0.9, -0.2],
        ),
        (
            robot("lwr4_on_base", "lwr_flange"),
            vec![0.2, -0.1, 0.4, 0.3, 0.8, -0.4, -1.3, 0.5, 0.9, -0.2],
        ),
        (
            robot("lwr4x2", "b_lwr_flange"),
            vec![
                0.3, 0.8, -0.4, -1.3, 0.5, 0.9, -0.2, 0.4, -0.6, 0.3, 1.1, -0.5, 0.7, 0.2,
            ],
        ),
    ];
    for (chain, q) in &cases {
        let (rank, expected) = rank_at(chain, q);
        assert_eq!(
            rank,
            expected,
            "{}: rank {rank}, count {expected}",
            chain.name()
        );
    }
    assert_eq!(stiffness_dof_count(7, 6).stiffness_dof, 8);
    assert_eq!(stiffness_dof_count(14, 6).stiffness_dof, 22);
    assert_eq!(stiffness_dof_count(14, 6).parameters, 21);
    // Counting promises 21 for 14 joints; tr(C_TR) = 0 leaves 20.
    assert_eq!(stiffness_dof_count(14, 6).max_rank, 20);
}

proptest! {
    /// The invariant behind max_rank: revolute and prismatic columns are screws of pitch 0 or infinity, so the
    /// trace of the coupling block of the Cartesian compliance vanishes at every posture and stiffness.
    #[test]
    fn coupling_compliance_trace_vanishes(u in proptest::collection::vec(-1.0..1.0f64, 10), e in proptest::collection::vec(0.0..3.0f64, 10)) {
        let chain = robot("lwr4_on_base", "lwr_flange");
        let q: Vec<f64> = u.iter().map(|x| 1.5 * x).collect();
        let k: Vec<f64> = e.iter().map(|x| 10f64.powf(*x)).collect();
        let mut data = chain.new_data();
        for frame in [JacobianFrame::Tool, JacobianFrame::World, JacobianFrame::WorldAligned] {
            let j = TaskSpace::SPATIAL.jacobian(compute_jacobian(&chain, &mut data, &q, frame).unwrap());
            let c: Vec<f64> = k.iter().map(|x| 1.0 / x).collect();
            let cc = vsa_stiffness::cartesian_compliance(&j, &c).unwrap();
            let tr = cc[(0, 3)] + cc[(1, 4)] + cc[(2, 5)];
            prop_assert!(tr.abs() < 1e-12 * cc.amax(), "{frame:?}: tr(C_TR) = {tr:e}");
        }
    }
}

/// docs/REPRODUCTION.md (the `dof` section): with the arm mounted on the base's yaw axis, the yaw and arm joint 1 columns coincide and the
/// rank study finds 2 fewer than 2n - 6 (12 instead of 14 for 10 DoF).
#[test]
fn arm_on_the_yaw_axis_is_degenerate() {
    let chain = robot("lwr4_on_yaw_axis", "lwr_flange");
    let (rank, expected) = rank_at(
        &chain,
        &[0.2, -0.1, 0.4, 0.3, 0.8, -0.4, -1.3, 0.5, 0.9, -0.2],
    );
    assert_eq!(expected, 14);
    assert_eq!(rank, 12);
}
