//! From a `matrw` variable to the values pamkit reads as a log (a real numeric matrix, or a
//! struct of numeric vectors), with a note for everything else.

use crate::table::mat::{MatValue, MatVariable};
use matrw::{MatVariable as M, MatlabType as T};

/// The MATLAB class of a numeric type, and its values as f64 (`None` for text).
fn numeric(t: &T) -> (&'static str, Option<Vec<f64>>) {
    fn f<X: Copy + Into<f64>>(v: &[X]) -> Option<Vec<f64>> {
        Some(v.iter().map(|&x| x.into()).collect())
    }
    match t {
        T::F64(v) => ("double", Some(v.clone())),
        T::F32(v) => ("single", f(v)),
        T::I8(v) => ("int8", f(v)),
        T::U8(v) => ("uint8", f(v)),
        T::I16(v) => ("int16", f(v)),
        T::U16(v) => ("uint16", f(v)),
        T::I32(v) => ("int32", f(v)),
        T::U32(v) => ("uint32", f(v)),
        // 64-bit integers: exact up to 2^53, the rig logs' counters are far below.
        T::I64(v) => ("int64", Some(v.iter().map(|&x| x as f64).collect())),
        T::U64(v) => ("uint64", Some(v.iter().map(|&x| x as f64).collect())),
        T::BOOL(v) => (
            "logical",
            Some(v.iter().map(|&b| f64::from(u8::from(b))).collect()),
        ),
        T::UTF8(_) | T::UTF16(_) => ("char", None),
    }
}

/// Converts a decoded variable; `class` is the class read from the element's flags.
pub(crate) fn convert(name: &str, class: &str, var: M) -> MatVariable {
    let mut out = MatVariable {
        name: name.to_string(),
        class: class.to_string(),
        dims: Vec::new(),
        value: None,
        note: None,
    };
    match var {
        M::NumericArray(a) => {
            let (cls, values) = numeric(a.numeric_type());
            out.class = cls.into();
            out.dims.clone_from(&a.dim);
            out.note = if a.is_complex() {
                Some("complex values: not a log".into())
            } else if a.dim.len() != 2 {
                Some(format!(
                    "{}-dimensional: a log is a 2-D matrix",
                    a.dim.len()
                ))
            } else if values.is_none() {
                Some("text, not numbers".into())
            } else {
                None
            };
            if let (None, Some(data)) = (&out.note, values) {
                out.value = (data.len() == a.dim[0] * a.dim[1]).then_some(MatValue::Matrix {
                    rows: a.dim[0],
                    cols: a.dim[1],
                    data,
                });
                if out.value.is_none() {
                    out.note = Some("its data do not fill its dimensions".into());
                }
            }
        }
        M::Structure(s) => {
            out.class = "struct".into();
            out.dims = vec![1, 1];
            match struct_columns(s) {
                Ok(cols) => out.value = Some(MatValue::Columns(cols)),
                Err(m) => out.note = Some(m),
            }
        }
        M::StructureArray(a) => {
            out.class = "struct".into();
            out.dims.clone_from(&a.dim);
            out.note = Some("a struct array: a log is one struct of column vectors".into());
        }
        M::CellArray(a) => {
            out.class = "cell".into();
            out.dims.clone_from(&a.dim);
            out.note = Some("a cell array: not a log".into());
        }
        M::SparseArray(a) => {
            out.class = "sparse".into();
            out.dims.clone_from(&a.dim);
            out.note = Some("a sparse matrix: not a log (use full() in MATLAB)".into());
        }
        M::Null => out.note = Some("empty".into()),
        M::Compressed(_) | M::Unsupported => {
            out.note = Some(if class == "MATLAB object" || class == "function handle" {
                format!("a {class}: not readable outside MATLAB, skipped")
            } else {
                format!(
                    "MATLAB object of class `{class}`, not readable outside MATLAB: skipped \
                     (`table2struct(T, 'ToScalar', true)` makes a readable struct)"
                )
            })
        }
    }
    out
}

/// The fields of a scalar struct as named columns: each a real numeric vector, all of one
/// length.
fn struct_columns(s: matrw::Structure) -> Result<Vec<(String, Vec<f64>)>, String> {
    let mut cols: Vec<(String, Vec<f64>)> = Vec::new();
    for (field, v) in s.value {
        let M::NumericArray(a) = v else {
            return Err(format!("field `{field}` is not a numeric vector"));
        };
        let (_, values) = numeric(a.numeric_type());
        let is_vector = a.dim.len() == 2 && a.dim.iter().filter(|&&d| d != 1).count() <= 1;
        match values {
            Some(values) if is_vector && !a.is_complex() => {
                if let Some((first, c)) = cols.first().map(|(n, c)| (n, c.len())) {
                    if c != values.len() {
                        return Err(format!(
                            "field `{field}` has {} values, field `{first}` has {c}",
                            values.len()
                        ));
                    }
                }
                cols.push((field, values));
            }
            _ => return Err(format!("field `{field}` is not a real numeric vector")),
        }
    }
    if cols.is_empty() {
        return Err("a struct without fields".into());
    }
    Ok(cols)
}
