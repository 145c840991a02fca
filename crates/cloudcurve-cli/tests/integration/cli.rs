//! Runs the `cloudcurve` binary in temporary directories, as a user would.

use super::util::{cloudcurve, command, sample_cloud, stderr, Dir};

#[test]
fn help_of_every_command_has_an_example() {
    let d = Dir::new("help");
    for cmd in ["reconstruct", "generate", "pipe", "revolve"] {
        let o = cloudcurve(&[cmd, "--help"], d.root());
        assert!(o.status.success());
        let text = String::from_utf8_lossy(&o.stdout);
        assert!(
            text.contains("EXAMPLES:") && text.contains("cloudcurve "),
            "{cmd}: {text}"
        );
    }
}

#[test]
fn reconstruct_sample_writes_result_json_and_svg() {
    let d = Dir::new("sample");
    let o = cloudcurve(
        &[
            "reconstruct",
            sample_cloud().to_str().unwrap(),
            "-o",
            "out.json",
            "--svg",
            "fig.svg",
        ],
        d.root(),
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let v = d.json("out.json");
    assert_eq!(v["format"], "cloudcurve-result");
    assert_eq!(v["version"], 1);
    assert_eq!(v["dimension"], 2);
    assert_eq!(v["input_points"], 1000);
    assert!(v["samples"].as_array().unwrap().len() >= 1000);
    let p = v["curve"]["degree"].as_u64().unwrap() as usize;
    let n = v["curve"]["control_points"].as_array().unwrap().len();
    assert_eq!(v["curve"]["knots"].as_array().unwrap().len(), n + p + 1);
    for key in [
        "h0",
        "eps_h",
        "rho0",
        "h_max",
        "tolerance",
        "h",
        "seed",
        "fit_tolerance",
    ] {
        assert!(v["parameters"][key].is_number(), "parameter {key} missing");
    }
    assert!(v.get("timings_ms").is_none());
    let svg = d.text("fig.svg");
    assert!(svg.starts_with("<svg") || svg.starts_with("<?xml"));
}

#[test]
fn per_point_arrays_are_written_only_when_asked_for() {
    let d = Dir::new("per-point");
    let input = sample_cloud();
    for (out, extra) in [("small.json", None), ("full.json", Some("--per-point"))] {
        let mut args = vec!["reconstruct", input.to_str().unwrap(), "-o", out, "-q"];
        args.extend(extra);
        let o = cloudcurve(&args, d.root());
        assert!(o.status.success(), "{}", stderr(&o));
    }
    let (small, full) = (d.json("small.json"), d.json("full.json"));
    assert!(small.get("thin_points").is_none() && small.get("thin_indices").is_none());
    assert_eq!(full["thin_points"].as_array().unwrap().len(), 1000);
    assert_eq!(full["thin_indices"].as_array().unwrap().len(), 1000);
    // Everything else is the same, and the small document is a fraction of the full one.
    let mut rest = full.clone();
    rest.as_object_mut().unwrap().remove("thin_points");
    rest.as_object_mut().unwrap().remove("thin_indices");
    assert_eq!(rest, small);
    assert!(d.read("small.json").len() * 4 < d.read("full.json").len() * 3);
    assert!(
        small["diagnostics"]["support"]["points_near"]
            .as_f64()
            .unwrap()
            > 0.95
    );
}

#[test]
fn same_input_and_seed_give_the_same_bytes() {
    let d = Dir::new("determinism");
    let input = sample_cloud();
    for out in ["a.json", "b.json"] {
        let o = cloudcurve(
            &["reconstruct", input.to_str().unwrap(), "-o", out, "-q"],
            d.root(),
        );
        assert!(o.status.success(), "{}", stderr(&o));
    }
    assert_eq!(d.read("a.json"), d.read("b.json"));
}

#[test]
fn bad_parameter_exits_2_names_it_and_writes_nothing() {
    let d = Dir::new("badparam");
    let input = sample_cloud();
    for (flag, value, name) in [
        ("--rho0", "1.5", "rho0"),
        ("--h0", "-1", "h0"),
        ("--degree", "0", "degree"),
    ] {
        let o = cloudcurve(
            &[
                "reconstruct",
                input.to_str().unwrap(),
                "-o",
                "out.json",
                flag,
                value,
            ],
            d.root(),
        );
        assert_eq!(o.status.code(), Some(2), "{flag}");
        let e = stderr(&o);
        assert!(e.contains(name) && !e.contains("panicked"), "{flag}: {e}");
        assert!(!d.path("out.json").exists());
    }
}

#[test]
fn missing_input_and_bad_row_name_the_file_and_line() {
    let d = Dir::new("badinput");
    let o = cloudcurve(&["reconstruct", "nope.xyz", "-o", "out.json"], d.root());
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("nope.xyz"));
    let bad = d.write("bad.xyz", "0 0\n1 1\n2 x\n");
    let o = cloudcurve(
        &["reconstruct", bad.to_str().unwrap(), "-o", "out.json"],
        d.root(),
    );
    assert_eq!(o.status.code(), Some(2));
    let e = stderr(&o);
    assert!(e.contains("bad.xyz") && e.contains('3'), "{e}");
    assert!(!d.path("out.json").exists());
}

