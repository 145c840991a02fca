//! The `cloudcurve-graph` JSON document: every curve of a network with its nodes, as
//! `cloudcurve graph` writes it.
//!
//! ```text
//! format ("cloudcurve-graph"), version, dimension, input_points,
//! curves [{closed, curve {type, degree, periodic, domain, knots, control_points},
//!          samples, half_thickness, [point_indices], part}],
//! nodes [{position, kind ("end" | "junction" | "crossing"),
//!         curves [[curve index, "start" | "end" | "through"], …]}],
//! parameters {…the reconstruct parameters…, min_part, max_turn_degrees, spur_factor},
//! diagnostics {outliers, passes, spacing, half_thickness_estimate, parts, noise_points,
//!              [noise_indices], curves [{degree, control_points, fit_tolerance, rms_error,
//!              max_error, mean_error, tolerance_met}]},
//! [timings_ms {total, thinning, curves, assignment}]
//! ```
//!
//! The keys in brackets are optional: `point_indices` and `noise_indices` (one entry per
//! input point between them) only when asked for (`--per-point`), `timings_ms` with
//! `--timings`.
//!
//! Every index (`point_indices`, `noise_indices`, `diagnostics.outliers.rejected_indices`)
//! names an input point. The values each curve's fit chose for itself (its number of
//! control points, its fit tolerance) are in `diagnostics.curves`; `parameters` holds what
//! was asked for (`null` = automatic) and the cloud-wide values used.

use super::json_parts::{Curve, Points};
use super::result_json::cloud_diagnostics;
use crate::graph::{CurveEnd, Graph, GraphParams, NodeKind};
use crate::mls::thinning::ResolvedThinParams;
use crate::point::Real;
use serde::Serialize;
use serde_json::{json, Value};

/// Version of the graph format.
pub const GRAPH_VERSION: u32 = 1;

/// The format name written as `"format"`.
pub const GRAPH_FORMAT: &str = "cloudcurve-graph";

/// The document, borrowing the large arrays from the graph (see [`super::result_json`]).
#[derive(Serialize)]
struct Document<'a, const D: usize> {
    format: &'static str,
    version: u32,
    dimension: usize,
    input_points: usize,
    curves: Vec<CurveEntry<'a, D>>,
    nodes: Vec<NodeEntry<'a>>,
    parameters: Parameters<'a>,
    diagnostics: Value,
    #[serde(skip_serializing_if = "Option::is_none")]
    timings_ms: Option<Timings>,
}

#[derive(Serialize)]
struct CurveEntry<'a, const D: usize> {
    closed: bool,
    curve: Curve<'a, D>,
    samples: Points<'a, D>,
    half_thickness: &'a [Real],
    #[serde(skip_serializing_if = "Option::is_none")]
    point_indices: Option<&'a [u32]>,
    part: usize,
}

#[derive(Serialize)]
struct NodeEntry<'a> {
    position: &'a [Real],
    kind: NodeKind,
    curves: &'a [(usize, CurveEnd)],
}

#[derive(Serialize)]
struct Timings {
    total: f64,
    thinning: f64,
    curves: f64,
    assignment: f64,
}

/// The `parameters` object: the cloud-wide values used, the per-curve values asked for, then
/// the network's own.
#[derive(Serialize)]
struct Parameters<'a> {
    #[serde(flatten)]
    thin: &'a ResolvedThinParams,
    h: Real,
    seed: u64,
    degree: usize,
    control_points: Option<usize>,
    fit_tolerance: Option<Real>,
    samples: usize,
    reject_outliers: bool,
    outlier_k: usize,
    outlier_factor: Real,
    outlier_local_factor: Real,
    min_part: usize,
    max_turn_degrees: Real,
    spur_factor: Real,
}

