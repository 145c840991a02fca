//! Pipe reconstruction on generated pipes (issue 4's acceptance figures) and refusal of
//! surfaces that are not pipes.

use super::*;
use crate::generate::{pipe_surface, Shape3};
use crate::metrics::{compare_polylines, supported_span};
use crate::rng::Rng;

/// Perturbation of the radius used by every accuracy test: 2 % of r.
const PERTURBATION: Real = 0.02;

/// The radius of each family: 0.5 where the generator allows it, 0.3 for the trefoil
/// (whose strands are 2.43 apart).
fn radius_of(shape: Shape3) -> Real {
    match shape {
        Shape3::Trefoil => 0.3,
        _ => 0.5,
    }
}

/// Runs one case and checks every bound of issue 4.
fn check_pipe(shape: Shape3, n: usize, random_signs: bool, seed: u64) {
    let r = radius_of(shape);
    let s = pipe_surface(shape, n, r, PERTURBATION, random_signs, seed).unwrap();
    let pipe = reconstruct_pipe(
        &s.points,
        s.normals.as_deref(),
        &PipeParams::default().with_seed(seed),
    )
    .unwrap();
    // Judged against the stretch of the spine the surface points sample (as for curves).
    let truth = supported_span(&s.centre, s.closed, &s.points);
    let c = compare_polylines(
        &pipe.spine.curve.samples,
        pipe.spine.curve.closed,
        truth,
        s.closed,
        r,
    );
    // The generator moves points by r·p·g, |g| a standard normal truncated at 4: E|g| ≈ √(2/π).
    let applied = PERTURBATION * r * (2.0 / std::f64::consts::PI).sqrt();
    let line = format!(
        "{shape} n={n} random signs={random_signs} seed={seed}: r = {} ± {} (local {}), \
         Hausdorff/r = {:.4}, mean/r = {:.4}, closed = {}, surface mean = {:.5} (applied {:.5})",
        pipe.radius.value,
        pipe.radius.uncertainty,
        pipe.radius.local_estimate,
        c.hausdorff / r,
        c.mean_distance / r,
        pipe.spine.curve.closed,
        pipe.surface_error.mean,
        applied,
    );
    assert!((pipe.radius.value - r).abs() <= 0.01 * r, "{line}");
    assert!(
        pipe.radius.uncertainty > 0.0 && pipe.radius.uncertainty < 0.005 * r,
        "{line}"
    );
    assert!(c.hausdorff <= 0.15 * r, "{line}");
    assert!(c.mean_distance <= 0.05 * r, "{line}");
    assert_eq!(pipe.spine.curve.closed, s.closed, "{line}");
    assert!(pipe.surface_error.mean <= 1.5 * applied, "{line}");
    assert!(!pipe.normals_estimated);
    if random_signs {
        // About half of the given normals pointed outward and were flipped.
        assert!(
            pipe.normals_flipped > n / 3 && pipe.normals_flipped < 2 * n / 3,
            "{line}"
        );
    }
    assert!(pipe.criteria.iter().all(|c| c.passed));
}

#[test]
fn helix_pipe_of_1000_points_with_oriented_normals() {
    check_pipe(Shape3::Helix, 1000, false, 11);
}

#[test]
fn helix_pipe_of_1000_points_with_random_normal_signs() {
    check_pipe(Shape3::Helix, 1000, true, 11);
}

#[test]
fn helix_pipe_of_20000_points_with_oriented_and_random_normals() {
    check_pipe(Shape3::Helix, 20_000, false, 12);
    check_pipe(Shape3::Helix, 20_000, true, 12);
}

#[test]
fn trefoil_pipe_of_1000_points_is_closed() {
    check_pipe(Shape3::Trefoil, 1000, false, 11);
    check_pipe(Shape3::Trefoil, 1000, true, 11);
}

#[test]
fn trefoil_pipe_of_20000_points_is_closed() {
    check_pipe(Shape3::Trefoil, 20_000, false, 11);
    check_pipe(Shape3::Trefoil, 20_000, true, 11);
}

#[test]
fn spiral3_pipe_of_1000_and_20000_points() {
    check_pipe(Shape3::Spiral3, 1000, false, 11);
    check_pipe(Shape3::Spiral3, 1000, true, 11);
    check_pipe(Shape3::Spiral3, 20_000, true, 13);
}

