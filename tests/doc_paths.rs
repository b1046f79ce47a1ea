//! Every repository path that README.md and docs/*.md name exists: paths written from the
//! repository root (`src/...`, `docs/...`, `tests/...`, ... in text or code), and the targets of
//! Markdown links, relative to the page. A glob (`dmsp20_*_test10.csv`) must match a file;
//! names with shell expansions (`{23,40}`, `${L}`) and outputs a command writes (`target/`,
//! `pamkit-out/`) are not checked.

use std::path::{Path, PathBuf};

const ROOT: &str = env!("CARGO_MANIFEST_DIR");

/// The top-level folders a path written from the root starts with.
const TOP: [&str; 15] = [
    "src/",
    "cli/",
    "docs/",
    "tests/",
    "python/",
    "ffi/",
    "data/",
    "benches/",
    "identification/",
    "nmpc/",
    "hjb/",
    "flatness/",
    "poly/",
    "examples/",
    ".ci/",
];

fn pages() -> Vec<PathBuf> {
    let mut pages = vec![Path::new(ROOT).join("README.md")];
    let mut docs: Vec<PathBuf> = std::fs::read_dir(Path::new(ROOT).join("docs"))
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "md"))
        .collect();
    docs.sort();
    pages.extend(docs);
    pages
}

fn is_path_char(c: char) -> bool {
    c.is_ascii_alphanumeric() || "_.-/*{},$".contains(c)
}

/// Whether `path` (relative to the root, possibly with one `*` in its file name) exists.
fn exists(path: &str) -> bool {
    let full = Path::new(ROOT).join(path);
    let name = full
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_default();
    match name.split_once('*') {
        None => full.exists(),
        Some((head, tail)) => std::fs::read_dir(full.parent().unwrap()).is_ok_and(|dir| {
            dir.filter_map(Result::ok).any(|e| {
                let n = e.file_name().to_string_lossy().into_owned();
                n.len() >= head.len() + tail.len() && n.starts_with(head) && n.ends_with(tail)
            })
        }),
    }
}

/// The root-relative paths named in `text`.
fn root_paths(text: &str) -> Vec<String> {
    let mut found = Vec::new();
    let chars: Vec<(usize, char)> = text.char_indices().collect();
    for (k, &(i, _)) in chars.iter().enumerate() {
        let before = k.checked_sub(1).map(|j| chars[j].1);
        if before.is_some_and(is_path_char) {
            continue;
        }
        let Some(top) = TOP.iter().find(|t| text[i..].starts_with(*t)) else {
            continue;
        };
        let end = text[i..]
            .find(|c: char| !is_path_char(c))
            .map_or(text.len(), |e| i + e);
        let token = text[i..end].trim_end_matches(['.', ',', ':']);
        if token.len() > top.len() && !token.contains(['{', '$']) {
            found.push(token.to_string());
        }
    }
    found
}

/// The targets of the Markdown links `](target)` in `text` that are files of the repository.
fn link_targets(text: &str) -> Vec<String> {
    text.match_indices("](")
        .filter_map(|(i, _)| {
            let rest = &text[i + 2..];
            let target = &rest[..rest.find(')')?];
            let target = target.split('#').next().unwrap_or("");
            let external = target.contains("://") || target.starts_with("mailto:");
            (!target.is_empty() && !external).then(|| target.to_string())
        })
        .collect()
}

#[test]
fn every_path_that_readme_and_docs_name_exists() {
    let mut missing = Vec::new();
    for page in pages() {
        let text = std::fs::read_to_string(&page).unwrap();
        let name = page.strip_prefix(ROOT).unwrap().display().to_string();
        for p in root_paths(&text) {
            if !exists(&p) {
                missing.push(format!("{name}: {p}"));
            }
        }
        let dir = page
            .parent()
            .unwrap()
            .strip_prefix(ROOT)
            .unwrap()
            .to_path_buf();
        for t in link_targets(&text) {
            let p = dir.join(&t).display().to_string();
            if !exists(&p) {
                missing.push(format!("{name}: link ({t})"));
            }
        }
    }
    assert!(
        missing.is_empty(),
        "paths that do not exist:\n{}",
        missing.join("\n")
    );
}

#[test]
fn the_check_finds_paths_and_links_and_misses_none_it_should_not() {
    let text =
        "see `src/plant/valve.rs`, src/nowhere.rs. and [x](docs/rigs.md#a) [y](https://a.b/c) \
                a ${L}cm `data/festo-dmsp20-static/dmsp20_*_test10.csv`; mysrc/no.rs";
    assert_eq!(
        root_paths(text),
        [
            "src/plant/valve.rs",
            "src/nowhere.rs",
            "docs/rigs.md",
            "data/festo-dmsp20-static/dmsp20_*_test10.csv"
        ]
    );
    assert_eq!(link_targets(text), ["docs/rigs.md"]);
    assert!(exists("src/plant/valve.rs") && !exists("src/nowhere.rs"));
    assert!(exists("data/festo-dmsp20-static/dmsp20_*_test10.csv"));
    assert!(!exists("data/festo-dmsp20-static/dmsp20_*_test99.csv"));
}
