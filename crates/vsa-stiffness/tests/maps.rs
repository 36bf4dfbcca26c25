//! Property tests of the stiffness maps, eq. (1)-(5), on random Jacobians and on the robot fixtures.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use nalgebra::{DMatrix, DVector, Rotation3, Vector3};
use proptest::prelude::*;
use vsa_kinematics::{
    Chain, JacobianFrame, TaskSpace, compute_jacobian, compute_jacobian_derivative,
    forward_kinematics,
};
use vsa_stiffness::{
    CartesianStiffness, PseudoinverseMetric, StiffnessError, WeightMatrix, cartesian_compliance,
    cartesian_stiffness, cartesian_stiffness_pseudoinverse, joint_stiffness,
    joint_stiffness_displaced, joint_stiffness_under_load, principal_axes,
};

/// A random m x n matrix with entries in [-1, 1] (full rank with probability 1).
fn jacobian(m: usize, n: usize) -> impl Strategy<Value = DMatrix<f64>> {
    proptest::collection::vec(-1.0..1.0f64, m * n).prop_map(move |v| DMatrix::from_vec(m, n, v))
}

/// Log-uniform joint stiffnesses in [1, 1e4].
fn stiffnesses(n: usize) -> impl Strategy<Value = Vec<f64>> {
    proptest::collection::vec(0.0..4.0f64, n)
        .prop_map(|e| e.iter().map(|x| 10f64.powf(*x)).collect())
}

fn well_conditioned(j: &DMatrix<f64>) -> bool {
    let sv = j.clone().svd(false, false).singular_values;
    sv.min() > 0.05 * sv.max()
}

