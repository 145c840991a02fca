//! A bounded, seeded random-input test that runs on stable Rust (issue 5, item 3), over the
//! entry points of the cargo-fuzz targets in `fuzz/`: random byte strings and mutated valid
//! XYZ/PLY files through every reader (text, PLY from memory and from a file, the sniffing
//! reader of standard input, each also fed a few bytes at a time), written-then-read rows
//! with normals, and small random clouds with random parameters through the whole pipeline
//! in 2D and 3D and through the pipe reconstruction. Every call must return `Ok` or `Err`,
//! never panic; what is accepted must be finite and well formed (a curve inside a generous
//! box around its cloud), a refusal must say something.
//!
//! The seeds are fixed, so a failure names its case and reproduces. Raise
//! `CLOUDCURVE_FUZZ_ROUNDS` (a multiplier, default 1) to run longer.

use std::io::{self, BufRead, Read};
use std::panic::{catch_unwind, AssertUnwindSafe};

use cloudcurve::generate::{pipe_surface, Shape3};
use cloudcurve::io::{
    read_points_from, read_points_from_with, read_points_sniffed, read_points_with, sniff_format,
    Format, PointTable, ReadError, ReadOptions,
};
use cloudcurve::mls::{Neighbourhood, ThinParams, Weight};
use cloudcurve::pipe::{reconstruct_pipe, PipeParams};
use cloudcurve::reconstruct::{reconstruct, ReconstructParams, Reconstruction};
use cloudcurve::rng::Rng;
use cloudcurve::Point;

fn rounds() -> usize {
    std::env::var("CLOUDCURVE_FUZZ_ROUNDS")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(1)
}

/// Runs `case` for every seed below `n`, collecting the seeds that panic, and fails with
/// all of them listed. `case` tells whether its input was accepted; with `both`, some inputs
/// must be accepted and some refused, or the generator tests only one side.
fn for_seeds(what: &str, n: u64, both: bool, mut case: impl FnMut(u64) -> bool) {
    let mut failed = Vec::new();
    let mut accepted = 0;
    for seed in 0..n {
        match catch_unwind(AssertUnwindSafe(|| case(seed))) {
            Ok(ok) => accepted += usize::from(ok),
            Err(_) => failed.push(seed),
        }
    }
    assert!(failed.is_empty(), "{what}: panics for seeds {failed:?}");
    eprintln!("{what}: {n} cases, {accepted} accepted");
    assert!(
        !both || (accepted > 0 && accepted < n as usize),
        "{what}: {accepted} of {n} accepted"
    );
}

/// Bytes that a point file is made of, and some that it is not.
const ALPHABET: &[u8] = b"0123456789 \t\n\r-+.eE,;#xyzXYZnaifNI\0\xff\xef\xbb\xbf";

fn random_bytes(rng: &mut Rng, len: usize) -> Vec<u8> {
    (0..len)
        .map(|_| {
            if rng.below(10) == 0 {
                rng.below(256) as u8
            } else {
                ALPHABET[rng.below(ALPHABET.len())]
            }
        })
        .collect()
}

/// A reader that hands out its bytes in chunks of at most `chunk` bytes, as a pipe does.
struct Chunked<'a> {
    bytes: &'a [u8],
    chunk: usize,
}

impl Read for Chunked<'_> {
    fn read(&mut self, buf: &mut [u8]) -> io::Result<usize> {
        let n = self.chunk.min(buf.len()).min(self.bytes.len());
        buf[..n].copy_from_slice(&self.bytes[..n]);
        self.bytes = &self.bytes[n..];
        Ok(n)
    }
}

impl BufRead for Chunked<'_> {
    fn fill_buf(&mut self) -> io::Result<&[u8]> {
        Ok(&self.bytes[..self.chunk.min(self.bytes.len())])
    }
    fn consume(&mut self, amt: usize) {
        self.bytes = &self.bytes[amt..];
    }
}

