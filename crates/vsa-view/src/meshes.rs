//! The URDF's visual meshes, drawn on the chain: which frame of the chain carries each link of the path (and
//! the links fixed to them), where the mesh sits in that frame, and its triangles (STL, read with `stl_io`).
//! Meshes that cannot be drawn (a file that does not resolve, a format other than STL, too many triangles in
//! all) are skipped, each with a note in the page.

use std::collections::HashMap;
use std::path::{Path, PathBuf};

use nalgebra::{Matrix3, Vector3};
use serde::{Deserialize, Serialize};
use vsa_kinematics::{
    Chain, Pose, UrdfJointType, UrdfModel, forward_kinematics, rotation_from_rpy,
};

use crate::error::{Result, ViewError};
use crate::scene::{Note, NoteKind, Scene, ToolFrame};

/// Where mesh files are looked for and how much the page may carry.
#[derive(Debug, Clone, PartialEq)]
pub struct MeshOptions {
    /// Directories that contain ROS packages (for `package://name/...`), searched after the URDF's own
    /// directory and its parents.
    pub package_dirs: Vec<PathBuf>,
    /// Most triangles drawn in all (default 300 000, a few tens of MB of page); meshes beyond are skipped.
    pub max_triangles: usize,
    /// How the note of a `package://` mesh not found names the way to give package folders (default
    /// `MeshOptions::package_dirs`; the command says `--package-dir`, Python `package_dirs=[...]`).
    pub package_option: String,
}

impl Default for MeshOptions {
    fn default() -> Self {
        MeshOptions {
            package_dirs: Vec::new(),
            max_triangles: 300_000,
            package_option: "MeshOptions::package_dirs".into(),
        }
    }
}

impl MeshOptions {
    /// The options of a front end: the folders it was given, then those of `ros_package_path` (the value
    /// of `$ROS_PACKAGE_PATH`, folders separated as in `$PATH`), with its own name for the folders'
    /// option in notes.
    pub fn from_front_end(
        package_dirs: Vec<PathBuf>,
        ros_package_path: Option<std::ffi::OsString>,
        package_option: &str,
    ) -> Self {
        let mut dirs = package_dirs;
        if let Some(path) = ros_package_path {
            dirs.extend(std::env::split_paths(&path));
        }
        MeshOptions {
            package_dirs: dirs,
            package_option: package_option.into(),
            ..MeshOptions::default()
        }
    }
}

/// One visual mesh of a link, in the frame of the chain that carries it.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct MeshView {
    /// The URDF link.
    pub link: String,
    /// The file as the URDF names it.
    pub file: String,
    /// The carrying frame: `None` for the base, `Some(i)` for joint `i`'s frame (see [`Scene::states`]'
    /// `frames`).
    pub frame: Option<usize>,
    /// The mesh's pose in that frame (its link's fixed offset times the visual `<origin>`).
    pub offset: ToolFrame,
    /// The `<mesh scale>` factors.
    pub scale: [f64; 3],
    /// Vertex positions in mesh coordinates, `x y z` per vertex.
    pub vertices: Vec<f32>,
    /// Triangles, three vertex indices each.
    pub indices: Vec<u32>,
}

/// A link of the chain's drawing: the frame that carries it and its pose in that frame.
type Carrier = (Option<usize>, Pose);

/// The links that move with the chain: those on the path from the base to the tip, and the links fixed to
/// them (through fixed joints only).
fn carriers(model: &UrdfModel, chain: &Chain) -> Result<HashMap<String, Carrier>> {
    let path = model
        .path(Some(chain.base_link()), chain.tip_link())
        .map_err(ViewError::Kinematics)?;
    let mut map = HashMap::new();
    map.insert(chain.base_link().to_string(), (None, Pose::identity()));
    let mut movable = 0;
    for j in path {
        let &(frame, offset) = map.get(&j.parent).ok_or_else(|| {
            input(format!(
                "joint {} has parent {}, which is not on the path",
                j.name, j.parent
            ))
        })?;
        let carrier = if j.joint_type == UrdfJointType::Fixed {
            (frame, offset * j.origin)
        } else {
            movable += 1;
            (Some(movable - 1), Pose::identity())
        };
        map.insert(j.child.clone(), carrier);
    }
    // Links fixed to the moving ones (a hand, a flange, a camera).
    let mut todo: Vec<String> = map.keys().cloned().collect();
    while let Some(link) = todo.pop() {
        let Some(&(frame, offset)) = map.get(&link) else {
            continue;
        };
        for j in model.child_joints(&link) {
            if j.joint_type == UrdfJointType::Fixed && !map.contains_key(&j.child) {
                map.insert(j.child.clone(), (frame, offset * j.origin));
                todo.push(j.child.clone());
            }
        }
    }
    Ok(map)
}

