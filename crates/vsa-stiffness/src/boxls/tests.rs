//! The bounded least squares against a brute-force oracle and exact recoveries.

use super::*;

/// Deterministic numbers in [0, 1) for the randomised cases (a 64-bit LCG, so that failures replay).
struct Lcg(u64);
impl Lcg {
    fn next(&mut self) -> f64 {
        self.0 = self
            .0
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (self.0 >> 11) as f64 / (1u64 << 53) as f64
    }
}

fn objective(a: &[f64], p: usize, n: usize, t: &[f64], x: &[f64]) -> f64 {
    (0..p)
        .map(|r| ((0..n).map(|i| a[r * n + i] * x[i]).sum::<f64>() - t[r]).powi(2))
        .sum()
}

/// Brute force: every assignment of (lower, upper, free) to the variables; keep the best feasible one.
fn brute(a: &[f64], p: usize, n: usize, t: &[f64], lo: &[f64], hi: &[f64]) -> f64 {
    let mut best = f64::INFINITY;
    let total = 3usize.pow(n as u32);
    for code in 0..total {
        let mut c = code;
        let mut x = vec![0.0; n];
        let mut free = Vec::new();
        for i in 0..n {
            match c % 3 {
                0 => x[i] = lo[i],
                1 => x[i] = hi[i],
                _ => free.push(i),
            }
            c /= 3;
        }
        if !free.is_empty() {
            let af = nalgebra::DMatrix::from_fn(p, free.len(), |r, k| a[r * n + free[k]]);
            let rhs = nalgebra::DVector::from_fn(p, |r, _| {
                t[r] - (0..n)
                    .filter(|i| !free.contains(i))
                    .map(|i| a[r * n + i] * x[i])
                    .sum::<f64>()
            });
            let Ok(sol) = af.clone().svd(true, true).solve(&rhs, 1e-14) else {
                continue;
            };
            for (k, &i) in free.iter().enumerate() {
                x[i] = sol[k];
            }
            if free
                .iter()
                .any(|&i| x[i] < lo[i] - 1e-12 || x[i] > hi[i] + 1e-12)
            {
                continue;
            }
        }
        best = best.min(objective(a, p, n, t, &x));
    }
    best
}

#[test]
fn active_set_matches_brute_force() {
    let mut rng = Lcg(12345);
    for case in 0..300 {
        let (n, p) = (2 + case % 4, 6 + case % 5);
        let scale: Vec<f64> = (0..n).map(|_| 10f64.powf(4.0 * rng.next() - 2.0)).collect();
        let a: Vec<f64> = (0..p * n)
            .map(|k| (rng.next() - 0.5) * scale[k % n])
            .collect();
        let t: Vec<f64> = (0..p).map(|_| rng.next() - 0.5).collect();
        let lo: Vec<f64> = (0..n).map(|i| (rng.next() - 0.8) / scale[i]).collect();
        let hi: Vec<f64> = (0..n).map(|i| lo[i] + rng.next() / scale[i]).collect();
        let mut ws = BoxLsWorkspace::new(p, n);
        let mut x: Vec<f64> = (0..n).map(|i| 0.5 * (lo[i] + hi[i])).collect();
        let fixed = vec![false; n];
        let problem = BoxLsProblem {
            a: RowMajor::new(&a, p, n),
            t: &t,
            lo: &lo,
            hi: &hi,
            fixed: &fixed,
        };
        solve(&mut ws, &problem, &mut x);
        let f = objective(&a, p, n, &t, &x);
        let b = brute(&a, p, n, &t, &lo, &hi);
        assert!(
            f <= b * (1.0 + 1e-9) + 1e-14,
            "case {case}: active set {f} vs brute force {b}"
        );
        assert!((0..n).all(|i| x[i] >= lo[i] && x[i] <= hi[i]));
    }
}

