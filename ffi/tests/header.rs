//! `include/pamkit.h` is cbindgen's output for this crate: regenerated here and compared with
//! the committed file (`PAMKIT_BLESS=1` rewrites it instead).

use std::path::Path;

#[test]
fn the_committed_header_is_what_cbindgen_generates() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR"));
    let config = cbindgen::Config::from_file(dir.join("cbindgen.toml")).expect("cbindgen.toml");
    let mut fresh = Vec::new();
    cbindgen::Builder::new()
        .with_config(config)
        // The modules of lib.rs are followed from it.
        .with_src(dir.join("src/lib.rs"))
        .generate()
        .expect("cbindgen parses the crate")
        .write(&mut fresh);
    let fresh = String::from_utf8(fresh).expect("UTF-8 header");
    let path = dir.join("include/pamkit.h");
    if std::env::var_os("PAMKIT_BLESS").is_some() {
        std::fs::write(&path, &fresh).expect("write the header");
        return;
    }
    let committed = std::fs::read_to_string(&path).unwrap_or_default();
    assert!(
        committed == fresh,
        "ffi/include/pamkit.h is stale: run `PAMKIT_BLESS=1 cargo test -p pamkit-ffi --test header` \
         and commit it"
    );
}

#[test]
fn every_entry_point_of_the_header_is_documented() {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("include/pamkit.h");
    let header = std::fs::read_to_string(path).expect("the committed header");
    let lines: Vec<&str> = header.lines().collect();
    let mut entries = 0;
    for (i, line) in lines.iter().enumerate() {
        // A declaration's first line: `type pamkit_name(...`, not indented, not a comment.
        let is_entry = line.contains(" pamkit_") || line.contains("*pamkit_");
        if is_entry && line.contains('(') && !line.starts_with([' ', '/', '#']) {
            entries += 1;
            assert!(
                i > 0 && lines[i - 1].starts_with("//"),
                "undocumented entry: {line}"
            );
        }
    }
    assert!(entries >= 25, "only {entries} entries found");
}
