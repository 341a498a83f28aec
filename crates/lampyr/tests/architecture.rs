//! The layer order of `docs/architecture.md`, kept: every `crate::` path in the engine and in the
//! studies crate names a module of the same layer or of one below, the modules never import each
//! other in a cycle, and neither do the sibling files of a module.

use std::collections::{BTreeMap, BTreeSet};
use std::fs;
use std::path::{Path, PathBuf};

const ROOT: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/../..");

/// The crates whose modules stand in the layers.
const CRATES: [&str; 2] = ["crates/lampyr", "crates/lampyr-study"];

/// The layer of each module, from the table between the `layers` markers.
fn layers() -> BTreeMap<String, usize> {
    let text = fs::read_to_string(Path::new(ROOT).join("docs/architecture.md")).unwrap();
    let start = text.find("<!-- layers").expect("docs/architecture.md has the layers table");
    let end = text.find("<!-- /layers -->").expect("the layers table is closed");
    let mut out = BTreeMap::new();
    let rows = text[start..end].lines().filter(|l| l.starts_with('|')).skip(2);
    for (layer, row) in rows.enumerate() {
        let modules = row.split('|').nth(2).expect("a modules column");
        for name in modules.split('`').skip(1).step_by(2) {
            assert!(out.insert(name.to_string(), layer).is_none(), "{name} is in two layers");
        }
    }
    assert!(out.len() > 10, "the table names the modules: {out:?}");
    out
}

/// Every `.rs` file under `dir`.
fn sources(dir: &Path) -> Vec<PathBuf> {
    let mut out = Vec::new();
    let mut stack = vec![dir.to_path_buf()];
    while let Some(d) = stack.pop() {
        for entry in fs::read_dir(&d).unwrap() {
            let p = entry.unwrap().path();
            if p.is_dir() {
                stack.push(p);
            } else if p.extension().is_some_and(|e| e == "rs") {
                out.push(p);
            }
        }
    }
    out.sort();
    out
}

/// The code of a file without its comments (doc links are not imports).
fn code(text: &str) -> String {
    text.lines()
        .map(|l| match l.find("//") {
            Some(i) if !l[..i].contains('"') => &l[..i],
            _ => l,
        })
        .collect::<Vec<_>>()
        .join("\n")
}

/// The first path segments after each `prefix` (`crate::`, `super::`), braces of a grouped
/// `use` opened: `crate::{a::x, b}` gives `a` and `b`.
fn paths_after(code: &str, prefix: &str) -> Vec<String> {
    let mut out = Vec::new();
    let bytes = code.as_bytes();
    let mut from = 0;
    while let Some(i) = code[from..].find(prefix) {
        let at = from + i;
        from = at + prefix.len();
        if at > 0 && (bytes[at - 1].is_ascii_alphanumeric() || bytes[at - 1] == b'_' || bytes[at - 1] == b':') {
            continue;
        }
        let rest = &code[from..];
        if let Some(group) = rest.strip_prefix('{') {
            // The top level of the group: split at commas outside nested braces.
            let mut depth = 0;
            let mut item = String::new();
            for c in group.chars() {
                match c {
                    '{' => depth += 1,
                    '}' if depth == 0 => break,
                    '}' => depth -= 1,
                    ',' if depth == 0 => {
                        out.push(first_segment(&item));
                        item.clear();
                        continue;
                    }
                    _ => {}
                }
                item.push(c);
            }
            out.push(first_segment(&item));
        } else {
            out.push(first_segment(rest));
        }
    }
    out.retain(|s| !s.is_empty());
    out
}

fn first_segment(s: &str) -> String {
    s.trim_start().chars().take_while(|c| c.is_ascii_alphanumeric() || *c == '_').collect()
}

/// The names a crate root re-exports (`pub use mesh::{Mesh, MeshBuilder}`), with their module.
fn reexports(lib: &str) -> BTreeMap<String, String> {
    let mut out = BTreeMap::new();
    for line in lib.lines().filter_map(|l| l.trim().strip_prefix("pub use ")) {
        let module = first_segment(line);
        let rest = line[module.len()..].trim_start_matches("::").trim_end_matches(';');
        for name in rest.trim_matches(|c| c == '{' || c == '}').split(',') {
            let name = name.trim().rsplit("::").next().unwrap_or("").to_string();
            out.insert(name, module.clone());
        }
    }
    out
}

/// The module a source file belongs to (`formfactor/point.rs` → `formfactor`), and its file
/// (`point`; `mod` for a `mod.rs`, the module's own name for a top-level file).
fn module_and_file(src: &Path, file: &Path) -> (String, String) {
    let rel = file.strip_prefix(src).unwrap();
    let parts: Vec<String> = rel.iter().map(|p| p.to_string_lossy().trim_end_matches(".rs").to_string()).collect();
    let file = if parts.len() == 1 { "mod".to_string() } else { parts[1].clone() };
    (parts[0].clone(), file)
}

