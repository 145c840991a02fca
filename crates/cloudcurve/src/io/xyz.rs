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

/// Reads a text point table (see the module docs for the rules).
pub(crate) fn read_text<R: BufRead>(
    mut reader: R,
    source_name: &str,
    options: &ReadOptions,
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
        if bytes.contains(&0) {
            let reason = "binary data: a NUL byte";
            return Err(err(line_no, ReadErrorKind::NotText { reason }));
        }
        let Ok(text) = std::str::from_utf8(bytes) else {
            let reason = "invalid UTF-8";
            return Err(err(line_no, ReadErrorKind::NotText { reason }));
        };
        let text = match text.find('#') {
            Some(at) => &text[..at],
            None => text,
        };
        if text.bytes().all(|b| is_space(b) || is_separator(b)) {
            continue;
        }

        let mut values = [0.0; 6];
        let mut numbers = 0usize;
        let mut not_number: Option<(usize, &str)> = None;
        let mut non_finite: Option<(usize, &str)> = None;
        let found = split_fields(text, |column, token| match token.parse::<Real>() {
            Ok(v) => {
                numbers += 1;
                if column <= values.len() {
                    values[column - 1] = v;
                }
                if !v.is_finite() && non_finite.is_none() {
                    non_finite = Some((column, token));
                }
            }
            Err(_) => {
                if not_number.is_none() {
                    not_number = Some((column, token));
                }
            }
        })
        .map_err(|column| err(line_no, ReadErrorKind::EmptyField { column }))?;

        let first_content = !seen_content;
        seen_content = true;
        if let Some((column, token)) = not_number {
            if first_content && numbers == 0 {
                let mut names = Vec::with_capacity(found);
                // Cannot fail: the same line split once already.
                let _ = split_fields(text, |_, name| {
                    names.push(name.trim_matches(|c| c == '"' || c == '\'').to_owned())
                });
                header = Some((line_no, names));
                continue;
            }
            let token = shorten(token);
            return Err(err(
                line_no,
                match &header {
                    Some((header_line, _)) if rows == 0 && numbers == 0 => {
                        ReadErrorKind::SecondHeader {
                            header_line: *header_line,
                            column,
                            token,
                        }
                    }
                    _ => ReadErrorKind::NotANumber { column, token },
                },
            ));
        }
        if columns == 0 {
            if !matches!(found, 2 | 3 | 6) {
                return Err(err(line_no, ReadErrorKind::ColumnCount { found }));
            }
            columns = found;
        } else if found != columns {
            return Err(err(
                line_no,
                ReadErrorKind::InconsistentColumns {
                    expected: columns,
                    found,
                },
            ));
        }
        if let Some((column, token)) = non_finite {
            let token = shorten(token);
            return Err(err(line_no, ReadErrorKind::NonFinite { column, token }));
        }
        if rows == options.max_points {
            let limit = options.max_points;
            return Err(err(line_no, ReadErrorKind::TooManyPoints { limit }));
        }
        rows += 1;
        match columns {
            2 => coords.extend_from_slice(&values[..2]),
            _ => coords.extend_from_slice(&values[..3]),
        }
        if columns == 6 {
            normals.push([values[3], values[4], values[5]]);
        }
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
