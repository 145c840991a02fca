//! The text reader: `.xyz`, `.txt`, `.csv`, `.asc`, `.pts`.
//!
//! Rules (docs/METHOD.md §4.1):
//! - 2, 3 or 6 numeric columns per row (6 = `x y z nx ny nz`), the same count on every row;
//! - fields are separated by runs of whitespace, or by one `,` or `;` with optional
//!   whitespace around it; a separator at the end of a row is allowed, two in a row (an
//!   empty field) are not; a row of separators only counts as blank;
//! - `#` starts a comment, for the whole line or the rest of it; blank lines are skipped;
//! - the first non-comment line may be a header: it is one when *none* of its fields is a
//!   number. A first line that mixes numbers and words is an error, not a header, so a
//!   typo in the first row cannot silently drop a point;
//! - a UTF-8 byte order mark at the start is skipped; `\r\n` line endings work.

use std::io::BufRead;

use super::error::{shorten, ReadError, ReadErrorKind};
use super::lines::{read_line_bounded, LineRead};
use super::{PointTable, ReadOptions};
use crate::point::Real;

/// Whitespace between fields.
fn is_space(b: u8) -> bool {
    b.is_ascii_whitespace()
}

/// A hard separator: a field lies on each side of it.
fn is_separator(b: u8) -> bool {
    b == b',' || b == b';'
}

/// Calls `field(column, text)` for each field of `line` (1-based columns) and returns the
/// field count, or `Err(column)` for an empty field.
fn split_fields<'a>(line: &'a str, mut field: impl FnMut(usize, &'a str)) -> Result<usize, usize> {
    let b = line.as_bytes();
    let n = b.len();
    let mut i = 0;
    let mut column = 0;
    while i < n && is_space(b[i]) {
        i += 1;
    }
    while i < n {
        if is_separator(b[i]) {
            return Err(column + 1);
        }
        let start = i;
        while i < n && !is_space(b[i]) && !is_separator(b[i]) {
            i += 1;
        }
        column += 1;
        // The bounds are at ASCII bytes (or the ends), so they are char boundaries.
        field(column, &line[start..i]);
        while i < n && is_space(b[i]) {
            i += 1;
        }
        if i < n && is_separator(b[i]) {
            i += 1;
            while i < n && is_space(b[i]) {
                i += 1;
            }
        }
    }
    Ok(column)
}

/// The fields of one line, before the rules that depend on the lines around it.
struct Fields<'a> {
    /// The line without its comment.
    text: &'a str,
    /// The first six values (the rest are counted, not kept).
    values: [Real; 6],
    /// Fields that parse as numbers.
    numbers: usize,
    /// Fields in all.
    found: usize,
    /// The first field that is not a number: `(column, text)`.
    not_number: Option<(usize, &'a str)>,
    /// The first field that is a number but not finite.
    non_finite: Option<(usize, &'a str)>,
}

/// Splits one line (without its line ending) into [`Fields`]; `Ok(None)` for a blank or
/// comment-only line.
fn fields_of(bytes: &[u8]) -> Result<Option<Fields<'_>>, ReadErrorKind> {
    if bytes.contains(&0) {
        let reason = "binary data: a NUL byte";
        return Err(ReadErrorKind::NotText { reason });
    }
    let Ok(text) = std::str::from_utf8(bytes) else {
        let reason = "invalid UTF-8";
        return Err(ReadErrorKind::NotText { reason });
    };
    let text = match text.find('#') {
        Some(at) => &text[..at],
        None => text,
    };
    if text.bytes().all(|b| is_space(b) || is_separator(b)) {
        return Ok(None);
    }
    let mut f = Fields {
        text,
        values: [0.0; 6],
        numbers: 0,
        found: 0,
        not_number: None,
        non_finite: None,
    };
    f.found = split_fields(text, |column, token| match token.parse::<Real>() {
        Ok(v) => {
            f.numbers += 1;
            if column <= f.values.len() {
                f.values[column - 1] = v;
            }
            if !v.is_finite() && f.non_finite.is_none() {
                f.non_finite = Some((column, token));
            }
        }
        Err(_) => {
            if f.not_number.is_none() {
                f.not_number = Some((column, token));
            }
        }
    })
    .map_err(|column| ReadErrorKind::EmptyField { column })?;
    Ok(Some(f))
}

