//! Task-space selection: which rows of the 6 x n Jacobian (and which twist components) a task uses.
//!
//! A task space is any non-empty subset of the six twist directions `[vx, vy, vz, wx, wy, wz]` of the frame
//! the Jacobian is computed in ([`crate::JacobianFrame`]: base axes, or tool axes for the body Jacobian).
//! Presets name the usual ones ([`TaskSpace::PRESETS`]); [`crate::fit_task_space`] picks the one a chain
//! spans at a posture.

use std::fmt;
use std::str::FromStr;

use nalgebra::{DMatrix, Matrix6xX, Vector6};

use crate::error::{KinematicsError, Result};

/// One of the six twist directions, translation first: the row index of the Jacobian is
/// [`TwistDirection::index`].
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum TwistDirection {
    /// Translation along x (row 0).
    Vx,
    /// Translation along y (row 1).
    Vy,
    /// Translation along z (row 2).
    Vz,
    /// Rotation about x, roll (row 3).
    Wx,
    /// Rotation about y, pitch (row 4).
    Wy,
    /// Rotation about z, yaw (row 5).
    Wz,
}

impl TwistDirection {
    /// All six, in row order.
    pub const ALL: [TwistDirection; 6] = [
        TwistDirection::Vx,
        TwistDirection::Vy,
        TwistDirection::Vz,
        TwistDirection::Wx,
        TwistDirection::Wy,
        TwistDirection::Wz,
    ];

    /// Row of the Jacobian (0..6).
    pub fn index(self) -> usize {
        self as usize
    }

    /// The direction of row `index` (`None` for `index >= 6`).
    pub fn from_index(index: usize) -> Option<Self> {
        Self::ALL.get(index).copied()
    }

    /// `"vx"`, `"vy"`, `"vz"`, `"wx"`, `"wy"` or `"wz"`.
    pub fn name(self) -> &'static str {
        ["vx", "vy", "vz", "wx", "wy", "wz"][self.index()]
    }

    /// Whether it is a translation (`vx`, `vy`, `vz`).
    pub fn is_translation(self) -> bool {
        self.index() < 3
    }
}

impl fmt::Display for TwistDirection {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

impl FromStr for TwistDirection {
    type Err = KinematicsError;

    /// Reads `vx` .. `wz` (case-insensitive).
    fn from_str(s: &str) -> Result<Self> {
        let t = s.trim().to_ascii_lowercase();
        Self::ALL
            .into_iter()
            .find(|d| d.name() == t)
            .ok_or_else(|| KinematicsError::UnknownName {
                what: "twist direction",
                name: s.to_string(),
                expected: "vx, vy, vz, wx, wy, wz".into(),
            })
    }
}

/// A selection of `m <= 6` of the six twist components `[vx, vy, vz, wx, wy, wz]` (indices 0..6,
/// translation first), in increasing row order.
///
/// ```
/// use vsa_kinematics::{TaskSpace, TwistDirection};
/// assert_eq!(TaskSpace::PLANAR_XY.dim(), 2);
/// assert_eq!(TaskSpace::PLANAR_XY_YAW.rows(), &[0, 1, 5]);
/// assert!(TaskSpace::from_rows(&[0, 0]).is_err());
/// // Any subset, by name or preset; printed as its preset name if it has one.
/// let t: TaskSpace = "wx, vz, vy".parse()?;
/// assert_eq!(t, TaskSpace::PLANAR_YZ_ROLL);
/// assert_eq!(t.to_string(), "planar-yz-roll");
/// assert_eq!("planar-yz".parse::<TaskSpace>()?.rows(), &[1, 2]);
/// let custom = TaskSpace::from_directions(&[TwistDirection::Vz, TwistDirection::Wy])?;
/// assert_eq!(custom.to_string(), "[vz, wy]");
/// # Ok::<(), vsa_kinematics::KinematicsError>(())
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct TaskSpace {
    rows: [usize; 6],
    m: usize,
}

impl TaskSpace {
    /// All six components (spatial arms).
    pub const SPATIAL: TaskSpace = TaskSpace {
        rows: [0, 1, 2, 3, 4, 5],
        m: 6,
    };
    /// Translational x and y (the planar finger of the paper's section III.A).
    pub const PLANAR_XY: TaskSpace = TaskSpace {
        rows: [0, 1, 0, 0, 0, 0],
        m: 2,
    };
    /// Translational x, y and rotation about z (planar x-y-yaw).
    pub const PLANAR_XY_YAW: TaskSpace = TaskSpace {
        rows: [0, 1, 5, 0, 0, 0],
        m: 3,
    };
    /// Translation only (x, y, z).
    pub const TRANSLATION: TaskSpace = TaskSpace {
        rows: [0, 1, 2, 0, 0, 0],
        m: 3,
    };