fn rel_diff(a: &DMatrix<f64>, b: &DMatrix<f64>) -> f64 {
    (a - b).amax() / b.amax()
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    #[test]
    fn eq4_is_spd_and_inverse_of_eq3((j, k) in (1usize..=6).prop_flat_map(|m| {
        (m..=m + 4).prop_flat_map(move |n| (jacobian(m, n), stiffnesses(n)))
    })) {
        let m = j.nrows();
        prop_assume!(well_conditioned(&j));
        let kc = cartesian_stiffness(&j, &k).unwrap();
        // SPD is validated on construction; check it independently too.
        prop_assert!(kc.matrix().clone().symmetric_eigenvalues().min() > 0.0);
        let c: Vec<f64> = k.iter().map(|x| 1.0 / x).collect();
        let cc = cartesian_compliance(&j, &c).unwrap();
        let prod = kc.matrix() * &cc;
        prop_assert!((prod - DMatrix::identity(m, m)).amax() < 1e-8);
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    #[test]
    fn eq5_with_joint_stiffness_metric_equals_eq4(j in jacobian(6, 7), k in stiffnesses(7)) {
        prop_assume!(well_conditioned(&j));
        let eq4 = cartesian_stiffness(&j, &k).unwrap();
        let eq5 = cartesian_stiffness_pseudoinverse(&j, &k, PseudoinverseMetric::JointStiffness).unwrap();
        prop_assert!(rel_diff(&eq5, eq4.matrix()) < 1e-9, "{:e}", rel_diff(&eq5, eq4.matrix()));
    }

    #[test]
    fn moore_penrose_pseudoinverse_gives_a_wrong_stiffness_for_redundant_robots(j in jacobian(6, 8), k in stiffnesses(8)) {
        prop_assume!(well_conditioned(&j));
        let kmin = k.iter().cloned().fold(f64::INFINITY, f64::min);
        let kmax = k.iter().cloned().fold(0.0, f64::max);
        prop_assume!(kmax > 2.0 * kmin); // equal stiffnesses make both metrics the same
        let eq4 = cartesian_stiffness(&j, &k).unwrap();
        let mp = cartesian_stiffness_pseudoinverse(&j, &k, PseudoinverseMetric::MoorePenrose).unwrap();
        prop_assert!(rel_diff(&mp, eq4.matrix()) > 1e-3, "{:e}", rel_diff(&mp, eq4.matrix()));
    }

    #[test]
    fn moore_penrose_is_right_for_square_jacobians(j in jacobian(6, 6), k in stiffnesses(6)) {
        prop_assume!(well_conditioned(&j));
        let eq4 = cartesian_stiffness(&j, &k).unwrap();
        let mp = cartesian_stiffness_pseudoinverse(&j, &k, PseudoinverseMetric::MoorePenrose).unwrap();
        prop_assert!(rel_diff(&mp, eq4.matrix()) < 1e-9);
    }

    #[test]
    fn eq2_inverts_eq4_for_n_equal_m(j in jacobian(6, 6), k in stiffnesses(6)) {
        prop_assume!(well_conditioned(&j));
        let kc = cartesian_stiffness(&j, &k).unwrap();
        let kj = joint_stiffness(&j, &kc).unwrap();
        let diag = DMatrix::from_diagonal(&DVector::from_vec(k.clone()));
        prop_assert!(rel_diff(&kj, &diag) < 1e-9, "{:e}", rel_diff(&kj, &diag));
    }

    #[test]
    fn stiffness_is_homogeneous_of_degree_one_in_k(j in jacobian(3, 5), k in stiffnesses(5), s in 0.01..100.0f64) {
        prop_assume!(well_conditioned(&j));
        let a = cartesian_stiffness(&j, &k).unwrap();
        let ks: Vec<f64> = k.iter().map(|x| x * s).collect();
        let b = cartesian_stiffness(&j, &ks).unwrap();
        prop_assert!(rel_diff(b.matrix(), &(a.matrix() * s)) < 1e-10);
    }

    #[test]
    fn rigid_joint_equals_the_limit_of_large_stiffness(j in jacobian(3, 5), k in stiffnesses(5)) {
        prop_assume!(well_conditioned(&j.columns(0, 4).into_owned()));
        let mut rigid = k.clone();
        rigid[4] = f64::INFINITY;
        let mut stiff = k.clone();
        stiff[4] = 1e13;
        let a = cartesian_stiffness(&j, &rigid).unwrap();
        let b = cartesian_stiffness(&j, &stiff).unwrap();
        prop_assert!(rel_diff(a.matrix(), b.matrix()) < 1e-6);
    }

    #[test]
    fn weighted_norm_properties(a in proptest::collection::vec(-10.0..10.0f64, 36), s in -5.0..5.0f64) {
        let a = DMatrix::from_vec(6, 6, a);
        let u = WeightMatrix::uniform(6);
        prop_assert!((u.norm(&a).unwrap() - a.norm()).abs() < 1e-12 * a.norm().max(1.0));
        let g = WeightMatrix::paper_eq17();
        let n1 = g.norm(&(&a * s)).unwrap();
        prop_assert!((n1 - s.abs() * g.norm(&a).unwrap()).abs() < 1e-10 * n1.max(1.0));
        // Between sqrt(min g) and sqrt(max g) times the plain Frobenius norm.
        let n = g.norm(&a).unwrap();
        prop_assert!(n >= 3f64.sqrt() * a.norm() - 1e-9 && n <= 10.0 * a.norm() + 1e-9);
    }

    #[test]
    fn rotating_the_frame_and_back_is_the_identity(axis in proptest::collection::vec(-1.0..1.0f64, 3), angle in -3.0..3.0f64,
                                                   lt in proptest::collection::vec(1.0..1000.0f64, 3),
                                                   lr in proptest::collection::vec(1.0..100.0f64, 3)) {
        let ax = Vector3::new(axis[0], axis[1], axis[2]);
        prop_assume!(ax.norm() > 0.1);
        let r = Rotation3::from_axis_angle(&nalgebra::Unit::new_normalize(ax), angle);
        let k = CartesianStiffness::from_principal_axes(&r, [lt[0], lt[1], lt[2]], [lr[0], lr[1], lr[2]]).unwrap();
        // In the frame of its own principal axes the desired stiffness is diagonal.
        let local = k.rotated(&r).unwrap();
        let expect = DMatrix::from_diagonal(&DVector::from_vec(vec![lt[0], lt[1], lt[2], lr[0], lr[1], lr[2]]));
        prop_assert!((local.matrix() - &expect).amax() < 1e-9 * 1000.0);
        let back = local.rotated(&r.inverse()).unwrap();
        prop_assert!((back.matrix() - k.matrix()).amax() < 1e-9);
        // principal_axes recovers the values (sorted) and a proper rotation.
        let pa = principal_axes(&k.blocks().unwrap().k_t);
        let mut sorted = lt.clone();
        sorted.sort_by(f64::total_cmp);
        for i in 0..3 {
            prop_assert!((pa.values[i] - sorted[i]).abs() < 1e-9 * sorted[2]);
        }
        prop_assert!((pa.axes.matrix().determinant() - 1.0).abs() < 1e-12);
    }
}

fn lwr4() -> Chain {
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../fixtures/robots/lwr4.urdf"
    );
    Chain::from_urdf_file(path, None, "lwr_flange").unwrap()
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(24))]

    /// Eq. (1) is the exact derivative of the spring torque tau(q) = J(q)^T K_C (x_d - f(q)) for a translational
    /// task (where x_d - f(q) is exact), checked by central differences on the LWR4.
    #[test]
    fn eq1_is_the_derivative_of_the_spring_torque(u in proptest::collection::vec(-1.0..1.0f64, 7),
                                                 d in proptest::collection::vec(-0.2..0.2f64, 3)) {
        let chain = lwr4();
        let q: Vec<f64> = u.iter().map(|x| 1.5 * x).collect();
        let task = TaskSpace::TRANSLATION;
        let mut data = chain.new_data();
        let p0 = forward_kinematics(&chain, &mut data, &q).unwrap().translation.vector;
        let xd = p0 + Vector3::new(d[0], d[1], d[2]);
        let kc = CartesianStiffness::new(DMatrix::from_row_slice(3, 3, &[
            900.0, 120.0, -40.0, 120.0, 400.0, 60.0, -40.0, 60.0, 250.0])).unwrap();
        let tau = |data: &mut vsa_kinematics::KinematicsData, q: &[f64]| -> DVector<f64> {
            let j = compute_jacobian(&chain, data, q, JacobianFrame::WorldAligned).unwrap();
            let jt = task.jacobian(j);
            let p = data.tool_pose().translation.vector;
            let dx = DVector::from_row_slice((xd - p).as_slice());
            jt.transpose() * kc.matrix() * dx
        };
        compute_jacobian_derivative(&chain, &mut data, &q, JacobianFrame::WorldAligned).unwrap();
        let tensor = data.dj_dq_tensor().clone();
        let jt = task.jacobian(data.jacobian());
        let dx: Vec<f64> = (xd - p0).iter().copied().collect();
        let kj = joint_stiffness_displaced(&jt, &kc, &tensor, &task, &dx).unwrap();
        let h = 1e-6;
        let mut other = chain.new_data();
        for k in 0..7 {
            let mut qp = q.clone();
            let mut qm = q.clone();
            qp[k] += h;
            qm[k] -= h;
            let col = -(tau(&mut other, &qp) - tau(&mut other, &qm)) / (2.0 * h);
            let err = (kj.column(k) - &col).amax();
            prop_assert!(err < 1e-5 * kj.amax(), "column {k}: {err:e}");
        }
        // The congruence under the balancing external load F = -K_C dx is the same matrix.
        let f: Vec<f64> = (kc.matrix() * DVector::from_vec(dx.clone())).iter().map(|x| -x).collect();
        let cct = joint_stiffness_under_load(&jt, &kc, &tensor, &task, &f).unwrap();
        prop_assert!((cct - kj).amax() < 1e-9);
    }
}

