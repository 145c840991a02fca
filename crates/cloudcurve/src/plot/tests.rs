use super::*;
use crate::rng::Rng;
use std::f64::consts::TAU;

fn circle(n: usize, r: f64) -> Vec<[f64; 2]> {
    (0..=n)
        .map(|i| {
            let t = i as f64 / n as f64 * TAU;
            [r * t.cos(), r * t.sin()]
        })
        .collect()
}

/// A thick Archimedean spiral (the shape of Lee 2000, Fig. 13) and its centre curve.
fn spiral(n: usize, seed: u64) -> (Vec<[f64; 2]>, Vec<[f64; 2]>) {
    let mut rng = Rng::new(seed);
    let centre = |t: f64| [t * (3.0 * t).cos(), t * (3.0 * t).sin()];
    let cloud = (0..n)
        .map(|_| {
            let t = rng.range(0.3, 4.0);
            let c = centre(t);
            [c[0] + 0.12 * rng.normal(), c[1] + 0.12 * rng.normal()]
        })
        .collect();
    let truth = (0..=400)
        .map(|i| centre(0.3 + 3.7 * i as f64 / 400.0))
        .collect();
    (cloud, truth)
}

/// A thick helix (the shape of Lee 2000, Fig. 15) and its centre curve.
fn helix(n: usize, seed: u64) -> (Vec<[f64; 3]>, Vec<[f64; 3]>) {
    let mut rng = Rng::new(seed);
    let centre = |t: f64| [(TAU * t).cos(), (TAU * t).sin(), 0.5 * t];
    let cloud = (0..n)
        .map(|_| {
            let c = centre(rng.range(0.0, 3.0));
            std::array::from_fn(|k| c[k] + 0.08 * rng.normal())
        })
        .collect();
    let truth = (0..=300).map(|i| centre(3.0 * i as f64 / 300.0)).collect();
    (cloud, truth)
}

/// Every `k`-th point of `pts`, standing in for the thin and ordered layers.
fn every<const D: usize>(pts: &[[f64; D]], k: usize) -> Vec<[f64; D]> {
    pts.iter().step_by(k).copied().collect()
}

/// A stand-in for the stages of Figs. 13–16: the thin cloud is the input pulled towards the
/// centre curve, the ordered points are every 12th thin point sorted along the curve, and the
/// "fit" is the centre curve pushed outwards a little.
fn stages<const D: usize>(cloud: &[[f64; D]], truth: &[[f64; D]]) -> [Vec<[f64; D]>; 3] {
    let nearest = |p: &[f64; D]| {
        (0..truth.len())
            .min_by(|&a, &b| {
                crate::point::dist2(p, &truth[a]).total_cmp(&crate::point::dist2(p, &truth[b]))
            })
            .unwrap()
    };
    let mut thin = Vec::new();
    let mut keyed = Vec::new();
    for (i, p) in cloud.iter().enumerate() {
        let j = nearest(p);
        let q = crate::point::lerp(&truth[j], p, 0.2);
        thin.push(q);
        if i % 12 == 0 {
            keyed.push((j, q));
        }
    }
    keyed.sort_by_key(|k| k.0);
    let ordered = keyed.into_iter().map(|k| k.1).collect();
    let fit = truth.iter().map(|p| crate::point::scale(p, 1.01)).collect();
    [thin, ordered, fit]
}

/// A figure of every layer, with the [`stages`] of `cloud` and `truth` and every `k`-th fit
/// point as the control polygon, rendered and [kept](keep) as `name`.
fn all_layers_svg<const D: usize>(
    title: &str,
    subtitle: &str,
    cloud: &[[f64; D]],
    truth: &[[f64; D]],
    k: usize,
    name: &str,
) -> String {
    let [thin, ordered, fit] = stages(cloud, truth);
    let control = every(&fit, k);
    let svg = render_svg(
        &Figure::new(title)
            .with_subtitle(subtitle)
            .with_input(cloud)
            .with_thin(&thin)
            .with_ordered(&ordered)
            .with_curve(&fit)
            .with_control_polygon(&control)
            .with_truth(truth),
    );
    keep(name, &svg);
    svg
}

