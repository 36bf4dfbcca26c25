//! Throwaway probe (not part of the project): a Levenberg-Marquardt search for near-exact stiffness fits on
//! the 13-DoF self-motion manifold, then the project's analytic search from the LM ends.
//!
//! Residual (21 entries of a symmetric 6x6, off-diagonals times sqrt 2): whitened compliance
//! `I - W J diag(c) J^T W`, `W = K_CD^{1/2}` (default), or weighted stiffness `sqrt(g) (K_C - K_CD) / ||K_CD||_G`
//! (`SPACE=stiffness`). Unknowns: posture steps in the nullspace of `J` (eigenvectors of `J^T J`, or
//! `dq = P w` with the projector `P = I - J^+ J` with `NS=proj`), then clamped and `project_to_pose`; and
//! `u = ln c = ln 1/k` clamped to the bounds with an active set. `ITERS2=M` continues M iterations in the other
//! space; with `VARPRO=1` that stage re-solves the stiffness with the project's warm inner solve after every
//! posture step (variable projection: the residual is exactly `B(q)/||K_CD||_G`).
//!
//! cargo run --release --manifest-path research/exact_fit_probe/Cargo.toml -- all N ITERS [t,t,..]
//! N farthest-point representatives per task (`representatives`, as basin_rarity; `SEED`, `SAMPLES`, `ARM=1`
//! for `SampleSpace::Arm`), ITERS LM iterations from each; then `local_search_analytic` (defaults) from every LM
//! end, or only from the `TOPM` ends with the lowest LM residual (`SCREEN=S`: rank by S screening iterations
//! with the local inner solve instead). `PLAIN=1` also runs the analytic search from every representative;
//! `POLISH=0` skips the polish; `BLM=1` evaluates B (global solve) at every LM end; `IKTOL` loosens the
//! projection tolerance of the LM phase. One CSV row per start on stdout, per-task summary on stderr.
//! Everything is sequential (one core).

use std::time::Instant;

use nalgebra::{DMatrix, DVector, Matrix6, SymmetricEigen};
use vsa_kinematics::{
    Chain, IkOptions, JacobianFrame, KinematicsData, Pose, compute_jacobian,
    compute_jacobian_derivative, project_to_pose,
};
use vsa_nullspace::bench_support::{best_known_values, random_task};
use vsa_nullspace::{
    AnalyticSearchOptions, Evaluator, OptimizeOptions, StiffnessTask, local_search_analytic,
    representatives,
};

/// Residual space: whitened compliance or weighted stiffness.
#[derive(Clone, Copy, PartialEq)]
enum Space {
    Compliance,
    Stiffness,
}

struct Fitter<'a> {
    /// Variable projection in the stiffness stage: after each posture step the stiffness is re-solved by
    /// the project's inner solve (warm-started), so the residual is exactly B(q) / ||K_CD||_G.
    varpro: Option<Evaluator<'a>>,
    varpro_solves: usize,
    chain: &'a Chain,
    n: usize,
    data: KinematicsData,
    w: Matrix6<f64>,
    kcd: Matrix6<f64>,
    gsqrt: Matrix6<f64>,
    space: Space,
    umin: Vec<f64>,
    umax: Vec<f64>,
    target: Pose,
    proj: IkOptions,
    // counters
    residual_evals: usize,
    derivative_evals: usize,
    ik_evals: usize,
    /// Max posture step (rad, 2-norm of the nullspace coordinates).
    max_dq: f64,
    use_projector: bool,
    iters2: usize,
}

const PAIRS: usize = 21;

fn pairs() -> [(usize, usize, f64); PAIRS] {
    let mut p = [(0, 0, 0.0); PAIRS];
    let mut t = 0;
    for a in 0..6 {
        for b in a..6 {
            p[t] = (
                a,
                b,
                if a == b {
                    1.0
                } else {
                    std::f64::consts::SQRT_2
                },
            );
            t += 1;
        }
    }
    p
}

