use super::*;
use crate::generate::kinematic::{kinematic_surface, KinematicParams, KinematicShape};

#[test]
fn every_shape_comes_back() {
    for shape in KinematicShape::ALL {
        let s = kinematic_surface(shape, &KinematicParams::default().with_points(5000)).unwrap();
        let r = revolve(&s.points, Some(&s.normals), &RevolveParams::default());
        let r = match r {
            Ok(r) => r,
            Err(e) => panic!("{}: {e}", shape.name()),
        };
        let score = s.score(
            &r.axis_point,
            &r.axis_direction,
            &r.reference,
            r.pitch,
            &r.profile.curve.samples,
            r.profile.curve.closed,
            r.lead,
        );
        eprintln!(
            "{} {:?} {:?} closed {} {:?}",
            shape.name(),
            r.kind,
            score,
            r.profile.curve.closed,
            r.diagnostics
        );
    }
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
            .with_coverage_deg(cov),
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
