//! The page in a real browser: headless Chromium (Debian's `chromium`) opens the generated file from a
//! `file://` URL; the ready flag is set, no JavaScript error is logged, nothing is loaded from anywhere, and
//! a screenshot shows the desired (blue) and obtained (orange) ellipsoids.
//!
//! Skips with a printed reason only when no Chromium is installed and the run is not CI (`CI` unset);
//! `.ci/run` installs it. `VSA_CHROMIUM` names another binary.

use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

use crate::common::{TestResult, lwr4, paper_like_task, search};
use vsa_nullspace::StiffnessFrame;
use vsa_view::{OptimizeSceneOptions, SelfMotion, optimize_scene, render_html};

fn chromium() -> Option<PathBuf> {
    if let Some(p) = std::env::var_os("VSA_CHROMIUM") {
        return Some(PathBuf::from(p));
    }
    let path = std::env::var_os("PATH").unwrap_or_default();
    std::env::split_paths(&path)
        .chain([PathBuf::from("/usr/bin")])
        .flat_map(|d| ["chromium", "chromium-browser"].map(|n| d.join(n)))
        .find(|p| p.is_file())
}

/// Runs Chromium headless on `url` with `mode` (`--dump-dom` or `--screenshot=..`); stdout goes to `out`.
fn run_chromium(bin: &Path, work: &Path, url: &str, mode: &str, out: &Path) -> TestResult {
    let profile = work.join(format!("profile-{}", mode.len()));
    let _ = std::fs::remove_dir_all(&profile);
    let mut child = Command::new(bin)
        .args([
            "--headless",
            "--no-sandbox",
            "--disable-gpu",
            "--enable-unsafe-swiftshader",
            "--disable-quic",
            "--no-first-run",
            "--disable-background-networking",
            "--disable-component-update",
            "--disable-sync",
            "--host-resolver-rules=MAP * ~NOTFOUND",
            "--window-size=1280,800",
            "--hide-scrollbars",
            "--virtual-time-budget=20000",
        ])
        .arg(format!("--user-data-dir={}", profile.display()))
        .arg(mode)
        .arg(url)
        .stdin(Stdio::null())
        .stdout(std::fs::File::create(out)?)
        .stderr(std::fs::File::create(work.join("chromium-stderr.txt"))?)
        .spawn()?;
    let start = Instant::now();
    loop {
        if let Some(status) = child.try_wait()? {
            if !status.success() {
                return Err(format!("chromium {mode} exited with {status}").into());
            }
            return Ok(());
        }
        if start.elapsed() > Duration::from_secs(180) {
            let _ = child.kill();
            let _ = child.wait();
            return Err(format!("chromium {mode} did not finish in 180 s").into());
        }
        std::thread::sleep(Duration::from_millis(100));
    }
}

/// The value of attribute `name` of the first `<body ..>` tag.
fn body_attribute(dom: &str, name: &str) -> Option<String> {
    let start = dom.find("<body")?;
    let tag = &dom[start..start + dom[start..].find('>')?];
    let at = tag.find(&format!("{name}=\""))? + name.len() + 2;
    Some(tag[at..at + tag[at..].find('"')?].to_string())
}

/// (orange pixels, blue pixels, pixels that are not grey) in the 3-D view of an 8-bit RGB(A) PNG screenshot
/// (its left part: the panel on the right, 380 px wide, has blue controls of its own).
fn colour_counts(path: &Path) -> Result<(usize, usize, usize), Box<dyn std::error::Error>> {
    let decoder = png::Decoder::new(std::fs::File::open(path)?);
    let mut reader = decoder.read_info()?;
    let mut buf = vec![0; reader.output_buffer_size()];
    let info = reader.next_frame(&mut buf)?;
    let channels = match info.color_type {
        png::ColorType::Rgb => 3,
        png::ColorType::Rgba => 4,
        other => return Err(format!("screenshot colour type {other:?}").into()),
    };
    if info.bit_depth != png::BitDepth::Eight {
        return Err("screenshot is not 8-bit".into());
    }
    let (mut orange, mut blue, mut other) = (0, 0, 0);
    let width = info.width as usize;
    let view_width = width.saturating_sub(390);
    let pixels = buf[..info.buffer_size()].chunks_exact(channels).enumerate();
    for (_, px) in pixels.filter(|(i, _)| i % width < view_width) {
        let (r, g, b) = (px[0] as f64, px[1] as f64, px[2] as f64);
        let (max, min) = (r.max(g).max(b), r.min(g).min(b));
        if max - min < 6.0 {
            continue; // grey: background, grid, text
        }
        other += 1;
        let s = (max - min) / max;
        let h = if max == r {
            60.0 * ((g - b) / (max - min)).rem_euclid(6.0)
        } else if max == g {
            60.0 * ((b - r) / (max - min) + 2.0)
        } else {
            60.0 * ((r - g) / (max - min) + 4.0)
        };
        if (10.0..=45.0).contains(&h) && s > 0.25 {
            orange += 1;
        } else if (200.0..=235.0).contains(&h) && s > 0.12 {
            blue += 1;
        }
    }
    Ok((orange, blue, other))
}

