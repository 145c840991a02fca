//! The `cloudcurve-result` JSON document (docs/METHOD.md §4.2).

use super::json_parts::{Curve, Points};
use crate::point::Real;
use crate::reconstruct::{CloudParams, CloudResult, CurveParams, Reconstruction};
use crate::subset::Subset;
use serde::ser::{SerializeSeq, Serializer};
use serde::Serialize;
use serde_json::{json, Map, Value};

/// Version of the result format.
pub const RESULT_VERSION: u32 = 1;

/// What a result document holds beyond its default keys (the same for the curve, pipe and
/// network documents).
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct JsonOptions {
    /// `timings_ms`: wall times, which differ between runs (`--timings`).
    pub timings: bool,
    /// The arrays with one entry per kept input point (`--per-point`): `thin_points` and
    /// `thin_indices` (in a network: each curve's `point_indices` and
    /// `diagnostics.noise_indices`). Left out by default: at 10⁶ points they are most of a
    /// 65 MB document, and the curve, its samples, and the ordered and fit points with their
    /// indices are what most readers need.
    pub per_point: bool,
}

impl JsonOptions {
    /// The default keys and, when `timings` is set, `timings_ms`.
    pub fn with_timings(self, timings: bool) -> Self {
        JsonOptions { timings, ..self }
    }

    /// The default keys and, when `per_point` is set, the per-point arrays.
    pub fn with_per_point(self, per_point: bool) -> Self {
        JsonOptions { per_point, ..self }
    }
}

/// The input index of each thin point: the kept subset's members, written without copying.
pub(crate) struct Indices<'a>(pub(crate) &'a Subset);

impl Serialize for Indices<'_> {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        let mut seq = s.serialize_seq(Some(self.0.len()))?;
        for i in self.0.iter() {
            seq.serialize_element(&(i as u32))?;
        }
        seq.end()
    }
}

/// The `parameters` object: the cloud's and the curve's resolved parameters in one object,
/// keys in the order of version 1 of the format.
#[derive(Serialize)]
pub(crate) struct Parameters<'a> {
    #[serde(flatten)]
    thin: &'a crate::mls::thinning::ResolvedThinParams,
    h: Real,
    seed: u64,
    degree: usize,
    control_points: usize,
    control_points_automatic: bool,
    fit_tolerance: Real,
    closed_requested: Option<bool>,
    samples: usize,
    corners: bool,
    corner_angle_deg: Real,
    refined: bool,
    component: Option<usize>,
    reject_outliers: bool,
    outlier_k: usize,
    outlier_factor: Real,
    outlier_local_factor: Real,
}

impl<'a> Parameters<'a> {
    pub(crate) fn new(cloud: &'a CloudParams, curve: &CurveParams) -> Self {
        Parameters {
            thin: &cloud.thin,
            h: cloud.h,
            seed: cloud.seed,
            degree: curve.degree,
            control_points: curve.control_points,
            control_points_automatic: curve.control_points_automatic,
            fit_tolerance: curve.fit_tolerance,
            closed_requested: curve.closed_requested,
            samples: curve.samples,
            corners: curve.corners,
            corner_angle_deg: curve.corner_angle_deg,
            refined: curve.refined,
            component: cloud.component,
            reject_outliers: cloud.reject_outliers,
            outlier_k: cloud.outlier_k,
            outlier_factor: cloud.outlier_factor,
            outlier_local_factor: cloud.outlier_local_factor,
        }
    }
}

/// The document, borrowing the large arrays from the reconstruction: serialising it writes
/// the points without building a tree of JSON values first (10⁶ thin points would otherwise
/// cost a few hundred bytes each).
#[derive(Serialize)]
struct Document<'a, const D: usize> {
    format: &'static str,
    version: u32,
    dimension: usize,
    input_points: usize,
    closed: bool,
    corners: Vec<Value>,
    curve: Curve<'a, D>,
    samples: Points<'a, D>,
    half_thickness: &'a [Real],
    ordered_points: Points<'a, D>,
    ordered_indices: &'a [u32],
    fit_points: Points<'a, D>,
    #[serde(skip_serializing_if = "Option::is_none")]
    thin_points: Option<Points<'a, D>>,
    #[serde(skip_serializing_if = "Option::is_none")]
    thin_indices: Option<Indices<'a>>,
    parameters: Parameters<'a>,
    diagnostics: Value,
    #[serde(skip_serializing_if = "Option::is_none")]
    timings_ms: Option<Value>,
}

