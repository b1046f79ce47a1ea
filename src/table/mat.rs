//! MAT-file version 5 logs (what MATLAB, Simulink and dSPACE loggers leave), read with the
//! `matrw` crate.
//!
//! The file is walked element by element (the 128-byte header, then one tagged element per
//! variable up to the subsystem offset, MAT-file Format, MathWorks, section 1): each compressed
//! element (`miCOMPRESSED`) is inflated here with `flate2`, bounded in size, and the variable
//! inside is handed to `matrw` on its own. So
//! - a variable that cannot be read (a MATLAB object such as a `table`, a cell array, a corrupt
//!   element) is skipped with a note that names it, and is fatal only when it is the one asked
//!   for;
//! - a truncated file, a version 7.3 (HDF5) file or a file that is no MAT-file at all is an error
//!   naming the file, never a panic inside the reader (`matrw` unwraps a failed inflate).
//!
//! Two shapes are logs: a numeric matrix whose columns are channels (named on the command line
//! with `--columns`) and a struct of equally long numeric vectors (named by its fields).

use crate::error::Error;
use std::io::Read;
use std::path::{Path, PathBuf};

mod element;

use element::peek;

/// The largest MAT-file read, bytes. An engineering bound, not data: the real rig logs are
/// 1.4 MB; 1 GiB is hours of a multi-channel 1 kHz logger and well inside the 24 GiB machine.
pub const MAX_FILE_BYTES: u64 = 1 << 30;

/// The largest inflated size of one compressed element, bytes (the same argument; bounds a
/// corrupt or malicious deflate stream before it is allocated).
pub const MAX_INFLATED_BYTES: u64 = 2 << 30;

/// The MAT-file header is 128 bytes: text, subsystem offset, version, endian indicator.
const HEADER_BYTES: usize = 128;
/// Data type tags of the elements (MAT-file Format, table 1-1).
const MI_INT8: u32 = 1;
const MI_MATRIX: u32 = 14;
const MI_COMPRESSED: u32 = 15;

/// The numeric values of a readable variable.
#[derive(Clone, Debug, PartialEq)]
pub enum MatValue {
    /// A real numeric (or logical) matrix, column-major as MATLAB stores it.
    Matrix {
        /// Rows (samples).
        rows: usize,
        /// Columns (channels).
        cols: usize,
        /// `data[j * rows + k]`: column `j`, row `k`.
        data: Vec<f64>,
    },
    /// A scalar struct whose fields are numeric vectors of one length: named columns.
    Columns(Vec<(String, Vec<f64>)>),
}

/// One variable of a MAT-file, as `pamkit inspect` lists it.
#[derive(Clone, Debug, PartialEq)]
pub struct MatVariable {
    /// The variable's name.
    pub name: String,
    /// MATLAB class (`double`, `struct`, `table`, ...), or what the reader could tell.
    pub class: String,
    /// Dimensions, when known.
    pub dims: Vec<usize>,
    /// The values, when the variable is a log pamkit can read.
    pub value: Option<MatValue>,
    /// Why the variable cannot be used as a log (it is skipped).
    pub note: Option<String>,
}

/// The variables of a MAT-file and what could not be read.
#[derive(Clone, Debug)]
pub struct MatFile {
    /// The file.
    pub path: PathBuf,
    /// The header's descriptive text (platform, creation date).
    pub header: String,
    /// The variables in file order.
    pub variables: Vec<MatVariable>,
    /// File-level notes (truncation, elements without a readable name).
    pub notes: Vec<String>,
}

/// An error about `path` (and the variable, when there is one).
pub(crate) fn mat_error(path: &Path, variable: Option<&str>, message: impl Into<String>) -> Error {
    Error::Mat {
        path: path.to_path_buf(),
        variable: variable.map(str::to_string),
        message: message.into(),
    }
}

/// True when `path` names a MAT-file (by its extension).
pub fn is_mat_path(path: &Path) -> bool {
    path.extension()
        .is_some_and(|e| e.eq_ignore_ascii_case("mat"))
}

impl MatFile {
    /// Reads every variable of the MAT-file at `path`.
    pub fn open(path: &Path) -> Result<MatFile, Error> {
        let err = |m: String| mat_error(path, None, m);
        let len = std::fs::metadata(path)
            .map_err(|e| Error::io(path, e))?
            .len();
        if len > MAX_FILE_BYTES {
            return Err(err(format!(
                "{len} bytes is more than the {MAX_FILE_BYTES} bytes pamkit reads"
            )));
        }
        let bytes = std::fs::read(path).map_err(|e| Error::io(path, e))?;
        Self::from_bytes(path, &bytes)
    }

