use super::spine::{Jet, Spine, CENTRE_INTERVALS};
use super::*;
use crate::metrics::PolylineIndex;
use crate::point::{dist, sub};

const SEED: u64 = 0x5EED;

fn varying() -> Thickness {
    Thickness::Varying { ratio: 3.0 }
}

/// The foot of `p` on the analytic curve: the closest centre segment, then a ternary search of
/// |C(θ) − p| over the parameter span of the neighbouring segments. Returns (θ, distance).
fn foot<const D: usize>(spine: &Spine<D>, index: &PolylineIndex<D>, p: &Point<D>) -> (Real, Real) {
    let c = index.closest(p).unwrap();
    let n = CENTRE_INTERVALS as Real;
    let (mut lo_s, mut hi_s) = ((c.segment as Real - 1.0) / n, (c.segment as Real + 2.0) / n);
    if !spine.closed() {
        lo_s = lo_s.max(0.0);
        hi_s = hi_s.min(1.0);
    }
    let (a, b) = spine.range();
    let theta = |s: Real| {
        // Closed shapes are periodic in θ: unwrap σ outside [0, 1].
        let k = s.floor();
        spine.theta_at_sigma(s - k) + k * (b - a)
    };
    let (mut lo, mut hi) = (theta(lo_s), theta(hi_s));
    let d = |t: Real| dist(&spine.jet(t).p, p);
    for _ in 0..100 {
        let m1 = lo + (hi - lo) / 3.0;
        let m2 = hi - (hi - lo) / 3.0;
        if d(m1) < d(m2) {
            hi = m2;
        } else {
            lo = m1;
        }
    }
    let t = 0.5 * (lo + hi);
    (t, d(t))
}

fn all_curve2(thickness: Thickness, points: usize) -> Vec<(Shape2, Synthetic<2>)> {
    Shape2::ALL
        .into_iter()
        .map(|s| {
            let p = GenerateParams::new()
                .with_points(points)
                .with_seed(SEED)
                .with_thickness(thickness);
            (s, curve2(s, &p).unwrap())
        })
        .collect()
}

fn all_tube3(thickness: Thickness, points: usize) -> Vec<(Shape3, Synthetic<3>)> {
    Shape3::ALL
        .into_iter()
        .map(|s| {
            let p = GenerateParams::new()
                .with_points(points)
                .with_seed(SEED)
                .with_thickness(thickness);
            (s, tube3(s, &p).unwrap())
        })
        .collect()
}

// ---------------------------------------------------------------- parameters

#[test]
fn zero_points_is_an_error_naming_points() {
    let p = GenerateParams::new().with_points(0);
    for e in [
        curve2(Shape2::Sine, &p).unwrap_err(),
        tube3(Shape3::Helix, &p).unwrap_err(),
        pipe_surface(Shape3::Helix, 0, 0.5, 0.0, false, 1).unwrap_err(),
    ] {
        assert!(
            matches!(e, Error::InvalidParameter { name: "points", .. }),
            "{e}"
        );
    }
}

#[test]
fn one_point_is_fine() {
    let s = curve2(Shape2::Arc, &GenerateParams::new().with_points(1)).unwrap();
    assert_eq!(s.points.len(), 1);
}

#[test]
fn bad_ratio_half_thickness_and_scale_are_rejected() {
    let cases = [
        (
            GenerateParams::new().with_thickness(Thickness::Varying { ratio: 0.5 }),
            "ratio",
        ),
        (
            GenerateParams::new().with_thickness(Thickness::Varying { ratio: Real::NAN }),
            "ratio",
        ),
        (
            GenerateParams::new().with_half_thickness(-0.1),
            "half_thickness",
        ),
        (
            GenerateParams::new().with_half_thickness(0.0),
            "half_thickness",
        ),
        (GenerateParams::new().with_scale(0.0), "scale"),
        (GenerateParams::new().with_scale(Real::INFINITY), "scale"),
    ];
    for (p, want) in cases {
        let e = curve2(Shape2::Ellipse, &p).unwrap_err();
        assert!(
            matches!(e, Error::InvalidParameter { name, .. } if name == want),
            "{e}"
        );
    }
}