#[test]
fn random_normal_signs_give_the_same_spine_as_oriented_ones() {
    let s = pipe_surface(Shape3::Helix, 3000, 0.5, 0.02, false, 5).unwrap();
    let n = s.normals.clone().unwrap();
    let mut rng = Rng::new(9);
    let flipped: Vec<Point<3>> = n
        .iter()
        .map(|v| {
            if rng.uniform() < 0.5 {
                v.map(|c| -c)
            } else {
                *v
            }
        })
        .collect();
    let outward: Vec<Point<3>> = n.clone();
    let inward: Vec<Point<3>> = n.iter().map(|v| v.map(|c| -c)).collect();
    let a = reconstruct_pipe(&s.points, Some(&outward), &PipeParams::default()).unwrap();
    let b = reconstruct_pipe(&s.points, Some(&inward), &PipeParams::default()).unwrap();
    let c = reconstruct_pipe(&s.points, Some(&flipped), &PipeParams::default()).unwrap();
    assert_eq!(a.radius.value, b.radius.value);
    assert_eq!(a.radius.value, c.radius.value);
    assert_eq!(a.spine.curve.samples, c.spine.curve.samples);
}

#[test]
fn pipe_without_normals_estimates_them_and_says_so() {
    let r = 0.5;
    let s = pipe_surface(Shape3::Helix, 5000, r, 0.02, false, 3).unwrap();
    let pipe = reconstruct_pipe(&s.points, None, &PipeParams::default()).unwrap();
    assert!(pipe.normals_estimated);
    let c = compare_polylines(&pipe.spine.curve.samples, false, &s.centre, false, r);
    assert!(
        (pipe.radius.value - r).abs() < 0.01 * r,
        "{}",
        pipe.radius.value
    );
    assert!(c.hausdorff < 0.15 * r, "{}", c.hausdorff / r);
}

#[test]
fn given_radius_is_used_and_reported_as_given() {
    let s = pipe_surface(Shape3::Helix, 2000, 0.5, 0.02, false, 3).unwrap();
    let p = PipeParams::default().with_radius(Some(0.5));
    let pipe = reconstruct_pipe(&s.points, s.normals.as_deref(), &p).unwrap();
    assert_eq!(pipe.radius.value, 0.5);
    assert_eq!(pipe.radius.method, RadiusMethod::Given);
    assert!(pipe.radius.local_estimate.is_nan());
    let bad = PipeParams::default().with_radius(Some(-1.0));
    let e = reconstruct_pipe(&s.points, s.normals.as_deref(), &bad).unwrap_err();
    assert!(e.to_string().contains("radius"), "{e}");
}

#[test]
fn same_input_and_seed_give_the_same_pipe() {
    let s = pipe_surface(Shape3::Trefoil, 1500, 0.3, 0.02, true, 4).unwrap();
    let a = reconstruct_pipe(&s.points, s.normals.as_deref(), &PipeParams::default()).unwrap();
    let b = reconstruct_pipe(&s.points, s.normals.as_deref(), &PipeParams::default()).unwrap();
    assert_eq!(
        crate::io::pipe_json::to_json(&a, Default::default()),
        crate::io::pipe_json::to_json(&b, Default::default())
    );
}

#[test]
fn too_few_points_and_bad_normals_are_errors_not_panics() {
    let pts = vec![[0.0, 0.0, 0.0]; 10];
    assert!(matches!(
        reconstruct_pipe(&pts, None, &PipeParams::default()),
        Err(Error::TooFewPoints { .. })
    ));
    let s = pipe_surface(Shape3::Helix, 500, 0.5, 0.02, false, 3).unwrap();
    let mut n = s.normals.clone().unwrap();
    n[7] = [0.0, 0.0, 0.0];
    let e = reconstruct_pipe(&s.points, Some(&n), &PipeParams::default()).unwrap_err();
    assert!(e.to_string().contains("point 7"), "{e}");
    let e = reconstruct_pipe(&s.points, Some(&n[..5]), &PipeParams::default()).unwrap_err();
    assert!(e.to_string().contains("normals"), "{e}");
}

/// A noisy plane patch 10 × 10 with normals ≈ +z.
fn plane(n: usize, seed: u64) -> (Vec<Point<3>>, Vec<Point<3>>) {
    let mut rng = Rng::new(seed);
    (0..n)
        .map(|_| {
            let p = [
                rng.range(-5.0, 5.0),
                rng.range(-5.0, 5.0),
                0.01 * rng.normal(),
            ];
            let nn =
                crate::point::normalize(&[0.02 * rng.normal(), 0.02 * rng.normal(), 1.0]).unwrap();
            (p, nn)
        })
        .unzip()
}

