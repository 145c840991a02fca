//! Acceptance checks of curve-network reconstruction (`graph::reconstruct_graph`) on the
//! generated networks (`generate::network`), scored by `metrics::compare_network`: every
//! true curve followed by one single fitted curve over ≥ 90 % of its length (within 1.5 r);
//! Hausdorff of all curves together ≤ 1.5 r (2.0 r with 2 % outliers); ≥ 98 % of the truth
//! within one r; every junction and crossing found within 3 r and none invented; the number of
//! curves right; closed curves closed.
//!
//! One test per network, each over 2D and 3D, 2,000 and 20,000 points, constant and 3×
//! varying thickness, without and with 2 % outliers (QUALITY.md, "Curve networks", has the
//! whole table).

use cloudcurve::generate::{
    network2, network3, GenerateParams, Network, NetworkSynthetic, Thickness,
};
use cloudcurve::graph::{reconstruct_graph, GraphParams};

const SEED: u64 = 11;
const OUTLIERS: f64 = 0.02;
const MIN_COVERAGE: f64 = 0.98;

/// The failures of one case, each prefixed by the case.
fn check<const D: usize>(syn: &NetworkSynthetic<D>, case: &str, outliers: f64) -> Vec<String> {
    let mut noisy = syn.clone();
    noisy.add_outliers(outliers, SEED).unwrap();
    let graph = match reconstruct_graph(&noisy.points, &GraphParams::default()) {
        Ok(g) => g,
        Err(e) => return vec![format!("{case}: refused: {e}")],
    };
    let score = graph.compare_with(syn);
    let max_hausdorff = if outliers > 0.0 { 2.0 } else { 1.5 };
    score
        .failures(max_hausdorff, MIN_COVERAGE)
        .into_iter()
        .map(|f| format!("{case}: {f}"))
        .collect()
}

/// Every case of one network; panics listing every failure.
fn acceptance(kind: Network) {
    let mut failures = Vec::new();
    for n in [2000, 20_000] {
        for (profile, thickness) in [
            ("constant", Thickness::Constant),
            ("varying 3×", Thickness::Varying { ratio: 3.0 }),
        ] {
            let p = GenerateParams::new()
                .with_points(n)
                .with_seed(SEED)
                .with_thickness(thickness);
            let s2 = network2(kind, &p).unwrap();
            let s3 = network3(kind, &p).unwrap();
            for outliers in [0.0, OUTLIERS] {
                let case = |d: usize| format!("{kind} {d}D n={n} {profile} outliers={outliers}");
                failures.extend(check(&s2, &case(2), outliers));
                failures.extend(check(&s3, &case(3), outliers));
            }
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

#[test]
fn two_separate_curves() {
    acceptance(Network::TwoCurves);
}

#[test]
fn concentric_circles() {
    acceptance(Network::ConcentricCircles);
}

#[test]
fn y_junction() {
    acceptance(Network::Y);
}

#[test]
fn t_junction() {
    acceptance(Network::T);
}

#[test]
fn x_crossing() {
    acceptance(Network::X);
}

#[test]
fn tree() {
    acceptance(Network::Tree);
}

#[test]
fn theta() {
    acceptance(Network::Theta);
}

#[test]
fn figure_eight() {
    acceptance(Network::FigureEight);
}

/// Number of curves and of junctions and crossings that `graph` reports for `points`.
fn shape_of<const D: usize>(points: &[[f64; D]]) -> (usize, usize) {
    let g = reconstruct_graph(points, &GraphParams::default()).unwrap();
    let special = g
        .nodes
        .iter()
        .filter(|n| n.kind != cloudcurve::graph::NodeKind::End)
        .count();
    (g.curves.len(), special)
}

/// A cloud that is one curve is one curve with no junction: every single-curve family, 1,000
/// points, both thickness profiles, with 2 % outliers (stray points next to a free end are the
/// likeliest to be joined to the band by mistake).
#[test]
fn single_curves_stay_single() {
    use cloudcurve::generate::{curve2, tube3, Shape2, Shape3};
    let mut wrong = Vec::new();
    for thickness in [Thickness::Constant, Thickness::Varying { ratio: 3.0 }] {
        let p = GenerateParams::new()
            .with_points(1000)
            .with_seed(SEED)
            .with_thickness(thickness);
        for shape in Shape2::ALL {
            let mut s = curve2(shape, &p).unwrap();
            s.add_outliers(OUTLIERS, SEED).unwrap();
            let got = shape_of(&s.points);
            if got != (1, 0) {
                wrong.push(format!("{shape:?} {thickness:?}: {got:?}"));
            }
        }
        for shape in Shape3::ALL {
            let mut s = tube3(shape, &p).unwrap();
            s.add_outliers(OUTLIERS, SEED).unwrap();
            let got = shape_of(&s.points);
            if got != (1, 0) {
                wrong.push(format!("{shape:?} {thickness:?}: {got:?}"));
            }
        }
    }
    assert!(wrong.is_empty(), "(curves, junctions) ≠ (1, 0): {wrong:?}");
}
