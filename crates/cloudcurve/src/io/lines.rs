//! Reading one line at a time with a length limit, through [`BufRead::fill_buf`], so a huge
//! line is refused after `limit` bytes instead of being pulled into memory whole.

use std::io::{self, BufRead};

/// The outcome of [`read_line_bounded`].
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum LineRead {
    /// End of input: nothing was read.
    Eof,
    /// A line is in the buffer (without its `\n`); `consumed` bytes were taken from the
    /// reader, the `\n` included.
    Line {
        /// Bytes taken from the reader.
        consumed: usize,
    },
    /// The line is longer than the limit; the reader stopped part-way through it.
    TooLong,
}

/// Reads the next line into `buf` (cleared first), without the terminating `\n`, but with a
/// trailing `\r` removed.
///
/// Never holds more than `limit` bytes of the line plus one `fill_buf` chunk.
pub(crate) fn read_line_bounded<R: BufRead + ?Sized>(
    reader: &mut R,
    buf: &mut Vec<u8>,
    limit: usize,
) -> io::Result<LineRead> {
    buf.clear();
    let mut consumed = 0usize;
    loop {
        let available = match reader.fill_buf() {
            Ok(b) => b,
            Err(e) if e.kind() == io::ErrorKind::Interrupted => continue,
            Err(e) => return Err(e),
        };
        if available.is_empty() {
            if consumed == 0 {
                return Ok(LineRead::Eof);
            }
            break;
        }
        match available.iter().position(|&b| b == b'\n') {
            Some(at) => {
                buf.extend_from_slice(&available[..at]);
                reader.consume(at + 1);
                consumed += at + 1;
                break;
            }
            None => {
                let n = available.len();
                buf.extend_from_slice(available);
                reader.consume(n);
                consumed += n;
            }
        }
        if buf.len() > limit {
            return Ok(LineRead::TooLong);
        }
    }
    if buf.len() > limit {
        return Ok(LineRead::TooLong);
    }
    if buf.last() == Some(&b'\r') {
        buf.pop();
    }
    Ok(LineRead::Line { consumed })
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::io::{BufReader, Cursor, Read};

    #[test]
    fn lines_with_lf_crlf_and_no_final_newline() {
        let mut r = Cursor::new(b"a b\r\nc\n\nlast".to_vec());
        let mut buf = Vec::new();
        let mut got = Vec::new();
        while let LineRead::Line { .. } = read_line_bounded(&mut r, &mut buf, 100).unwrap() {
            got.push(String::from_utf8(buf.clone()).unwrap());
        }
        assert_eq!(got, ["a b", "c", "", "last"]);
    }

    #[test]
    fn endless_line_is_refused_after_the_limit() {
        let mut r = BufReader::with_capacity(8, io::repeat(b'7'));
        let mut buf = Vec::new();
        assert_eq!(
            read_line_bounded(&mut r, &mut buf, 100).unwrap(),
            LineRead::TooLong
        );
        assert!(buf.len() <= 108);
    }

    #[test]
    fn consumed_counts_the_newline() {
        let mut r = Cursor::new(b"ply\nrest".to_vec());
        let mut buf = Vec::new();
        assert_eq!(
            read_line_bounded(&mut r, &mut buf, 100).unwrap(),
            LineRead::Line { consumed: 4 }
        );
        let mut rest = String::new();
        r.read_to_string(&mut rest).unwrap();
        assert_eq!(rest, "rest");
    }
}
