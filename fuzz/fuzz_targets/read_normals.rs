//! The normals path of the readers: rows `x y z nx ny nz` written as 6-column text or as PLY
//! with `nx ny nz` (ASCII, binary either endian, float or double, extra properties, any
//! property order) from fuzzed values. The reader must return exactly the values written
//! when they are all finite, and refuse the file otherwise; a PLY with only some of
//! `nx ny nz` must be refused.
#![no_main]

use arbitrary::Arbitrary;
use cloudcurve::io::{read_points_from_with, Format, ReadOptions};
use cloudcurve_fuzz::{check_read, Chunked};
use libfuzzer_sys::fuzz_target;

#[derive(Debug, Arbitrary)]
enum Value {
    /// `v / 100 − 327.68`: short decimals.
    Small(u16),
    /// Any bit pattern.
    Raw(f64),
}

impl Value {
    fn get(&self) -> f64 {
        match self {
            Value::Small(v) => f64::from(*v) / 100.0 - 327.68,
            Value::Raw(x) => *x,
        }
    }
}

#[derive(Debug, Arbitrary)]
enum Layout {
    Text {
        separator: u8,
        header: bool,
        comments: bool,
        crlf: bool,
        exponent: bool,
    },
    Ply {
        encoding: u8,
        double: bool,
        /// A permutation seed for the property order.
        order: u8,
        /// An extra `uchar` property before `x`.
        extra: bool,
        /// Drop `nz` (a partial set of normals).
        partial: bool,
    },
}

#[derive(Debug, Arbitrary)]
struct Input {
    rows: Vec<[Value; 6]>,
    layout: Layout,
    chunk: u8,
}

const NAMES: [&str; 6] = ["x", "y", "z", "nx", "ny", "nz"];

fuzz_target!(|input: Input| {
    let rows: Vec<[f64; 6]> = input
        .rows
        .iter()
        .take(300)
        .map(|r| r.each_ref().map(Value::get))
        .collect();
    let (bytes, expected, format) = match input.layout {
        Layout::Text {
            separator,
            header,
            comments,
            crlf,
            exponent,
        } => {
            let sep = [" ", "\t", ",", ";", " , ", "  "][usize::from(separator % 6)];
            let eol = if crlf { "\r\n" } else { "\n" };
            let mut s = String::new();
            if comments {
                s.push_str("# normals");
                s.push_str(eol);
            }
            if header {
                s.push_str(&NAMES.join(sep));
                s.push_str(eol);
            }
            for r in &rows {
                let fields: Vec<String> = r
                    .iter()
                    .map(|v| {
                        if exponent {
                            format!("{v:e}")
                        } else {
                            format!("{v}")
                        }
                    })
                    .collect();
                s.push_str(&fields.join(sep));
                if comments {
                    s.push_str(" # c");
                }
                s.push_str(eol);
            }
            let ok = !rows.is_empty() && rows.iter().flatten().all(|v| v.is_finite());
            (s.into_bytes(), ok.then(|| rows.clone()), Format::Text)
        }
        Layout::Ply {
            encoding,
            double,
            order,
            extra,
            partial,
        } => {
            let encoding =
                ["ascii", "binary_little_endian", "binary_big_endian"][usize::from(encoding % 3)];
            let ty = if double { "double" } else { "float" };
            let mut props: Vec<usize> = (0..if partial { 5 } else { 6 }).collect();
            // A simple deterministic shuffle.
            let mut o = usize::from(order);
            for i in (1..props.len()).rev() {
                props.swap(i, o % (i + 1));
                o /= i + 1;
            }
            let mut b = format!(
                "ply\nformat {encoding} 1.0\nelement vertex {}\n",
                rows.len()
            )
            .into_bytes();
            if extra {
                b.extend_from_slice(b"property uchar flag\n");
            }
            for &p in &props {
                b.extend_from_slice(format!("property {ty} {}\n", NAMES[p]).as_bytes());
            }
            b.extend_from_slice(b"end_header\n");
            let stored = |v: f64| if double { v } else { f64::from(v as f32) };
            for r in &rows {
                if extra {
                    match encoding {
                        "ascii" => b.extend_from_slice(b"7 "),
                        _ => b.push(7),
                    }
                }
                for &p in &props {
                    let v = r[p];
                    match (encoding, double) {
                        ("ascii", _) => b.extend_from_slice(format!("{} ", stored(v)).as_bytes()),
                        ("binary_little_endian", true) => b.extend_from_slice(&v.to_le_bytes()),
                        ("binary_little_endian", false) => {
                            b.extend_from_slice(&(v as f32).to_le_bytes())
                        }
                        (_, true) => b.extend_from_slice(&v.to_be_bytes()),
                        (_, false) => b.extend_from_slice(&(v as f32).to_be_bytes()),
                    }
                }
                if encoding == "ascii" {
                    b.push(b'\n');
                }
            }
            let values: Vec<[f64; 6]> = rows.iter().map(|r| r.map(stored)).collect();
            let ok =
                !partial && !values.is_empty() && values.iter().flatten().all(|v| v.is_finite());
            (b, ok.then_some(values), Format::Ply)
        }
    };
    let options = ReadOptions::default();
    let read = read_points_from_with(bytes.as_slice(), format, "n", &options);
    check_read(&read);
    let chunked = read_points_from_with(
        Chunked::new(&bytes, usize::from(input.chunk) + 1),
        format,
        "n",
        &options,
    );
    match (&read, &chunked) {
        (Ok(a), Ok(b)) => assert_eq!(a, b),
        (Err(a), Err(b)) => assert_eq!(a.to_string(), b.to_string()),
        _ => panic!("whole and chunked reads disagree: {read:?} vs {chunked:?}"),
    }
    match (expected, read) {
        (Some(rows), Ok(t)) => {
            assert_eq!(t.dimension, 3);
            assert_eq!(t.len(), rows.len());
            let normals = t.normals.as_ref().expect("normals were written");
            for (i, r) in rows.iter().enumerate() {
                let got = [
                    t.coords[3 * i],
                    t.coords[3 * i + 1],
                    t.coords[3 * i + 2],
                    normals[i][0],
                    normals[i][1],
                    normals[i][2],
                ];
                for k in 0..6 {
                    assert!(
                        got[k] == r[k],
                        "row {i} column {k}: wrote {}, read {}",
                        r[k],
                        got[k]
                    );
                }
            }
        }
        (Some(_), Err(e)) => panic!("a valid file was refused: {e}"),
        (None, Ok(t)) => panic!("an invalid file was accepted: {t:?}"),
        (None, Err(_)) => {}
    }
});