/// A figure of an input, a thin cloud and a curve, rendered.
fn input_thin_curve_svg<const D: usize>(
    title: &str,
    input: &[[f64; D]],
    thin: &[[f64; D]],
    curve: &[[f64; D]],
) -> String {
    render_svg(
        &Figure::new(title)
            .with_input(input)
            .with_thin(thin)
            .with_curve(curve),
    )
}

fn count_of(svg: &str, needle: &str) -> usize {
    svg.matches(needle).count()
}

/// Bounding box in pixels of the first `path` with `class="{class}"`.
fn path_box(svg: &str, class: &str) -> (f64, f64, f64, f64) {
    let tag_start = svg
        .find(&format!("class=\"{class}\""))
        .and_then(|i| svg[..i].rfind("<path"))
        .expect("path present");
    let tag = &svg[tag_start..tag_start + svg[tag_start..].find("/>").unwrap()];
    let d = &tag[tag.find(" d=\"").unwrap() + 4..];
    let d = &d[..d.find('"').unwrap()];
    let nums: Vec<f64> = d
        .split(|c: char| c.is_ascii_alphabetic() || c == ' ')
        .filter(|s| !s.is_empty())
        .map(|s| s.parse().unwrap())
        .collect();
    let (mut x0, mut x1, mut y0, mut y1) = (f64::MAX, f64::MIN, f64::MAX, f64::MIN);
    for xy in nums.chunks_exact(2) {
        x0 = x0.min(xy[0]);
        x1 = x1.max(xy[0]);
        y0 = y0.min(xy[1]);
        y1 = y1.max(xy[1]);
    }
    (x0, x1, y0, y1)
}

/// Writes `svg` to `$CLOUDCURVE_PLOT_DIR/name.svg` when that variable is set, for looking
/// at the figures by eye.
fn keep(name: &str, svg: &str) {
    if let Some(dir) = std::env::var_os("CLOUDCURVE_PLOT_DIR") {
        let dir = std::path::PathBuf::from(dir);
        std::fs::create_dir_all(&dir).unwrap();
        std::fs::write(dir.join(format!("{name}.svg")), svg).unwrap();
    }
}

#[test]
fn empty_figure_is_a_valid_svg_with_its_title() {
    let svg = render_svg(&Figure::<2>::new("nothing here"));
    keep("empty", &svg);
    assert!(svg.starts_with("<svg"));
    assert!(svg.trim_end().ends_with("</svg>"));
    assert!(svg.contains("nothing here"));
    assert!(svg.contains("no finite points to draw"));
    assert_eq!(count_of(&svg, "class=\"legend\""), 0);
}

#[test]
fn single_point_is_drawn() {
    let p = [[3.0, -2.0]];
    let svg = render_svg(&Figure::new("one").with_input(&p).with_curve(&p));
    keep("single", &svg);
    assert!(svg.contains("input 1"));
    assert_eq!(count_of(&svg, "class=\"curve\""), 1);
    assert!(!svg.contains("NaN") && !svg.contains("inf"));
}

#[test]
fn vertical_line_gets_a_finite_scale() {
    let line: Vec<[f64; 2]> = (0..50).map(|i| [1.0, i as f64 * 0.1]).collect();
    let svg = render_svg(&Figure::new("vertical").with_thin(&line).with_curve(&line));
    keep("vertical", &svg);
    assert!(!svg.contains("NaN") && !svg.contains("inf"));
    let (x0, x1, y0, y1) = path_box(&svg, "curve");
    assert!(x1 - x0 < 0.01, "a vertical line stays vertical");
    assert!(y1 - y0 > 200.0, "and fills the panel height");
}

#[test]
fn non_finite_points_are_skipped_and_reported() {
    let pts = [
        [0.0, 0.0],
        [f64::NAN, 1.0],
        [1.0, f64::INFINITY],
        [1.0, 1.0],
        [2.0, 0.0],
    ];
    let svg = render_svg(&Figure::new("holes").with_input(&pts).with_curve(&pts));
    assert!(svg.contains("input 5 (2 non-finite skipped)"));
    assert!(!svg.contains("NaN") && !svg.contains("inf"));
    // The curve is broken at the gap: two subpaths.
    let start = svg.find("class=\"curve\"").unwrap();
    let tag = &svg[start..start + svg[start..].find("/>").unwrap()];
    assert_eq!(tag.matches('M').count(), 2);
}

