//! `cloudcurve graph`: a cloud of two separate curves gives two curves with four free ends
//! and every output file; noise is refused with exit status 2 and no file; the same input
//! gives the same bytes.

use super::util::{cloudcurve, stderr, Dir};
use cloudcurve::generate::{curve2, GenerateParams, Shape2};

/// An arc and a sine moved 12 units up, clear of it, as an `.xyz` text.
fn two_curves() -> String {
    let params = GenerateParams::new().with_points(700).with_seed(5);
    let a = curve2(Shape2::Arc, &params).unwrap().points;
    let b = curve2(Shape2::Sine, &params).unwrap().points;
    a.iter()
        .map(|p| format!("{:?} {:?}\n", p[0], p[1]))
        .chain(b.iter().map(|p| format!("{:?} {:?}\n", p[0], p[1] + 12.0)))
        .collect()
}

const OUTPUTS: [&str; 7] = [
    "g.json", "g.svg", "g.dxf", "g.igs", "g.step", "g.ply", "g.swc",
];

/// `cloudcurve graph two.xyz` with every output, in `d`.
fn run_all(d: &Dir) -> std::process::Output {
    cloudcurve(
        &[
            "graph",
            "two.xyz",
            "-o",
            "g.json",
            "--svg",
            "g.svg",
            "--cad",
            "g.dxf",
            "--cad",
            "g.igs",
            "--cad",
            "g.step",
            "--ply",
            "g.ply",
            "--swc",
            "g.swc",
            "--per-point",
        ],
        d.root(),
    )
}

#[test]
fn two_separate_curves_give_two_curves_and_every_output() {
    let d = Dir::new("graph-two");
    d.write("two.xyz", two_curves());
    let o = run_all(&d);
    assert!(o.status.success(), "{}", stderr(&o));
    let summary = stderr(&o);
    assert!(
        summary.contains("1400 points (2D) → 2 curves in 2 parts, 0 junctions, 0 crossings, 4 ends → g.json, g.svg"),
        "{summary}"
    );
    let mut want: Vec<String> = OUTPUTS.iter().map(|s| s.to_string()).collect();
    want.push("two.xyz".into());
    want.sort();
    assert_eq!(d.entries(), want);

    let v = d.json("g.json");
    assert_eq!(v["format"], "cloudcurve-graph");
    assert_eq!(v["dimension"], 2);
    assert_eq!(v["input_points"], 1400);
    let curves = v["curves"].as_array().unwrap();
    assert_eq!(curves.len(), 2);
    let nodes = v["nodes"].as_array().unwrap();
    assert_eq!(nodes.len(), 4);
    assert!(nodes.iter().all(|n| n["kind"] == "end"));
    // Each curve's input points are one of the two generated clouds (outliers aside).
    for c in curves {
        let idx = c["point_indices"].as_array().unwrap();
        let first = idx[0].as_u64().unwrap() < 700;
        assert!(idx.iter().all(|i| (i.as_u64().unwrap() < 700) == first));
        assert_eq!(
            c["half_thickness"].as_array().unwrap().len(),
            c["samples"].as_array().unwrap().len()
        );
    }
    assert!(v.get("timings_ms").is_none());

    // The other outputs hold both curves.
    let svg = d.text("g.svg");
    assert_eq!(svg.matches("class=\"network-curve\"").count(), 2);
    assert_eq!(d.text("g.dxf").matches("\n  0\nSPLINE\n").count(), 2);
    assert_eq!(
        d.text("g.step")
            .matches("=B_SPLINE_CURVE_WITH_KNOTS(")
            .count(),
        2
    );
    let igs = d.text("g.igs");
    assert_eq!(igs.lines().filter(|l| &l[72..73] == "D").count(), 4);
    let ply = d.text("g.ply");
    let samples: usize = curves
        .iter()
        .map(|c| c["samples"].as_array().unwrap().len())
        .sum();
    assert!(
        ply.contains(&format!("element vertex {samples}\n")),
        "{ply:.300}"
    );
    assert!(ply.contains(&format!("element edge {}\n", samples - 2)));
    // SWC: one root per curve (the two are not connected), parents before children.
    let swc = d.text("g.swc");
    let rows: Vec<Vec<&str>> = swc
        .lines()
        .filter(|l| !l.starts_with('#'))
        .map(|l| l.split(' ').collect())
        .collect();
    assert_eq!(rows.len(), samples);
    assert_eq!(rows.iter().filter(|r| r[6] == "-1").count(), 2);
    for (i, r) in rows.iter().enumerate() {
        assert_eq!(r.len(), 7);
        assert_eq!(r[0].parse::<usize>().unwrap(), i + 1);
        let parent: i64 = r[6].parse().unwrap();
        assert!(parent == -1 || (1..=i as i64).contains(&parent), "{r:?}");
        assert_eq!(r[4], "0.0");
    }
}

