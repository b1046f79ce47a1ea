//! The generated tables of the docs that are fast to regenerate are regenerated here and must
//! equal the committed ones, so that a change of a default cannot leave a typed figure behind:
//! the seed 002 Bode study's table in `docs/seeds.md` and in `docs/studies/seed002-bode.md`
//! (written by `bash docs/studies.sh`). The slower generated pages (the horizon study, the
//! identification chain) name the script that regenerates them; the limits table has its own
//! check (`tests/limits_doc.rs`).

use pamkit::study::seed002_bode::{bode_study, markdown};

const ROOT: &str = env!("CARGO_MANIFEST_DIR");

/// The block between `<!-- study NAME begin -->` and `<!-- study NAME end -->` of `page`.
fn block(page: &str, name: &str) -> String {
    let text = std::fs::read_to_string(format!("{ROOT}/{page}")).unwrap();
    let begin = format!("<!-- study {name} begin -->\n");
    let end = format!("<!-- study {name} end -->");
    let start = text
        .find(&begin)
        .unwrap_or_else(|| panic!("{page}: no {begin}"))
        + begin.len();
    let stop = text
        .find(&end)
        .unwrap_or_else(|| panic!("{page}: no {end}"));
    text[start..stop].to_string()
}

#[test]
fn the_bode_study_table_in_the_docs_is_the_one_the_code_gives() {
    let table = markdown(&bode_study().unwrap());
    // The study's own file has the table and a newline (`pamkit study` writes it so).
    let file = std::fs::read_to_string(format!("{ROOT}/docs/studies/seed002-bode.md")).unwrap();
    assert_eq!(
        file,
        format!("{table}\n"),
        "docs/studies is stale: run bash docs/studies.sh"
    );
    assert_eq!(
        block("docs/seeds.md", "seed002-bode"),
        format!("{table}\n"),
        "docs/seeds.md is stale: run bash docs/studies.sh"
    );
}