#[test]
fn only_non_finite_points_give_the_empty_figure() {
    let pts = [[f64::NAN, 0.0]];
    let svg = render_svg(&Figure::new("all bad").with_input(&pts));
    assert!(svg.contains("no finite points to draw"));
    assert!(svg.contains("input 1 (1 non-finite skipped)"));
}

#[test]
fn legend_lists_present_layers_with_counts() {
    let (cloud, truth) = spiral(1000, 7);
    let subtitle = "1000 points · H₀=0.31 · 2 passes · 51 control points";
    let svg = all_layers_svg("spiral", subtitle, &cloud, &truth, 8, "spiral_2d");
    assert!(svg.starts_with("<svg"));
    assert!(svg.trim_end().ends_with("</svg>"));
    assert!(svg.contains("H₀=0.31"));
    for entry in [
        "input 1000",
        "thin 1000",
        "ordered 84",
        "B-spline (51 control points)",
        "control polygon 51",
        "true centre curve",
    ] {
        assert!(svg.contains(entry), "legend entry {entry:?}");
    }
    for class in [
        "curve",
        "truth",
        "control-polygon",
        "ordered-line",
        "input",
        "thin",
    ] {
        assert_eq!(count_of(&svg, &format!("class=\"{class}\"")), 1, "{class}");
    }
    assert_eq!(count_of(&svg, "class=\"first-ordered\""), 1);
    assert_eq!(count_of(&svg, "class=\"scale-bar\""), 1);
}

#[test]
fn absent_layers_are_not_in_the_legend() {
    let c = circle(100, 1.0);
    let svg = render_svg(&Figure::new("curve only").with_curve(&c).with_closed(true));
    assert!(svg.contains("closed B-spline"));
    for absent in [
        "input ",
        "thin ",
        "ordered ",
        "control polygon",
        "true centre",
    ] {
        assert!(!svg.contains(absent), "{absent:?}");
    }
    assert_eq!(count_of(&svg, "<path class=\"curve\""), 1);
}

#[test]
fn closed_curve_and_control_polygon_are_closed() {
    let mut rng = Rng::new(4);
    let cloud: Vec<[f64; 2]> = (0..1500)
        .map(|_| {
            let t = rng.range(0.0, TAU);
            let r = 2.0 + 0.15 * rng.normal();
            [r * t.cos(), r * t.sin()]
        })
        .collect();
    let curve = circle(400, 2.0);
    let control: Vec<[f64; 2]> = circle(12, 2.1)[..12].to_vec();
    let ordered: Vec<[f64; 2]> = circle(40, 2.0)[..40].to_vec();
    let svg = render_svg(
        &Figure::new("closed")
            .with_subtitle("1500 points · closed quadratic B-spline")
            .with_input(&cloud)
            .with_ordered(&ordered)
            .with_curve(&curve)
            .with_control_polygon(&control)
            .with_closed(true),
    );
    keep("closed", &svg);
    assert!(svg.contains("closed B-spline (12 control points)"));
    for class in ["curve", "control-polygon", "ordered-line"] {
        let start = svg.find(&format!("class=\"{class}\"")).unwrap();
        let tag = &svg[start..start + svg[start..].find("/>").unwrap()];
        assert!(tag.contains("Z\""), "{class} is closed");
    }
}

#[test]
fn circle_has_equal_pixel_width_and_height() {
    for (name, offset, stretch) in [("wide", 0.0, 4.0), ("tall", 10.0, 0.25)] {
        let c = circle(720, 1.0);
        // A second layer that makes the cloud much wider (or taller) than the circle.
        let other: Vec<[f64; 2]> = c
            .iter()
            .map(|p| [offset + p[0] * stretch, p[1] / stretch])
            .collect();
        let svg = render_svg(&Figure::new(name).with_input(&other).with_curve(&c));
        keep(&format!("circle_{name}"), &svg);
        let (x0, x1, y0, y1) = path_box(&svg, "curve");
        assert!(
            ((x1 - x0) - (y1 - y0)).abs() <= 1.0,
            "{name}: {} × {}",
            x1 - x0,
            y1 - y0
        );
    }
}