#[test]
fn singular_posture_is_an_error_with_singular_values() {
    let chain = lwr4();
    let mut data = chain.new_data();
    let j = compute_jacobian(&chain, &mut data, &[0.0; 7], JacobianFrame::WorldAligned).unwrap();
    let jt = TaskSpace::SPATIAL.jacobian(j);
    let e = cartesian_stiffness(&jt, &[100.0; 7]).unwrap_err();
    match &e {
        StiffnessError::RankDeficient {
            rank,
            m,
            singular_values,
        } => {
            assert_eq!((*rank, *m), (3, 6));
            assert_eq!(singular_values.len(), 6);
        }
        other => panic!("unexpected {other}"),
    }
    assert!(e.to_string().contains("rank 3 < 6"), "{e}");
}

#[test]
fn bad_input_is_named() {
    let j = DMatrix::from_row_slice(2, 2, &[1.0, 0.0, 0.0, 1.0]);
    assert!(matches!(
        cartesian_stiffness(&j, &[1.0]),
        Err(StiffnessError::DimensionMismatch { .. })
    ));
    assert!(matches!(
        cartesian_stiffness(&j, &[1.0, 0.0]),
        Err(StiffnessError::InvalidJointStiffness { joint: 1, .. })
    ));
    assert!(matches!(
        cartesian_stiffness(&j, &[f64::NAN, 1.0]),
        Err(StiffnessError::InvalidJointStiffness { joint: 0, .. })
    ));
    let mut bad = j.clone();
    bad[(0, 1)] = f64::INFINITY;
    assert!(matches!(
        cartesian_stiffness(&bad, &[1.0, 1.0]),
        Err(StiffnessError::NonFinite { .. })
    ));
    let e =
        CartesianStiffness::new(DMatrix::from_row_slice(2, 2, &[1.0, 0.5, 0.4, 1.0])).unwrap_err();
    assert!(
        matches!(e, StiffnessError::NotSymmetric { row: 0, col: 1, .. }),
        "{e}"
    );
    let e =
        CartesianStiffness::new(DMatrix::from_row_slice(2, 2, &[1.0, 2.0, 2.0, 1.0])).unwrap_err();
    assert!(
        matches!(e, StiffnessError::NotPositiveDefinite { .. }),
        "{e}"
    );
    assert!(e.to_string().contains("-1"), "{e}");
    let k3 = CartesianStiffness::diagonal(&[1.0, 1.0, 1.0]).unwrap();
    assert!(matches!(
        joint_stiffness(&j, &k3),
        Err(StiffnessError::DimensionMismatch { .. })
    ));
    assert!(vsa_stiffness::JointStiffnessBounds::uniform(3, 0.0, 10.0).is_err());
    assert!(vsa_stiffness::JointStiffnessBounds::uniform(3, 20.0, 10.0).is_err());
    assert!(vsa_stiffness::JointStiffnessBounds::uniform(3, 1.0, f64::INFINITY).is_ok());
    assert!(WeightMatrix::new(DMatrix::from_element(2, 2, -1.0)).is_err());
}
