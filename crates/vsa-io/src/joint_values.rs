//! Joint vectors typed by a user (`--q`, `--q0`, a batch line's `q`): the checks of values that are probably
//! a mistake. A value outside the joint's limits is refused unless the caller allows it, a value that looks
//! like degrees on a rotational joint says so, and an absurd magnitude (`1e300`) is refused before anything
//! prints it. Messages name the vector by its [`Input`]; each front end spells it.

use vsa_kinematics::{Chain, JointKind};

use crate::error::{IoError, Result};
use crate::input::{Input, InputWarning};

/// Largest magnitude a joint value may have (rad or m). Beyond it the value is not a joint position
/// (`1e300`, a pasted timestamp) and is refused even where out-of-limit values are allowed.
pub const MAX_JOINT_MAGNITUDE: f64 = 1e3;

/// What to do with a joint value outside the chain's limits.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum LimitPolicy {
    /// An error naming the joint, the value and the limits (the default of every command).
    #[default]
    Refuse,
    /// Accepted with a warning (`--allow-outside-limits`).
    Allow,
}

impl From<bool> for LimitPolicy {
    /// `allow_outside_limits`: `true` is [`LimitPolicy::Allow`].
    fn from(allow_outside_limits: bool) -> Self {
        if allow_outside_limits {
            LimitPolicy::Allow
        } else {
            LimitPolicy::Refuse
        }
    }
}

/// Checks a joint vector given by a user as `input`: one value per joint, every magnitude plausible, every
/// value inside its joint's limits (per `policy`; a refusal is [`IoError::OutsideLimits`]). Returns the
/// warnings to show (out-of-limit values that `policy` allows, degree-like values on unbounded rotational
/// joints).
///
/// ```
/// use vsa_io::{Input, LimitPolicy, check_joint_values};
/// let chain = vsa_kinematics::Chain::from_urdf_file(
///     concat!(env!("CARGO_MANIFEST_DIR"), "/../../fixtures/robots/panda.urdf"), None, "panda_flange")?;
/// let degrees = [0.0, 30.0, 0.0, -90.0, 0.0, 90.0, 45.0];
/// let e = check_joint_values(&chain, &degrees, Input::Q, LimitPolicy::Refuse).unwrap_err();
/// assert!(matches!(e, vsa_io::IoError::OutsideLimits { input: Input::Q, .. }));
/// assert!(check_joint_values(&chain, &[0.0, 0.3, 0.0, -1.5, 0.0, 1.8, 0.7], Input::Q, LimitPolicy::Refuse)?.is_empty());
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
pub fn check_joint_values(
    chain: &Chain,
    q: &[f64],
    input: Input,
    policy: LimitPolicy,
) -> Result<Vec<InputWarning>> {
    crate::check_q(chain, q, input)?;
    // A rotational entry beyond one turn elsewhere in the vector: an entry outside its limits but within
    // one turn is then probably degrees too (`6, -30, 12, -115, ...`).
    let turn = chain.joints().iter().zip(q).position(|(j, v)| {
        j.kind.is_rotational() && v.is_finite() && v.abs() > std::f64::consts::TAU
    });
    let mut warnings = Vec::new();
    let warning = |message| InputWarning { input, message };
    for (i, (joint, &v)) in chain.joints().iter().zip(q).enumerate() {
        let name = &joint.name;
        let unit = if joint.kind.is_rotational() {
            "rad"
        } else {
            "m"
        };
        if !v.is_finite() || v.abs() > MAX_JOINT_MAGNITUDE {
            return Err(IoError::Argument {
                input,
                message: format!(
                    " entry {i} (joint {name}) is {}: not a plausible joint value (|q| <= {MAX_JOINT_MAGNITUDE} {unit})",
                    short(v)
                ),
            });
        }
        let (lo, hi) = (joint.limits.lower, joint.limits.upper);
        let mut hint = degree_hint(joint.kind, v);
        if let Some(j) = turn.filter(|_| hint.is_empty() && !(lo..=hi).contains(&v)) {
            hint = format!(
                ": the vector looks like degrees (entry {j} is {}); joint values are in radians",
                short(q[j])
            );
        }
        if v >= lo && v <= hi {
            if !hint.is_empty() {
                warnings.push(warning(format!(
                    " entry {i} (joint {name}) is {v} rad{hint}"
                )));
            }
            continue;
        }
        let message = format!(
            " entry {i} (joint {name}) is {} {unit}, outside its limits [{}, {}]{hint}",
            short(v),
            short(lo),
            short(hi)
        );
        match policy {
            LimitPolicy::Refuse => return Err(IoError::OutsideLimits { input, message }),
            LimitPolicy::Allow => warnings.push(warning(message)),
        }
    }
    Ok(warnings)
}

/// A search's start posture given outside the limits (allowed by [`LimitPolicy::Allow`]): the searches run
/// inside the limits, so `q0` is clamped into them. Returns the warning that says so (`None` if `q0` was
/// inside), about [`Input::Q0`].
pub fn clamp_start(chain: &Chain, q0: &mut [f64]) -> Option<InputWarning> {
    let moved: Vec<String> = chain
        .joints()
        .iter()
        .zip(q0.iter_mut())
        .filter_map(|(joint, v)| {
            let c = v.clamp(joint.limits.lower, joint.limits.upper);
            let was = *v;
            *v = c;
            (c != was).then(|| format!("{} {} -> {}", joint.name, short(was), short(c)))
        })
        .collect();
    (!moved.is_empty()).then(|| InputWarning {
        input: Input::Q0,
        message: format!(
            " is outside the joint limits; the search starts from it clamped into them ({})",
            moved.join(", ")
        ),
    })
}

