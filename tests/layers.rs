//! The tree's layers (docs/usage.md, "Layout"): every import points down. A module may use
//! its own layer and those below it, never one above: the bottom (error, params, grid, table)
//! < track < time < wheel_rail < analysis < request < the front ends (cli, wasm). The layers
//! are read from the tree: each folder of `src/` (and each top-level file) is a module, and the
//! numbered list of lib.rs's documentation gives their order. Checked on the source text, so a
//! new upward `crate::` path fails here, and so does one that goes around the layers through a
//! flat re-export of lib.rs (`crate::moving` instead of `crate::time::moving`).

use std::collections::BTreeMap;
use std::path::Path;

fn src() -> std::path::PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("src")
}

/// The top-level modules of the tree: its folders and its files (not lib.rs, not bin/).
fn top_modules() -> Vec<String> {
    let mut out = Vec::new();
    for e in std::fs::read_dir(src()).unwrap() {
        let p = e.unwrap().path();
        let name = p.file_stem().unwrap().to_string_lossy().to_string();
        let is_mod = p.is_dir() || p.extension().is_some_and(|x| x == "rs");
        if is_mod && name != "lib" && name != "bin" {
            out.push(name);
        }
    }
    out.sort();
    out
}

/// Layer of each top-level module: the number of the item of lib.rs's numbered list that
/// names it in backticks (`[`track`]`, `(`cli`)`), from 0.
fn layers() -> BTreeMap<String, usize> {
    let lib = std::fs::read_to_string(src().join("lib.rs")).unwrap();
    let modules = top_modules();
    // The numbered items, each with its continuation lines.
    let mut items: Vec<String> = Vec::new();
    for line in lib.lines().filter_map(|l| l.strip_prefix("//!")) {
        let t = line.trim();
        let numbered = t
            .split_once(". ")
            .is_some_and(|(n, _)| n.parse::<usize>().is_ok());
        if numbered {
            items.push(t.to_string());
        } else if t.is_empty() || !line.starts_with("    ") {
            if !items.is_empty() && !items.last().unwrap().ends_with('\u{0}') {
                items.last_mut().unwrap().push('\u{0}'); // the list item ended
            }
        } else if let Some(last) = items.last_mut().filter(|l| !l.ends_with('\u{0}')) {
            last.push(' ');
            last.push_str(t);
        }
    }
    let mut out = BTreeMap::new();
    for (layer, item) in items.iter().enumerate() {
        for name in item.split('`').skip(1).step_by(2) {
            if modules.iter().any(|m| m == name) {
                out.entry(name.to_string()).or_insert(layer);
            }
        }
    }
    out
}

/// The first segments of every `crate::…` path on code lines (comments skipped), with
/// `crate::{a, b::c}` groups split.
fn crate_paths(text: &str) -> Vec<(usize, String)> {
    let mut out = Vec::new();
    for (n, line) in text.lines().enumerate() {
        let code = line.split("//").next().unwrap_or("");
        let mut rest = code;
        while let Some(i) = rest.find("crate::") {
            rest = &rest[i + 7..];
            if let Some(group) = rest.strip_prefix('{') {
                let end = group.find('}').unwrap_or(group.len());
                for item in group[..end].split(',') {
                    let seg = item.trim().split("::").next().unwrap_or("").trim();
                    if !seg.is_empty() {
                        out.push((n + 1, seg.to_string()));
                    }
                }
            } else {
                let seg: String = rest
                    .chars()
                    .take_while(|c| c.is_alphanumeric() || *c == '_')
                    .collect();
                out.push((n + 1, seg));
            }
        }
    }
    out
}

fn rust_files() -> Vec<std::path::PathBuf> {
    let mut files = Vec::new();
    let mut dirs = vec![src()];
    while let Some(d) = dirs.pop() {
        for e in std::fs::read_dir(&d).unwrap() {
            let p = e.unwrap().path();
            if p.is_dir() {
                dirs.push(p);
            } else if p.extension().is_some_and(|x| x == "rs") {
                files.push(p);
            }
        }
    }
    files
}

#[test]
fn every_top_level_module_has_a_layer_in_lib_docs() {
    let layers = layers();
    let missing: Vec<String> = top_modules()
        .into_iter()
        .filter(|m| !layers.contains_key(m))
        .collect();
    assert!(
        missing.is_empty(),
        "not named in lib.rs's numbered list of layers: {missing:?}"
    );
    // The order the docs give: bottom < track < time < wheel_rail < analysis < request < cli.
    let order = [
        "error",
        "track",
        "time",
        "wheel_rail",
        "analysis",
        "request",
        "cli",
    ];
    let got: Vec<usize> = order.iter().map(|m| layers[*m]).collect();
    assert!(got.windows(2).all(|w| w[0] < w[1]), "{layers:?}");
}

#[test]
fn every_import_points_down_through_the_layers() {
    let layers = layers();
    let src = src();
    let mut wrong = Vec::new();
    let mut checked = 0;
    for f in rust_files() {
        let rel = f
            .strip_prefix(&src)
            .unwrap()
            .to_string_lossy()
            .replace('\\', "/");
        if rel == "lib.rs" || rel.starts_with("bin/") {
            continue; // the crate root and the binary see everything
        }
        let first = rel.split('/').next().unwrap().trim_end_matches(".rs");
        let own = layers[first];
        for (line, seg) in crate_paths(&std::fs::read_to_string(&f).unwrap()) {
            checked += 1;
            match layers.get(&seg) {
                Some(&l) if l > own => wrong.push(format!("{rel}:{line} uses crate::{seg}")),
                Some(_) => {}
                None => wrong.push(format!(
                    "{rel}:{line}: crate::{seg} is not a module of the tree (a flat re-export? \
                     name its layer: crate::time::{seg}, …)"
                )),
            }
        }
    }
    println!("{checked} crate paths checked");
    assert!(checked > 200, "the scan found too little: {checked}");
    assert!(
        wrong.is_empty(),
        "imports that point up or around the layers:\n{}",
        wrong.join("\n")
    );
}
