use super::intersections::Segments;
use super::*;
use crate::point::point_segment_distance;
use crate::rng::Rng;

const SEED: u64 = 0xC0FFEE;

fn brute_distance<const D: usize>(p: &Point<D>, poly: &[Point<D>], closed: bool) -> Real {
    let n = poly.len();
    if n == 1 {
        return dist(p, &poly[0]);
    }
    let mut best = Real::INFINITY;
    let segs = if closed { n } else { n - 1 };
    for i in 0..segs {
        best = best.min(point_segment_distance(p, &poly[i], &poly[(i + 1) % n]).0);
    }
    best
}

fn random_walk<const D: usize>(rng: &mut Rng, n: usize, step: Real) -> Vec<Point<D>> {
    let mut p = [0.0; D];
    (0..n)
        .map(|_| {
            for x in p.iter_mut() {
                *x += step * rng.normal();
            }
            p
        })
        .collect()
}

fn circle(n: usize, r: Real) -> Vec<Point<2>> {
    (0..n)
        .map(|i| {
            let a = std::f64::consts::TAU * i as Real / n as Real;
            [r * a.cos(), r * a.sin()]
        })
        .collect()
}

// ---------------------------------------------------------------- polyline distance

#[test]
fn distance_to_empty_polyline_is_infinite() {
    let e: [Point<2>; 0] = [];
    assert_eq!(
        polyline_distance(&[[1.0, 2.0]], &e, false),
        vec![Real::INFINITY]
    );
    assert!(PolylineIndex::new(&e, true).closest(&[0.0, 0.0]).is_none());
    assert!(polyline_distance::<2>(&[], &[[0.0, 0.0]], false).is_empty());
}

#[test]
fn distance_to_single_vertex_is_point_distance() {
    let d = polyline_distance(&[[3.0, 4.0, 0.0]], &[[0.0, 0.0, 0.0]], true);
    assert_eq!(d, vec![5.0]);
}

#[test]
fn distance_measures_to_segments_not_vertices() {
    let poly = [[0.0, 0.0], [10.0, 0.0]];
    let c = PolylineIndex::new(&poly, false)
        .closest(&[4.0, 3.0])
        .unwrap();
    assert_eq!((c.distance, c.segment, c.t), (3.0, 0, 0.4));
}

#[test]
fn closing_segment_counts_only_when_closed() {
    let tri = [[0.0, 0.0], [4.0, 0.0], [0.0, 4.0]];
    assert_eq!(polyline_distance(&[[-1.0, 2.0]], &tri, true), vec![1.0]);
    let open = polyline_distance(&[[-1.0, 2.0]], &tri, false)[0];
    assert!(open > 1.0);
}

#[test]
fn indexed_distance_matches_brute_force_2d_and_3d() {
    let mut rng = Rng::new(SEED);
    for &(n, closed) in &[
        (2, false),
        (3, true),
        (17, false),
        (500, true),
        (3000, false),
    ] {
        let poly: Vec<Point<2>> = random_walk(&mut rng, n, 1.0);
        let index = PolylineIndex::new(&poly, closed);
        for _ in 0..300 {
            let q = [rng.range(-30.0, 30.0), rng.range(-30.0, 30.0)];
            let want = brute_distance(&q, &poly, closed);
            assert!(
                (index.distance(&q) - want).abs() <= 1e-12 * (1.0 + want),
                "n={n}"
            );
        }
        let poly3: Vec<Point<3>> = random_walk(&mut rng, n, 1.0);
        let index3 = PolylineIndex::new(&poly3, closed);
        for _ in 0..300 {
            let q = [
                rng.range(-20.0, 20.0),
                rng.range(-20.0, 20.0),
                rng.range(-20.0, 20.0),
            ];
            let want = brute_distance(&q, &poly3, closed);
            assert!(
                (index3.distance(&q) - want).abs() <= 1e-12 * (1.0 + want),
                "n={n}"
            );
        }
    }
}

#[test]
fn indexed_distance_handles_very_uneven_segments() {
    // One long segment among many tiny ones: boxes, not a half-length bound, keep it exact.
    let mut poly: Vec<Point<2>> = (0..1000).map(|i| [i as Real * 1e-3, 0.0]).collect();
    poly.push([1000.0, 50.0]);
    let index = PolylineIndex::new(&poly, false);
    let mut rng = Rng::new(SEED ^ 1);
    for _ in 0..500 {
        let q = [rng.range(-10.0, 1010.0), rng.range(-10.0, 60.0)];
        let want = brute_distance(&q, &poly, false);
        assert!((index.distance(&q) - want).abs() <= 1e-12 * (1.0 + want));
    }
}

