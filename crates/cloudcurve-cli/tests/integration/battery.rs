//! The bad-input battery (issue 5): every case runs the `cloudcurve` binary as a user would
//! and checks the answer. A refusal exits with status 2, prints one line on stderr that names
//! the file, line or parameter and what is wrong, never a panic or backtrace, and leaves no
//! output file (nor a temporary one). The cases that must succeed check that the curve is
//! finite (and straight, for collinear points).
//!
//! `RELIABILITY.md` at the repository root lists every case with the message it prints.

use super::util::{cloudcurve, sample_cloud, stderr, Dir};
use std::io::Write;
use std::time::{Duration, Instant};

/// Runs `args` in `d` and checks a clean refusal: status 2, exactly one stderr line of the
/// form `cloudcurve: error: …` containing every string of `expect`, no panic or backtrace
/// text, and no file in `d` besides those that were there before. Returns the message.
fn refused(d: &Dir, args: &[&str], expect: &[&str]) -> String {
    let before = d.entries();
    let o = cloudcurve(args, d.root());
    let e = stderr(&o);
    assert_eq!(o.status.code(), Some(2), "{args:?}: {e}");
    let lines: Vec<&str> = e.lines().collect();
    assert_eq!(lines.len(), 1, "{args:?}: not one line: {e}");
    assert!(lines[0].starts_with("cloudcurve: error: "), "{e}");
    for bad in ["panicked", "backtrace", "RUST_BACKTRACE"] {
        assert!(!e.contains(bad), "{args:?}: {e}");
    }
    for want in expect {
        assert!(e.contains(want), "{args:?}: {want:?} missing from {e}");
    }
    assert!(o.stdout.is_empty(), "{args:?}: stdout not empty");
    assert_eq!(d.entries(), before, "{args:?}: an output file was left");
    // Shown with `--nocapture`; RELIABILITY.md quotes these lines.
    let case = std::thread::current().name().unwrap_or("?").to_owned();
    eprintln!("battery case {case}: {}", lines[0]);
    lines[0].to_owned()
}

/// Writes `text` to `name` in a fresh directory and checks that `reconstruct` refuses it
/// with a message naming the file and containing `expect`.
fn refused_input(case: &str, name: &str, bytes: impl AsRef<[u8]>, expect: &[&str]) -> String {
    let d = Dir::new(case);
    d.write(name, bytes);
    let mut want = vec![name];
    want.extend_from_slice(expect);
    refused(&d, &["reconstruct", name, "-o", "out.json"], &want)
}

/// `reconstruct` of the sample cloud with one extra flag is refused naming `name`.
fn refused_parameter(case: &str, flag: &str, expect: &[&str]) -> String {
    let d = Dir::new(case);
    let input = sample_cloud();
    refused(
        &d,
        &[
            "reconstruct",
            input.to_str().unwrap(),
            "-o",
            "out.json",
            "--svg",
            "out.svg",
            flag,
        ],
        expect,
    )
}

/// Reconstructs `name` (written from `text`) and returns the result JSON; panics unless the
/// run succeeds and every sample and control point is finite.
fn succeeds(d: &Dir, name: &str, text: &str) -> serde_json::Value {
    d.write(name, text);
    let o = cloudcurve(&["reconstruct", name, "-o", "out.json", "-q"], d.root());
    assert!(o.status.success(), "{name}: {}", stderr(&o));
    let v = d.json("out.json");
    let samples = v["samples"].as_array().unwrap();
    assert!(samples.len() >= 2);
    for p in samples
        .iter()
        .chain(v["curve"]["control_points"].as_array().unwrap())
    {
        for c in p.as_array().unwrap() {
            assert!(c.as_f64().is_some_and(f64::is_finite), "{name}: {p}");
        }
    }
    v
}

fn coords(p: &serde_json::Value) -> Vec<f64> {
    p.as_array()
        .unwrap()
        .iter()
        .map(|c| c.as_f64().unwrap())
        .collect()
}

/// A thick noisy sine arc, `n` points with a fixed pseudo-random thickness.
fn sine_rows(n: usize, map: impl Fn(f64, f64) -> (f64, f64)) -> String {
    let mut s = String::new();
    let mut state = 0x9E37_79B9_7F4A_7C15u64;
    for i in 0..n {
        state ^= state << 13;
        state ^= state >> 7;
        state ^= state << 17;
        let u = (state >> 11) as f64 / (1u64 << 53) as f64;
        let t = 10.0 * i as f64 / n as f64;
        let (x, y) = map(t, t.sin() + 0.3 * (u - 0.5));
        s.push_str(&format!("{x:?} {y:?}\n"));
    }
    s
}

