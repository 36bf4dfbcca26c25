//! The error vector of eq. (11).
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use nalgebra::{DMatrix, Rotation3, Unit, Vector3};
use proptest::prelude::*;
use vsa_stiffness::{AxisDefinition, CartesianStiffness, error_vector};

fn rot(axis: &[f64], angle: f64) -> Rotation3<f64> {
    Rotation3::from_axis_angle(
        &Unit::new_normalize(Vector3::new(axis[0], axis[1], axis[2])),
        angle,
    )
}

proptest! {
    #[test]
    fn known_rotation_of_the_principal_frame_is_measured(
        a1 in proptest::collection::vec(-1.0..1.0f64, 3), t1 in -3.0..3.0f64,
        a2 in proptest::collection::vec(-1.0..1.0f64, 3), delta in 0.0..80.0f64,
        flip in 0usize..4,
    ) {
        prop_assume!(Vector3::new(a1[0], a1[1], a1[2]).norm() > 0.1 && Vector3::new(a2[0], a2[1], a2[2]).norm() > 0.1);
        let p = rot(&a1, t1);
        // Obtained frame: rotated by delta degrees, then with two axes flipped (same axes, other signs).
        let s = [[1.0, 1.0, 1.0], [1.0, -1.0, -1.0], [-1.0, 1.0, -1.0], [-1.0, -1.0, 1.0]][flip];
        let q = p * rot(&a2, delta.to_radians());
        let qf = Rotation3::from_matrix_unchecked(q.matrix() * nalgebra::Matrix3::from_diagonal(&Vector3::new(s[0], s[1], s[2])));
        let lt = [100.0, 300.0, 900.0];
        let lr = [5.0, 10.0, 40.0];
        let d = CartesianStiffness::from_principal_axes(&p, lt, lr).unwrap();
        let o = CartesianStiffness::from_principal_axes(&qf, lt, lr).unwrap();
        let e = error_vector(&d, &o).unwrap();
        prop_assert_eq!(e.axis_t.definition, AxisDefinition::Full);
        let at = e.axis_t.angle_deg.unwrap();
        let ar = e.axis_r.angle_deg.unwrap();
        prop_assert!((at - delta).abs() < 1e-6, "{} vs {}", at, delta);
        prop_assert!((ar - delta).abs() < 1e-6);
        prop_assert!(e.rel_t < 1e-12 && e.rel_r < 1e-12 && e.coupling < 1e-9);
    }
}

#[test]
fn relative_errors_and_coupling() {
    let d = CartesianStiffness::diagonal(&[100.0, 200.0, 300.0, 1.0, 2.0, 3.0]).unwrap();
    let mut m = DMatrix::from_diagonal(&nalgebra::DVector::from_vec(vec![
        200.0, 400.0, 600.0, 1.0, 2.0, 3.0,
    ]));
    m[(0, 4)] = 0.5;
    m[(4, 0)] = 0.5;
    m[(2, 3)] = -0.7;
    m[(3, 2)] = -0.7;
    let o = CartesianStiffness::new(m).unwrap();
    let e = error_vector(&d, &o).unwrap();
    // |l - 2l| / (1.5 l) = 2/3 for every translational eigenvalue (the coupling is outside the blocks).
    assert!((e.rel_t - 2.0 / 3.0).abs() < 1e-12, "{}", e.rel_t);
    assert!(e.rel_r.abs() < 1e-12);
    assert_eq!(e.coupling, 0.7);
}

#[test]
fn isotropic_and_axisymmetric_blocks_are_flagged() {
    let iso = CartesianStiffness::diagonal(&[100.0, 100.0, 100.0, 5.0, 5.0, 9.0]).unwrap();
    let other = CartesianStiffness::from_principal_axes(
        &rot(&[1.0, 2.0, 3.0], 0.4),
        [50.0, 100.0, 200.0],
        [5.0, 5.0, 9.0],
    )
    .unwrap();
    let e = error_vector(&iso, &other).unwrap();
    assert_eq!(e.axis_t.definition, AxisDefinition::Undefined);
    assert_eq!(e.axis_t.angle_deg, None);
    // Rotational: eigenvalues (5, 5, 9): only the axis of 9 is defined; it was rotated by 0.4 rad about
    // (1,2,3)/|.|, so its angle is the angle between z and R z.
    assert_eq!(e.axis_r.definition, AxisDefinition::UniqueAxisOnly);
    let z = Vector3::z();
    let expect = (rot(&[1.0, 2.0, 3.0], 0.4) * z).dot(&z).acos().to_degrees();
    assert!((e.axis_r.angle_deg.unwrap() - expect).abs() < 1e-6);
}

#[test]
fn error_vector_needs_6x6() {
    let d = CartesianStiffness::diagonal(&[1.0, 2.0]).unwrap();
    assert!(error_vector(&d, &d).is_err());
}
