//! The header of a PLY file: its format, its elements and their typed properties, as
//! Mitsuba reads them (the standard type names, the sized ones `int8` … `float64`, and
//! `long`, `ulong`, `half`); `comment` and `obj_info` lines are skipped.

use super::MAX_PLY_HEADER_BYTES;
use crate::error::Error;

/// One scalar type of the format.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Scalar {
    I8,
    U8,
    I16,
    U16,
    I32,
    U32,
    I64,
    U64,
    F16,
    F32,
    F64,
}

impl Scalar {
    pub fn parse(s: &str) -> Option<Scalar> {
        use Scalar::*;
        Some(match s {
            "char" | "int8" => I8,
            "uchar" | "uint8" => U8,
            "short" | "int16" => I16,
            "ushort" | "uint16" => U16,
            "int" | "int32" => I32,
            "uint" | "uint32" => U32,
            "long" | "int64" => I64,
            "ulong" | "uint64" => U64,
            "half" | "float16" => F16,
            "float" | "float32" => F32,
            "double" | "float64" => F64,
            _ => return None,
        })
    }

    pub fn size(self) -> usize {
        use Scalar::*;
        match self {
            I8 | U8 => 1,
            I16 | U16 | F16 => 2,
            I32 | U32 | F32 => 4,
            I64 | U64 | F64 => 8,
        }
    }

    pub fn is_int(self) -> bool {
        !matches!(self, Scalar::F16 | Scalar::F32 | Scalar::F64)
    }

    /// The range of an integer type.
    pub fn range(self) -> (i128, i128) {
        use Scalar::*;
        match self {
            I8 => (i8::MIN as i128, i8::MAX as i128),
            U8 => (0, u8::MAX as i128),
            I16 => (i16::MIN as i128, i16::MAX as i128),
            U16 => (0, u16::MAX as i128),
            I32 => (i32::MIN as i128, i32::MAX as i128),
            U32 => (0, u32::MAX as i128),
            I64 => (i64::MIN as i128, i64::MAX as i128),
            _ => (0, u64::MAX as i128),
        }
    }
}

/// One property of an element.
#[derive(Clone, Debug)]
pub struct Property {
    pub name: String,
    pub ty: Scalar,
    /// The type of the count of a list property.
    pub list: Option<Scalar>,
}

#[derive(Clone, Debug)]
pub struct Element {
    pub name: String,
    pub count: u64,
    pub props: Vec<Property>,
    pub line: usize,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Format {
    Ascii,
    Little,
    Big,
}

pub struct Header {
    pub format: Format,
    pub elements: Vec<Element>,
    /// Bytes of the header, its last line break included, and its lines.
    pub len: usize,
    pub lines: usize,
}

pub fn header(data: &[u8], shown: &str) -> Result<Header, Error> {
    let err = |line: usize, reason: String| Error::scene(shown, line, "ply header", reason);
    let mut format = None;
    let mut elements: Vec<Element> = Vec::new();
    let mut pos = 0;
    let mut line = 0;
    loop {
        let Some(end) = data[pos..].iter().position(|&b| b == b'\n').map(|e| pos + e) else {
            return Err(err(line + 1, "the header ends before `end_header`".into()));
        };
        line += 1;
        if end >= MAX_PLY_HEADER_BYTES {
            return Err(err(line, format!("a header longer than {MAX_PLY_HEADER_BYTES} bytes")));
        }
        let Ok(text) = std::str::from_utf8(&data[pos..end]) else { return Err(err(line, "not valid UTF-8 text".into())) };
        pos = end + 1;
        let words: Vec<&str> = text.split_ascii_whitespace().collect();
        if line == 1 {
            if words != ["ply"] {
                return Err(err(1, "not a PLY file: the first line is not `ply`".into()));
            }
            continue;
        }
        match words.as_slice() {
            [] => {}
            ["comment" | "obj_info", ..] => {}
            ["format", f, "1.0"] if format.is_none() => {
                format = Some(match *f {
                    "ascii" => Format::Ascii,
                    "binary_little_endian" => Format::Little,
                    "binary_big_endian" => Format::Big,
                    _ => return Err(err(line, format!("unknown format `{f}`; allowed: ascii, binary_little_endian, binary_big_endian"))),
                })
            }
            ["format", ..] => return Err(err(line, "expected one `format ascii|binary_little_endian|binary_big_endian 1.0`".into())),
            ["element", name, count] => {
                let Ok(count) = count.parse::<u64>() else { return Err(err(line, format!("`{count}` is not an element count"))) };
                elements.push(Element { name: name.to_string(), count, props: Vec::new(), line });
            }
            ["property", rest @ ..] => {
                let Some(el) = elements.last_mut() else { return Err(err(line, "a property before any `element`".into())) };
                let ty = |s: &str| Scalar::parse(s).ok_or_else(|| err(line, format!("unknown type `{s}`")));
                let p = match rest {
                    ["list", count, item, name] => {
                        let count = ty(count)?;
                        if !count.is_int() {
                            return Err(err(line, format!("the count of list `{name}` must have an integer type")));
                        }
                        Property { name: name.to_string(), ty: ty(item)?, list: Some(count) }
                    }
                    [t, name] => Property { name: name.to_string(), ty: ty(t)?, list: None },
                    _ => return Err(err(line, "expected `property TYPE NAME` or `property list COUNT_TYPE TYPE NAME`".into())),
                };
                if el.props.iter().any(|q| q.name == p.name) {
                    return Err(err(line, format!("element `{}` has two properties `{}`", el.name, p.name)));
                }
                el.props.push(p);
            }
            ["end_header"] => break,
            [w, ..] => return Err(err(line, format!("unknown header line `{w}`"))),
        }
    }
    let Some(format) = format else { return Err(err(line, "no `format` line".into())) };
    Ok(Header { format, elements, len: pos, lines: line })
}