fn chunked(bytes: &[u8], chunk: usize) -> Chunked<'_> {
    Chunked {
        bytes,
        chunk: chunk.max(1),
    }
}

/// Checks a read result (a table well formed and finite, a refusal one non-empty line);
/// whether it was accepted.
fn check_read(r: &Result<PointTable, ReadError>) -> bool {
    match r {
        Ok(table) => {
            assert!(matches!(table.dimension, 2 | 3));
            assert!(!table.is_empty());
            assert_eq!(table.coords.len(), table.len() * table.dimension);
            assert!(table.coords.iter().all(|c| c.is_finite()));
            if let Some(n) = &table.normals {
                assert_eq!(n.len(), table.len());
                assert!(n.iter().flatten().all(|c| c.is_finite()));
            }
            true
        }
        Err(e) => {
            let message = e.to_string();
            assert!(
                !message.trim().is_empty() && !message.contains('\n'),
                "{message:?}"
            );
            false
        }
    }
}

/// Two reads agree: the same table, or the same refusal.
fn assert_same_read(a: &Result<PointTable, ReadError>, b: &Result<PointTable, ReadError>) {
    match (a, b) {
        (Ok(x), Ok(y)) => assert_eq!(x, y),
        (Err(x), Err(y)) => assert_eq!(x.to_string(), y.to_string()),
        _ => panic!("reads disagree: {a:?} vs {b:?}"),
    }
}

/// Reads `bytes` as `format` with the default options, with tight ones and a few bytes at
/// a time (which must agree with the whole read); checks every result. Whether the default
/// read succeeded.
fn read_both_ways(bytes: &[u8], format: Format) -> bool {
    let whole = read_points_from(bytes, format, "fuzz");
    let ok = check_read(&whole);
    let tight = ReadOptions::default()
        .with_max_points(20)
        .with_max_line_bytes(64);
    check_read(&read_points_from_with(bytes, format, "fuzz", &tight));
    let chunk = 1 + bytes.len() % 7;
    let slow = read_points_from_with(
        chunked(bytes, chunk),
        format,
        "fuzz",
        &ReadOptions::default(),
    );
    assert_same_read(&whole, &slow);
    ok
}

/// The reader of standard input: the same answer as the reader of the format it sniffs,
/// whether the bytes come at once or one at a time.
fn read_sniffed(bytes: &[u8]) -> bool {
    let options = ReadOptions::default();
    let sniffed = read_points_sniffed(bytes, "<stdin>", &options);
    let format = sniff_format(&bytes[..bytes.len().min(4)]);
    assert_same_read(
        &sniffed,
        &read_points_from_with(bytes, format, "<stdin>", &options),
    );
    assert_same_read(
        &sniffed,
        &read_points_sniffed(chunked(bytes, 1), "<stdin>", &options),
    );
    check_read(&sniffed)
}

/// A PLY read from a file, whose size the reader then knows: an accepted file reads as from
/// memory; a file is never accepted where the stream is refused.
fn read_ply_file(bytes: &[u8], seed: u64) -> bool {
    let path = std::env::temp_dir().join(format!(
        "cloudcurve-fuzz-lite-{}-{seed}.ply",
        std::process::id()
    ));
    std::fs::write(&path, bytes).unwrap();
    let from_file = read_points_with(&path, &ReadOptions::default());
    std::fs::remove_file(&path).unwrap();
    let ok = check_read(&from_file);
    match (read_points_from(bytes, Format::Ply, "m"), from_file) {
        (Ok(a), Ok(mut b)) => {
            b.source_name = a.source_name.clone();
            assert_eq!(a, b);
        }
        (Err(e), Ok(_)) => panic!("the stream is refused ({e}), the file accepted"),
        _ => {}
    }
    ok
}

