//! A bounded, seeded random-input test that runs on stable Rust (issue 5, item 3): random
//! byte strings and mutated valid XYZ/PLY files through the readers, and small random clouds
//! through the whole pipeline in 2D and 3D. Every call must return `Ok` or `Err`, never
//! panic; a cloud that is read or reconstructed must be finite.
//!
//! The seeds are fixed, so a failure names its case and reproduces. Raise
//! `CLOUDCURVE_FUZZ_ROUNDS` (a multiplier, default 1) to run longer.

use std::panic::{catch_unwind, AssertUnwindSafe};

use cloudcurve::io::{read_points_from, read_points_from_with, Format, ReadOptions};
use cloudcurve::reconstruct::{reconstruct, ReconstructParams};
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

/// Reads `bytes` as `format` with the default options and with tight ones; checks a
/// returned table. Whether the default read succeeded.
fn read_both_ways(bytes: &[u8], format: Format) -> bool {
    let ok = read_points_from(bytes, format, "fuzz").is_ok();
    let tight = ReadOptions::default()
        .with_max_points(20)
        .with_max_line_bytes(64);
    for table in [
        read_points_from(bytes, format, "fuzz"),
        read_points_from_with(bytes, format, "fuzz", &tight),
    ]
    .into_iter()
    .flatten()
    {
        assert!(matches!(table.dimension, 2 | 3));
        assert!(!table.is_empty());
        assert_eq!(table.coords.len(), table.len() * table.dimension);
        assert!(table.coords.iter().all(|c| c.is_finite()));
        if let Some(n) = &table.normals {
            assert_eq!(n.len(), table.len());
            assert!(n.iter().flatten().all(|c| c.is_finite()));
        }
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
        read_both_ways(&bytes, Format::Ply) || text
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
        read_both_ways(&b, Format::Ply)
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

fn reconstruct_is_total<const D: usize>(seed: u64) -> bool {
    let mut rng = Rng::new(seed ^ 0x5eed);
    let pts = random_cloud::<D>(&mut rng);
    let mut params = ReconstructParams {
        seed,
        samples: 50,
        ..ReconstructParams::default()
    };
    if rng.below(4) == 0 {
        params.control_points = Some(rng.below(12));
    }
    if rng.below(4) == 0 {
        params.degree = rng.below(5);
    }
    if let Ok(rec) = reconstruct(&pts, &params) {
        assert_eq!(rec.samples.len(), 50);
        assert!(
            rec.samples.iter().flatten().all(|c| c.is_finite()),
            "non-finite sample"
        );
        assert!(rec
            .curve()
            .control_points()
            .iter()
            .flatten()
            .all(|c| c.is_finite()));
        return true;
    }
    false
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
