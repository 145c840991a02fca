//! The `cloudcurve-result` JSON document of a pipe (DESIGN §3), as `cloudcurve pipe` writes
//! it.
//!
//! It has the fields of the curve document ([`super::result_json`]) for the spine, with
//! `curve` and `samples` under `"spine"`, and adds `"kind": "pipe"`, `"radius"`,
//! `"surface_error"`, `parameters.pipe` and `diagnostics.pipe`:
//!
//! ```text
//! format, version, dimension, input_points, closed, kind, radius,
//! spine {length, curve, samples}, surface_error, ordered_points, ordered_indices,
//! fit_points, [thin_points, thin_indices], parameters {…, pipe}, diagnostics {…, pipe},
//! [timings_ms]
//! ```

use super::json_parts::{Curve, Points};
use super::result_json::{diagnostics, JsonOptions, RESULT_VERSION};
use crate::io::result_json::{Indices, Parameters as CurveParameters};
use crate::pipe::refine::Refinement;
use crate::pipe::{normals, radius, Criterion, Pipe, RadiusEstimate, RadiusMethod};
use crate::point::Real;
use serde::Serialize;
use serde_json::Value;

/// The document, borrowing the large arrays from the pipe (see [`super::result_json`]).
#[derive(Serialize)]
struct Document<'a> {
    format: &'static str,
    version: u32,
    dimension: usize,
    input_points: usize,
    closed: bool,
    kind: &'static str,
    radius: &'a RadiusEstimate,
    spine: Spine<'a>,
    surface_error: SurfaceError,
    ordered_points: Points<'a, 3>,
    ordered_indices: &'a [u32],
    fit_points: Points<'a, 3>,
    #[serde(skip_serializing_if = "Option::is_none")]
    thin_points: Option<Points<'a, 3>>,
    #[serde(skip_serializing_if = "Option::is_none")]
    thin_indices: Option<Indices<'a>>,
    parameters: Parameters<'a>,
    diagnostics: Diagnostics<'a>,
    #[serde(skip_serializing_if = "Option::is_none")]
    timings_ms: Option<Value>,
}

#[derive(Serialize)]
struct Spine<'a> {
    length: Real,
    curve: Curve<'a, 3>,
    samples: Points<'a, 3>,
}

#[derive(Serialize)]
struct SurfaceError {
    mean: Real,
    rms: Real,
    max: Real,
    percentiles: Vec<Percentile>,
    relative_to_radius: Relative,
}

#[derive(Serialize)]
struct Percentile {
    p: Real,
    value: Real,
}

/// Mean, RMS and maximum of the surface error divided by the radius.
#[derive(Serialize)]
struct Relative {
    mean: Real,
    rms: Real,
    max: Real,
}

/// The spine pipeline's parameters, then `pipe`.
#[derive(Serialize)]
struct Parameters<'a> {
    #[serde(flatten)]
    spine: CurveParameters<'a>,
    pipe: PipeParameters,
}

#[derive(Serialize)]
struct PipeParameters {
    radius_given: bool,
    rounds: usize,
    patch_neighbours: usize,
    normal_neighbours: usize,
}

/// The spine pipeline's diagnostics ([`diagnostics`]), then `pipe`.
#[derive(Serialize)]
struct Diagnostics<'a> {
    #[serde(flatten)]
    spine: Value,
    pipe: PipeDiagnostics<'a>,
}

#[derive(Serialize)]
struct PipeDiagnostics<'a> {
    normals_estimated: bool,
    normals_flipped: usize,
    criteria: &'a [Criterion],
    refinement: &'a Refinement,
    pipeline_control_points: usize,
}

