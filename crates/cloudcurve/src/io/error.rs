//! [`ReadError`]: what went wrong, in which file and on which line.

use std::fmt;

use super::KNOWN_EXTENSIONS;

/// An input file could not be read.
///
/// Displays as one line, `NAME:LINE: what` (or `NAME: what` when no line applies, e.g. for a
/// binary PLY body), for example
/// `cloud.xyz:12: expected 2, 3 or 6 numbers per row like the first row (3), found 4`.
///
/// The message of an underlying [`std::io::Error`] is part of that line, so
/// [`source`](std::error::Error::source) returns `None` (a printed error chain does not repeat
/// it); match on [`ReadErrorKind::Open`] or [`ReadErrorKind::Io`] to reach it.
#[derive(Debug)]
#[non_exhaustive]
pub struct ReadError {
    /// The file name as given by the caller, or `<stdin>`.
    pub source_name: String,
    /// 1-based physical line of the problem, when there is one.
    pub line: Option<usize>,
    /// What went wrong.
    pub kind: ReadErrorKind,
}

impl ReadError {
    /// An error in `source_name` without a line number.
    pub(crate) fn new(source_name: &str, kind: ReadErrorKind) -> Self {
        ReadError {
            source_name: source_name.to_owned(),
            line: None,
            kind,
        }
    }

    /// An error in `source_name` on 1-based line `line`.
    pub(crate) fn at(source_name: &str, line: usize, kind: ReadErrorKind) -> Self {
        ReadError {
            source_name: source_name.to_owned(),
            line: Some(line),
            kind,
        }
    }
}

impl fmt::Display for ReadError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self.line {
            Some(line) => write!(f, "{}:{}: {}", self.source_name, line, self.kind),
            None => write!(f, "{}: {}", self.source_name, self.kind),
        }
    }
}

impl std::error::Error for ReadError {}

/// The list of accepted extensions, for messages.
struct Known;

impl fmt::Display for Known {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        for (i, (ext, _)) in KNOWN_EXTENSIONS.iter().enumerate() {
            if i > 0 {
                f.write_str(", ")?;
            }
            write!(f, ".{ext}")?;
        }
        f.write_str(" (or - for standard input)")
    }
}

