//! The page: one self-contained HTML file (styles, scene data, three.js and the page's script inline; no
//! request leaves it).

use crate::error::Result;
use crate::scene::Scene;
use crate::vendor::{ORBIT_CONTROLS, THREE_LICENSE, THREE_MODULE, THREE_VERSION, classic_script};

const CAPTURE_JS: &str = include_str!("../assets/capture.js");
const PAGE_JS: &str = include_str!("../assets/page.js");
const PAGE_CSS: &str = include_str!("../assets/page.css");

/// The HTML page of `scene`.
///
/// The scene travels as `<script type="application/json" id="vsa-scene">`; the page sets
/// `document.body.dataset.vsaReady = "true"` after its first frame is drawn, counts JavaScript errors in
/// `data-vsa-errors` (and shows them), and the resources it loaded (none) in `data-vsa-requests`.
pub fn render_html(scene: &Scene) -> Result<String> {
    let json = script_safe_json(&scene.to_json()?);
    let three = classic_script(THREE_MODULE, "three.module.min.js", "THREE")?;
    let orbit = classic_script(ORBIT_CONTROLS, "OrbitControls.js", "VSA_ORBIT")?;
    let title = escape_text(&format!("vsa view: {}", scene.robot.name));
    let licence = THREE_LICENSE.replace("*/", "* /");
    let mut page = String::with_capacity(three.len() + orbit.len() + json.len() + 32_768);
    page.push_str(&format!(
        "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n\
         <meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n\
         <title>{title}</title>\n<style>\n{PAGE_CSS}</style>\n</head>\n<body>\n\
         <div id=\"vsa-app\">\n<div id=\"vsa-canvas\"><div id=\"vsa-overlay\"><h1 id=\"vsa-title\">{title}</h1>\
         <div class=\"sub\" id=\"vsa-sub\"></div></div></div>\n<aside id=\"vsa-panel\"></aside>\n</div>\n\
         <pre id=\"vsa-log\" hidden></pre>\n"
    ));
    page.push_str(&format!("<script>\n{}</script>\n", script_safe(CAPTURE_JS)));
    page.push_str(&format!(
        "<script type=\"application/json\" id=\"vsa-scene\">{json}</script>\n"
    ));
    page.push_str(&format!(
        "<script>\n/* three.js {THREE_VERSION}, embedded unmodified apart from its module wrapper.\n{licence}*/\n{}</script>\n",
        script_safe(&three)
    ));
    page.push_str(&format!("<script>\n{}</script>\n", script_safe(&orbit)));
    page.push_str(&format!("<script>\n{}</script>\n", script_safe(PAGE_JS)));
    page.push_str("</body>\n</html>\n");
    Ok(page)
}

/// JSON that cannot end its script element: `<`, `>` and `&` (which JSON has only inside strings) as
/// `\u` escapes.
fn script_safe_json(json: &str) -> String {
    json.replace('<', "\\u003c")
        .replace('>', "\\u003e")
        .replace('&', "\\u0026")
}

/// Script text that cannot end its script element early (`</script` inside a string or comment).
fn script_safe(js: &str) -> String {
    js.replace("</script", "<\\/script")
        .replace("</SCRIPT", "<\\/SCRIPT")
}

/// Text for an HTML element.
fn escape_text(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn json_with_markup_stays_inside_its_script() {
        let s = script_safe_json(r#"{"name":"</script><b>&"}"#);
        assert!(!s.contains('<') && !s.contains('>') && !s.contains('&'));
        let back: serde_json::Value = serde_json::from_str(&s).unwrap_or_default();
        assert_eq!(back["name"], "</script><b>&");
    }

    #[test]
    fn script_text_cannot_close_its_element() {
        assert_eq!(
            script_safe("a = '</script>';"),
            "a = '<\\/script>';".to_string()
        );
        assert_eq!(escape_text("a<b & \"c\""), "a&lt;b &amp; &quot;c&quot;");
    }
}
