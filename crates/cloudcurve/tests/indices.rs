//! Every index a result reports names the input point it claims to, checked by coordinates:
//! with outliers set aside, with `component`, and with more points than the working subset
//! and the ordering subsample.

use cloudcurve::generate::{curve2, tube3, GenerateParams, Shape2, Shape3, Synthetic};
use cloudcurve::metrics::PolylineIndex;
use cloudcurve::point::dist;
use cloudcurve::reconstruct::{reconstruct, ReconstructParams, Reconstruction, ORDER_POINTS};
use cloudcurve::{Point, Real};

/// Checks every index of `rec` against `input`:
/// * thin point `j` is the thin image of input point `thin_indices[j]`: no further from it
///   than that input point's distance from the true centre curve plus `r` (the thin cloud
///   lies within about a half-thickness of the centre, and a wrong index lands a whole
///   stretch of curve away);
/// * ordered point `i` is exactly the thin point of input point `ordering.indices[i]`;
/// * the ordering's start and the rejected outliers are input indices too.
fn check_indices<const D: usize>(
    input: &[Point<D>],
    rec: &Reconstruction<D>,
    to_centre: impl Fn(&Point<D>) -> Real,
    r: Real,
) {
    let reach = |p: &Point<D>| to_centre(p) + r;
    let thin = &rec.cloud.thinning.points;
    let thin_indices = rec.cloud.thin_indices();
    assert_eq!(thin.len(), thin_indices.len());
    assert_eq!(
        thin_indices.len() + rec.cloud.outliers.rejected.len(),
        input.len()
    );
    let mut thin_of = vec![None; input.len()];
    for (j, &i) in thin_indices.iter().enumerate() {
        assert!(thin_of[i as usize].is_none(), "input {i} thinned twice");
        thin_of[i as usize] = Some(j);
        let d = dist(&input[i as usize], &thin[j]);
        let most = reach(&input[i as usize]);
        assert!(
            d <= most,
            "thin point {j} lies {d} > {most} from input point {i}"
        );
    }
    for &r in &rec.cloud.outliers.rejected {
        assert!(
            thin_of[r as usize].is_none(),
            "rejected input {r} was thinned"
        );
    }
    let ord = &rec.curve.ordering;
    assert_eq!(ord.points.len(), ord.indices.len());
    for (k, (&i, p)) in ord.indices.iter().zip(&ord.points).enumerate() {
        let j = thin_of[i as usize].unwrap_or_else(|| panic!("ordered {k}: input {i} not thinned"));
        // The ordered points are moved back to the input frame after the fit: equal up to
        // the rounding of that translation.
        assert!(
            dist(&thin[j], p) <= 1e-9 * (1.0 + p.iter().fold(0.0, |m: Real, c| m.max(c.abs())))
        );
        let d = dist(&input[i as usize], p);
        assert!(
            d <= reach(&input[i as usize]),
            "ordered point {k} lies {d} from input {i}"
        );
    }
    assert!(
        thin_of[ord.start].is_some(),
        "the start is not a thinned input point"
    );
}

/// Distance to the true centre curve of `syn`.
fn centre_distance<const D: usize>(syn: &Synthetic<D>) -> impl Fn(&Point<D>) -> Real + '_ {
    let index = PolylineIndex::new(&syn.centre, syn.closed);
    move |p| index.distance(p)
}

fn with_outliers<const D: usize>(mut syn: Synthetic<D>, fraction: Real) -> Synthetic<D> {
    syn.add_outliers(fraction, 7).unwrap();
    syn
}

/// A plane cloud of `points` points seeded by `seed`, with a `fraction` of outliers added.
fn plane_cloud(shape: Shape2, points: usize, seed: u64, fraction: Real) -> Synthetic<2> {
    let p = GenerateParams::new().with_points(points).with_seed(seed);
    with_outliers(curve2(shape, &p).unwrap(), fraction)
}

/// Reconstructs a generated cloud with every parameter automatic and checks its indices
/// against the true centre curve.
fn reconstruct_and_check<const D: usize>(syn: &Synthetic<D>) -> Reconstruction<D> {
    let rec = reconstruct(&syn.points, &ReconstructParams::default()).unwrap();
    check_indices(
        &syn.points,
        &rec,
        centre_distance(syn),
        syn.max_half_thickness,
    );
    rec
}

#[test]
fn indices_name_input_points_with_outliers() {
    // The case of the report: a sine with 5 % outliers, whose indices used to point a median
    // of 17 half-thicknesses away.
    let p = GenerateParams::new().with_points(4000).with_seed(3);
    let syn = with_outliers(curve2(Shape2::Sine, &p).unwrap(), 0.05);
    let rec = reconstruct_and_check(&syn);
    assert!(!rec.cloud.outliers.rejected.is_empty());
    let syn = with_outliers(tube3(Shape3::Helix, &p).unwrap(), 0.03);
    let rec = reconstruct_and_check(&syn);
    assert!(!rec.cloud.outliers.rejected.is_empty());
}

#[test]
fn indices_name_input_points_of_a_component() {
    // Two copies of a spiral side by side; with outliers, so that every index space (kept,
    // component) is in play.
    let a = plane_cloud(Shape2::Arc, 3000, 5, 0.02);
    let shift = 40.0;
    let mut input = a.points.clone();
    // The second part is smaller, so it is component 1.
    input.extend(a.points.iter().step_by(2).map(|q| [q[0] + shift, q[1]]));
    for k in [0, 1] {
        let params = ReconstructParams::default().with_component(Some(k));
        let rec = reconstruct(&input, &params).unwrap();
        let near = centre_distance(&a);
        let to_centre = |q: &Point<2>| near(q).min(near(&[q[0] - shift, q[1]]));
        check_indices(&input, &rec, to_centre, a.max_half_thickness);
        let in_second = rec
            .curve
            .ordering
            .indices
            .iter()
            .filter(|&&i| i as usize >= a.points.len())
            .count();
        let n = rec.curve.ordering.indices.len();
        match k {
            0 => assert_eq!(in_second, 0, "component 0 indices in the second part"),
            _ => assert_eq!(in_second, n, "component 1 indices outside the second part"),
        }
    }
}

#[test]
fn indices_name_input_points_beyond_the_working_subset() {
    // More points than the working subset (10,000): the outlier step and the thinning run on
    // the subset, every other point follows.
    let syn = plane_cloud(Shape2::Spiral, 30_000, 9, 0.02);
    let rec = reconstruct_and_check(&syn);
    assert!(!rec.cloud.thinning.work.is_all());
}

#[test]
fn indices_name_input_points_beyond_the_ordering_subsample() {
    // A thin cloud larger than ORDER_POINTS is ordered through a subsample of it.
    let syn = plane_cloud(Shape2::Sine, ORDER_POINTS + 20_000, 4, 0.01);
    reconstruct_and_check(&syn);
}