#[test]
fn a_ratio_of_one_is_constant_thickness() {
    let a = GenerateParams::new().with_thickness(Thickness::Varying { ratio: 1.0 });
    let b = GenerateParams::new();
    assert_eq!(
        curve2(Shape2::Sine, &a).unwrap(),
        curve2(Shape2::Sine, &b).unwrap()
    );
}

#[test]
fn too_thick_bands_are_refused() {
    // Folding (r·κ ≥ 0.5 at the sine's crests) and arms too close (spiral, helix turns).
    let e = curve2(
        Shape2::Sine,
        &GenerateParams::new().with_half_thickness(0.4),
    )
    .unwrap_err();
    assert!(
        matches!(
            e,
            Error::InvalidParameter {
                name: "half_thickness",
                ..
            }
        ),
        "{e}"
    );
    let e = curve2(
        Shape2::Spiral,
        &GenerateParams::new().with_half_thickness(0.4),
    )
    .unwrap_err();
    assert!(e.to_string().contains("too close"), "{e}");
    let e = tube3(
        Shape3::Helix,
        &GenerateParams::new().with_half_thickness(0.8),
    )
    .unwrap_err();
    assert!(e.to_string().contains("too close"), "{e}");
    let e = pipe_surface(Shape3::Trefoil, 10, 0.5, 0.0, false, 1).unwrap_err();
    assert!(
        matches!(e, Error::InvalidParameter { name: "radius", .. }),
        "{e}"
    );
}

#[test]
fn pipe_perturbation_out_of_range_is_rejected() {
    for p in [-0.01, 0.25, Real::NAN] {
        let e = pipe_surface(Shape3::Helix, 10, 0.5, p, false, 1).unwrap_err();
        assert!(
            matches!(
                e,
                Error::InvalidParameter {
                    name: "perturbation",
                    ..
                }
            ),
            "{e}"
        );
    }
    let e = pipe_surface(Shape3::Helix, 10, 0.0, 0.0, false, 1).unwrap_err();
    assert!(
        matches!(e, Error::InvalidParameter { name: "radius", .. }),
        "{e}"
    );
}

#[test]
fn shape_names_round_trip_and_unknown_lists_them() {
    for s in Shape2::ALL {
        assert_eq!(s.name().parse::<Shape2>().unwrap(), s);
        assert_eq!(s.to_string(), s.name());
    }
    for s in Shape3::ALL {
        assert_eq!(s.name().parse::<Shape3>().unwrap(), s);
    }
    assert_eq!("Helix".parse::<Shape3>().unwrap(), Shape3::Helix);
    let e = "circle".parse::<Shape2>().unwrap_err().to_string();
    assert!(e.contains("sine, spiral, arc, ellipse"), "{e}");
    let e = "knot".parse::<Shape3>().unwrap_err().to_string();
    assert!(e.contains("helix, trefoil, spiral3"), "{e}");
}

// ---------------------------------------------------------------- determinism, counts, flags

#[test]
fn same_params_give_identical_output_and_seeds_differ() {
    let p = GenerateParams::new()
        .with_points(700)
        .with_seed(11)
        .with_thickness(varying());
    assert_eq!(
        curve2(Shape2::Spiral, &p).unwrap(),
        curve2(Shape2::Spiral, &p).unwrap()
    );
    assert_eq!(
        tube3(Shape3::Spiral3, &p).unwrap(),
        tube3(Shape3::Spiral3, &p).unwrap()
    );
    let q = p.clone().with_seed(12);
    assert_ne!(
        curve2(Shape2::Spiral, &p).unwrap().points,
        curve2(Shape2::Spiral, &q).unwrap().points
    );
    assert_ne!(
        tube3(Shape3::Spiral3, &p).unwrap().points,
        tube3(Shape3::Spiral3, &q).unwrap().points
    );
    let a = pipe_surface(Shape3::Trefoil, 500, 0.3, 0.02, true, 5).unwrap();
    assert_eq!(
        a,
        pipe_surface(Shape3::Trefoil, 500, 0.3, 0.02, true, 5).unwrap()
    );
    assert_ne!(
        a.points,
        pipe_surface(Shape3::Trefoil, 500, 0.3, 0.02, true, 6)
            .unwrap()
            .points
    );
}

