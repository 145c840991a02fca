use super::*;
use crate::generate::{pipe_surface, Shape3};
use crate::metrics::compare_polylines;

fn measure(shape: Shape3, n: usize, r: Real, signs: bool) -> String {
    let s = pipe_surface(shape, n, r, 0.02, signs, 11).unwrap();
    let t = std::time::Instant::now();
    let pipe = reconstruct_pipe(&s.points, s.normals.as_deref(), &PipeParams::default()).unwrap();
    let c = compare_polylines(&pipe.spine.samples, pipe.spine.closed, &s.centre, s.closed, r);
    format!(
        "{shape} n={n} signs={signs}: r={:.5} (err {:.3}%) ± {:.5} local {:.5}; H/r={:.3} mean/r={:.4} closed={} surf mean={:.5} (bound {:.5}) rms={:.5} max={:.5} cp={} ordered={} {:.2}s",
        pipe.radius.value,
        100.0 * (pipe.radius.value - r).abs() / r,
        pipe.radius.uncertainty,
        pipe.radius.local_estimate,
        c.hausdorff / r,
        c.mean_distance / r,
        pipe.spine.closed,
        pipe.surface_error.mean,
        1.5 * 0.02 * r * (2.0 / std::f64::consts::PI).sqrt(),
        pipe.surface_error.rms,
        pipe.surface_error.max,
        pipe.spine.params.control_points,
        pipe.spine.ordering.points.len(),
        t.elapsed().as_secs_f64()
    )
}

#[test]
#[ignore]
fn explore() {
    for (shape, r) in [(Shape3::Helix, 0.5), (Shape3::Trefoil, 0.3), (Shape3::Spiral3, 0.5)] {
        for n in [1000, 20000] {
            for signs in [false, true] {
                println!("{}", measure(shape, n, r, signs));
            }
        }
    }
}

#[test]
#[ignore]
fn explore_big() {
    let r = 0.5;
    let s = pipe_surface(Shape3::Helix, 20000, r, 0.02, false, 11).unwrap();
    let nr = s.normals.clone().unwrap();
    let tr: Vec<Point<3>> = s.points.iter().zip(&nr).map(|(p, n)| crate::point::add_scaled(p, n, -r)).collect();
    let rec = reconstruct(&tr, &ReconstructParams::default()).unwrap();
    let c = compare_polylines(&rec.samples, rec.closed, &s.centre, s.closed, r);
    println!("H/r={:.3} mean/r={:.4} cov={:.3} closed={} ordered={} unvisited={} cp={} passes={:?} h={} ht={} sp={}", c.hausdorff/r, c.mean_distance/r, c.coverage, rec.closed, rec.ordering.points.len(), rec.ordering.unvisited, rec.params.control_points, rec.thinning.passes, rec.params.h, rec.thinning.half_thickness, rec.thinning.spacing);
}