    /// Decodes a MAT-file held in memory (`path` names it in messages).
    pub fn from_bytes(path: &Path, bytes: &[u8]) -> Result<MatFile, Error> {
        let header = check_header(bytes).map_err(|m| mat_error(path, None, m))?;
        let little = &bytes[126..128] == b"IM";
        let mut notes = Vec::new();
        let end = data_end(bytes, little, &mut notes);
        let mut variables = Vec::new();
        for (offset, element) in walk(bytes, little, end, &mut notes) {
            match element {
                Ok(body) => variables.push(decode(&bytes[..HEADER_BYTES], &body, little, offset)),
                Err(m) => notes.push(m),
            }
        }
        Ok(MatFile {
            path: path.to_path_buf(),
            header,
            variables,
            notes,
        })
    }

    /// The variable `name`, readable, or an error that says why not (missing: with the
    /// variables there are; unreadable: with the note).
    pub fn value(&self, name: &str) -> Result<&MatValue, Error> {
        let err = |m: String| mat_error(&self.path, Some(name), m);
        match self.variables.iter().find(|v| v.name == name) {
            Some(MatVariable { value: Some(v), .. }) => Ok(v),
            Some(v) => Err(err(format!(
                "cannot be read as a log: {}",
                v.note.as_deref().unwrap_or("unknown reason")
            ))),
            None => {
                let mut m = format!("no such variable (readable: {})", self.readable_list());
                for n in &self.notes {
                    m.push_str("; ");
                    m.push_str(n);
                }
                Err(err(m))
            }
        }
    }

    /// The readable variables as `name (rows x cols class)`, comma separated.
    pub fn readable_list(&self) -> String {
        let list: Vec<String> = self
            .variables
            .iter()
            .filter(|v| v.value.is_some())
            .map(|v| format!("{} ({} {})", v.name, dims_text(&v.dims), v.class))
            .collect();
        if list.is_empty() {
            "none".into()
        } else {
            list.join(", ")
        }
    }
}

/// `29000x3`, or `?` when unknown.
pub fn dims_text(dims: &[usize]) -> String {
    if dims.is_empty() {
        return "?".into();
    }
    dims.iter()
        .map(usize::to_string)
        .collect::<Vec<_>>()
        .join("x")
}

/// Checks the 128-byte header; returns its text. Version 7.3 files (HDF5) and other formats
/// are named as such.
fn check_header(bytes: &[u8]) -> Result<String, String> {
    const HDF5: &[u8] = b"\x89HDF\r\n\x1a\n";
    if bytes.starts_with(HDF5) || bytes.get(512..520) == Some(HDF5) {
        return Err(
            "this is a MAT-file version 7.3 (HDF5), which pamkit does not read: \
             save it in MATLAB with `save(FILE, VARIABLES, '-v7')`"
                .into(),
        );
    }
    if bytes.len() < HEADER_BYTES {
        return Err(format!(
            "{} bytes: shorter than the 128-byte MAT-file header (truncated, or not a MAT-file)",
            bytes.len()
        ));
    }
    let text = String::from_utf8_lossy(&bytes[..116])
        .trim_end_matches(['\0', ' '])
        .to_string();
    let endian = &bytes[126..128];
    let version = match endian {
        b"IM" => u16::from_le_bytes([bytes[124], bytes[125]]),
        b"MI" => u16::from_be_bytes([bytes[124], bytes[125]]),
        _ => {
            return Err(format!(
            "not a MAT-file version 5: no endian indicator (IM/MI) at byte 126 (header text: {:?})",
            text.chars().take(40).collect::<String>()
        ))
        }
    };
    match version {
        0x0100 => Ok(text),
        0x0200 => Err(
            "this is a MAT-file version 7.3 (HDF5), which pamkit does not read: \
             save it in MATLAB with `save(FILE, VARIABLES, '-v7')`"
                .into(),
        ),
        v => Err(format!(
            "unknown MAT-file version 0x{v:04x} (pamkit reads version 5: 0x0100)"
        )),
    }
}

fn read_u32(b: &[u8], at: usize, little: bool) -> Option<u32> {
    let a: [u8; 4] = b.get(at..at + 4)?.try_into().ok()?;
    Some(if little {
        u32::from_le_bytes(a)
    } else {
        u32::from_be_bytes(a)
    })
}