#[test]
fn generate_then_reconstruct_round_trip() {
    let d = Dir::new("generate");
    let o = cloudcurve(
        &[
            "generate", "ellipse", "-n", "1500", "--seed", "4", "-o", "e.xyz", "--truth", "t.xyz",
        ],
        d.root(),
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let text = d.text("e.xyz");
    assert_eq!(text.lines().filter(|l| !l.starts_with('#')).count(), 1500);
    assert!(d.path("t.xyz").exists());
    let o = cloudcurve(&["reconstruct", "e.xyz", "-o", "e.json", "-q"], d.root());
    assert!(o.status.success(), "{}", stderr(&o));
    let v = d.json("e.json");
    assert_eq!(v["closed"], true);
    let o = cloudcurve(&["generate", "blob", "-o", "x.xyz"], d.root());
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("blob"));
}

#[test]
fn generate_pipe_then_pipe_writes_radius_spine_and_meshes() {
    let d = Dir::new("pipe");
    let o = cloudcurve(
        &[
            "generate",
            "pipe",
            "--spine",
            "trefoil",
            "-n",
            "1500",
            "--radius",
            "0.3",
            "--random-normal-signs",
            "-o",
            "pipe.xyz",
        ],
        d.root(),
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let first = d.text("pipe.xyz");
    assert_eq!(first.lines().next().unwrap().split(' ').count(), 6);
    for mesh in ["pipe.obj", "pipe.ply", "pipe.stl"] {
        let o = cloudcurve(
            &[
                "pipe",
                "pipe.xyz",
                "-o",
                "pipe.json",
                "--svg",
                "pipe.svg",
                "--mesh",
                mesh,
            ],
            d.root(),
        );
        assert!(o.status.success(), "{}", stderr(&o));
    }
    let v = d.json("pipe.json");
    assert_eq!(v["format"], "cloudcurve-result");
    assert_eq!(v["kind"], "pipe");
    assert_eq!(v["closed"], true);
    let r = v["radius"]["value"].as_f64().unwrap();
    assert!((r - 0.3).abs() < 0.003, "{r}");
    assert!(v["radius"]["uncertainty"].as_f64().unwrap() > 0.0);
    assert!(
        v["spine"]["curve"]["control_points"]
            .as_array()
            .unwrap()
            .len()
            > 3
    );
    assert!(v["spine"]["samples"].as_array().unwrap().len() >= 1000);
    assert!(v["surface_error"]["mean"].as_f64().unwrap() < 0.02 * 0.3);
    assert_eq!(
        v["surface_error"]["percentiles"].as_array().unwrap().len(),
        4
    );
    assert!(d.text("pipe.svg").starts_with("<svg"));

    let obj = d.text("pipe.obj");
    let vertices = obj.lines().filter(|l| l.starts_with("v ")).count();
    let faces: Vec<&str> = obj.lines().filter(|l| l.starts_with("f ")).collect();
    assert!(vertices > 100 && !faces.is_empty());
    for f in &faces {
        for k in f.split(' ').skip(1) {
            let k: usize = k.parse().unwrap();
            assert!(k >= 1 && k <= vertices);
        }
    }
    let ply = d.text("pipe.ply");
    assert!(ply.contains(&format!("element vertex {vertices}")));
    assert!(ply.contains(&format!("element face {}", faces.len())));
    let stl = d.read("pipe.stl");
    let count = u32::from_le_bytes(stl[80..84].try_into().unwrap()) as usize;
    assert_eq!(count, faces.len());
    assert_eq!(stl.len(), 84 + 50 * count);
}

#[test]
fn pipe_output_is_byte_identical_for_the_same_input_and_seed() {
    let d = Dir::new("pipe-determinism");
    let o = cloudcurve(
        &[
            "generate", "pipe", "--spine", "helix", "-n", "800", "-o", "p.ply",
        ],
        d.root(),
    );
    assert!(o.status.success(), "{}", stderr(&o));
    for out in ["a.json", "b.json"] {
        let o = cloudcurve(&["pipe", "p.ply", "-o", out, "--seed", "3", "-q"], d.root());
        assert!(o.status.success(), "{}", stderr(&o));
    }
    assert_eq!(d.read("a.json"), d.read("b.json"));
}

#[test]
fn sphere_is_refused_by_pipe_with_exit_2_and_no_output() {
    let d = Dir::new("pipe-sphere");
    let mut text = String::new();
    // A Fibonacci sphere of radius 2 with outward normals.
    let n = 2000;
    for i in 0..n {
        let z = 1.0 - 2.0 * (i as f64 + 0.5) / n as f64;
        let rho = (1.0 - z * z).sqrt();
        let a = i as f64 * std::f64::consts::PI * (3.0 - 5f64.sqrt());
        let u = [rho * a.cos(), rho * a.sin(), z];
        text.push_str(&format!(
            "{} {} {} {} {} {}\n",
            2.0 * u[0],
            2.0 * u[1],
            2.0 * u[2],
            u[0],
            u[1],
            u[2]
        ));
    }
    d.write("sphere.xyz", &text);
    let o = cloudcurve(
        &[
            "pipe",
            "sphere.xyz",
            "-o",
            "out.json",
            "--mesh",
            "out.stl",
            "--svg",
            "out.svg",
        ],
        d.root(),
    );
    assert_eq!(o.status.code(), Some(2));
    let err = stderr(&o);
    assert!(
        err.contains("not a pipe surface") && err.contains("cylindricity"),
        "{err}"
    );
    assert!(!d.path("out.json").exists());
    assert!(!d.path("out.stl").exists());
    assert!(!d.path("out.svg").exists());
}

#[test]
fn pipe_rejects_an_unknown_mesh_extension_and_2d_input() {
    let d = Dir::new("pipe-bad");
    d.write("flat.xyz", "0 0\n1 1\n2 0\n");
    let o = cloudcurve(
        &["pipe", "flat.xyz", "-o", "out.json", "--mesh", "m.off"],
        d.root(),
    );
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("mesh"), "{}", stderr(&o));
    let o = cloudcurve(&["pipe", "flat.xyz", "-o", "out.json"], d.root());
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("3D"), "{}", stderr(&o));
}