#[test]
fn output_is_pinned_for_a_fixed_seed() {
    // Guards the "same seed, same bytes forever" contract (docs/METHOD.md §3.3): any change to the
    // sampling order or arithmetic shows up here. Update only on purpose. (The trigonometric
    // functions come from the platform libm, so another platform may differ in the last bit.)
    let s = curve2(
        Shape2::Arc,
        &GenerateParams::new().with_points(3).with_seed(1),
    )
    .unwrap();
    let bits: Vec<[u64; 2]> = s.points.iter().map(|p| p.map(Real::to_bits)).collect();
    assert_eq!(
        bits,
        [
            [13839616641279198316, 4613616522946670236],
            [13840327565234406243, 13828323091170178901],
            [13839800166243959732, 4614267673220409086],
        ]
    );
    for p in &s.points {
        assert!((norm(p) - 5.0).abs() <= 0.3 + 1e-12);
    }
}

#[test]
fn point_counts_are_exact_and_flags_right() {
    for (s, g) in all_curve2(Thickness::Constant, 1234) {
        assert_eq!(g.points.len(), 1234);
        assert_eq!(g.closed, s == Shape2::Ellipse, "{s}");
        assert_eq!(g.name, s.name());
        assert!(g.normals.is_none());
    }
    for (s, g) in all_tube3(Thickness::Constant, 777) {
        assert_eq!(g.points.len(), 777);
        assert_eq!(g.closed, s == Shape3::Trefoil, "{s}");
    }
}

#[test]
fn centre_is_dense_and_arc_length_even() {
    for (s, g) in all_curve2(Thickness::Constant, 1) {
        check_centre(&g.centre, g.closed, s.name());
    }
    for (s, g) in all_tube3(Thickness::Constant, 1) {
        check_centre(&g.centre, g.closed, s.name());
    }
}

fn check_centre<const D: usize>(c: &[Point<D>], closed: bool, name: &str) {
    assert!(c.len() >= 4000, "{name}");
    let n = c.len();
    let segs = if closed { n } else { n - 1 };
    let lens: Vec<Real> = (0..segs).map(|i| dist(&c[i], &c[(i + 1) % n])).collect();
    let lo = lens.iter().cloned().fold(Real::INFINITY, Real::min);
    let hi = lens.iter().cloned().fold(0.0, Real::max);
    assert!(hi / lo < 1.001, "{name}: chord lengths {lo} .. {hi}");
}

#[test]
fn scale_scales_everything() {
    let p = GenerateParams::new().with_points(50).with_seed(2);
    let a = curve2(Shape2::Ellipse, &p).unwrap();
    let b = curve2(Shape2::Ellipse, &p.clone().with_scale(2.0)).unwrap();
    assert!((b.mean_half_thickness - 2.0 * a.mean_half_thickness).abs() < 1e-12);
    assert!((b.centre[0][0] - 2.0 * a.centre[0][0]).abs() < 1e-9);
}

// ---------------------------------------------------------------- geometry

#[test]
fn bands_never_overlap_at_the_defaults() {
    // Independent of the generator's own check: discrete curvature from the circumradius of
    // consecutive centre vertices, and a brute-force scan of far-apart centre pairs.
    for thickness in [Thickness::Constant, varying()] {
        for (s, g) in all_curve2(thickness, 1) {
            let prof = profile_of(&g, thickness);
            check_clearance(&g.centre, g.closed, &prof, s.name());
        }
        for (s, g) in all_tube3(thickness, 1) {
            let prof = profile_of(&g, thickness);
            check_clearance(&g.centre, g.closed, &prof, s.name());
        }
    }
}

