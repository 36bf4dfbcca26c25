//! The task-file parser: every key changes the problem, every bad value is an error naming file, key and
//! value, and probable mistakes are warnings.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use vsa_io::TaskFile;

fn fixture(rel: &str) -> std::path::PathBuf {
    std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../fixtures")
        .join(rel)
}

fn parse(text: &str) -> TaskFile {
    TaskFile::parse(text, "t.toml").unwrap()
}

fn err(text: &str) -> String {
    match TaskFile::parse(text, "t.toml") {
        Err(e) => e.to_string(),
        Ok(t) => match t
            .desired()
            .and_then(|_| t.weights(t.task_space()?.dim()))
            .and_then(|_| t.pose())
        {
            Err(e) => e.to_string(),
            Ok(_) => panic!("no error for {text}"),
        },
    }
}

#[test]
fn errors_name_the_file_the_key_and_the_value() {
    let e = err("[stiffness]\ntranslational = [1.0, 2.0]\nrotational = [1.0, 2.0, 3.0]\n");
    assert!(
        e.contains("t.toml") && e.contains("translational") && e.contains("[1.0, 2.0]"),
        "{e}"
    );
    assert!(e.contains("3 values"), "{e}");
    let e = err("[stiffness]\ncolour = 1\n");
    assert!(e.contains("t.toml") && e.contains("colour"), "{e}");
    let e = err("[stiffness]\ntask_space = \"planar-ab\"\nmatrix = [[1.0]]\n");
    assert!(
        e.contains("task_space") && e.contains("planar-ab") && e.contains("planar-yz"),
        "{e}"
    );
    let e = err("[stiffness]\ntask_space = [\"vz\", \"vy\"]\nmatrix = [[1.0]]\n");
    assert!(e.contains("out of place"), "{e}");
    let e = err("[stiffness]\nmatrix = [[1.0]]\n[weights]\npreset = \"heavy\"\n");
    assert!(e.contains("heavy") && e.contains("paper"), "{e}");
    let base = "[stiffness]\ntranslational = [1.0, 2.0, 3.0]\nrotational = [1.0, 2.0, 3.0]\n[pose]\nposition = [0.0, 0.0, 0.5]\n";
    let e = err(&format!(
        "{base}quaternion_wxyz = [0.7071, 0.0, 0.7071, 0.0]\n"
    ));
    assert!(
        e.contains("quaternion_wxyz") && e.contains("norm 0.99999"),
        "{e}"
    );
}

#[test]
fn probable_mistakes_are_warnings() {
    let base = "[stiffness]\ntranslational = [1.0, 2.0, 3.0]\nrotational = [1.0, 2.0, 3.0]\n[pose]\nposition = [0.0, 0.0, 0.5]\n";
    let t = parse(&format!(
        "{base}rotation_rpy_deg = [3.14159, 0.0, 1.5708]\n"
    ));
    let w = t.warnings();
    assert!(w.len() == 1 && w[0].contains("looks like radians"), "{w:?}");
    assert!(
        parse(&format!("{base}rotation_rpy_deg = [180.0, 0.0, 30.0]\n"))
            .warnings()
            .is_empty()
    );
    assert!(
        parse(&format!("{base}rotation_rpy_deg = [0.0, 0.0, 1.0]\n"))
            .warnings()
            .is_empty()
    );
    // Within 1e-6 of unit norm: normalised, with a warning.
    let s = std::f64::consts::FRAC_1_SQRT_2;
    let t = parse(&format!(
        "{base}quaternion_wxyz = [{}, 0.0, {}, 0.0]\n",
        s * (1.0 + 5e-7),
        s * (1.0 + 5e-7)
    ));
    let r = t.pose().unwrap();
    assert!((r.rotation.matrix().determinant() - 1.0).abs() < 1e-12);
    assert!(t.warnings()[0].contains("normalised"));
    // Off by round-off only (1 ulp, as from a rotation matrix converted in full precision): no warning.
    let t = parse(&format!(
        "{base}quaternion_wxyz = [{}, 0.0, {}, 0.0]\n",
        s * (1.0 - f64::EPSILON),
        s
    ));
    assert!(t.warnings().is_empty(), "{:?}", t.warnings());
}

