//! `report.html`: the reproduction report as one HTML page beside `report.md`, its figures as images and the
//! 3-D views (`*_3d.html`, written by the `views` experiment) embedded live.
//!
//! The Markdown is the report's own small subset (headings, paragraphs, `- ` lists, pipe tables, fenced code,
//! images, links, inline code, bold, `---`); a hand-written converter of that subset is shorter than a
//! Markdown crate's configuration and keeps the page free of anything but local files.

/// The page of `markdown`.
pub fn render(markdown: &str) -> String {
    let mut body = String::new();
    let lines: Vec<&str> = markdown.lines().collect();
    let mut i = 0;
    while i < lines.len() {
        let line = lines[i].trim_end();
        if line.trim().is_empty() {
            i += 1;
        } else if line.starts_with("```") {
            let end = (i + 1..lines.len())
                .find(|&j| lines[j].starts_with("```"))
                .unwrap_or(lines.len());
            body.push_str("<pre><code>");
            for l in &lines[i + 1..end] {
                body.push_str(&escape(l));
                body.push('\n');
            }
            body.push_str("</code></pre>\n");
            i = end + 1;
        } else if let Some((level, text)) = heading(line) {
            body.push_str(&format!("<h{level}>{}</h{level}>\n", inline(text)));
            i += 1;
        } else if line.trim() == "---" {
            body.push_str("<hr>\n");
            i += 1;
        } else if line.starts_with('|') {
            let end = block_end(&lines, i, |l| l.starts_with('|'));
            body.push_str(&table(&lines[i..end]));
            i = end;
        } else if line.starts_with("- ") {
            let end = block_end(&lines, i, |l| l.starts_with("- ") || l.starts_with("  "));
            body.push_str(&list(&lines[i..end]));
            i = end;
        } else {
            let end = block_end(&lines, i, |l| {
                !(l.starts_with('#')
                    || l.starts_with('|')
                    || l.starts_with("- ")
                    || l.starts_with("```"))
            });
            let text: Vec<&str> = lines[i..end].iter().map(|l| l.trim()).collect();
            body.push_str(&format!("<p>{}</p>\n", inline(&text.join(" "))));
            body.push_str(&views(&text.join(" ")));
            i = end;
        }
    }
    format!(
        "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n\
         <meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n\
         <title>Reproduction report</title>\n<style>\n{STYLE}</style>\n</head>\n<body>\n<main>\n{body}</main>\n\
         </body>\n</html>\n"
    )
}

const STYLE: &str = "body { font: 15px/1.5 system-ui, -apple-system, \"Segoe UI\", Roboto, Arial, sans-serif; \
color: #1d2230; background: #fafbfc; margin: 0; }\n\
main { max-width: 1100px; margin: 0 auto; padding: 16px 24px 48px 24px; }\n\
img { max-width: 100%; height: auto; }\n\
table { border-collapse: collapse; margin: 8px 0; font-variant-numeric: tabular-nums; }\n\
td, th { border: 1px solid #d0d4dc; padding: 3px 8px; }\n\
th { background: #eef0f4; }\n\
code { background: #eef0f4; padding: 0 3px; border-radius: 3px; }\n\
pre { background: #eef0f4; padding: 8px; overflow-x: auto; }\n\
iframe { width: 100%; height: 680px; border: 1px solid #d0d4dc; border-radius: 6px; }\n";

/// The end (exclusive) of the block starting at `start` whose lines satisfy `keep` (and are not empty).
fn block_end(lines: &[&str], start: usize, keep: impl Fn(&str) -> bool) -> usize {
    let mut j = start + 1;
    while j < lines.len() && !lines[j].trim().is_empty() && keep(lines[j]) {
        j += 1;
    }
    j
}

fn heading(line: &str) -> Option<(usize, &str)> {
    let level = line.chars().take_while(|&c| c == '#').count();
    let text = line[level..].strip_prefix(' ')?;
    (1..=6).contains(&level).then_some((level, text))
}

/// The cells of a table row: a `|` separates cells when it is at an end of the row or has white space on
/// both sides, so that `||K||_G` inside a cell stays text.
fn cells(row: &str) -> Vec<&str> {
    let row = row.trim();
    if row.chars().all(|c| "|-: ".contains(c)) {
        return row.trim_matches('|').split('|').map(str::trim).collect();
    }
    let bytes = row.as_bytes();
    let mut out = Vec::new();
    let mut start = 0;
    for (i, &b) in bytes.iter().enumerate() {
        let before = i == 0 || bytes[i - 1].is_ascii_whitespace();
        let after = i + 1 == bytes.len() || bytes[i + 1].is_ascii_whitespace();
        if b == b'|' && before && after {
            if i > 0 {
                out.push(row[start..i].trim());
            }
            start = i + 1;
        }
    }
    if start < row.len() {
        out.push(row[start..].trim());
    }
    out
}

