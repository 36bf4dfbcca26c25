//! The `meshes=` and `package_dirs=` keywords of `view`: the URDF's link meshes drawn on the page, as
//! `vsa view --meshes [--package-dir DIR]...` draws them.

use std::path::PathBuf;

use pyo3::exceptions::PyTypeError;
use pyo3::prelude::*;
use vsa_view::{MeshOptions, Scene};

use crate::error::vsa_err;
use crate::robot::Robot;

/// Which URDF to read the meshes from, and the folders of its `package://` names.
pub(crate) struct MeshRequest {
    urdf: PathBuf,
    options: MeshOptions,
}

/// The URDF file of the `meshes` argument: `False`/`None`: none; `True`: the robot's own URDF file; a path:
/// that URDF file, for a robot built from text. Another type is a `TypeError`.
fn mesh_file(r: &Robot, meshes: Option<&Bound<'_, PyAny>>) -> PyResult<Option<PathBuf>> {
    let Some(v) = meshes.filter(|v| !v.is_none()) else {
        return Ok(None);
    };
    let shown = || v.repr().map_or_else(|_| v.to_string(), |r| r.to_string());
    if let Ok(flag) = v.extract::<bool>() {
        return match (flag, r.urdf_path()) {
            (false, _) => Ok(None),
            (true, Some(p)) => Ok(Some(p.to_path_buf())),
            (true, None) => Err(vsa_err(
                "view: meshes=True needs a robot read with Robot.from_urdf (this one was built \
                 from URDF text, so it has no file); give the URDF file instead: \
                 meshes=\"path/to/robot.urdf\"",
            )),
        };
    }
    let path = v.extract::<PathBuf>().map_err(|_| {
        PyTypeError::new_err(format!(
            "view: meshes must be True, False or the URDF file's path, got {}",
            shown()
        ))
    })?;
    if path.as_os_str().is_empty() {
        return Err(vsa_err(format!(
            "view: meshes must be True, False or the URDF file's path, got {}",
            shown()
        )));
    }
    Ok(Some(path))
}

/// The meshes a view draws: those of [`mesh_file`] with `package_dirs` (folders, only with meshes;
/// `$ROS_PACKAGE_PATH` is searched after them, as by `vsa view`).
pub(crate) fn mesh_request(
    r: &Robot,
    meshes: Option<&Bound<'_, PyAny>>,
    package_dirs: Option<Vec<PathBuf>>,
) -> PyResult<Option<MeshRequest>> {
    let package_dirs = package_dirs.unwrap_or_default();
    match mesh_file(r, meshes)? {
        None if !package_dirs.is_empty() => Err(vsa_err(
            "view: package_dirs applies only with meshes (meshes=True or the URDF file)",
        )),
        None => Ok(None),
        Some(urdf) => Ok(Some(MeshRequest {
            urdf,
            options: MeshOptions::from_front_end(
                package_dirs,
                std::env::var_os("ROS_PACKAGE_PATH"),
                "package_dirs=[...]",
            ),
        })),
    }
}

/// Adds the meshes of `request` to `scene` (as `vsa view --meshes`); each mesh not drawn, or none drawn at
/// all, is also a `UserWarning` (the page says so too).
pub(crate) fn attach(
    py: Python<'_>,
    scene: &mut Scene,
    r: &Robot,
    request: &MeshRequest,
) -> PyResult<()> {
    vsa_view::attach_meshes(scene, &r.chain, &request.urdf, &request.options).map_err(|e| {
        vsa_err(format!(
            "view: meshes from {}: {e} (is it this robot's URDF?)",
            request.urdf.display()
        ))
    })?;
    for note in scene.notes.iter().filter(|n| n.reports_meshes()) {
        crate::error::warn(py, &note.text)?;
    }
    Ok(())
}