fn profile_of<const D: usize>(g: &Synthetic<D>, t: Thickness) -> Profile {
    let ratio = match t {
        Thickness::Constant => 1.0,
        Thickness::Varying { ratio } => ratio,
    };
    Profile::with_mean(g.mean_half_thickness, ratio)
}

fn check_clearance<const D: usize>(c: &[Point<D>], closed: bool, prof: &Profile, name: &str) {
    let n = c.len();
    let intervals = if closed { n } else { n - 1 } as Real;
    let r = |i: usize| prof.at(i as Real / intervals);
    for i in 1..n - 1 {
        let (a, b, d) = (c[i - 1], c[i], c[i + 1]);
        let (ab, bd, ad) = (dist(&a, &b), dist(&b, &d), dist(&a, &d));
        // Circumradius R = abc / 4·area; κ = 1/R.
        let s = 0.5 * (ab + bd + ad);
        let area = (s * (s - ab) * (s - bd) * (s - ad)).max(0.0).sqrt();
        let kappa = 4.0 * area / (ab * bd * ad);
        assert!(
            r(i) * kappa < 0.5,
            "{name}: r·κ = {} at vertex {i}",
            r(i) * kappa
        );
    }
    let step = 4;
    let len = intervals * dist(&c[0], &c[1]);
    for i in (0..n).step_by(step) {
        for j in (i + step..n).step_by(step) {
            let mut arc = (j - i) as Real / intervals * len;
            if closed {
                arc = arc.min(len - arc);
            }
            let d = dist(&c[i], &c[j]);
            if arc > 2.0 * d {
                assert!(
                    d > 3.0 * (r(i) + r(j)),
                    "{name}: vertices {i}, {j} only {d} apart"
                );
            }
        }
    }
}

#[test]
fn spiral_arm_gap_exceeds_three_times_the_thickness() {
    // Along a ray from the spiral's centre the arms are 2π·0.32 ≈ 2.01 apart radially.
    let g = curve2(
        Shape2::Spiral,
        &GenerateParams::new().with_thickness(varying()),
    )
    .unwrap();
    let gap = std::f64::consts::TAU * 0.32;
    assert!(
        gap > 3.0 * 2.0 * g.max_half_thickness,
        "{gap} vs {}",
        g.max_half_thickness
    );
    let ends = dist(&g.centre[0], &[0.0, 0.0]);
    assert!((ends - 1.5).abs() < 1e-9, "starts away from the centre");
}

#[test]
fn every_point_lies_within_the_band() {
    for thickness in [Thickness::Constant, varying()] {
        for (s, g) in all_curve2(thickness, 3000) {
            let spine = s.spine(1.0);
            let index = PolylineIndex::new(&g.centre, g.closed);
            for p in &g.points {
                let (_, d) = foot(&spine, &index, p);
                assert!(d <= g.max_half_thickness + 1e-9, "{s}: {d}");
            }
        }
        for (s, g) in all_tube3(thickness, 3000) {
            let spine = s.spine(1.0);
            let index = PolylineIndex::new(&g.centre, g.closed);
            for p in &g.points {
                let (_, d) = foot(&spine, &index, p);
                assert!(d <= g.max_half_thickness + 1e-9, "{s}: {d}");
            }
        }
    }
}

#[test]
fn varying_thickness_is_thin_at_the_ends_and_thick_in_the_middle() {
    let p = GenerateParams::new()
        .with_points(20_000)
        .with_seed(SEED)
        .with_thickness(varying());
    let g = curve2(Shape2::Arc, &p).unwrap();
    assert!((g.mean_half_thickness - 0.3).abs() < 1e-12);
    assert!((g.max_half_thickness - 0.45).abs() < 1e-12);
    let spine = Shape2::Arc.spine(1.0);
    let index = PolylineIndex::new(&g.centre, false);
    let (mut end_max, mut mid_max): (Real, Real) = (0.0, 0.0);
    for q in &g.points {
        let (t, d) = foot(&spine, &index, q);
        let s = spine.sigma_at(t);
        if s < 0.05 {
            end_max = end_max.max(d);
        } else if (0.45..0.55).contains(&s) {
            mid_max = mid_max.max(d);
        }
    }
    // r_min = 0.15, r(0.05) ≈ 0.157; r_max = 0.45.
    assert!((0.14..=0.158).contains(&end_max), "{end_max}");
    assert!((0.43..=0.45 + 1e-9).contains(&mid_max), "{mid_max}");
}