const TEXT_PLY_HEADER: &str =
    "ply\nformat ascii 1.0\nelement vertex 5\nproperty float x\nproperty float y\nend_header\n";

// ---- empty and tiny inputs --------------------------------------------------------------

#[test]
fn empty_file() {
    refused_input("empty", "empty.xyz", "", &["no points"]);
}

#[test]
fn header_only() {
    refused_input("header", "header.csv", "x,y,z\n", &["no points"]);
}

#[test]
fn one_point() {
    refused_input("one", "one.xyz", "1 2\n", &["at least 3 points, got 1"]);
}

#[test]
fn two_points() {
    refused_input(
        "two",
        "two.xyz",
        "1 2\n3 4\n",
        &["at least 3 points, got 2"],
    );
}

/// Three points cannot show an elongated neighbourhood (one needs at least 12 points): the
/// refusal says so, rather than calling them noise.
#[test]
fn three_points() {
    refused_input(
        "three",
        "three.xyz",
        "0 0\n1 1\n2 0\n",
        &["three.xyz: an adaptive MLS neighbourhood (--min-neighbours) needs at least 12 points, got 3"],
    );
}

#[test]
fn all_points_identical() {
    let text = "1.5 -2 3\n".repeat(50);
    refused_input(
        "identical",
        "same.xyz",
        text,
        &["no extent", "all 50 points coincide"],
    );
}

// ---- bad values and rows ----------------------------------------------------------------

#[test]
fn nan_value() {
    refused_input(
        "nan",
        "nan.xyz",
        "0 0\n1 NaN\n2 0\n",
        &["nan.xyz:2:", "column 2", "non-finite", "NaN"],
    );
}

#[test]
fn positive_infinity() {
    refused_input(
        "inf",
        "inf.xyz",
        "0 0\n1 1\ninf 0\n",
        &["inf.xyz:3:", "column 1", "non-finite"],
    );
}

#[test]
fn negative_infinity() {
    refused_input(
        "ninf",
        "ninf.csv",
        "0,0\n1,-inf\n",
        &["ninf.csv:2:", "column 2", "\"-inf\""],
    );
}

#[test]
fn non_numeric_field() {
    refused_input(
        "word",
        "word.xyz",
        "0 0\n1 1\n2 abc\n",
        &["word.xyz:3:", "column 2", "\"abc\" is not a number"],
    );
}

#[test]
fn rows_with_different_column_counts() {
    refused_input(
        "ragged",
        "ragged.xyz",
        "0 0 0\n1 1 1\n2 2\n",
        &["ragged.xyz:3:", "like the first row (3), found 2"],
    );
}

#[test]
fn four_columns() {
    refused_input(
        "four",
        "four.xyz",
        "0 0 0 1\n1 1 1 1\n",
        &[
            "four.xyz:1:",
            "expected 2, 3 or 6 numbers per row",
            "found 4",
        ],
    );
}

#[test]
fn five_columns() {
    refused_input(
        "five",
        "five.txt",
        "0 0 0 1 1\n",
        &["five.txt:1:", "found 5"],
    );
}

/// A 300 MB file that is one line of digits: refused after the 1 MiB line limit, so fast
/// and in bounded memory (on Unix the run gets a 400 MB address-space limit, below what
/// holding the line whole would need). The file is created once and read by both commands.
#[test]
fn single_300_mb_line() {
    let d = Dir::new("hugeline");
    {
        let f = std::fs::File::create(d.path("line.xyz")).unwrap();
        let mut w = std::io::BufWriter::with_capacity(1 << 20, f);
        let chunk = vec![b'7'; 1 << 20];
        for _ in 0..300 {
            w.write_all(&chunk).unwrap();
        }
        w.flush().unwrap();
    }
    for cmd in ["reconstruct", "pipe"] {
        let t = Instant::now();
        let e = refused(
            &d,
            &[cmd, "line.xyz", "-o", "out.json"],
            &["line.xyz:1:", "longer than 1048576 bytes"],
        );
        assert!(t.elapsed() < Duration::from_secs(10), "{cmd} too slow: {e}");
    }
    #[cfg(unix)]
    {
        let bin = env!("CARGO_BIN_EXE_cloudcurve");
        let o = std::process::Command::new("sh")
            .arg("-c")
            .arg(format!(
                "ulimit -v 400000 && exec '{bin}' reconstruct line.xyz -o out.json"
            ))
            .current_dir(d.root())
            .output()
            .unwrap();
        assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
        assert!(stderr(&o).contains("longer than"), "{}", stderr(&o));
    }
}

