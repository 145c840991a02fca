//! Sharp corners (`cloudcurve::corners`): generated outlines with known corners, the flags that
//! turn the step off or change its angle, and smooth curves that must stay free of corners.

use cloudcurve::corners::CornerParams;
use cloudcurve::generate::outline::{outline2, Outline, OutlineNoise, OutlineParams};
use cloudcurve::generate::{curve2, GenerateParams, Shape2, Thickness};
use cloudcurve::metrics::{compare_polylines, PolylineIndex};
use cloudcurve::reconstruct::{reconstruct, ReconstructParams};

fn cloud(
    outline: Outline,
    n: usize,
    share: f64,
    seed: u64,
) -> cloudcurve::generate::outline::OutlineSynthetic {
    let length = outline2(outline, &OutlineParams::default()).unwrap().length;
    outline2(
        outline,
        &OutlineParams::default()
            .with_points(n)
            .with_seed(seed)
            .with_noise(OutlineNoise::Gaussian {
                sigma: share * length / 2.0,
            }),
    )
    .unwrap()
}

fn dist(a: &[f64; 2], b: &[f64; 2]) -> f64 {
    ((a[0] - b[0]).powi(2) + (a[1] - b[1]).powi(2)).sqrt()
}

/// Polygons with clear corners, 10,000 points, Gaussian noise of 0.5 % and 1.5 % of the
/// length (the L only at 0.5 %: at 1.5 % its arms are 5.5 w wide and its corners 5.5 w apart,
/// QUALITY.md): every true corner is found within 2 w with its angle within 15°, none is
/// invented, every true corner lies within one w of the curve, and the curve comes back
/// closed.
#[test]
fn polygon_corners_are_found_and_kept_sharp() {
    let mut failures = Vec::new();
    for (outline, share) in [
        (Outline::Square, 0.005),
        (Outline::Square, 0.015),
        (Outline::Rectangle, 0.005),
        (Outline::Rectangle, 0.015),
        (Outline::L, 0.005),
    ] {
        {
            let s = cloud(outline, 10_000, share, 7);
            let w = s.synthetic.mean_half_thickness;
            let rec = reconstruct(&s.synthetic.points, &ReconstructParams::default()).unwrap();
            let got = &rec.curve.corners;
            let ix = PolylineIndex::new(&rec.curve.samples, rec.curve.closed);
            let c = compare_polylines(
                &rec.curve.samples,
                rec.curve.closed,
                &s.synthetic.centre,
                true,
                w,
            );
            let mut line = format!(
                "{outline} {share}: {} corners of {}, Hausdorff {:.2} w",
                got.len(),
                s.corners.len(),
                c.hausdorff / w
            );
            let mut ok = rec.curve.closed && c.hausdorff <= 1.5 * w && got.len() == s.corners.len();
            for t in &s.corners {
                let near = got.iter().find(|g| {
                    dist(&g.position, &t.position) <= 2.0 * w
                        && (g.angle_deg - t.angle_deg).abs() <= 15.0
                });
                let on_curve = ix.distance(&t.position) <= w;
                ok &= near.is_some() && on_curve;
                if near.is_none() || !on_curve {
                    line += &format!("; missed {:?}", t.position);
                }
            }
            if !ok {
                failures.push(line);
            }
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

/// The curve passes through each reported corner at its parameter, and the corner is a knot
/// of multiplicity `degree`: the curve has a true corner there, not a tight bend.
#[test]
fn reported_corners_are_points_and_full_knots_of_the_curve() {
    let s = cloud(Outline::Square, 10_000, 0.005, 3);
    let rec = reconstruct(&s.synthetic.points, &ReconstructParams::default()).unwrap();
    let curve = rec.bspline();
    assert!(!rec.curve.corners.is_empty());
    for c in &rec.curve.corners {
        let p = curve.evaluate(c.parameter);
        assert!(dist(&p, &c.position) < 1e-9, "{p:?} vs {:?}", c.position);
        let multiplicity = curve
            .knots()
            .iter()
            .filter(|&&u| (u - c.parameter).abs() < 1e-12)
            .count();
        assert!(
            multiplicity >= curve.degree(),
            "knot {} has multiplicity {multiplicity}",
            c.parameter
        );
        assert!(rec
            .curve
            .samples
            .iter()
            .any(|q| dist(q, &c.position) < 1e-9));
    }
}

/// `corners.enabled = false` gives one smooth curve with no corners; an angle above every
/// turn of the outline finds none either; an angle out of range is refused by name.
#[test]
fn corner_flags_turn_the_step_off_and_set_its_angle() {
    let s = cloud(Outline::Square, 3000, 0.005, 7);
    let off =
        ReconstructParams::default().with_corners(CornerParams::default().with_enabled(false));
    let rec = reconstruct(&s.synthetic.points, &off).unwrap();
    assert!(rec.curve.corners.is_empty());
    assert!(
        rec.bspline().is_closed(),
        "a smooth closed curve is periodic"
    );
    let steep = ReconstructParams::default()
        .with_corners(CornerParams::default().with_min_angle_deg(120.0));
    let rec = reconstruct(&s.synthetic.points, &steep).unwrap();
    assert!(rec.curve.corners.is_empty(), "{:?}", rec.curve.corners);
    for bad in [0.0, 180.0, -5.0, f64::NAN] {
        let p = ReconstructParams::default()
            .with_corners(CornerParams::default().with_min_angle_deg(bad));
        let e = reconstruct(&s.synthetic.points, &p)
            .unwrap_err()
            .to_string();
        assert!(e.contains("corner-angle"), "{e}");
    }
}

/// Fillets and smooth curves are not corners: a rounded rectangle (fillets of radius 1, well
/// above the noise) and every smooth generated family, both thickness profiles, 1,000 and
/// 10,000 points.
#[test]
fn fillets_and_smooth_curves_have_no_corners() {
    let mut found = Vec::new();
    for share in [0.005, 0.015] {
        for n in [1000, 10_000] {
            let s = cloud(Outline::RoundedRectangle, n, share, 7);
            let rec = reconstruct(&s.synthetic.points, &ReconstructParams::default()).unwrap();
            if !rec.curve.corners.is_empty() {
                found.push(format!(
                    "rounded rectangle {n} {share}: {:?}",
                    rec.curve.corners
                ));
            }
        }
    }
    for shape in Shape2::ALL {
        for t in [Thickness::Constant, Thickness::Varying { ratio: 3.0 }] {
            for n in [1000, 10_000] {
                let syn = curve2(
                    shape,
                    &GenerateParams::default()
                        .with_points(n)
                        .with_seed(7)
                        .with_thickness(t),
                )
                .unwrap();
                let rec = reconstruct(&syn.points, &ReconstructParams::default()).unwrap();
                if !rec.curve.corners.is_empty() {
                    found.push(format!("{} {n} {t:?}: {:?}", syn.name, rec.curve.corners));
                }
            }
        }
    }
    assert!(found.is_empty(), "{}", found.join("\n"));
}

/// The corners move with the cloud: translating, rotating and scaling the cloud moves,
/// turns and scales the corners the same way (same count, same angles).
#[test]
fn corners_follow_the_cloud_under_similarity() {
    let s = cloud(Outline::Rectangle, 5000, 0.005, 5);
    let base = reconstruct(&s.synthetic.points, &ReconstructParams::default()).unwrap();
    let (c, sn) = (0.6f64, 0.8f64);
    let moved: Vec<[f64; 2]> = s
        .synthetic
        .points
        .iter()
        .map(|p| {
            [
                3.0 * (c * p[0] - sn * p[1]) + 100.0,
                3.0 * (sn * p[0] + c * p[1]) - 50.0,
            ]
        })
        .collect();
    let rec = reconstruct(&moved, &ReconstructParams::default()).unwrap();
    assert_eq!(rec.curve.corners.len(), base.curve.corners.len());
    for b in &base.curve.corners {
        let want = [
            3.0 * (c * b.position[0] - sn * b.position[1]) + 100.0,
            3.0 * (sn * b.position[0] + c * b.position[1]) - 50.0,
        ];
        let m = rec
            .curve
            .corners
            .iter()
            .map(|g| (dist(&g.position, &want), g.angle_deg))
            .fold((f64::INFINITY, 0.0), |a, b| if b.0 < a.0 { b } else { a });
        assert!(
            m.0 < 0.05 * 3.0,
            "corner {:?} moved to {:?} (off by {})",
            b.position,
            want,
            m.0
        );
        assert!((m.1 - b.angle_deg).abs() < 3.0);
    }
}
