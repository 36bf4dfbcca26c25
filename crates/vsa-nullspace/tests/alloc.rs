//! The evaluator of `B(q)` allocates nothing per evaluation once its first evaluation has sized the inner
//! stiffness solve (counting global allocator, counted per thread).
#![allow(unsafe_code, clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use vsa_kinematics::{Chain, forward_kinematics};
use vsa_nullspace::{Evaluator, StiffnessFrame, StiffnessTask};
use vsa_stiffness::{CartesianStiffness, JointStiffnessBounds, SolveMethod, WeightMatrix};

#[path = "../../vsa-kinematics/tests/common/counting_alloc.rs"]
mod counting_alloc;
use counting_alloc::{Counting, allocations};

#[global_allocator]
static GLOBAL: Counting = Counting;

const Q: [f64; 7] = [0.3, 0.8, -0.4, -1.3, 0.5, 0.9, -0.2];

fn task(chain: &Chain, frame: StiffnessFrame, scale: f64) -> StiffnessTask {
    let mut data = chain.new_data();
    let diag = [1500.0, 1000.0, 800.0, 60.0, 40.0, 30.0].map(|d| d * scale);
    StiffnessTask {
        pose: *forward_kinematics(chain, &mut data, &Q).unwrap(),
        stiffness: CartesianStiffness::diagonal(&diag).unwrap(),
        frame,
        weights: WeightMatrix::paper_eq17(),
        bounds: JointStiffnessBounds::uniform(chain.dof(), 10.0, 1e4).unwrap(),
    }
}

/// `objective` and `objective_and_gradient`, warm and cold (after `reset_warm_start`, with either cold solve
/// method), after `set_task` and `set_warm_stiffness`, in both stiffness frames: no allocation after the
/// first evaluation.
#[test]
fn evaluations_do_not_allocate() {
    let c0 = allocations();
    let probe = std::hint::black_box(vec![0u8; 8]);
    assert!(allocations() > c0 && probe.len() == 8, "the counter works");
    let chain = Chain::from_urdf_file(
        concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/../../fixtures/robots/lwr4.urdf"
        ),
        None,
        "lwr_flange",
    )
    .unwrap();
    for frame in [StiffnessFrame::Tool, StiffnessFrame::World] {
        let (a, b) = (task(&chain, frame, 1.0), task(&chain, frame, 1.05));
        let mut eval = Evaluator::new(&chain, &a).unwrap();
        let mut grad = vec![0.0; 7];
        let mut k = vec![0.0; 7];
        // The first evaluation (the cold global solve) sizes the buffers.
        eval.objective_and_gradient(&Q, &mut grad).unwrap();
        k.copy_from_slice(eval.last_stiffness());

        let before = allocations();
        let mut acc = 0.0;
        for step in 0..40 {
            let mut q = Q;
            q[2] += 0.002 * step as f64;
            match step {
                10 => eval.reset_warm_start(),
                20 => {
                    eval.set_cold_solve_method(SolveMethod::Local);
                    eval.reset_warm_start();
                }
                25 => eval.set_task(&b).unwrap(),
                30 => eval.set_warm_stiffness(&k).unwrap(),
                _ => {}
            }
            acc += if step % 2 == 0 {
                eval.objective_and_gradient(&q, &mut grad).unwrap() + grad[0]
            } else {
                eval.objective(&q).unwrap()
            };
            k.copy_from_slice(eval.last_stiffness());
        }
        let after = allocations();
        assert!(acc.is_finite() && acc > 0.0 && grad.iter().any(|g| *g != 0.0));
        assert_eq!(eval.evaluations(), 41);
        assert_eq!(
            after - before,
            0,
            "{frame:?}: {} allocations in 40 evaluations",
            after - before
        );
    }
}
