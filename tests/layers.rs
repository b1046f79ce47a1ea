//! The library's layers, read from its source: the top-level modules of `pamkit` import each
//! other as a DAG (no cycle), nothing in the library names the command line, and the
//! library's normal dependencies hold none of the front ends' crates (issue 32).
//!
//! An import is a `crate::MODULE` path in code: comments and doc comments are skipped, so a
//! doc link to a module upstream is not an edge.

use std::collections::{BTreeMap, BTreeSet};
use std::path::{Path, PathBuf};

const SRC: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/src");

fn rust_files(dir: &Path, out: &mut Vec<PathBuf>) {
    for entry in std::fs::read_dir(dir).unwrap() {
        let path = entry.unwrap().path();
        if path.is_dir() {
            rust_files(&path, out);
        } else if path.extension().is_some_and(|e| e == "rs") {
            out.push(path);
        }
    }
}

/// The top-level module a source file belongs to (`src/cascade/engine.rs` -> `cascade`).
fn module_of(path: &Path) -> String {
    let rel = path.strip_prefix(SRC).unwrap();
    let first = rel
        .components()
        .next()
        .unwrap()
        .as_os_str()
        .to_string_lossy();
    first.trim_end_matches(".rs").to_string()
}

/// The code of a line without its `//` comment (a `//` inside a string literal is rare in
/// this code base and would only hide an import, never invent one).
fn code_of(line: &str) -> &str {
    line.split_once("//").map_or(line, |(code, _)| code)
}

/// The modules named as `crate::NAME` in `code`.
fn imports(code: &str) -> BTreeSet<String> {
    let mut names = BTreeSet::new();
    let mut rest = code;
    while let Some(k) = rest.find("crate::") {
        let before = rest[..k].chars().next_back();
        rest = &rest[k + "crate::".len()..];
        if before.is_some_and(|c| c.is_alphanumeric() || c == '_' || c == '$') {
            continue; // `pamkit_crate::` or the `$crate::` of a macro
        }
        let name: String = rest
            .chars()
            .take_while(|c| c.is_alphanumeric() || *c == '_')
            .collect();
        if name.chars().next().is_some_and(|c| c.is_lowercase()) {
            names.insert(name);
        }
    }
    names
}

/// Module -> the modules it imports, for the whole library.
fn graph() -> BTreeMap<String, BTreeSet<String>> {
    let mut files = Vec::new();
    rust_files(Path::new(SRC), &mut files);
    let mut g: BTreeMap<String, BTreeSet<String>> = BTreeMap::new();
    for file in files {
        let module = module_of(&file);
        if module == "lib" {
            continue;
        }
        let text = std::fs::read_to_string(&file).unwrap();
        let entry = g.entry(module.clone()).or_default();
        for line in text.lines() {
            for m in imports(code_of(line)) {
                if m != module {
                    entry.insert(m);
                }
            }
        }
    }
    g
}

/// A cycle of `g` as the list of its modules, if there is one (depth-first search).
fn find_cycle(g: &BTreeMap<String, BTreeSet<String>>) -> Option<Vec<String>> {
    fn visit(
        node: &str,
        g: &BTreeMap<String, BTreeSet<String>>,
        state: &mut BTreeMap<String, u8>,
        stack: &mut Vec<String>,
    ) -> Option<Vec<String>> {
        state.insert(node.to_string(), 1);
        stack.push(node.to_string());
        for next in g.get(node).into_iter().flatten() {
            match state.get(next.as_str()).copied().unwrap_or(0) {
                1 => {
                    let start = stack.iter().position(|s| s == next).unwrap();
                    let mut cycle = stack[start..].to_vec();
                    cycle.push(next.clone());
                    return Some(cycle);
                }
                0 => {
                    if let Some(c) = visit(next, g, state, stack) {
                        return Some(c);
                    }
                }
                _ => {}
            }
        }
        stack.pop();
        state.insert(node.to_string(), 2);
        None
    }
    let mut state = BTreeMap::new();
    for node in g.keys() {
        if state.get(node.as_str()).copied().unwrap_or(0) == 0 {
            let mut stack = Vec::new();
            if let Some(c) = visit(node, g, &mut state, &mut stack) {
                return Some(c);
            }
        }
    }
    None
}

#[test]
fn the_cycle_finder_finds_a_planted_cycle_and_accepts_a_dag() {
    let edges = |list: &[(&str, &[&str])]| -> BTreeMap<String, BTreeSet<String>> {
        list.iter()
            .map(|(n, to)| (n.to_string(), to.iter().map(|s| s.to_string()).collect()))
            .collect()
    };
    let dag = edges(&[("a", &["b", "c"]), ("b", &["c"]), ("c", &[])]);
    assert_eq!(find_cycle(&dag), None);
    let cyclic = edges(&[("a", &["b"]), ("b", &["c"]), ("c", &["a"])]);
    assert_eq!(find_cycle(&cyclic).unwrap().len(), 4);
    assert_eq!(
        imports("use crate::plant::rig; x = $crate::say; pamkit_crate::y; crate::Error"),
        BTreeSet::from(["plant".to_string()])
    );
    assert_eq!(code_of("use a; // crate::cli"), "use a; ");
}

#[test]
fn the_library_modules_import_each_other_without_a_cycle() {
    let g = graph();
    assert!(
        g.contains_key("cascade") && g.contains_key("plant"),
        "{g:?}"
    );
    if let Some(cycle) = find_cycle(&g) {
        panic!(
            "import cycle among the library's modules: {}",
            cycle.join(" -> ")
        );
    }
}

#[test]
fn nothing_in_the_library_names_the_command_line() {
    let g = graph();
    assert!(!g.contains_key("cli"), "src/cli exists");
    for (module, deps) in &g {
        assert!(!deps.contains("cli"), "{module} imports crate::cli");
    }
}

#[test]
fn the_library_depends_on_no_front_end_crate() {
    let manifest =
        std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/Cargo.toml")).unwrap();
    let start = manifest
        .find("\n[dependencies]")
        .expect("a [dependencies] table");
    let table = &manifest[start + 1..];
    let end = table[1..].find("\n[").map_or(table.len(), |k| k + 1);
    let deps: Vec<&str> = table[..end]
        .lines()
        .skip(1)
        .map(code_of_toml)
        .filter_map(|l| l.split(['=', '.']).next())
        .map(str::trim)
        .filter(|name| !name.is_empty())
        .collect();
    assert!(deps.contains(&"nalgebra"), "{deps:?}");
    for front_end in ["clap", "indicatif", "plotters", "dejavu", "signal-hook"] {
        assert!(!deps.contains(&front_end), "pamkit depends on {front_end}");
    }
    let engine = table[..end]
        .lines()
        .find(|l| l.starts_with("optimization_engine"))
        .expect("the OpEn peer");
    assert!(engine.contains("optional = true"), "{engine}");
}

fn code_of_toml(line: &str) -> &str {
    line.split_once('#').map_or(line, |(code, _)| code)
}