    /// Translational y and z (a chain moving in the y-z plane, such as a pendulum about x).
    pub const PLANAR_YZ: TaskSpace = TaskSpace {
        rows: [1, 2, 0, 0, 0, 0],
        m: 2,
    };
    /// Translational x and z.
    pub const PLANAR_XZ: TaskSpace = TaskSpace {
        rows: [0, 2, 0, 0, 0, 0],
        m: 2,
    };
    /// Translational y, z and rotation about x (planar y-z-roll).
    pub const PLANAR_YZ_ROLL: TaskSpace = TaskSpace {
        rows: [1, 2, 3, 0, 0, 0],
        m: 3,
    };
    /// Translational x, z and rotation about y (planar x-z-pitch).
    pub const PLANAR_XZ_PITCH: TaskSpace = TaskSpace {
        rows: [0, 2, 4, 0, 0, 0],
        m: 3,
    };
    /// Rotation only (wx, wy, wz).
    pub const ROTATION: TaskSpace = TaskSpace {
        rows: [3, 4, 5, 0, 0, 0],
        m: 3,
    };

    /// The named presets, by the name [`TaskSpace::from_str`] reads and `Display` prints. `spatial` and
    /// `x-y-yaw` are accepted as aliases of `full` and `planar-xy-yaw`.
    pub const PRESETS: [(&'static str, TaskSpace); 9] = [
        ("full", TaskSpace::SPATIAL),
        ("translation", TaskSpace::TRANSLATION),
        ("rotation", TaskSpace::ROTATION),
        ("planar-xy", TaskSpace::PLANAR_XY),
        ("planar-yz", TaskSpace::PLANAR_YZ),
        ("planar-xz", TaskSpace::PLANAR_XZ),
        ("planar-xy-yaw", TaskSpace::PLANAR_XY_YAW),
        ("planar-yz-roll", TaskSpace::PLANAR_YZ_ROLL),
        ("planar-xz-pitch", TaskSpace::PLANAR_XZ_PITCH),
    ];

    /// A selection of directions in any order (each at most once, at least one).
    pub fn from_directions(directions: &[TwistDirection]) -> Result<Self> {
        let mut rows = [false; 6];
        for d in directions {
            if std::mem::replace(&mut rows[d.index()], true) {
                return Err(KinematicsError::InvalidParameter {
                    name: "task-space direction",
                    value: d.index() as f64,
                    reason: "a direction is listed twice",
                });
            }
        }
        let mut out = [0usize; 6];
        let mut m = 0;
        for (r, _) in rows.iter().enumerate().filter(|(_, on)| **on) {
            out[m] = r;
            m += 1;
        }
        Self::from_rows(&out[..m])
    }

    /// The preset called `name` (see [`TaskSpace::PRESETS`]), `None` if there is none.
    pub fn preset(name: &str) -> Option<Self> {
        let name = name.trim().to_ascii_lowercase();
        let name = match name.as_str() {
            "spatial" => "full",
            "x-y-yaw" => "planar-xy-yaw",
            other => other,
        };
        Self::PRESETS
            .iter()
            .find(|(n, _)| *n == name)
            .map(|(_, t)| *t)
    }

    /// The preset name of this selection, if it has one.
    pub fn preset_name(&self) -> Option<&'static str> {
        Self::PRESETS
            .iter()
            .find(|(_, t)| t == self)
            .map(|(n, _)| *n)
    }