#[test]
fn y_axis_points_up() {
    let pts = [[0.0, 0.0], [0.0, 1.0]];
    let svg = render_svg(&Figure::new("up").with_curve(&pts));
    let start = svg.find("class=\"curve\"").unwrap();
    let tag = &svg[start..];
    let d = &tag[tag.find(" d=\"M").unwrap() + 5..];
    let nums: Vec<f64> = d[..d.find('"').unwrap()]
        .split(['L', ' '])
        .map(|s| s.parse().unwrap())
        .collect();
    assert!(
        nums[3] < nums[1],
        "the second point (y = 1) is higher on the page"
    );
}

#[test]
fn rendering_is_deterministic() {
    let (cloud, truth) = spiral(3000, 11);
    let f = Figure::new("twice").with_input(&cloud).with_curve(&truth);
    assert_eq!(render_svg(&f), render_svg(&f.clone()));
    let (cloud3, truth3) = helix(2000, 5);
    let f3 = Figure::new("twice 3D")
        .with_input(&cloud3)
        .with_curve(&truth3);
    assert_eq!(render_svg(&f3), render_svg(&f3));
}

#[test]
fn big_input_is_subsampled_and_says_so() {
    let (cloud, truth) = spiral(1_000_000, 3);
    let thin = every(&cloud, 10);
    let svg = input_thin_curve_svg("a million", &cloud, &thin, &truth);
    keep("million", &svg);
    assert!(svg.contains("input 1,000,000 (every 50th drawn)"));
    assert!(svg.contains("thin 100,000 (every 5th drawn)"));
    let start = svg.find("class=\"input\"").unwrap();
    let tag = &svg[start..start + svg[start..].find("/>").unwrap()];
    assert_eq!(tag.matches('M').count(), 20_000);
    assert!(svg.len() < 3_000_000, "{} bytes", svg.len());
}

#[test]
fn hundred_thousand_points_stay_small() {
    let (cloud, truth) = spiral(100_000, 9);
    let svg = input_thin_curve_svg("1e5", &cloud, &cloud, &truth);
    assert!(svg.len() < 2_000_000, "{} bytes", svg.len());
    let (cloud3, truth3) = helix(100_000, 9);
    let svg3 = input_thin_curve_svg("1e5 3D", &cloud3, &cloud3, &truth3);
    assert!(svg3.len() < 5_000_000, "{} bytes", svg3.len());
}

#[test]
fn three_d_has_three_labelled_views_and_one_legend() {
    let (cloud, truth) = helix(1000, 1);
    let svg = all_layers_svg(
        "helix",
        "1000 points · 2 passes",
        &cloud,
        &truth,
        6,
        "helix_3d",
    );
    for view in ["top (XY)", "front (XZ)", "side (YZ)", "isometric"] {
        assert_eq!(count_of(&svg, view), 1, "{view}");
    }
    assert_eq!(count_of(&svg, "class=\"legend\""), 1);
    assert!(svg.contains("input 1000") && svg.contains("thin 1000"));
    // One curve path in each orthographic view, depth classes in the isometric one.
    assert_eq!(count_of(&svg, "class=\"curve\""), 3);
    assert!(count_of(&svg, "class=\"curve-depth\"") >= 2);
    // Shared scale: the unit circle seen from above is as wide as it is tall.
    let (x0, x1, y0, y1) = path_box(&svg, "curve");
    assert!(((x1 - x0) - (y1 - y0)).abs() <= 1.0);
}

#[test]
fn flat_and_degenerate_3d_clouds_render() {
    let flat: Vec<[f64; 3]> = (0..100)
        .map(|i| [i as f64, (i * i) as f64 * 0.01, 0.0])
        .collect();
    let svg = render_svg(&Figure::new("flat").with_input(&flat).with_curve(&flat));
    keep("flat_3d", &svg);
    assert!(!svg.contains("NaN") && !svg.contains("inf"));
    let one = [[1.0, 2.0, 3.0]];
    let svg = render_svg(&Figure::new("one 3D").with_input(&one).with_ordered(&one));
    assert!(!svg.contains("NaN") && !svg.contains("inf"));
    assert!(svg.contains("side (YZ)"));
}

