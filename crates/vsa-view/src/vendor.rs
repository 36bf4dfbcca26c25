//! The vendored three.js files (see `vendor/three/README.md`), embedded at build time, and their conversion
//! from ES modules to classic scripts.
//!
//! The page is one file opened from a `file://` URL: module scripts that import each other would need
//! separate files or an import map of data URLs, so the two modules are turned into functions instead. The
//! conversion is hand-written because it is two fixed rewrites of two pinned files (the one
//! `import { .. } from 'three'` statement becomes a destructuring of the global `THREE`, the one trailing
//! `export { .. }` a returned object); a JavaScript bundler would be a large tool for that.

use crate::error::{Result, ViewError};

/// The pinned three.js release.
pub const THREE_VERSION: &str = "0.170.0";
/// sha256 of `vendor/three/three.module.min.js` (`build/three.module.min.js` of the npm package).
pub const THREE_MODULE_SHA256: &str =
    "08fd7545d13d2c7fb65ab691530a802dafefd638596501854f267d0fb13c39e7";
/// sha256 of `vendor/three/OrbitControls.js` (`examples/jsm/controls/OrbitControls.js`).
pub const ORBIT_CONTROLS_SHA256: &str =
    "80efaadea4f8a636a65fb0bd08bfef62f3d93a0bb94e2e7500f23176c5c07f4e";
/// sha256 of `vendor/three/LICENSE` (MIT).
pub const THREE_LICENSE_SHA256: &str =
    "4c40a1ef62450b857c3b2aaf294936304cd552d965fbcd9d32d4c5bcf4ba4454";

/// three.js's ES module build.
pub const THREE_MODULE: &str = include_str!("../../../vendor/three/three.module.min.js");
/// three.js's orbit controls (an ES module importing from `three`).
pub const ORBIT_CONTROLS: &str = include_str!("../../../vendor/three/OrbitControls.js");
/// three.js's licence, which the page carries in a comment.
pub const THREE_LICENSE: &str = include_str!("../../../vendor/three/LICENSE");

/// `module` (an ES module with at most one `import { .. } from 'three'` and one trailing `export { .. }`) as a
/// classic script that defines the global `global` holding the exports; imports are read from `THREE`.
pub(crate) fn classic_script(module: &str, file: &'static str, global: &str) -> Result<String> {
    let (imports, rest) = split_import(module, file)?;
    let (body, exports) = split_export(rest, file)?;
    let mut out = String::with_capacity(module.len() + 256);
    out.push_str(&format!(
        "var {global} = (function () {{\n\"use strict\";\n"
    ));
    if let Some(names) = imports {
        out.push_str(&format!("const {{ {} }} = THREE;\n", names.join(", ")));
    }
    out.push_str(body);
    out.push_str(&format!("\nreturn {{ {} }};\n}})();\n", exports.join(", ")));
    Ok(out)
}

/// The imported names (`a` or `a: b` for `a as b`) and the text after the import statement.
fn split_import<'t>(text: &'t str, file: &'static str) -> Result<(Option<Vec<String>>, &'t str)> {
    let bad = |reason| ViewError::Vendor { file, reason };
    let starts: Vec<usize> = line_starts(text, "import").collect();
    match starts.as_slice() {
        [] => Ok((None, text)),
        [at] => {
            let stmt_end = text[*at..]
                .find(';')
                .map(|e| at + e)
                .ok_or_else(|| bad("import statement without ';'"))?;
            let stmt = &text[*at..stmt_end];
            let (open, close) = match (stmt.find('{'), stmt.find('}')) {
                (Some(o), Some(c)) if o < c => (o, c),
                _ => return Err(bad("import is not of the form import { .. } from 'three'")),
            };
            let from = stmt[close + 1..].trim();
            if from != "from 'three'" && from != "from \"three\"" {
                return Err(bad("import from another module than 'three'"));
            }
            let names = renamed(&stmt[open + 1..close], Rename::Import);
            Ok((Some(names), &text[stmt_end + 1..]))
        }
        _ => Err(bad("more than one import statement")),
    }
}

