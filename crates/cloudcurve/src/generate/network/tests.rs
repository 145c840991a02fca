use super::*;
use crate::generate::Thickness;
use crate::metrics::PolylineIndex;

const SEED: u64 = 0x5EED;

fn varying() -> Thickness {
    Thickness::Varying { ratio: 3.0 }
}

fn params(points: usize, thickness: Thickness) -> GenerateParams {
    GenerateParams::new()
        .with_points(points)
        .with_seed(SEED)
        .with_thickness(thickness)
}

fn length<const D: usize>(c: &TrueCurve<D>) -> Real {
    let p = &c.polyline;
    let mut l: Real = p.windows(2).map(|w| dist(&w[0], &w[1])).sum();
    if c.closed {
        l += dist(&p[p.len() - 1], &p[0]);
    }
    l
}

/// (curves, closed curves, junctions, crossings) of each network.
fn expected(kind: Network) -> (usize, usize, usize, usize) {
    match kind {
        Network::TwoCurves => (2, 0, 0, 0),
        Network::ConcentricCircles => (2, 2, 0, 0),
        Network::Y => (3, 0, 1, 0),
        Network::T => (2, 0, 1, 0),
        Network::X => (2, 0, 0, 1),
        Network::Tree => (5, 0, 4, 0),
        Network::Theta => (2, 1, 2, 0),
        Network::FigureEight => (1, 1, 0, 1),
    }
}

fn counts<const D: usize>(s: &NetworkSynthetic<D>) -> (usize, usize, usize, usize) {
    (
        s.curves.len(),
        s.curves.iter().filter(|c| c.closed).count(),
        s.junctions.len(),
        s.crossings.len(),
    )
}

#[test]
fn counts_of_curves_junctions_and_crossings() {
    for kind in Network::ALL {
        for t in [Thickness::Constant, varying()] {
            let s2 = network2(kind, &params(300, t)).unwrap();
            let s3 = network3(kind, &params(300, t)).unwrap();
            assert_eq!(counts(&s2), expected(kind), "{kind} 2D");
            assert_eq!(counts(&s3), expected(kind), "{kind} 3D");
            assert_eq!(s2.points.len(), 300);
            assert_eq!(s3.points.len(), 300);
            assert_eq!(s2.name, kind.name());
        }
    }
}

#[test]
fn both_sizes_work() {
    for kind in [Network::Tree, Network::FigureEight] {
        for n in [2000, 20_000] {
            assert_eq!(
                network2(kind, &params(n, varying())).unwrap().points.len(),
                n
            );
            assert_eq!(
                network3(kind, &params(n, varying())).unwrap().points.len(),
                n
            );
        }
    }
}

#[test]
fn names_round_trip_and_unknown_lists_them() {
    for kind in Network::ALL {
        assert_eq!(kind.name().parse::<Network>().unwrap(), kind);
        assert_eq!(kind.name().to_uppercase().parse::<Network>().unwrap(), kind);
        assert_eq!(kind.to_string(), kind.name());
    }
    let e = "w".parse::<Network>().unwrap_err();
    assert!(e.to_string().contains("figure-eight"), "{e}");
}

fn check_truth<const D: usize>(s: &NetworkSynthetic<D>) {
    let name = &s.name;
    for c in &s.curves {
        let n = c.polyline.len();
        assert_eq!(n, if c.closed { 4096 } else { 4097 }, "{name}");
        let step = length(c) / TRUTH_INTERVALS as Real;
        for w in c.polyline.windows(2) {
            let d = dist(&w[0], &w[1]);
            assert!(
                (d - step).abs() < 1e-3 * step,
                "{name}: uneven step {d} vs {step}"
            );
        }
        assert!(length(c) >= 15.0 * s.mean_half_thickness, "{name}");
    }
    let indices: Vec<_> = s
        .curves
        .iter()
        .map(|c| PolylineIndex::new(&c.polyline, c.closed))
        .collect();
    let on = |p: &Point<D>| indices.iter().filter(|i| i.distance(p) < 1e-6).count();
    for j in &s.junctions {
        let k = on(j);
        // A junction joins 3+ branches: on a curve passing through and one ending there, on
        // three curves ending there, or on the circle and the chord of a theta.
        assert!(k >= 2, "{name}: junction {j:?} on {k} curves");
    }
    for x in &s.crossings {
        let k = on(x);
        assert!(
            k == 2 || (k == 1 && s.curves.len() == 1),
            "{name}: crossing on {k}"
        );
    }
}

