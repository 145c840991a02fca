//! The PLY reader: ASCII, binary little endian and binary big endian.
//!
//! # Why not `ply-rs-bw`
//! `ply-rs-bw` 4 parses PLY correctly and caps its pre-allocation at 65 536 rows, but it does
//! not meet the input contract of this crate, so this module has its own header parser and
//! body reader (about 300 lines):
//! - it reads header and ASCII lines with `BufRead::read_line`, which holds a line of any
//!   length in memory: a 300 MB line without `\n` is read whole before it is refused;
//! - it stores every element (faces included) as a `LinkedHashMap` of named properties per
//!   row by default, hundreds of bytes a vertex, where we keep 3–6 `f64`s and only *check*
//!   the other elements;
//! - it cannot compare the header counts with the size of the file before reading;
//! - its messages span several lines and carry no file name.
//!
//! # What is read
//! The element `vertex` with scalar properties `x`, `y`, optionally `z`, optionally all of
//! `nx ny nz` (any scalar type, converted to `f64`). Other properties, list properties and
//! other elements, before or after it, are read and checked against the header (so a
//! short or over-long body is detected) but not kept. The dimension is 3 when a `z`
//! property exists, 2 otherwise.
//!
//! # Resource guards
//! Nothing is allocated from a header count alone: the vertex buffer grows as rows are read
//! (at most 2²⁰ rows are reserved up front). A vertex count above
//! [`ReadOptions::max_points`] is refused at once. When the size of the input is known (a
//! regular file), the header counts are checked against it before the body is touched: each
//! binary row takes at least its fixed size, each ASCII row at least two bytes.

use std::io::{self, BufRead, Read};

use super::error::{shorten, ReadError, ReadErrorKind};
use super::lines::{read_line_bounded, LineRead};
use super::{PointTable, ReadOptions};
use crate::point::Real;

/// A PLY scalar type.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Scalar {
    I8,
    U8,
    I16,
    U16,
    I32,
    U32,
    F32,
    F64,
}

impl Scalar {
    fn parse(name: &str) -> Option<Scalar> {
        Some(match name {
            "char" | "int8" => Scalar::I8,
            "uchar" | "uint8" => Scalar::U8,
            "short" | "int16" => Scalar::I16,
            "ushort" | "uint16" => Scalar::U16,
            "int" | "int32" => Scalar::I32,
            "uint" | "uint32" => Scalar::U32,
            "float" | "float32" => Scalar::F32,
            "double" | "float64" => Scalar::F64,
            _ => return None,
        })
    }

    fn size(self) -> usize {
        match self {
            Scalar::I8 | Scalar::U8 => 1,
            Scalar::I16 | Scalar::U16 => 2,
            Scalar::I32 | Scalar::U32 | Scalar::F32 => 4,
            Scalar::F64 => 8,
        }
    }

    fn is_integer(self) -> bool {
        !matches!(self, Scalar::F32 | Scalar::F64)
    }

    /// Decodes the first `self.size()` bytes of `b`.
    fn decode(self, b: &[u8; 8], big_endian: bool) -> Real {
        macro_rules! num {
            ($t:ty, $n:literal) => {{
                let mut a = [0u8; $n];
                a.copy_from_slice(&b[..$n]);
                if big_endian {
                    <$t>::from_be_bytes(a) as Real
                } else {
                    <$t>::from_le_bytes(a) as Real
                }
            }};
        }
        match self {
            Scalar::I8 => b[0] as i8 as Real,
            Scalar::U8 => b[0] as Real,
            Scalar::I16 => num!(i16, 2),
            Scalar::U16 => num!(u16, 2),
            Scalar::I32 => num!(i32, 4),
            Scalar::U32 => num!(u32, 4),
            Scalar::F32 => num!(f32, 4),
            Scalar::F64 => num!(f64, 8),
        }
    }
}

/// A property: a scalar, or a list with a count type and an item type.
#[derive(Debug, Clone, Copy)]
enum Kind {
    Scalar(Scalar),
    List { count: Scalar, item: Scalar },
}

#[derive(Debug)]
struct Property {
    name: String,
    kind: Kind,
}

#[derive(Debug)]
struct Element {
    name: String,
    count: u64,
    properties: Vec<Property>,
    /// The header line that declares it.
    line: usize,
}

