//! Writes swept surfaces (surfaces of revolution and helical surfaces) in every CAD format,
//! with a JSON description of each, for the read-back tests of
//! `crates/cloudcurve-cli/tests/readback/test_surface_cad.py`.
//!
//! ```sh
//! cargo run --release -p cloudcurve --example swept_cad_cases -- OUT_DIR
//! ```
//!
//! For each case `NAME` it writes `NAME.json` (the axis, pitch, sweep and the profile curve
//! as stored: degree, knots, control points, wrapped for a closed curve), `NAME.igs` and
//! `NAME.step`.

use std::f64::consts::{PI, TAU};
use std::io::Write;
use std::path::Path;

use cloudcurve::bspline::{fit, BSpline, FitParams};
use cloudcurve::io::{write_atomic, write_swept_iges, write_swept_step, CadHeader, SweptProfile};
use serde_json::json;

/// An open quadratic profile: a vase wall, `ρ` from 1 to 2 over a height of 3.
fn open_profile(degree: usize) -> BSpline<2> {
    let pts: Vec<[f64; 2]> = (0..80)
        .map(|i| {
            let t = i as f64 / 79.0;
            [1.5 + 0.5 * (2.0 * PI * t).sin() * (1.0 - 0.5 * t), 3.0 * t]
        })
        .collect();
    let params = FitParams::default()
        .with_degree(degree)
        .with_control_points(Some(12));
    fit(&pts, &params).expect("the vase profile fits").curve
}

/// A closed profile: a wavy circle of radius 0.8 centred 3 from the axis.
fn closed_profile(degree: usize) -> BSpline<2> {
    let pts: Vec<[f64; 2]> = (0..90)
        .map(|i| {
            let a = i as f64 / 90.0 * TAU;
            [3.0 + 0.8 * a.cos() + 0.1 * (3.0 * a).cos(), 0.8 * a.sin()]
        })
        .collect();
    let params = FitParams::default()
        .with_closed(true)
        .with_degree(degree)
        .with_control_points(Some(14));
    fit(&pts, &params).expect("the ring profile fits").curve
}

fn normalized(v: [f64; 3]) -> [f64; 3] {
    let n = (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt();
    v.map(|c| c / n)
}

fn main() {
    let Some(dir) = std::env::args().nth(1) else {
        eprintln!("usage: swept_cad_cases OUT_DIR");
        std::process::exit(2);
    };
    let dir = Path::new(&dir);
    std::fs::create_dir_all(dir).expect("the output directory can be made");
    // A tilted axis off the origin, and the z axis.
    let tilted = (
        [1.0, -2.0, 0.5],
        normalized([1.0, 2.0, 2.0]),
        normalized([2.0, -1.0, 0.0]),
    );
    let upright = ([0.0, 0.0, 0.0], [0.0, 0.0, 1.0], [1.0, 0.0, 0.0]);
    let cases = [
        (
            "revolution-full-open",
            tilted,
            0.0,
            (0.0, TAU),
            open_profile(2),
        ),
        (
            "revolution-full-closed",
            upright,
            0.0,
            (0.3, 0.3 + TAU),
            closed_profile(2),
        ),
        (
            "revolution-partial-open",
            upright,
            0.0,
            (0.0, 4.0),
            open_profile(2),
        ),
        (
            "revolution-partial-closed",
            tilted,
            0.0,
            (1.0, 5.0),
            closed_profile(3),
        ),
        (
            "helical-open",
            tilted,
            0.35,
            (0.0, 3.0 * TAU),
            open_profile(3),
        ),
        (
            "helical-closed",
            upright,
            0.4,
            (-1.0, 3.0 * TAU - 1.0),
            closed_profile(2),
        ),
    ];
    for (name, (point, direction, reference), pitch, (start, end), profile) in cases {
        let swept = SweptProfile {
            axis_point: point,
            axis_direction: direction,
            reference,
            pitch,
            start_angle: start,
            end_angle: end,
            profile,
        };
        let description = json!({
            "axis": {"point": point, "direction": direction, "reference": reference},
            "pitch": pitch,
            "sweep": {"start_angle": start, "end_angle": end},
            "profile": {
                "closed": swept.profile.is_closed(),
                "curve": {
                    "degree": swept.profile.degree(),
                    "knots": swept.profile.knots(),
                    "control_points": swept.profile.control_points(),
                },
            },
        });
        let text = serde_json::to_string_pretty(&description).expect("JSON of numbers");
        write_atomic(&dir.join(format!("{name}.json")), |w| writeln!(w, "{text}"))
            .expect("the JSON is written");
        let description = format!("swept surface {name}");
        type Writer = fn(&mut dyn Write, &SweptProfile, &CadHeader) -> std::io::Result<()>;
        let writers: [(&str, Writer); 2] = [("igs", write_swept_iges), ("step", write_swept_step)];
        for (ext, write) in writers {
            let file = format!("{name}.{ext}");
            let header = CadHeader::new(&file).with_description(&description);
            write_atomic(&dir.join(&file), |w| write(w, &swept, &header))
                .unwrap_or_else(|e| panic!("{file}: {e}"));
        }
        println!("{name}");
    }
}
