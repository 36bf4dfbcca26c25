//! Helpers shared by the integration tests.
#![allow(dead_code)]
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use vsa_kinematics::Chain;

/// Path of a file under the workspace's `fixtures/`.
pub fn fixture(rel: &str) -> String {
    format!("{}/../../fixtures/{}", env!("CARGO_MANIFEST_DIR"), rel)
}

/// (URDF name, tip link) of every robot fixture.
pub const ROBOTS: &[(&str, &str)] = &[
    ("planar2", "tip"),
    ("lwr4", "lwr_flange"),
    ("lwr4_on_base", "lwr_flange"),
    ("lwr4x2", "b_lwr_flange"),
    ("ur5", "ur_tool"),
    ("panda", "panda_flange"),
];

/// Loads a robot fixture.
pub fn robot(name: &str) -> Chain {
    let tip = ROBOTS
        .iter()
        .find(|(n, _)| *n == name)
        .expect("known fixture")
        .1;
    Chain::from_urdf_file(fixture(&format!("robots/{name}.urdf")), None, tip)
        .expect("fixture loads")
}

/// Maps unit-interval samples into the joint ranges (limits capped at +-pi, 5 % margin at each end).
pub fn config_from_unit(chain: &Chain, u: &[f64]) -> Vec<f64> {
    chain
        .lower_limits()
        .iter()
        .zip(chain.upper_limits())
        .zip(u)
        .map(|((l, h), t)| {
            let l = l.max(-std::f64::consts::PI);
            let h = h.min(std::f64::consts::PI);
            l + (h - l) * (0.05 + 0.9 * t)
        })
        .collect()
}