/// The `diagnostics` object of the [`to_json`] document on its own: the outlier step (with the
/// indices of the rejected input points), the per-pass reports, the spacing and
/// half-thickness estimates, the ordering, the fit errors and the support of the curve by the
/// kept points ([`crate::metrics::Support`]). Small (it holds no point lists),
/// so bindings can offer it without serialising the whole result.
pub fn diagnostics<const D: usize>(rec: &Reconstruction<D>) -> Value {
    let (cloud, one) = (&rec.cloud, &rec.curve);
    let mut out = cloud_diagnostics(cloud);
    out.insert(
        "ordering".into(),
        json!({
            "start": one.ordering.start,
            "ordered_points": one.ordering.points.len(),
            "unvisited_thin_points": one.ordering.unvisited,
            "closed_detected": one.ordering.closed,
        }),
    );
    out.insert(
        "fit".into(),
        json!({
            "control_points": one.fit.control_points,
            "max_error": one.fit.max_error,
            "rms_error": one.fit.rms_error,
            "mean_error": one.fit.mean_error,
            "tolerance_met": one.fit.tolerance_met,
        }),
    );
    out.insert("support".into(), json!(one.support));
    Value::Object(out)
}

/// The diagnostics of the cloud-wide stages, shared by every document: `outliers` (with the
/// indices of the rejected input points), `passes`, `spacing`, `half_thickness_estimate`.
pub(crate) fn cloud_diagnostics<const D: usize>(cloud: &CloudResult<D>) -> Map<String, Value> {
    let passes: Vec<Value> = cloud
        .thinning
        .passes
        .iter()
        .map(|p| serde_json::to_value(p).unwrap_or(Value::Null))
        .collect();
    let mut out = Map::new();
    out.insert(
        "outliers".into(),
        json!({
            "applied": cloud.outliers.applied,
            "rejected": cloud.outliers.rejected.len(),
            "median_kth_distance": cloud.outliers.median_distance,
            "threshold": if cloud.outliers.applied { Some(cloud.outliers.threshold) } else { None },
            "rejected_indices": &cloud.outliers.rejected,
        }),
    );
    out.insert("passes".into(), Value::Array(passes));
    out.insert("spacing".into(), json!(cloud.thinning.spacing));
    out.insert(
        "half_thickness_estimate".into(),
        json!(cloud.thinning.half_thickness),
    );
    out
}

/// The `parameters` object of the [`to_json`] document on its own: every value the cloud's
/// stages and the curve's fit used, automatic ones included.
pub fn parameters<const D: usize>(rec: &Reconstruction<D>) -> Value {
    serde_json::to_value(Parameters::new(&rec.cloud.params, &rec.curve.params))
        .unwrap_or(Value::Null)
}

fn document<const D: usize>(rec: &Reconstruction<D>, opts: JsonOptions) -> Document<'_, D> {
    let curve = rec.bspline();
    let (cloud, one) = (&rec.cloud, &rec.curve);
    Document {
        format: "cloudcurve-result",
        version: RESULT_VERSION,
        dimension: D,
        input_points: cloud.input_points,
        closed: one.closed,
        corners: corners_json(&one.corners),
        curve: Curve::of(curve),
        samples: Points(&one.samples),
        half_thickness: &one.half_thickness,
        ordered_points: Points(&one.ordering.points),
        ordered_indices: &one.ordering.indices,
        fit_points: Points(&one.ordering.fit_points),
        thin_points: opts.per_point.then_some(Points(&cloud.thinning.points)),
        thin_indices: opts.per_point.then_some(Indices(&cloud.kept)),
        parameters: Parameters::new(&cloud.params, &one.params),
        diagnostics: diagnostics(rec),
        timings_ms: opts
            .timings
            .then(|| serde_json::to_value(rec.timings).unwrap_or(Value::Null)),
    }
}