#[test]
fn truth_is_dense_even_and_nodes_lie_on_the_curves() {
    for kind in Network::ALL {
        check_truth(&network2(kind, &params(10, Thickness::Constant)).unwrap());
        check_truth(&network3(kind, &params(10, Thickness::Constant)).unwrap());
    }
}

#[test]
fn shapes_are_the_named_ones() {
    let p = params(10, Thickness::Constant);
    // Y: three branches at 120°, each starting at the junction.
    let y = network2(Network::Y, &p).unwrap();
    let dirs: Vec<Point<2>> = y
        .curves
        .iter()
        .map(|c| {
            assert!(dist(&c.polyline[0], &y.junctions[0]) < 1e-9);
            crate::point::normalize(&sub(&c.polyline[40], &c.polyline[0])).unwrap()
        })
        .collect();
    for i in 0..3 {
        let cos = dot(&dirs[i], &dirs[(i + 1) % 3]);
        assert!((cos - (-0.5)).abs() < 0.02, "Y angle cos {cos}");
    }
    // X: crossing at 60–90°.
    let x = network2(Network::X, &p).unwrap();
    let mid = |c: &TrueCurve<2>| {
        let m = c.polyline.len() / 2;
        crate::point::normalize(&sub(&c.polyline[m + 20], &c.polyline[m - 20])).unwrap()
    };
    let angle = dot(&mid(&x.curves[0]), &mid(&x.curves[1]))
        .acos()
        .to_degrees();
    assert!((60.0..=90.0).contains(&angle), "X angle {angle}");
    // Tree: branches shorter than the trunk, ≥ 15 r, leaving it at 30–60° on alternating sides.
    let t = network2(Network::Tree, &p).unwrap();
    let trunk = &t.curves[0];
    let trunk_index = PolylineIndex::new(&trunk.polyline, false);
    let mut sides = Vec::new();
    for b in &t.curves[1..] {
        assert!(length(b) < length(trunk) && length(b) >= 15.0 * t.mean_half_thickness);
        let start = b.polyline[0];
        assert!(trunk_index.distance(&start) < 1e-6);
        let c = trunk_index.closest(&start).unwrap();
        let tangent = crate::point::normalize(&sub(
            &trunk.polyline[c.segment + 1],
            &trunk.polyline[c.segment],
        ))
        .unwrap();
        let d = crate::point::normalize(&sub(&b.polyline[40], &start)).unwrap();
        let angle = dot(&tangent, &d).acos().to_degrees();
        assert!((30.0..=60.0).contains(&angle), "tree branch at {angle}°");
        sides.push((tangent[0] * d[1] - tangent[1] * d[0]).signum());
    }
    assert_eq!(sides, vec![1.0, -1.0, 1.0, -1.0]);
    // Concentric circles: radii ratio 2.
    let cc = network2(Network::ConcentricCircles, &p).unwrap();
    let radius = |c: &TrueCurve<2>| norm(&c.polyline[0]);
    assert!((radius(&cc.curves[1]) / radius(&cc.curves[0]) - 2.0).abs() < 1e-9);
    // Theta: the chord's ends are the junctions, on the circle.
    let th = network2(Network::Theta, &p).unwrap();
    let chord = &th.curves[1].polyline;
    assert!(dist(&chord[0], &th.junctions[0]) < 1e-9);
    assert!(dist(&chord[chord.len() - 1], &th.junctions[1]) < 1e-9);
    // Figure eight: passes the crossing twice.
    let f8 = network2(Network::FigureEight, &p).unwrap();
    let passes = f8.curves[0]
        .polyline
        .iter()
        .filter(|q| dist(q, &f8.crossings[0]) < 0.01)
        .count();
    assert!(passes >= 2 && f8.curves[0].closed);
}

