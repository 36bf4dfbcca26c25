//! The closed-loop experiments of Fig. 6 on the simulated robot: small-force accuracy, the
//! large-deflection advantage of the two-layer controller, conservativeness in the quasi-static limit, the
//! ablation of the terms of eq. (16), and every experiment option.

use vsa_control::TwoLayerOptions;
use vsa_kinematics::{Chain, JacobianFrame, TaskSpace, compute_jacobian, forward_kinematics};
use vsa_plant::ActuatorParams;
use vsa_stiffness::{CartesianStiffness, JointStiffnessBounds, cartesian_stiffness};

use super::ablation::{AblationVariant, ablation};
use super::experiments::{
    ForceLoop, Staircase, loop_experiment, push_experiment, staircase_experiment,
};
use super::setup::{ControllerKind, PushOptions, Scenario};

const Q0: [f64; 7] = [0.0, 0.6, 0.0, -1.6, 0.0, 0.9, 0.0];
const TURN: ForceLoop = ForceLoop {
    from_deg: 0.0,
    to_deg: 90.0,
};

fn lwr4() -> Chain {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../fixtures/robots/lwr4.urdf");
    Chain::from_urdf_file(path, None, "lwr_flange").unwrap()
}

/// The pose at Q0 and a stiffness low along y (soft base joint) and high elsewhere.
fn setup() -> (
    Chain,
    vsa_kinematics::Pose,
    CartesianStiffness,
    JointStiffnessBounds,
) {
    let chain = lwr4();
    let mut data = chain.new_data();
    let x_d = *forward_kinematics(&chain, &mut data, &Q0).unwrap();
    let j = TaskSpace::SPATIAL
        .jacobian(compute_jacobian(&chain, &mut data, &Q0, JacobianFrame::WorldAligned).unwrap());
    let k =
        cartesian_stiffness(&j, &[60.0, 2000.0, 2000.0, 2000.0, 2000.0, 2000.0, 2000.0]).unwrap();
    let bounds = JointStiffnessBounds::uniform(7, 10.0, 5000.0).unwrap();
    (chain, x_d, k, bounds)
}

fn scenario(chain: &Chain) -> Scenario<'_> {
    let (_, x_d, desired, bounds) = setup();
    Scenario {
        chain,
        x_d,
        desired,
        bounds,
        q_seed: Q0.to_vec(),
    }
}

fn options(peak: f64, ramp: f64, directions: usize) -> PushOptions {
    PushOptions {
        directions,
        peak_force: peak,
        ramp,
        hold: 1.0,
        params: ActuatorParams {
            link_damping: 10.0,
            ..Default::default()
        },
        ..PushOptions::default()
    }
}

#[test]
fn small_forces_match_the_ideal_compliance_within_one_percent() {
    let chain = lwr4();
    let r = push_experiment(&scenario(&chain), &options(0.5, 1.0, 4)).unwrap();
    assert_eq!(r.traces.len(), 8);
    for t in &r.traces {
        let e = t.peak_error();
        println!(
            "{} {:>5.0} deg: {:.3} %",
            t.controller.name(),
            t.direction_deg,
            100.0 * e
        );
        assert!(
            e < 0.01,
            "{} at {} deg: {e}",
            t.controller.name(),
            t.direction_deg
        );
        assert_eq!(t.saturated, 0);
    }
}

#[test]
fn two_layer_keeps_the_stiffness_for_large_deflections_where_eq13_drifts() {
    let chain = lwr4();
    let mut o = options(15.0, 3.0, 8);
    o.directions = 8;
    let r = push_experiment(&scenario(&chain), &o).unwrap();
    for d in [1usize, 2] {
        // 45 and 90 degrees: the soft direction, deflections of several centimetres.
        let eq13 = &r.traces[d];
        let two = &r.traces[8 + d];
        assert_eq!(eq13.controller, ControllerKind::JointStiffness);
        assert_eq!(two.controller, ControllerKind::TwoLayer);
        let i = two.peak_index();
        let defl = (two.displacement[i][0].powi(2) + two.displacement[i][1].powi(2)).sqrt();
        println!(
            "{} deg: deflection {:.1} mm, error eq13 {:.2} %, two-layer {:.3} %",
            two.direction_deg,
            1e3 * defl,
            100.0 * eq13.peak_error(),
            100.0 * two.peak_error()
        );
        assert!(defl > 0.03, "deflection {defl} m is not large");
        assert!(
            eq13.peak_error() > 0.05,
            "eq13 should drift: {}",
            eq13.peak_error()
        );
        assert!(two.peak_error() < 0.2 * eq13.peak_error());
        assert!(two.peak_error() < 0.005);
    }
}

#[test]
fn two_layer_is_conservative_in_the_quasi_static_limit() {
    let chain = lwr4();
    let residual = |ramp: f64| {
        let t = loop_experiment(&scenario(&chain), &TURN, &options(15.0, ramp, 1)).unwrap();
        let r: Vec<(f64, f64)> = t
            .iter()
            .map(|t| (t.net_work - t.dissipated, t.peak_work))
            .collect();
        r
    };
    let fast = residual(1.0);
    let slow = residual(4.0);
    println!("ramp 1 s: {fast:?}; ramp 4 s: {slow:?}");
    // Eq. (13) is a potential field: all work but the damping losses comes back.
    assert!(fast[0].0.abs() < 1e-3 * fast[0].1);
    // The two-layer controller absorbs (never generates) energy, and the absorbed part vanishes with the
    // speed of the loop: it is the motor servo's lag behind the moving spring equilibrium (a damping).
    assert!(fast[1].0 >= 0.0 && slow[1].0 >= 0.0);
    assert!(
        slow[1].0 < 0.4 * fast[1].0,
        "fast {} slow {}",
        fast[1].0,
        slow[1].0
    );
}