fn parameters_of<'a, const D: usize>(graph: &'a Graph<D>, params: &GraphParams) -> Parameters<'a> {
    let cloud = &graph.cloud.params;
    let rp = &params.reconstruct;
    Parameters {
        thin: &cloud.thin,
        h: cloud.h,
        seed: cloud.seed,
        degree: rp.degree,
        control_points: rp.control_points,
        fit_tolerance: rp.fit_tolerance,
        samples: rp.samples,
        reject_outliers: cloud.reject_outliers,
        outlier_k: cloud.outlier_k,
        outlier_factor: cloud.outlier_factor,
        outlier_local_factor: cloud.outlier_local_factor,
        min_part: params.min_part,
        max_turn_degrees: params.max_turn_degrees,
        spur_factor: params.spur_factor,
    }
}

/// The `diagnostics` object of the [`to_json`] document on its own: the outlier step (with
/// the indices of the rejected input points), the per-pass reports, the spacing and
/// half-thickness estimates, the number of parts, the noise points (thin points of parts too
/// small to be curves) and each curve's fit. Small (no point lists but the index lists), so
/// bindings can offer it without serialising the whole network.
pub fn diagnostics<const D: usize>(graph: &Graph<D>) -> Value {
    let mut out = cloud_diagnostics(&graph.cloud);
    out.insert("parts".into(), json!(graph.parts));
    out.insert("noise_points".into(), json!(graph.noise.len()));
    out.insert("noise_indices".into(), json!(&graph.noise));
    let curves: Vec<Value> = graph
        .curves
        .iter()
        .map(|c| {
            let (fit, p) = (&c.curve.fit, &c.curve.params);
            json!({
                "degree": p.degree,
                "control_points": p.control_points,
                "control_points_automatic": p.control_points_automatic,
                "fit_tolerance": p.fit_tolerance,
                "rms_error": fit.rms_error,
                "max_error": fit.max_error,
                "mean_error": fit.mean_error,
                "tolerance_met": fit.tolerance_met,
                "support": c.curve.support,
            })
        })
        .collect();
    out.insert("curves".into(), Value::Array(curves));
    Value::Object(out)
}

/// The `parameters` object of the [`to_json`] document on its own.
pub fn parameters<const D: usize>(graph: &Graph<D>, params: &GraphParams) -> Value {
    serde_json::to_value(parameters_of(graph, params)).unwrap_or(Value::Null)
}

fn document<'a, const D: usize>(
    graph: &'a Graph<D>,
    params: &GraphParams,
    timings_ms: Option<f64>,
    per_point: bool,
) -> Document<'a, D> {
    Document {
        format: GRAPH_FORMAT,
        version: GRAPH_VERSION,
        dimension: D,
        input_points: graph.cloud.input_points,
        curves: graph
            .curves
            .iter()
            .map(|c| CurveEntry {
                closed: c.curve.closed,
                curve: Curve::of(c.curve.bspline()),
                samples: Points(&c.curve.samples),
                half_thickness: &c.half_thickness,
                point_indices: per_point.then_some(&c.point_indices[..]),
                part: c.part,
            })
            .collect(),
        nodes: graph
            .nodes
            .iter()
            .map(|n| NodeEntry {
                position: &n.position,
                kind: n.kind,
                curves: &n.curves,
            })
            .collect(),
        parameters: parameters_of(graph, params),
        diagnostics: {
            let mut d = diagnostics(graph);
            if !per_point {
                if let Some(o) = d.as_object_mut() {
                    o.remove("noise_indices");
                }
            }
            d
        },
        timings_ms: timings_ms.map(|total| Timings {
            total,
            thinning: graph.timings.thinning * 1e3,
            curves: graph.timings.curves * 1e3,
            assignment: graph.timings.assignment * 1e3,
        }),
    }
}

/// The result of [`crate::graph::reconstruct_graph`] run with `params` as a
/// `cloudcurve-graph` JSON object (the module documentation lists its fields).
///
/// Keys appear in a fixed order and numbers print as the shortest round-tripping decimal, so
/// the same input and seed give the same bytes. `timings_ms` (the wall time of the whole
/// run, in milliseconds, with the stages of [`crate::graph::GraphTimings`]) is written only
/// when given, since it differs between runs; the arrays with one entry per input point
/// (each curve's `point_indices`, `diagnostics.noise_indices`) only with `per_point`
/// ([`super::result_json::JsonOptions::per_point`]).
pub fn to_json<const D: usize>(
    graph: &Graph<D>,
    params: &GraphParams,
    timings_ms: Option<f64>,
    per_point: bool,
) -> Value {
    serde_json::to_value(document(graph, params, timings_ms, per_point)).unwrap_or(Value::Null)
}

