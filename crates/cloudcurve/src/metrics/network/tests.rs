use super::*;
use crate::generate::{network2, network3, GenerateParams, Network};

type Fits<const D: usize> = Vec<(Vec<Point<D>>, bool)>;

fn truth2(kind: Network) -> NetworkSynthetic<2> {
    network2(kind, &GenerateParams::new().with_points(2000).with_seed(3)).unwrap()
}

/// The truth itself: curves, junctions and crossings.
fn perfect<const D: usize>(t: &NetworkSynthetic<D>) -> (Fits<D>, Vec<(Point<D>, NodeKind)>) {
    let fits = t
        .curves
        .iter()
        .map(|c| (c.polyline.clone(), c.closed))
        .collect();
    let nodes = t
        .junctions
        .iter()
        .map(|&p| (p, NodeKind::Junction))
        .chain(t.crossings.iter().map(|&p| (p, NodeKind::Crossing)))
        .collect();
    (fits, nodes)
}

#[test]
fn the_truth_itself_passes_every_check() {
    for kind in Network::ALL {
        let t = truth2(kind);
        let (fits, nodes) = perfect(&t);
        let s = compare_network(&fits, &nodes, &t);
        assert!(
            s.failures(1.5, 0.98).is_empty(),
            "{kind}: {:?}",
            s.failures(1.5, 0.98)
        );
        // The truth's unsampled end bits are trimmed, so only truth → fit is exactly 0.
        assert!(s.truth_to_fit < 1e-9 && s.coverage == 1.0, "{kind}: {s:?}");
        assert!(s.fit_to_truth < 0.5, "{kind}: {s:?}");
        assert_eq!(s.curves_followed, t.curves.len());
        let p = GenerateParams::new().with_points(500);
        let t3 = network3(kind, &p).unwrap();
        let (fits, nodes) = perfect(&t3);
        let s = compare_network(&fits, &nodes, &t3);
        assert!(s.failures(1.5, 0.98).is_empty(), "{kind} 3D");
    }
}

#[test]
fn order_and_direction_of_the_fits_do_not_matter() {
    let t = truth2(Network::Tree);
    let (fits, nodes) = perfect(&t);
    // Within the tolerance of the truth, but not on it.
    let moved: Fits<2> = fits
        .iter()
        .map(|(p, c)| (p.iter().map(|q| [q[0] + 0.1, q[1] - 0.05]).collect(), *c))
        .collect();
    let a = compare_network(&moved, &nodes, &t);
    let mut shuffled: Fits<2> = moved.iter().rev().cloned().collect();
    for (p, _) in &mut shuffled {
        p.reverse();
    }
    let b = compare_network(&shuffled, &nodes, &t);
    assert_eq!(a.hausdorff, b.hausdorff);
    assert_eq!(a.coverage, b.coverage);
    assert_eq!(a.curves_followed, b.curves_followed);
    assert_eq!(a.failures(1.5, 0.98), b.failures(1.5, 0.98));
    // The followers are renumbered with the fits.
    let n = fits.len();
    for (x, y) in a.followers.iter().zip(&b.followers) {
        assert_eq!(x.0.map(|i| n - 1 - i), y.0);
        assert!((x.1 - y.1).abs() < 1e-12);
    }
    let r = t.mean_half_thickness;
    let expected = (0.1f64.powi(2) + 0.05f64.powi(2)).sqrt() / r;
    assert!(a.truth_to_fit <= expected + 1e-9 && a.truth_to_fit > 0.5 * expected);
}

#[test]
fn a_split_curve_is_not_followed_by_one_curve() {
    let t = truth2(Network::T);
    let (mut fits, nodes) = perfect(&t);
    let stem = fits.remove(1).0;
    let m = stem.len() / 2;
    fits.push((stem[..=m].to_vec(), false));
    fits.push((stem[m..].to_vec(), false));
    let s = compare_network(&fits, &nodes, &t);
    assert_eq!((s.curves_found, s.curves_true), (3, 2));
    assert_eq!(s.curves_followed, 1);
    // Half, and the stretch within 1.5 r of the other half's end.
    assert!((0.5..0.6).contains(&s.followers[1].1), "{:?}", s.followers);
    assert!(s.truth_to_fit < 1e-9 && s.coverage == 1.0);
    let f = s.failures(1.5, 0.98);
    assert_eq!(f.len(), 2, "{f:?}"); // followed and the number of curves
}

