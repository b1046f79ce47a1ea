//! A `miMATRIX` element's first sub-elements, read without decoding the variable: its name
//! and array class for the notes about variables `matrw` cannot decode (MAT-file Format,
//! MathWorks, section 1 and table 1-3).

use super::{read_u32, MI_INT8};

/// The sub-elements of a `miMATRIX` element (type, data), small data format included.
fn subelements(element: &[u8], little: bool) -> Vec<(u32, &[u8])> {
    let mut out = Vec::new();
    let Some(size) = read_u32(element, 4, little) else {
        return out;
    };
    let body = &element[8..(8 + size as usize).min(element.len())];
    let mut at = 0;
    while let Some(word) = read_u32(body, at, little) {
        let (kind, len, start) = if word >> 16 != 0 {
            (word & 0xffff, (word >> 16) as usize, at + 4)
        } else {
            let Some(len) = read_u32(body, at + 4, little) else {
                break;
            };
            (word, len as usize, at + 8)
        };
        let Some(data) = body.get(start..start + len) else {
            break;
        };
        out.push((kind, data));
        at = if word >> 16 != 0 {
            at + 8
        } else {
            start + len.div_ceil(8) * 8
        };
        // The name and what follows it are all that the notes need.
        if out.len() == 5 {
            break;
        }
    }
    out
}

/// Array classes of the array flags (MAT-file Format, table 1-3).
fn class_name(class: u8) -> &'static str {
    match class {
        1 => "cell",
        2 => "struct",
        3 => "object",
        4 => "char",
        5 => "sparse",
        6 => "double",
        7 => "single",
        8 => "int8",
        9 => "uint8",
        10 => "int16",
        11 => "uint16",
        12 => "int32",
        13 => "uint32",
        14 => "int64",
        15 => "uint64",
        16 => "function handle",
        17 => "MATLAB object",
        _ => "unknown class",
    }
}

/// Name and class of an element, read from its first sub-elements (for the notes about
/// variables `matrw` cannot decode). MATLAB objects (class 17) carry the name, the type system
/// (`MCOS`) and the class name (`table`) instead of dimensions and name.
pub(super) fn peek(element: &[u8], little: bool) -> (String, String) {
    let subs = subelements(element, little);
    let text = |i: usize| {
        subs.get(i)
            .filter(|(k, _)| *k == MI_INT8)
            .map(|(_, d)| String::from_utf8_lossy(d).to_string())
    };
    let class = subs
        .first()
        .and_then(|(_, d)| d.first().copied().zip(d.get(3).copied()))
        .map(|(a, b)| if little { a } else { b })
        .unwrap_or(0);
    if class == 17 {
        let name = text(1).unwrap_or_default();
        let class = text(3).unwrap_or_else(|| "MATLAB object".into());
        (name, class)
    } else {
        (text(2).unwrap_or_default(), class_name(class).to_string())
    }
}