#[test]
fn the_same_input_gives_the_same_bytes() {
    let d = Dir::new("graph-same");
    d.write("two.xyz", two_curves());
    let o = run_all(&d);
    assert!(o.status.success(), "{}", stderr(&o));
    let first: Vec<Vec<u8>> = OUTPUTS.iter().map(|f| d.read(f)).collect();
    let o = run_all(&d);
    assert!(o.status.success(), "{}", stderr(&o));
    for (f, bytes) in OUTPUTS.iter().zip(&first) {
        assert!(!bytes.is_empty(), "{f}");
        assert!(&d.read(f) == bytes, "{f} differs between two runs");
    }
    // `--timings` adds the wall time, `-q` silences the summary.
    let o = cloudcurve(
        &["graph", "two.xyz", "-o", "t.json", "--timings", "-q"],
        d.root(),
    );
    assert!(o.status.success(), "{}", stderr(&o));
    assert_eq!(stderr(&o), "");
    assert!(d.json("t.json")["timings_ms"]["total"].as_f64().unwrap() > 0.0);
}

#[test]
fn noise_is_not_curve_like_and_leaves_no_file() {
    let mut state = 777u64;
    let mut next = || {
        state = state
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (state >> 11) as f64 / (1u64 << 53) as f64
    };
    let text: String = (0..2000)
        .map(|_| format!("{:?} {:?}\n", 10.0 * next(), 10.0 * next()))
        .collect();
    let d = Dir::new("graph-noise");
    d.write("noise.xyz", text);
    let o = cloudcurve(
        &[
            "graph",
            "noise.xyz",
            "-o",
            "g.json",
            "--svg",
            "g.svg",
            "--swc",
            "g.swc",
        ],
        d.root(),
    );
    assert_eq!(o.status.code(), Some(2));
    let e = stderr(&o);
    assert!(e.starts_with("cloudcurve: error: noise.xyz: "), "{e}");
    assert!(
        e.contains("not curve-like") && e.contains("noise or a filled region"),
        "{e}"
    );
    assert_eq!(d.entries(), ["noise.xyz"]);
}

#[test]
fn bad_parameters_are_refused_before_any_work() {
    let d = Dir::new("graph-bad");
    d.write("two.xyz", two_curves());
    for (flags, needle) in [
        (&["--max-turn", "95"][..], "max-turn"),
        (&["--spur-factor=-1"][..], "spur-factor"),
        (&["--min-part", "1"][..], "min-part"),
        (&["--cad", "g.3dm"][..], "cad"),
    ] {
        let mut args = vec!["graph", "two.xyz", "-o", "g.json"];
        args.extend_from_slice(flags);
        let o = cloudcurve(&args, d.root());
        assert_eq!(o.status.code(), Some(2), "{flags:?}");
        let e = stderr(&o);
        assert!(
            e.contains(&format!("parameter {needle} = ")),
            "{flags:?}: {e}"
        );
        assert_eq!(d.entries(), ["two.xyz"], "{flags:?}");
    }
}