/// The rules for a row once the first row has fixed the column count: every field a finite
/// number, `columns` of them.
fn check_row(f: &Fields<'_>, columns: usize) -> Result<(), ReadErrorKind> {
    if let Some((column, token)) = f.not_number {
        let token = shorten(token);
        return Err(ReadErrorKind::NotANumber { column, token });
    }
    if f.found != columns {
        return Err(ReadErrorKind::InconsistentColumns {
            expected: columns,
            found: f.found,
        });
    }
    if let Some((column, token)) = f.non_finite {
        let token = shorten(token);
        return Err(ReadErrorKind::NonFinite { column, token });
    }
    Ok(())
}

/// Appends a checked row's values.
fn push_row(f: &Fields<'_>, columns: usize, coords: &mut Vec<Real>, normals: &mut Vec<[Real; 3]>) {
    match columns {
        2 => coords.extend_from_slice(&f.values[..2]),
        _ => coords.extend_from_slice(&f.values[..3]),
    }
    if columns == 6 {
        normals.push([f.values[3], f.values[4], f.values[5]]);
    }
}

/// Bytes of input the rows after the first are read in at a time, each block parsed in
/// parallel in [`BLOCK_PARTS`] pieces cut at line ends.
const TEXT_BLOCK: usize = 8 << 20;

/// Pieces per block per worker thread.
const BLOCK_PARTS: usize = 4;

/// Reads a text point table (see the module docs for the rules).
pub(crate) fn read_text<R: BufRead>(
    reader: R,
    source_name: &str,
    options: &ReadOptions,
) -> Result<PointTable, ReadError> {
    read_text_in_blocks(reader, source_name, options, Some(TEXT_BLOCK))
}

/// [`read_text`], the rows after the first read in blocks of `block` bytes and parsed in
/// parallel, or (`None`) every line one after the other. Both give the same table, or the
/// same error at the same line: the first line that breaks a rule.
fn read_text_in_blocks<R: BufRead>(
    mut reader: R,
    source_name: &str,
    options: &ReadOptions,
    block: Option<usize>,
) -> Result<PointTable, ReadError> {
    let err = |line: usize, kind| ReadError::at(source_name, line, kind);
    let mut buf = Vec::with_capacity(256);
    let mut line_no = 0usize;
    let mut coords: Vec<Real> = Vec::new();
    let mut normals: Vec<[Real; 3]> = Vec::new();
    let mut header: Option<(usize, Vec<String>)> = None;
    let mut columns = 0usize; // column count of the first row; 0 before it
    let mut rows = 0usize;
    let mut seen_content = false;
    loop {
        if rows > 0 && block.is_some() {
            break;
        }
        let status = read_line_bounded(&mut reader, &mut buf, options.max_line_bytes)
            .map_err(|e| err(line_no + 1, ReadErrorKind::Io(e)))?;
        line_no += 1;
        match status {
            LineRead::Eof => break,
            LineRead::TooLong => {
                return Err(err(
                    line_no,
                    ReadErrorKind::LineTooLong {
                        line: line_no,
                        limit: options.max_line_bytes,
                    },
                ))
            }
            LineRead::Line { .. } => {}
        }
        let mut bytes: &[u8] = &buf;
        if line_no == 1 {
            bytes = bytes.strip_prefix(b"\xEF\xBB\xBF").unwrap_or(bytes);
        }
        let Some(f) = fields_of(bytes).map_err(|kind| err(line_no, kind))? else {
            continue;
        };
        let first_content = !seen_content;
        seen_content = true;
        if let Some((column, token)) = f.not_number {
            if first_content && f.numbers == 0 {
                let mut names = Vec::with_capacity(f.found);
                // Cannot fail: the same line split once already.
                let _ = split_fields(f.text, |_, name| {
                    names.push(name.trim_matches(|c| c == '"' || c == '\'').to_owned())
                });
                header = Some((line_no, names));
                continue;
            }
            if let Some((header_line, _)) = &header {
                if rows == 0 && f.numbers == 0 {
                    let kind = ReadErrorKind::SecondHeader {
                        header_line: *header_line,
                        column,
                        token: shorten(token),
                    };
                    return Err(err(line_no, kind));
                }
            }
        }
        if columns == 0 && f.not_number.is_none() {
            if !matches!(f.found, 2 | 3 | 6) {
                return Err(err(line_no, ReadErrorKind::ColumnCount { found: f.found }));
            }
            columns = f.found;
        }
        check_row(&f, columns).map_err(|kind| err(line_no, kind))?;
        if rows == options.max_points {
            let limit = options.max_points;
            return Err(err(line_no, ReadErrorKind::TooManyPoints { limit }));
        }
        rows += 1;
        push_row(&f, columns, &mut coords, &mut normals);
    }
    if let (Some(block), true) = (block, rows > 0) {
        let mut rest = Rows {
            columns,
            rows,
            coords,
            normals,
        };
        read_rows_in_blocks(&mut reader, &mut rest, line_no, options, block)
            .map_err(|(line, kind)| err(line, kind))?;
        (rows, coords, normals) = (rest.rows, rest.coords, rest.normals);
    }
    if rows == 0 {
        return Err(ReadError::new(source_name, ReadErrorKind::NoPoints));
    }
    Ok(PointTable {
        dimension: if columns == 2 { 2 } else { 3 },
        coords,
        normals: (columns == 6).then_some(normals),
        source_name: source_name.to_owned(),
        header: header.map(|(_, names)| names),
    })
}

