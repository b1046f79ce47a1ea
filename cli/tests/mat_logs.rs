//! MAT-file v5 logs (issue 24): the real DMSP-20 MAT logs read equal to their CSV copies,
//! uncompressed files and structs of named columns, `pamkit inspect`, a joint fit of several
//! runs, and bad files (truncated, v7.3/HDF5, not a MAT-file, a corrupt element, a missing
//! variable, a wrong column count) as errors naming the file and the variable.

use pamkit::table::mat::MatFile;
use pamkit::table::{LogSource, Table};
use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn data(file: &str) -> PathBuf {
    Path::new(concat!(env!("CARGO_MANIFEST_DIR"), "/.."))
        .join("data")
        .join(file)
}

fn mat30() -> PathBuf {
    data("festo-dmsp20-static-mat/2022JAN19_20mm_30cm_Unkinked_Data.mat")
}

fn mat10() -> PathBuf {
    data("festo-dmsp20-static-mat/2022FEB02_20mm_10cm_Unkinked_Data.mat")
}

fn source(path: &Path, variable: &str, columns: &str) -> LogSource {
    LogSource {
        path: path.to_path_buf(),
        variable: Some(variable.into()),
        columns: Some(columns.split(',').map(str::to_string).collect()),
    }
}

fn pamkit(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_pamkit"))
        .current_dir(concat!(env!("CARGO_MANIFEST_DIR"), "/.."))
        .args(args)
        .output()
        .unwrap()
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).to_string()
}

/// The CSV copy's text of each value (to know how many decimals it was printed with).
fn csv_text(path: &Path) -> Vec<Vec<String>> {
    std::fs::read_to_string(path)
        .unwrap()
        .lines()
        .skip(1)
        .map(|l| l.split(',').map(str::to_string).collect())
        .collect()
}

#[test]
fn test10_of_both_mat_logs_equals_its_csv_copy() {
    for (mat, csv, cols) in [
        (
            mat10(),
            "dmsp20_10cm_isometric_test10.csv",
            "force_n,pressure_kpa,time_s,phase",
        ),
        (
            mat30(),
            "dmsp20_30cm_isometric_test10.csv",
            "force_n,pressure_kpa,time_s",
        ),
    ] {
        let names: Vec<&str> = cols.split(',').collect();
        let t = Table::read(&source(&mat, "Test10Data", cols), &names).unwrap();
        let text = csv_text(&data(&format!("festo-dmsp20-static/{csv}")));
        assert_eq!(t.lines.len(), 29000);
        assert_eq!(text.len(), 29000);
        assert!(
            t.notes.iter().any(|n| n.contains("Test1Stat")),
            "{:?}",
            t.notes
        );
        for (j, name) in names.iter().enumerate() {
            let mut worst = 0.0_f64;
            for (k, row) in text.iter().enumerate() {
                let printed = &row[j];
                let v: f64 = printed.parse().unwrap();
                // The CSV printed the MAT value rounded to its decimals: the two agree to half a
                // unit of the last printed digit (exactly, where the CSV kept every digit).
                let decimals = printed.split('.').nth(1).map_or(0, str::len) as i32;
                let half_ulp = 0.5 * 10f64.powi(-decimals);
                let d = (t.columns[j][k] - v).abs();
                assert!(
                    d <= half_ulp * (1.0 + 1e-9),
                    "{csv} {name} row {k}: {} vs {printed}",
                    t.columns[j][k]
                );
                worst = worst.max(d);
            }
            // force, time (and the 10 cm pressure and phase) were printed with every digit.
            if *name != "pressure_kpa" || csv.contains("10cm") {
                assert_eq!(worst, 0.0, "{csv} {name}");
            }
        }
    }
}

#[test]
fn inspect_lists_variables_shapes_and_the_skipped_objects() {
    let o = pamkit(&["inspect", mat10().to_str().unwrap()]);
    assert!(o.status.success(), "{}", stderr(&o));
    let out = String::from_utf8_lossy(&o.stdout);
    let line = |name: &str| {
        out.lines()
            .find(|l| l.split_whitespace().next() == Some(name))
            .unwrap_or_else(|| panic!("{name} missing in\n{out}"))
            .to_string()
    };
    assert!(line("Test3Data").contains("29000x4") && line("Test3Data").contains("double"));
    assert!(line("Test3Data").contains("yes"));
    assert!(line("Test3Stat").contains("table") && line("Test3Stat").contains("no:"));
    assert_eq!(out.lines().filter(|l| l.contains("yes (")).count(), 11);
    let o = pamkit(&["inspect", "--json", mat30().to_str().unwrap()]);
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    let vars = v["variables"].as_array().unwrap();
    assert_eq!(vars.len(), 22);
    let t1 = vars.iter().find(|x| x["name"] == "Test1Data").unwrap();
    assert_eq!(t1["dims"], serde_json::json!([29000, 3]));
}

