//! Singular values, rank and the nullspace basis (faer SVD).
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use crate::common;

use nalgebra::DMatrix;
use proptest::prelude::*;
use vsa_kinematics::{JacobianFrame, RankTolerance, SvdWorkspace, TaskSpace, compute_jacobian};

proptest! {
    #![proptest_config(ProptestConfig::with_cases(32))]
    #[test]
    fn nullspace_is_orthonormal_and_annihilated(u in proptest::collection::vec(0.0..1.0f64, 14), which in 0usize..4) {
        let (name, task) = [
            ("lwr4", TaskSpace::SPATIAL),
            ("lwr4_on_base", TaskSpace::SPATIAL),
            ("lwr4x2", TaskSpace::SPATIAL),
            ("planar2", TaskSpace::PLANAR_XY),
        ][which];
        let chain = common::robot(name);
        let q = common::config_from_unit(&chain, &u[..chain.dof()]);
        let mut data = chain.new_data();
        let j = compute_jacobian(&chain, &mut data, &q, JacobianFrame::WorldAligned).unwrap();
        let jt = task.jacobian(j);
        let mut ws = SvdWorkspace::new(jt.nrows(), jt.ncols());
        ws.decompose(&jt).unwrap();
        let n = ws.nullspace(RankTolerance::Default);
        let rank = ws.rank(RankTolerance::Default);
        prop_assert_eq!(rank, task.dim());
        prop_assert_eq!(n.ncols(), chain.dof() - rank);
        prop_assert!((&jt * &n).amax() < 1e-13, "|J N| = {:e}", (&jt * &n).amax());
        let eye = DMatrix::<f64>::identity(n.ncols(), n.ncols());
        prop_assert!((n.transpose() * &n - eye).amax() < 1e-13);
        // Manipulability is sqrt(det(J J^T)).
        let det = (&jt * jt.transpose()).determinant();
        prop_assert!((ws.manipulability() - det.sqrt()).abs() <= 1e-10 * det.sqrt().max(1e-300));
        // The singular values are those of J (compare with nalgebra's independent SVD).
        let sv = jt.clone().svd(false, false).singular_values;
        for (a, b) in ws.singular_values().iter().zip(sv.iter()) {
            prop_assert!((a - b).abs() < 1e-12);
        }
    }
}

#[test]
fn rank_tolerances() {
    let j = DMatrix::from_row_slice(2, 3, &[1.0, 0.0, 0.0, 0.0, 1e-9, 0.0]);
    let mut ws = SvdWorkspace::new(2, 3);
    ws.decompose(&j).unwrap();
    assert_eq!(ws.rank(RankTolerance::Default), 2);
    assert_eq!(ws.rank(RankTolerance::Relative(1e-6)), 1);
    assert_eq!(ws.rank(RankTolerance::Absolute(1e-12)), 2);
    assert_eq!(ws.nullspace(RankTolerance::Relative(1e-6)).ncols(), 2);
    assert!(ws.inverse_condition() > 0.0 && ws.inverse_condition() < 1e-8);
}

#[test]
fn svd_rejects_wrong_shape_and_nan() {
    let mut ws = SvdWorkspace::new(2, 3);
    assert!(ws.decompose(&DMatrix::zeros(3, 3)).is_err());
    let mut j = DMatrix::zeros(2, 3);
    j[(1, 2)] = f64::NAN;
    let e = ws.decompose(&j).unwrap_err();
    assert!(e.to_string().contains("non-finite"), "{e}");
}