// ---------------------------------------------------------------- comparison

#[test]
fn compare_with_empty_polylines_is_nan_not_a_panic() {
    let e: [Point<2>; 0] = [];
    let p = [[0.0, 0.0], [1.0, 0.0]];
    let c = compare_polylines(&e, false, &p, false, 0.1);
    assert!(c.hausdorff.is_nan() && c.mean_distance.is_nan());
    assert_eq!(c.coverage, 0.0);
    let c = compare_polylines(&p, false, &e, false, 0.1);
    assert!(c.hausdorff.is_nan() && c.coverage.is_nan());
}

#[test]
fn hausdorff_of_a_polyline_to_itself_is_zero() {
    let mut rng = Rng::new(SEED);
    let poly: Vec<Point<3>> = random_walk(&mut rng, 400, 0.5);
    let c = compare_polylines(&poly, false, &poly, false, 1e-9);
    assert_eq!(c.hausdorff, 0.0);
    assert_eq!(c.mean_distance, 0.0);
    assert_eq!(c.coverage, 1.0);
}

#[test]
fn hausdorff_to_a_translated_copy_is_the_translation() {
    let truth = circle(2000, 5.0);
    let fit: Vec<Point<2>> = truth.iter().map(|p| [p[0] + 0.3, p[1] - 0.4]).collect();
    let c = compare_polylines(&fit, true, &truth, true, 0.1);
    // A vertex moved by (0.3, −0.4) is 0.5 from its old place but may lie closer to the
    // circle; the farthest ones (moving radially) are 0.5 away up to the chord sag.
    let sag = 5.0 * (1.0 - (std::f64::consts::PI / 2000.0).cos());
    assert!((c.hausdorff - 0.5).abs() <= sag + 1e-12, "{}", c.hausdorff);
    // Straight polylines have no sag: exact.
    let line: Vec<Point<2>> = (0..=100).map(|i| [i as Real * 0.1, 0.0]).collect();
    let up: Vec<Point<2>> = line.iter().map(|p| [p[0], p[1] + 0.25]).collect();
    let c = compare_polylines(&up, false, &line, false, 0.1);
    assert_eq!(
        (c.hausdorff, c.fit_to_truth_max, c.truth_to_fit_max),
        (0.25, 0.25, 0.25)
    );
    assert!((c.mean_distance - 0.25).abs() < 1e-15);
    assert_eq!(c.coverage, 0.0);
}

#[test]
fn coverage_of_half_a_polyline_is_one_half() {
    let truth = circle(4000, 5.0);
    let fit: Vec<Point<2>> = truth[..2001].to_vec();
    let c = compare_polylines(&fit, false, &truth, true, 0.01);
    assert!((c.coverage - 0.5).abs() < 1e-3, "{}", c.coverage);
    assert_eq!(c.fit_to_truth_max, 0.0);
    // The bottom of the circle is 5√2 from the fit's end points.
    assert!(
        (c.truth_to_fit_max - 50f64.sqrt()).abs() < 1e-9,
        "{}",
        c.truth_to_fit_max
    );
}

#[test]
fn compare_matches_brute_force_on_random_polylines() {
    let mut rng = Rng::new(SEED ^ 2);
    for _ in 0..5 {
        let truth: Vec<Point<2>> = random_walk(&mut rng, 300, 1.0);
        let fit: Vec<Point<2>> = truth
            .iter()
            .map(|p| [p[0] + 0.3 * rng.normal(), p[1]])
            .collect();
        let c = compare_polylines(&fit, false, &truth, true, 0.2);
        let ft: Vec<Real> = fit
            .iter()
            .map(|p| brute_distance(p, &truth, true))
            .collect();
        let tf: Vec<Real> = truth
            .iter()
            .map(|p| brute_distance(p, &fit, false))
            .collect();
        let max = |v: &[Real]| v.iter().cloned().fold(0.0, Real::max);
        assert!((c.fit_to_truth_max - max(&ft)).abs() < 1e-12);
        assert!((c.truth_to_fit_max - max(&tf)).abs() < 1e-12);
        assert_eq!(c.hausdorff, c.fit_to_truth_max.max(c.truth_to_fit_max));
        // Arc-length weights, by hand.
        let weights = |p: &[Point<2>], closed: bool| {
            let n = p.len();
            let mut w = vec![0.0; n];
            let segs = if closed { n } else { n - 1 };
            for i in 0..segs {
                let l = dist(&p[i], &p[(i + 1) % n]) / 2.0;
                w[i] += l;
                w[(i + 1) % n] += l;
            }
            w
        };
        let mean = |v: &[Real], w: &[Real]| {
            v.iter().zip(w).map(|(a, b)| a * b).sum::<Real>() / w.iter().sum::<Real>()
        };
        let (wf, wt) = (weights(&fit, false), weights(&truth, true));
        let want = 0.5 * (mean(&ft, &wf) + mean(&tf, &wt));
        assert!((c.mean_distance - want).abs() < 1e-12);
        let cov: Vec<Real> = tf.iter().map(|&d| (d <= 0.2) as u8 as Real).collect();
        assert!((c.coverage - mean(&cov, &wt)).abs() < 1e-12);
    }
}

