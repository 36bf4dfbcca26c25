//! The page inside another page: an `<iframe srcdoc>` element for notebooks (Jupyter shows an object's
//! `_repr_html_` as an HTML fragment in its own page; a fragment with the page's scripts and styles would
//! clash with the notebook's, while an iframe gives the page its own document, so its scripts run as in a
//! browser tab).

/// Options of [`embed_in_iframe`], with documented defaults.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct EmbedOptions {
    /// Height of the frame in CSS pixels (default 600; the width is that of the notebook cell).
    pub height_px: u32,
}

impl Default for EmbedOptions {
    fn default() -> Self {
        EmbedOptions { height_px: 600 }
    }
}

/// `page` (a whole HTML document, e.g. from [`crate::render_html`]) as one `<iframe>` element whose
/// `srcdoc` attribute carries it. The frame runs the page's scripts (`sandbox="allow-scripts"`) but gives
/// it no access to the embedding page; the page still loads nothing from the network.
///
/// ```
/// let frame = vsa_view::embed_in_iframe("<p title=\"a & b\">x</p>", &vsa_view::EmbedOptions::default());
/// assert!(frame.starts_with("<iframe "));
/// assert!(frame.contains("srcdoc=\"&lt;p title=&quot;a &amp; b&quot;&gt;x&lt;/p&gt;\""));
/// ```
pub fn embed_in_iframe(page: &str, options: &EmbedOptions) -> String {
    let mut escaped = String::with_capacity(page.len() + page.len() / 16);
    for c in page.chars() {
        match c {
            '&' => escaped.push_str("&amp;"),
            '"' => escaped.push_str("&quot;"),
            '<' => escaped.push_str("&lt;"),
            '>' => escaped.push_str("&gt;"),
            c => escaped.push(c),
        }
    }
    format!(
        "<iframe class=\"vsa-view\" title=\"vsa view\" sandbox=\"allow-scripts\" \
         style=\"width: 100%; height: {}px; border: 1px solid #ccc;\" srcdoc=\"{escaped}\"></iframe>",
        options.height_px
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The inverse of the escaping above (what the browser does to the attribute value).
    fn unescape(s: &str) -> String {
        s.replace("&lt;", "<")
            .replace("&gt;", ">")
            .replace("&quot;", "\"")
            .replace("&amp;", "&")
    }

    #[test]
    fn the_attribute_value_gives_back_the_page() {
        let page = "<!DOCTYPE html><p class=\"x\">&amp; '\"</p><script>a < b && c > d</script>";
        let frame = embed_in_iframe(page, &EmbedOptions { height_px: 321 });
        let value = frame
            .split_once("srcdoc=\"")
            .and_then(|(_, rest)| rest.strip_suffix("\"></iframe>"))
            .unwrap_or_default();
        assert!(!value.contains('"') && !value.contains('<'));
        assert_eq!(unescape(value), page);
        assert!(frame.contains("height: 321px"));
    }
}