#[test]
fn other_dimensions_use_the_first_two_axes() {
    let p4: Vec<[f64; 4]> = (0..10).map(|i| [i as f64, 1.0, 7.0, -3.0]).collect();
    let svg = render_svg(&Figure::new("4D").with_curve(&p4));
    assert!(!svg.contains("top (XY)"));
    let (_, _, y0, y1) = path_box(&svg, "curve");
    assert!(y1 - y0 < 0.01, "y is constant");
    let p1: Vec<[f64; 1]> = (0..10).map(|i| [i as f64]).collect();
    let svg = render_svg(&Figure::new("1D").with_input(&p1));
    assert!(svg.contains("input 10"));
}

#[test]
fn huge_coordinates_do_not_overflow() {
    let pts = [[-f64::MAX, 0.0], [f64::MAX, 1.0]];
    let svg = render_svg(&Figure::new("huge").with_input(&pts).with_curve(&pts));
    keep("huge", &svg);
    assert!(!svg.contains("NaN") && !svg.contains("inf"));
}

#[test]
fn text_is_escaped() {
    let svg = render_svg(&Figure::<2>::new("a < b & c").with_subtitle("\"q\""));
    assert!(svg.contains("a &lt; b &amp; c"));
    assert!(!svg.contains("a < b"));
}

#[test]
fn a_network_draws_each_curve_in_its_colour_and_marks_the_nodes() {
    let a: Vec<[f64; 2]> = (0..50).map(|i| [i as f64 * 0.1, 0.0]).collect();
    let b: Vec<[f64; 2]> = (0..50).map(|i| [2.5, i as f64 * 0.1 - 2.5]).collect();
    let ring = circle(60, 1.0);
    let markers = vec![
        Marker {
            position: [0.0, 0.0],
            kind: MarkerKind::End,
        },
        Marker {
            position: [4.9, 0.0],
            kind: MarkerKind::End,
        },
        Marker {
            position: [2.5, 0.0],
            kind: MarkerKind::Crossing,
        },
        Marker {
            position: [2.5, -2.5],
            kind: MarkerKind::Junction,
        },
    ];
    let fig = Figure::new("network")
        .with_curves(vec![
            PlotCurve {
                samples: &a,
                closed: false,
            },
            PlotCurve {
                samples: &b,
                closed: false,
            },
            PlotCurve {
                samples: &ring,
                closed: true,
            },
        ])
        .with_markers(markers);
    let svg = render_svg(&fig);
    keep("network_2d", &svg);
    assert_eq!(svg, render_svg(&fig));
    assert_eq!(count_of(&svg, "class=\"network-curve\""), 3);
    for colour in ["#4e79a7", "#e15759", "#59a14f"] {
        assert!(svg.contains(&format!("stroke=\"{colour}\"")), "{colour}");
    }
    // One path per marker kind in the panel, one more each in the legend.
    for class in ["end-markers", "junction-markers", "crossing-markers"] {
        assert_eq!(count_of(&svg, &format!("class=\"{class}\"")), 2, "{class}");
    }
    for entry in [
        "3 curves, 1 closed, one colour each",
        "2 ends",
        "1 junction",
        "1 crossing",
    ] {
        assert!(svg.contains(entry), "legend entry {entry:?}");
    }
    assert!(!svg.contains("B-spline"));
}

#[test]
fn a_3d_network_is_drawn_in_every_view() {
    let (_, truth) = helix(10, 1);
    let line: Vec<[f64; 3]> = (0..20).map(|i| [0.0, 0.0, i as f64 * 0.1]).collect();
    let fig = Figure::new("network 3d")
        .with_curves(vec![
            PlotCurve {
                samples: &truth,
                closed: false,
            },
            PlotCurve {
                samples: &line,
                closed: false,
            },
        ])
        .with_markers(vec![Marker {
            position: [0.0, 0.0, 1.9],
            kind: MarkerKind::End,
        }]);
    let svg = render_svg(&fig);
    keep("network_3d", &svg);
    // Three orthographic views and the isometric one.
    assert_eq!(count_of(&svg, "class=\"network-curve\""), 8);
    assert_eq!(count_of(&svg, "class=\"end-markers\""), 5);
}