/// A sphere of radius 2 with outward normals and a 2 % radial perturbation.
fn sphere(n: usize, seed: u64) -> (Vec<Point<3>>, Vec<Point<3>>) {
    let mut rng = Rng::new(seed);
    (0..n)
        .map(|_| {
            let u = loop {
                let v = [rng.normal(), rng.normal(), rng.normal()];
                if let Some(u) = crate::point::normalize(&v) {
                    break u;
                }
            };
            let p = crate::point::scale(&u, 2.0 * (1.0 + 0.02 * rng.normal()));
            (p, u)
        })
        .unzip()
}

/// The surface of a 4 × 3 × 2 box, points uniform by area, exact face normals.
fn box_surface(n: usize, seed: u64) -> (Vec<Point<3>>, Vec<Point<3>>) {
    let mut rng = Rng::new(seed);
    let half = [2.0, 1.5, 1.0];
    let areas = [half[1] * half[2], half[0] * half[2], half[0] * half[1]];
    let total: Real = areas.iter().sum();
    (0..n)
        .map(|_| {
            let x = rng.uniform() * total;
            let axis = if x < areas[0] {
                0
            } else if x < areas[0] + areas[1] {
                1
            } else {
                2
            };
            let sign = if rng.uniform() < 0.5 { -1.0 } else { 1.0 };
            let mut p = [0.0; 3];
            let mut nn = [0.0; 3];
            for a in 0..3 {
                p[a] = if a == axis {
                    sign * half[a]
                } else {
                    rng.range(-half[a], half[a])
                };
            }
            nn[axis] = sign;
            (p, nn)
        })
        .unzip()
}

fn refusal(points: &[Point<3>], normals: Option<&[Point<3>]>) -> (&'static str, String) {
    match reconstruct_pipe(points, normals, &PipeParams::default()) {
        Err(e @ Error::NotAPipe { criterion, .. }) => (criterion, e.to_string()),
        other => panic!("expected a refusal, got {:?}", other.map(|p| p.radius)),
    }
}

#[test]
fn plane_patch_is_refused_because_its_normals_are_parallel() {
    let (p, n) = plane(3000, 1);
    let (criterion, msg) = refusal(&p, Some(&n));
    assert_eq!(criterion, "normal_spread", "{msg}");
    assert!(msg.contains("plane") && msg.contains("0.05"), "{msg}");
    // Without normals too (estimated by PCA).
    assert_eq!(refusal(&p, None).0, "normal_spread");
}

#[test]
fn sphere_is_refused_because_its_normals_have_no_local_axis() {
    let (p, n) = sphere(4000, 2);
    let (criterion, msg) = refusal(&p, Some(&n));
    assert_eq!(criterion, "cylindricity", "{msg}");
    assert!(msg.contains("sphere"), "{msg}");
}

#[test]
fn sphere_with_a_given_radius_is_still_refused() {
    let (p, n) = sphere(4000, 3);
    let params = PipeParams::default().with_radius(Some(2.0));
    assert!(matches!(
        reconstruct_pipe(&p, Some(&n), &params),
        Err(Error::NotAPipe { .. })
    ));
}

#[test]
fn box_surface_is_refused_with_the_failed_criterion() {
    let (p, n) = box_surface(6000, 4);
    // Exact face normals: most patches lie in one face, where the normals do not vary and
    // no radius exists; with PCA normals the noise-free faces look the same.
    for normals in [Some(&n[..]), None] {
        let (criterion, msg) = refusal(&p, normals);
        assert!(
            ["usable_patches", "cylindricity", "local_radius_dispersion"].contains(&criterion),
            "{msg}"
        );
        assert!(msg.contains("not a pipe surface"), "{msg}");
    }
}

#[test]
fn mesh_of_a_reconstructed_trefoil_pipe_is_closed_and_near_the_points() {
    let s = pipe_surface(Shape3::Trefoil, 3000, 0.3, 0.02, false, 6).unwrap();
    let pipe = reconstruct_pipe(&s.points, s.normals.as_deref(), &PipeParams::default()).unwrap();
    let mesh = pipe.mesh(24).unwrap();
    assert!(mesh.closed);
    let rings = mesh.vertices.len() / 24;
    assert_eq!(mesh.triangles.len(), 2 * rings * 24);
    // Every mesh vertex lies at distance r of the spine.
    let feet = radius::spine_feet(&mesh.vertices, pipe.spine.bspline());
    for f in feet.iter().step_by(17) {
        assert!((f.distance - pipe.radius.value).abs() < 0.02 * pipe.radius.value);
    }
}
