//! Fig. 7 and 8 as live 3-D views: the Table I scenarios searched as Table I searches them (our analytic
//! search, same representatives and seed), drawn by `vsa-view` (robot skeleton, desired and obtained
//! stiffness ellipsoids, numbers, a slider over the local optima and, for 7 DoF, over the self-motion).

use std::path::{Path, PathBuf};

use anyhow::Result;
use vsa_nullspace::{OptimizeOptions, OptimizeResult, optimize};
use vsa_view::{OptimizeSceneOptions, Scene, SelfMotion, optimize_scene, render_html};

use crate::experiment::{Context, Experiment, Value, val};
use crate::scenario;

/// The experiment's name.
pub const NAME: &str = "views";

/// One 3-D view.
pub struct View {
    /// File stem (`fig7_3d`, `fig8_3d`).
    stem: &'static str,
    /// Figure title.
    title: &'static str,
    /// `dof7` or `dof10`.
    key: &'static str,
    result: OptimizeResult,
    scene: Scene,
    html: String,
    /// ||K_CD||_G.
    scale: f64,
}

/// The two views.
pub struct ViewsData {
    views: Vec<View>,
}

/// The experiment.
pub struct Views;

fn view(ctx: &Context<'_>, file: &str, stem: &'static str, title: &'static str) -> Result<View> {
    let sc = scenario::load(ctx.root, file, ctx.mode)?;
    let result = optimize(
        &sc.chain,
        &sc.task,
        &OptimizeOptions {
            representatives: sc.representatives,
            seed: sc.seed,
            ..OptimizeOptions::default()
        },
    )?;
    let opts = OptimizeSceneOptions {
        self_motion: SelfMotion::Sweep {
            step: ctx.mode.pick(0.05, 0.1),
            max_samples_per_side: ctx.mode.pick(120, 20),
        },
    };
    let scene = optimize_scene(&sc.chain, &sc.task, &result, &opts)?;
    let html = render_html(&scene)?;
    Ok(View {
        stem,
        title,
        key: if sc.chain.dof() == 7 { "dof7" } else { "dof10" },
        scale: sc.scale()?,
        result,
        scene,
        html,
    })
}

impl View {
    /// `|B of the drawn best state - B of the search| / B`: the page shows the library's number.
    fn b_mismatch(&self) -> f64 {
        let b = self.result.best.objective;
        (self.scene.states[self.scene.initial].b - b).abs() / b.abs().max(f64::MIN_POSITIVE)
    }
}

impl Experiment for Views {
    type Data = ViewsData;

    fn compute(ctx: &Context<'_>) -> Result<ViewsData> {
        Ok(ViewsData {
            views: vec![
                view(ctx, "lwr4_7dof", "fig7_3d", "Fig. 7 in 3-D, 7 DoF")?,
                view(
                    ctx,
                    "lwr4_on_base_10dof",
                    "fig8_3d",
                    "Fig. 8 in 3-D, 10 DoF",
                )?,
            ],
        })
    }

    fn write_data(d: &ViewsData, out: &Path) -> Result<Vec<PathBuf>> {
        let mut files = Vec::new();
        for v in &d.views {
            let path = out.join(format!("{}.json", v.stem));
            std::fs::write(&path, v.scene.to_json()?)?;
            files.push(path);
        }
        Ok(files)
    }

    fn plot(d: &ViewsData, out: &Path) -> Result<Vec<PathBuf>> {
        let mut files = Vec::new();
        for v in &d.views {
            let path = out.join(format!("{}.html", v.stem));
            std::fs::write(&path, &v.html)?;
            files.push(path);
        }
        Ok(files)
    }

    fn prose(d: &ViewsData) -> String {
        let mut s = String::from(
            "## Fig. 7 and 8 in 3-D\n\n\
             The best postures of Table I as live 3-D views (open the files in a browser; they need no network): \
             the robot as its kinematic skeleton with joint axes coloured by joint stiffness, the desired (blue) \
             and obtained (orange) stiffness ellipsoids at the tool, translational or rotational, the numbers, and \
             sliders over the local optima of the searches and, for 7 DoF, along the self-motion.\n\n",
        );
        for v in &d.views {
            let sliders: Vec<String> = v
                .scene
                .sliders
                .iter()
                .map(|x| format!("{}, {} positions", x.label, x.states.len()))
                .collect();
            s.push_str(&format!(
                "- [{}]({}.html): B / ||K_CD||_G = {:.4}; sliders: {}.\n",
                v.title,
                v.stem,
                v.result.best.objective / v.scale,
                if sliders.is_empty() {
                    "none".to_string()
                } else {
                    sliders.join("; ")
                }
            ));
        }
        s.push('\n');
        s
    }

    fn values(d: &ViewsData) -> Vec<Value> {
        let mut values = Vec::new();
        for v in &d.views {
            values.push(val(
                format!("{}.relative_B", v.key),
                v.result.best.objective / v.scale,
                "",
            ));
            values.push(val(
                format!("{}.scene_B_mismatch", v.key),
                v.b_mismatch(),
                "",
            ));
            values.push(val(
                format!("{}.page_bytes", v.key),
                v.html.len() as f64,
                "B",
            ));
        }
        values
    }
}