/// Writes a MAT-file with `matrw` (uncompressed or compressed) holding a 4 x 2 matrix and a
/// struct of two named columns.
fn write_small(path: &Path, compress: bool) {
    use matrw::{MatVariable, MatlabType, NumericArray, Structure};
    let matrix = NumericArray::new(
        vec![4, 2],
        MatlabType::F64(vec![1.0, 2.0, 3.0, 4.0, 10.0, 20.0, 30.0, 40.0]),
        None,
    )
    .unwrap();
    let mut fields = matrw::__private::IndexMap::new();
    for (name, v) in [("x_m", [0.1, 0.2, 0.3]), ("force_n", [5.0, 6.0, 7.0])] {
        let a = NumericArray::new(vec![3, 1], MatlabType::F64(v.to_vec()), None).unwrap();
        fields.insert(name.to_string(), MatVariable::NumericArray(a));
    }
    let mut file = matrw::MatFile::new();
    file.insert("M", MatVariable::NumericArray(matrix));
    file.insert("S", MatVariable::Structure(Structure::new(fields)));
    matrw::save_matfile_v7(path.to_str().unwrap(), file, compress).unwrap();
}

#[test]
fn uncompressed_and_compressed_files_read_matrices_and_structs_of_columns() {
    let dir = tempfile::tempdir().unwrap();
    for compress in [false, true] {
        let p = dir.path().join(format!("small_{compress}.mat"));
        write_small(&p, compress);
        let t = Table::read(&source(&p, "M", "a_n,b_n"), &["b_n", "a_n"]).unwrap();
        assert_eq!(
            t.columns,
            vec![vec![10.0, 20.0, 30.0, 40.0], vec![1.0, 2.0, 3.0, 4.0]]
        );
        let s = LogSource {
            path: p.clone(),
            variable: Some("S".into()),
            columns: None,
        };
        let t = Table::read(&s, &["force_n", "x_m"]).unwrap();
        assert_eq!(t.columns, vec![vec![5.0, 6.0, 7.0], vec![0.1, 0.2, 0.3]]);
        // A struct names its own columns.
        let e = Table::read(&source(&p, "S", "a,b"), &["a"])
            .unwrap_err()
            .to_string();
        assert!(e.contains("`S`") && e.contains("x_m, force_n"), "{e}");
        let e = Table::read(&s, &["p_bar"]).unwrap_err().to_string();
        assert!(e.contains("missing column `p_bar`"), "{e}");
    }
}

fn fit_err(log: &Path, variable: Option<&str>, columns: &str) -> String {
    let dir = tempfile::tempdir().unwrap();
    let (out, rep) = (dir.path().join("m.json"), dir.path().join("r.json"));
    let mut args = vec!["fit", "aspi", "--log", log.to_str().unwrap()];
    if let Some(v) = variable {
        args.extend(["--variable", v]);
    }
    args.extend(["--columns", columns, "--column", "input=pressure_kpa"]);
    args.extend(["--column", "output=force_n", "--out", out.to_str().unwrap()]);
    args.extend(["--report", rep.to_str().unwrap()]);
    let o = pamkit(&args);
    assert!(!o.status.success(), "a bad MAT log was accepted");
    assert!(!out.exists());
    let e = stderr(&o);
    assert!(!e.contains("panicked"), "{e}");
    e
}