/// Where the variables end: the subsystem offset (MATLAB objects' data) if it is set and
/// inside the file, else the end of the file.
fn data_end(bytes: &[u8], little: bool, notes: &mut Vec<String>) -> usize {
    let raw: [u8; 8] = bytes[116..124].try_into().expect("8 bytes");
    if raw == [0; 8] || raw == [b' '; 8] {
        return bytes.len();
    }
    let offset = if little {
        u64::from_le_bytes(raw)
    } else {
        u64::from_be_bytes(raw)
    };
    if offset >= HEADER_BYTES as u64 && offset <= bytes.len() as u64 {
        offset as usize
    } else {
        notes.push(format!(
            "the header places the MATLAB object data at byte {offset}, but the file has {} bytes: truncated?",
            bytes.len()
        ));
        bytes.len()
    }
}

/// One element per variable between the header and `end`: its byte offset and its inflated
/// `miMATRIX` bytes (tag included), or a message saying why it cannot be read.
fn walk(
    bytes: &[u8],
    little: bool,
    end: usize,
    notes: &mut Vec<String>,
) -> Vec<(usize, Result<Vec<u8>, String>)> {
    let mut out = Vec::new();
    let mut at = HEADER_BYTES;
    while at < end {
        let (Some(kind), Some(size)) =
            (read_u32(bytes, at, little), read_u32(bytes, at + 4, little))
        else {
            notes.push(format!(
                "the file is truncated: {} stray bytes at byte {at}, where an element should start",
                end - at
            ));
            break;
        };
        let size = size as usize;
        let body_end = at + 8 + size;
        if body_end > end {
            notes.push(format!(
                "the file is truncated: the element at byte {at} needs {size} bytes, {} are left",
                end - at - 8
            ));
            break;
        }
        let body = &bytes[at + 8..body_end];
        match kind {
            MI_COMPRESSED => out.push((at, inflate(body, at))),
            MI_MATRIX => out.push((at, Ok(bytes[at..body_end].to_vec()))),
            other => notes.push(format!(
                "the element at byte {at} has data type {other}, not a variable: skipped"
            )),
        }
        // Uncompressed elements are padded to 8 bytes; compressed ones are not.
        at = if kind == MI_COMPRESSED {
            body_end
        } else {
            at + 8 + size.div_ceil(8) * 8
        };
    }
    out
}

/// Inflates a compressed element, bounded by [`MAX_INFLATED_BYTES`].
fn inflate(body: &[u8], at: usize) -> Result<Vec<u8>, String> {
    let mut out = Vec::new();
    let mut z = flate2::read::ZlibDecoder::new(body).take(MAX_INFLATED_BYTES + 1);
    z.read_to_end(&mut out)
        .map_err(|e| format!("the compressed element at byte {at} is corrupt ({e}): skipped"))?;
    if out.len() as u64 > MAX_INFLATED_BYTES {
        return Err(format!(
            "the compressed element at byte {at} inflates to more than {MAX_INFLATED_BYTES} bytes: skipped"
        ));
    }
    Ok(out)
}

/// Decodes one variable's element with `matrw`.
fn decode(header: &[u8], element: &[u8], little: bool, offset: usize) -> MatVariable {
    let (name, class) = peek(element, little);
    let mut file = header.to_vec();
    file[116..124].fill(0);
    file.extend_from_slice(element);
    file.resize(file.len().div_ceil(8) * 8, 0);
    // `matrw` may panic on malformed input; a caught panic is an unreadable variable.
    let parsed = std::panic::catch_unwind(|| matrw::load_matfile_from_u8(&file));
    let unreadable = |class: String, note: String| MatVariable {
        name: name.clone(),
        class,
        dims: Vec::new(),
        value: None,
        note: Some(note),
    };
    let mut mat = match parsed {
        Ok(Ok(m)) => m,
        Ok(Err(e)) => {
            return unreadable(class, format!("the reader failed at byte {offset}: {e}"));
        }
        Err(_) => return unreadable(class, format!("malformed element at byte {offset}")),
    };
    let Some(var) = mat.take(&name) else {
        return unreadable(
            class,
            format!("no variable in the element at byte {offset}"),
        );
    };
    let mut v = crate::table::mat_value::convert(&name, &class, var);
    if v.name.is_empty() {
        v.name = name;
    }
    v
}