#[test]
fn a_missing_branch_costs_coverage_and_hausdorff() {
    let t = truth2(Network::Tree);
    let (mut fits, nodes) = perfect(&t);
    fits.pop();
    let s = compare_network(&fits, &nodes, &t);
    assert_eq!(s.curves_followed, 4);
    // Only the trunk near the junction comes close to the missing branch.
    assert_eq!(s.followers[4].0, Some(0));
    assert!(s.followers[4].1 < 0.2);
    assert!(s.coverage < 0.9 && s.coverage > 0.7, "{}", s.coverage);
    assert!(s.truth_to_fit > 10.0 && s.fit_to_truth < 0.5, "{s:?}");
}

#[test]
fn a_shifted_curve_is_too_far() {
    let t = truth2(Network::TwoCurves);
    let r = t.mean_half_thickness;
    let (mut fits, nodes) = perfect(&t);
    for q in &mut fits[0].0 {
        q[1] += 2.0 * r;
    }
    let s = compare_network(&fits, &nodes, &t);
    assert!((s.hausdorff - 2.0).abs() < 0.05, "{}", s.hausdorff);
    assert_eq!(s.curves_followed, 1);
    assert!(s.coverage < 0.6);
}

#[test]
fn nodes_found_missed_and_invented() {
    let t = truth2(Network::Theta);
    let r = t.mean_half_thickness;
    let (fits, _) = perfect(&t);
    let j = t.junctions.clone();
    let nodes = vec![
        ([j[0][0] + 2.5 * r, j[0][1]], NodeKind::Crossing), // near enough, any special kind
        ([0.0, -2.8], NodeKind::Junction),                  // invented
        ([j[1][0], j[1][1] + 4.0 * r], NodeKind::Junction), // too far: invented, j[1] missed
        (j[1], NodeKind::End),                              // ends do not count
    ];
    let s = compare_network(&fits, &nodes, &t);
    assert_eq!((s.junctions_found, s.junctions_true), (1, 2));
    assert_eq!(s.invented, 2);
    let x = truth2(Network::X);
    let (fits, _) = perfect(&x);
    let s = compare_network(&fits, &[], &x);
    assert_eq!((s.crossings_found, s.crossings_true, s.invented), (0, 1, 0));
}

#[test]
fn a_closed_curve_fitted_open_is_wrong() {
    let t = truth2(Network::FigureEight);
    let (mut fits, nodes) = perfect(&t);
    fits[0].1 = false;
    let s = compare_network(&fits, &nodes, &t);
    assert_eq!((s.closed_right, s.closed_true), (0, 1));
    // Open, it still follows the whole curve but for the closing step.
    assert_eq!(s.curves_followed, 1);
    assert!(s.failures(1.5, 0.98).iter().any(|f| f.contains("closed")));
    // An open truth fitted closed is counted too.
    let t = truth2(Network::TwoCurves);
    let (mut fits, nodes) = perfect(&t);
    fits[1].1 = true;
    let s = compare_network(&fits, &nodes, &t);
    assert_eq!(s.open_closed, 1);
}

#[test]
fn an_x_as_four_half_strokes_follows_nothing() {
    let t = truth2(Network::X);
    let (fits, nodes) = perfect(&t);
    let mut halves = Vec::new();
    for (p, _) in fits {
        let m = p.len() / 2;
        halves.push((p[..=m].to_vec(), false));
        halves.push((p[m..].to_vec(), false));
    }
    let s = compare_network(&halves, &nodes, &t);
    assert_eq!(s.curves_followed, 0);
    assert_eq!(s.curves_found, 4);
    assert!(s.truth_to_fit < 1e-9 && s.coverage == 1.0);
}

#[test]
fn nothing_fitted() {
    let t = truth2(Network::Y);
    let s = compare_network::<2>(&[], &[], &t);
    assert_eq!(s.hausdorff, Real::INFINITY);
    assert_eq!(s.coverage, 0.0);
    assert_eq!(s.curves_followed, 0);
    assert_eq!(s.junctions_found, 0);
    assert!(!s.failures(1.5, 0.98).is_empty());
}

#[test]
fn unsampled_open_ends_are_trimmed() {
    let mut t = truth2(Network::TwoCurves);
    // Keep only the points of the first curve's left half.
    let index = PolylineIndex::new(&t.curves[0].polyline, false);
    t.points.retain(|p| {
        let c = index.closest(p).unwrap();
        c.distance > 2.0 || c.segment < 2048
    });
    let (mut fits, nodes) = perfect(&t);
    fits[0].0.truncate(2049);
    let s = compare_network(&fits, &nodes, &t);
    assert!(s.coverage > 0.999 && s.truth_to_fit < 1e-9, "{s:?}");
    // Untrimmed, the right half of the first curve would be uncovered.
    assert!(s.followers[0].1 > 0.99);
}