#[test]
fn not_text_binary_bytes() {
    let bytes: Vec<u8> = (0..4096u32).map(|i| (i * 7919 % 251) as u8).collect();
    refused_input(
        "binary",
        "scan.xyz",
        bytes,
        &["scan.xyz:1:", "not a text point file"],
    );
}

#[test]
fn invalid_utf8_text() {
    refused_input(
        "utf8",
        "latin.xyz",
        b"0 0\n1 1\n\xe9t\xe9 2\n",
        &["latin.xyz:3:", "invalid UTF-8"],
    );
}

// ---- PLY --------------------------------------------------------------------------------

#[test]
fn truncated_binary_ply() {
    let mut b = b"ply\nformat binary_little_endian 1.0\nelement vertex 100\n\
                  property float x\nproperty float y\nend_header\n"
        .to_vec();
    for i in 0..10 {
        b.extend_from_slice(&(i as f32).to_le_bytes());
        b.extend_from_slice(&(i as f32).sin().to_le_bytes());
    }
    b.extend_from_slice(&[1, 2, 3]); // half a float
    refused_input(
        "truncply",
        "cut.ply",
        b,
        &[
            "cut.ply:3:",
            "declares 100 \"vertex\" rows",
            "can hold at most 10",
        ],
    );
}

#[test]
fn ply_with_fewer_rows_than_its_header() {
    let text = format!("{TEXT_PLY_HEADER}0 0\n1 1\n2 0\n");
    refused_input(
        "shortply",
        "short.ply",
        text,
        &["short.ply:9:", "ends after 3 of the 5 \"vertex\" rows"],
    );
}

#[test]
fn ply_with_more_rows_than_its_header() {
    let text = format!("{TEXT_PLY_HEADER}0 0\n1 1\n2 0\n3 1\n4 0\n5 1\n");
    refused_input(
        "longply",
        "long.ply",
        text,
        &["long.ply:12:", "header counts disagree with the body"],
    );
}

#[test]
fn ply_without_xyz() {
    let text = "ply\nformat ascii 1.0\nelement vertex 3\nproperty float u\nproperty float v\n\
                end_header\n0 0\n1 1\n2 0\n";
    refused_input("noxyz", "uv.ply", text, &["uv.ply:3:", "no \"x\" property"]);
}

#[test]
fn ply_named_file_that_is_not_ply() {
    refused_input(
        "notply",
        "fake.ply",
        "0 0\n1 1\n",
        &["fake.ply:1:", "not a PLY file"],
    );
}

// ---- paths ------------------------------------------------------------------------------

#[test]
fn unknown_extension() {
    refused_input(
        "ext",
        "cloud.obj",
        "0 0\n1 1\n2 0\n",
        &["unknown file extension \".obj\"", ".xyz, .txt"],
    );
}