/// Distance to the nearest curve, measured to every curve.
fn nearest<const D: usize>(indices: &[PolylineIndex<D>], p: &Point<D>) -> Real {
    indices
        .iter()
        .map(|i| i.distance(p))
        .fold(Real::INFINITY, Real::min)
}

#[test]
fn every_point_lies_within_the_bands() {
    for kind in Network::ALL {
        for t in [Thickness::Constant, varying()] {
            let s2 = network2(kind, &params(2000, t)).unwrap();
            let s3 = network3(kind, &params(2000, t)).unwrap();
            check_within(&s2);
            check_within(&s3);
        }
    }
}

fn check_within<const D: usize>(s: &NetworkSynthetic<D>) {
    let indices: Vec<_> = s
        .curves
        .iter()
        .map(|c| PolylineIndex::new(&c.polyline, c.closed))
        .collect();
    let mut far: Real = 0.0;
    for p in &s.points {
        let d = nearest(&indices, p);
        assert!(d <= s.max_half_thickness * (1.0 + 1e-6), "{}: {d}", s.name);
        far = far.max(d);
    }
    // The bands are filled out to their edge.
    assert!(far > 0.9 * s.max_half_thickness, "{}: {far}", s.name);
}

#[test]
fn density_is_not_doubled_where_bands_overlap() {
    // Discs of radius r at the node and halfway along a branch hold the same share.
    for (kind, along) in [(Network::Y, (0usize, 0.5)), (Network::X, (0, 0.25))] {
        let s = network2(kind, &params(40_000, Thickness::Constant)).unwrap();
        let r = s.mean_half_thickness;
        let node = s
            .junctions
            .first()
            .or(s.crossings.first())
            .copied()
            .unwrap();
        let c = &s.curves[along.0].polyline;
        let away = c[(along.1 * (c.len() - 1) as Real) as usize];
        let count = |q: &Point<2>| s.points.iter().filter(|p| dist(p, q) <= r).count() as Real;
        let ratio = count(&node) / count(&away);
        assert!(
            (0.8..1.25).contains(&ratio),
            "{kind}: density ratio {ratio}"
        );
    }
    // The figure eight's crossing too (the two halves of one curve).
    let s = network3(Network::FigureEight, &params(40_000, Thickness::Constant)).unwrap();
    let r = s.mean_half_thickness;
    let c = &s.curves[0].polyline;
    let count = |q: &Point<3>| s.points.iter().filter(|p| dist(p, q) <= r).count() as Real;
    let ratio = count(&s.crossings[0]) / count(&c[c.len() / 8]);
    assert!(
        (0.75..1.33).contains(&ratio),
        "figure eight: density ratio {ratio}"
    );
}

#[test]
fn same_params_give_identical_output_and_seeds_differ() {
    for kind in Network::ALL {
        let p = params(500, varying());
        assert_eq!(network2(kind, &p).unwrap(), network2(kind, &p).unwrap());
        assert_eq!(network3(kind, &p).unwrap(), network3(kind, &p).unwrap());
        let other = p.clone().with_seed(SEED + 1);
        assert_ne!(
            network2(kind, &p).unwrap().points,
            network2(kind, &other).unwrap().points
        );
    }
}

#[test]
fn truth_does_not_depend_on_seed_size_or_profile() {
    for kind in Network::ALL {
        let a = network3(kind, &params(100, Thickness::Constant)).unwrap();
        let b = network3(kind, &params(3000, varying()).with_seed(99)).unwrap();
        assert_eq!(a.curves, b.curves, "{kind}");
        assert_eq!(a.junctions, b.junctions, "{kind}");
        assert_eq!(a.crossings, b.crossings, "{kind}");
        assert_eq!(a.mean_half_thickness, b.mean_half_thickness);
    }
}