impl<'a> Fitter<'a> {
    fn new(chain: &'a Chain, task: &'a StiffnessTask, space: Space) -> Self {
        let n = chain.dof();
        let kcd = Matrix6::from_fn(|r, c| task.stiffness.matrix()[(r, c)]);
        let e = SymmetricEigen::new(kcd);
        let w = e.eigenvectors
            * Matrix6::from_diagonal(&e.eigenvalues.map(f64::sqrt))
            * e.eigenvectors.transpose();
        let g = task.weights.matrix();
        let gsqrt = Matrix6::from_fn(|r, c| g[(r, c)].sqrt());
        let umin = task.bounds.k_max().iter().map(|k| (1.0 / k).ln()).collect();
        let umax = task.bounds.k_min().iter().map(|k| (1.0 / k).ln()).collect();
        Fitter {
            varpro: if std::env::var("VARPRO").as_deref() == Ok("1") {
                Some(Evaluator::new(chain, task).unwrap())
            } else {
                None
            },
            varpro_solves: 0,
            chain,
            n,
            data: chain.new_data(),
            w,
            kcd,
            gsqrt,
            space,
            umin,
            umax,
            target: task.pose,
            proj: {
                let mut o = IkOptions::projection();
                if let Ok(t) = std::env::var("IKTOL") {
                    let t: f64 = t.parse().unwrap();
                    o.position_tolerance = t;
                    o.rotation_tolerance = t;
                }
                o
            },
            residual_evals: 0,
            derivative_evals: 0,
            ik_evals: 0,
            max_dq: 0.5,
            use_projector: std::env::var("NS").as_deref() == Ok("proj"),
            iters2: std::env::var("ITERS2")
                .ok()
                .map(|s| s.parse().unwrap())
                .unwrap_or(0),
        }
    }

    /// Compliance C = J diag(c) J^T from the current data.jacobian.
    fn compliance(&self, c: &[f64]) -> Matrix6<f64> {
        let j = self.data.jacobian();
        let mut m = Matrix6::zeros();
        for i in 0..self.n {
            let col = j.column(i);
            m += c[i] * col * col.transpose();
        }
        m
    }

    /// Residual at the loaded Jacobian, with K_C (stiffness space) if needed.
    fn residual(&self, c: &[f64]) -> ([f64; PAIRS], Option<Matrix6<f64>>) {
        let cm = self.compliance(c);
        let mut r = [0.0; PAIRS];
        match self.space {
            Space::Compliance => {
                let x = self.w * cm * self.w;
                for (t, &(a, b, s)) in pairs().iter().enumerate() {
                    let d = if a == b { 1.0 } else { 0.0 };
                    r[t] = s * (d - x[(a, b)]);
                }
                (r, None)
            }
            Space::Stiffness => {
                let k = match cm.try_inverse() {
                    Some(k) => k,
                    None => return ([1e6; PAIRS], None),
                };
                // ||K - Kcd||_G^2 = sum_ab g_ab (K - Kcd)_ab^2, scaled by 1/||Kcd||_G.
                let scale = self.kcd_norm();
                for (t, &(a, b, s)) in pairs().iter().enumerate() {
                    r[t] = s * self.gsqrt[(a, b)] * (k[(a, b)] - self.kcd[(a, b)]) / scale;
                }
                (r, Some(k))
            }
        }
    }

    fn kcd_norm(&self) -> f64 {
        let mut s = 0.0;
        for a in 0..6 {
            for b in 0..6 {
                s += (self.gsqrt[(a, b)] * self.kcd[(a, b)]).powi(2);
            }
        }
        s.sqrt()
    }

    fn load(&mut self, q: &[f64]) -> bool {
        self.residual_evals += 1;
        compute_jacobian(self.chain, &mut self.data, q, JacobianFrame::Tool).is_ok()
    }

    /// Box LS initial compliance at the loaded Jacobian (compliance space, unconstrained LS then clamped in
    /// log form).
    fn initial_u(&self) -> Vec<f64> {
        let n = self.n;
        let a = self.w * self.data.jacobian();
        let mut phi = DMatrix::zeros(PAIRS, n);
        let mut rhs = DVector::zeros(PAIRS);
        for (t, &(p, q, s)) in pairs().iter().enumerate() {
            rhs[t] = if p == q { 1.0 } else { 0.0 };
            for i in 0..n {
                phi[(t, i)] = s * a[(p, i)] * a[(q, i)];
            }
        }
        let mut h = phi.transpose() * &phi;
        let tr = h.trace() / n as f64;
        for i in 0..n {
            h[(i, i)] += 1e-8 * tr;
        }
        let g = phi.transpose() * rhs;
        let c = h
            .cholesky()
            .map(|ch| ch.solve(&g))
            .unwrap_or(DVector::zeros(n));
        (0..n)
            .map(|i| {
                let ci = c[i].max(1e-300);
                ci.ln().clamp(self.umin[i], self.umax[i])
            })
            .collect()
    }

