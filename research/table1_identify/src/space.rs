//! The scenario space that the identification searches: everything the paper leaves open about the set-up
//! of Table I, as 14 coordinates in the unit box `[0, 1]^14` (a search works on the box; [`decode`] gives the
//! physical scenario).
//!
//! | coordinate | physical quantity | range |
//! |---|---|---|
//! | 0, 1 | tool position of the 7-DoF arm: distance from the shoulder (joint 2, 0.3105 m above the base) and elevation, in the base x-z plane | 0.20 .. 0.78 m, -80 .. 80 deg |
//! | 2, 3, 4 | tool orientation, roll-pitch-yaw in the base frame | +-180, +-90, +-180 deg |
//! | 5, 6, 7 | the shared principal frame `P` of the desired stiffness, roll-pitch-yaw in the tool frame | +-180, +-90, +-180 deg |
//! | 8 | smallest eigenvalue `lambda_1` (the same triple for the translational and the rotational part) | 10^-1 .. 10^3 (N/m, Nm/rad) |
//! | 9, 10 | `log10(lambda_2 / lambda_1)`, `log10(lambda_3 / lambda_2)` | 0.05 .. 1.5 |
//! | 11 | `log10(k_max / lambda_1)`: the joint stiffness range relative to the desired eigenvalues | -1 .. 4 |
//! | 12 | `log10(k_max / k_min)` | 1 .. 6 |
//! | 13 | the platform's mount offset: arm base this far from the yaw axis (x), 0.4 m up | 0 .. 0.3 m |
//!
//! Why these and no more: rotating the whole task about the base z axis is undone by joint 1 (the stiffness is
//! given in the tool frame), so the tool position needs no azimuth; the 10-DoF system (the same arm on an x-y-yaw
//! platform) is given the same tool pose relative to the arm's mount, and its x-y-yaw base makes the answer
//! independent of where on the floor that is. Both systems share the pose, `K_CD`, `G` (eq. 17) and the joint
//! stiffness range, as the captions of Fig. 7 and 8 say.

use nalgebra::Vector3;

/// Number of coordinates of the scenario space.
pub const DIM: usize = 14;

/// Height of the 7-DoF arm's shoulder (joint 2) above its base (fixtures/robots/generate.py).
const SHOULDER_Z: f64 = 0.3105;

/// One scenario of the space, in physical units (SI, radians).
#[derive(Debug, Clone, PartialEq)]
pub struct Scenario {
    /// Tool position in the 7-DoF arm's base frame (m).
    pub position: Vector3<f64>,
    /// Tool orientation, roll-pitch-yaw in the base frame (rad).
    pub tool_rpy: [f64; 3],
    /// Principal frame of the desired stiffness, roll-pitch-yaw in the tool frame (rad).
    pub axes_rpy: [f64; 3],
    /// Eigenvalues of the translational and of the rotational part (N/m and Nm/rad), ascending.
    pub eigenvalues: [f64; 3],
    /// Lower joint stiffness bound (Nm/rad, N/m for the platform's prismatic joints).
    pub k_min: f64,
    /// Upper joint stiffness bound.
    pub k_max: f64,
    /// Distance of the arm's base from the platform's yaw axis (m).
    pub mount_offset: f64,
}

/// `lo + t (hi - lo)` with `t` clamped to `[0, 1]`.
fn lerp(t: f64, lo: f64, hi: f64) -> f64 {
    lo + t.clamp(0.0, 1.0) * (hi - lo)
}

/// The scenario at box coordinates `x` (clamped into the box; `x.len()` must be [`DIM`]).
pub fn decode(x: &[f64]) -> Scenario {
    let pi = std::f64::consts::PI;
    let r = lerp(x[0], 0.20, 0.78);
    let el = lerp(x[1], -80f64.to_radians(), 80f64.to_radians());
    let rpy = |a: f64, b: f64, c: f64| {
        [
            lerp(a, -pi, pi),
            lerp(b, -0.5 * pi, 0.5 * pi),
            lerp(c, -pi, pi),
        ]
    };
    let l1 = 10f64.powf(lerp(x[8], -1.0, 3.0));
    let l2 = l1 * 10f64.powf(lerp(x[9], 0.05, 1.5));
    let l3 = l2 * 10f64.powf(lerp(x[10], 0.05, 1.5));
    let k_max = l1 * 10f64.powf(lerp(x[11], -1.0, 4.0));
    let k_min = k_max / 10f64.powf(lerp(x[12], 1.0, 6.0));
    Scenario {
        position: Vector3::new(r * el.cos(), 0.0, SHOULDER_Z + r * el.sin()),
        tool_rpy: rpy(x[2], x[3], x[4]),
        axes_rpy: rpy(x[5], x[6], x[7]),
        eigenvalues: [l1, l2, l3],
        k_min,
        k_max,
        mount_offset: lerp(x[13], 0.0, 0.3),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn corners_of_the_box_give_the_documented_ranges() {
        let lo = decode(&[0.0; DIM]);
        let hi = decode(&[1.0; DIM]);
        assert!(
            (lo.eigenvalues[0] - 0.1).abs() < 1e-12 && (hi.eigenvalues[0] - 1000.0).abs() < 1e-9
        );
        assert!((lo.mount_offset - 0.0).abs() < 1e-15 && (hi.mount_offset - 0.3).abs() < 1e-15);
        // k_max = lambda_1 10^a, k_min = k_max / 10^b.
        assert!((lo.k_max - 0.01).abs() < 1e-12 && (lo.k_min - 0.001).abs() < 1e-12);
        assert!((hi.k_max / hi.k_min - 1e6).abs() < 1e-3);
        let reach = (lo.position - Vector3::new(0.0, 0.0, SHOULDER_Z)).norm();
        assert!((reach - 0.20).abs() < 1e-12);
        // Outside the box is clamped, not extrapolated.
        assert_eq!(decode(&[2.0; DIM]), hi);
    }

    #[test]
    fn eigenvalues_are_ascending_and_separated() {
        let s = decode(&[0.5; DIM]);
        let ratio = 10f64.powf(0.05);
        assert!(s.eigenvalues[1] >= ratio * s.eigenvalues[0] * (1.0 - 1e-12));
        assert!(s.eigenvalues[2] >= ratio * s.eigenvalues[1] * (1.0 - 1e-12));
    }
}