/// The `corners` array: `{"position": [..], "angle_deg": turning angle, "parameter": u}` for
/// each sharp corner the curve keeps, in curve order ([`crate::corners`]).
pub fn corners_json<const D: usize>(corners: &[crate::corners::Corner<D>]) -> Vec<Value> {
    corners
        .iter()
        .map(|c| {
            json!({
                "position": &c.position[..],
                "angle_deg": c.angle_deg,
                "parameter": c.parameter,
            })
        })
        .collect()
}

/// The result of [`crate::reconstruct::reconstruct`] as a `cloudcurve-result` JSON object.
///
/// Keys appear in a fixed order and numbers print as the shortest round-tripping decimal, so
/// the same input and seed give the same bytes. Wall times and the per-point arrays are
/// included only when `opts` asks for them ([`JsonOptions`]).
pub fn to_json<const D: usize>(rec: &Reconstruction<D>, opts: JsonOptions) -> Value {
    serde_json::to_value(document(rec, opts)).unwrap_or(Value::Null)
}

/// Writes the same document as [`to_json`], pretty-printed with a trailing newline, without
/// building it as a JSON value first (the same bytes as `to_string_pretty(&to_json(..))`).
///
/// # Errors
/// When `w` fails.
pub fn write_json<const D: usize>(
    rec: &Reconstruction<D>,
    opts: JsonOptions,
    w: &mut dyn std::io::Write,
) -> std::io::Result<()> {
    serde_json::to_writer_pretty(&mut *w, &document(rec, opts))?;
    w.write_all(b"\n")
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::generate::{curve2, GenerateParams, Shape2};
    use crate::reconstruct::{reconstruct, ReconstructParams};

    #[test]
    fn streamed_and_tree_json_are_the_same_bytes() {
        let s = curve2(
            Shape2::Ellipse,
            &GenerateParams {
                points: 800,
                seed: 3,
                ..GenerateParams::default()
            },
        )
        .unwrap();
        let rec = reconstruct(&s.points, &ReconstructParams::default()).unwrap();
        for timings in [false, true] {
            for per_point in [false, true] {
                let opts = JsonOptions::default()
                    .with_timings(timings)
                    .with_per_point(per_point);
                let mut streamed = Vec::new();
                write_json(&rec, opts, &mut streamed).unwrap();
                let mut tree = serde_json::to_string_pretty(&to_json(&rec, opts)).unwrap();
                tree.push('\n');
                assert_eq!(String::from_utf8(streamed).unwrap(), tree);
            }
        }
        let v = to_json(&rec, JsonOptions::default());
        assert_eq!(v["format"], "cloudcurve-result");
        assert!(v.get("timings_ms").is_none());
        assert!(v.get("thin_points").is_none() && v.get("thin_indices").is_none());
        assert_eq!(v["diagnostics"], diagnostics(&rec));
        assert!(v["diagnostics"]["support"]["points_near"].as_f64().unwrap() > 0.99);
        let full = to_json(&rec, JsonOptions::default().with_per_point(true));
        assert_eq!(full["thin_points"].as_array().unwrap().len(), 800);
        assert_eq!(full["thin_indices"].as_array().unwrap().len(), 800);
        // The per-point arrays come between `fit_points` and `parameters`; nothing else moves.
        let keys = |v: &Value| -> Vec<String> { v.as_object().unwrap().keys().cloned().collect() };
        let mut without = keys(&full);
        without.retain(|k| k != "thin_points" && k != "thin_indices");
        assert_eq!(without, keys(&v));
        let at = keys(&full).iter().position(|k| k == "thin_points").unwrap();
        assert_eq!(keys(&full)[at - 1], "fit_points");
        assert_eq!(keys(&full)[at + 2], "parameters");
    }
}
