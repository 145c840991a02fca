//! Writes the SVG figures of each pipeline stage shown in the crate docs: (a) the input cloud,
//! (b) the thin cloud after the MLS passes, (c) the ordered points, (d) the fitted B-spline
//! over the input — for a seeded 2D spiral and a seeded 3D helix (Lee 2000, Figs. 13–16).
//!
//! ```sh
//! cargo run --release -p cloudcurve --example figures                  # into crates/cloudcurve/docs/figures
//! cargo run --release -p cloudcurve --example figures -- target/figs   # elsewhere
//! ```
//!
//! The clouds are small (800 points) and the curve is sampled 200 times, so each SVG stays
//! well under 150 KB and can be inlined into the rustdoc pages.

use cloudcurve::generate::{curve2, tube3, GenerateParams, Shape2, Shape3, Synthetic};
use cloudcurve::plot::{render_svg, Figure};
use cloudcurve::reconstruct::{reconstruct, ReconstructParams};
use std::path::{Path, PathBuf};

const POINTS: usize = 800;
const SAMPLES: usize = 200;

fn stages<const D: usize>(dir: &Path, name: &str, syn: &Synthetic<D>) {
    let params = ReconstructParams::default().with_samples(SAMPLES);
    let rec = reconstruct(&syn.points, &params).expect("the generated cloud reconstructs");
    let n = syn.points.len();
    let figures = [
        (
            "input",
            Figure::new(format!("{name}: (a) input cloud"))
                .with_subtitle(format!("{n} points, seed 1"))
                .with_input(&syn.points),
        ),
        (
            "thin",
            Figure::new(format!("{name}: (b) thin cloud"))
                .with_subtitle(format!(
                    "{} MLS passes, H₀ = {:.3}",
                    rec.cloud.thinning.passes.len(),
                    rec.cloud.params.thin.h0
                ))
                .with_thin(&rec.cloud.thinning.points),
        ),
        (
            "ordered",
            Figure::new(format!("{name}: (c) ordered points"))
                .with_subtitle(format!("h = {:.3}", rec.cloud.params.h))
                .with_ordered(&rec.curve.ordering.points)
                .with_closed(rec.curve.closed),
        ),
        (
            "curve",
            Figure::new(format!("{name}: (d) fitted B-spline"))
                .with_subtitle(format!(
                    "{} control points, {}",
                    rec.curve.params.control_points,
                    if rec.curve.closed { "closed" } else { "open" }
                ))
                .with_input(&syn.points)
                .with_curve(&rec.curve.samples)
                .with_closed(rec.curve.closed),
        ),
    ];
    for (stage, figure) in &figures {
        let path = dir.join(format!("{name}-{stage}.svg"));
        let svg = render_svg(figure);
        std::fs::write(&path, &svg).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
        println!("{} ({} bytes)", path.display(), svg.len());
    }
}

fn main() {
    let dir: PathBuf = std::env::args_os()
        .nth(1)
        .map(PathBuf::from)
        .unwrap_or_else(|| Path::new(env!("CARGO_MANIFEST_DIR")).join("docs/figures"));
    std::fs::create_dir_all(&dir).unwrap_or_else(|e| panic!("{}: {e}", dir.display()));
    let params = GenerateParams::default().with_points(POINTS).with_seed(1);
    stages(&dir, "spiral", &curve2(Shape2::Spiral, &params).unwrap());
    stages(&dir, "helix", &tube3(Shape3::Helix, &params).unwrap());
}