/// Fewer residuals than unknowns (the m = 2 task with a 7-joint arm has 3 residuals): the free set can
/// outgrow the rows, and the workspace holds only `max_rows x n`. The solution stays in the box and improves
/// on the start. (It is not always the minimum: a rank-deficient free set is resolved by holding variables
/// where they are, which the brute force beats on some of these cases; the solver uses such fits only as
/// starting points or as the documented approximate `ComplianceFit`.)
#[test]
fn wide_problems_stay_feasible_and_improve_on_the_start() {
    let mut rng = Lcg(4242);
    for case in 0..200 {
        let (n, p) = (3 + case % 4, 1 + case % 3);
        let a: Vec<f64> = (0..p * n).map(|_| rng.next() - 0.5).collect();
        let t: Vec<f64> = (0..p).map(|_| rng.next() - 0.5).collect();
        let lo: Vec<f64> = (0..n).map(|_| rng.next() - 0.8).collect();
        let hi: Vec<f64> = (0..n).map(|i| lo[i] + rng.next()).collect();
        let mut ws = BoxLsWorkspace::new(p, n);
        let mut x: Vec<f64> = (0..n).map(|i| 0.5 * (lo[i] + hi[i])).collect();
        let f0 = objective(&a, p, n, &t, &x);
        let fixed = vec![false; n];
        let problem = BoxLsProblem {
            a: RowMajor::new(&a, p, n),
            t: &t,
            lo: &lo,
            hi: &hi,
            fixed: &fixed,
        };
        solve(&mut ws, &problem, &mut x);
        let f = objective(&a, p, n, &t, &x);
        assert!(
            f <= f0 * (1.0 + 1e-12),
            "case {case}: {f} above the start {f0}"
        );
        assert!(
            (0..n).all(|i| x[i] >= lo[i] && x[i] <= hi[i]),
            "case {case}"
        );
    }
}

#[test]
fn interior_exact_solution_is_recovered() {
    let mut rng = Lcg(777);
    for case in 0..50 {
        let (n, p) = (6 + case % 5, 21);
        let a: Vec<f64> = (0..p * n).map(|_| rng.next() - 0.5).collect();
        let xs: Vec<f64> = (0..n).map(|_| 0.2 + 0.6 * rng.next()).collect();
        let t: Vec<f64> = (0..p)
            .map(|r| (0..n).map(|i| a[r * n + i] * xs[i]).sum())
            .collect();
        let mut ws = BoxLsWorkspace::new(p, n);
        let mut x = vec![0.5; n];
        let (lo, hi, fixed) = (vec![0.0; n], vec![1.0; n], vec![false; n]);
        let problem = BoxLsProblem {
            a: RowMajor::new(&a, p, n),
            t: &t,
            lo: &lo,
            hi: &hi,
            fixed: &fixed,
        };
        solve(&mut ws, &problem, &mut x);
        for i in 0..n {
            assert!((x[i] - xs[i]).abs() < 1e-10, "case {case}: {x:?} vs {xs:?}");
        }
    }
}

/// A pinned variable stays at its start; the others solve the problem with it held.
#[test]
fn fixed_variables_stay_at_their_start() {
    // A = I (3 x 3), t = (1, 2, 3): the unconstrained optimum is t; pin x_1 at 0.5.
    let a = [1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0];
    let t = [1.0, 2.0, 3.0];
    let (lo, hi) = ([0.0; 3], [10.0; 3]);
    let fixed = [false, true, false];
    let mut ws = BoxLsWorkspace::new(3, 3);
    let mut x = [0.0, 0.5, 0.0];
    let problem = BoxLsProblem {
        a: RowMajor::new(&a, 3, 3),
        t: &t,
        lo: &lo,
        hi: &hi,
        fixed: &fixed,
    };
    solve(&mut ws, &problem, &mut x);
    assert_eq!(x[1], 0.5);
    assert!(
        (x[0] - 1.0).abs() < 1e-14 && (x[2] - 3.0).abs() < 1e-14,
        "{x:?}"
    );
}
