//! The `cloudcurve-revolve` JSON document (version 1) of a surface of revolution or a helical
//! surface, as `cloudcurve revolve` writes it.
//!
//! ```text
//! format: "cloudcurve-revolve", version: 1, input_points,
//! kind: "revolution" | "helical",
//! axis {point [x, y, z], direction [x, y, z], reference [x, y, z]},
//! pitch, lead, sweep {start_angle, end_angle}, angular_coverage_deg,
//! profile {closed, ends_on_axis [first, last], length, curve {type, degree, knots,
//!          control_points, closed, domain}, samples [[ρ, z], …]},
//! surface_error {mean, rms, max, percentiles [{p, value}], relative_to_size {…}},
//! parameters {profile {…the curve pipeline's parameters…}, kind_given, refine_points},
//! diagnostics {normals_estimated, revolve {…}, profile {…the pipeline's diagnostics…}},
//! [profile_cloud [[ρ, z], …], angles […]] (per point, input order, with `per_point`),
//! [timings_ms]
//! ```
//!
//! Conventions: a point of the surface at angle `θ` (radians, right-handed about
//! `axis.direction`, 0 at `axis.reference`) of the profile point `(ρ, z)` is
//! `point + ρ (cos θ · reference + sin θ · direction × reference) + (z + pitch · θ) · direction`,
//! so `z` is measured along `axis.direction` from `axis.point`. `pitch` is the translation
//! along `direction` per radian (0 for a revolution). For a helical profile wrapped into one
//! period, `lead` = `2π|pitch|` (else `null`): the profile lies in `z ∈ [z₀, z₀ + lead)`, and
//! the surface is its sweep over `sweep`, which for a helical surface covers the points'
//! angles (possibly several turns) and for a revolution is `[0, 2π]`.

use super::json_parts::{Curve, Points};
use super::result_json::{diagnostics, JsonOptions};
use crate::io::result_json::Parameters as CurveParameters;
use crate::point::{Point, Real};
use crate::revolve::{Revolve, RevolveDiagnostics};
use serde::Serialize;
use serde_json::Value;

/// The version of the `cloudcurve-revolve` document.
pub const REVOLVE_VERSION: u32 = 1;

#[derive(Serialize)]
struct Document<'a> {
    format: &'static str,
    version: u32,
    input_points: usize,
    kind: &'static str,
    axis: Axis,
    pitch: Real,
    lead: Option<Real>,
    sweep: Sweep,
    angular_coverage_deg: Real,
    profile: Profile<'a>,
    surface_error: SurfaceError,
    parameters: Parameters<'a>,
    diagnostics: Diagnostics<'a>,
    #[serde(skip_serializing_if = "Option::is_none")]
    profile_cloud: Option<Points<'a, 2>>,
    #[serde(skip_serializing_if = "Option::is_none")]
    angles: Option<&'a [Real]>,
    #[serde(skip_serializing_if = "Option::is_none")]
    timings_ms: Option<Value>,
}

#[derive(Serialize)]
struct Axis {
    point: Point<3>,
    direction: Point<3>,
    reference: Point<3>,
}

#[derive(Serialize)]
struct Sweep {
    start_angle: Real,
    end_angle: Real,
}

#[derive(Serialize)]
struct Profile<'a> {
    closed: bool,
    ends_on_axis: [bool; 2],
    length: Real,
    curve: Curve<'a, 2>,
    samples: Points<'a, 2>,
}

#[derive(Serialize)]
struct SurfaceError {
    mean: Real,
    rms: Real,
    max: Real,
    percentiles: Vec<Percentile>,
}

#[derive(Serialize)]
struct Percentile {
    p: Real,
    value: Real,
}

#[derive(Serialize)]
struct Parameters<'a> {
    profile: CurveParameters<'a>,
    kind_given: bool,
    refine_points: usize,
}

#[derive(Serialize)]
struct Diagnostics<'a> {
    normals_estimated: bool,
    revolve: &'a RevolveDiagnostics,
    profile: Value,
}

fn polyline_length(p: &[Point<2>], closed: bool) -> Real {
    let mut l: Real = p.windows(2).map(|w| crate::point::dist(&w[0], &w[1])).sum();
    if closed && p.len() > 2 {
        l += crate::point::dist(&p[p.len() - 1], &p[0]);
    }
    l
}

