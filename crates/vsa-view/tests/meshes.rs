//! URDF meshes on the chain: which frame carries each link, where the mesh sits, what is skipped and why,
//! and that every option changes what is drawn.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use std::path::{Path, PathBuf};

use crate::common::{TestResult, paper_like_task};
use vsa_kinematics::{Chain, Pose, forward_kinematics};
use vsa_nullspace::{Evaluator, StiffnessFrame};
use vsa_view::{MeshOptions, attach_meshes, load_meshes, posture_scene, resolve_mesh};

fn fixture_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../fixtures/robots/lwr4_meshes")
}

fn urdf() -> PathBuf {
    fixture_dir().join("lwr4_meshes.urdf")
}

fn chain() -> Chain {
    Chain::from_urdf_file(urdf(), None, "lwr_flange").unwrap()
}

fn pose(f: &vsa_view::ToolFrame) -> Pose {
    let r = nalgebra::Matrix3::from_fn(|i, j| f.rotation[i][j]);
    Pose::from_parts(
        nalgebra::Vector3::from(f.position).into(),
        nalgebra::Rotation3::from_matrix_unchecked(r),
    )
}

#[test]
fn stl_meshes_are_read_and_the_others_are_named_in_notes() -> TestResult {
    let (meshes, notes) = load_meshes(&urdf(), &chain(), &MeshOptions::default())?;
    let links: Vec<&str> = meshes.iter().map(|m| m.link.as_str()).collect();
    assert_eq!(
        links,
        ["lwr_base_link", "lwr_link_2", "lwr_link_4", "lwr_flange"]
    );
    // The ASCII cube: 8 distinct vertices, 12 triangles; the binary tetrahedron: 4 and 4.
    assert_eq!(
        (meshes[0].vertices.len(), meshes[0].indices.len()),
        (24, 36)
    );
    assert_eq!(
        (meshes[1].vertices.len(), meshes[1].indices.len()),
        (12, 12)
    );
    assert_eq!(meshes[1].scale, [2.0, 2.0, 2.0]);
    assert_eq!(notes.len(), 2, "{notes:?}");
    assert!(
        notes[0].contains("link5.dae") && notes[0].contains("only STL"),
        "{notes:?}"
    );
    assert!(
        notes[1].contains("missing.stl") && notes[1].contains("not found"),
        "{notes:?}"
    );
    // A relative name: the advice names the folder it was read from, not a package folder.
    assert!(
        notes[1].contains("read from the URDF's folder") && !notes[1].contains("--package-dir"),
        "{notes:?}"
    );
    Ok(())
}

#[test]
fn each_mesh_rides_on_the_frame_of_its_link() -> TestResult {
    let chain = chain();
    let (meshes, _) = load_meshes(&urdf(), &chain, &MeshOptions::default())?;
    let frames: Vec<Option<usize>> = meshes.iter().map(|m| m.frame).collect();
    // Base; link 2 is the child of joint 2 (index 1); link 4 of joint 4; the flange is fixed to link 7.
    assert_eq!(frames, [None, Some(1), Some(3), Some(6)]);
    // The visual <origin xyz="0 0 0.1" rpy="0 0 0.5"> of link 2.
    let o = pose(&meshes[1].offset);
    assert!((o.translation.vector - nalgebra::Vector3::new(0.0, 0.0, 0.1)).norm() < 1e-15);
    assert!((o.rotation.angle() - 0.5).abs() < 1e-15);
    // Independent check: the flange mesh (no visual origin) sits at the tool pose of forward kinematics.
    let q = [0.3, -0.7, 0.2, 1.1, -0.4, 0.9, 0.6];
    let mut data = chain.new_data();
    let tool = *forward_kinematics(&chain, &mut data, &q)?;
    let flange = data.joint_frame(6).unwrap() * pose(&meshes[3].offset);
    assert!((flange.translation.vector - tool.translation.vector).norm() < 1e-14);
    assert!((flange.rotation.matrix() - tool.rotation.matrix()).norm() < 1e-14);
    Ok(())
}

#[test]
fn attached_meshes_get_the_joint_frames_of_every_state() -> TestResult {
    let chain = chain();
    let task = paper_like_task(&chain, StiffnessFrame::Tool)?;
    let q = vec![0.1, 0.5, -0.2, -1.2, 0.3, 0.8, 0.0];
    let best = Evaluator::new(&chain, &task)?.solve_full(&q)?;
    let mut scene = posture_scene(&chain, &task, &q, &best.k)?;
    assert!(scene.notes.iter().any(|n| n == vsa_view::SKELETON_NOTE));
    attach_meshes(&mut scene, &chain, &urdf(), &MeshOptions::default())?;
    assert_eq!(scene.meshes.len(), 4);
    assert!(!scene.notes.iter().any(|n| n == vsa_view::SKELETON_NOTE));
    assert_eq!(
        scene
            .notes
            .iter()
            .filter(|n| n.contains("not drawn"))
            .count(),
        2
    );
    let state = &scene.states[0];
    assert_eq!(state.frames.len(), 7);
    for (i, j) in state.joints.iter().enumerate() {
        assert_eq!(state.frames[i].position, j.origin, "joint {i}");
    }
    // The scene with meshes goes through JSON and the page.
    let back = vsa_view::Scene::from_json(&scene.to_json()?)?;
    assert_eq!(back, scene);
    assert!(vsa_view::render_html(&scene)?.contains("\"meshes\""));
    Ok(())
}