/// The rows read so far, once the first has fixed the column count.
struct Rows {
    columns: usize,
    rows: usize,
    coords: Vec<Real>,
    normals: Vec<[Real; 3]>,
}

/// One piece of a block, parsed.
struct Piece {
    coords: Vec<Real>,
    normals: Vec<[Real; 3]>,
    rows: usize,
    /// Lines in the piece (all of them when it has no error).
    lines: usize,
    /// The first broken rule: `(line within the piece, 0-based; rows before it; error)`.
    error: Option<(usize, usize, ReadErrorKind)>,
}

/// Parses the whole lines of `bytes` (each ended by `\n`, the last one perhaps not) as rows
/// of `columns` values; at most `max_rows` rows, more is [`ReadErrorKind::TooManyPoints`]
/// (with `limit` in it).
fn parse_piece(
    bytes: &[u8],
    columns: usize,
    max_line: usize,
    max_rows: usize,
    limit: usize,
) -> Piece {
    let mut piece = Piece {
        coords: Vec::with_capacity(bytes.len() / 8),
        normals: Vec::new(),
        rows: 0,
        lines: 0,
        error: None,
    };
    let fail = |piece: &mut Piece, kind| {
        piece.error = Some((piece.lines, piece.rows, kind));
    };
    let mut rest = bytes;
    while !rest.is_empty() {
        let (line, next) = match rest.iter().position(|&b| b == b'\n') {
            Some(at) => (&rest[..at], &rest[at + 1..]),
            None => (rest, &rest[rest.len()..]),
        };
        rest = next;
        if line.len() > max_line {
            // (`line` is filled in by the caller.)
            fail(
                &mut piece,
                ReadErrorKind::LineTooLong {
                    line: 0,
                    limit: max_line,
                },
            );
            return piece;
        }
        let line = line.strip_suffix(b"\r").unwrap_or(line);
        match fields_of(line) {
            Err(kind) => {
                fail(&mut piece, kind);
                return piece;
            }
            Ok(None) => {}
            Ok(Some(f)) => {
                if let Err(kind) = check_row(&f, columns) {
                    fail(&mut piece, kind);
                    return piece;
                }
                if piece.rows == max_rows {
                    fail(&mut piece, ReadErrorKind::TooManyPoints { limit });
                    return piece;
                }
                piece.rows += 1;
                push_row(&f, columns, &mut piece.coords, &mut piece.normals);
            }
        }
        piece.lines += 1;
    }
    piece
}