/// ": this looks like degrees (...)" for a rotational joint value beyond one turn, empty otherwise.
fn degree_hint(kind: JointKind, v: f64) -> String {
    if kind.is_rotational() && v.abs() > std::f64::consts::TAU {
        format!(
            ": this looks like degrees ({v} deg = {:.4} rad); joint values are in radians",
            v.to_radians()
        )
    } else {
        String::new()
    }
}

/// A number for a message in at most about 12 characters (never 300 digits): as written when that is short, with 4 decimals for ordinary
/// magnitudes (limits such as 2.0943951), in scientific notation otherwise (1e-5, 1e300).
fn short(v: f64) -> String {
    let plain = format!("{v}");
    if plain.len() <= 12 {
        plain
    } else if (1e-3..1e6).contains(&v.abs()) {
        format!("{v:.4}")
    } else {
        format!("{v:.4e}")
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use vsa_kinematics::{ChainBuilder, JointLimits, Pose};

    fn chain() -> Chain {
        let z = nalgebra::Vector3::z();
        ChainBuilder::new("t")
            .revolute("a", Pose::identity(), z, JointLimits::new(-2.0, 2.0))
            .continuous("b", Pose::identity(), z)
            .prismatic("c", Pose::identity(), z, JointLimits::new(0.0, 0.5))
            .build()
            .unwrap()
    }

    #[test]
    fn inside_limits_is_silent() {
        let w =
            check_joint_values(&chain(), &[1.0, 3.0, 0.2], Input::Q, LimitPolicy::Refuse).unwrap();
        assert!(w.is_empty(), "{w:?}");
    }

    #[test]
    fn outside_limits_is_refused_unless_allowed() {
        let e = check_joint_values(&chain(), &[2.5, 0.0, 0.2], Input::Q, LimitPolicy::Refuse)
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("joint a") && e.contains("2.5") && e.contains("[-2, 2]"),
            "{e}"
        );
        assert!(e.contains("allow_outside_limits"), "{e}");
        assert!(!e.contains("degrees"), "{e}");
        let w =
            check_joint_values(&chain(), &[2.5, 0.0, 0.7], Input::Q, LimitPolicy::Allow).unwrap();
        assert_eq!(w.len(), 2, "{w:?}");
        assert!(
            w[1].message.contains("joint c") && w[1].message.contains(" m,"),
            "{w:?}"
        );
    }

    #[test]
    fn degree_like_values_say_so() {
        let e = check_joint_values(&chain(), &[30.0, 0.0, 0.2], Input::Q, LimitPolicy::Refuse)
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("looks like degrees") && e.contains("0.5236 rad"),
            "{e}"
        );
        // On an unbounded joint it is valid, but a warning says it looks like degrees.
        let w =
            check_joint_values(&chain(), &[0.0, 90.0, 0.2], Input::Q, LimitPolicy::Refuse).unwrap();
        assert_eq!(w.len(), 1);
        assert!(
            w[0].message.contains("joint b") && w[0].message.contains("degrees"),
            "{w:?}"
        );
        // A prismatic value beyond 2 pi is metres, not degrees.
        let e = check_joint_values(&chain(), &[0.0, 0.0, 7.0], Input::Q, LimitPolicy::Refuse)
            .unwrap_err()
            .to_string();
        assert!(!e.contains("degrees"), "{e}");
    }

    #[test]
    fn absurd_magnitudes_are_refused_even_when_allowed() {
        for v in [1e300, -1e300, 1e4, f64::NAN, f64::INFINITY] {
            let e = check_joint_values(&chain(), &[0.0, v, 0.2], Input::Q0, LimitPolicy::Allow)
                .unwrap_err()
                .to_string();
            assert!(
                e.contains("q0 entry 1 (joint b)") && e.contains("not a plausible"),
                "{e}"
            );
            assert!(e.len() < 160, "message too long: {e}");
        }
    }

    #[test]
    fn wrong_length_is_refused() {
        let e = check_joint_values(&chain(), &[0.0], Input::Q, LimitPolicy::Allow)
            .unwrap_err()
            .to_string();
        assert!(e.contains("1 values") && e.contains("3 joints"), "{e}");
    }

    #[test]
    fn an_entry_within_one_turn_of_a_vector_in_degrees_says_so() {
        // Entry 0 (6) is within one turn but outside [-2, 2]; entry 1 (90, continuous) shows the vector is
        // in degrees.
        let e = check_joint_values(&chain(), &[6.0, 90.0, 0.2], Input::Q, LimitPolicy::Refuse)
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("entry 0 (joint a) is 6 rad")
                && e.contains("the vector looks like degrees (entry 1 is 90)"),
            "{e}"
        );
        // Without such an entry the message is the plain limit one.
        let e = check_joint_values(&chain(), &[6.0, 1.0, 0.2], Input::Q, LimitPolicy::Refuse)
            .unwrap_err()
            .to_string();
        assert!(!e.contains("degrees"), "{e}");
    }

    #[test]
    fn a_start_outside_the_limits_is_clamped_with_a_warning() {
        let mut q0 = [2.5, 9.0, -0.1];
        let w = clamp_start(&chain(), &mut q0).unwrap().spelled("--q0");
        // The continuous joint has no limits: only a and c move, each to its nearest limit.
        assert_eq!(q0, [2.0, 9.0, 0.0]);
        assert!(w.starts_with("--q0 is outside the joint limits"), "{w}");
        assert!(w.contains("a 2.5 -> 2") && w.contains("c -0.1 -> 0"), "{w}");
        assert!(!w.contains(" b "), "{w}");
        let mut inside = [1.0, 9.0, 0.2];
        assert_eq!(clamp_start(&chain(), &mut inside), None);
        assert_eq!(inside, [1.0, 9.0, 0.2]);
    }
}
