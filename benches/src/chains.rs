//! The chains the plant benches and the forward-dynamics route example measure: the LWR4 fixtures and the
//! last `n` joints of one as a chain of its own.

use vsa_kinematics::{Chain, ChainBuilder, KinematicsError};

/// `fixtures/robots/<name>.urdf` from its base link to `lwr_flange`.
pub fn lwr_fixture(name: &str) -> Result<Chain, KinematicsError> {
    let path = format!(
        "{}/../fixtures/robots/{name}.urdf",
        env!("CARGO_MANIFEST_DIR")
    );
    Chain::from_urdf_file(path, None, "lwr_flange")
}

/// The last `n` joints of `full` (with their bodies and the tip offset) as a chain of its own.
pub fn last_joints(full: &Chain, n: usize) -> Result<Chain, KinematicsError> {
    let mut b = ChainBuilder::new(format!("last {n}"));
    for j in &full.joints()[full.dof() - n..] {
        b = b
            .joint(
                j.name.clone(),
                j.kind,
                j.origin,
                j.axis.into_inner(),
                j.limits,
            )
            .inertia(j.inertia);
    }
    b.fixed(*full.tip_offset()).build()
}