/// A `<mesh filename>` as a file: `package://name/rest` in the URDF's directory or a parent of it (as a
/// directory `name`, or one of them being `name`), then the same for the URDF's real path (when it is
/// reached through a symbolic link), or in `package_dirs`; `file://` absolute; anything else relative to
/// the URDF's directory (or, for a URDF file that is a symbolic link, to the folder of the file it points to).
pub fn resolve_mesh(filename: &str, urdf: &Path, package_dirs: &[PathBuf]) -> Option<PathBuf> {
    let dir = urdf.parent().unwrap_or(Path::new("."));
    if let Some(rest) = filename.strip_prefix("package://") {
        let (package, inner) = rest.split_once('/')?;
        let real = urdf
            .canonicalize()
            .ok()
            .and_then(|p| p.parent().map(Path::to_path_buf));
        let real_roots: Vec<PathBuf> = real
            .iter()
            .flat_map(|r| r.ancestors().map(Path::to_path_buf))
            .collect();
        let roots = dir
            .ancestors()
            .map(Path::to_path_buf)
            .chain(real_roots)
            .chain(package_dirs.iter().cloned());
        for root in roots {
            for candidate in [root.join(package).join(inner), root.join(inner)] {
                let named_package =
                    candidate.starts_with(root.join(package)) || root.ends_with(package);
                if named_package && candidate.is_file() {
                    return Some(candidate);
                }
            }
        }
        return None;
    }
    let file = match filename.strip_prefix("file://") {
        Some(abs) => PathBuf::from(abs),
        None => dir.join(filename),
    };
    if file.is_file() {
        return Some(file);
    }
    // A URDF file that is a symbolic link: a relative name is relative to the file it points to.
    let real = urdf.canonicalize().ok()?;
    let beside = real.parent()?.join(filename);
    (!filename.starts_with("file://") && beside.is_file()).then_some(beside)
}

/// Reads the visual meshes of the chain's links from the URDF at `urdf`. Returns the meshes and the notes
/// for those skipped. Errors only if the URDF itself cannot be read.
pub fn load_meshes(
    urdf: &Path,
    chain: &Chain,
    options: &MeshOptions,
) -> Result<(Vec<MeshView>, Vec<String>)> {
    let text =
        std::fs::read_to_string(urdf).map_err(|e| input(format!("{}: {e}", urdf.display())))?;
    let model = UrdfModel::from_urdf_str(&text)?;
    let carriers = carriers(&model, chain)?;
    let doc =
        roxmltree::Document::parse(&text).map_err(|e| input(format!("{}: {e}", urdf.display())))?;
    let mut meshes = Vec::new();
    let mut notes = Vec::new();
    let mut triangles = 0;
    for link in doc
        .root_element()
        .children()
        .filter(|n| n.has_tag_name("link"))
    {
        let name = link.attribute("name").unwrap_or_default();
        let Some(&(frame, link_offset)) = carriers.get(name) else {
            continue;
        };
        for visual in link.children().filter(|n| n.has_tag_name("visual")) {
            let Some(mesh) = visual
                .descendants()
                .find(|n| n.has_tag_name("mesh") && n.attribute("filename").is_some())
            else {
                continue;
            };
            let file = mesh.attribute("filename").unwrap_or_default().to_string();
            let offset = link_offset * visual_origin(&visual);
            let scale = triple(mesh.attribute("scale")).unwrap_or([1.0; 3]);
            match read_mesh(&file, urdf, options) {
                Ok((vertices, indices))
                    if triangles + indices.len() / 3 <= options.max_triangles =>
                {
                    triangles += indices.len() / 3;
                    meshes.push(MeshView {
                        link: name.to_string(),
                        file,
                        frame,
                        offset: frame_of(&offset),
                        scale,
                        vertices,
                        indices,
                    });
                }
                Ok(_) => notes.push(format!(
                    "{file} (link {name}) not drawn: more than {} triangles in all",
                    options.max_triangles
                )),
                Err(reason) => notes.push(format!("{file} (link {name}) not drawn: {reason}")),
            }
        }
    }
    Ok((meshes, notes))
}

