//! Explains one row of `outline_table`: the thinning passes (radius, capped points), the
//! ordering radius, and the cloud, the thin cloud, the curve and the truth as text files in
//! `target/` (`outline-case-{points,thin,curve,truth}.xyz`) for plotting.
//!
//! ```sh
//! cargo run --release -p cloudcurve --example outline_case -- star 1000 gauss 0.005
//! cargo run --release -p cloudcurve --example outline_case -- square 10000 band 0.01
//! cargo run --release -p cloudcurve --example outline_case -- sketch:fish 300 band 0.05
//! ```
//!
//! Arguments: outline name (or `sketch:` and a sparse sketch's name, as in `sparse_table`),
//! points, `gauss` or `band`, the noise half-width as a share of the length; `SEED` as for
//! `outline_table` (default 7).

use std::io::Write;

use cloudcurve::generate::outline::{
    outline2, Outline, OutlineNoise, OutlineParams, OutlineSynthetic,
};
use cloudcurve::generate::sketch::{sketch2, sketch_length, Sketch, SketchParams};
use cloudcurve::generate::{curve2, GenerateParams, Shape2, Synthetic, Thickness};
use cloudcurve::metrics::{compare_polylines, PolylineIndex};
use cloudcurve::ordering::{order, OrderParams};
use cloudcurve::progress::NoProgress;
use cloudcurve::reconstruct::{reconstruct, thin_cloud, ReconstructParams};

fn write_xyz(name: &str, pts: &[[f64; 2]]) {
    let path = format!("target/outline-case-{name}.xyz");
    let mut f = std::io::BufWriter::new(std::fs::File::create(&path).expect("create"));
    for p in pts {
        writeln!(f, "{} {}", p[0], p[1]).expect("write");
    }
}

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let name = args.first().map_or("star", String::as_str);
    let n: usize = args.get(1).and_then(|s| s.parse().ok()).unwrap_or(1000);
    if let Ok(shape) = name.parse::<Shape2>() {
        // A smooth generated curve instead (`sine 1000 varying`), for comparison.
        let thickness = if args.get(2).map(String::as_str) == Some("varying") {
            Thickness::Varying { ratio: 3.0 }
        } else {
            Thickness::Constant
        };
        let syn = curve2(
            shape,
            &GenerateParams::default()
                .with_points(n)
                .with_seed(7)
                .with_thickness(thickness),
        )
        .expect("generate");
        run(
            &syn,
            &OutlineSynthetic {
                corners: Vec::new(),
                length: 0.0,
                synthetic: syn.clone(),
            },
        );
        return;
    }
    let kind = args.get(2).map_or("gauss", String::as_str);
    let share: f64 = args.get(3).and_then(|s| s.parse().ok()).unwrap_or(0.005);
    let seed: u64 = std::env::var("SEED")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(7);
    let noise_of = |length: f64| {
        if kind == "band" {
            OutlineNoise::Band {
                half_width: share * length,
            }
        } else {
            OutlineNoise::Gaussian {
                sigma: share * length / 2.0,
            }
        }
    };
    if let Some(sketch) = name.strip_prefix("sketch:") {
        let sketch: Sketch = sketch.parse().expect("sketch name");
        let length = sketch_length(sketch);
        let s = sketch2(
            sketch,
            &SketchParams::default()
                .with_points(n)
                .with_seed(seed)
                .with_noise(noise_of(length)),
        )
        .expect("generate");
        println!(
            "{sketch} n={n} {kind} {share}: w = {:.4}, length {length:.3}",
            s.synthetic.mean_half_thickness
        );
        let o = OutlineSynthetic {
            corners: Vec::new(),
            length,
            synthetic: s.synthetic,
        };
        run(&o.synthetic, &o);
        return;
    }
    let outline: Outline = name.parse().expect("outline name");
    let length = outline2(outline, &OutlineParams::default())
        .expect("outline")
        .length;
    let noise = noise_of(length);
    let s = outline2(
        outline,
        &OutlineParams::default()
            .with_points(n)
            .with_seed(seed)
            .with_noise(noise),
    )
    .expect("generate");
    println!(
        "{outline} n={n} {kind} {share}: w = {:.4}, length {length:.3}",
        s.synthetic.mean_half_thickness
    );
    run(&s.synthetic, &s);
}

fn run(syn: &Synthetic<2>, s: &OutlineSynthetic) {
    let w = syn.mean_half_thickness;
    write_xyz("points", &s.synthetic.points);
    write_xyz("truth", &s.synthetic.centre);
    let params = ReconstructParams::default();
    if let Ok(cloud) = thin_cloud(&s.synthetic.points, &params, &NoProgress) {
        let t = &cloud.thinning;
        println!(
            "H0 = {:.4} ({:.2} w), h = {:.4} ({:.2} w), half-thickness {:.4}",
            t.params.h0,
            t.params.h0 / w,
            cloud.params.h,
            cloud.params.h / w,
            t.half_thickness
        );
        for p in &t.passes {
            println!(
                "pass {}: moved {}, median radius {:.4} ({:.2} w), capped {}, median error {:.4}",
                p.pass,
                p.moved,
                p.median_radius,
                p.median_radius / w,
                p.capped,
                p.median_error
            );
        }
        write_xyz("thin", &t.points);
        // The kept input points whose last radius search reached the cap.
        let kept = cloud.kept.gather(&s.synthetic.points);
        let capped: Vec<[f64; 2]> = (0..kept.len())
            .filter(|&i| t.radii[i] >= t.params.h_max)
            .map(|i| kept[i])
            .collect();
        write_xyz("capped", &capped);
        // The walk on its own, even when the reconstruction refuses it.
        if let Ok(o) = order(&t.points, &OrderParams::new(cloud.params.h)) {
            println!(
                "walk: {} steps, closed {}, unvisited {} of {}",
                o.points.len(),
                o.closed,
                o.unvisited,
                t.points.len()
            );
            write_xyz("ordered", &o.points);
        }
    }
    let _ = std::fs::remove_file("target/outline-case-curve.xyz");
    let _ = std::fs::remove_file("target/outline-case-corners.xyz");
    match reconstruct(&s.synthetic.points, &params) {
        Err(e) => println!("refused: {e}"),
        Ok(rec) => {
            write_xyz("curve", &rec.curve.samples);
            let c = compare_polylines(
                &rec.curve.samples,
                rec.curve.closed,
                &s.synthetic.centre,
                s.synthetic.closed,
                w,
            );
            let ix = PolylineIndex::new(&rec.curve.samples, rec.curve.closed);
            println!(
                "closed {}/{}, Hausdorff {:.2} w, coverage {:.4}, ordered {}",
                s.synthetic.closed,
                rec.curve.closed,
                c.hausdorff / w,
                c.coverage,
                rec.curve.ordering.points.len()
            );
            let found: Vec<[f64; 2]> = rec.curve.corners.iter().map(|c| c.position).collect();
            write_xyz("corners", &found);
            for c in &rec.curve.corners {
                println!(
                    "found corner at ({:.3}, {:.3}) {:.1}°, u = {:.4}",
                    c.position[0], c.position[1], c.angle_deg, c.parameter
                );
            }
            for k in &s.corners {
                println!(
                    "corner at ({:.3}, {:.3}) {:.1}°: {:.2} w from the curve",
                    k.position[0],
                    k.position[1],
                    k.angle_deg,
                    ix.distance(&k.position) / w
                );
            }
        }
    }
}
