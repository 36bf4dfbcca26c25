//! The `meshes=` and `package_dirs=` keywords of `view`: the URDF's link meshes drawn on the page, as
//! `vsa view --meshes [--package-dir DIR]...` draws them.

use std::path::PathBuf;

use pyo3::prelude::*;
use pyo3::types::PyDict;
use vsa_view::{MeshOptions, Scene};

use crate::error::vsa_err;
use crate::robot::Robot;

/// The keywords read here (every kind of view takes them).
pub(crate) const MESH_KEYWORDS: [&str; 2] = ["meshes", "package_dirs"];

/// Which URDF to read the meshes from, and the folders of its `package://` names.
pub(crate) struct MeshRequest {
    urdf: PathBuf,
    options: MeshOptions,
}

/// Reads `meshes` (`False`/`None`: none; `True`: the robot's own URDF file; a path: that URDF file, for a
/// robot built from text) and `package_dirs` (a list of folders, only with meshes; `$ROS_PACKAGE_PATH` is
/// searched after them, as by `vsa view`) from the keywords, and
/// removes them from `options` so that the view's other keywords can be checked on their own.
pub(crate) fn take_mesh_request(
    r: &Robot,
    options: Option<&Bound<'_, PyDict>>,
) -> PyResult<Option<MeshRequest>> {
    let Some(d) = options else {
        return Ok(None);
    };
    let meshes = d.get_item("meshes")?.filter(|v| !v.is_none());
    let dirs = d.get_item("package_dirs")?.filter(|v| !v.is_none());
    for key in MESH_KEYWORDS {
        if d.contains(key)? {
            d.del_item(key)?;
        }
    }
    let urdf = match meshes {
        None => None,
        Some(v) if v.extract::<bool>().is_ok() => match (v.extract::<bool>()?, r.urdf_path()) {
            (false, _) => None,
            (true, Some(p)) => Some(p.to_path_buf()),
            (true, None) => {
                return Err(vsa_err(
                    "view: meshes=True needs a robot read with Robot.from_urdf (this one was built \
                     from URDF text, so it has no file); give the URDF file instead: \
                     meshes=\"path/to/robot.urdf\"",
                ));
            }
        },
        Some(v) => {
            let path = v
                .extract::<PathBuf>()
                .ok()
                .filter(|p| !p.as_os_str().is_empty());
            Some(path.ok_or_else(|| {
                vsa_err(format!(
                    "view: meshes must be True, False or the URDF file's path, got {}",
                    v.repr().map_or_else(|_| v.to_string(), |r| r.to_string())
                ))
            })?)
        }
    };
    let package_dirs: Vec<PathBuf> = match dirs {
        None => Vec::new(),
        Some(v) => v.extract().map_err(|_| {
            vsa_err(format!(
                "view: package_dirs must be a list of folders, got {v}"
            ))
        })?,
    };
    match urdf {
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
    for note in &scene.notes {
        if note.contains("not drawn") || note == vsa_view::NO_MESH_NOTE {
            crate::error::warn(py, note)?;
        }
    }
    Ok(())
}