#[test]
fn points_are_shuffled() {
    let s = network2(Network::Tree, &params(2000, Thickness::Constant)).unwrap();
    // Consecutive points are not neighbours along the curves.
    let close = s
        .points
        .windows(2)
        .filter(|w| dist(&w[0], &w[1]) < 0.5)
        .count();
    assert!(close < 200, "{close} consecutive points close together");
}

#[test]
fn three_d_networks_are_not_planar() {
    for kind in Network::ALL {
        let s = network3(kind, &params(10, Thickness::Constant)).unwrap();
        let all: Vec<Point<3>> = s.curves.iter().flat_map(|c| c.polyline.clone()).collect();
        let c = crate::linalg::centroid(all.iter().copied());
        let e = crate::linalg::principal_axes(all.iter().copied(), &c);
        let rms = (e.values[2] / all.len() as Real).sqrt();
        assert!(rms > 0.05, "{kind}: out-of-plane rms {rms}");
    }
}

#[test]
fn curves_keep_six_half_thicknesses_apart_away_from_nodes() {
    // Also what `check_clearance` enforces; here on the published polylines.
    for kind in Network::ALL {
        let s = network2(kind, &params(10, varying())).unwrap();
        let r = s.max_half_thickness;
        let nodes: Vec<Point<2>> = s.junctions.iter().chain(&s.crossings).copied().collect();
        let step = 16;
        for (i, a) in s.curves.iter().enumerate() {
            for (j, b) in s.curves.iter().enumerate().skip(i + 1) {
                for p in a.polyline.iter().step_by(step) {
                    for q in b.polyline.iter().step_by(step) {
                        if dist(p, q) < 6.0 * r {
                            let near = nodes.iter().any(|n| dist(n, p) < 12.0 * r);
                            assert!(near, "{kind}: curves {i} and {j} close at {p:?}");
                        }
                    }
                }
            }
        }
    }
}

#[test]
fn bad_parameters_and_too_thick_bands_are_refused() {
    assert!(matches!(
        network2(Network::Y, &params(0, Thickness::Constant)),
        Err(Error::InvalidParameter { name: "points", .. })
    ));
    for kind in Network::ALL {
        let p = params(10, Thickness::Constant).with_half_thickness(1.0);
        let e = match network2(kind, &p) {
            Ok(_) => panic!("{kind}: a half-thickness of 1 accepted"),
            Err(e) => e,
        };
        assert!(
            matches!(
                e,
                Error::InvalidParameter {
                    name: "half_thickness",
                    ..
                }
            ),
            "{kind}: {e}"
        );
    }
    assert!(network2(Network::Tree, &params(10, varying()).with_scale(2.0)).is_ok());
}

#[test]
fn outliers_are_added_and_the_truth_kept() {
    let mut s = network3(Network::Theta, &params(1000, Thickness::Constant)).unwrap();
    let truth = s.curves.clone();
    assert_eq!(s.add_outliers(0.02, 5).unwrap(), 20);
    assert_eq!(s.points.len(), 1020);
    assert_eq!(s.curves, truth);
    assert!(s.add_outliers(1.5, 5).is_err());
}

#[test]
fn scale_scales_the_truth() {
    let a = network2(Network::T, &params(10, Thickness::Constant)).unwrap();
    let b = network2(Network::T, &params(10, Thickness::Constant).with_scale(2.0)).unwrap();
    assert!((b.mean_half_thickness - 2.0 * a.mean_half_thickness).abs() < 1e-12);
    let p = a.curves[1].polyline[100];
    let q = b.curves[1].polyline[100];
    assert!(dist(&scale(&p, 2.0), &q) < 1e-9);
}