#[test]
fn threads_flag_changes_nothing_in_the_output_and_zero_is_refused() {
    let d = Dir::new("threads");
    let input = sample_cloud();
    for (out, threads) in [("one.json", "1"), ("two.json", "2")] {
        let o = cloudcurve(
            &[
                "--threads",
                threads,
                "reconstruct",
                input.to_str().unwrap(),
                "-o",
                out,
                "-q",
            ],
            d.root(),
        );
        assert!(o.status.success(), "{}", stderr(&o));
    }
    assert_eq!(d.read("one.json"), d.read("two.json"));
    let o = cloudcurve(
        &[
            "--threads",
            "0",
            "reconstruct",
            input.to_str().unwrap(),
            "-o",
            "z.json",
        ],
        d.root(),
    );
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("--threads"));
    assert!(!d.path("z.json").exists());
}

/// The numbers of a CSV data row.
fn csv_row(line: &str) -> Vec<f64> {
    line.split(',').map(|x| x.parse().unwrap()).collect()
}

#[test]
fn reconstruct_writes_cad_files_input_points_and_samples_with_parameters() {
    let d = Dir::new("exports");
    let input = sample_cloud();
    let o = cloudcurve(
        &[
            "reconstruct",
            input.to_str().unwrap(),
            "-o",
            "out.json",
            "--cad",
            "c.dxf",
            "--cad",
            "c.IGS",
            "--cad",
            "c.stp",
            "--points-ply",
            "in.ply",
            "--samples-csv",
            "s.csv",
            "--curve-ply",
            "c.ply",
            "--curve-obj",
            "c.obj",
            "-q",
        ],
        d.root(),
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let v = d.json("out.json");
    let dxf = d.text("c.dxf");
    assert!(dxf.contains("\nAC1015\n") && dxf.contains("\nSPLINE\n") && dxf.ends_with("EOF\n"));
    let iges = d.text("c.IGS");
    assert!(iges.lines().all(|l| l.len() == 80));
    assert!(iges.contains("5Hc.IGS,"), "the file names itself");
    assert!(iges.lines().any(|l| l.starts_with("126,")));
    let step = d.text("c.stp");
    assert!(step.starts_with("ISO-10303-21;") && step.contains("B_SPLINE_CURVE_WITH_KNOTS"));

    let ply = d.text("in.ply");
    assert!(ply.contains("element vertex 1000\n"));
    let first_input = std::fs::read_to_string(&input).unwrap();
    let first_input = first_input
        .lines()
        .find(|l| !l.starts_with('#') && !l.trim().is_empty())
        .unwrap();
    let first_ply = ply
        .split("end_header\n")
        .nth(1)
        .unwrap()
        .lines()
        .next()
        .unwrap();
    let numbers = |l: &str| -> Vec<f64> {
        l.split([' ', ',', '\t'])
            .filter(|x| !x.is_empty())
            .map(|x| x.parse().unwrap())
            .collect()
    };
    assert_eq!(numbers(first_ply)[..2], numbers(first_input)[..2]);

    let csv = d.text("s.csv");
    let mut lines = csv.lines();
    assert_eq!(lines.next(), Some("x,y,u"));
    let rows: Vec<Vec<f64>> = lines.map(csv_row).collect();
    let samples = v["samples"].as_array().unwrap();
    assert_eq!(rows.len(), samples.len());
    let domain = v["curve"]["domain"].as_array().unwrap();
    assert_eq!(rows[0][2], domain[0].as_f64().unwrap());
    assert_eq!(rows[rows.len() - 1][2], domain[1].as_f64().unwrap());
    assert!(rows.windows(2).all(|w| w[0][2] < w[1][2]));
    assert_eq!(rows[1][0], samples[1][0].as_f64().unwrap());

    // The spiral is open: n vertices, n − 1 edges, one `l` line through all of them.
    let n = samples.len();
    let ply = d.text("c.ply");
    assert!(ply.contains(&format!("element vertex {n}\n")));
    assert!(ply.contains(&format!("element edge {}\n", n - 1)));
    let obj = d.text("c.obj");
    let l = obj.lines().find(|l| l.starts_with("l ")).unwrap();
    assert_eq!(l.split(' ').count(), n + 1);
}

#[test]
fn closed_curve_polylines_do_not_repeat_the_first_point() {
    let d = Dir::new("closed-polyline");
    let o = cloudcurve(
        &[
            "generate", "ellipse", "-n", "1500", "--seed", "4", "-o", "e.xyz",
        ],
        d.root(),
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let o = cloudcurve(
        &[
            "reconstruct",
            "e.xyz",
            "-o",
            "e.json",
            "--samples",
            "500",
            "--curve-ply",
            "e.ply",
            "--curve-obj",
            "e.obj",
            "-q",
        ],
        d.root(),
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let ply = d.text("e.ply");
    assert!(ply.contains("element vertex 499\nproperty"));
    assert!(ply.contains("element edge 499\n") && ply.ends_with("\n497 498\n498 0\n"));
    let obj = d.text("e.obj");
    assert_eq!(obj.lines().filter(|l| l.starts_with("v ")).count(), 499);
    assert!(obj.trim_end().ends_with(" 498 499 1"));
}

#[test]
fn unknown_cad_extension_exits_2_names_the_parameter_and_writes_nothing() {
    let d = Dir::new("cad-bad");
    let input = sample_cloud();
    let o = cloudcurve(
        &[
            "reconstruct",
            input.to_str().unwrap(),
            "-o",
            "out.json",
            "--cad",
            "ok.dxf",
            "--cad",
            "curve.3dm",
        ],
        d.root(),
    );
    assert_eq!(o.status.code(), Some(2));
    let e = stderr(&o);
    assert!(
        e.contains("cad") && e.contains("curve.3dm") && e.contains(".igs"),
        "{e}"
    );
    assert!(!d.path("out.json").exists() && !d.path("ok.dxf").exists());
    // A CAD file that cannot be written leaves none of the other outputs either.
    let o = cloudcurve(
        &[
            "reconstruct",
            input.to_str().unwrap(),
            "-o",
            "out.json",
            "--cad",
            "ok.dxf",
            "--cad",
            "missing/c.igs",
            "-q",
        ],
        d.root(),
    );
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("missing"), "{}", stderr(&o));
    assert!(!d.path("out.json").exists() && !d.path("ok.dxf").exists());
    let o = cloudcurve(
        &["pipe", "p.xyz", "-o", "p.json", "--cad", "spine.obj"],
        d.root(),
    );
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("parameter cad"), "{}", stderr(&o));
}

#[test]
fn cad_files_are_byte_identical_and_dated_by_source_date_epoch() {
    let d = Dir::new("cad-determinism");
    let input = sample_cloud();
    for (dir, epoch) in [("a", None), ("b", None), ("c", Some("1798761599"))] {
        std::fs::create_dir_all(d.path(dir)).unwrap();
        let mut cmd = command();
        cmd.args([
            "reconstruct",
            input.to_str().unwrap(),
            "-o",
            "r.json",
            "--cad",
            "c.igs",
            "--cad",
            "c.step",
            "--cad",
            "c.dxf",
            "-q",
        ])
        .current_dir(d.path(dir))
        .env_remove("SOURCE_DATE_EPOCH");
        if let Some(e) = epoch {
            cmd.env("SOURCE_DATE_EPOCH", e);
        }
        let o = cmd.output().unwrap();
        assert!(o.status.success(), "{}", stderr(&o));
    }
    for f in ["c.igs", "c.step", "c.dxf"] {
        let a = d.read(&format!("a/{f}"));
        assert_eq!(a, d.read(&format!("b/{f}")), "{f}");
    }
    let igs = d.text("a/c.igs");
    assert!(igs.contains("15H19700101.000000"));
    let igs = d.text("c/c.igs");
    assert!(igs.contains("15H20261231.235959"));
    let step = d.text("c/c.step");
    assert!(step.contains("'2026-12-31T23:59:59'"));
    let o = command()
        .args([
            "reconstruct",
            input.to_str().unwrap(),
            "-o",
            "r.json",
            "--cad",
            "c.igs",
        ])
        .current_dir(d.path("a"))
        .env("SOURCE_DATE_EPOCH", "yesterday")
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("SOURCE_DATE_EPOCH"), "{}", stderr(&o));
}