/// A cycle in `graph`, if there is one.
fn cycle(graph: &BTreeMap<String, BTreeSet<String>>) -> Option<Vec<String>> {
    fn visit(
        node: &str,
        graph: &BTreeMap<String, BTreeSet<String>>,
        state: &mut BTreeMap<String, u8>,
        path: &mut Vec<String>,
    ) -> Option<Vec<String>> {
        match state.get(node) {
            Some(2) => return None,
            Some(1) => {
                let from = path.iter().position(|n| n == node).unwrap();
                let mut c = path[from..].to_vec();
                c.push(node.to_string());
                return Some(c);
            }
            _ => {}
        }
        state.insert(node.to_string(), 1);
        path.push(node.to_string());
        for next in graph.get(node).into_iter().flatten() {
            if let Some(c) = visit(next, graph, state, path) {
                return Some(c);
            }
        }
        path.pop();
        state.insert(node.to_string(), 2);
        None
    }
    let mut state = BTreeMap::new();
    graph.keys().find_map(|n| visit(n, graph, &mut state, &mut Vec::new()))
}

#[test]
fn no_module_imports_one_above_it_or_in_a_cycle() {
    let layers = layers();
    let mut problems = Vec::new();
    let mut modules: BTreeMap<String, BTreeSet<String>> = BTreeMap::new();
    for krate in CRATES {
        let src = Path::new(ROOT).join(krate).join("src");
        let lib = fs::read_to_string(src.join("lib.rs")).unwrap();
        let reexports = reexports(&lib);
        // Each module's sibling files and what they use of each other.
        let mut files: BTreeMap<String, BTreeMap<String, BTreeSet<String>>> = BTreeMap::new();
        for file in sources(&src) {
            if file.file_name().unwrap() == "lib.rs" {
                continue;
            }
            let (module, name) = module_and_file(&src, &file);
            let Some(&layer) = layers.get(&module) else {
                problems.push(format!("{krate}/src: module `{module}` is in no layer of docs/architecture.md"));
                continue;
            };
            let text = code(&fs::read_to_string(&file).unwrap());
            let display = file.strip_prefix(ROOT).unwrap_or(&file).display().to_string();
            for used in paths_after(&text, "crate::") {
                let target = reexports.get(&used).cloned().unwrap_or(used);
                if target == module {
                    continue;
                }
                match layers.get(&target) {
                    None => problems.push(format!("{display}: `crate::{target}` is in no layer")),
                    Some(&l) if l > layer => {
                        problems.push(format!("{display}: `{module}` (layer {layer}) uses `{target}` (layer {l})"))
                    }
                    Some(_) => {
                        modules.entry(module.clone()).or_default().insert(target);
                    }
                }
            }
            // Sibling files: `super::x` from a file of the module, `crate::module::x` anywhere in it.
            if name != "mod" && name != "tests" && !name.ends_with("tests") {
                let mut used: BTreeSet<String> = paths_after(&text, "super::").into_iter().collect();
                used.extend(paths_after(&text, &format!("crate::{module}::")));
                files.entry(module.clone()).or_default().insert(name.clone(), used);
            }
        }
        for (module, siblings) in &files {
            let names: BTreeSet<&String> = siblings.keys().collect();
            let graph: BTreeMap<String, BTreeSet<String>> = siblings
                .iter()
                .map(|(f, used)| (f.clone(), used.iter().filter(|u| names.contains(u) && *u != f).cloned().collect()))
                .collect();
            if let Some(c) = cycle(&graph) {
                problems.push(format!("the files of `{module}` import each other in a cycle: {}", c.join(" → ")));
            }
        }
    }
    if let Some(c) = cycle(&modules) {
        problems.push(format!("modules import each other in a cycle: {}", c.join(" → ")));
    }
    assert!(problems.is_empty(), "the layer order of docs/architecture.md is broken:\n{}", problems.join("\n"));
}

#[test]
fn the_checker_sees_grouped_and_plain_paths() {
    let code = "use crate::{a::x, b::{c, d}, E};\nfn f() { crate::g::h(); super::s::t(); }";
    assert_eq!(paths_after(code, "crate::"), ["a", "b", "E", "g"]);
    assert_eq!(paths_after(code, "super::"), ["s"]);
    let mut graph = BTreeMap::new();
    graph.insert("a".to_string(), BTreeSet::from(["b".to_string()]));
    graph.insert("b".to_string(), BTreeSet::from(["a".to_string()]));
    assert_eq!(cycle(&graph), Some(vec!["a".into(), "b".into(), "a".into()]));
    graph.insert("b".to_string(), BTreeSet::new());
    assert_eq!(cycle(&graph), None);
    assert_eq!(reexports("pub use mesh::{Mesh, MeshBuilder};\npub use error::Error;")["MeshBuilder"], "mesh");
}
