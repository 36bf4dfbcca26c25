//! The page is self-contained (no http(s) in any src or href, no stylesheet or font from elsewhere), carries
//! the scene as JSON, and embeds exactly the pinned three.js files.

use crate::common::{TestResult, lwr4, paper_like_task};
use sha2::{Digest, Sha256};
use vsa_nullspace::StiffnessFrame;
use vsa_view::{Scene, posture_scene, render_html};

const Q: [f64; 7] = [0.1, 0.5, -0.2, -1.2, 0.3, 0.8, 0.0];

fn page() -> Result<(Scene, String), Box<dyn std::error::Error>> {
    let chain = lwr4()?;
    let task = paper_like_task(&chain, StiffnessFrame::Tool)?;
    let scene = posture_scene(&chain, &task, &Q, &[500.0; 7])?;
    let html = render_html(&scene)?;
    Ok((scene, html))
}

/// Every value of a `src` or `href` attribute or property assignment in `html` (quoted or not).
fn references(html: &str) -> Vec<String> {
    let lower = html.to_ascii_lowercase();
    let mut out = Vec::new();
    for name in ["src", "href"] {
        let mut from = 0;
        while let Some(i) = lower[from..].find(name) {
            let at = from + i;
            from = at + name.len();
            let before = lower[..at].chars().next_back();
            if before.is_some_and(|c| c.is_ascii_alphanumeric() || c == '_' || c == '-') {
                continue;
            }
            let rest = lower[from..].trim_start();
            let Some(rest) = rest.strip_prefix('=') else {
                continue;
            };
            let rest = rest.trim_start_matches(['=', ' ', '\t', '\n']);
            let value: String = rest
                .trim_start_matches(['"', '\'', '`'])
                .chars()
                .take_while(|c| !matches!(c, '"' | '\'' | '`' | ' ' | '>' | ';' | ')'))
                .collect();
            out.push(value);
        }
    }
    out
}

/// The page without the two vendored scripts.
fn own_parts(html: &str) -> String {
    let mut out = String::new();
    let mut rest = html;
    while let Some(i) = rest.find("<script>") {
        let body_start = i + "<script>".len();
        let Some(len) = rest[body_start..].find("</script>") else {
            break;
        };
        let body = &rest[body_start..body_start + len];
        out.push_str(&rest[..body_start]);
        if !(body.contains("var THREE = (function") || body.contains("var VSA_ORBIT = (function")) {
            out.push_str(body);
        }
        rest = &rest[body_start + len..];
    }
    out.push_str(rest);
    out
}

fn leaves_the_page(html: &str) -> Vec<String> {
    references(html)
        .into_iter()
        .filter(|v| v.starts_with("http:") || v.starts_with("https:") || v.starts_with("//"))
        .collect()
}

#[test]
fn the_reference_finder_finds_what_would_leave_the_page() {
    let bad = r#"<img src="https://example.org/a.png"><a href='http://x'>x</a><script src=//cdn/x.js></script>
        <script>img.src = "https://example.org/b.png"; link.href="http://y";</script>"#;
    assert_eq!(leaves_the_page(bad).len(), 5, "{:?}", references(bad));
    let good =
        r##"<a href="#top">t</a><script>el.src = url; var srcset = 1; data-src="x"</script>"##;
    assert!(leaves_the_page(good).is_empty(), "{:?}", references(good));
}

#[test]
fn no_src_or_href_leaves_the_page() -> TestResult {
    let (_, html) = page()?;
    assert_eq!(leaves_the_page(&html), Vec::<String>::new());
    // The page's own parts load nothing either (three.js has loaders, which the page does not call: the
    // browser test counts the resources the page loads, zero).
    let own = own_parts(&html).to_ascii_lowercase();
    for needle in [
        "<link",
        "@import",
        "url(",
        "<iframe",
        "fetch(",
        "xmlhttprequest",
        "import(",
    ] {
        assert!(!own.contains(needle), "the page contains {needle}");
    }
    let lower = html.to_ascii_lowercase();
    // Every script is inline.
    assert!(!lower.contains("<script src") && !lower.contains("<script type=\"module\""));
    Ok(())
}

#[test]
fn the_scene_json_is_in_the_page() -> TestResult {
    let (scene, html) = page()?;
    let open = r#"<script type="application/json" id="vsa-scene">"#;
    let start = html.find(open).ok_or("no scene script")? + open.len();
    let end = start + html[start..].find("</script>").ok_or("unclosed")?;
    assert_eq!(Scene::from_json(&html[start..end])?, scene);
    assert!(html.contains("document.body.dataset.vsaReady = \"true\""));
    Ok(())
}

fn sha256(bytes: &[u8]) -> String {
    Sha256::digest(bytes)
        .iter()
        .map(|b| format!("{b:02x}"))
        .collect()
}

#[test]
fn vendored_three_is_pinned() -> TestResult {
    let dir = concat!(env!("CARGO_MANIFEST_DIR"), "/../../vendor/three");
    let files = [
        (
            "three.module.min.js",
            vsa_view::THREE_MODULE_SHA256,
            vsa_view::THREE_MODULE,
        ),
        (
            "OrbitControls.js",
            vsa_view::ORBIT_CONTROLS_SHA256,
            vsa_view::ORBIT_CONTROLS,
        ),
        (
            "LICENSE",
            vsa_view::THREE_LICENSE_SHA256,
            vsa_view::THREE_LICENSE,
        ),
    ];
    let readme = std::fs::read_to_string(format!("{dir}/README.md"))?;
    for (name, pinned, embedded) in files {
        let bytes = std::fs::read(format!("{dir}/{name}"))?;
        assert_eq!(
            sha256(&bytes),
            pinned,
            "{name} differs from the pinned file"
        );
        assert_eq!(sha256(embedded.as_bytes()), pinned, "embedded {name}");
        assert!(readme.contains(pinned), "README lists the sha256 of {name}");
    }
    assert_eq!(vsa_view::THREE_VERSION, "0.170.0");
    assert!(readme.contains("three@0.170.0"));
    // The module itself says which release it is (REVISION "170").
    assert!(vsa_view::THREE_MODULE.contains(r#"const t="170""#));
    assert!(vsa_view::THREE_LICENSE.contains("MIT License"));
    let (_, html) = page()?;
    assert!(html.contains("three.js 0.170.0") && html.contains("Permission is hereby granted"));
    Ok(())
}