/// The text before the trailing export statement and the returned object's entries.
fn split_export<'t>(text: &'t str, file: &'static str) -> Result<(&'t str, Vec<String>)> {
    let bad = |reason| ViewError::Vendor { file, reason };
    let at = text
        .rfind("export")
        .ok_or_else(|| bad("no export statement"))?;
    let stmt = text[at + "export".len()..].trim();
    let inner = stmt
        .strip_prefix('{')
        .and_then(|s| s.trim_end().strip_suffix(';').or(Some(s.trim_end())))
        .and_then(|s| s.strip_suffix('}'))
        .ok_or_else(|| bad("the last export is not a trailing export { .. }"))?;
    if text[..at].contains("\nexport ") || text[..at].starts_with("export ") {
        return Err(bad("more than one export statement"));
    }
    Ok((&text[..at], renamed(inner, Rename::Export)))
}

/// Which side of `a as b` is the local name.
#[derive(Clone, Copy)]
enum Rename {
    /// `import { a as b }`: destructure `a: b`.
    Import,
    /// `export { a as b }`: return `b: a`.
    Export,
}

fn renamed(list: &str, side: Rename) -> Vec<String> {
    list.split(',')
        .map(str::trim)
        .filter(|s| !s.is_empty())
        .map(|item| match item.split_once(" as ") {
            Some((a, b)) => match side {
                Rename::Import => format!("{}: {}", a.trim(), b.trim()),
                Rename::Export => format!("{}: {}", b.trim(), a.trim()),
            },
            None => item.to_string(),
        })
        .collect()
}

/// Byte offsets of the lines that start with `word` followed by a space or `{`.
fn line_starts<'t>(text: &'t str, word: &'t str) -> impl Iterator<Item = usize> + 't {
    let mut offset = 0;
    text.split_inclusive('\n').filter_map(move |line| {
        let at = offset;
        offset += line.len();
        let rest = line.strip_prefix(word)?;
        (rest.starts_with(' ') || rest.starts_with('{')).then_some(at)
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn an_import_becomes_a_destructuring_and_the_export_a_returned_object() -> Result<()> {
        let m = "import {\n\tA,\n\tB as C\n} from 'three';\nconst d = new A(C);\nexport { d as D, A };\n";
        let s = classic_script(m, "test.js", "G")?;
        assert!(s.starts_with("var G = (function () {\n\"use strict\";\n"));
        assert!(s.contains("const { A, B: C } = THREE;"));
        assert!(s.contains("const d = new A(C);"));
        assert!(s.contains("return { D: d, A };"));
        assert!(!s.contains("import") && !s.contains("export"));
        Ok(())
    }

    #[test]
    fn minified_exports_without_imports() -> Result<()> {
        let s = classic_script("const a=1,b=2;export{a as X,b as Y};", "m.js", "T")?;
        assert!(s.contains("const a=1,b=2;\nreturn { X: a, Y: b };"));
        Ok(())
    }

    #[test]
    fn other_module_shapes_are_refused_with_the_file_named() {
        let cases = [
            "import * as T from 'three';\nexport { T };",
            "import { A } from './other.js';\nexport { A };",
            "import { A } from 'three';\nimport { B } from 'three';\nexport { A };",
            "const a = 1;",
            "export { a };\nexport { b };",
        ];
        for m in cases {
            match classic_script(m, "bad.js", "G") {
                Err(ViewError::Vendor { file, .. }) => assert_eq!(file, "bad.js", "{m}"),
                other => panic!("{m}: {other:?}"),
            }
        }
    }

    #[test]
    fn the_vendored_files_convert() -> Result<()> {
        let three = classic_script(THREE_MODULE, "three.module.min.js", "THREE")?;
        assert!(three.contains("WebGLRenderer: "));
        let orbit = classic_script(ORBIT_CONTROLS, "OrbitControls.js", "VSA_ORBIT")?;
        assert!(orbit.contains("= THREE;") && orbit.contains("return { OrbitControls };"));
        Ok(())
    }
}