fn document(r: &Revolve, kind_given: bool, opts: JsonOptions) -> Document<'_> {
    let rec = &r.profile;
    let e = &r.surface_error;
    Document {
        format: "cloudcurve-revolve",
        version: REVOLVE_VERSION,
        input_points: r.profile_cloud.len(),
        kind: r.kind.name(),
        axis: Axis {
            point: r.axis_point,
            direction: r.axis_direction,
            reference: r.reference,
        },
        pitch: r.pitch,
        lead: r.lead,
        sweep: Sweep {
            start_angle: r.sweep[0],
            end_angle: r.sweep[1],
        },
        angular_coverage_deg: r.angular_coverage.to_degrees(),
        profile: Profile {
            closed: rec.curve.closed,
            ends_on_axis: r.ends_on_axis,
            length: polyline_length(&rec.curve.samples, rec.curve.closed),
            curve: Curve::of(rec.bspline()),
            samples: Points(&rec.curve.samples),
        },
        surface_error: SurfaceError {
            mean: e.mean,
            rms: e.rms,
            max: e.max,
            percentiles: e
                .percentiles
                .iter()
                .map(|&(p, value)| Percentile { p, value })
                .collect(),
        },
        parameters: Parameters {
            profile: CurveParameters::new(&rec.cloud.params, &rec.curve.params),
            kind_given,
            refine_points: r.diagnostics.refine_points,
        },
        diagnostics: Diagnostics {
            normals_estimated: r.normals_estimated,
            revolve: &r.diagnostics,
            profile: diagnostics(rec),
        },
        profile_cloud: opts.per_point.then_some(Points(&r.profile_cloud)),
        angles: opts.per_point.then_some(&r.angles[..]),
        timings_ms: opts
            .timings
            .then(|| serde_json::to_value(rec.timings).unwrap_or(Value::Null)),
    }
}

/// The result of [`crate::revolve::revolve`] as a `cloudcurve-revolve` JSON object (the
/// module documentation lists its fields). `kind_given` records whether the kind was forced.
///
/// Keys appear in a fixed order and numbers print as the shortest round-tripping decimal
/// (non-finite ones as `null`), so the same input and seed give the same bytes.
pub fn to_json(r: &Revolve, kind_given: bool, opts: JsonOptions) -> Value {
    serde_json::to_value(document(r, kind_given, opts)).unwrap_or(Value::Null)
}

/// Writes the same document as [`to_json`], pretty-printed with a trailing newline.
///
/// # Errors
/// When `w` fails.
pub fn write_json(
    r: &Revolve,
    kind_given: bool,
    opts: JsonOptions,
    w: &mut dyn std::io::Write,
) -> std::io::Result<()> {
    serde_json::to_writer_pretty(&mut *w, &document(r, kind_given, opts))?;
    w.write_all(b"\n")
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::generate::kinematic::{kinematic_surface, KinematicParams, KinematicShape};
    use crate::revolve::{revolve, RevolveParams};

    #[test]
    fn the_document_has_the_contract_fields_and_same_bytes_twice() {
        let s = kinematic_surface(
            KinematicShape::Spring,
            &KinematicParams::default().with_points(3000),
        )
        .unwrap();
        let r = revolve(&s.points, Some(&s.normals), &RevolveParams::default()).unwrap();
        let v = to_json(&r, false, JsonOptions::default());
        assert_eq!(v["format"], "cloudcurve-revolve");
        assert_eq!(v["version"], 1);
        assert_eq!(v["kind"], "helical");
        for k in ["point", "direction", "reference"] {
            assert_eq!(v["axis"][k].as_array().unwrap().len(), 3);
        }
        assert!(v["pitch"].as_f64().unwrap() > 0.0);
        assert!(v["lead"].as_f64().is_some());
        assert_eq!(v["profile"]["closed"], true);
        assert!(
            v["profile"]["curve"]["control_points"][0]
                .as_array()
                .unwrap()
                .len()
                == 2
        );
        assert!(v["surface_error"]["mean"].as_f64().unwrap() > 0.0);
        assert!(v.get("profile_cloud").is_none());
        let with = to_json(&r, false, JsonOptions::default().with_per_point(true));
        assert_eq!(with["profile_cloud"].as_array().unwrap().len(), 3000);
        let (mut a, mut b) = (Vec::new(), Vec::new());
        write_json(&r, false, JsonOptions::default(), &mut a).unwrap();
        write_json(&r, false, JsonOptions::default(), &mut b).unwrap();
        assert_eq!(a, b);
        let back: Value = serde_json::from_slice(&a).unwrap();
        assert_eq!(back["kind"], v["kind"]);
        let knots = |d: &Value| d["profile"]["curve"]["knots"].as_array().map(Vec::len);
        assert_eq!(knots(&back), knots(&v));
    }
}