fn valid_xyz(rng: &mut Rng) -> Vec<u8> {
    let columns = [2, 3, 6][rng.below(3)];
    let mut s = String::new();
    if rng.below(2) == 0 {
        s.push_str("# comment\nx y z\n");
    }
    for _ in 0..rng.below(30) + 1 {
        let row: Vec<String> = (0..columns)
            .map(|_| format!("{}", rng.range(-1e3, 1e3)))
            .collect();
        s.push_str(&row.join(if rng.below(2) == 0 { " " } else { "," }));
        s.push('\n');
    }
    s.into_bytes()
}

fn valid_ply(rng: &mut Rng) -> Vec<u8> {
    let n = rng.below(20) + 1;
    let format = ["ascii", "binary_little_endian", "binary_big_endian"][rng.below(3)];
    let props: &[&str] = if rng.below(2) == 0 {
        &["x", "y", "z"]
    } else {
        &["x", "y", "z", "nx", "ny", "nz"]
    };
    let ty = ["float", "double", "int", "uchar"][rng.below(4)];
    let mut b =
        format!("ply\nformat {format} 1.0\ncomment fuzz\nelement vertex {n}\n").into_bytes();
    for p in props {
        b.extend_from_slice(format!("property {ty} {p}\n").as_bytes());
    }
    b.extend_from_slice(b"element face 0\nproperty list uchar int vertex_indices\nend_header\n");
    for _ in 0..n {
        for _ in props.iter() {
            let v = rng.range(0.0, 100.0);
            match (format, ty) {
                ("ascii", "float" | "double") => b.extend_from_slice(format!("{v} ").as_bytes()),
                ("ascii", _) => b.extend_from_slice(format!("{} ", v as u8).as_bytes()),
                (f, t) => {
                    let le = f == "binary_little_endian";
                    let bytes: Vec<u8> = match t {
                        "float" if le => (v as f32).to_le_bytes().to_vec(),
                        "float" => (v as f32).to_be_bytes().to_vec(),
                        "double" if le => v.to_le_bytes().to_vec(),
                        "double" => v.to_be_bytes().to_vec(),
                        "int" if le => (v as i32).to_le_bytes().to_vec(),
                        "int" => (v as i32).to_be_bytes().to_vec(),
                        _ => vec![v as u8],
                    };
                    b.extend_from_slice(&bytes);
                }
            }
        }
        if format == "ascii" {
            b.push(b'\n');
        }
    }
    b
}

/// One to four random edits: overwrite, insert, delete, truncate or duplicate a range.
fn mutate(rng: &mut Rng, mut b: Vec<u8>) -> Vec<u8> {
    for _ in 0..rng.below(4) + 1 {
        let len = b.len();
        let at = if len == 0 { 0 } else { rng.below(len) };
        match rng.below(6) {
            0 if len > 0 => b[at] = rng.below(256) as u8,
            1 => b.insert(at, ALPHABET[rng.below(ALPHABET.len())]),
            2 if len > 0 => {
                b.remove(at);
            }
            3 => b.truncate(at),
            4 if len > 0 => {
                let end = (at + rng.below(16) + 1).min(len);
                let chunk = b[at..end].to_vec();
                b.splice(at..at, chunk);
            }
            _ if len > 0 => b[at] = [b'0', b'9', b'-', b' ', b'\n', b'.'][rng.below(6)],
            _ => {}
        }
    }
    b
}

#[test]
fn readers_never_panic_on_random_bytes() {
    for_seeds("random bytes", 10_000 * rounds() as u64, false, |seed| {
        let mut rng = Rng::new(seed);
        let len = rng.below(400);
        let mut bytes = random_bytes(&mut rng, len);
        if seed % 3 == 0 {
            let mut ply = b"ply\n".to_vec();
            ply.append(&mut bytes);
            bytes = ply;
        }
        let text = read_both_ways(&bytes, Format::Text);
        let sniffed = read_sniffed(&bytes);
        read_both_ways(&bytes, Format::Ply) || text || sniffed
    });
}