#[test]
fn mean_half_thickness_is_the_arc_length_mean() {
    for thickness in [Thickness::Constant, varying()] {
        for (s, g) in all_curve2(thickness, 1) {
            check_mean(&g, thickness, s.name());
        }
        for (s, g) in all_tube3(thickness, 1) {
            check_mean(&g, thickness, s.name());
        }
    }
}

fn check_mean<const D: usize>(g: &Synthetic<D>, t: Thickness, name: &str) {
    // Trapezoid rule of r over the centre polyline, r evaluated from the profile at each
    // vertex's arc-length fraction.
    let prof = profile_of(g, t);
    let c = &g.centre;
    let n = c.len();
    let segs = if g.closed { n } else { n - 1 };
    let (mut num, mut den) = (0.0, 0.0);
    for i in 0..segs {
        let l = dist(&c[i], &c[(i + 1) % n]);
        let (s0, s1) = (i as Real / segs as Real, (i + 1) as Real / segs as Real);
        num += 0.5 * (prof.at(s0) + prof.at(s1)) * l;
        den += l;
    }
    let want = g.mean_half_thickness;
    assert!(
        (num / den - want).abs() < 1e-6 * want,
        "{name}: {} vs {want}",
        num / den
    );
    let defaults = [
        Shape2::ALL
            .map(|s| (s.name(), s.default_half_thickness()))
            .to_vec(),
        Shape3::ALL
            .map(|s| (s.name(), s.default_half_thickness()))
            .to_vec(),
    ]
    .concat();
    let d = defaults.iter().find(|(n, _)| *n == name).unwrap().1;
    assert_eq!(want, d);
}

#[test]
fn band_is_uniform_by_area_across_a_thick_arc() {
    // Arc radius 5, r = 1: the inner half band holds (1 − κr/2)/2 = 0.45 of the area.
    let p = GenerateParams::new()
        .with_points(40_000)
        .with_seed(SEED)
        .with_half_thickness(1.0);
    let g = curve2(Shape2::Arc, &p).unwrap();
    let inner = g.points.iter().filter(|q| norm(q) < 5.0).count() as Real / 40_000.0;
    assert!((inner - 0.45).abs() < 0.01, "{inner}");
    // Along the arc: the first half of the angle range holds half the points.
    let first = g
        .points
        .iter()
        .filter(|q| {
            let a = q[1].atan2(q[0]);
            let a = if a < -std::f64::consts::FRAC_PI_2 {
                a + std::f64::consts::TAU
            } else {
                a
            };
            a < std::f64::consts::FRAC_PI_2
        })
        .count() as Real
        / 40_000.0;
    assert!((first - 0.5).abs() < 0.01, "{first}");
}

#[test]
fn band_is_uniform_along_a_sine_by_arc_length() {
    // Constant width: the share of points by x follows the arc length, not x.
    let p = GenerateParams::new().with_points(40_000).with_seed(SEED);
    let g = curve2(Shape2::Sine, &p).unwrap();
    let spine = Shape2::Sine.spine(1.0);
    // The first eighth of a period (x ∈ [−5, −4.375]) is steep; its arc-length share:
    let want = spine.sigma_at(-4.375);
    let got = g.points.iter().filter(|q| q[0] < -4.375).count() as Real / 40_000.0;
    // Points near the boundary x = −4.375 are offset along the normal, which straddles it
    // symmetrically to first order; allow for that and the sampling error.
    assert!((got - want).abs() < 0.006, "{got} vs {want}");
}