/// Reads the rest of the input after line `line_no` in blocks of about `block` bytes cut at
/// line ends, each parsed in parallel pieces and appended in order. Errors are
/// `(line, kind)` of the first line that breaks a rule.
fn read_rows_in_blocks<R: BufRead>(
    reader: &mut R,
    out: &mut Rows,
    mut line_no: usize,
    options: &ReadOptions,
    block: usize,
) -> Result<(), (usize, ReadErrorKind)> {
    use rayon::prelude::*;
    let block = block.max(1);
    let parts = (rayon::current_num_threads() * BLOCK_PARTS).max(1);
    let mut buf: Vec<u8> = Vec::new();
    let mut eof = false;
    while !eof || !buf.is_empty() {
        // Fill to `block` bytes, then on until the buffer holds a line end (or the input
        // ends, or the line is too long to be one).
        let mut scanned = 0;
        let mut last_end = None;
        while !eof {
            if buf.len() >= block {
                last_end = buf[scanned..]
                    .iter()
                    .rposition(|&b| b == b'\n')
                    .map(|at| scanned + at);
                scanned = buf.len();
                if last_end.is_some() || buf.len() > options.max_line_bytes + 1 {
                    break;
                }
            }
            let old = buf.len();
            buf.resize(old + (block - old.min(block)).max(1 << 16), 0);
            let got = loop {
                match reader.read(&mut buf[old..]) {
                    Ok(n) => break n,
                    Err(e) if e.kind() == std::io::ErrorKind::Interrupted => continue,
                    Err(e) => return Err((line_no + 1, ReadErrorKind::Io(e))),
                }
            };
            buf.truncate(old + got);
            eof = got == 0;
        }
        // The whole lines of the buffer (all of it at the end of the input).
        let whole = if eof {
            buf.len()
        } else {
            match last_end {
                Some(at) => at + 1,
                // A line longer than the limit, without its end yet.
                None => {
                    let kind = ReadErrorKind::LineTooLong {
                        line: line_no + 1,
                        limit: options.max_line_bytes,
                    };
                    return Err((line_no + 1, kind));
                }
            }
        };
        let bytes = &buf[..whole];
        // Pieces cut after a line end.
        let mut cuts = vec![0usize];
        for k in 1..parts {
            let from = (bytes.len() * k / parts).max(*cuts.last().unwrap_or(&0));
            let cut = match bytes[from..].iter().position(|&b| b == b'\n') {
                Some(at) => from + at + 1,
                None => bytes.len(),
            };
            cuts.push(cut);
        }
        cuts.push(bytes.len());
        cuts.dedup();
        let limit = options.max_points;
        let allowed = limit.saturating_sub(out.rows);
        let pieces: Vec<Piece> = cuts
            .par_windows(2)
            .map(|w| {
                parse_piece(
                    &bytes[w[0]..w[1]],
                    out.columns,
                    options.max_line_bytes,
                    allowed,
                    limit,
                )
            })
            .collect();
        for (w, piece) in cuts.windows(2).zip(pieces) {
            let allowed = limit - out.rows;
            let before_end = match &piece.error {
                Some((_, rows, _)) => *rows,
                None => piece.rows,
            };
            if before_end > allowed || (before_end == allowed && piece.error.is_some()) {
                // The limit is reached within this piece: where, exactly, the piece alone
                // cannot know.
                let again = parse_piece(
                    &bytes[w[0]..w[1]],
                    out.columns,
                    options.max_line_bytes,
                    allowed,
                    limit,
                );
                if let Some((line, _, kind)) = again.error {
                    return Err(located(line_no + 1 + line, kind));
                }
            }
            if let Some((line, _, kind)) = piece.error {
                return Err(located(line_no + 1 + line, kind));
            }
            out.rows += piece.rows;
            out.coords.extend_from_slice(&piece.coords);
            out.normals.extend_from_slice(&piece.normals);
            line_no += piece.lines;
        }
        buf.drain(..whole);
    }
    Ok(())
}