#[test]
fn the_triangle_budget_and_the_package_folders_change_what_is_drawn() -> TestResult {
    let chain = chain();
    // 16 triangles allow the tetrahedra (4 each) but not the cubes (12 each) after the first mesh.
    let small = MeshOptions {
        max_triangles: 16,
        ..MeshOptions::default()
    };
    let (meshes, notes) = load_meshes(&urdf(), &chain, &small)?;
    let links: Vec<&str> = meshes.iter().map(|m| m.link.as_str()).collect();
    assert_eq!(links, ["lwr_base_link", "lwr_link_2"]);
    assert!(
        notes.iter().any(|n| n.contains("more than 16 triangles")),
        "{notes:?}"
    );
    // A URDF elsewhere finds `package://lwr4_meshes/...` only through a package folder.
    let elsewhere = Path::new(env!("CARGO_TARGET_TMPDIR")).join("robot.urdf");
    let name = "package://lwr4_meshes/meshes/box.stl";
    assert_eq!(resolve_mesh(name, &elsewhere, &[]), None);
    let packages = [fixture_dir().join("..")];
    let found = resolve_mesh(name, &elsewhere, &packages).unwrap();
    assert!(
        found.ends_with("lwr4_meshes/meshes/box.stl"),
        "{}",
        found.display()
    );
    // A URDF reached through a symbolic link to its folder finds its package through the real path.
    #[cfg(unix)]
    {
        let link =
            Path::new(env!("CARGO_TARGET_TMPDIR")).join(format!("linked-{}", std::process::id()));
        let _ = std::fs::remove_file(&link);
        std::os::unix::fs::symlink(fixture_dir(), &link)?;
        let through = link.join(urdf().file_name().unwrap());
        assert!(!link.ancestors().any(|a| a.ends_with("lwr4_meshes")));
        let found = resolve_mesh(name, &through, &[]);
        std::fs::remove_file(&link)?;
        assert!(found.is_some_and(|f| f.ends_with("lwr4_meshes/meshes/box.stl")));
    }
    // A URDF file that is itself a symbolic link: package and relative names both resolve.
    #[cfg(unix)]
    {
        let file = Path::new(env!("CARGO_TARGET_TMPDIR"))
            .join(format!("linked-{}.urdf", std::process::id()));
        let _ = std::fs::remove_file(&file);
        std::os::unix::fs::symlink(urdf().canonicalize()?, &file)?;
        let package = resolve_mesh(name, &file, &[]);
        let relative = resolve_mesh("meshes/tetra.stl", &file, &[]);
        std::fs::remove_file(&file)?;
        assert!(
            package.is_some() && relative.is_some(),
            "{package:?} {relative:?}"
        );
    }
    // Relative names are relative to the URDF's folder.
    assert!(resolve_mesh("meshes/tetra.stl", &urdf(), &[]).is_some());
    assert_eq!(resolve_mesh("meshes/tetra.stl", &elsewhere, &[]), None);
    Ok(())
}

/// The front end's options: its folders, then those of `$ROS_PACKAGE_PATH`; a `package://` mesh not found
/// names the front end's own option.
#[test]
fn front_end_options_add_the_ros_package_path_and_name_their_option() -> TestResult {
    let os = std::env::join_paths(["/opt/a", "/opt/b"])?;
    let o = MeshOptions::from_front_end(vec!["/mine".into()], Some(os), "package_dirs=[...]");
    let dirs: Vec<&str> = o.package_dirs.iter().filter_map(|p| p.to_str()).collect();
    assert_eq!(dirs, ["/mine", "/opt/a", "/opt/b"]);
    assert_eq!(
        MeshOptions::from_front_end(Vec::new(), None, "x").package_dirs,
        Vec::<std::path::PathBuf>::new()
    );
    // A URDF whose package:// mesh is nowhere: the note names the option given.
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join(format!("pkg-{}", std::process::id()));
    std::fs::create_dir_all(&dir)?;
    let text = std::fs::read_to_string(urdf())?
        .replace("meshes/missing.stl", "package://nowhere/missing.stl");
    let moved = dir.join("r.urdf");
    std::fs::write(&moved, text)?;
    let (_, notes) = load_meshes(&moved, &chain(), &o)?;
    let note = notes
        .iter()
        .find(|n| n.contains("nowhere"))
        .cloned()
        .unwrap_or_default();
    assert!(
        note.contains("give the packages' folder with package_dirs=[...]"),
        "{notes:?}"
    );
    // A relative name not found: the note names the URDF's folder as an absolute path.
    let rel = dir.join("rel.urdf");
    std::fs::write(&rel, std::fs::read_to_string(urdf())?)?;
    let (_, notes) = load_meshes(&rel, &chain(), &o)?;
    let missing = notes
        .iter()
        .find(|n| n.contains("missing.stl"))
        .cloned()
        .unwrap_or_default();
    assert!(
        missing.contains(&format!("read from the URDF's folder, {}", dir.display())),
        "{missing}"
    );
    std::fs::remove_dir_all(&dir)?;
    Ok(())
}