#[test]
fn bad_mat_files_are_errors_naming_the_file_and_the_variable() {
    let cols = "force_n,pressure_kpa,time_s";
    let m = mat30();
    let e = fit_err(&m, Some("Test11Data"), cols);
    assert!(
        e.contains("Unkinked_Data.mat")
            && e.contains("`Test11Data`")
            && e.contains("no such variable"),
        "{e}"
    );
    assert!(e.contains("Test9Data (29000x3 double)"), "{e}");
    let e = fit_err(&m, Some("Test1Data"), "force_n,pressure_kpa");
    assert!(
        e.contains("`Test1Data`") && e.contains("names 2 columns") && e.contains("29000x3"),
        "{e}"
    );
    let e = fit_err(&m, Some("Test1Stat"), cols);
    assert!(e.contains("`Test1Stat`") && e.contains("table"), "{e}");
    let e = fit_err(&m, None, cols);
    assert!(e.contains("--variable") && e.contains("Test1Data"), "{e}");

    let dir = tempfile::tempdir().unwrap();
    let bytes = std::fs::read(&m).unwrap();
    // Truncated in the middle: the runs before the cut are read, the one asked after it is not.
    let cut = dir.path().join("cut.mat");
    std::fs::write(&cut, &bytes[..bytes.len() / 2]).unwrap();
    let t = Table::read(&source(&cut, "Test1Data", cols), &["force_n"]).unwrap();
    assert_eq!(t.columns[0].len(), 29000);
    let e = fit_err(&cut, Some("Test9Data"), cols);
    assert!(
        e.contains("cut.mat") && e.contains("`Test9Data`") && e.contains("truncated"),
        "{e}"
    );
    std::fs::write(&cut, &bytes[..100]).unwrap();
    let e = fit_err(&cut, Some("Test1Data"), cols);
    assert!(e.contains("cut.mat") && e.contains("128-byte"), "{e}");

    // Version 7.3 (HDF5): MATLAB's 512-byte user block, then the HDF5 signature.
    let mut v73 = vec![b' '; 512];
    v73[..19].copy_from_slice(b"MATLAB 7.3 MAT-file");
    v73[124..128].copy_from_slice(&[0x00, 0x02, b'I', b'M']);
    v73.extend_from_slice(b"\x89HDF\r\n\x1a\n");
    v73.resize(4096, 0);
    let p73 = dir.path().join("v73.mat");
    std::fs::write(&p73, &v73).unwrap();
    let e = fit_err(&p73, Some("Test1Data"), cols);
    assert!(
        e.contains("v73.mat") && e.contains("7.3 (HDF5)") && e.contains("-v7"),
        "{e}"
    );

    let csv = dir.path().join("notmat.mat");
    std::fs::write(&csv, "force_n,pressure_kpa\n".repeat(20)).unwrap();
    let e = fit_err(&csv, Some("Test1Data"), cols);
    assert!(
        e.contains("notmat.mat") && e.contains("not a MAT-file"),
        "{e}"
    );

    // A corrupt compressed element is skipped with a note; asking for it is an error.
    let file = MatFile::open(&m).unwrap();
    let mut bad = bytes.clone();
    let at = 128 + 8 + 2000; // inside the first element (Offset)
    for b in &mut bad[at..at + 64] {
        *b ^= 0x5a;
    }
    let pbad = dir.path().join("corrupt.mat");
    std::fs::write(&pbad, &bad).unwrap();
    let broken = MatFile::open(&pbad).unwrap();
    assert_eq!(broken.variables.len() + 1, file.variables.len());
    assert!(
        broken.notes.iter().any(|n| n.contains("corrupt")),
        "{:?}",
        broken.notes
    );
    assert!(Table::read(&source(&pbad, "Test1Data", cols), &["force_n"]).is_ok());
    let e = fit_err(&pbad, Some("Offset"), cols);
    assert!(
        e.contains("corrupt.mat") && e.contains("`Offset`") && e.contains("corrupt"),
        "{e}"
    );
}

#[test]
fn several_runs_fit_jointly_and_the_report_names_each() {
    let dir = tempfile::tempdir().unwrap();
    let (out, rep) = (dir.path().join("m.json"), dir.path().join("r.json"));
    let m = mat30();
    let ms = m.to_str().unwrap();
    let o = pamkit(&[
        "fit",
        "aspi",
        "--log",
        ms,
        "--variable",
        "Test1Data",
        "--log",
        ms,
        "--variable",
        "Test2Data",
        "--columns",
        "force_n,pressure_kpa,time_s",
        "--column",
        "input=pressure_kpa",
        "--column",
        "output=force_n",
        "--out",
        out.to_str().unwrap(),
        "--report",
        rep.to_str().unwrap(),
        "--validate",
        ms,
        "--validate-variable",
        "Test3Data",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let r: serde_json::Value = serde_json::from_slice(&std::fs::read(&rep).unwrap()).unwrap();
    assert_eq!(r["samples"], 58000);
    let log = r["log"].as_str().unwrap();
    assert!(
        log.contains(":Test1Data + ") && log.ends_with(":Test2Data"),
        "{log}"
    );
    assert!(r["validation"]["log"]
        .as_str()
        .unwrap()
        .ends_with(":Test3Data"));
    assert!(r["validation"]["fit_percent"].as_f64().unwrap() > 98.0);
    // --variable given twice for three logs is ambiguous.
    let o = pamkit(&[
        "fit",
        "aspi",
        "--log",
        ms,
        "--log",
        ms,
        "--log",
        ms,
        "--variable",
        "Test1Data",
        "--variable",
        "Test2Data",
        "--columns",
        "force_n,pressure_kpa,time_s",
        "--out",
        out.to_str().unwrap(),
        "--report",
        rep.to_str().unwrap(),
    ]);
    assert!(
        !o.status.success() && stderr(&o).contains("--variable"),
        "{}",
        stderr(&o)
    );
}