fn table(rows: &[&str]) -> String {
    let is_rule = |r: &str| {
        cells(r)
            .iter()
            .all(|c| !c.is_empty() && c.chars().all(|ch| "-: ".contains(ch)))
    };
    let mut out = String::from("<table>\n");
    for (n, row) in rows.iter().enumerate() {
        if is_rule(row) {
            continue;
        }
        let tag = if n == 0 && rows.get(1).is_some_and(|r| is_rule(r)) {
            "th"
        } else {
            "td"
        };
        out.push_str("<tr>");
        for c in cells(row) {
            out.push_str(&format!("<{tag}>{}</{tag}>", inline(c)));
        }
        out.push_str("</tr>\n");
    }
    out.push_str("</table>\n");
    out
}

fn list(items: &[&str]) -> String {
    let mut entries: Vec<String> = Vec::new();
    for l in items {
        match l.strip_prefix("- ") {
            Some(t) => entries.push(t.trim().to_string()),
            None => {
                if let Some(last) = entries.last_mut() {
                    last.push(' ');
                    last.push_str(l.trim());
                }
            }
        }
    }
    let mut out = String::from("<ul>\n");
    for e in &entries {
        out.push_str(&format!("<li>{}{}</li>\n", inline(e), views(e)));
    }
    out.push_str("</ul>\n");
    out
}

/// A live frame for every link to a 3-D view (`*_3d.html`) in `text`.
fn views(text: &str) -> String {
    let mut out = String::new();
    let mut rest = text;
    while let Some(at) = rest.find("](") {
        let after = &rest[at + 2..];
        let Some(end) = after.find(')') else { break };
        let target = &after[..end];
        if target.ends_with("_3d.html") && !target.contains("://") {
            out.push_str(&format!(
                "<iframe src=\"{}\" title=\"{0}\"></iframe>",
                escape(target)
            ));
        }
        rest = &after[end..];
    }
    out
}

/// Inline Markdown: images, links, `code`, **bold**; everything else escaped.
fn inline(text: &str) -> String {
    let mut out = String::new();
    let mut rest = text;
    while let Some(c) = rest.chars().next() {
        if let Some((html, used)) = inline_token(rest) {
            out.push_str(&html);
            rest = &rest[used..];
        } else {
            out.push_str(&escape(c.encode_utf8(&mut [0; 4])));
            rest = &rest[c.len_utf8()..];
        }
    }
    out
}

/// The HTML of the construct at the start of `s` and the bytes it takes, if one starts there.
fn inline_token(s: &str) -> Option<(String, usize)> {
    if let Some(r) = s.strip_prefix("![") {
        let (label, target, used) = link(r)?;
        let img = format!("<img src=\"{}\" alt=\"{}\">", escape(target), escape(label));
        return Some((img, 2 + used));
    }
    if let Some(r) = s.strip_prefix('[') {
        let (label, target, used) = link(r)?;
        let a = format!("<a href=\"{}\">{}</a>", escape(target), inline(label));
        return Some((a, 1 + used));
    }
    if let Some(r) = s.strip_prefix('`') {
        let end = r.find('`')?;
        return Some((format!("<code>{}</code>", escape(&r[..end])), end + 2));
    }
    if let Some(r) = s.strip_prefix("**") {
        let end = r.find("**")?;
        return Some((format!("<strong>{}</strong>", inline(&r[..end])), end + 4));
    }
    None
}

/// `label](target)` at the start of `s` (the label without `]`): (label, target, bytes used).
fn link(s: &str) -> Option<(&str, &str, usize)> {
    let close = s.find(']')?;
    let rest = s[close..].strip_prefix("](")?;
    let end = rest.find(')')?;
    Some((&s[..close], &rest[..end], close + 2 + end + 1))
}

fn escape(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_report_subset_becomes_html() {
        let md = "# Title\n\nSome `code` and **bold** [0.01, 100] text,\nwrapped.\n\n\
                  | a | b |\n|---|---|\n| 1 | <2 |\n\n- item [Fig](fig7_3d.html)\n- two\n\n\
                  ![Fig. 7](fig7.png)\n\n```\nx < y\n```\n---\n";
        let html = render(md);
        for part in [
            "<h1>Title</h1>",
            "<p>Some <code>code</code> and <strong>bold</strong> [0.01, 100] text, wrapped.</p>",
            "<tr><th>a</th><th>b</th></tr>",
            "<tr><td>1</td><td>&lt;2</td></tr>",
            "<li>item <a href=\"fig7_3d.html\">Fig</a><iframe src=\"fig7_3d.html\"",
            "<li>two</li>",
            "<img src=\"fig7.png\" alt=\"Fig. 7\">",
            "<pre><code>x &lt; y\n</code></pre>",
            "<hr>",
        ] {
            assert!(html.contains(part), "{part}\n{html}");
        }
        assert!(!html.contains("|---|"));
        assert_eq!(
            cells("| median B / ||K_CD||_G | 2 |"),
            vec!["median B / ||K_CD||_G", "2"]
        );
        assert_eq!(cells("|---|:--:|"), vec!["---", ":--:"]);
    }

    #[test]
    fn only_local_3d_views_are_embedded() {
        assert_eq!(
            views("[a](https://example.org/x_3d.html) [b](fig8_3d.html)")
                .matches("<iframe")
                .count(),
            1
        );
        assert!(views("[a](fig7.png)").is_empty());
    }
}