/// Writes the same document as [`to_json`], pretty-printed with a trailing newline, without
/// building it as a JSON value first (the same bytes as `to_string_pretty(&to_json(..))`).
///
/// # Errors
/// When `w` fails.
pub fn write_json<const D: usize>(
    graph: &Graph<D>,
    params: &GraphParams,
    timings_ms: Option<f64>,
    per_point: bool,
    w: &mut dyn std::io::Write,
) -> std::io::Result<()> {
    serde_json::to_writer_pretty(&mut *w, &document(graph, params, timings_ms, per_point))?;
    w.write_all(b"\n")
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;
    use crate::generate::{curve2, GenerateParams, Shape2};
    use crate::graph::reconstruct_graph;
    use crate::point::Point;

    /// Two separate generated curves: an arc and a sine moved well clear of it.
    pub(crate) fn two_curves() -> Vec<Point<2>> {
        let params = GenerateParams::new().with_points(600).with_seed(4);
        let a = curve2(Shape2::Arc, &params).unwrap().points;
        let b = curve2(Shape2::Sine, &params).unwrap().points;
        let mut all = a;
        all.extend(b.iter().map(|p| [p[0], p[1] + 12.0]));
        all
    }

    #[test]
    fn two_curves_as_json() {
        let points = two_curves();
        let params = GraphParams::default();
        let graph = reconstruct_graph(&points, &params).unwrap();
        for timings in [None, Some(1.5)] {
            for per_point in [false, true] {
                let mut streamed = Vec::new();
                write_json(&graph, &params, timings, per_point, &mut streamed).unwrap();
                let mut tree =
                    serde_json::to_string_pretty(&to_json(&graph, &params, timings, per_point))
                        .unwrap();
                tree.push('\n');
                assert_eq!(String::from_utf8(streamed).unwrap(), tree);
            }
        }
        let small = to_json(&graph, &params, None, false);
        assert!(small["curves"][0].get("point_indices").is_none());
        assert!(small["diagnostics"].get("noise_indices").is_none());
        assert!(small["diagnostics"]["noise_points"].is_number());
        let v = to_json(&graph, &params, None, true);
        assert_eq!(v["format"], "cloudcurve-graph");
        assert_eq!(v["version"], 1);
        assert_eq!(v["input_points"], 1200);
        assert!(v.get("timings_ms").is_none());
        assert_eq!(
            to_json(&graph, &params, Some(2.0), false)["timings_ms"]["total"],
            2.0
        );
        let curves = v["curves"].as_array().unwrap();
        assert_eq!(curves.len(), 2);
        for (c, g) in curves.iter().zip(&graph.curves) {
            assert_eq!(
                c["samples"].as_array().unwrap().len(),
                g.curve.samples.len()
            );
            assert_eq!(
                c["half_thickness"].as_array().unwrap().len(),
                g.curve.samples.len()
            );
            assert_eq!(
                c["point_indices"].as_array().unwrap().len(),
                g.point_indices.len()
            );
            assert_eq!(c["curve"]["type"], "bspline");
        }
        let nodes = v["nodes"].as_array().unwrap();
        assert_eq!(nodes.len(), 4);
        assert_eq!(nodes[0]["kind"], "end");
        assert_eq!(nodes[0]["curves"], json!([[0, "start"]]));
        assert_eq!(nodes[1]["curves"], json!([[0, "end"]]));
        let p = &v["parameters"];
        assert_eq!(p["min_part"], 16);
        assert_eq!(p["max_turn_degrees"], 40.0);
        assert_eq!(p["spur_factor"], 3.0);
        assert_eq!(p["control_points"], Value::Null);
        assert_eq!(v["diagnostics"], diagnostics(&graph));
        assert_eq!(v["diagnostics"]["parts"], 2);
        assert_eq!(v["diagnostics"]["curves"].as_array().unwrap().len(), 2);
        assert_eq!(v["parameters"], parameters(&graph, &params));
    }
}
