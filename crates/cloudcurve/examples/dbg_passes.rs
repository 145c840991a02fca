use cloudcurve::generate::{curve2, GenerateParams, Shape2, Thickness};
use cloudcurve::metrics::polyline_distance;
use cloudcurve::mls::{thin, ThinParams, Weight};
fn main() {
    let n: usize = std::env::args()
        .nth(1)
        .and_then(|a| a.parse().ok())
        .unwrap_or(10000);
    let s = curve2(
        Shape2::Sine,
        &GenerateParams {
            points: n,
            seed: 7,
            thickness: Thickness::Constant,
            ..GenerateParams::default()
        },
    )
    .unwrap();
    for w in [Weight::Cubic, Weight::Gaussian] {
        for passes in [1, 2, 3, 4, 6] {
            let t = std::time::Instant::now();
            let th = thin(
                &s.points,
                &ThinParams {
                    max_passes: passes,
                    weight: w,
                    ..ThinParams::default()
                },
            )
            .unwrap();
            let d = polyline_distance(&th.points, &s.centre, false);
            let mean = d.iter().sum::<f64>() / d.len() as f64;
            let mut ds = d.clone();
            ds.sort_by(|a, b| a.total_cmp(b));
            println!(
                "{w:?} passes {passes}: mean/r {:.3} p90/r {:.3} max/r {:.3}  moved {:?} {:.2}s",
                mean / 0.2,
                ds[ds.len() * 9 / 10] / 0.2,
                ds[ds.len() - 1] / 0.2,
                th.passes.iter().map(|p| p.moved).collect::<Vec<_>>(),
                t.elapsed().as_secs_f64()
            );
        }
    }
}
