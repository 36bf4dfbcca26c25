//! Model analysis at a posture that a user should hear about: revolute joints whose axes coincide (their
//! springs act as one) and joints near or beyond their limits. Heuristics with fixed tolerances, stated here.

use vsa_kinematics::{Chain, KinematicsData};

/// Two axes are the same line when both the angle between them and the offset of one from the other's line
/// are below this (rad, m).
pub const COLLINEAR_TOLERANCE: f64 = 1e-9;

/// A joint is "near its limit" when closer to it than this fraction of its range.
pub const NEAR_LIMIT_FRACTION: f64 = 0.05;

/// Pairs `(a, b)` of rotational joints whose axes are the same line at the posture of `data` (which must
/// hold forward kinematics of `chain`): their Jacobian columns are equal.
pub fn collinear_joint_pairs(chain: &Chain, data: &KinematicsData) -> Vec<(usize, usize)> {
    let joints = chain.joints();
    let mut out = Vec::new();
    for a in 0..joints.len() {
        for b in a + 1..joints.len() {
            if !(joints[a].kind.is_rotational() && joints[b].kind.is_rotational()) {
                continue;
            }
            let (Some(za), Some(zb), Some(pa), Some(pb)) = (
                data.joint_axis(a),
                data.joint_axis(b),
                data.joint_origin(a),
                data.joint_origin(b),
            ) else {
                continue;
            };
            if za.cross(&zb).norm() < COLLINEAR_TOLERANCE
                && (pb - pa).cross(&za).norm() < COLLINEAR_TOLERANCE
            {
                out.push((a, b));
            }
        }
    }
    out
}

/// Signed distance of each joint value to its nearer limit (negative outside the range, `None` for a joint
/// without limits).
pub fn distance_to_limits(chain: &Chain, q: &[f64]) -> Vec<Option<f64>> {
    chain
        .joints()
        .iter()
        .zip(q)
        .map(|(j, &x)| {
            let d = (x - j.limits.lower).min(j.limits.upper - x);
            d.is_finite().then_some(d)
        })
        .collect()
}

/// The warnings of `vsa analyze` about collinear axes and limits, one sentence each.
pub fn model_warnings(chain: &Chain, data: &KinematicsData, q: &[f64]) -> Vec<String> {
    let names = chain.joint_names();
    let mut w: Vec<String> = collinear_joint_pairs(chain, data)
        .into_iter()
        .map(|(a, b)| {
            format!(
                "joints '{}' and '{}' have collinear axes here: their Jacobian columns are equal, only the sum of their compliances matters",
                names[a], names[b]
            )
        })
        .collect();
    for (i, d) in distance_to_limits(chain, q).into_iter().enumerate() {
        let Some(d) = d else { continue };
        let lim = &chain.joints()[i].limits;
        if d < 0.0 {
            w.push(format!(
                "joint '{}' = {} is outside its limits [{}, {}] by {:.4}",
                names[i], q[i], lim.lower, lim.upper, -d
            ));
        } else if d < NEAR_LIMIT_FRACTION * (lim.upper - lim.lower) {
            w.push(format!(
                "joint '{}' is within 5 % of its limit ({d:.4} from it)",
                names[i]
            ));
        }
    }
    w
}