    /// The selected directions, in row order.
    pub fn directions(&self) -> impl Iterator<Item = TwistDirection> + '_ {
        self.rows()
            .iter()
            .filter_map(|&r| TwistDirection::from_index(r))
    }

    /// Whether `direction` is selected.
    pub fn contains(&self, direction: TwistDirection) -> bool {
        self.rows().contains(&direction.index())
    }

    /// A selection from explicit row indices (strictly increasing, each < 6, at least one).
    pub fn from_rows(rows: &[usize]) -> Result<Self> {
        if rows.is_empty() || rows.len() > 6 {
            return Err(KinematicsError::DimensionMismatch {
                what: "task-space rows (1 to 6)",
                expected: 6,
                got: rows.len(),
            });
        }
        let mut out = [0usize; 6];
        for (i, &r) in rows.iter().enumerate() {
            if r >= 6 || (i > 0 && r <= rows[i - 1]) {
                return Err(KinematicsError::InvalidParameter {
                    name: "task-space row",
                    value: r as f64,
                    reason: "rows must be strictly increasing indices in 0..6",
                });
            }
            out[i] = r;
        }
        Ok(TaskSpace {
            rows: out,
            m: rows.len(),
        })
    }

    /// Task dimension `m`.
    pub fn dim(&self) -> usize {
        self.m
    }

    /// The selected row indices.
    pub fn rows(&self) -> &[usize] {
        &self.rows[..self.m]
    }

    /// Copies the selected rows of `j` into `out` (m x n), resizing `out` only if its shape differs.
    pub fn select_jacobian(&self, j: &Matrix6xX<f64>, out: &mut DMatrix<f64>) {
        let n = j.ncols();
        if out.shape() != (self.m, n) {
            *out = DMatrix::zeros(self.m, n);
        }
        for (a, &r) in self.rows().iter().enumerate() {
            for c in 0..n {
                out[(a, c)] = j[(r, c)];
            }
        }
    }

    /// The selected rows of `j` as a new m x n matrix.
    pub fn jacobian(&self, j: &Matrix6xX<f64>) -> DMatrix<f64> {
        let mut out = DMatrix::zeros(self.m, j.ncols());
        self.select_jacobian(j, &mut out);
        out
    }

    /// The selected components of a twist; the remaining entries of the returned 6-vector are zero and the
    /// first `m` hold the selection.
    pub fn select_vector(&self, v: &Vector6<f64>) -> Vector6<f64> {
        let mut out = Vector6::zeros();
        for (a, &r) in self.rows().iter().enumerate() {
            out[a] = v[r];
        }
        out
    }
}

impl fmt::Display for TaskSpace {
    /// The preset name (`planar-yz`) or the list of directions (`[vy, wx]`).
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        if let Some(name) = self.preset_name() {
            return f.write_str(name);
        }
        f.write_str("[")?;
        for (i, d) in self.directions().enumerate() {
            if i > 0 {
                f.write_str(", ")?;
            }
            f.write_str(d.name())?;
        }
        f.write_str("]")
    }
}

impl FromStr for TaskSpace {
    type Err = KinematicsError;

    /// A preset name (`planar-yz`, see [`TaskSpace::PRESETS`]) or directions separated by commas or spaces,
    /// optionally in brackets (`vy, vz, wx` or `[vy, vz, wx]`).
    fn from_str(s: &str) -> Result<Self> {
        if let Some(t) = Self::preset(s) {
            return Ok(t);
        }
        let inner = s.trim().trim_start_matches('[').trim_end_matches(']');
        let parts: Vec<&str> = inner
            .split(|c: char| c == ',' || c.is_whitespace())
            .filter(|p| !p.is_empty())
            .map(|p| p.trim_matches(|c| c == '"' || c == '\''))
            .collect();
        let directions = parts
            .iter()
            .map(|p| p.parse::<TwistDirection>())
            .collect::<Result<Vec<_>>>()
            .map_err(|_| KinematicsError::UnknownName {
                what: "task space",
                name: s.to_string(),
                expected: format!(
                    "a preset ({}) or a list of vx, vy, vz, wx, wy, wz",
                    Self::PRESETS.map(|(n, _)| n).join(", ")
                ),
            })?;
        Self::from_directions(&directions)
    }
}
