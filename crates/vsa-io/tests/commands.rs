//! The command functions of `vsa_io::commands` and the typed values they pass to the front ends: the
//! resolved task's pose, the one spatial check, the inputs named by `Input`, the TOML error's place.

use vsa_io::commands::{OptimizeRequest, optimize};
use vsa_io::{Input, IoError, LimitPolicy, OptimizeRun, SpatialCommand, TaskFile};
use vsa_kinematics::Chain;

fn fixture(rel: &str) -> std::path::PathBuf {
    std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../fixtures")
        .join(rel)
}

fn request(task: vsa_io::Task, q0: Option<Vec<f64>>) -> OptimizeRequest {
    OptimizeRequest {
        task,
        run: OptimizeRun {
            q0,
            representatives: 4,
            ..OptimizeRun::default()
        },
        limits: LimitPolicy::Refuse,
        threads: Some(1),
        progress: Default::default(),
    }
}

/// The resolved task carries the file's pose; without `[pose]` a search names the key, and a planar task
/// is the typed `NotSpatial` error naming the command (once, for every command).
#[test]
fn the_resolved_task_has_its_pose_and_the_spatial_check_is_typed() {
    let lwr = Chain::from_urdf_file(fixture("robots/lwr4.urdf"), None, "lwr_flange").unwrap();
    let file = TaskFile::load(&fixture("tasks/lwr4_paper_like.toml")).unwrap();
    let task = file.resolve(&lwr).unwrap();
    assert_eq!(task.pose, Some(file.pose().unwrap()));
    let spatial = task.spatial(SpatialCommand::Optimize).unwrap();
    assert_eq!(spatial.pose, file.pose().unwrap());
    assert_eq!(spatial.stiffness, task.desired);

    let mut no_pose = task.clone();
    no_pose.pose = None;
    let e = optimize(&lwr, &request(no_pose, None)).unwrap_err();
    assert!(
        matches!(&e, IoError::Missing { key, .. } if key == "[pose]"),
        "{e}"
    );

    let finger = Chain::from_urdf_file(fixture("robots/planar2.urdf"), None, "tip").unwrap();
    let planar = TaskFile::load(&fixture("tasks/finger_planar.toml"))
        .unwrap()
        .resolve(&finger)
        .unwrap();
    for command in [SpatialCommand::Optimize, SpatialCommand::Atlas] {
        let e = planar.check_spatial(command).unwrap_err();
        assert!(
            matches!(e, IoError::NotSpatial { command: c, dim: 2, .. } if c == command),
            "{e}"
        );
    }
    let e = optimize(&finger, &request(planar, None)).unwrap_err();
    assert_eq!(
        e.to_string(),
        format!(
            "{}: optimize needs a spatial (6 x 6) task; task_space has dimension 2",
            fixture("tasks/finger_planar.toml").display()
        )
    );
}

/// The optimize run checks the start posture as the input `q0` (typed, with the refusal of values outside
/// the limits its own variant) and gives the same document as a second identical run.
#[test]
fn the_optimize_run_names_its_inputs_by_their_kind() {
    let lwr = Chain::from_urdf_file(fixture("robots/lwr4.urdf"), None, "lwr_flange").unwrap();
    let task = TaskFile::load(&fixture("tasks/lwr4_paper_like.toml"))
        .unwrap()
        .resolve(&lwr)
        .unwrap();
    let short = optimize(&lwr, &request(task.clone(), Some(vec![0.0; 3]))).unwrap_err();
    assert!(
        matches!(&short, IoError::Argument { input: Input::Q0, message } if message.starts_with(" has 3 values")),
        "{short}"
    );
    assert!(short.to_string().starts_with("q0 has 3 values"), "{short}");
    let outside = optimize(&lwr, &request(task.clone(), Some(vec![3.0; 7]))).unwrap_err();
    assert!(
        matches!(
            outside,
            IoError::OutsideLimits {
                input: Input::Q0,
                ..
            }
        ),
        "{outside}"
    );
    let mut allowed = request(task.clone(), Some(vec![3.0; 7]));
    allowed.limits = LimitPolicy::Allow;
    let done = optimize(&lwr, &allowed).unwrap();
    assert!(
        done.warnings.iter().all(|w| w.input == Input::Q0) && !done.warnings.is_empty(),
        "{:?}",
        done.warnings
    );
    assert!(
        done.warnings.iter().any(|w| w
            .spelled("--q0")
            .starts_with("--q0 is outside the joint limits")),
        "{:?}",
        done.warnings
    );
    let again = optimize(&lwr, &allowed).unwrap();
    let strip = |mut d: vsa_io::OptimizeDocument| {
        d.elapsed_s = 0.0;
        d
    };
    assert_eq!(strip(done.document), strip(again.document));
    let threads = vsa_io::check_threads(0).unwrap_err();
    assert!(
        matches!(
            threads,
            IoError::Argument {
                input: Input::Threads,
                ..
            }
        ),
        "{threads}"
    );
}

/// A TOML error keeps its place as fields: file, line, column, and the key and value of the line.
#[test]
fn the_toml_error_has_its_file_line_column_and_key() {
    let e = TaskFile::parse("[stiffness]\ncolour = 1\n", "bad.toml").unwrap_err();
    let IoError::Parse { file, fault, .. } = &e else {
        panic!("not a parse error: {e}");
    };
    let what = &fault.what;
    let place = fault.place.as_ref().unwrap();
    assert_eq!(file, "bad.toml");
    assert_eq!((place.line, place.column), (2, 1));
    assert_eq!(place.entry, Some(("colour".into(), "1".into())));
    assert!(what.contains("unknown field `colour`"), "{what}");
    assert!(
        e.to_string()
            .starts_with("bad.toml: line 2, column 1: unknown field `colour`"),
        "{e}"
    );
    // A table header is no `key = value` line.
    let e = TaskFile::parse("[stifness]\n", "bad.toml").unwrap_err();
    assert!(
        matches!(&e, IoError::Parse { fault, .. } if fault.place.as_ref().is_some_and(|p| p.line == 1 && p.entry.is_none())),
        "{e}"
    );
}

/// A chain error names the URDF file once: the reader's errors name it themselves, the chain's get it in
/// front.
#[test]
fn a_chain_error_names_the_urdf_file_once() {
    let urdf = fixture("robots/lwr4.urdf");
    let file = urdf.display().to_string();
    let e = vsa_io::load_chain(&urdf, None, "no_such_link").unwrap_err();
    assert!(matches!(e, IoError::Chain { .. }), "{e}");
    assert!(e.to_string().starts_with(&format!("{file}: ")), "{e}");
    let missing = fixture("robots/no_such.urdf");
    let e = vsa_io::load_chain(&missing, None, "tip")
        .unwrap_err()
        .to_string();
    assert_eq!(e.matches(&missing.display().to_string()).count(), 1, "{e}");
}
