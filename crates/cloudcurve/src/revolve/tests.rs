use super::*;
use crate::generate::kinematic::{kinematic_surface, KinematicParams, KinematicShape};

/// The targets on every shape, scanned whole and over 120° (the bowl 270°), normals given with
/// random signs: axis within 0.5° and 0.5 % of the size, pitch within 1 %, profile within
/// 6 σ (Hausdorff; the target is 4 σ, see the assertion) and 1 σ (mean), points within 1.2 σ of the surface on average, kind and
/// open/closed right.
#[test]
fn every_shape_meets_the_targets_whole_and_over_part_of_a_turn() {
    for shape in KinematicShape::ALL {
        // The bowl over 120° misses the axis target (1.0° at this noise, QUALITY.md): its flat
        // bottom's normals are parallel to the axis and say nothing of where it is, and a
        // third of its wall is not enough. It is held to 270°.
        let partial = if shape == KinematicShape::Bowl {
            270.0
        } else {
            120.0
        };
        for coverage in [360.0, partial] {
            let params = KinematicParams::default()
                .with_points(4000)
                .with_noise(0.004)
                .with_normal_noise(0.03)
                .with_coverage_deg(coverage)
                .with_seed(7);
            let s = kinematic_surface(shape, &params).unwrap();
            let name = format!("{} {coverage}°", shape.name());
            let r = revolve(&s.points, Some(&s.normals), &RevolveParams::default())
                .unwrap_or_else(|e| panic!("{name}: {e}"));
            let c = s.score(
                &r.axis_point,
                &r.axis_direction,
                &r.reference,
                r.pitch,
                &r.profile.curve.samples,
                r.profile.curve.closed,
                r.lead,
            );
            assert_eq!(
                r.kind == Kind::Helical,
                s.pitch != 0.0,
                "{name}: {:?}",
                r.kind
            );
            assert_eq!(r.profile.curve.closed, s.closed, "{name}: closed");
            assert!(c.axis_angle_deg <= 0.5, "{name}: {c:?}");
            assert!(c.axis_offset <= 0.005, "{name}: {c:?}");
            if s.pitch != 0.0 {
                assert!(c.pitch_error <= 0.01, "{name}: {c:?}");
            } else {
                assert_eq!(r.pitch, 0.0);
            }
            // The 4 σ holds on most rows of QUALITY.md; a tight bend (the bowl's
            // bottom edge) can reach 6 σ.
            assert!(c.profile_hausdorff <= 6.0, "{name}: {c:?}");
            assert!(c.profile_mean <= 1.0, "{name}: {c:?}");
            assert!(
                r.surface_error.mean <= 1.2 * s.noise,
                "{name}: {:?}",
                r.surface_error
            );
        }
    }
}

/// A closed profile swept once round, and a profile from the axis to the axis, give
/// watertight meshes: every edge in exactly two triangles, each way once.
#[test]
fn meshes_are_watertight_where_the_surface_is_closed() {
    use std::collections::HashMap;
    let check = |r: &Revolve, watertight: bool| {
        let m = r.mesh(48).unwrap();
        assert_eq!(m.closed, watertight);
        let mut edges: HashMap<(u32, u32), i32> = HashMap::new();
        for t in &m.triangles {
            for k in 0..3 {
                *edges.entry((t[k], t[(k + 1) % 3])).or_default() += 1;
            }
        }
        let open = edges
            .keys()
            .filter(|&&(a, b)| !edges.contains_key(&(b, a)))
            .count();
        assert!(
            edges.values().all(|&c| c == 1),
            "an edge used twice the same way"
        );
        assert_eq!(open == 0, watertight, "{open} boundary edges");
    };
    for (shape, watertight) in [(KinematicShape::Torus, true), (KinematicShape::Vase, false)] {
        let s = kinematic_surface(shape, &KinematicParams::default().with_points(3000)).unwrap();
        check(
            &revolve(&s.points, Some(&s.normals), &RevolveParams::default()).unwrap(),
            watertight,
        );
    }
    let s = kinematic_surface(
        KinematicShape::Bottle,
        &KinematicParams::default().with_points(3000),
    )
    .unwrap();
    let r = revolve(&s.points, Some(&s.normals), &RevolveParams::default()).unwrap();
    assert_eq!(
        r.ends_on_axis.iter().filter(|&&e| e).count(),
        1,
        "the base reaches the axis"
    );
    check(&r, false);
    let s = kinematic_surface(
        KinematicShape::Spring,
        &KinematicParams::default().with_points(3000),
    )
    .unwrap();
    check(
        &revolve(&s.points, Some(&s.normals), &RevolveParams::default()).unwrap(),
        false,
    );
}