/// Why a mesh file was not found, with the advice that fits its kind of name: package folders for
/// `package://` (named as the front end names them), the folder searched for a relative name.
fn not_found(file: &str, urdf: &Path, options: &MeshOptions) -> String {
    if file.starts_with("package://") {
        format!(
            "the file is not found (give the packages' folder with {})",
            options.package_option
        )
    } else if file.starts_with("file://") {
        "the file is not found".to_string()
    } else {
        // `robot.urdf` has the empty parent: the working directory.
        let dir = urdf.parent().filter(|d| !d.as_os_str().is_empty());
        let dir = dir.unwrap_or(Path::new("."));
        let dir = std::path::absolute(dir).unwrap_or_else(|_| dir.to_path_buf());
        format!(
            "the file is not found (a relative name is read from the URDF's folder, {})",
            dir.display()
        )
    }
}

/// The triangles of a mesh file, or why it is not drawn.
fn read_mesh(
    file: &str,
    urdf: &Path,
    options: &MeshOptions,
) -> std::result::Result<(Vec<f32>, Vec<u32>), String> {
    if !file.to_ascii_lowercase().ends_with(".stl") {
        return Err("only STL meshes are drawn".into());
    }
    let path = resolve_mesh(file, urdf, &options.package_dirs)
        .ok_or_else(|| not_found(file, urdf, options))?;
    let mut reader = std::fs::File::open(&path).map_err(|e| format!("{}: {e}", path.display()))?;
    let mesh =
        stl_io::read_stl(&mut reader).map_err(|e| format!("{}: not STL: {e}", path.display()))?;
    let vertices = mesh.vertices.iter().flat_map(|v| v.0).collect();
    let indices = mesh
        .faces
        .iter()
        .flat_map(|f| f.vertices.map(|i| i as u32))
        .collect();
    Ok((vertices, indices))
}

/// `<origin xyz rpy>` of a visual (identity when absent).
fn visual_origin(visual: &roxmltree::Node<'_, '_>) -> Pose {
    let origin = visual.children().find(|n| n.has_tag_name("origin"));
    let xyz = origin
        .and_then(|o| triple(o.attribute("xyz")))
        .unwrap_or([0.0; 3]);
    let rpy = origin
        .and_then(|o| triple(o.attribute("rpy")))
        .unwrap_or([0.0; 3]);
    Pose::from_parts(Vector3::from(xyz).into(), rotation_from_rpy(rpy))
}

/// Three numbers separated by white space.
fn triple(s: Option<&str>) -> Option<[f64; 3]> {
    let v: Vec<f64> = s?
        .split_whitespace()
        .map(|t| t.parse().ok())
        .collect::<Option<_>>()?;
    (v.len() == 3).then(|| [v[0], v[1], v[2]])
}

fn frame_of(pose: &Pose) -> ToolFrame {
    let r: &Matrix3<f64> = pose.rotation.matrix();
    ToolFrame {
        position: [pose.translation.x, pose.translation.y, pose.translation.z],
        rotation: [0, 1, 2].map(|i| [r[(i, 0)], r[(i, 1)], r[(i, 2)]]),
    }
}

fn input(reason: String) -> ViewError {
    ViewError::InvalidInput {
        what: "meshes",
        reason,
    }
}

/// Adds the URDF's meshes to `scene`: the meshes, a note for each one skipped (instead of the skeleton-only
/// note), and every state's joint frames (forward kinematics at its `q`), which the page places them with.
pub fn attach_meshes(
    scene: &mut Scene,
    chain: &Chain,
    urdf: &Path,
    options: &MeshOptions,
) -> Result<()> {
    let (meshes, notes) = load_meshes(urdf, chain, options)?;
    let mut data = chain.new_data();
    for state in &mut scene.states {
        forward_kinematics(chain, &mut data, &state.q)?;
        state.frames = (0..chain.dof())
            .filter_map(|i| data.joint_frame(i))
            .map(|p| frame_of(&p))
            .collect();
    }
    scene.notes.retain(|n| n.kind != NoteKind::Skeleton);
    if meshes.is_empty() {
        scene
            .notes
            .push(Note::new(NoteKind::NoMesh, crate::NO_MESH_NOTE));
    }
    scene.notes.extend(
        notes
            .into_iter()
            .map(|n| Note::new(NoteKind::MeshNotDrawn, n)),
    );
    scene.meshes = meshes;
    Ok(())
}
