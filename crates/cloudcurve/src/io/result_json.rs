//! The `cloudcurve-result` JSON document (DESIGN §3).

use crate::point::Point;
use crate::reconstruct::Reconstruction;
use serde_json::{json, Value};

/// Version of the result format.
pub const RESULT_VERSION: u32 = 1;

fn points<const D: usize>(p: &[Point<D>]) -> Value {
    Value::Array(p.iter().map(|q| json!(q.to_vec())).collect())
}

/// The result of [`crate::reconstruct::reconstruct`] as a `cloudcurve-result` JSON object.
///
/// Keys appear in a fixed order and numbers print as the shortest round-tripping decimal, so
/// the same input and seed give the same bytes. Wall times are included only when `timings`
/// is set (they differ between runs).
pub fn to_json<const D: usize>(rec: &Reconstruction<D>, timings: bool) -> Value {
    let curve = rec.curve();
    let (u0, u1) = curve.domain();
    let passes: Vec<Value> = rec
        .thinning
        .passes
        .iter()
        .map(|p| serde_json::to_value(p).unwrap_or(Value::Null))
        .collect();
    let mut v = json!({
        "format": "cloudcurve-result",
        "version": RESULT_VERSION,
        "dimension": D,
        "input_points": rec.input_points,
        "closed": rec.closed,
        "curve": {
            "type": "bspline",
            "degree": curve.degree(),
            "periodic": curve.is_closed(),
            "domain": [u0, u1],
            "knots": curve.knots(),
            "control_points": points(curve.control_points()),
        },
        "samples": points(&rec.samples),
        "ordered_points": points(&rec.ordering.points),
        "ordered_indices": rec.ordering.indices,
        "fit_points": points(&rec.ordering.fit_points),
        "thin_points": points(&rec.thinning.points),
        "parameters": serde_json::to_value(&rec.params).unwrap_or(Value::Null),
        "diagnostics": {
            "passes": passes,
            "spacing": rec.thinning.spacing,
            "half_thickness_estimate": rec.thinning.half_thickness,
            "ordering": {
                "start": rec.ordering.start,
                "ordered_points": rec.ordering.points.len(),
                "unvisited_thin_points": rec.ordering.unvisited,
                "closed_detected": rec.ordering.closed,
            },
            "fit": {
                "control_points": rec.fit.control_points,
                "max_error": rec.fit.max_error,
                "rms_error": rec.fit.rms_error,
                "mean_error": rec.fit.mean_error,
                "tolerance_met": rec.fit.tolerance_met,
            },
        },
    });
    if timings {
        v["timings_ms"] = serde_json::to_value(rec.timings).unwrap_or(Value::Null);
    }
    v
}