/// A LAS 1.2 file, point format 0 (20-byte records), scale 1 mm, offset (1000, 2000, 0),
/// written byte by byte from the specification (ASPRS LAS 1.2 §2.2, §2.6) so the test does
/// not depend on the reader's own crate. `declared` is the point count the header states.
fn las_bytes(points: &[([f64; 3], u8)], declared: u32) -> Vec<u8> {
    let (scale, offset): (f64, [f64; 3]) = (0.001, [1000.0, 2000.0, 0.0]);
    let mut b = Vec::with_capacity(227 + 20 * points.len());
    b.extend_from_slice(b"LASF");
    b.extend_from_slice(&[0; 4]); // file source id, global encoding
    b.extend_from_slice(&[0; 16]); // GUID
    b.extend_from_slice(&[1, 2]); // version 1.2
    b.extend_from_slice(&[0; 64]); // system identifier, generating software
    b.extend_from_slice(&[0; 4]); // creation day and year
    b.extend_from_slice(&227u16.to_le_bytes()); // header size
    b.extend_from_slice(&227u32.to_le_bytes()); // offset to point data
    b.extend_from_slice(&0u32.to_le_bytes()); // variable-length records
    b.push(0); // point data format 0
    b.extend_from_slice(&20u16.to_le_bytes()); // record length
    b.extend_from_slice(&declared.to_le_bytes());
    b.extend_from_slice(&declared.to_le_bytes()); // points by return: all first returns
    b.extend_from_slice(&[0; 16]);
    for _ in 0..3 {
        b.extend_from_slice(&scale.to_le_bytes());
    }
    for o in offset {
        b.extend_from_slice(&f64::to_le_bytes(o));
    }
    for axis in 0..3 {
        let values = points.iter().map(|(p, _)| p[axis]);
        let max = values.clone().fold(f64::NEG_INFINITY, f64::max);
        let min = values.fold(f64::INFINITY, f64::min);
        b.extend_from_slice(&max.to_le_bytes());
        b.extend_from_slice(&min.to_le_bytes());
    }
    assert_eq!(b.len(), 227);
    for (p, class) in points {
        for axis in 0..3 {
            let n = ((p[axis] - offset[axis]) / scale).round() as i32;
            b.extend_from_slice(&n.to_le_bytes());
        }
        b.extend_from_slice(&0u16.to_le_bytes()); // intensity
        b.push(0b0000_1001); // return 1 of 1
        b.push(*class);
        b.extend_from_slice(&[0, 0, 0, 0]); // scan angle, user data, point source id
    }
    b
}

/// A helix of wire points (class 14) among scattered ground points (class 2).
fn wire_over_ground() -> Vec<([f64; 3], u8)> {
    let mut points = Vec::new();
    let mut state = 12345u64;
    let mut unit = move || {
        state = state
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (state >> 11) as f64 / (1u64 << 53) as f64
    };
    for i in 0..3000 {
        let t = i as f64 / 3000.0 * 12.0;
        let jitter = [unit() - 0.5, unit() - 0.5, unit() - 0.5];
        let p = [
            1000.0 + 10.0 * t.cos() + 0.4 * jitter[0],
            2000.0 + 10.0 * t.sin() + 0.4 * jitter[1],
            3.0 * t + 0.4 * jitter[2],
        ];
        points.push((p, 14));
    }
    for _ in 0..2000 {
        let p = [990.0 + 20.0 * unit(), 1990.0 + 20.0 * unit(), -5.0 + unit()];
        points.push((p, 2));
    }
    points
}

#[test]
fn las_file_with_a_class_filter() {
    let d = Dir::new("las");
    let points = wire_over_ground();
    d.write("line.las", las_bytes(&points, points.len() as u32));
    let args = [
        "reconstruct",
        "line.las",
        "--class",
        "14",
        "-o",
        "out.json",
        "-q",
    ];
    let o = cloudcurve(&args, d.root());
    assert!(o.status.success(), "{}", stderr(&o));
    let v = d.json("out.json");
    assert_eq!(v["input_points"], 3000);
    assert_eq!(v["dimension"], 3);
    // The helix climbs 36 over its 12 radians: the curve spans it.
    let z: Vec<f64> = v["samples"]
        .as_array()
        .unwrap()
        .iter()
        .map(|p| coords(p)[2])
        .collect();
    let (lo, hi) = z
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &z| {
            (a.min(z), b.max(z))
        });
    assert!(lo < 0.5 && hi > 35.5, "{lo} {hi}");
    std::fs::remove_file(d.path("out.json")).unwrap();

    refused(
        &d,
        &["reconstruct", "line.las", "--class", "13,15", "-o", "out.json"],
        &["line.las: no point of class 13, 15 among the file's 5000 points (classes present: 2 (2000), 14 (3000)"],
    );
}

#[test]
fn truncated_las() {
    let points = wire_over_ground();
    let mut b = las_bytes(&points, points.len() as u32);
    b.truncate(227 + 20 * 1000 + 7);
    refused_input(
        "trunclas",
        "cut.las",
        b,
        &[
            "declares 5000 point records of 20 bytes",
            "hold at most 1000",
        ],
    );
}

#[test]
fn las_named_file_that_is_not_las() {
    refused_input("fakelas", "fake.las", "0 0 0\n1 1 1\n", &["not a LAS file"]);
}