/// What went wrong while reading a point file (the `kind` of a [`ReadError`]).
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum ReadErrorKind {
    /// The file could not be opened.
    #[error("cannot open: {0}")]
    Open(std::io::Error),
    /// Reading failed part-way.
    #[error("read failed: {0}")]
    Io(std::io::Error),
    /// The path has an extension no reader knows.
    #[error("unknown file extension \".{extension}\": expected one of {}", Known)]
    UnknownExtension {
        /// The extension as written, without the dot.
        extension: String,
    },
    /// The path is a directory.
    #[error("is a directory, not a point file")]
    IsDirectory,
    /// The path has no extension, so the format is unknown.
    #[error("no file extension to tell the format: expected one of {}", Known)]
    NoExtension,
    /// The content is not text: invalid UTF-8 or a NUL byte.
    #[error("not a text point file ({reason})")]
    NotText {
        /// What was found.
        reason: &'static str,
    },
    /// A line is longer than [`ReadOptions::max_line_bytes`](super::ReadOptions::max_line_bytes);
    /// the reader stops before holding it in memory.
    #[error(
        "the line is longer than {limit} bytes, the most a line may hold: this does not look \
         like a point file"
    )]
    LineTooLong {
        /// The 1-based line.
        line: usize,
        /// The limit in bytes.
        limit: usize,
    },
    /// The first row has a column count that is not 2, 3 or 6.
    #[error("expected 2, 3 or 6 numbers per row (x y, x y z, or x y z nx ny nz), found {found}")]
    ColumnCount {
        /// Number of columns found.
        found: usize,
    },
    /// A row has a different column count than the first row.
    #[error("expected 2, 3 or 6 numbers per row like the first row ({expected}), found {found}")]
    InconsistentColumns {
        /// Column count of the first row.
        expected: usize,
        /// Column count of this row.
        found: usize,
    },
    /// A field is not a number.
    #[error("column {column}: \"{token}\" is not a number")]
    NotANumber {
        /// 1-based column.
        column: usize,
        /// The field, cut to about 40 characters.
        token: String,
    },
    /// Two separators (`,` or `;`) with nothing between them, or one at the start of a row.
    #[error("column {column} is empty")]
    EmptyField {
        /// 1-based column.
        column: usize,
    },
    /// A field is NaN or infinite.
    #[error("column {column}: non-finite value \"{token}\"")]
    NonFinite {
        /// 1-based column.
        column: usize,
        /// The field, cut to about 40 characters.
        token: String,
    },
    /// A second line without numbers after the header line.
    #[error(
        "column {column}: \"{token}\" is not a number, and only one header line \
         (line {header_line}) is allowed"
    )]
    SecondHeader {
        /// The line of the first header.
        header_line: usize,
        /// 1-based column of the first non-numeric field.
        column: usize,
        /// The field, cut to about 40 characters.
        token: String,
    },
    /// The file holds no points (empty, only comments, or only a header).
    #[error("no points")]
    NoPoints,
    /// More points than [`ReadOptions::max_points`](super::ReadOptions::max_points).
    #[error(
        "more than {limit} points, the most this reader accepts (ReadOptions::max_points; \
         raise it with --max-points on the command line)"
    )]
    TooManyPoints {
        /// The limit.
        limit: usize,
    },
    /// A `.ply` file whose first line is not `ply`.
    #[error("not a PLY file: the first line is not \"ply\"")]
    NotPly,
    /// A malformed PLY header line.
    #[error("invalid PLY header: {message}")]
    PlyHeader {
        /// What is wrong.
        message: String,
    },
    /// The PLY header declares no `vertex` element.
    #[error("the PLY header declares no \"vertex\" element")]
    NoVertexElement,
    /// The PLY vertex element lacks a required property.
    #[error("the PLY \"vertex\" element has no \"{name}\" property")]
    MissingProperty {
        /// `x` or `y`.
        name: &'static str,
    },
    /// The PLY vertex element has some but not all of `nx`, `ny`, `nz`.
    #[error("the PLY \"vertex\" element has {found} but not all of nx, ny, nz")]
    PartialNormals {
        /// The normal properties present, space separated.
        found: String,
    },
    /// The PLY header declares more rows than the rest of the file can hold.
    #[error(
        "the PLY header declares {count} \"{element}\" rows, but the {available} bytes left \
         in the file can hold at most {max}"
    )]
    CountExceedsFile {
        /// The element.
        element: String,
        /// The declared count.
        count: u64,
        /// Bytes after the header.
        available: u64,
        /// How many rows fit (with the elements before it).
        max: u64,
    },
    /// The PLY body ends before the rows the header declares.
    #[error(
        "the PLY body ends after {found} of the {expected} \"{element}\" rows the header declares"
    )]
    TruncatedBody {
        /// The element being read.
        element: String,
        /// Rows declared.
        expected: u64,
        /// Complete rows read.
        found: u64,
    },
    /// A PLY body row that does not match the header.
    #[error("PLY \"{element}\" row {row}: {message}")]
    PlyBody {
        /// The element being read.
        element: String,
        /// 0-based row within the element.
        row: u64,
        /// What is wrong.
        message: String,
    },
    /// A PLY vertex with a NaN or infinite coordinate or normal.
    #[error("PLY vertex {row}: non-finite value {value} in property \"{property}\"")]
    PlyNonFinite {
        /// 0-based vertex.
        row: u64,
        /// The property name.
        property: &'static str,
        /// The value read.
        value: f64,
    },
    /// Data after the last element the PLY header declares.
    #[error("data after the last element: the PLY header counts disagree with the body")]
    TrailingData,
    /// A `.las`/`.laz` file that does not start with `LASF`.
    #[error("not a LAS file: it does not start with \"LASF\"")]
    NotLas,
    /// A LAS header or LAZ stream the decoder cannot read.
    #[error("invalid LAS/LAZ file: {message}")]
    Las {
        /// What is wrong.
        message: String,
    },
    /// The LAS header declares more point records than the file holds.
    #[error(
        "the LAS header declares {count} point records of {record_length} bytes, but the \
         {available} bytes from the first record to the end of the file hold at most {max}"
    )]
    LasCountExceedsFile {
        /// Records declared.
        count: u64,
        /// Bytes a record.
        record_length: u64,
        /// Bytes from the first record to the end of the file.
        available: u64,
        /// Records that fit.
        max: u64,
    },
    /// The point records end before the count the header declares.
    #[error(
        "the LAS point records end after {found} of the {expected} points the header declares"
    )]
    LasTruncated {
        /// Points declared.
        expected: u64,
        /// Points decoded.
        found: u64,
    },
    /// A coordinate that is NaN or infinite after the scale and offset.
    #[error("LAS point {point}: non-finite {axis} coordinate {value}")]
    LasNonFinite {
        /// 0-based point.
        point: u64,
        /// `x`, `y` or `z`.
        axis: &'static str,
        /// The value.
        value: f64,
    },
    /// No point of the classes asked for.
    #[error(
        "no point of class {wanted} among the file's {total} points (classes present: {present}; \
         choose with --class)"
    )]
    NoPointOfClass {
        /// The classes asked for, comma separated.
        wanted: String,
        /// The classes the file has, each with its count.
        present: String,
        /// Points in the file.
        total: u64,
    },
    /// A class filter for a format without classes.
    #[error("a class filter (--class, ReadOptions::classes) applies to LAS/LAZ input only")]
    ClassesWithoutLas,
}

/// `token`, cut to about 40 characters (on a character boundary) for an error message.
pub(crate) fn shorten(token: &str) -> String {
    const MAX: usize = 40;
    match token.char_indices().nth(MAX) {
        Some((cut, _)) => format!("{}…", &token[..cut]),
        None => token.to_owned(),
    }
}