#[test]
fn page_draws_in_headless_chromium() -> TestResult {
    let Some(bin) = chromium() else {
        if std::env::var_os("CI").is_some() {
            return Err(
                "CI must install chromium (.ci/run does: apt-get install -y chromium)".into(),
            );
        }
        println!(
            "SKIPPED page_draws_in_headless_chromium: no chromium binary (apt-get install chromium)"
        );
        return Ok(());
    };
    let work = Path::new(env!("CARGO_TARGET_TMPDIR")).join("vsa-view-browser");
    std::fs::create_dir_all(&work)?;
    let chain = lwr4()?;
    let task = paper_like_task(&chain, StiffnessFrame::Tool)?;
    let result = search(&chain, &task)?;
    let opts = OptimizeSceneOptions {
        self_motion: SelfMotion::Sweep {
            step: 0.1,
            max_samples_per_side: 10,
        },
    };
    let scene = optimize_scene(&chain, &task, &result, &opts)?;
    assert_eq!(scene.sliders.len(), 2, "both sliders are exercised");
    let page = work.join("view.html");
    std::fs::write(&page, render_html(&scene)?)?;
    let url = format!("file://{}", page.canonicalize()?.display());

    let dom_path = work.join("dom.html");
    run_chromium(&bin, &work, &url, "--dump-dom", &dom_path)?;
    let dom = std::fs::read_to_string(&dom_path)?;
    let log = dom
        .find("id=\"vsa-log\"")
        .map(|i| dom[i..].chars().take(2000).collect::<String>())
        .unwrap_or_default();
    assert_eq!(
        body_attribute(&dom, "data-vsa-errors").as_deref(),
        Some("0"),
        "JavaScript errors: {log}"
    );
    assert_eq!(
        body_attribute(&dom, "data-vsa-ready").as_deref(),
        Some("true"),
        "ready flag"
    );
    assert_eq!(
        body_attribute(&dom, "data-vsa-requests").as_deref(),
        Some("0"),
        "resources loaded"
    );
    // The panel was filled: the numbers and both sliders.
    assert!(dom.contains("B = ") && dom.matches("type=\"range\"").count() == 2);

    let shot = work.join("view.png");
    let _ = std::fs::remove_file(&shot);
    run_chromium(
        &bin,
        &work,
        &url,
        &format!("--screenshot={}", shot.display()),
        &work.join("shot-stdout.txt"),
    )?;
    let (orange, blue, drawn) = colour_counts(&shot)?;
    println!(
        "screenshot {}: {orange} orange, {blue} blue, {drawn} coloured pixels",
        shot.display()
    );
    assert!(
        orange > 3000,
        "obtained ellipsoid (orange) not visible: {orange} pixels"
    );
    assert!(
        blue > 3000,
        "desired ellipsoid (blue) not visible: {blue} pixels"
    );

    // Negative control: with both ellipsoids hidden the same counts fall (the check sees the ellipsoids).
    let hidden = work.join("hidden.png");
    let _ = std::fs::remove_file(&hidden);
    let hidden_url = format!("{url}#hide=desired,obtained");
    run_chromium(
        &bin,
        &work,
        &hidden_url,
        &format!("--screenshot={}", hidden.display()),
        &work.join("shot-stdout.txt"),
    )?;
    let (orange_h, blue_h, _) = colour_counts(&hidden)?;
    println!("with both ellipsoids hidden: {orange_h} orange, {blue_h} blue");
    assert!(
        orange_h < orange / 4 && blue_h < blue / 4,
        "hidden: {orange_h} orange, {blue_h} blue"
    );
    meshes_draw(&bin, &work)
}

/// A page with URDF meshes (`vsa view --meshes`) draws without a JavaScript error.
fn meshes_draw(bin: &Path, work: &Path) -> TestResult {
    let urdf = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../fixtures/robots/lwr4_meshes/lwr4_meshes.urdf");
    let chain = vsa_kinematics::Chain::from_urdf_file(&urdf, None, "lwr_flange")?;
    let task = paper_like_task(&chain, StiffnessFrame::Tool)?;
    let q = vec![0.1, 0.5, -0.2, -1.2, 0.3, 0.8, 0.0];
    let best = vsa_nullspace::Evaluator::new(&chain, &task)?.solve_full(&q)?;
    let mut scene = vsa_view::posture_scene(&chain, &task, &q, &best.k)?;
    vsa_view::attach_meshes(&mut scene, &chain, &urdf, &vsa_view::MeshOptions::default())?;
    assert_eq!(scene.meshes.len(), 4);
    let page = work.join("meshes.html");
    std::fs::write(&page, render_html(&scene)?)?;
    let url = format!("file://{}", page.canonicalize()?.display());
    let dom_path = work.join("meshes-dom.html");
    run_chromium(bin, work, &url, "--dump-dom", &dom_path)?;
    let dom = std::fs::read_to_string(&dom_path)?;
    assert_eq!(
        body_attribute(&dom, "data-vsa-errors").as_deref(),
        Some("0"),
        "mesh page: JavaScript errors"
    );
    assert_eq!(
        body_attribute(&dom, "data-vsa-ready").as_deref(),
        Some("true"),
        "mesh page: ready flag"
    );
    assert!(
        dom.contains("missing.stl"),
        "the skipped meshes are named in the page's notes"
    );
    Ok(())
}