#[test]
fn class_filter_on_text_input() {
    let d = Dir::new("classtext");
    let input = sample_cloud();
    let input = input.to_str().unwrap();
    refused(
        &d,
        &["reconstruct", input, "--class", "14", "-o", "out.json"],
        &["applies to LAS/LAZ input only"],
    );
}

#[test]
fn directory_as_input() {
    let d = Dir::new("dirinput");
    std::fs::create_dir(d.path("scan.xyz")).unwrap();
    refused(
        &d,
        &["reconstruct", "scan.xyz", "-o", "out.json"],
        &["scan.xyz: is a directory, not a point file"],
    );
    // Without an extension too: the directory is named as such, not as a missing extension.
    std::fs::create_dir(d.path("scans")).unwrap();
    refused(
        &d,
        &["reconstruct", "scans", "-o", "out.json"],
        &["scans: is a directory, not a point file"],
    );
}

#[test]
fn missing_input_file() {
    let d = Dir::new("missing");
    refused(
        &d,
        &["reconstruct", "nope.xyz", "-o", "out.json"],
        &["nope.xyz: cannot open", "No such file"],
    );
    refused(
        &d,
        &["pipe", "nope.ply", "-o", "out.json"],
        &["nope.ply: cannot open"],
    );
}

#[test]
fn output_directory_missing() {
    let d = Dir::new("nooutdir");
    let input = sample_cloud();
    refused(
        &d,
        &[
            "reconstruct",
            input.to_str().unwrap(),
            "-o",
            "nodir/out.json",
        ],
        &[
            "cannot write nodir/out.json",
            "output directory nodir does not exist",
        ],
    );
}

/// The parent of the output path is a regular file: nothing can be created under it.
#[test]
fn output_path_not_writable() {
    let d = Dir::new("notwritable");
    d.write("file.txt", "I am a file\n");
    let input = sample_cloud();
    let e = refused(
        &d,
        &[
            "reconstruct",
            input.to_str().unwrap(),
            "-o",
            "out.json",
            "--svg",
            "file.txt/fig.svg",
        ],
        &[
            "cannot write file.txt/fig.svg",
            "file.txt is not a directory",
        ],
    );
    // The SVG is the second output: the JSON before it is not left behind either, since
    // every output is renamed into place only when all of them are written.
    assert!(!e.contains("out.json"), "{e}");
    assert!(!d.path("out.json").exists());
}

// ---- hard but valid clouds ----------------------------------------------------------------

#[test]
fn coordinates_near_1e12_give_a_finite_curve() {
    let d = Dir::new("big");
    let v = succeeds(&d, "far.xyz", &sine_rows(1000, |x, y| (x + 1e12, y + 1e12)));
    for p in v["samples"].as_array().unwrap() {
        let c = coords(p);
        assert!(
            (c[0] - 1e12).abs() < 20.0 && (c[1] - 1e12).abs() < 3.0,
            "{c:?}"
        );
    }
}

#[test]
fn coordinates_near_1e_minus_12_give_a_finite_curve() {
    let d = Dir::new("tiny");
    let v = succeeds(
        &d,
        "tiny.xyz",
        &sine_rows(1000, |x, y| (x * 1e-12, y * 1e-12)),
    );
    for p in v["samples"].as_array().unwrap() {
        let c = coords(p);
        assert!(c[0].abs() < 2e-11 && c[1].abs() < 3e-12, "{c:?}");
    }
    // The curve spans the cloud, not a point.
    let s = v["samples"].as_array().unwrap();
    let (a, b) = (coords(&s[0]), coords(s.last().unwrap()));
    assert!((a[0] - b[0]).abs() > 5e-12, "{a:?} {b:?}");
}

#[test]
fn coordinates_near_1e15_are_refused_for_their_precision() {
    refused_input(
        "offset",
        "offset.xyz",
        sine_rows(1000, |x, y| (x + 1e15, y)),
        &["held to steps of 1.250e-1", "relative to a nearby origin"],
    );
}

#[test]
fn a_cloud_scaled_by_1e_minus_200_is_refused_for_its_scale() {
    refused_input(
        "scaled",
        "scaled.xyz",
        sine_rows(1000, |x, y| (x * 1e-200, y * 1e-200)),
        &[
            "outside the range 1e-50 to 1e50",
            "multiply the coordinates by 1e199",
        ],
    );
}