#[test]
fn a_planar_yz_task_turns_its_axes_about_x() {
    let t = parse(
        "[stiffness]\ntask_space = \"planar-yz\"\naxes_rpy_deg = [30.0, 0.0, 0.0]\ntranslational = [10.0, 40.0]\n",
    );
    let k = t.desired().unwrap();
    let k = k.matrix();
    let (s, c) = 30f64.to_radians().sin_cos();
    // K = P diag(10, 40) P^T with P the rotation by 30 deg in the y-z plane.
    let want = [
        [10.0 * c * c + 40.0 * s * s, (10.0 - 40.0) * c * s],
        [(10.0 - 40.0) * c * s, 10.0 * s * s + 40.0 * c * c],
    ];
    for r in 0..2 {
        for q in 0..2 {
            assert!((k[(r, q)] - want[r][q]).abs() < 1e-12, "{k}");
        }
    }
    // A rotation that leaves the plane is refused.
    let t = parse(
        "[stiffness]\ntask_space = \"planar-yz\"\naxes_rpy_deg = [0.0, 0.0, 30.0]\ntranslational = [10.0, 40.0]\n",
    );
    assert!(
        t.desired()
            .unwrap_err()
            .to_string()
            .contains("axes_rpy_deg")
    );
    // Directions by list, with rotation: vy, vz, wx.
    let t = parse(
        "[stiffness]\ntask_space = [\"vy\", \"vz\", \"wx\"]\ntranslational = [10.0, 40.0]\nrotational = [3.0]\n",
    );
    let k = t.desired().unwrap();
    assert_eq!(k.dim(), 3);
    assert_eq!(k.matrix()[(2, 2)], 3.0);
    assert_eq!(t.weights(3).unwrap().matrix().nrows(), 3);
}

#[test]
fn every_key_changes_the_problem() {
    let chain =
        vsa_kinematics::Chain::from_urdf_file(fixture("robots/lwr4.urdf"), None, "lwr_flange")
            .unwrap();
    let text = std::fs::read_to_string(fixture("tasks/lwr4_paper_like.toml")).unwrap();
    let base = TaskFile::parse(&text, "a")
        .unwrap()
        .resolve(&chain)
        .unwrap();
    let changed = |from: &str, to: &str| {
        assert!(text.contains(from), "{from}");
        TaskFile::parse(&text.replace(from, to), "b")
            .unwrap()
            .resolve(&chain)
            .unwrap()
    };
    assert_ne!(
        changed("frame = \"tool\"", "frame = \"world\"").frame,
        base.frame
    );
    for (from, to) in [
        ("[0.0, 0.0, 30.0]", "[0.0, 0.0, 40.0]"),
        ("[500.0, 1500.0, 3000.0]", "[600.0, 1500.0, 3000.0]"),
        ("[20.0, 60.0, 150.0]", "[25.0, 60.0, 150.0]"),
    ] {
        assert_ne!(changed(from, to).desired, base.desired, "{from} -> {to}");
    }
    assert_ne!(
        changed("preset = \"paper\"", "preset = \"uniform\"").weights,
        base.weights
    );
    assert_ne!(changed("k_min = 10.0", "k_min = 11.0").bounds, base.bounds);
    assert_ne!(
        changed("k_max = 10000.0", "k_max = 9000.0").bounds,
        base.bounds
    );
    let rigid = changed(
        "k_max = 10000.0",
        "k_max = 10000.0\nrigid = [\"lwr_joint_7\"]",
    );
    assert_ne!(rigid.bounds, base.bounds);
    let per = changed(
        "k_max = 10000.0",
        "k_max = 10000.0\nbounds = { lwr_joint_2 = [20.0, 30.0] }",
    );
    assert_ne!(per.bounds, base.bounds);
    let e = TaskFile::parse(
        &text.replace("k_max = 10000.0", "k_max = 10000.0\nrigid = [\"elbow\"]"),
        "c",
    )
    .unwrap()
    .resolve(&chain)
    .unwrap_err()
    .to_string();
    assert!(
        e.contains("c:") && e.contains("elbow") && e.contains("lwr_joint_1"),
        "{e}"
    );
}

/// Bounds that describe no spring name the key that set them: the global `k_min, k_max` without a joint
/// (they are every joint's), a per-joint entry with its joint's name.
#[test]
fn bad_bounds_name_their_key_and_joint() {
    let chain =
        vsa_kinematics::Chain::from_urdf_file(fixture("robots/lwr4.urdf"), None, "lwr_flange")
            .unwrap();
    let text = std::fs::read_to_string(fixture("tasks/lwr4_paper_like.toml")).unwrap();
    let resolve_err = |from: &str, to: &str| {
        assert!(text.contains(from), "{from}");
        TaskFile::parse(&text.replace(from, to), "b.toml")
            .unwrap()
            .resolve(&chain)
            .unwrap_err()
            .to_string()
    };
    let e = resolve_err("k_min = 10.0", "k_min = -5.0");
    assert!(
        e.starts_with("b.toml: [joints] k_min, k_max = [-5.0, 10000.0]: k_min must be positive"),
        "{e}"
    );
    assert!(!e.contains("joint 0"), "{e}");
    let e = resolve_err(
        "k_max = 10000.0",
        "k_max = 10000.0\nbounds = { lwr_joint_3 = [30.0, 20.0] }",
    );
    assert!(
        e.starts_with("b.toml: [joints] bounds.lwr_joint_3 = [30.0, 20.0]: k_min > k_max"),
        "{e}"
    );
}