// ---------------------------------------------------------------- distance summary

#[test]
fn summary_of_nothing_is_nan() {
    let s = distance_summary(&[]);
    assert!(s.mean.is_nan() && s.rms.is_nan() && s.max.is_nan());
    assert_eq!(s.percentiles.len(), 4);
    assert!(s.percentiles.iter().all(|&(_, v)| v.is_nan()));
}

#[test]
fn summary_of_one_value() {
    let s = distance_summary(&[2.0]);
    assert_eq!((s.mean, s.rms, s.max), (2.0, 2.0, 2.0));
    assert!(s.percentiles.iter().all(|&(_, v)| v == 2.0));
}

#[test]
fn summary_percentiles_interpolate_like_numpy() {
    let v: Vec<Real> = (0..=100).rev().map(|i| i as Real).collect();
    let s = distance_summary(&v);
    assert_eq!(
        s.percentiles,
        vec![(50.0, 50.0), (90.0, 90.0), (95.0, 95.0), (99.0, 99.0)]
    );
    assert_eq!(s.max, 100.0);
    assert_eq!(s.mean, 50.0);
    let s = distance_summary(&[0.0, 10.0]);
    assert_eq!(s.percentiles[1], (90.0, 9.0));
    let s = distance_summary(&[3.0, 4.0]);
    assert!((s.rms - 12.5f64.sqrt()).abs() < 1e-15);
}

// ---------------------------------------------------------------- self-intersections

#[test]
fn self_intersections_of_tiny_polylines_are_zero() {
    assert_eq!(self_intersections_2d(&[], false), 0);
    assert_eq!(self_intersections_2d(&[[0.0, 0.0]], true), 0);
    assert_eq!(self_intersections_2d(&[[0.0, 0.0], [1.0, 0.0]], true), 0);
    assert_eq!(
        self_intersections_2d(&[[0.0, 0.0], [0.0, 0.0], [0.0, 0.0]], false),
        0
    );
    assert_eq!(
        self_intersections_2d(&[[0.0, 0.0], [1.0, 0.0], [0.0, 1.0]], true),
        0
    );
}

#[test]
fn a_circle_has_no_self_intersection() {
    assert_eq!(self_intersections_2d(&circle(1000, 1.0), true), 0);
    // Repeating the first vertex at the end is the same closed polyline.
    let mut c = circle(1000, 1.0);
    c.push(c[0]);
    assert_eq!(self_intersections_2d(&c, true), 0);
    // Open, its end touches its start: one contact.
    assert_eq!(self_intersections_2d(&c, false), 1);
    c.pop();
    assert_eq!(self_intersections_2d(&c, false), 0);
}

#[test]
fn a_figure_eight_has_one() {
    // Lemniscate of Gerono, sampled so that no vertex lies on the crossing.
    let eight: Vec<Point<2>> = (0..999)
        .map(|i| {
            let t = std::f64::consts::TAU * (i as Real + 0.37) / 999.0;
            [t.sin(), t.sin() * t.cos()]
        })
        .collect();
    assert_eq!(self_intersections_2d(&eight, true), 1);
    // A bow-tie.
    let bow = [[0.0, 0.0], [2.0, 2.0], [2.0, 0.0], [0.0, 2.0]];
    assert_eq!(self_intersections_2d(&bow, true), 1);
    assert_eq!(self_intersections_2d(&bow, false), 1);
}

#[test]
fn a_crossing_through_shared_vertices_counts_once() {
    // Passes through the origin twice, each time at a vertex.
    let eight = [
        [0.0, 0.0],
        [1.0, 1.0],
        [1.0, -1.0],
        [0.0, 0.0],
        [-1.0, 1.0],
        [-1.0, -1.0],
    ];
    assert_eq!(self_intersections_2d(&eight, true), 1);
    // A crossing through a vertex of one strand only.
    let x = [
        [-1.0, 0.0],
        [0.0, 0.0],
        [1.0, 0.0],
        [1.0, 1.0],
        [0.0, 1.0],
        [0.0, -1.0],
    ];
    assert_eq!(self_intersections_2d(&x, false), 1);
}