#[test]
fn collinear_points_give_a_straight_curve() {
    let d = Dir::new("line");
    let text: String = (0..500)
        .map(|i| format!("{:?} {:?}\n", i as f64 * 0.01, 2.0 * i as f64 * 0.01))
        .collect();
    let v = succeeds(&d, "line.xyz", &text);
    assert_eq!(v["closed"], false);
    for p in v["samples"].as_array().unwrap() {
        let c = coords(p);
        assert!((c[1] - 2.0 * c[0]).abs() < 1e-9, "{c:?}");
    }
}

#[test]
fn two_disjoint_clusters_are_named_with_their_sizes() {
    let mut text = sine_rows(1000, |x, y| (0.3 * x, y));
    text.push_str(&sine_rows(600, |x, y| (0.3 * x + 20.0, y)));
    refused_input(
        "clusters",
        "two.xyz",
        text,
        // Sizes are thin points: a few at the squeezed sine's sharp crests may be cut off
        // as strays and are not named as a part.
        &["not curve-like", "2 separate parts (sizes 99", ", 600)"],
    );
}

#[test]
fn each_part_of_two_clusters_is_reconstructed_with_component() {
    let d = Dir::new("clusters-component");
    let mut text = sine_rows(1000, |x, y| (x, y));
    text.push_str(&sine_rows(600, |x, y| (x + 20.0, y)));
    d.write("two.xyz", &text);
    for (k, lo, hi) in [("0", -1.0, 11.0), ("1", 19.0, 31.0)] {
        let out = format!("part{k}.json");
        let o = cloudcurve(
            &["reconstruct", "two.xyz", "-o", &out, "-q", "--component", k],
            d.root(),
        );
        assert!(o.status.success(), "--component {k}: {}", stderr(&o));
        let v = d.json(&out);
        assert_eq!(v["parameters"]["component"], k.parse::<u64>().unwrap());
        for p in v["samples"].as_array().unwrap() {
            let x = coords(p)[0];
            assert!(x > lo && x < hi, "--component {k}: sample at x = {x}");
        }
    }
    let msg = refused(
        &d,
        &[
            "reconstruct",
            "two.xyz",
            "-o",
            "part2.json",
            "--component",
            "2",
        ],
        &[
            "component",
            "2 part(s)",
            "sizes 1000, 600",
            "0 is the largest",
        ],
    );
    assert!(!d.path("part2.json").exists(), "{msg}");
}

