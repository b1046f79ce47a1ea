//! Tests' scratch files: a file in its own temporary directory, written with a test's text
//! and read back by the reader under test (the directory goes with the value).

use std::path::{Path, PathBuf};

/// A file named `name` in a fresh temporary directory.
pub(crate) struct ScratchFile {
    _dir: tempfile::TempDir,
    path: PathBuf,
}

impl ScratchFile {
    /// A scratch file called `name` (not written yet).
    pub(crate) fn new(name: &str) -> ScratchFile {
        let dir = tempfile::tempdir().expect("a temporary directory");
        let path = dir.path().join(name);
        ScratchFile { _dir: dir, path }
    }

    /// Writes `text` to the file and returns what `read` makes of it.
    pub(crate) fn read<T>(&self, text: &str, read: impl FnOnce(&Path) -> T) -> T {
        std::fs::write(&self.path, text).expect("the scratch file is writable");
        read(&self.path)
    }
}
