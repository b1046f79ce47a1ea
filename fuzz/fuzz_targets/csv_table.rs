//! The CSV table reader (`pamkit::table::Table`, under every fit log, reference and input
//! table): arbitrary bytes as a file must give a table of finite numbers or an error naming the
//! file, never a panic.
#![no_main]

use libfuzzer_sys::fuzz_target;
use pamkit::table::Table;

fuzz_target!(|data: &[u8]| {
    let path = std::env::temp_dir().join(format!("pamkit-fuzz-{}.csv", std::process::id()));
    std::fs::write(&path, data).expect("temporary file");
    match Table::read_columns(&path, &["t_s", "x_m", "p_bar"]) {
        Ok(t) => {
            assert_eq!(t.columns.len(), 3);
            assert!(!t.lines.is_empty());
            for c in &t.columns {
                assert_eq!(c.len(), t.lines.len());
                assert!(c.iter().all(|v| v.is_finite()));
            }
        }
        Err(e) => assert!(e.to_string().contains(&*path.to_string_lossy())),
    }
});