    /// Levenberg-Marquardt from q0 (on the pose). Returns (q, u, ||r||, iterations).
    fn run(&mut self, q0: &[f64], iters: usize) -> (Vec<f64>, Vec<f64>, f64, usize) {
        let n = self.n;
        let mut q = q0.to_vec();
        if !self.load(&q) {
            return (q, vec![0.0; n], f64::INFINITY, 0);
        }
        let mut u = self.initial_u();
        let space0 = self.space;
        let mut total_it = 0;
        let mut cost = f64::INFINITY;
        for stage in 0..2 {
            let iters = if stage == 0 { iters } else { self.iters2 };
            if stage == 1 {
                if iters == 0 {
                    break;
                }
                self.space = match space0 {
                    Space::Compliance => Space::Stiffness,
                    Space::Stiffness => Space::Compliance,
                };
                if !self.load(&q) {
                    break;
                }
            }
            if self.space == Space::Stiffness {
                if let Some(e) = self.varpro.as_mut() {
                    let k: Vec<f64> = u.iter().map(|x| (-x).exp()).collect();
                    e.reset_warm_start();
                    let _ = e.set_warm_stiffness(&k);
                    self.varpro_solves += 1;
                    if e.objective(&q).is_ok() {
                        u = e.last_stiffness().iter().map(|k| (1.0 / k).ln()).collect();
                    }
                }
            }
            let mut k_acc: Vec<f64> = u.iter().map(|x| (-x).exp()).collect();
            let c: Vec<f64> = u.iter().map(|x| x.exp()).collect();
            let (mut r, mut kc) = self.residual(&c);
            cost = r.iter().map(|x| x * x).sum();
            let mut lambda = 1e-3;
            let mut it = 0;
            let mut need_derivative = true;
            let mut jr = DMatrix::<f64>::zeros(PAIRS, 7 + n);
            let mut nbasis = DMatrix::<f64>::zeros(n, 7);
            let pr = pairs();
            while it < iters {
                it += 1;
                let c: Vec<f64> = u.iter().map(|x| x.exp()).collect();
                if need_derivative {
                    self.derivative_evals += 1;
                    if compute_jacobian_derivative(
                        self.chain,
                        &mut self.data,
                        &q,
                        JacobianFrame::Tool,
                    )
                    .is_err()
                    {
                        break;
                    }
                    let j = self.data.jacobian().clone();
                    let m;
                    if self.use_projector {
                        // P = I - J^T (J J^T)^{-1} J: steps dq = P w (w free, damping regularises)
                        m = n;
                        let jjt = &j * j.transpose();
                        let inv = jjt.try_inverse().unwrap_or(nalgebra::Matrix6::zeros());
                        let pinv = j.transpose() * inv; // n x 6
                        let p = DMatrix::<f64>::identity(n, n)
                            - DMatrix::from_fn(n, n, |a, b| {
                                pinv.row(a).dot(&j.column(b).transpose())
                            });
                        if nbasis.ncols() != m {
                            jr = DMatrix::zeros(PAIRS, m + n);
                        }
                        nbasis = p;
                    } else {
                        // nullspace basis: the eigenvectors of J^T J with the n - 6 smallest eigenvalues
                        let jtj = DMatrix::from_fn(n, n, |a, b| j.column(a).dot(&j.column(b)));
                        let e = SymmetricEigen::new(jtj);
                        let mut idx: Vec<usize> = (0..n).collect();
                        idx.sort_by(|&a, &b| e.eigenvalues[a].total_cmp(&e.eigenvalues[b]));
                        m = n - 6;
                        if nbasis.ncols() != m {
                            nbasis = DMatrix::zeros(n, m);
                            jr = DMatrix::zeros(PAIRS, m + n);
                        }
                        for (col, &i) in idx.iter().take(m).enumerate() {
                            nbasis.set_column(col, &e.eigenvectors.column(i));
                        }
                    }
                    // derivative of r w.r.t. q_l (21 x n)
                    let mut jq = DMatrix::<f64>::zeros(PAIRS, n);
                    match self.space {
                        Space::Compliance => {
                            let a = self.w * &j; // 6 x n
                            let mut ac = a.clone();
                            for i in 0..n {
                                ac.column_mut(i).scale_mut(c[i]);
                            }
                            for l in 0..n {
                                let d = self.w * self.data.dj_dq(l).unwrap(); // 6 x n
                                let ml = &d * ac.transpose(); // 6x6
                                for (t, &(a0, b0, s)) in pr.iter().enumerate() {
                                    jq[(t, l)] = -s * (ml[(a0, b0)] + ml[(b0, a0)]);
                                }
                            }
                            for i in 0..n {
                                for (t, &(a0, b0, s)) in pr.iter().enumerate() {
                                    jr[(t, m + i)] = -s * c[i] * a[(a0, i)] * a[(b0, i)];
                                }
                            }
                        }
                        Space::Stiffness => {
                            let k = kc.unwrap();
                            let scale = self.kcd_norm();
                            let mut jc = j.clone();
                            for i in 0..n {
                                jc.column_mut(i).scale_mut(c[i]);
                            }
                            for l in 0..n {
                                let d = self.data.dj_dq(l).unwrap();
                                let ml = &d * jc.transpose();
                                let dc = &ml + ml.transpose();
                                // dK = -K dC K
                                let dk = -(k * dc * k);
                                for (t, &(a0, b0, s)) in pr.iter().enumerate() {
                                    jq[(t, l)] = s * self.gsqrt[(a0, b0)] * dk[(a0, b0)] / scale;
                                }
                            }
                            for i in 0..n {
                                let ki = k * j.column(i); // K J_i
                                for (t, &(a0, b0, s)) in pr.iter().enumerate() {
                                    jr[(t, m + i)] =
                                        -s * self.gsqrt[(a0, b0)] * c[i] * ki[a0] * ki[b0] / scale;
                                }
                            }
                        }
                    }
                    let jz = jq * &nbasis;
                    jr.view_mut((0, 0), (PAIRS, m)).copy_from(&jz);
                    need_derivative = false;
                }
                let m = nbasis.ncols();
                let rv = DVector::from_column_slice(&r);
                let g = jr.transpose() * &rv; // gradient of 0.5 cost
                // active set on u
                let mut free: Vec<usize> = (0..m).collect();
                for i in 0..n {
                    let at_lo = u[i] <= self.umin[i] + 1e-9 && g[m + i] > 0.0;
                    let at_hi = u[i] >= self.umax[i] - 1e-9 && g[m + i] < 0.0;
                    if !(at_lo || at_hi) {
                        free.push(m + i);
                    }
                }
                let nf = free.len();
                let h = jr.transpose() * &jr;
                let mut hf = DMatrix::from_fn(nf, nf, |a, b| h[(free[a], free[b])]);
                let gf = DVector::from_fn(nf, |a, _| g[free[a]]);
                let mean_diag = (0..nf).map(|a| hf[(a, a)]).sum::<f64>() / nf as f64;
                for a in 0..nf {
                    hf[(a, a)] += lambda * (hf[(a, a)] + 1e-6 * mean_diag);
                }
                let Some(ch) = hf.cholesky() else {
                    lambda *= 10.0;
                    continue;
                };
                let step = ch.solve(&(-gf));
                let mut dz = DVector::zeros(m);
                let mut du = vec![0.0; n];
                for (a, &v) in free.iter().enumerate() {
                    if v < m {
                        dz[v] = step[a];
                    } else {
                        du[v - m] = step[a];
                    }
                }
                let zn = dz.norm();
                if zn > self.max_dq {
                    dz *= self.max_dq / zn;
                }
                let dq = &nbasis * dz;
                let mut qt: Vec<f64> = (0..n).map(|i| q[i] + dq[i]).collect();
                let ut: Vec<f64> = (0..n)
                    .map(|i| (u[i] + du[i].clamp(-3.0, 3.0)).clamp(self.umin[i], self.umax[i]))
                    .collect();
                let _ = self.chain.clamp_to_limits(&mut qt);
                match project_to_pose(
                    self.chain,
                    &mut self.data,
                    &self.target,
                    &mut qt,
                    &self.proj,
                ) {
                    Ok(rep) => self.ik_evals += rep.evaluations,
                    Err(_) => {
                        self.ik_evals += self.proj.max_iterations;
                        lambda *= 10.0;
                        if lambda > 1e10 {
                            break;
                        }
                        continue;
                    }
                }
                if !self.load(&qt) {
                    lambda *= 10.0;
                    continue;
                }
                let mut ut = ut;
                if self.space == Space::Stiffness {
                    if let Some(e) = self.varpro.as_mut() {
                        let _ = e.set_warm_stiffness(&k_acc);
                        self.varpro_solves += 1;
                        if e.objective(&qt).is_ok() {
                            ut = e.last_stiffness().iter().map(|k| (1.0 / k).ln()).collect();
                        }
                    }
                }
                let ct: Vec<f64> = ut.iter().map(|x| x.exp()).collect();
                let (rt, kt) = self.residual(&ct);
                let tcost: f64 = rt.iter().map(|x| x * x).sum();
                if tcost < cost {
                    let rel = (cost - tcost) / cost;
                    k_acc = ut.iter().map(|x| (-x).exp()).collect();
                    q = qt;
                    u = ut;
                    r = rt;
                    kc = kt;
                    cost = tcost;
                    lambda = (lambda * 0.3).max(1e-9);
                    need_derivative = true;
                    if rel < 1e-6 || cost < 1e-16 {
                        break;
                    }
                } else {
                    lambda *= 10.0;
                    if lambda > 1e10 {
                        break;
                    }
                }
            }
            total_it += it;
        }
        self.space = space0;
        (q, u, cost.sqrt(), total_it)
    }
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let root = concat!(env!("CARGO_MANIFEST_DIR"), "/../..");
    let args: Vec<String> = std::env::args().skip(1).collect();
    let mode = args.first().cloned().unwrap_or_else(|| "all".into());
    let nrep: usize = args.get(1).map(|s| s.parse().unwrap()).unwrap_or(400);
    let iters: usize = args.get(2).map(|s| s.parse().unwrap()).unwrap_or(20);
    let tasks: Vec<u64> = match args.get(3) {
        Some(s) => s.split(',').map(|x| x.parse().unwrap()).collect(),
        None => (0..10).collect(),
    };
    let space = if std::env::var("SPACE").as_deref() == Ok("stiffness") {
        Space::Stiffness
    } else {
        Space::Compliance
    };
    let plain = std::env::var("PLAIN").as_deref() == Ok("1");
    let polish_all = std::env::var("POLISH").as_deref() != Ok("0");
    let samples: usize = std::env::var("SAMPLES")
        .ok()
        .map(|s| s.parse().unwrap())
        .unwrap_or(0);
    let max_dq: f64 = std::env::var("MAXDQ")
        .ok()
        .map(|s| s.parse().unwrap())
        .unwrap_or(0.5);
    let urdf = "fixtures/robots/humanoid13.urdf";
    let chain = Chain::from_urdf_file(format!("{root}/{urdf}"), None, "r_lwr_flange")?;
    let text =
        std::fs::read_to_string(format!("{root}/fixtures/reference/posture_best_known.json"))?;
    let known = best_known_values(&text, urdf);
    eprintln!("mode {mode} N {nrep} iters {iters} plain {plain}");
    println!(
        "task,idx,lm_resid,lm_iters,lm_us,b_start,b_lm,b_eval_us,polish_b,polish_evals,polish_us,plain_b,plain_evals,plain_us,best_known,kcd_norm,polish_wres,screen_b"
    );
    for &seed in &tasks {
        let task = random_task(&chain, seed)?;
        let b_best = known[seed as usize];
        let options = OptimizeOptions {
            representatives: nrep,
            samples,
            sample_space: if std::env::var("ARM").as_deref() == Ok("1") {
                vsa_nullspace::SampleSpace::Arm
            } else {
                vsa_nullspace::SampleSpace::Joints
            },
            seed: std::env::var("SEED")
                .ok()
                .map(|s| s.parse().unwrap())
                .unwrap_or(0),
            ..OptimizeOptions::default()
        };
        let t0 = Instant::now();
        let (reps, _) = representatives(&chain, &task, &options)?;
        let rep_ms = t0.elapsed().as_secs_f64() * 1e3;
        let mut fitter = Fitter::new(&chain, &task, space);
        fitter.max_dq = max_dq;
        let kcd_norm = fitter.kcd_norm();
        // floor of the whitened residual: the achievable W C W lie in {tr(C_TR) = 0}
        let winv = fitter.w.try_inverse().unwrap();
        let mut e6 = Matrix6::<f64>::zeros();
        for a in 0..3 {
            e6[(a, a + 3)] = 0.5;
            e6[(a + 3, a)] = 0.5;
        }
        let nrm = winv * e6 * winv;
        let floor = nrm.trace().abs() / nrm.norm();
        eprintln!("task {seed}: whitened floor {floor:.4}");
        let mut eval = Evaluator::new(&chain, &task)?;
        let opts = AnalyticSearchOptions::default();
        let topm: usize = std::env::var("TOPM")
            .ok()
            .map(|s| s.parse().unwrap())
            .unwrap_or(0);
        let blm = std::env::var("BLM").as_deref() == Ok("1");
        // phase 1: LM from every representative
        let t_lm = Instant::now();
        let (r0, d0, i0) = (
            fitter.residual_evals,
            fitter.derivative_evals,
            fitter.ik_evals,
        );
        let v0 = fitter.varpro_solves;
        let mut ends = Vec::with_capacity(reps.len());
        for q0 in reps.iter() {
            let t = Instant::now();
            let (q, _u, res, it) = fitter.run(q0, iters);
            ends.push((q, res, it, t.elapsed().as_secs_f64() * 1e6));
        }
        let lm_ms = t_lm.elapsed().as_secs_f64() * 1e3;
        if fitter.varpro.is_some() {
            eprintln!(
                "task {seed}: varpro inner solves {}",
                fitter.varpro_solves - v0
            );
        }
        let (re, de, ie) = (
            fitter.residual_evals - r0,
            fitter.derivative_evals - d0,
            fitter.ik_evals - i0,
        );
        // optional screening: S iterations of the analytic search with the local cold solve from every LM end
        let screen: usize = std::env::var("SCREEN")
            .ok()
            .map(|s| s.parse().unwrap())
            .unwrap_or(0);
        let mut screen_b = vec![f64::NAN; reps.len()];
        let t_scr = Instant::now();
        let mut scr_evals = 0;
        if screen > 0 {
            let mut se = Evaluator::new(&chain, &task)?;
            se.set_cold_solve_method(vsa_stiffness::SolveMethod::Local);
            let so = AnalyticSearchOptions {
                max_iterations: screen,
                ..AnalyticSearchOptions::default()
            };
            for i in 0..reps.len() {
                if let Ok(r) = local_search_analytic(&mut se, &ends[i].0, &so) {
                    screen_b[i] = r.objective;
                    scr_evals += r.evaluations;
                } else {
                    screen_b[i] = f64::INFINITY;
                }
            }
        }
        let scr_ms = t_scr.elapsed().as_secs_f64() * 1e3;
        if screen > 0 {
            eprintln!(
                "task {seed}: screening {screen} iterations from every LM end: {scr_ms:.1} ms, {scr_evals} B evals"
            );
        }
        // phase 2: polish all or the top M by LM residual (or by the screened B)
        let mut order: Vec<usize> = (0..reps.len()).collect();
        if screen > 0 {
            order.sort_by(|&a, &b| screen_b[a].total_cmp(&screen_b[b]));
        } else {
            order.sort_by(|&a, &b| ends[a].1.total_cmp(&ends[b].1));
        }
        let chosen: Vec<usize> = if topm > 0 {
            order.iter().copied().take(topm).collect()
        } else {
            (0..reps.len()).collect()
        };
        let mut polished = vec![(f64::NAN, 0usize, 0.0f64); reps.len()];
        let mut wres = vec![f64::NAN; reps.len()];
        let mut best_end = (f64::INFINITY, Matrix6::<f64>::zeros(), Vec::<f64>::new());
        let t_pol = Instant::now();
        let mut pol_evals = 0;
        if polish_all {
            for &i in &chosen {
                let t = Instant::now();
                let r = local_search_analytic(&mut eval, &ends[i].0, &opts);
                let us = t.elapsed().as_secs_f64() * 1e6;
                polished[i] = match r {
                    Ok(r) => {
                        // whitened compliance residual at the polished end
                        let sp = fitter.space;
                        fitter.space = Space::Compliance;
                        fitter.load(&r.q);
                        let c: Vec<f64> = r.k.iter().map(|k| 1.0 / k).collect();
                        let (rr, _) = fitter.residual(&c);
                        fitter.space = sp;
                        wres[i] = rr.iter().map(|x| x * x).sum::<f64>().sqrt();
                        if r.objective < best_end.0 {
                            let kc = fitter
                                .compliance(&c)
                                .try_inverse()
                                .unwrap_or(Matrix6::zeros());
                            best_end = (r.objective, kc, r.k.clone());
                        }
                        (r.objective, r.evaluations, us)
                    }
                    Err(_) => (f64::INFINITY, 0, us),
                };
                pol_evals += polished[i].1;
            }
        }
        let pol_ms = t_pol.elapsed().as_secs_f64() * 1e3;
        {
            let (b, kc, k) = &best_end;
            let d = kc - fitter.kcd;
            let blk = |m: &Matrix6<f64>, r0: usize, c0: usize| m.fixed_view::<3, 3>(r0, c0).norm();
            let gb = |r0: usize, c0: usize| {
                let mut s = 0.0;
                for a in 0..3 {
                    for c in 0..3 {
                        s += fitter.gsqrt[(r0 + a, c0 + c)].powi(2) * d[(r0 + a, c0 + c)].powi(2);
                    }
                }
                s
            };
            let on_bounds = k
                .iter()
                .filter(|&&x| x <= 10.0 * (1.0 + 1e-6) || x >= 1e4 * (1.0 - 1e-6))
                .count();
            eprintln!(
                "task {seed}: best polished B {b:.4} (B/bk {:.4}); relative error tt {:.3} rr {:.3}, |dK_tr| {:.2} vs |Kcd_tt| {:.1} |Kcd_rr| {:.1}; share of B^2: tt {:.3} rr {:.3} tr {:.3}; stiffnesses on a bound {on_bounds}",
                b / b_best,
                blk(&d, 0, 0) / blk(&fitter.kcd, 0, 0),
                blk(&d, 3, 3) / blk(&fitter.kcd, 3, 3),
                blk(&d, 0, 3),
                blk(&fitter.kcd, 0, 0),
                blk(&fitter.kcd, 3, 3),
                gb(0, 0) / (b * b),
                gb(3, 3) / (b * b),
                2.0 * gb(0, 3) / (b * b),
            );
        }
        let hits_pol = polished.iter().filter(|p| p.0 <= 1.01 * b_best).count();
        let best_pol = polished
            .iter()
            .map(|p| p.0)
            .filter(|x| !x.is_nan())
            .fold(f64::INFINITY, f64::min);
        let mut hits_plain = 0;
        let mut plain_ms = 0.0;
        for (idx, q0) in reps.iter().enumerate() {
            let (b_start, b_lm, be_us) = if blm {
                let t = Instant::now();
                eval.reset_warm_start();
                let b_lm = eval.objective(&ends[idx].0).unwrap_or(f64::INFINITY);
                let be_us = t.elapsed().as_secs_f64() * 1e6;
                eval.reset_warm_start();
                (eval.objective(q0).unwrap_or(f64::INFINITY), b_lm, be_us)
            } else {
                (f64::NAN, f64::NAN, 0.0)
            };
            let (xb, xe, xus) = if plain {
                let t = Instant::now();
                let r = local_search_analytic(&mut eval, q0, &opts);
                let us = t.elapsed().as_secs_f64() * 1e6;
                plain_ms += us / 1e3;
                match r {
                    Ok(r) => (r.objective, r.evaluations, us),
                    Err(_) => (f64::INFINITY, 0, us),
                }
            } else {
                (f64::NAN, 0, 0.0)
            };
            if xb <= 1.01 * b_best {
                hits_plain += 1;
            }
            let (q, res, it, lm_us) = (&ends[idx].0, ends[idx].1, ends[idx].2, ends[idx].3);
            let _ = q;
            let (pb, pe, pus) = polished[idx];
            println!(
                "{seed},{idx},{res:.6e},{it},{lm_us:.1},{b_start:.6e},{b_lm:.6e},{be_us:.1},{pb:.6e},{pe},{pus:.1},{xb:.6e},{xe},{xus:.1},{b_best:.6e},{kcd_norm:.6e},{:.4e},{:.6e}",
                wres[idx], screen_b[idx]
            );
        }
        eprintln!(
            "task {seed}: reps {rep_ms:.1} ms; LM {lm_ms:.1} ms ({re} residual, {de} derivative, {ie} IK evals); polish {} searches {pol_ms:.1} ms {pol_evals} B evals, hits {hits_pol}, best/bk {:.4}; plain {plain_ms:.1} ms hits {hits_plain}; total {:.1} ms",
            chosen.len(),
            best_pol / b_best,
            rep_ms + lm_ms + pol_ms + scr_ms
        );
    }
    Ok(())
}
