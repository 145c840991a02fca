//! Runs the `cloudcurve` binary in temporary directories, as a user would.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

/// A scratch directory removed when dropped (ripgrep's `Dir`).
struct Dir(PathBuf);

impl Dir {
    fn new(name: &str) -> Dir {
        let p = std::env::temp_dir().join(format!("cloudcurve-cli-{name}-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&p);
        std::fs::create_dir_all(&p).unwrap();
        Dir(p)
    }
    fn path(&self, f: &str) -> PathBuf {
        self.0.join(f)
    }
    fn write(&self, f: &str, text: &str) -> PathBuf {
        let p = self.path(f);
        std::fs::write(&p, text).unwrap();
        p
    }
}

impl Drop for Dir {
    fn drop(&mut self) {
        let _ = std::fs::remove_dir_all(&self.0);
    }
}

fn cloudcurve(args: &[&str], cwd: &Path) -> Output {
    Command::new(env!("CARGO_BIN_EXE_cloudcurve"))
        .args(args)
        .current_dir(cwd)
        .output()
        .unwrap()
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

fn sample_cloud() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../data/spiral.xyz")
}

#[test]
fn help_of_every_command_has_an_example() {
    let d = Dir::new("help");
    for cmd in ["reconstruct", "generate"] {
        let o = cloudcurve(&[cmd, "--help"], &d.0);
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
        &d.0,
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let v: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(d.path("out.json")).unwrap()).unwrap();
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
    let svg = std::fs::read_to_string(d.path("fig.svg")).unwrap();
    assert!(svg.starts_with("<svg") || svg.starts_with("<?xml"));
}

#[test]
fn same_input_and_seed_give_the_same_bytes() {
    let d = Dir::new("determinism");
    let input = sample_cloud();
    for out in ["a.json", "b.json"] {
        let o = cloudcurve(
            &["reconstruct", input.to_str().unwrap(), "-o", out, "-q"],
            &d.0,
        );
        assert!(o.status.success(), "{}", stderr(&o));
    }
    assert_eq!(
        std::fs::read(d.path("a.json")).unwrap(),
        std::fs::read(d.path("b.json")).unwrap()
    );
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
            &d.0,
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
    let o = cloudcurve(&["reconstruct", "nope.xyz", "-o", "out.json"], &d.0);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("nope.xyz"));
    let bad = d.write("bad.xyz", "0 0\n1 1\n2 x\n");
    let o = cloudcurve(
        &["reconstruct", bad.to_str().unwrap(), "-o", "out.json"],
        &d.0,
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
        &d.0,
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let text = std::fs::read_to_string(d.path("e.xyz")).unwrap();
    assert_eq!(text.lines().filter(|l| !l.starts_with('#')).count(), 1500);
    assert!(d.path("t.xyz").exists());
    let o = cloudcurve(&["reconstruct", "e.xyz", "-o", "e.json", "-q"], &d.0);
    assert!(o.status.success(), "{}", stderr(&o));
    let v: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(d.path("e.json")).unwrap()).unwrap();
    assert_eq!(v["closed"], true);
    let o = cloudcurve(&["generate", "blob", "-o", "x.xyz"], &d.0);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("blob"));
}