impl Element {
    /// The fewest bytes a row can take.
    fn min_row_bytes(&self, encoding: Encoding) -> u64 {
        match encoding {
            _ if self.properties.is_empty() => 0,
            Encoding::Ascii => 2,
            Encoding::Binary { .. } => self
                .properties
                .iter()
                .map(|p| match p.kind {
                    Kind::Scalar(s) => s.size() as u64,
                    Kind::List { count, .. } => count.size() as u64,
                })
                .sum(),
        }
    }
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Encoding {
    Ascii,
    Binary { big_endian: bool },
}

#[derive(Debug)]
struct Header {
    encoding: Encoding,
    elements: Vec<Element>,
    /// Bytes of the header, `end_header\n` included.
    bytes: u64,
    /// Lines of the header.
    lines: usize,
}

/// Names of the vertex properties we keep, in slot order.
const SLOTS: [&str; 6] = ["x", "y", "z", "nx", "ny", "nz"];

fn header_error(source_name: &str, line: usize, message: impl Into<String>) -> ReadError {
    let message = message.into();
    ReadError::at(source_name, line, ReadErrorKind::PlyHeader { message })
}

/// Line `line` is longer than `options.max_line_bytes`.
fn line_too_long(source_name: &str, line: usize, options: &ReadOptions) -> ReadError {
    let limit = options.max_line_bytes;
    ReadError::at(
        source_name,
        line,
        ReadErrorKind::LineTooLong { line, limit },
    )
}

fn parse_header<R: BufRead>(
    reader: &mut R,
    source_name: &str,
    options: &ReadOptions,
) -> Result<Header, ReadError> {
    let mut buf = Vec::new();
    let mut line = 0usize;
    let mut bytes = 0u64;
    let mut encoding = None;
    let mut elements: Vec<Element> = Vec::new();
    loop {
        line += 1;
        let status = read_line_bounded(reader, &mut buf, options.max_line_bytes)
            .map_err(|e| ReadError::at(source_name, line, ReadErrorKind::Io(e)))?;
        match status {
            LineRead::Eof if line == 1 => {
                return Err(ReadError::at(source_name, 1, ReadErrorKind::NotPly))
            }
            LineRead::Eof => {
                return Err(header_error(source_name, line - 1, "no end_header line"));
            }
            LineRead::TooLong => return Err(line_too_long(source_name, line, options)),
            LineRead::Line { consumed } => bytes += consumed as u64,
        }
        let Ok(text) = std::str::from_utf8(&buf) else {
            if line == 1 {
                return Err(ReadError::at(source_name, 1, ReadErrorKind::NotPly));
            }
            return Err(header_error(source_name, line, "the line is not text"));
        };
        if line == 1 {
            if text.trim_end() != "ply" {
                return Err(ReadError::at(source_name, 1, ReadErrorKind::NotPly));
            }
            continue;
        }
        let mut words = text.split_ascii_whitespace();
        let Some(keyword) = words.next() else {
            continue;
        };
        let words: Vec<&str> = words.collect();
        match keyword {
            "comment" | "obj_info" => {}
            "format" => {
                if encoding.is_some() {
                    return Err(header_error(source_name, line, "a second format line"));
                }
                encoding = Some(match words.as_slice() {
                    ["ascii", "1.0" | "1"] => Encoding::Ascii,
                    ["binary_little_endian", "1.0" | "1"] => Encoding::Binary { big_endian: false },
                    ["binary_big_endian", "1.0" | "1"] => Encoding::Binary { big_endian: true },
                    _ => {
                        return Err(header_error(
                            source_name,
                            line,
                            format!(
                                "expected \"format ascii|binary_little_endian|\
                                 binary_big_endian 1.0\", found \"{}\"",
                                shorten(text.trim())
                            ),
                        ))
                    }
                });
            }
            "element" => {
                let [name, count] = words.as_slice() else {
                    return Err(header_error(
                        source_name,
                        line,
                        "expected \"element NAME COUNT\"",
                    ));
                };
                let Ok(count) = count.parse::<u64>() else {
                    return Err(header_error(
                        source_name,
                        line,
                        format!(
                            "element count \"{}\" is not a non-negative integer",
                            shorten(count)
                        ),
                    ));
                };
                elements.push(Element {
                    name: (*name).to_owned(),
                    count,
                    properties: Vec::new(),
                    line,
                });
            }
            "property" => {
                let Some(element) = elements.last_mut() else {
                    return Err(header_error(
                        source_name,
                        line,
                        "property before any element",
                    ));
                };
                let scalar = |name: &str| {
                    Scalar::parse(name).ok_or_else(|| {
                        header_error(
                            source_name,
                            line,
                            format!("unknown property type \"{}\"", shorten(name)),
                        )
                    })
                };
                let (kind, name) = match words.as_slice() {
                    ["list", count, item, name] => {
                        let count = scalar(count)?;
                        if !count.is_integer() {
                            return Err(header_error(
                                source_name,
                                line,
                                "a list count type must be an integer type",
                            ));
                        }
                        (
                            Kind::List {
                                count,
                                item: scalar(item)?,
                            },
                            name,
                        )
                    }
                    [ty, name] if *ty != "list" => (Kind::Scalar(scalar(ty)?), name),
                    _ => {
                        return Err(header_error(
                            source_name,
                            line,
                            "expected \"property TYPE NAME\" or \
                             \"property list COUNT_TYPE ITEM_TYPE NAME\"",
                        ))
                    }
                };
                element.properties.push(Property {
                    name: (*name).to_owned(),
                    kind,
                });
            }
            "end_header" => {
                let Some(encoding) = encoding else {
                    return Err(header_error(source_name, line, "no format line"));
                };
                return Ok(Header {
                    encoding,
                    elements,
                    bytes,
                    lines: line,
                });
            }
            other => {
                return Err(header_error(
                    source_name,
                    line,
                    format!("unknown keyword \"{}\"", shorten(other)),
                ))
            }
        }
    }
}

/// Why a body row could not be read.
enum RowError {
    /// The input ended inside the row.
    Eof,
    Io(io::Error),
    /// The row does not match the header.
    Bad(String),
}

impl From<io::Error> for RowError {
    fn from(e: io::Error) -> Self {
        if e.kind() == io::ErrorKind::UnexpectedEof {
            RowError::Eof
        } else {
            RowError::Io(e)
        }
    }
}

/// Reads one binary row, storing kept scalars into `values` by `slots`.
fn read_binary_row<R: BufRead>(
    reader: &mut R,
    element: &Element,
    slots: &[Option<usize>],
    big_endian: bool,
    values: &mut [Real; 6],
) -> Result<(), RowError> {
    let mut b = [0u8; 8];
    for (k, property) in element.properties.iter().enumerate() {
        match property.kind {
            Kind::Scalar(s) => {
                reader.read_exact(&mut b[..s.size()])?;
                if let Some(Some(slot)) = slots.get(k) {
                    values[*slot] = s.decode(&b, big_endian);
                }
            }
            Kind::List { count, item } => {
                reader.read_exact(&mut b[..count.size()])?;
                let n = count.decode(&b, big_endian);
                if n < 0.0 {
                    return Err(RowError::Bad(format!(
                        "list \"{}\" has a negative length {n}",
                        property.name
                    )));
                }
                // n is an integer below 2^32; the product fits in u64.
                let skip = n as u64 * item.size() as u64;
                let skipped = io::copy(&mut reader.by_ref().take(skip), &mut io::sink())?;
                if skipped < skip {
                    return Err(RowError::Eof);
                }
            }
        }
    }
    Ok(())
}

/// Checks one ASCII row against `element`, storing kept scalars into `values` by `slots`.
/// The next token of an ASCII row, as a number.
fn next_number(
    tokens: &mut std::str::SplitAsciiWhitespace<'_>,
    name: &str,
) -> Result<Real, String> {
    let token = tokens
        .next()
        .ok_or_else(|| format!("too few values: nothing for property \"{name}\""))?;
    token.parse::<Real>().map_err(|_| {
        format!(
            "property \"{name}\": \"{}\" is not a number",
            shorten(token)
        )
    })
}

fn parse_ascii_row(
    text: &str,
    element: &Element,
    slots: &[Option<usize>],
    values: &mut [Real; 6],
) -> Result<(), String> {
    let mut tokens = text.split_ascii_whitespace();
    for (k, property) in element.properties.iter().enumerate() {
        match property.kind {
            Kind::Scalar(_) => {
                let v = next_number(&mut tokens, &property.name)?;
                if let Some(Some(slot)) = slots.get(k) {
                    values[*slot] = v;
                }
            }
            Kind::List { .. } => {
                let n = next_number(&mut tokens, &property.name)?;
                if n < 0.0 || n.fract() != 0.0 {
                    return Err(format!(
                        "list \"{}\" has an invalid length {n}",
                        property.name
                    ));
                }
                // Each item needs a token of this bounded line, so the loop is short.
                for _ in 0..n as u64 {
                    next_number(&mut tokens, &property.name)?;
                }
            }
        }
    }
    if tokens.next().is_some() {
        return Err(format!(
            "more values than the {} properties the header declares",
            element.properties.len()
        ));
    }
    Ok(())
}

/// Reads a PLY table. `size` is the total input size in bytes, when known.
pub(crate) fn read_ply<R: BufRead>(
    mut reader: R,
    source_name: &str,
    options: &ReadOptions,
    size: Option<u64>,
) -> Result<PointTable, ReadError> {
    let header = parse_header(&mut reader, source_name, options)?;
    let Some(vertex_index) = header.elements.iter().position(|e| e.name == "vertex") else {
        return Err(ReadError::new(source_name, ReadErrorKind::NoVertexElement));
    };
    let vertex = &header.elements[vertex_index];
    let vertex_err = |kind| ReadError::at(source_name, vertex.line, kind);

    let mut slots = vec![None; vertex.properties.len()];
    let mut present = [false; 6];
    for (k, property) in vertex.properties.iter().enumerate() {
        if let Kind::Scalar(_) = property.kind {
            if let Some(slot) = SLOTS.iter().position(|&n| n == property.name) {
                if !present[slot] {
                    present[slot] = true;
                    slots[k] = Some(slot);
                }
            }
        }
    }
    for (slot, name) in SLOTS.iter().enumerate().take(2) {
        if !present[slot] {
            return Err(vertex_err(ReadErrorKind::MissingProperty { name }));
        }
    }
    let has_normals = match present[3..] {
        [true, true, true] => true,
        [false, false, false] => false,
        _ => {
            let found: Vec<&str> = (3..6).filter(|&s| present[s]).map(|s| SLOTS[s]).collect();
            let found = found.join(" ");
            return Err(vertex_err(ReadErrorKind::PartialNormals { found }));
        }
    };
    let has_z = present[2];
    let dimension = if has_z { 3 } else { 2 };

    if vertex.count > options.max_points as u64 {
        let limit = options.max_points;
        return Err(vertex_err(ReadErrorKind::TooManyPoints { limit }));
    }
    if vertex.count == 0 {
        return Err(vertex_err(ReadErrorKind::NoPoints));
    }
    if let Some(size) = size {
        let available = size.saturating_sub(header.bytes);
        // An ASCII file may omit the final newline: one byte of slack.
        let slack = u128::from(header.encoding == Encoding::Ascii);
        let mut needed = 0u128;
        for element in &header.elements {
            let row = u128::from(element.min_row_bytes(header.encoding));
            let before = needed;
            needed += row * u128::from(element.count);
            if needed > u128::from(available) + slack {
                let room = (u128::from(available) + slack).saturating_sub(before);
                return Err(ReadError::at(
                    source_name,
                    element.line,
                    ReadErrorKind::CountExceedsFile {
                        element: element.name.clone(),
                        count: element.count,
                        available,
                        max: (room / row.max(1)) as u64,
                    },
                ));
            }
        }
    }

    // The count is at most max_points, so it fits in usize.
    let count = vertex.count as usize;
    let reserve = count.min(1 << 20);
    let mut coords: Vec<Real> = Vec::with_capacity(reserve * dimension);
    let mut normals: Vec<[Real; 3]> = Vec::with_capacity(if has_normals { reserve } else { 0 });
    let mut buf = Vec::new();
    let mut line = header.lines;
    let no_slots: Vec<Option<usize>> = Vec::new();
    for (e, element) in header.elements.iter().enumerate() {
        if element.properties.is_empty() {
            // Rows without properties take no bytes: there is nothing to read.
            continue;
        }
        let is_vertex = e == vertex_index;
        let slots = if is_vertex { &slots } else { &no_slots };
        let bad_row = |line: Option<usize>, row: u64, message: String| ReadError {
            source_name: source_name.to_owned(),
            line,
            kind: ReadErrorKind::PlyBody {
                element: element.name.clone(),
                row,
                message,
            },
        };
        let truncated = |line: Option<usize>, row: u64| ReadError {
            source_name: source_name.to_owned(),
            line,
            kind: ReadErrorKind::TruncatedBody {
                element: element.name.clone(),
                expected: element.count,
                found: row,
            },
        };
        for row in 0..element.count {
            let mut values = [0.0; 6];
            match header.encoding {
                Encoding::Binary { big_endian } => {
                    match read_binary_row(&mut reader, element, slots, big_endian, &mut values) {
                        Ok(()) => {}
                        Err(RowError::Eof) => return Err(truncated(None, row)),
                        Err(RowError::Io(e)) => {
                            return Err(ReadError::new(source_name, ReadErrorKind::Io(e)))
                        }
                        Err(RowError::Bad(message)) => return Err(bad_row(None, row, message)),
                    }
                }
                Encoding::Ascii => loop {
                    line += 1;
                    let status =
                        read_line_bounded(&mut reader, &mut buf, options.max_line_bytes)
                            .map_err(|e| ReadError::at(source_name, line, ReadErrorKind::Io(e)))?;
                    match status {
                        LineRead::Eof => return Err(truncated(Some(line - 1), row)),
                        LineRead::TooLong => return Err(line_too_long(source_name, line, options)),
                        LineRead::Line { .. } => {}
                    }
                    let Ok(text) = std::str::from_utf8(&buf) else {
                        let message = "the line is not text".to_owned();
                        return Err(bad_row(Some(line), row, message));
                    };
                    if text.trim_ascii().is_empty() {
                        continue;
                    }
                    parse_ascii_row(text, element, slots, &mut values)
                        .map_err(|message| bad_row(Some(line), row, message))?;
                    break;
                },
            }
            if is_vertex {
                for (slot, &value) in values.iter().enumerate() {
                    if present[slot] && !value.is_finite() {
                        let at = match header.encoding {
                            Encoding::Ascii => Some(line),
                            Encoding::Binary { .. } => None,
                        };
                        return Err(ReadError {
                            source_name: source_name.to_owned(),
                            line: at,
                            kind: ReadErrorKind::PlyNonFinite {
                                row,
                                property: SLOTS[slot],
                                value,
                            },
                        });
                    }
                }
                coords.extend_from_slice(&values[..dimension]);
                if has_normals {
                    normals.push([values[3], values[4], values[5]]);
                }
            }
        }
    }
    check_no_trailing_data(
        &mut reader,
        header.encoding,
        &mut buf,
        line,
        source_name,
        options,
    )?;
    Ok(PointTable {
        dimension,
        coords,
        normals: has_normals.then_some(normals),
        source_name: source_name.to_owned(),
        header: None,
    })
}

/// Refuses anything but whitespace after the last element: the header counts were too small.
fn check_no_trailing_data<R: BufRead>(
    reader: &mut R,
    encoding: Encoding,
    buf: &mut Vec<u8>,
    mut line: usize,
    source_name: &str,
    options: &ReadOptions,
) -> Result<(), ReadError> {
    let trailing = |line| match encoding {
        Encoding::Ascii => ReadError::at(source_name, line, ReadErrorKind::TrailingData),
        Encoding::Binary { .. } => ReadError::new(source_name, ReadErrorKind::TrailingData),
    };
    loop {
        line += 1;
        let status = read_line_bounded(reader, buf, options.max_line_bytes)
            .map_err(|e| ReadError::new(source_name, ReadErrorKind::Io(e)))?;
        match status {
            LineRead::Eof => return Ok(()),
            LineRead::TooLong => return Err(trailing(line)),
            LineRead::Line { .. } if buf.iter().all(u8::is_ascii_whitespace) => {}
            LineRead::Line { .. } => return Err(trailing(line)),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::io::Cursor;

    fn read(bytes: &[u8], size: Option<u64>) -> Result<PointTable, ReadError> {
        read_ply(Cursor::new(bytes), "c.ply", &ReadOptions::default(), size)
    }

    /// The message refusing the PLY text `text`, read with no known size.
    fn refusal(text: &str) -> String {
        read(text.as_bytes(), None).unwrap_err().to_string()
    }

    /// A binary PLY file: `header` (without `ply`/`format`/`end_header`) and the body.
    fn binary(big_endian: bool, header: &str, body: &[u8]) -> Vec<u8> {
        let format = if big_endian {
            "binary_big_endian"
        } else {
            "binary_little_endian"
        };
        let mut out = format!("ply\nformat {format} 1.0\n{header}end_header\n").into_bytes();
        out.extend_from_slice(body);
        out
    }

    /// Encodes `values` as `f32` (`double == false`) or `f64`, in the given byte order.
    fn floats(values: &[f64], double: bool, big_endian: bool) -> Vec<u8> {
        let mut out = Vec::new();
        for &v in values {
            match (double, big_endian) {
                (false, false) => out.extend((v as f32).to_le_bytes()),
                (false, true) => out.extend((v as f32).to_be_bytes()),
                (true, false) => out.extend(v.to_le_bytes()),
                (true, true) => out.extend(v.to_be_bytes()),
            }
        }
        out
    }

    const ASCII_CUBE_CORNER: &str = "ply\r\nformat ascii 1.0\r\ncomment made by hand\r\n\
        element vertex 3\r\nproperty float x\r\nproperty float y\r\nproperty float z\r\n\
        property uchar red\r\nelement face 1\r\nproperty list uchar int vertex_indices\r\n\
        end_header\r\n0 0 0 255\r\n1 0.5 0 0\r\n0 1 2.5 9\r\n3 0 1 2\r\n";

    #[test]
    fn ascii_with_face_element_and_crlf() {
        let t = read(ASCII_CUBE_CORNER.as_bytes(), None).unwrap();
        assert_eq!(t.dimension, 3);
        assert_eq!(t.coords, [0.0, 0.0, 0.0, 1.0, 0.5, 0.0, 0.0, 1.0, 2.5]);
        assert!(t.normals.is_none() && t.header.is_none());
        let size = ASCII_CUBE_CORNER.len() as u64;
        assert_eq!(read(ASCII_CUBE_CORNER.as_bytes(), Some(size)).unwrap(), t);
    }

    #[test]
    fn ascii_2d_with_normals() {
        let text = "ply\nformat ascii 1.0\nelement vertex 2\nproperty double nx\n\
            property double x\nproperty double ny\nproperty double y\nproperty double nz\n\
            end_header\n1 10 0 20 0\n0 11 1 21 0\n";
        let t = read(text.as_bytes(), Some(text.len() as u64)).unwrap();
        assert_eq!(t.dimension, 2);
        assert_eq!(t.coords, [10.0, 20.0, 11.0, 21.0]);
        assert_eq!(t.normals.unwrap(), [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0]]);
    }

    #[test]
    fn binary_little_endian_float_with_normals_and_faces() {
        let header = "element vertex 2\nproperty float x\nproperty float y\nproperty float z\n\
            property float nx\nproperty float ny\nproperty float nz\n\
            element face 1\nproperty list uchar uint vertex_indices\n";
        let mut body = floats(
            &[1.0, 2.0, 3.0, 0.0, 0.0, 1.0, 4.0, 5.0, 6.5, 1.0, 0.0, 0.0],
            false,
            false,
        );
        body.push(3);
        for i in [0u32, 1, 1] {
            body.extend(i.to_le_bytes());
        }
        let bytes = binary(false, header, &body);
        let t = read(&bytes, Some(bytes.len() as u64)).unwrap();
        assert_eq!(t.dimension, 3);
        assert_eq!(t.coords, [1.0, 2.0, 3.0, 4.0, 5.0, 6.5]);
        assert_eq!(t.normals.unwrap(), [[0.0, 0.0, 1.0], [1.0, 0.0, 0.0]]);
    }

    #[test]
    fn binary_big_endian_double_without_normals() {
        let header = "element vertex 2\nproperty double x\nproperty double y\nproperty double z\n";
        let body = floats(&[1.25, -2.0, 3.0, 4.0, 5.0, 1e-300], true, true);
        let t = read(&binary(true, header, &body), None).unwrap();
        assert_eq!(t.coords, [1.25, -2.0, 3.0, 4.0, 5.0, 1e-300]);
        assert!(t.normals.is_none());
    }

    #[test]
    fn binary_big_endian_float_2d() {
        let header = "element vertex 2\nproperty float x\nproperty float y\n";
        let body = floats(&[1.5, 2.0, -3.0, 4.0], false, true);
        let t = read(&binary(true, header, &body), None).unwrap();
        assert_eq!(t.dimension, 2);
        assert_eq!(t.coords, [1.5, 2.0, -3.0, 4.0]);
    }

    #[test]
    fn binary_little_endian_double_with_normals() {
        let header = "element vertex 1\nproperty double x\nproperty double y\nproperty double z\n\
            property double nx\nproperty double ny\nproperty double nz\n";
        let body = floats(&[1.0, 2.0, 3.0, 0.6, 0.8, 0.0], true, false);
        let t = read(&binary(false, header, &body), None).unwrap();
        assert_eq!(t.coords, [1.0, 2.0, 3.0]);
        assert_eq!(t.normals.unwrap(), [[0.6, 0.8, 0.0]]);
    }

    #[test]
    fn binary_integer_types_and_ignored_properties() {
        let header = "element vertex 2\nproperty short x\nproperty uchar y\nproperty int8 z\n\
            property uint16 ignored\nproperty list uchar float extra\n";
        let mut body = Vec::new();
        for (x, y, z) in [(-300i16, 200u8, -5i8), (7, 0, 127)] {
            body.extend(x.to_le_bytes());
            body.push(y);
            body.push(z as u8);
            body.extend(9u16.to_le_bytes());
            body.push(1);
            body.extend(1f32.to_le_bytes());
        }
        let t = read(&binary(false, header, &body), None).unwrap();
        assert_eq!(t.coords, [-300.0, 200.0, -5.0, 7.0, 0.0, 127.0]);
    }

    #[test]
    fn truncated_binary_names_expected_and_found() {
        let header = "element vertex 3\nproperty float x\nproperty float y\n";
        let body = floats(&[1.0, 2.0, 3.0, 4.0, 5.0], false, false);
        let e = read(&binary(false, header, &body), None).unwrap_err();
        assert_eq!(
            e.to_string(),
            "c.ply: the PLY body ends after 2 of the 3 \"vertex\" rows the header declares"
        );
    }

    #[test]
    fn truncated_face_element_after_vertices() {
        let header = "element vertex 1\nproperty float x\nproperty float y\n\
            element face 2\nproperty list uchar int vertex_indices\n";
        let mut body = floats(&[1.0, 2.0], false, false);
        body.push(200); // a list of 200 ints that is not there
        let e = read(&binary(false, header, &body), None).unwrap_err();
        assert!(
            e.to_string()
                .contains("ends after 0 of the 2 \"face\" rows"),
            "{e}"
        );
    }

    #[test]
    fn ascii_header_count_larger_than_body() {
        let text = "ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\n\
            property float y\nend_header\n1 2\n3 4\n";
        assert_eq!(
            refusal(text),
            "c.ply:8: the PLY body ends after 2 of the 4 \"vertex\" rows the header declares"
        );
    }

    #[test]
    fn header_count_smaller_than_body_is_trailing_data() {
        let text = "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\n\
            property float y\nend_header\n1 2\n3 4\n\n";
        assert_eq!(
            refusal(text),
            "c.ply:8: data after the last element: the PLY header counts disagree with the body"
        );
        let header = "element vertex 1\nproperty float x\nproperty float y\n";
        let body = floats(&[1.0, 2.0, 3.0, 4.0], false, false);
        let e = read(&binary(false, header, &body), None).unwrap_err();
        assert_eq!(e.line, None);
        assert!(matches!(e.kind, ReadErrorKind::TrailingData));
    }

    #[test]
    fn ascii_garbage_in_body() {
        let text = "ply\nformat ascii 1.0\nelement vertex 2\nproperty float x\n\
            property float y\nend_header\n1 2\n3 oops\n";
        assert_eq!(
            refusal(text),
            "c.ply:8: PLY \"vertex\" row 1: property \"y\": \"oops\" is not a number"
        );
        let text = "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\n\
            property float y\nend_header\n1 2 3\n";
        assert!(refusal(text)
            .starts_with("c.ply:7: PLY \"vertex\" row 0: more values than the 2 properties"));
        let text = "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\n\
            property float y\nend_header\n1\n";
        assert!(refusal(text).contains("too few values"));
    }

    #[test]
    fn absurd_vertex_count_is_refused_before_reading() {
        let header = "element vertex 1000000000000\nproperty float x\nproperty float y\n";
        let bytes = binary(false, header, &floats(&[1.0, 2.0], false, false));
        // Above the point limit, whatever the file size.
        let e = read(&bytes, None).unwrap_err();
        assert_eq!(
            e.to_string(),
            format!(
                "c.ply:3: more than {} points, the most this reader accepts (ReadOptions::max_points; raise it with --max-points on the command line)",
                super::super::DEFAULT_MAX_POINTS
            )
        );
        // Below the limit but more than the file holds.
        let options = ReadOptions::default().with_max_points(usize::MAX);
        let e = read_ply(
            Cursor::new(&bytes),
            "c.ply",
            &options,
            Some(bytes.len() as u64),
        )
        .unwrap_err();
        assert_eq!(
            e.to_string(),
            "c.ply:3: the PLY header declares 1000000000000 \"vertex\" rows, but the 8 bytes \
             left in the file can hold at most 1"
        );
        let text = "ply\nformat ascii 1.0\nelement vertex 50\nproperty float x\n\
            property float y\nend_header\n1 2\n";
        let e = read(text.as_bytes(), Some(text.len() as u64)).unwrap_err();
        assert!(
            matches!(
                e.kind,
                ReadErrorKind::CountExceedsFile {
                    count: 50,
                    max: 2,
                    ..
                }
            ),
            "{e}"
        );
    }

    #[test]
    fn absurd_face_count_is_refused_with_known_size() {
        let header = "element vertex 1\nproperty float x\nproperty float y\n\
            element face 4000000000\nproperty list uchar int vertex_indices\n";
        let bytes = binary(false, header, &floats(&[1.0, 2.0], false, false));
        let e = read(&bytes, Some(bytes.len() as u64)).unwrap_err();
        assert!(
            e.to_string()
                .starts_with("c.ply:6: the PLY header declares 4000000000 \"face\""),
            "{e}"
        );
    }

    #[test]
    fn property_less_element_with_huge_count_is_instant() {
        let text = "ply\nformat ascii 1.0\nelement nothing 18446744073709551615\n\
            element vertex 1\nproperty float x\nproperty float y\nend_header\n1 2\n";
        assert_eq!(
            read(text.as_bytes(), Some(text.len() as u64))
                .unwrap()
                .len(),
            1
        );
    }

    #[test]
    fn missing_x_or_y() {
        let text = "ply\nformat ascii 1.0\nelement vertex 1\nproperty float y\n\
            property float z\nend_header\n1 2\n";
        assert_eq!(
            refusal(text),
            "c.ply:3: the PLY \"vertex\" element has no \"x\" property"
        );
        let text = "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nend_header\n1\n";
        assert!(refusal(text).contains("no \"y\""));
    }

    #[test]
    fn partial_normals() {
        let text = "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\n\
            property float y\nproperty float nx\nproperty float nz\nend_header\n1 2 0 1\n";
        assert_eq!(
            refusal(text),
            "c.ply:3: the PLY \"vertex\" element has nx nz but not all of nx, ny, nz"
        );
    }

    #[test]
    fn no_vertex_element() {
        let text = "ply\nformat ascii 1.0\nelement face 0\nproperty list uchar int i\nend_header\n";
        assert_eq!(
            refusal(text),
            "c.ply: the PLY header declares no \"vertex\" element"
        );
    }

    #[test]
    fn zero_vertices_is_no_points() {
        let text = "ply\nformat ascii 1.0\nelement vertex 0\nproperty float x\n\
            property float y\nend_header\n";
        assert_eq!(refusal(text), "c.ply:3: no points");
    }

    #[test]
    fn non_finite_vertex_values() {
        let header = "element vertex 2\nproperty float x\nproperty float y\n";
        let body = floats(&[1.0, 2.0, 3.0, f64::NAN], false, false);
        let e = read(&binary(false, header, &body), None).unwrap_err();
        assert_eq!(
            e.to_string(),
            "c.ply: PLY vertex 1: non-finite value NaN in property \"y\""
        );
        let text = "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\n\
            property float y\nend_header\ninf 2\n";
        assert!(refusal(text).starts_with("c.ply:7: PLY vertex 0"));
    }

    #[test]
    fn header_errors_name_the_line() {
        let cases: [(&str, &str); 8] = [
            ("", "c.ply:1: not a PLY file: the first line is not \"ply\""),
            ("xyz\n", "c.ply:1: not a PLY file: the first line is not \"ply\""),
            ("ply\nformat ascii 1.0\nelement vertex 1\n", "c.ply:3: invalid PLY header: no end_header line"),
            ("ply\nformat ascii 2.0\n", "c.ply:2: invalid PLY header: expected \"format ascii|binary_little_endian|binary_big_endian 1.0\", found \"format ascii 2.0\""),
            ("ply\nformat ascii 1.0\nproperty float x\n", "c.ply:3: invalid PLY header: property before any element"),
            ("ply\nformat ascii 1.0\nelement vertex -1\n", "c.ply:3: invalid PLY header: element count \"-1\" is not a non-negative integer"),
            ("ply\nformat ascii 1.0\nelement vertex 1\nproperty quad x\n", "c.ply:4: invalid PLY header: unknown property type \"quad\""),
            ("ply\nelement vertex 1\nproperty float x\nend_header\n", "c.ply:4: invalid PLY header: no format line"),
        ];
        for (text, message) in cases {
            assert_eq!(refusal(text), message);
        }
        let e = read(b"ply\nformat ascii 1.0\nbogus line\n", None).unwrap_err();
        assert_eq!(
            e.to_string(),
            "c.ply:3: invalid PLY header: unknown keyword \"bogus\""
        );
        let e = read(
            b"ply\nformat ascii 1.0\nelement v 1\nproperty list float int i\n",
            None,
        )
        .unwrap_err();
        assert!(e.to_string().contains("list count type must be an integer"));
    }

    #[test]
    fn binary_garbage_after_header_never_panics() {
        // Pseudo-random bytes as a body, in every encoding, against a header with lists.
        let header = "element vertex 3\nproperty float x\nproperty double y\n\
            property list int uchar l\nelement face 2\nproperty list char short f\n";
        let mut state = 0x2545_f491_4f6c_dd1du64;
        let mut body = Vec::new();
        for _ in 0..64 {
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            body.push(state as u8);
        }
        for big_endian in [false, true] {
            for len in 0..body.len() {
                let bytes = binary(big_endian, header, &body[..len]);
                let _ = read(&bytes, Some(bytes.len() as u64));
                let _ = read(&bytes, None);
            }
        }
    }
}
