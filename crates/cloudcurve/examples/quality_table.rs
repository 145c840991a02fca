//! Prints the accuracy of reconstructions of every generated family against its true centre
//! curve (the figures of QUALITY.md).
//!
//! ```sh
//! cargo run --release -p cloudcurve --example quality_table            # 1000 and 10000 points
//! cargo run --release -p cloudcurve --example quality_table -- 100000  # other sizes
//! SEED=3 cargo run --release -p cloudcurve --example quality_table      # another seed
//! OUTLIERS=0.02 cargo run --release -p cloudcurve --example quality_table # 2% uniform outliers
//! NO_REFINE=1 cargo run --release -p cloudcurve --example quality_table -- 100000 # without the refinement with every point
//! ```

use cloudcurve::generate::{curve2, tube3, GenerateParams, Shape2, Shape3, Synthetic, Thickness};
use cloudcurve::metrics::{compare_polylines, self_intersections_2d, supported_span};
use cloudcurve::reconstruct::{reconstruct, ReconstructParams};
use std::time::Instant;

mod common;

/// The environment variable `name`, parsed, when it is set and parses.
fn env<T: std::str::FromStr>(name: &str) -> Option<T> {
    std::env::var(name).ok().and_then(|s| s.parse().ok())
}

/// When `DUMP` names a folder, writes what `write` produces to
/// `$DUMP/<name>-<n>-<thickness>.<ext>`.
fn dump(name: &str, n: usize, thick: &str, ext: &str, write: impl FnOnce(&mut Vec<u8>)) {
    if let Ok(dir) = std::env::var("DUMP") {
        let path = format!("{dir}/{name}-{n}-{}.{ext}", thick.replace([' ', '×'], ""));
        let mut b = Vec::new();
        write(&mut b);
        std::fs::write(path, b).unwrap();
    }
}

fn row<const D: usize>(
    syn: &Synthetic<D>,
    seed: u64,
    n: usize,
    thick: &str,
    crossings: impl Fn(&[[f64; D]], bool) -> String,
) {
    let r = syn.mean_half_thickness;
    let truth = supported_span(&syn.centre, syn.closed, &syn.points);
    let mut noisy = syn.clone();
    let fraction: f64 = env("OUTLIERS").unwrap_or(0.0);
    // The same outliers as `cloudcurve generate --seed S --outliers F`.
    noisy.add_outliers(fraction, seed).unwrap();
    dump(&syn.name, n, thick, "xyz", |b| {
        cloudcurve::io::write_points_xyz(b, &noisy.points).unwrap()
    });
    let t = Instant::now();
    let mut params = ReconstructParams::default();
    if let Some(f) = env("OUTLIER_FACTOR") {
        params.outliers.factor = f;
    }
    if std::env::var_os("KEEP_OUTLIERS").is_some() {
        params.outliers.enabled = false;
    }
    if std::env::var_os("NO_REFINE").is_some() {
        params.refine = false;
    }
    if let Some(f) = env("LOCAL_FACTOR") {
        params.outliers.local_factor = f;
    }
    let rec = match reconstruct(&noisy.points, &params) {
        Ok(r) => r,
        Err(e) => {
            println!("| {} | {n} | {thick} | error: {e} |", syn.name);
            return;
        }
    };
    let secs = t.elapsed().as_secs_f64();
    dump(&syn.name, n, thick, "json", |b| {
        cloudcurve::io::result_json::write_json(&rec, Default::default(), b).unwrap()
    });
    let c = compare_polylines(&rec.curve.samples, rec.curve.closed, truth, syn.closed, r);
    println!(
        "| {} | {} | {} | {} | {:.3} | {:.3} | {:.4} | {} | {} | {} | {} | {:.2} |",
        syn.name,
        n,
        thick,
        if rec.curve.closed == syn.closed {
            "yes"
        } else {
            "**no**"
        },
        c.hausdorff / r,
        c.mean_distance / r,
        c.coverage,
        crossings(&rec.curve.samples, rec.curve.closed),
        rec.curve.ordering.points.len(),
        rec.curve.params.control_points,
        rec.cloud.thinning.passes.len(),
        secs,
    );
}

fn main() {
    let sizes = common::sizes_from_args(&[1000, 10_000]);
    println!("| shape | n | thickness | open/closed right | Hausdorff / r | mean / r | coverage | self-intersections | ordered | control points | passes | seconds |");
    println!("|---|---|---|---|---|---|---|---|---|---|---|---|");
    let seed: u64 = env("SEED").unwrap_or(7);
    for &n in &sizes {
        for (thick, th) in [
            ("constant", Thickness::Constant),
            ("varying 3×", Thickness::Varying { ratio: 3.0 }),
        ] {
            let p = GenerateParams::default()
                .with_points(n)
                .with_seed(seed)
                .with_thickness(th);
            for shape in Shape2::ALL {
                let syn = curve2(shape, &p).unwrap();
                row(&syn, seed, n, thick, |s, c| {
                    self_intersections_2d(s, c).to_string()
                });
            }
            for shape in Shape3::ALL {
                let syn = tube3(shape, &p).unwrap();
                row(&syn, seed, n, thick, |_, _| "n/a".into());
            }
        }
    }
}
