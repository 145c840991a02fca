//! Parts, branches, node pairing and the per-curve fits of [`super::reconstruct_graph`].

use super::{CurveEnd, Graph, GraphCurve, GraphParams, Node, NodeKind};
use crate::emst::components;
use crate::error::Result;
use crate::metrics::PolylineIndex;
use crate::point::{add, Point, Real};
use crate::reconstruct::{
    fit_curve, local_frame, order_curve, thin_cloud, CloudResult, ORDER_POINTS,
};
use crate::stats::median_or;
use crate::subset::{working_subset, Subset};

/// The whole network reconstruction (see the [module docs](super)).
pub(super) fn run<const D: usize>(
    points: &[Point<D>],
    params: &GraphParams,
    progress: &dyn crate::progress::Progress,
) -> Result<Graph<D>> {
    let rp = &params.reconstruct;
    crate::reconstruct::validate(points, rp)?;
    let (centre, local) = local_frame(points)?;
    let mut cloud = thin_cloud(&local, rp, progress)?;
    progress.start("network", 1);
    let thin = &cloud.thinning.points;
    let h = cloud.params.h;
    let sample = if thin.len() > ORDER_POINTS {
        working_subset(thin, ORDER_POINTS)
    } else {
        Subset::all(thin.len())
    };
    let parts = components(&sample.gather(thin), 2.0 * h);
    let mut curves: Vec<GraphCurve<D>> = Vec::new();
    let mut nodes: Vec<Node<D>> = Vec::new();
    let mut noise = Vec::new();
    let mut part_count = 0;
    for part in parts {
        let walk = sample.compose(&Subset::from_sorted(part, sample.len()));
        if walk.len() < params.min_part {
            noise.extend(walk.iter().map(|i| cloud.kept.parent(i) as u32));
            continue;
        }
        let ordering = order_curve(&cloud, &walk, rp)?;
        let curve = fit_curve(&cloud, ordering, rp)?;
        let index = curves.len();
        if !curve.closed {
            let s = &curve.samples;
            for (at, end) in [(s[0], CurveEnd::Start), (s[s.len() - 1], CurveEnd::End)] {
                nodes.push(Node {
                    position: at,
                    kind: NodeKind::End,
                    curves: vec![(index, end)],
                });
            }
        }
        curves.push(GraphCurve {
            half_thickness: Vec::new(),
            point_indices: walk.iter().map(|i| cloud.kept.parent(i) as u32).collect(),
            part: part_count,
            curve,
        });
        part_count += 1;
    }
    noise.sort_unstable();
    half_thickness(&cloud, &local, &mut curves);
    progress.finish();
    // Back to the input frame.
    for p in cloud.thinning.points.iter_mut() {
        *p = add(p, &centre);
    }
    for c in &mut curves {
        c.curve.move_by(&centre)?;
    }
    for n in &mut nodes {
        n.position = add(&n.position, &centre);
    }
    Ok(Graph {
        cloud,
        curves,
        nodes,
        parts: part_count,
        noise,
    })
}

/// Scale from the median distance of a uniform band's points to its centre to the band's
/// half-width: 2 in a plane (distances uniform on `[0, r]`), `√2` in a tube (`P(d < x) = x²/r²`).
fn median_to_half_width(d: usize) -> Real {
    if d == 2 {
        2.0
    } else {
        std::f64::consts::SQRT_2
    }
}

/// Fills every curve's `half_thickness`: at each sample, the median distance to the curve of
/// the kept input points (`local`, in the working frame) assigned to it whose foot lies
/// within a window of samples around it, scaled to a half-width
/// ([`median_to_half_width`]); samples with too few points take the nearest estimate.
fn half_thickness<const D: usize>(
    cloud: &CloudResult<D>,
    local: &[Point<D>],
    curves: &mut [GraphCurve<D>],
) {
    let scale = median_to_half_width(D);
    for c in curves.iter_mut() {
        let samples = &c.curve.samples;
        let m = samples.len();
        let index = PolylineIndex::new(samples, false);
        let mut per_sample: Vec<Vec<Real>> = vec![Vec::new(); m];
        for &i in &c.point_indices {
            if let Some(cl) = index.closest(&local[i as usize]) {
                let k = if cl.t < 0.5 {
                    cl.segment
                } else {
                    cl.segment + 1
                };
                per_sample[k.min(m - 1)].push(cl.distance);
            }
        }
        // A window of about a fortieth of the curve, at least 5 samples.
        let half_window = (m / 80).max(2);
        let overall = median_or(&per_sample.concat(), 0.0) * scale;
        let mut out = Vec::with_capacity(m);
        let mut window: Vec<Real> = Vec::new();
        for k in 0..m {
            window.clear();
            for j in k.saturating_sub(half_window)..(k + half_window + 1).min(m) {
                window.extend_from_slice(&per_sample[j]);
            }
            out.push(if window.len() >= 8 {
                median_or(&window, 0.0) * scale
            } else {
                overall
            });
        }
        c.half_thickness = out;
    }
    let _ = cloud;
}