fn document(pipe: &Pipe, opts: JsonOptions) -> Document<'_> {
    let rec = &pipe.spine;
    let error = &pipe.surface_error;
    let r = pipe.radius.value;
    Document {
        format: "cloudcurve-result",
        version: RESULT_VERSION,
        dimension: 3,
        input_points: rec.cloud.input_points,
        closed: rec.curve.closed,
        kind: "pipe",
        radius: &pipe.radius,
        spine: Spine {
            length: pipe.spine_length(),
            curve: Curve::of(rec.bspline()),
            samples: Points(&rec.curve.samples),
        },
        surface_error: SurfaceError {
            mean: error.mean,
            rms: error.rms,
            max: error.max,
            percentiles: error
                .percentiles
                .iter()
                .map(|&(p, value)| Percentile { p, value })
                .collect(),
            relative_to_radius: Relative {
                mean: error.mean / r,
                rms: error.rms / r,
                max: error.max / r,
            },
        },
        ordered_points: Points(&rec.curve.ordering.points),
        ordered_indices: &rec.curve.ordering.indices,
        fit_points: Points(&rec.curve.ordering.fit_points),
        thin_points: opts.per_point.then_some(Points(&rec.cloud.thinning.points)),
        thin_indices: opts.per_point.then_some(Indices(&rec.cloud.kept)),
        parameters: Parameters {
            spine: CurveParameters::new(&rec.cloud.params, &rec.curve.params),
            pipe: PipeParameters {
                radius_given: pipe.radius.method == RadiusMethod::Given,
                rounds: pipe.rounds,
                patch_neighbours: radius::PATCH_NEIGHBOURS,
                normal_neighbours: normals::NORMAL_NEIGHBOURS,
            },
        },
        diagnostics: Diagnostics {
            spine: diagnostics(rec),
            pipe: PipeDiagnostics {
                normals_estimated: pipe.normals_estimated,
                normals_flipped: pipe.normals_flipped,
                criteria: &pipe.criteria,
                refinement: &pipe.refinement,
                pipeline_control_points: pipe.pipeline_control_points,
            },
        },
        timings_ms: opts
            .timings
            .then(|| serde_json::to_value(rec.timings).unwrap_or(Value::Null)),
    }
}

/// The result of [`crate::pipe::reconstruct_pipe`] as a `cloudcurve-result` JSON object (the
/// module documentation lists its fields).
///
/// Keys appear in a fixed order and numbers print as the shortest round-tripping decimal
/// (non-finite ones, such as the local radius estimate when the radius was given, as
/// `null`), so the same input and seed give the same bytes. Wall times and the per-point
/// arrays are included only when `opts` asks for them ([`JsonOptions`]).
pub fn to_json(pipe: &Pipe, opts: JsonOptions) -> Value {
    serde_json::to_value(document(pipe, opts)).unwrap_or(Value::Null)
}

/// Writes the same document as [`to_json`], pretty-printed with a trailing newline, without
/// building it as a JSON value first (the same bytes as `to_string_pretty(&to_json(..))`).
///
/// # Errors
/// When `w` fails.
pub fn write_json(
    pipe: &Pipe,
    opts: JsonOptions,
    w: &mut dyn std::io::Write,
) -> std::io::Result<()> {
    serde_json::to_writer_pretty(&mut *w, &document(pipe, opts))?;
    w.write_all(b"\n")
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::generate::{pipe_surface, Shape3};
    use crate::pipe::{reconstruct_pipe, PipeParams};

    #[test]
    fn streamed_and_tree_json_are_the_same_bytes() {
        let s = pipe_surface(Shape3::Helix, 1500, 0.5, 0.02, true, 2).unwrap();
        let params = PipeParams::default().with_radius(Some(0.5));
        let pipe = reconstruct_pipe(&s.points, s.normals.as_deref(), &params).unwrap();
        for timings in [false, true] {
            let opts = JsonOptions::default()
                .with_timings(timings)
                .with_per_point(timings);
            let mut streamed = Vec::new();
            write_json(&pipe, opts, &mut streamed).unwrap();
            let mut tree = serde_json::to_string_pretty(&to_json(&pipe, opts)).unwrap();
            tree.push('\n');
            assert_eq!(String::from_utf8(streamed).unwrap(), tree);
        }
        let v = to_json(&pipe, JsonOptions::default().with_per_point(true));
        let keys: Vec<&str> = v.as_object().unwrap().keys().map(|k| k.as_str()).collect();
        assert_eq!(
            keys,
            [
                "format",
                "version",
                "dimension",
                "input_points",
                "closed",
                "kind",
                "radius",
                "spine",
                "surface_error",
                "ordered_points",
                "ordered_indices",
                "fit_points",
                "thin_points",
                "thin_indices",
                "parameters",
                "diagnostics"
            ]
        );
        assert_eq!(v["kind"], "pipe");
        // A given radius has no local estimate: null, not NaN.
        assert_eq!(v["radius"]["local_estimate"], Value::Null);
        assert_eq!(v["parameters"]["pipe"]["radius_given"], true);
        assert_eq!(v["spine"]["curve"]["type"], "bspline");
        assert_eq!(
            v["diagnostics"]["passes"],
            diagnostics(&pipe.spine)["passes"]
        );
        let criteria = v["diagnostics"]["pipe"]["criteria"].as_array().unwrap();
        assert_eq!(criteria.len(), pipe.criteria.len());
    }
}