/// A fixed-length array with more numbers than it takes is refused (the TOML reader alone would drop the
/// rest), with its line; too few were refused already.
#[test]
fn fixed_length_arrays_refuse_extra_numbers() {
    let text = std::fs::read_to_string(fixture("tasks/lwr4_paper_like.toml")).unwrap();
    let refused = |from: &str, to: &str, needle: &str| {
        assert!(text.contains(from), "{from}");
        let e = err(&text.replace(from, to));
        assert!(e.contains(needle) && e.contains("line "), "{to}: {e}");
    };
    refused(
        "position = [0.45, 0.1, 0.55]",
        "position = [0.45, 0.1, 0.55, 9.0]",
        "invalid length 4, expected 3 numbers",
    );
    refused(
        "rotation_rpy_deg = [180.0, 0.0, 0.0]",
        "rotation_rpy_deg = [180.0, 0.0, 0.0, 45.0]",
        "invalid length 4, expected 3 numbers",
    );
    refused(
        "k_max = 10000.0",
        "k_max = 10000.0\nbounds = { lwr_joint_3 = [5.0, 50.0, 1e9] }",
        "lwr_joint_3: invalid length 3, expected 2 numbers",
    );
    refused(
        "position = [0.45, 0.1, 0.55]",
        "position = [0.45, 0.1]",
        "invalid length 2, expected 3 numbers",
    );
    let q = "position = [0.45, 0.1, 0.55]\nquaternion_wxyz = [1.0, 0.0, 0.0, 0.0, 0.0]";
    let e = err(&text
        .replace("rotation_rpy_deg = [180.0, 0.0, 0.0]\n", "")
        .replace("position = [0.45, 0.1, 0.55]", q));
    assert!(e.contains("invalid length 5, expected 4 numbers"), "{e}");
    let e = err(&text.replace("[0.0, 0.0, 30.0]", "[0.0, 0.0, 30.0, 1.0]"));
    assert!(e.contains("invalid length 4, expected 3 numbers"), "{e}");
}

/// Bounds are checked without a robot too (a task built in Python fails where it is made), and a joint both
/// rigid and bounded is a warning.
#[test]
fn bounds_are_checked_before_a_robot_is_known() {
    let text = std::fs::read_to_string(fixture("tasks/lwr4_paper_like.toml")).unwrap();
    let t = parse(&text.replace("k_min = 10.0", "k_min = 0.0"));
    let e = t.check_bounds().unwrap_err().to_string();
    assert!(e.contains("[joints] k_min, k_max = [0.0, 10000.0]"), "{e}");
    let t = parse(&text.replace(
        "k_max = 10000.0",
        "k_max = 10000.0\nbounds = { elbow = [5.0, 1.0] }\nrigid = [\"elbow\"]",
    ));
    let e = t.check_bounds().unwrap_err().to_string();
    assert!(
        e.contains("[joints] bounds.elbow = [5.0, 1.0]: k_min > k_max"),
        "{e}"
    );
    assert!(
        t.warnings()
            .iter()
            .any(|w| w.contains("'elbow' is rigid and has bounds"))
    );
    assert!(parse(&text).check_bounds().is_ok());
}

/// A NaN in the eigenvalue form names its key and entry.
#[test]
fn non_finite_eigenvalues_and_axes_name_their_key_and_entry() {
    let text = std::fs::read_to_string(fixture("tasks/lwr4_paper_like.toml")).unwrap();
    let e = err(&text.replace("[500.0, 1500.0, 3000.0]", "[500.0, 1500.0, nan]"));
    assert!(
        e.contains("[stiffness] translational = [500.0, 1500.0, NaN]: entry 2 is NaN"),
        "{e}"
    );
    let e = err(&text.replace("[20.0, 60.0, 150.0]", "[nan, 60.0, 150.0]"));
    assert!(
        e.contains("[stiffness] rotational") && e.contains("entry 0 is NaN"),
        "{e}"
    );
    let e = err(&text.replace("[0.0, 0.0, 30.0]", "[0.0, inf, 30.0]"));
    assert!(
        e.contains("[stiffness] axes_rpy_deg") && e.contains("entry 1 is inf"),
        "{e}"
    );
}