#[test]
fn tube_is_uniform_by_volume() {
    // Helix κ = R/(R² + c²) ≈ 0.319, r = 0.6: the concave half of the cross-section holds
    // 1/2 − 2κr/(3π) ≈ 0.459; half the volume lies within r/√2 of the spine.
    let p = GenerateParams::new()
        .with_points(20_000)
        .with_seed(SEED)
        .with_half_thickness(0.6);
    let g = tube3(Shape3::Helix, &p).unwrap();
    let spine = Shape3::Helix.spine(1.0);
    let index = PolylineIndex::new(&g.centre, false);
    let (mut concave, mut core) = (0usize, 0usize);
    let mut kappa = 0.0;
    for q in &g.points {
        let (t, d) = foot(&spine, &index, q);
        let j: Jet<3> = spine.jet(t);
        let k = j.curvature_vector();
        kappa = norm(&k);
        if dot(&sub(q, &j.p), &k) > 0.0 {
            concave += 1;
        }
        if d < 0.6 / 2f64.sqrt() {
            core += 1;
        }
    }
    let want = 0.5 - 2.0 * kappa * 0.6 / (3.0 * std::f64::consts::PI);
    let got = concave as Real / 20_000.0;
    assert!((got - want).abs() < 0.012, "{got} vs {want}");
    let core = core as Real / 20_000.0;
    assert!((core - 0.5).abs() < 0.012, "{core}");
}

#[test]
fn points_are_shuffled_not_ordered_along_the_curve() {
    // Consecutive points of the output are not neighbours along the curve.
    let g = curve2(Shape2::Ellipse, &GenerateParams::new().with_points(2000)).unwrap();
    let mean_step: Real = g
        .points
        .windows(2)
        .map(|w| dist(&w[0], &w[1]))
        .sum::<Real>()
        / 1999.0;
    assert!(mean_step > 2.0, "{mean_step}");
}

// ---------------------------------------------------------------- pipe surfaces

#[test]
fn pipe_points_lie_on_the_surface_with_outward_normals() {
    for shape in Shape3::ALL {
        let g = pipe_surface(shape, 2000, 0.3, 0.0, false, 9).unwrap();
        assert_eq!(g.closed, shape.closed());
        assert_eq!(g.max_half_thickness, 0.3);
        let spine = shape.spine(1.0);
        let index = PolylineIndex::new(&g.centre, g.closed);
        for (p, n) in g.points.iter().zip(g.normals.as_ref().unwrap()) {
            let (t, d) = foot(&spine, &index, p);
            assert!((d - 0.3).abs() < 1e-9, "{shape}: {d}");
            assert!((norm(n) - 1.0).abs() < 1e-12);
            let u = scale(&sub(p, &spine.jet(t).p), 1.0 / d);
            assert!(dot(&u, n) > 1.0 - 1e-9, "{shape}: normal not outward");
        }
    }
}

#[test]
fn pipe_perturbation_and_random_signs() {
    let g = pipe_surface(Shape3::Helix, 4000, 0.5, 0.02, true, 3).unwrap();
    assert_eq!(g.name, "pipe-helix");
    assert!((g.max_half_thickness - 0.54).abs() < 1e-12);
    let spine = Shape3::Helix.spine(1.0);
    let index = PolylineIndex::new(&g.centre, false);
    let mut flipped = 0;
    let mut off = 0.0;
    for (p, n) in g.points.iter().zip(g.normals.as_ref().unwrap()) {
        let (t, d) = foot(&spine, &index, p);
        assert!(d <= g.max_half_thickness + 1e-9 && d >= 0.5 * (1.0 - 0.08) - 1e-9);
        off += (d - 0.5) * (d - 0.5);
        let u = scale(&sub(p, &spine.jet(t).p), 1.0 / d);
        let c = dot(&u, n);
        assert!(c.abs() > 0.99, "normal tilted too far: {c}");
        if c < 0.0 {
            flipped += 1;
        }
    }
    let rms = (off / 4000.0).sqrt();
    assert!((rms - 0.01).abs() < 0.001, "{rms}");
    assert!((1800..2200).contains(&flipped), "{flipped}");
}