#[test]
fn a_zig_zag_is_simple_and_a_touching_vertex_is_one_contact() {
    let zig = [[0.0, 0.0], [1.0, 1.0], [2.0, 0.0], [3.0, 1.0], [4.0, 0.0]];
    assert_eq!(self_intersections_2d(&zig, false), 0);
    // Zig-zag back below the first one, with a vertex touching segment (0,0)–(1,1) at its
    // middle from one side: the two segments meeting at that vertex see it once between them.
    let touch = [
        [0.0, 0.0],
        [1.0, 1.0],
        [2.0, 0.0],
        [2.0, -1.0],
        [0.5, 0.5],
        [1.0, 0.2],
    ];
    assert_eq!(self_intersections_2d(&touch, false), 1);
    // The same, but crossing to the other side at the vertex: still one.
    let mut cross = touch;
    cross[5] = [-1.0, 0.5];
    assert_eq!(self_intersections_2d(&cross, false), 1);
    // The open polyline's last vertex touching an earlier segment counts too.
    let end_touch = [[0.0, 0.0], [2.0, 0.0], [2.0, 1.0], [1.0, 0.0]];
    assert_eq!(self_intersections_2d(&end_touch, false), 1);
    // Its first vertex touching a later segment.
    let start_touch = [[1.0, 0.0], [1.0, 1.0], [0.0, 1.0], [0.0, 0.0], [2.0, 0.0]];
    assert_eq!(self_intersections_2d(&start_touch, false), 1);
}

#[test]
fn collinear_overlaps_and_fold_backs_count() {
    // Non-adjacent segments overlapping along y = 0.
    let over = [
        [0.0, 0.0],
        [3.0, 0.0],
        [3.0, 1.0],
        [1.0, 1.0],
        [1.0, 0.0],
        [2.0, 0.0],
    ];
    assert_eq!(self_intersections_2d(&over, false), 1);
    // Doubling straight back over the previous segment.
    assert_eq!(
        self_intersections_2d(&[[0.0, 0.0], [2.0, 0.0], [1.0, 0.0]], false),
        1
    );
    // Going straight on is not a fold.
    assert_eq!(
        self_intersections_2d(&[[0.0, 0.0], [1.0, 0.0], [2.0, 0.0]], false),
        0
    );
}

fn brute_intersections(poly: &[Point<2>], closed: bool) -> usize {
    let segs = Segments::new(poly, closed);
    let m = segs.count();
    let mut n = 0;
    for i in 0..m {
        for j in i + 1..m {
            n += segs.pair_meets(i, j) as usize;
        }
    }
    n
}

#[test]
fn indexed_count_matches_brute_force_on_random_polylines() {
    let mut rng = Rng::new(SEED ^ 3);
    for &(n, closed) in &[(5, true), (40, false), (300, true), (800, false)] {
        let walk: Vec<Point<2>> = random_walk(&mut rng, n, 1.0);
        assert_eq!(
            self_intersections_2d(&walk, closed),
            brute_intersections(&walk, closed)
        );
        // On an integer lattice, so that touching and collinear cases really occur.
        let lattice: Vec<Point<2>> = (0..n)
            .map(|_| [rng.below(6) as Real, rng.below(6) as Real])
            .collect();
        assert_eq!(
            self_intersections_2d(&lattice, closed),
            brute_intersections(&lattice, closed),
            "n={n}"
        );
    }
}

#[test]
fn self_intersections_of_a_hundred_thousand_segments() {
    // A spiral with 100 000 segments: simple. Then a closed version, whose closing chord
    // crosses every inner turn.
    let spiral: Vec<Point<2>> = (0..100_000)
        .map(|i| {
            let t = i as Real * 1e-3;
            let r = 1.0 + 0.1 * t;
            [r * t.cos(), r * t.sin()]
        })
        .collect();
    let start = std::time::Instant::now();
    assert_eq!(self_intersections_2d(&spiral, false), 0);
    let closed = self_intersections_2d(&spiral, true);
    // Only the closing chord can cross: count its contacts by brute force.
    let segs = Segments::new(&spiral, true);
    let m = segs.count();
    let chord = (0..m - 1).filter(|&j| segs.pair_meets(j, m - 1)).count();
    assert!(chord >= 10, "{chord}");
    assert_eq!(closed, chord);
    assert!(start.elapsed().as_secs() < 20, "{:?}", start.elapsed());
}