/// `(line, kind)` with the line filled into the kinds that carry it.
fn located(line: usize, mut kind: ReadErrorKind) -> (usize, ReadErrorKind) {
    if let ReadErrorKind::LineTooLong { line: l, .. } = &mut kind {
        *l = line;
    }
    (line, kind)
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::io::{BufReader, Cursor};

    fn read(text: &str) -> Result<PointTable, ReadError> {
        read_text(
            Cursor::new(text.as_bytes()),
            "cloud.xyz",
            &ReadOptions::default(),
        )
    }

    fn read_err(text: &str) -> String {
        read(text).unwrap_err().to_string()
    }

    #[test]
    fn empty_file_has_no_points() {
        assert_eq!(read_err(""), "cloud.xyz: no points");
        assert_eq!(read_err("# only\n\n   \n"), "cloud.xyz: no points");
    }

    #[test]
    fn header_only_has_no_points() {
        assert_eq!(read_err("x y z\n"), "cloud.xyz: no points");
    }

    #[test]
    fn space_separated_3d() {
        let t = read("1 2 3\n4   5  6\n").unwrap();
        assert_eq!(t.dimension, 3);
        assert_eq!(t.coords, [1.0, 2.0, 3.0, 4.0, 5.0, 6.0]);
        assert_eq!(t.len(), 2);
        assert!(t.normals.is_none() && t.header.is_none());
        assert_eq!(t.source_name, "cloud.xyz");
    }

    #[test]
    fn tab_separated_2d() {
        let t = read("1\t2\n\t3\t\t4\t\n").unwrap();
        assert_eq!(t.dimension, 2);
        assert_eq!(t.points::<2>(), [[1.0, 2.0], [3.0, 4.0]]);
    }

    #[test]
    fn comma_separated_with_spaces() {
        let t = read("1,2,3\n4 , 5,6,\n").unwrap();
        assert_eq!(t.coords, [1.0, 2.0, 3.0, 4.0, 5.0, 6.0]);
    }

    #[test]
    fn semicolon_separated() {
        let t = read("1;2\n3; 4\n").unwrap();
        assert_eq!(t.coords, [1.0, 2.0, 3.0, 4.0]);
    }

    #[test]
    fn comments_whole_line_and_trailing() {
        let t = read("# a cloud\n1 2 # first\n  # indented\n3 4#x\n").unwrap();
        assert_eq!(t.coords, [1.0, 2.0, 3.0, 4.0]);
    }

    #[test]
    fn header_line_names_are_kept() {
        let t = read("# c\n\"x\",\"y\",z\n1,2,3\n").unwrap();
        assert_eq!(
            t.header.as_deref(),
            Some(&["x", "y", "z"].map(String::from)[..])
        );
        assert_eq!(t.coords, [1.0, 2.0, 3.0]);
    }

    #[test]
    fn crlf_line_endings_and_byte_order_mark() {
        let t = read("\u{feff}x y\r\n1 2\r\n\r\n3 4\r\n").unwrap();
        assert_eq!(t.coords, [1.0, 2.0, 3.0, 4.0]);
        assert_eq!(t.header.unwrap(), ["x", "y"]);
    }

    #[test]
    fn six_columns_store_normals() {
        let t = read("1 2 3 0 0 1\n4 5 6 1 0 0\n").unwrap();
        assert_eq!(t.dimension, 3);
        assert_eq!(t.coords, [1.0, 2.0, 3.0, 4.0, 5.0, 6.0]);
        assert_eq!(t.normals.unwrap(), [[0.0, 0.0, 1.0], [1.0, 0.0, 0.0]]);
    }

    #[test]
    fn number_syntax_variants() {
        let t = read("1e-3 +2\n.5 -7.25E+1\n").unwrap();
        assert_eq!(t.coords, [1e-3, 2.0, 0.5, -72.5]);
    }

    #[test]
    fn row_of_separators_only_is_blank() {
        assert_eq!(read("1,2\n,,,\n3,4\n").unwrap().len(), 2);
    }

    #[test]
    fn inconsistent_column_count_names_line_and_counts() {
        assert_eq!(
            read_err("# c\n1 2 3\n4 5 6\n7 8 9 10\n"),
            "cloud.xyz:4: expected 2, 3 or 6 numbers per row like the first row (3), found 4"
        );
    }

    #[test]
    fn unsupported_column_counts_explain_what_is_accepted() {
        for (text, found) in [
            ("1\n", 1),
            ("1 2 3 4\n", 4),
            ("1 2 3 4 5\n", 5),
            ("1 2 3 4 5 6 7\n", 7),
        ] {
            let e = read_err(&format!("\n{text}"));
            assert_eq!(
                e,
                format!(
                    "cloud.xyz:2: expected 2, 3 or 6 numbers per row \
                     (x y, x y z, or x y z nx ny nz), found {found}"
                )
            );
        }
    }

    #[test]
    fn non_finite_values_name_line_and_column() {
        for token in ["NaN", "nan", "inf", "-Infinity"] {
            let e = read_err(&format!("1 2\n3 {token}\n"));
            assert_eq!(
                e,
                format!("cloud.xyz:2: column 2: non-finite value \"{token}\"")
            );
        }
    }

    #[test]
    fn non_numeric_field_names_token_and_line() {
        assert_eq!(
            read_err("1 2 3\n4 5 abc\n"),
            "cloud.xyz:2: column 3: \"abc\" is not a number"
        );
        // A first row that mixes numbers and words is not a header.
        assert_eq!(
            read_err("1 2 3.o\n"),
            "cloud.xyz:1: column 3: \"3.o\" is not a number"
        );
    }

    #[test]
    fn long_bad_token_is_shortened() {
        let long = "z".repeat(200);
        let e = read_err(&format!("1 2\n3 {long}\n"));
        assert!(e.starts_with("cloud.xyz:2: column 2: \"zzzz"), "{e}");
        assert!(e.contains('…') && e.len() < 100, "{e}");
    }

    #[test]
    fn second_header_line_is_an_error() {
        assert_eq!(
            read_err("x y\nu v\n1 2\n"),
            "cloud.xyz:2: column 1: \"u\" is not a number, and only one header line \
             (line 1) is allowed"
        );
    }

    #[test]
    fn header_after_data_is_not_a_number() {
        assert_eq!(
            read_err("1 2\nx y\n"),
            "cloud.xyz:2: column 1: \"x\" is not a number"
        );
    }

    #[test]
    fn empty_field_between_separators() {
        assert_eq!(read_err("1,2,3\n4,,6\n"), "cloud.xyz:2: column 2 is empty");
        assert_eq!(read_err(",1,2\n"), "cloud.xyz:1: column 1 is empty");
    }

    #[test]
    fn nul_byte_is_not_text() {
        let e = read_text(
            Cursor::new(b"1 2\n3\x004\n"),
            "cloud.xyz",
            &ReadOptions::default(),
        )
        .unwrap_err();
        assert_eq!(e.line, Some(2));
        assert_eq!(
            e.to_string(),
            "cloud.xyz:2: not a text point file (binary data: a NUL byte)"
        );
    }

    #[test]
    fn invalid_utf8_is_not_text() {
        let e = read_text(
            Cursor::new(b"1 2\n\n\xff\xfe 1\n"),
            "cloud.xyz",
            &ReadOptions::default(),
        )
        .unwrap_err();
        assert_eq!(
            e.to_string(),
            "cloud.xyz:3: not a text point file (invalid UTF-8)"
        );
    }

    #[test]
    fn overlong_line_is_refused_without_reading_it_whole() {
        // An endless line: reading it whole would never finish.
        let endless = BufReader::new(std::io::repeat(b'1'));
        let e = read_text(endless, "big.xyz", &ReadOptions::default()).unwrap_err();
        assert_eq!(
            e.to_string(),
            format!(
                "big.xyz:1: the line is longer than {} bytes, the most a line may hold: this does not look like a point file",
                super::super::MAX_LINE_BYTES
            )
        );
        let options = ReadOptions::default().with_max_line_bytes(10);
        let e = read_text(Cursor::new("1 2\n3 4\n5 66666666666\n"), "a.xyz", &options).unwrap_err();
        assert_eq!(e.to_string(), "a.xyz:3: the line is longer than 10 bytes, the most a line may hold: this does not look like a point file");
    }

    #[test]
    fn more_points_than_the_limit() {
        let options = ReadOptions::default().with_max_points(2);
        assert_eq!(
            read_text(Cursor::new("1 2\n3 4\n"), "a.xyz", &options)
                .unwrap()
                .len(),
            2
        );
        let e = read_text(Cursor::new("1 2\n3 4\n5 6\n"), "a.xyz", &options).unwrap_err();
        assert_eq!(
            e.to_string(),
            "a.xyz:3: more than 2 points, the most this reader accepts (ReadOptions::max_points; raise it with --max-points on the command line)"
        );
    }

    /// The block reader (rows after the first parsed in parallel pieces) against the
    /// line-by-line reader, on seeded texts with every kind of broken line at random places,
    /// point limits and line limits: the same table or the same error at the same line.
    #[test]
    fn blocks_read_exactly_as_lines_do() {
        let mut rng = crate::rng::Rng::new(11);
        let faults: [&[u8]; 10] = [
            b"1 x 3",
            b"1 2",
            b"1 2 3 4",
            b"1,,3",
            b"1 inf 3",
            b"1 2\x00 3",
            b"\xff 2 3",
            b"7 8 9 # note",
            b"   # comment",
            b"1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20",
        ];
        let mut outcomes = std::collections::BTreeMap::<String, usize>::new();
        for case in 0..400 {
            let columns = [2, 3, 6][case % 3];
            let mut text: Vec<u8> = Vec::new();
            if case % 5 == 0 {
                text.extend_from_slice(b"x y z\n");
            }
            let lines = 1 + rng.below(60);
            for _ in 0..lines {
                match rng.below(40) {
                    0 => text.extend_from_slice(faults[rng.below(faults.len())]),
                    1 => {}
                    _ => {
                        for c in 0..columns {
                            if c > 0 {
                                text.push(if case % 2 == 0 { b' ' } else { b',' });
                            }
                            let v = rng.uniform() * 100.0 - 50.0;
                            text.extend_from_slice(format!("{v}").as_bytes());
                        }
                    }
                }
                text.extend_from_slice(if rng.below(4) == 0 { b"\r\n" } else { b"\n" });
            }
            if rng.below(2) == 0 {
                text.pop();
            }
            let options = ReadOptions::default()
                .with_max_points([usize::MAX, 5, 20][rng.below(3)])
                .with_max_line_bytes([1 << 20, 40, 60][rng.below(3)]);
            let render = |r: Result<PointTable, ReadError>| match r {
                Ok(t) => format!(
                    "{:?} {:?} {:?} {}",
                    t.coords, t.normals, t.header, t.dimension
                ),
                Err(e) => format!("error {e} at {:?}", e.line),
            };
            let want = render(read_text_in_blocks(
                Cursor::new(&text),
                "c.xyz",
                &options,
                None,
            ));
            for block in [1, 7, 64, 1 << 20] {
                let got = render(read_text_in_blocks(
                    Cursor::new(&text),
                    "c.xyz",
                    &options,
                    Some(block),
                ));
                assert_eq!(got, want, "case {case}, block {block}");
            }
            let kind = [
                "more than",
                "not a number",
                "longer than",
                "not a text",
                "empty",
                "like the first row",
                "finite",
                "error",
            ]
            .into_iter()
            .find(|k| want.contains(k))
            .unwrap_or("table");
            *outcomes.entry(kind.to_string()).or_default() += 1;
        }
        // Every outcome is exercised, most of them past the first row.
        assert_eq!(outcomes.len(), 9, "{outcomes:?}");
    }

    #[test]
    fn split_fields_counts_and_reports_empty_columns() {
        let mut got = Vec::new();
        assert_eq!(split_fields(" a ,b;c d, ", |_, t| got.push(t)), Ok(4));
        assert_eq!(got, ["a", "b", "c", "d"]);
        assert_eq!(split_fields("a;;b", |_, _| ()), Err(2));
    }

    #[test]
    fn random_bytes_never_panic() {
        let mut state = 0x9e37_79b9_7f4a_7c15u64;
        let alphabet = b"0123456789 .,;#\t\r\ne-+naix\xff\x00";
        for _ in 0..2000 {
            let mut bytes = Vec::new();
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            for _ in 0..(state % 64) {
                state ^= state << 13;
                state ^= state >> 7;
                state ^= state << 17;
                bytes.push(alphabet[(state % alphabet.len() as u64) as usize]);
            }
            let _ = read_text(Cursor::new(&bytes), "r.xyz", &ReadOptions::default());
        }
    }

    #[test]
    #[ignore = "timing, run by hand"]
    fn timing_one_million_rows() {
        let mut text = String::new();
        for i in 0..1_000_000 {
            text.push_str(&format!("{}.25 {}.5 -{}e-3\n", i, i % 977, i % 13));
        }
        let start = std::time::Instant::now();
        let t = read(&text).unwrap();
        eprintln!(
            "{} rows, {} MB in {:?}",
            t.len(),
            text.len() >> 20,
            start.elapsed()
        );
    }
}
