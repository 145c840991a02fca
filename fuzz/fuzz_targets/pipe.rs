//! Pipe-surface reconstruction on small clouds: generated pipes of 64–400 points (the fewest
//! it takes is 64; on the generated spines it accepts from about 300) with edits and bad
//! normals, or any small cloud (≤ 200 points), with fuzzed radius, rounds and seed.
#![no_main]

use arbitrary::Arbitrary;
use cloudcurve::generate::{pipe_surface, Shape3};
use cloudcurve::pipe::{reconstruct_pipe, PipeParams};
use cloudcurve::Point;
use cloudcurve_fuzz::{check_error, diagonal, Bounds, Cloud, Length};
use libfuzzer_sys::fuzz_target;

/// Most points of a generated pipe.
const MAX_PIPE_POINTS: usize = 400;

#[derive(Debug, Arbitrary)]
enum Surface {
    /// A generated pipe: shape, points (64 + n mod 337), radius (n/255 × 0.5), perturbation
    /// (n/255 × 0.24), seed, then per-point edits `(index, offset)`.
    Generated {
        shape: u8,
        points: u16,
        radius: u8,
        perturbation: u8,
        seed: u64,
        edits: Vec<(u8, [i8; 3])>,
    },
    /// Any small cloud.
    Cloud(Cloud),
}

#[derive(Debug, Arbitrary)]
enum Normals {
    /// None: estimated.
    Estimated,
    /// The generator's (for a cloud: none).
    Given,
    /// The generator's, some replaced.
    Edited(Vec<(u8, [f64; 3])>),
    /// Made up entirely (possibly the wrong count).
    Raw(Vec<[i8; 3]>),
}

#[derive(Debug, Arbitrary)]
struct Input {
    surface: Surface,
    normals: Normals,
    radius: Length,
    rounds: u8,
    seed: u64,
}

fuzz_target!(|input: Input| {
    let (mut points, generated): (Vec<Point<3>>, Option<Vec<Point<3>>>) = match &input.surface {
        Surface::Generated {
            shape,
            points,
            radius,
            perturbation,
            seed,
            edits,
        } => {
            let shape = Shape3::ALL[usize::from(*shape) % Shape3::ALL.len()];
            let n = 64 + usize::from(*points) % (MAX_PIPE_POINTS - 63);
            let r = f64::from(*radius) / 255.0 * 0.5;
            let p = f64::from(*perturbation) / 255.0 * 0.24;
            match pipe_surface(shape, n, r, p, seed % 2 == 0, *seed) {
                Ok(s) => {
                    let mut pts = s.points;
                    for &(i, d) in edits {
                        let i = usize::from(i) % pts.len();
                        for k in 0..3 {
                            pts[i][k] += f64::from(d[k]) / 64.0 * r;
                        }
                    }
                    (pts, s.normals)
                }
                Err(e) => {
                    check_error(&e);
                    return;
                }
            }
        }
        Surface::Cloud(c) => (c.points::<3>(), None),
    };
    points.truncate(MAX_PIPE_POINTS);
    let normals: Option<Vec<Point<3>>> = match &input.normals {
        Normals::Estimated => None,
        Normals::Given => generated.clone(),
        Normals::Edited(e) => generated.clone().map(|mut n| {
            for &(i, v) in e {
                let len = n.len();
                n[usize::from(i) % len] = v;
            }
            n
        }),
        Normals::Raw(v) => Some(v.iter().map(|p| p.map(f64::from)).collect()),
    };
    let diag = diagonal(&points);
    let params = PipeParams::default()
        .with_radius(input.radius.resolve(diag))
        .with_rounds(usize::from(input.rounds % 4))
        .with_seed(input.seed);
    match reconstruct_pipe(&points, normals.as_deref(), &params) {
        Ok(pipe) => {
            let bounds = Bounds::around(&points).unwrap();
            let r = pipe.radius.value;
            assert!(r.is_finite() && r > 0.0, "radius {r}");
            assert!(pipe.radius.uncertainty.is_finite(), "{:?}", pipe.radius);
            for s in &pipe.spine.curve.samples {
                bounds.assert_contains(s, "spine sample");
            }
            assert!(pipe
                .spine
                .bspline()
                .control_points()
                .iter()
                .flatten()
                .all(|c| c.is_finite()));
            assert_eq!(pipe.normals.len(), points.len());
            for n in &pipe.normals {
                let len = (n[0] * n[0] + n[1] * n[1] + n[2] * n[2]).sqrt();
                assert!((len - 1.0).abs() < 1e-6, "normal {n:?}");
            }
            assert_eq!(pipe.surface_distances.len(), points.len());
            assert!(pipe
                .surface_distances
                .iter()
                .all(|d| d.is_finite() && *d >= 0.0));
            let e = &pipe.surface_error;
            assert!(e.mean.is_finite() && e.rms.is_finite() && e.max.is_finite());
            assert!(pipe
                .criteria
                .iter()
                .all(|c| c.passed && c.value.is_finite()));
            assert!(pipe.spine_length().is_finite() && pipe.spine_length() > 0.0);
            let mesh = pipe.mesh(8).expect("the mesh of an accepted pipe");
            assert!(mesh.vertices.iter().flatten().all(|c| c.is_finite()));
            let n = mesh.vertices.len() as u32;
            assert!(mesh.triangles.iter().flatten().all(|&i| i < n));
            let json = cloudcurve::io::pipe_json::to_json(&pipe, Default::default());
            serde_json::to_string(&json).expect("JSON of a pipe");
        }
        Err(e) => check_error(&e),
    }
});