#[test]
fn ablation_of_the_terms_of_eq16() {
    let chain = lwr4();
    let o = options(15.0, 3.0, 1);
    let rows = ablation(&scenario(&chain), 90.0, &TURN, &o).unwrap();
    for r in &rows {
        println!(
            "{:>14}: deflection {:.1} mm, error {:.3} %, loop remainder {:+.3e} J of {:.3e} J ({:+.3} %)",
            r.variant.name(),
            1e3 * r.deflection,
            100.0 * r.peak_error,
            r.loop_remainder,
            r.loop_work,
            100.0 * r.loop_remainder / r.loop_work
        );
    }
    assert_eq!(rows.len(), AblationVariant::ALL.len());
    let row = |v| rows.iter().find(|r| r.variant == v).unwrap();
    for r in &rows {
        // The Cartesian loop (term 1) is what keeps the stiffness at a large deflection, where eq. (13)
        // drifts by several percent (see above).
        assert!(
            r.deflection > 0.05,
            "{}: {} m",
            r.variant.name(),
            r.deflection
        );
        assert!(
            r.peak_error < 0.005,
            "{}: {}",
            r.variant.name(),
            r.peak_error
        );
    }
    // Term 1 alone (springs at k_min) is conservative to 0.1 % of the work put in.
    let t1 = row(AblationVariant::Term1);
    assert!(t1.loop_remainder.abs() < 1e-3 * t1.loop_work, "{t1:?}");
    // With the springs (term 2) the loop absorbs energy, it never generates any: the motor servo lags
    // behind the moving equilibrium q_C. Term 3 acts on dq_J = q_C - q, which stays of the order qd T_C on
    // a slowly pushed arm: it changes the remainder by less than 1 % of itself.
    let (t12, t123) = (
        row(AblationVariant::Terms12),
        row(AblationVariant::Terms123),
    );
    assert!(t12.loop_remainder > 1e-2 * t12.loop_work, "{t12:?}");
    assert!(t123.loop_remainder > 0.0);
    let change = (t123.loop_remainder - t12.loop_remainder).abs();
    assert!(
        change > 0.0 && change < 1e-2 * t12.loop_remainder,
        "term 3 moved {change:e} J"
    );
}

/// Every option of the experiments changes what is simulated (four directions: an x push in the plane of
/// the arm loads only its pitch joints, a y push the others).
#[test]
fn every_push_option_changes_the_run() {
    let chain = lwr4();
    let sc = scenario(&chain);
    let base = PushOptions {
        directions: 4,
        peak_force: 5.0,
        ramp: 0.2,
        hold: 0.05,
        ..PushOptions::default()
    };
    let run = |o: &PushOptions| push_experiment(&sc, o).unwrap().traces;
    let b = run(&base);
    assert_eq!(b.len(), 8);
    let changed = |o: PushOptions, what: &str| {
        let t = run(&o);
        assert_ne!(t, b, "{what} changed nothing");
        t
    };
    let more = PushOptions {
        directions: 5,
        ..base.clone()
    };
    assert_eq!(changed(more, "directions").len(), 10);
    let o = PushOptions {
        peak_force: 6.0,
        ..base.clone()
    };
    changed(o, "peak_force");
    let o = PushOptions {
        ramp: 0.3,
        ..base.clone()
    };
    assert!(changed(o, "ramp")[0].time.len() > b[0].time.len());
    let o = PushOptions {
        hold: 0.1,
        ..base.clone()
    };
    assert!(changed(o, "hold")[0].time.len() > b[0].time.len());
    let o = PushOptions {
        dt: 2e-4,
        ..base.clone()
    };
    changed(o, "dt");
    let o = PushOptions {
        sample_every: 1e-2,
        ..base.clone()
    };
    assert!(changed(o, "sample_every")[0].time.len() < b[0].time.len());
    let params = ActuatorParams {
        link_damping: 8.0,
        ..base.params
    };
    changed(
        PushOptions {
            params,
            ..base.clone()
        },
        "params",
    );
    let joint = vsa_control::JointStiffnessOptions {
        mode: vsa_control::JointStiffnessMode::DiagonalOfJtKJ,
        ..base.joint
    };
    let t = changed(
        PushOptions {
            joint,
            ..base.clone()
        },
        "joint",
    );
    assert_eq!(
        t[4..],
        b[4..],
        "the joint controller's options leave the two-layer runs alone"
    );
    let two_layer = TwoLayerOptions {
        period: 6e-3,
        ..base.two_layer
    };
    let t = changed(
        PushOptions {
            two_layer,
            ..base.clone()
        },
        "two_layer",
    );
    assert_eq!(t[..4], b[..4], "the two-layer options leave eq. (13) alone");
}

#[test]
fn bad_experiment_options_are_errors() {
    let chain = lwr4();
    let sc = scenario(&chain);
    for o in [
        PushOptions {
            directions: 0,
            ..PushOptions::default()
        },
        PushOptions {
            dt: -1.0,
            ..PushOptions::default()
        },
        PushOptions {
            hold: f64::NAN,
            ..PushOptions::default()
        },
        PushOptions {
            two_layer: TwoLayerOptions {
                period: 5e-5,
                ..TwoLayerOptions::default()
            },
            ..PushOptions::default()
        },
    ] {
        assert!(push_experiment(&sc, &o).is_err(), "{o:?}");
    }
    let empty = Staircase {
        direction_deg: 90.0,
        levels: Vec::new(),
    };
    assert!(staircase_experiment(&sc, &empty, &PushOptions::default()).is_err());
}