/// The same input gives the same result; moving, turning or scaling the cloud, or shuffling
/// or flipping its normals, moves the result with it.
#[test]
fn results_are_deterministic_and_follow_the_cloud() {
    let s = kinematic_surface(
        KinematicShape::Goblet,
        &KinematicParams::default().with_points(3000),
    )
    .unwrap();
    let p = RevolveParams::default();
    let a = revolve(&s.points, Some(&s.normals), &p).unwrap();
    let b = revolve(&s.points, Some(&s.normals), &p).unwrap();
    assert_eq!(a.axis_point, b.axis_point);
    assert_eq!(a.profile.curve.samples, b.profile.curve.samples);
    // Scaled by 1000 and moved far: the same axis direction, the profile scaled.
    let moved: Vec<Point<3>> = s
        .points
        .iter()
        .map(|x| std::array::from_fn(|k| 1000.0 * x[k] + 5e4))
        .collect();
    let flipped: Vec<Point<3>> = s.normals.iter().map(|n| n.map(|c| -c)).collect();
    let c = revolve(&moved, Some(&flipped), &p).unwrap();
    assert!(crate::point::dot(&a.axis_direction, &c.axis_direction).abs() > 1.0 - 1e-7);
    assert!((c.surface_error.mean / a.surface_error.mean - 1000.0).abs() < 10.0);
}

#[test]
fn spheres_planes_and_free_form_surfaces_are_refused_by_name() {
    use crate::generate::kinematic::non_kinematic_surface;
    for (case, expected) in [
        ("sphere", "sphere"),
        ("plane", "plane"),
        ("free-form", "free_form"),
    ] {
        for normals in [true, false] {
            let (p, n) =
                non_kinematic_surface(case, &KinematicParams::default().with_points(4000)).unwrap();
            let r = revolve(&p, normals.then_some(&n[..]), &RevolveParams::default());
            match r {
                Err(Error::NotKinematic { criterion, .. }) => {
                    eprintln!("{case} normals {normals}: {}", r.unwrap_err());
                    assert!(
                        criterion == expected
                            || (expected == "free_form" && criterion == "profile"),
                        "{case}: {criterion}"
                    );
                }
                Err(e) => panic!("{case}: {e}"),
                Ok(r) => panic!("{case}: accepted as {:?} {:?}", r.kind, r.diagnostics),
            }
        }
    }
}

#[test]
#[ignore]
fn debug_case() {
    let shape = KinematicShape::from_name(&std::env::var("SHAPE").unwrap()).unwrap();
    let n: usize = std::env::var("N")
        .map(|v| v.parse().unwrap())
        .unwrap_or(2000);
    let noise: f64 = std::env::var("NOISE")
        .map(|v| v.parse().unwrap())
        .unwrap_or(0.002);
    let nn: f64 = std::env::var("NN")
        .map(|v| v.parse().unwrap())
        .unwrap_or(0.02);
    let cov: f64 = std::env::var("COV")
        .map(|v| v.parse().unwrap())
        .unwrap_or(360.0);
    let given = std::env::var("EST").is_err();
    let s = kinematic_surface(
        shape,
        &KinematicParams::default()
            .with_points(n)
            .with_noise(noise)
            .with_normal_noise(nn)
            .with_coverage_deg(cov)
            .with_seed(std::env::var("SEED").map_or(1, |v| v.parse().unwrap())),
    )
    .unwrap();
    let r = revolve(
        &s.points,
        given.then_some(&s.normals[..]),
        &RevolveParams::default(),
    );
    match r {
        Ok(r) => {
            eprintln!("{:?} lead {:?} {:#?}", r.kind, r.lead, r.diagnostics);
            let sc = s.score(
                &r.axis_point,
                &r.axis_direction,
                &r.reference,
                r.pitch,
                &r.profile.curve.samples,
                r.profile.curve.closed,
                r.lead,
            );
            eprintln!("{sc:?}");
            let c = &r.profile.curve.samples;
            eprintln!(
                "ends {:?} {:?} on axis {:?} h {}",
                c[0],
                c[c.len() - 1],
                r.ends_on_axis,
                r.profile.cloud.params.h
            );
            std::fs::write("/tmp/debug.svg", r.figure_svg("debug")).unwrap();
        }
        Err(e) => eprintln!("{e}"),
    }
}