#[test]
fn pipe_writes_the_spine_for_cad_and_several_meshes_at_once() {
    let d = Dir::new("pipe-cad");
    let o = cloudcurve(
        &[
            "generate", "pipe", "--spine", "helix", "-n", "1000", "--radius", "0.4", "-o", "p.xyz",
        ],
        d.root(),
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let o = cloudcurve(
        &[
            "pipe",
            "p.xyz",
            "-o",
            "p.json",
            "--cad",
            "spine.dxf",
            "--cad",
            "spine.iges",
            "--mesh",
            "m.obj",
            "--mesh",
            "m.stl",
            "-q",
        ],
        d.root(),
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let v = d.json("p.json");
    let n = v["spine"]["curve"]["control_points"]
        .as_array()
        .unwrap()
        .len();
    let iges = d.text("spine.iges");
    let p = iges.lines().find(|l| l.starts_with("126,")).unwrap();
    let fields: Vec<&str> = p.split(',').collect();
    assert_eq!(fields[1].parse::<usize>().unwrap() + 1, n);
    let dxf = d.text("spine.dxf");
    assert!(dxf.contains(&format!(" 73\n{n}\n")));
    let obj = d.text("m.obj");
    let faces = obj.lines().filter(|l| l.starts_with("f ")).count();
    let stl = d.read("m.stl");
    assert_eq!(
        u32::from_le_bytes(stl[80..84].try_into().unwrap()) as usize,
        faces
    );
}

/// A ring of 600 points whose thickness is a tenth of its length: reconstructed closed by the
/// second attempt for very thick curves, which `"parameters"` records; `--rho0 0.7` given
/// explicitly is used as given, and the cloud is refused naming the option.
#[test]
fn a_very_thick_ring_is_reconstructed_unless_rho0_is_given() {
    let d = Dir::new("thick-ring");
    let mut text = String::new();
    let mut state: u64 = 777;
    let mut uniform = || {
        state = state
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (state >> 11) as f64 / (1u64 << 53) as f64
    };
    // Uniform by area in the annulus 2 ± 0.63 (a full width of 10 % of the length 4π).
    let (r0, r1) = (
        2.0 - 0.2 * std::f64::consts::PI,
        2.0 + 0.2 * std::f64::consts::PI,
    );
    for _ in 0..600 {
        let r = (r0 * r0 + (r1 * r1 - r0 * r0) * uniform()).sqrt();
        let a = std::f64::consts::TAU * uniform();
        text.push_str(&format!("{} {}\n", r * a.cos(), r * a.sin()));
    }
    d.write("ring.xyz", &text);
    let o = cloudcurve(
        &["reconstruct", "ring.xyz", "-o", "ring.json", "-q"],
        d.root(),
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let v = d.json("ring.json");
    assert_eq!(v["parameters"]["thick_retry"], true);
    assert_eq!(v["parameters"]["rho0"], 0.5);
    assert_eq!(v["curve"]["periodic"], true);
    let o = cloudcurve(
        &[
            "reconstruct",
            "ring.xyz",
            "-o",
            "given.json",
            "--rho0",
            "0.7",
        ],
        d.root(),
    );
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    let e = stderr(&o);
    assert!(
        e.contains("no elongated neighbourhood") && e.contains("--rho0"),
        "{e}"
    );
    assert!(!d.root().join("given.json").exists());
}

/// A noisy square of side 6: its four corners are listed in the JSON, marked in the SVG, and
/// the curve interpolates them; `--no-corners` fits one smooth (periodic) curve instead and
/// `--corner-angle` out of range is refused by name.
#[test]
fn corners_of_a_square_are_listed_marked_and_switched_off() {
    let d = Dir::new("corners");
    let mut text = String::new();
    let mut state: u64 = 12345;
    let mut uniform = || {
        state = state
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (state >> 11) as f64 / (1u64 << 53) as f64
    };
    for _ in 0..4000 {
        let t = 24.0 * uniform();
        let (side, s) = ((t / 6.0).floor(), t % 6.0);
        let (x, y) = match side as i32 {
            0 => (-3.0 + s, -3.0),
            1 => (3.0, -3.0 + s),
            2 => (3.0 - s, 3.0),
            _ => (-3.0, 3.0 - s),
        };
        let (dx, dy) = (0.2 * (uniform() - 0.5), 0.2 * (uniform() - 0.5));
        text.push_str(&format!("{} {}\n", x + dx, y + dy));
    }
    d.write("square.xyz", &text);
    let o = cloudcurve(
        &[
            "reconstruct",
            "square.xyz",
            "-o",
            "sq.json",
            "--svg",
            "sq.svg",
            "-q",
        ],
        d.root(),
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let v = d.json("sq.json");
    let corners = v["corners"].as_array().unwrap();
    assert_eq!(corners.len(), 4, "{corners:?}");
    for c in corners {
        let p = c["position"].as_array().unwrap();
        let (x, y) = (p[0].as_f64().unwrap(), p[1].as_f64().unwrap());
        assert!(
            (x.abs() - 3.0).abs() < 0.15 && (y.abs() - 3.0).abs() < 0.15,
            "{c}"
        );
        assert!(
            (c["angle_deg"].as_f64().unwrap() - 90.0).abs() < 15.0,
            "{c}"
        );
    }
    assert_eq!(v["closed"], true);
    assert_eq!(v["parameters"]["corners"], true);
    assert!(d.text("sq.svg").contains("corner-markers"));

    let o = cloudcurve(
        &[
            "reconstruct",
            "square.xyz",
            "-o",
            "smooth.json",
            "-q",
            "--no-corners",
        ],
        d.root(),
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let v = d.json("smooth.json");
    assert_eq!(v["corners"].as_array().unwrap().len(), 0);
    assert_eq!(v["curve"]["periodic"], true);

    let o = cloudcurve(
        &[
            "reconstruct",
            "square.xyz",
            "-o",
            "bad.json",
            "--corner-angle",
            "0",
        ],
        d.root(),
    );
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("corner-angle"), "{}", stderr(&o));
    assert!(!d.root().join("bad.json").exists());
}

/// A cloud whose reconstruction lasts a few seconds: 600,000 points of a generated sine.
fn slow_cloud(d: &Dir) {
    let o = cloudcurve(
        &["generate", "sine", "-n", "600000", "-o", "big.xyz", "-q"],
        d.root(),
    );
    assert!(o.status.success(), "{}", stderr(&o));
}

#[test]
fn progress_is_drawn_only_on_a_terminal_and_never_with_quiet() {
    let d = Dir::new("progress");
    slow_cloud(&d);
    // Standard error is a pipe here: the summary line only, no progress line or escape code.
    let o = cloudcurve(&["reconstruct", "big.xyz", "-o", "a.json"], d.root());
    assert!(o.status.success(), "{}", stderr(&o));
    let e = stderr(&o);
    assert_eq!(e.lines().count(), 1, "{e}");
    assert!(e.starts_with("cloudcurve: 600000 points (2D)"), "{e}");
    assert!(!e.contains('\r') && !e.contains('\u{1b}'), "{e:?}");
    // --quiet: nothing at all on success, the error alone on failure.
    let o = cloudcurve(&["reconstruct", "big.xyz", "-o", "b.json", "-q"], d.root());
    assert!(o.status.success() && o.stderr.is_empty() && o.stdout.is_empty());
    let o = cloudcurve(
        &[
            "reconstruct",
            "big.xyz",
            "-o",
            "c.json",
            "-q",
            "--rho0",
            "2",
        ],
        d.root(),
    );
    assert_eq!(o.status.code(), Some(2));
    assert_eq!(stderr(&o).lines().count(), 1, "{}", stderr(&o));

    // On a terminal (a pseudo-terminal from util-linux `script`, where it exists), every stage
    // after the first second has its line; with that second set to 0, every stage: reading
    // and the stages that report nothing until they end among them.
    let Ok(probe) = std::process::Command::new("script")
        .arg("--version")
        .output()
    else {
        eprintln!("no `script`: the terminal half of the test is skipped");
        return;
    };
    if !probe.status.success() {
        return;
    }
    let bin = env!("CARGO_BIN_EXE_cloudcurve");
    for (quiet, out) in [(false, "t.json"), (true, "q.json")] {
        let cmd = format!(
            "{bin} reconstruct big.xyz -o {out}{}",
            if quiet { " -q" } else { "" }
        );
        let o = std::process::Command::new("script")
            .args(["-qec", &cmd, "/dev/null"])
            .env("CLOUDCURVE_PROGRESS_AFTER_MS", "0")
            .current_dir(d.root())
            .output()
            .unwrap();
        assert!(o.status.success(), "{}", stderr(&o));
        let shown = String::from_utf8_lossy(&o.stdout).into_owned();
        if quiet {
            assert!(!shown.contains("thinning pass"), "{shown}");
            assert!(!shown.contains("cloudcurve:"), "{shown}");
        } else {
            for stage in [
                "reading",
                "outliers",
                "spacing and pilot",
                "EMST, pass 1/",
                "thinning pass 1/",
                "ordering",
                "B-spline fit",
            ] {
                assert!(shown.contains(stage), "{stage} missing: {shown}");
            }
            assert!(shown.contains("cloudcurve: 600000 points (2D)"), "{shown}");
        }
    }
    assert_eq!(d.read("t.json"), d.read("a.json"));
}

#[test]
fn revolve_rebuilds_a_generated_surface_and_refuses_a_plane() {
    let d = Dir::new("revolve");
    let o = cloudcurve(
        &[
            "generate",
            "surface",
            "--surface",
            "torus",
            "-n",
            "3000",
            "-o",
            "torus.xyz",
            "-q",
        ],
        d.root(),
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let args = [
        "revolve",
        "torus.xyz",
        "-o",
        "torus.json",
        "--svg",
        "torus.svg",
        "--mesh",
        "torus.obj",
        "--profile-cad",
        "profile.dxf",
        "--cad",
        "torus.step",
    ];
    let o = cloudcurve(&args, d.root());
    assert!(o.status.success(), "{}", stderr(&o));
    let doc: serde_json::Value =
        serde_json::from_slice(&std::fs::read(d.root().join("torus.json")).unwrap()).unwrap();
    assert_eq!(doc["format"], "cloudcurve-revolve");
    assert_eq!(doc["kind"], "revolution");
    assert_eq!(doc["pitch"], 0.0);
    assert_eq!(doc["profile"]["closed"], true);
    for f in ["torus.svg", "torus.obj", "profile.dxf", "torus.step"] {
        assert!(d.root().join(f).metadata().unwrap().len() > 100, "{f}");
    }
    // The same input gives the same bytes.
    let first = std::fs::read(d.root().join("torus.json")).unwrap();
    assert!(cloudcurve(&args, d.root()).status.success());
    assert_eq!(first, std::fs::read(d.root().join("torus.json")).unwrap());

    // A plane: refused by name, exit status 2, no output.
    let plane: String = (0..400)
        .map(|i| {
            format!(
                "{} {} 0 0 0 1\n",
                (i % 20) as f64 * 0.05,
                (i / 20) as f64 * 0.05
            )
        })
        .collect();
    d.write("plane.xyz", &plane);
    let o = cloudcurve(&["revolve", "plane.xyz", "-o", "plane.json"], d.root());
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("plane"), "{}", stderr(&o));
    assert!(!d.root().join("plane.json").exists());
    // A surface cannot go to DXF: refused before any work.
    let o = cloudcurve(
        &["revolve", "torus.xyz", "-o", "t.json", "--cad", "t.dxf"],
        d.root(),
    );
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("--profile-cad"), "{}", stderr(&o));
    assert!(!d.root().join("t.json").exists());
}