#[test]
fn scattered_outliers_are_set_aside_and_counted() {
    let d = Dir::new("outliers");
    let mut text = sine_rows(2000, |x, y| (x, y));
    // 40 points (2%) on a coarse lattice over the bounding box, away from the band.
    for i in 0..40 {
        let x = 10.0 * ((i * 7) % 40) as f64 / 40.0;
        let y = if i % 2 == 0 { 2.5 } else { -2.5 };
        text.push_str(&format!("{x:?} {y:?}\n"));
    }
    let v = succeeds(&d, "noisy.xyz", &text);
    let o = &v["diagnostics"]["outliers"];
    assert_eq!(o["applied"], true);
    assert_eq!(o["rejected"], 40, "{o}");
    let idx: Vec<u64> = o["rejected_indices"]
        .as_array()
        .unwrap()
        .iter()
        .map(|x| x.as_u64().unwrap())
        .collect();
    assert_eq!(idx, (2000..2040).collect::<Vec<u64>>());
    for p in v["samples"].as_array().unwrap() {
        assert!(coords(p)[1].abs() < 1.5, "{p}");
    }
    // --keep-outliers turns the step off.
    let o = cloudcurve(
        &[
            "reconstruct",
            "noisy.xyz",
            "-o",
            "kept.json",
            "-q",
            "--keep-outliers",
        ],
        d.root(),
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let v = d.json("kept.json");
    assert_eq!(v["diagnostics"]["outliers"]["applied"], false);
    assert_eq!(v["diagnostics"]["outliers"]["rejected"], 0);
}

#[test]
fn bad_outlier_parameters_are_named() {
    refused_parameter(
        "outlier-factor",
        "--outlier-factor=0.5",
        &["outlier-factor", "greater than 1"],
    );
    refused_parameter("outlier-k", "--outlier-k=0", &["outlier-k"]);
}

#[test]
fn uniform_noise_is_not_curve_like() {
    let mut state = 12345u64;
    let mut next = || {
        state = state
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (state >> 11) as f64 / (1u64 << 53) as f64
    };
    let text: String = (0..2000)
        .map(|_| format!("{:?} {:?}\n", 10.0 * next(), 10.0 * next()))
        .collect();
    refused_input(
        "noise",
        "noise.xyz",
        text,
        &["not curve-like", "noise or a filled region"],
    );
}

// ---- parameters ---------------------------------------------------------------------------

#[test]
fn negative_h0() {
    refused_parameter("h0", "--h0=-1", &["parameter h0 = -1 is invalid"]);
}

#[test]
fn rho0_above_one() {
    refused_parameter(
        "rho0big",
        "--rho0=1.5",
        &["parameter rho0 = 1.5 is invalid", "between 0 and 1"],
    );
}

#[test]
fn rho0_zero() {
    refused_parameter(
        "rho0zero",
        "--rho0=0",
        &["parameter rho0 = 0 is invalid", "between 0 and 1"],
    );
}

#[test]
fn degree_zero() {
    refused_parameter(
        "degree",
        "--degree=0",
        &["parameter degree = 0 is invalid", "at least 1"],
    );
}

#[test]
fn more_control_points_than_points() {
    refused_parameter(
        "cps",
        "--control-points=100000",
        &[
            "parameter control-points = 100000 is invalid",
            "allows 3 to",
        ],
    );
}

#[test]
fn one_sample() {
    refused_parameter(
        "samples",
        "--samples=1",
        &["parameter samples = 1 is invalid", "at least 2 samples"],
    );
}

#[test]
fn zero_passes() {
    refused_parameter(
        "passes",
        "--passes=0",
        &["parameter passes = 0 is invalid", "at least one pass"],
    );
}

#[test]
fn non_numeric_parameter_is_refused_by_the_parser() {
    // clap's own message is several lines; it still exits 2 and writes nothing.
    let d = Dir::new("clapbad");
    let input = sample_cloud();
    let o = cloudcurve(
        &[
            "reconstruct",
            input.to_str().unwrap(),
            "-o",
            "out.json",
            "--h0",
            "abc",
        ],
        d.root(),
    );
    assert_eq!(o.status.code(), Some(2));
    let e = stderr(&o);
    assert!(
        e.contains("--h0") && e.contains("abc") && !e.contains("panicked"),
        "{e}"
    );
    assert!(d.entries().is_empty());
}

// ---- resource guard ------------------------------------------------------------------------

#[test]
fn max_points_limit_names_the_limit_and_the_flag() {
    let d = Dir::new("maxpoints");
    let input = sample_cloud();
    let input = input.to_str().unwrap();
    refused(
        &d,
        &[
            "reconstruct",
            input,
            "-o",
            "out.json",
            "--max-points",
            "999",
        ],
        &["spiral.xyz:1000:", "more than 999 points", "--max-points"],
    );
    // Exactly at the limit is accepted.
    let o = cloudcurve(
        &[
            "reconstruct",
            input,
            "-o",
            "out.json",
            "--max-points",
            "1000",
            "-q",
        ],
        d.root(),
    );
    assert!(o.status.success(), "{}", stderr(&o));
    std::fs::remove_file(d.path("out.json")).unwrap();
    // `pipe` has the same guard, also for PLY headers.
    d.write(
        "p.ply",
        "ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\nproperty float y\n\
         property float z\nend_header\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n",
    );
    refused(
        &d,
        &["pipe", "p.ply", "-o", "out.json", "--max-points", "3"],
        &["p.ply:3:", "more than 3 points", "--max-points"],
    );
}

// ---- pipe ------------------------------------------------------------------------------------

#[test]
fn pipe_refuses_bad_input_the_same_way() {
    let d = Dir::new("pipebad");
    d.write("empty.xyz", "");
    refused(
        &d,
        &["pipe", "empty.xyz", "-o", "out.json", "--mesh", "m.stl"],
        &["empty.xyz: no points"],
    );
    d.write("few.xyz", "0 0 0\n1 0 0\n");
    refused(
        &d,
        &["pipe", "few.xyz", "-o", "out.json", "--mesh", "m.stl"],
        &["few.xyz: "],
    );
}
