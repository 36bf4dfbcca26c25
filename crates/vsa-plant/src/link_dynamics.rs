//! The link side of the plant's model: `qdd = M(q)^-1 (tau + J^T w - C(q, qd) qd - g(q))`, by whichever of
//! the two forward-dynamics algorithms of `vsa-kinematics` is faster for the chain's size.

use nalgebra::{Vector3, Vector6};
use vsa_kinematics::{
    AbaData, Chain, DynamicsData, aba_with_tool_wrench, forward_dynamics_with_tool_wrench,
};

use crate::{PlantState, Result};

/// How the link-side accelerations are computed: the same quantity `M^-1 (tau + J^T w - C qd - g)` by two
/// algorithms of `vsa-kinematics`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum DynamicsRoute {
    /// The articulated-body algorithm, O(n).
    ArticulatedBody,
    /// RNEA + CRBA + Cholesky, O(n^3).
    JointSpace,
}

impl DynamicsRoute {
    /// The faster route for `n` joints, by measurement (`benches/examples/forward_dynamics_routes.rs`,
    /// minimum of batches; the criterion group `forward_dynamics` of `benches/benches/plant.rs`;
    /// docs/PERFORMANCE.md, plant section): with the tool wrench, on the last n joints of the LWR4 on its
    /// base, ABA took 310 / 534 / 607 / 677 / 747 ns for n = 4 / 7 / 8 / 9 / 10 against
    /// 321 / 592 / 692 / 793 / 910 ns for the joint-space route; at n = 3 they tie (235 ns), for n = 1, 2
    /// the joint-space route is 3-4 ns faster.
    fn for_dof(n: usize) -> Self {
        if n >= 4 {
            DynamicsRoute::ArticulatedBody
        } else {
            DynamicsRoute::JointSpace
        }
    }
}

/// The buffers of both routes and the route in use.
#[derive(Debug, Clone)]
pub(crate) struct LinkDynamics {
    /// The algorithm of [`LinkDynamics::accelerations`] ([`DynamicsRoute::for_dof`]).
    pub(crate) route: DynamicsRoute,
    /// Joint-space dynamics (the forward dynamics of small chains, the energies).
    joint_space: DynamicsData,
    /// Articulated-body buffers (the forward dynamics from 4 joints on).
    aba: AbaData,
}

impl LinkDynamics {
    /// Buffers for `chain`, the route chosen by its number of joints.
    pub(crate) fn new(chain: &Chain) -> Self {
        LinkDynamics {
            route: DynamicsRoute::for_dof(chain.dof()),
            joint_space: DynamicsData::new(chain),
            aba: AbaData::new(chain),
        }
    }

    /// Sets the gravity of both routes (m/s^2, base frame).
    pub(crate) fn set_gravity(&mut self, g: Vector3<f64>) {
        self.joint_space.gravity = g;
        self.aba.gravity = g;
    }

    /// The joint-space buffers (for the energies).
    pub(crate) fn joint_space(&mut self) -> &mut DynamicsData {
        &mut self.joint_space
    }

    /// The link accelerations at the state `s` under the joint torques `tau` and the tool wrench `wrench`
    /// (base axes at the tool point, force first).
    pub(crate) fn accelerations(
        &mut self,
        chain: &Chain,
        s: &PlantState,
        tau: &[f64],
        wrench: &Vector6<f64>,
    ) -> Result<&[f64]> {
        Ok(match self.route {
            DynamicsRoute::ArticulatedBody => {
                aba_with_tool_wrench(chain, &mut self.aba, &s.q, &s.qd, tau, wrench)?
            }
            DynamicsRoute::JointSpace => forward_dynamics_with_tool_wrench(
                chain,
                &mut self.joint_space,
                &s.q,
                &s.qd,
                tau,
                wrench,
            )?,
        })
    }
}

#[cfg(test)]
mod tests {
    #![allow(clippy::unwrap_used)]

    use super::*;
    use crate::{ActuatorCommand, ActuatorParams, Integrator, Plant};
    use nalgebra::Vector6;
    use vsa_kinematics::{ChainBuilder, JointLimits, SpatialInertia, pose_from_xyz_rpy};

    /// A 5-joint chain (four revolute, one prismatic) with mass in every body.
    fn chain5() -> Chain {
        let mut b = ChainBuilder::new("five");
        for i in 0..5 {
            let origin = pose_from_xyz_rpy([0.0, 0.1, 0.3], [0.4 * i as f64, 0.3, 0.0]);
            let limits = JointLimits::symmetric(2.0);
            b = if i == 2 {
                b.prismatic(format!("j{i}"), origin, nalgebra::Vector3::x(), limits)
            } else {
                b.revolute(format!("j{i}"), origin, nalgebra::Vector3::z(), limits)
            };
            b = b.inertia(SpatialInertia {
                mass: 1.0 + i as f64,
                com: nalgebra::Vector3::new(0.05, 0.0, 0.15),
                inertia: nalgebra::Matrix3::from_diagonal_element(0.02),
            });
        }
        b.build().unwrap()
    }

    #[test]
    fn route_by_dof() {
        assert_eq!(DynamicsRoute::for_dof(2), DynamicsRoute::JointSpace);
        assert_eq!(DynamicsRoute::for_dof(4), DynamicsRoute::ArticulatedBody);
        assert_eq!(DynamicsRoute::for_dof(7), DynamicsRoute::ArticulatedBody);
    }

    /// Both routes give the same motion (to rounding) under gravity, a command and a tool wrench, for
    /// both integrators.
    #[test]
    fn both_routes_give_the_same_motion() {
        let chain = chain5();
        let q0 = [0.1, -0.3, 0.05, 0.6, -0.2];
        let k = [300.0; 5];
        for integrator in [Integrator::Rk4, Integrator::SemiImplicitEuler] {
            let mut ends = Vec::new();
            for route in [DynamicsRoute::ArticulatedBody, DynamicsRoute::JointSpace] {
                let mut p = Plant::new(&chain, ActuatorParams::default(), integrator, &q0, &k)
                    .unwrap()
                    .with_route(route);
                let mut cmd = ActuatorCommand::hold(&q0, &k);
                cmd.equilibrium[1] += 0.2;
                cmd.torque[3] = 0.5;
                p.set_command(&cmd).unwrap();
                p.set_wrench(Vector6::new(3.0, -2.0, 1.0, 0.1, 0.0, -0.1))
                    .unwrap();
                for _ in 0..2000 {
                    p.step(1e-4).unwrap();
                }
                ends.push(p.state().clone());
            }
            let (a, b) = (&ends[0], &ends[1]);
            let moved =
                a.q.iter()
                    .zip(&q0)
                    .map(|(x, y)| (x - y).abs())
                    .fold(0.0, f64::max);
            assert!(
                moved > 1e-3,
                "{integrator:?}: the chain hardly moved ({moved})"
            );
            for i in 0..5 {
                assert!(
                    (a.q[i] - b.q[i]).abs() < 1e-11,
                    "{integrator:?} q[{i}]: {} vs {}",
                    a.q[i],
                    b.q[i]
                );
                assert!((a.qd[i] - b.qd[i]).abs() < 1e-9, "{integrator:?} qd[{i}]");
            }
        }
    }
}