#[test]
fn readers_never_panic_on_mutated_files() {
    for_seeds("mutated XYZ", 8_000 * rounds() as u64, true, |seed| {
        let mut rng = Rng::new(seed);
        let valid = valid_xyz(&mut rng);
        let b = mutate(&mut rng, valid);
        read_both_ways(&b, Format::Text)
    });
    for_seeds("mutated PLY", 12_000 * rounds() as u64, true, |seed| {
        let mut rng = Rng::new(seed);
        let valid = valid_ply(&mut rng);
        if seed < 20 {
            // The generator itself writes readable files.
            read_points_from(valid.as_slice(), Format::Ply, "valid.ply").unwrap();
        }
        let b = mutate(&mut rng, valid);
        if seed % 20 == 0 {
            read_ply_file(&b, seed);
        }
        read_sniffed(&b);
        read_both_ways(&b, Format::Ply)
    });
}

/// A value to write: a short decimal, any magnitude, or not finite.
fn random_value(rng: &mut Rng) -> f64 {
    match rng.below(12) {
        0 => f64::NAN,
        1 => [f64::INFINITY, f64::NEG_INFINITY][rng.below(2)],
        2 => rng.range(-1.0, 1.0) * 10f64.powi(rng.below(600) as i32 - 300),
        3 => -0.0,
        _ => (rng.range(-1e4, 1e4) * 100.0).round() / 100.0,
    }
}

