//! The same input and seed give byte-identical output files whatever the number of worker
//! threads (issue 5, item 4): `RAYON_NUM_THREADS=1` against `=2`, for the JSON and the SVG.

use super::util::{command, sample_cloud, stderr, Dir};
use std::path::Path;

/// Runs `cloudcurve args` in `cwd` with `RAYON_NUM_THREADS=threads`; panics unless it succeeds.
fn run(args: &[&str], cwd: &Path, threads: &str) {
    let o = command()
        .args(args)
        .env("RAYON_NUM_THREADS", threads)
        .current_dir(cwd)
        .output()
        .unwrap();
    assert!(o.status.success(), "{args:?}: {}", stderr(&o));
}

/// Reconstructs `input` with one and with two threads and compares the outputs byte for byte.
fn same_bytes_with_one_and_two_threads(d: &Dir, input: &str) {
    for threads in ["1", "2"] {
        let (json, svg) = (format!("t{threads}.json"), format!("t{threads}.svg"));
        run(
            &[
                "reconstruct",
                input,
                "-o",
                &json,
                "--svg",
                &svg,
                "--seed",
                "7",
                "-q",
            ],
            d.root(),
            threads,
        );
    }
    let (a, b) = (d.read("t1.json"), d.read("t2.json"));
    assert!(!a.is_empty());
    assert!(a == b, "{input}: JSON differs between 1 and 2 threads");
    assert!(
        d.read("t1.svg") == d.read("t2.svg"),
        "{input}: SVG differs between 1 and 2 threads"
    );
}

#[test]
fn spiral_sample_is_byte_identical_on_one_and_two_threads() {
    let d = Dir::new("spiral");
    let input = sample_cloud();
    same_bytes_with_one_and_two_threads(&d, input.to_str().unwrap());
}

#[test]
fn generated_helix_is_byte_identical_on_one_and_two_threads() {
    let d = Dir::new("helix");
    run(
        &[
            "generate",
            "helix",
            "-n",
            "3000",
            "--seed",
            "5",
            "-o",
            "helix.xyz",
        ],
        d.root(),
        "2",
    );
    same_bytes_with_one_and_two_threads(&d, "helix.xyz");
}

#[test]
fn a_refined_cloud_is_byte_identical_on_one_and_two_threads() {
    // 30,000 points: the working subset and the refinement with every point both run.
    let d = Dir::new("refined");
    run(
        &[
            "generate", "spiral", "-n", "30000", "--seed", "4", "-o", "big.xyz", "-q",
        ],
        d.root(),
        "2",
    );
    same_bytes_with_one_and_two_threads(&d, "big.xyz");
    let v: serde_json::Value = serde_json::from_slice(&d.read("t1.json")).unwrap();
    assert_eq!(v["parameters"]["refined"], true);
}