/// Rows `x y z nx ny nz` written as 6-column text or as PLY with normals (any encoding,
/// float or double, any property order, sometimes an extra property or a missing `nz`)
/// read back exactly when finite, and refused otherwise (as the `read_normals` target).
#[test]
fn normals_are_read_back_exactly_or_refused() {
    let names = ["x", "y", "z", "nx", "ny", "nz"];
    for_seeds("rows with normals", 3_000 * rounds() as u64, true, |seed| {
        let mut rng = Rng::new(seed ^ 0x6e6f726d);
        let rows: Vec<[f64; 6]> = (0..rng.below(25))
            .map(|_| {
                let finite = rng.below(6) != 0;
                std::array::from_fn(|_| {
                    let v = random_value(&mut rng);
                    if finite && !v.is_finite() {
                        1.5
                    } else {
                        v
                    }
                })
            })
            .collect();
        let (bytes, expected, format) = if rng.below(2) == 0 {
            let sep = [" ", "\t", ",", ";", " , "][rng.below(5)];
            let exponent = rng.below(2) == 0;
            let mut s = String::new();
            if rng.below(3) == 0 {
                s.push_str(&names.join(sep));
                s.push('\n');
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
                s.push_str(["\n", "\r\n", " # c\n"][rng.below(3)]);
            }
            let ok = !rows.is_empty() && rows.iter().flatten().all(|v| v.is_finite());
            (s.into_bytes(), ok.then(|| rows.clone()), Format::Text)
        } else {
            let encoding = ["ascii", "binary_little_endian", "binary_big_endian"][rng.below(3)];
            let double = rng.below(2) == 0;
            let partial = rng.below(8) == 0;
            let extra = rng.below(4) == 0;
            let mut props: Vec<usize> = (0..if partial { 5 } else { 6 }).collect();
            rng.shuffle(&mut props);
            let ty = if double { "double" } else { "float" };
            let mut b = format!(
                "ply\nformat {encoding} 1.0\nelement vertex {}\n",
                rows.len()
            )
            .into_bytes();
            if extra {
                b.extend_from_slice(b"property uchar flag\n");
            }
            for &p in &props {
                b.extend_from_slice(format!("property {ty} {}\n", names[p]).as_bytes());
            }
            b.extend_from_slice(b"end_header\n");
            let stored = |v: f64| if double { v } else { f64::from(v as f32) };
            for r in &rows {
                if extra {
                    if encoding == "ascii" {
                        b.extend_from_slice(b"7 ");
                    } else {
                        b.push(7);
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
        };
        let read = read_points_from(bytes.as_slice(), format, "n");
        check_read(&read);
        let slow = read_points_from(chunked(&bytes, 1 + rng.below(9)), format, "n");
        assert_same_read(&read, &slow);
        match (expected, read) {
            (Some(rows), Ok(t)) => {
                assert_eq!((t.dimension, t.len()), (3, rows.len()));
                let normals = t.normals.as_ref().expect("normals were written");
                for (i, r) in rows.iter().enumerate() {
                    let got = [&t.coords[3 * i..3 * i + 3], &normals[i][..]].concat();
                    assert_eq!(got, r, "seed {seed} row {i}");
                }
                true
            }
            (Some(_), Err(e)) => panic!("seed {seed}: a valid file was refused: {e}"),
            (None, Ok(t)) => panic!("seed {seed}: an invalid file was accepted: {t:?}"),
            (None, Err(_)) => false,
        }
    });
}

/// A small random cloud: 0–60 points from a mix of shapes, with duplicates, collinear runs
/// and huge or tiny magnitudes.
fn random_cloud<const D: usize>(rng: &mut Rng) -> Vec<Point<D>> {
    let n = rng.below(61);
    let scale = [1.0, 1e12, 1e-12, 1e6, 1e-6][rng.below(5)];
    let offset = [0.0, 1e12, -3e9, 1e-9][rng.below(4)];
    let kind = rng.below(5);
    let mut pts: Vec<Point<D>> = Vec::with_capacity(n);
    while pts.len() < n {
        let t = rng.range(0.0, 6.0);
        let p: Point<D> = match kind {
            // A thick arc.
            0 => std::array::from_fn(|k| match k {
                0 => t,
                1 => t.sin() + rng.range(-0.2, 0.2),
                _ => t.cos() + rng.range(-0.2, 0.2),
            }),
            // Exactly collinear.
            1 => std::array::from_fn(|k| t * (k as f64 + 1.0)),
            // Uniform noise.
            2 => std::array::from_fn(|_| rng.range(0.0, 6.0)),
            // A few distinct points, repeated.
            3 => std::array::from_fn(|k| (rng.below(3) + k) as f64),
            // Short collinear runs, offset from each other.
            _ => std::array::from_fn(|k| (t.floor() * 3.0 + k as f64) + (t.fract() * k as f64)),
        };
        let p = p.map(|c| c * scale + offset);
        pts.push(p);
        if rng.below(8) == 0 && pts.len() < n {
            pts.push(p); // a duplicate
        }
    }
    pts
}

/// The box of `points` grown on every side by its diagonal (and a rounding margin): `None`
/// for no points.
fn generous_box<const D: usize>(points: &[Point<D>]) -> Option<(Point<D>, Point<D>)> {
    let first = points.first()?;
    let (mut lo, mut hi) = (*first, *first);
    for p in points {
        for k in 0..D {
            lo[k] = lo[k].min(p[k]);
            hi[k] = hi[k].max(p[k]);
        }
    }
    let d = (0..D).map(|k| (hi[k] - lo[k]).powi(2)).sum::<f64>().sqrt();
    for k in 0..D {
        let margin = d + 1e-9 * lo[k].abs().max(hi[k].abs()) + f64::MIN_POSITIVE;
        lo[k] -= margin;
        hi[k] += margin;
    }
    Some((lo, hi))
}

fn assert_inside<const D: usize>(b: &(Point<D>, Point<D>), p: &Point<D>, what: &str) {
    assert!(
        (0..D).all(|k| p[k].is_finite() && p[k] >= b.0[k] && p[k] <= b.1[k]),
        "{what} {p:?} outside {b:?}"
    );
}

/// What an accepted reconstruction must satisfy (as the fuzz targets check it).
fn check_reconstruction<const D: usize>(
    pts: &[Point<D>],
    params: &ReconstructParams,
    rec: &Reconstruction<D>,
) {
    let b = generous_box(pts).unwrap();
    assert_eq!(rec.curve.samples.len(), params.samples);
    for s in &rec.curve.samples {
        assert_inside(&b, s, "sample");
    }
    let curve = rec.bspline();
    assert!(curve
        .control_points()
        .iter()
        .flatten()
        .all(|c| c.is_finite()));
    let (u0, u1) = curve.domain();
    assert!(u0 < u1);
    for i in 0..=8 {
        let u = u0 + (u1 - u0) * i as f64 / 8.0;
        assert_inside(&b, &curve.evaluate(u), "curve point");
    }
    assert!(rec.curve.fit.max_error.is_finite() && rec.curve.fit.rms_error.is_finite());
    assert!(rec.cloud.params.h.is_finite() && rec.cloud.params.h > 0.0);
    assert_eq!(rec.curve.params.degree, curve.degree());
    assert!(rec.curve.params.control_points > rec.curve.params.degree);
}

/// A length parameter: automatic, a share of the extent `d` (0 included), or a bad value.
fn random_length(rng: &mut Rng, d: f64) -> Option<f64> {
    match rng.below(10) {
        0..=5 => None,
        6 | 7 => Some(rng.uniform().powi(3) * 2.0 * d),
        8 => Some(d * 10f64.powi(-(rng.below(300) as i32))),
        _ => Some([0.0, -1.0, f64::NAN, f64::INFINITY, 1e300][rng.below(5)]),
    }
}

/// Random values for every parameter, mostly defaults (as the fuzz targets' `Params`).
fn random_params(rng: &mut Rng, seed: u64, d: f64) -> ReconstructParams {
    let mut params = ReconstructParams::default()
        .with_seed(seed)
        .with_samples(50);
    if rng.below(4) == 0 {
        params.control_points = Some(rng.below(12));
    }
    if rng.below(4) == 0 {
        params.degree = rng.below(5);
    }
    if rng.below(3) != 0 {
        return params;
    }
    let t = ThinParams::default();
    params.thin = ThinParams::default()
        .with_h0(random_length(rng, d))
        .with_eps_h(random_length(rng, d))
        .with_rho0([t.rho0, rng.uniform(), 0.0, 1.0][rng.below(4)])
        .with_h_max(random_length(rng, d))
        .with_adaptive(rng.below(4) != 0)
        .with_neighbourhood([Neighbourhood::Emst, Neighbourhood::Ball][rng.below(2)])
        .with_weight([Weight::Cubic, Weight::Gaussian][rng.below(2)])
        .with_tolerance(random_length(rng, d))
        .with_max_passes(rng.below(5))
        .with_min_neighbours([t.min_neighbours, rng.below(70)][rng.below(2)])
        .with_max_neighbours([t.max_neighbours, rng.below(300)][rng.below(2)])
        .with_work_points([t.work_points, rng.below(400)][rng.below(2)]);
    params.order_h = random_length(rng, d);
    params.fit_tolerance = random_length(rng, d);
    params.closed = [None, Some(false), Some(true)][rng.below(3)];
    params.samples = [50, 2, 1, 0, 300][rng.below(5)];
    params
}

fn reconstruct_is_total<const D: usize>(seed: u64) -> bool {
    let mut rng = Rng::new(seed ^ 0x5eed);
    let pts = random_cloud::<D>(&mut rng);
    let d = generous_box(&pts).map_or(1.0, |(lo, hi)| {
        (0..D).map(|k| (hi[k] - lo[k]).powi(2)).sum::<f64>().sqrt() / 3.0
    });
    let params = random_params(&mut rng, seed, d);
    match reconstruct(&pts, &params) {
        Ok(rec) => {
            check_reconstruction(&pts, &params, &rec);
            true
        }
        Err(e) => {
            assert!(!e.to_string().trim().is_empty());
            false
        }
    }
}

#[test]
fn reconstruct_never_panics_on_small_random_clouds_2d() {
    for_seeds(
        "2D clouds",
        1_500 * rounds() as u64,
        true,
        reconstruct_is_total::<2>,
    );
}

#[test]
fn reconstruct_never_panics_on_small_random_clouds_3d() {
    for_seeds(
        "3D clouds",
        1_500 * rounds() as u64,
        true,
        reconstruct_is_total::<3>,
    );
}

/// A pipe: a generated surface (64–400 points; from about 300 the generated spines are
/// accepted), half of them plain and half with a few points moved, normals edited, made up
/// or left out, a random radius and rounds; or a random cloud.
fn pipe_is_total(seed: u64) -> bool {
    let mut rng = Rng::new(seed ^ 0x9199e);
    let (mut points, normals) = if rng.below(5) == 0 {
        let mut pts = random_cloud::<3>(&mut rng);
        pts.extend(random_cloud::<3>(&mut rng));
        pts.extend(random_cloud::<3>(&mut rng));
        (pts, None)
    } else {
        let shape = Shape3::ALL[rng.below(3)];
        let n = 64 + rng.below(337);
        // Half of them plain pipes that should be accepted, the rest anything allowed.
        let plain = seed.is_multiple_of(2);
        let r = if plain { 0.3 } else { rng.range(0.01, 0.5) };
        let p = if plain { 0.02 } else { rng.range(0.0, 0.24) };
        match pipe_surface(shape, n, r, p, rng.below(2) == 0, seed) {
            Ok(s) => (s.points, s.normals),
            Err(e) => {
                assert!(!e.to_string().is_empty());
                return false;
            }
        }
    };
    let chaos = seed % 2 == 1;
    for _ in 0..if chaos { rng.below(4) } else { 0 } {
        let i = rng.below(points.len().max(1));
        if let Some(p) = points.get_mut(i) {
            p[rng.below(3)] += rng.range(-1.0, 1.0);
        }
    }
    let normals: Option<Vec<Point<3>>> = match if chaos { rng.below(5) } else { 4 } {
        0 => None,
        1 => normals.map(|mut n| {
            let len = n.len();
            n[rng.below(len)] = [[0.0; 3], [f64::NAN, 0.0, 1.0], [1e300; 3]][rng.below(3)];
            n
        }),
        2 => Some(
            (0..points.len() + rng.below(2))
                .map(|_| {
                    [
                        rng.range(-1.0, 1.0),
                        rng.range(-1.0, 1.0),
                        rng.range(-1.0, 1.0),
                    ]
                })
                .collect(),
        ),
        _ => normals,
    };
    let d = generous_box(&points).map_or(1.0, |(lo, hi)| {
        (0..3).map(|k| (hi[k] - lo[k]).powi(2)).sum::<f64>().sqrt() / 3.0
    });
    let params = if chaos {
        PipeParams::default()
            .with_radius(random_length(&mut rng, d))
            .with_rounds(rng.below(4))
    } else {
        PipeParams::default()
    }
    .with_seed(seed);
    match reconstruct_pipe(&points, normals.as_deref(), &params) {
        Ok(pipe) => {
            let b = generous_box(&points).unwrap();
            assert!(pipe.radius.value.is_finite() && pipe.radius.value > 0.0);
            for s in &pipe.spine.curve.samples {
                assert_inside(&b, s, "spine sample");
            }
            assert_eq!(pipe.surface_distances.len(), points.len());
            assert!(pipe.surface_distances.iter().all(|d| d.is_finite()));
            assert!(pipe.normals.iter().flatten().all(|c| c.is_finite()));
            let mesh = pipe.mesh(8).unwrap();
            assert!(mesh.vertices.iter().flatten().all(|c| c.is_finite()));
            true
        }
        Err(e) => {
            assert!(!e.to_string().trim().is_empty());
            false
        }
    }
}

#[test]
fn pipe_never_panics_on_small_random_surfaces() {
    for_seeds("pipes", 150 * rounds() as u64, true, pipe_is_total);
}

/// A small random network: one to three thick segments or arcs at random places and
/// directions (crossing, touching, apart), 0–300 points in all, at a random scale and
/// offset; or a random cloud.
fn random_network<const D: usize>(rng: &mut Rng) -> Vec<Point<D>> {
    if rng.below(4) == 0 {
        return random_cloud::<D>(rng);
    }
    let pieces = 1 + rng.below(3);
    let n = rng.below(301);
    let scale = [1.0, 1e6, 1e-6, 1e12][rng.below(4)];
    let offset = [0.0, 1e9, -3e6][rng.below(3)];
    let thick = [0.0, 0.02, 0.1, 0.4][rng.below(4)];
    let shapes: Vec<(Point<D>, Point<D>, bool)> = (0..pieces)
        .map(|_| {
            let a: Point<D> = std::array::from_fn(|_| rng.range(-1.0, 1.0));
            let b: Point<D> = std::array::from_fn(|_| rng.range(-1.0, 1.0));
            (a, b, rng.below(2) == 0)
        })
        .collect();
    (0..n)
        .map(|i| {
            let (a, b, bent) = shapes[i % pieces];
            let t = rng.uniform();
            let p: Point<D> = std::array::from_fn(|k| {
                let bend = if bent && k == 1 {
                    (t * 3.0).sin() * 0.3
                } else {
                    0.0
                };
                a[k] + t * (b[k] - a[k]) + bend + thick * rng.range(-1.0, 1.0)
            });
            p.map(|c| c * scale + offset)
        })
        .collect()
}

fn graph_is_total<const D: usize>(seed: u64) -> bool {
    use cloudcurve::graph::{reconstruct_graph, GraphParams};
    let mut rng = Rng::new(seed ^ 0x6a4a);
    let pts = random_network::<D>(&mut rng);
    let d = generous_box(&pts).map_or(1.0, |(lo, hi)| {
        (0..D).map(|k| (hi[k] - lo[k]).powi(2)).sum::<f64>().sqrt() / 3.0
    });
    let mut params = GraphParams::default().with_reconstruct(random_params(&mut rng, seed, d));
    if rng.below(3) == 0 {
        params.min_part = rng.below(40);
        params.max_turn_degrees = [40.0, 0.0, 179.0, 180.0, -5.0, f64::NAN][rng.below(6)];
        params.spur_factor = [3.0, 0.0, 0.5, 100.0, f64::INFINITY, -1.0][rng.below(6)];
    }
    match reconstruct_graph(&pts, &params) {
        Ok(g) => {
            let b = generous_box(&pts).unwrap();
            let mut seen = vec![false; pts.len()];
            for c in &g.curves {
                for s in &c.curve.samples {
                    assert_inside(&b, s, "network sample");
                }
                let curve = c.curve.bspline();
                assert!(curve
                    .control_points()
                    .iter()
                    .flatten()
                    .all(|x| x.is_finite()));
                assert_eq!(c.half_thickness.len(), c.curve.samples.len());
                assert!(c.point_indices.windows(2).all(|w| w[0] < w[1]));
                for &i in &c.point_indices {
                    assert!(
                        !std::mem::replace(&mut seen[i as usize], true),
                        "point {i} twice"
                    );
                }
            }
            for &i in &g.noise {
                assert!(
                    !std::mem::replace(&mut seen[i as usize], true),
                    "noise {i} twice"
                );
            }
            for n in &g.nodes {
                assert_inside(&b, &n.position, "node");
                assert!(n.curves.iter().all(|&(ci, _)| ci < g.curves.len()));
            }
            for per_point in [false, true] {
                let v = cloudcurve::io::graph_json::to_json(&g, &params, None, per_point);
                assert_eq!(v["curves"].as_array().map(Vec::len), Some(g.curves.len()));
            }
            true
        }
        Err(e) => {
            assert!(!e.to_string().trim().is_empty());
            false
        }
    }
}

#[test]
fn graph_never_panics_on_small_random_networks() {
    for_seeds(
        "2D networks",
        600 * rounds() as u64,
        true,
        graph_is_total::<2>,
    );
    for_seeds(
        "3D networks",
        300 * rounds() as u64,
        true,
        graph_is_total::<3>,
    );
}
