//! The rebuilt pipe as a triangle mesh (paper Fig. 17(f)). Its OBJ, PLY and binary STL
//! writers are in the `io` module (`io::MeshFormat`, feature `io`).

use super::frames::{cross, rotation_minimising_frames};
use crate::bspline::BSpline;
use crate::error::{Error, Result};
use crate::point::{add_scaled, normalize, scale, sub, Point, Real};

/// A triangle mesh: vertices and triangles of 0-based vertex indices, counter-clockwise seen
/// from outside (normals point out of the pipe).
#[derive(Debug, Clone, PartialEq)]
pub struct TubeMesh {
    /// Vertex positions.
    pub vertices: Vec<Point<3>>,
    /// Triangles as vertex indices.
    pub triangles: Vec<[u32; 3]>,
    /// Whether the tube is closed (no caps).
    pub closed: bool,
    /// Twist angle spread over a closed loop to join it ([`super::frames::Frames::closure_angle`]).
    pub closure_angle: Real,
}

impl TubeMesh {
    /// A tube of `radius` around `spine`: `rings` cross-sections evenly in parameter, each a
    /// regular polygon of `segments` vertices in a rotation-minimising frame
    /// ([`rotation_minimising_frames`]). A closed spine gives a closed tube whose frames are
    /// corrected so that the last ring joins the first without a twist; an open one is capped
    /// with a flat fan at each end.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] for `segments < 3`, `rings < 2`, a non-positive radius or a
    /// mesh with more than `u32::MAX` vertices.
    pub fn new(spine: &BSpline<3>, radius: Real, rings: usize, segments: usize) -> Result<Self> {
        let invalid = |name: &'static str, value: String, reason: &str| Error::InvalidParameter {
            name,
            value,
            reason: reason.into(),
        };
        if segments < 3 {
            return Err(invalid("segments", segments.to_string(), "at least 3"));
        }
        if rings < 2 {
            return Err(invalid("rings", rings.to_string(), "at least 2"));
        }
        if !(radius.is_finite() && radius > 0.0) {
            return Err(invalid("radius", radius.to_string(), "must be > 0"));
        }
        if (rings as u64) * (segments as u64) + 2 > u32::MAX as u64 {
            return Err(invalid("segments", segments.to_string(), "mesh too large"));
        }
        let closed = spine.is_closed();
        let (u0, u1) = spine.domain();
        let denom = if closed { rings } else { rings - 1 } as Real;
        let params: Vec<Real> = (0..rings)
            .map(|i| u0 + (u1 - u0) * i as Real / denom)
            .collect();
        let points: Vec<Point<3>> = params.iter().map(|&u| spine.evaluate(u)).collect();
        let mut tangents: Vec<Point<3>> = Vec::with_capacity(rings);
        for (i, &u) in params.iter().enumerate() {
            let d = normalize(&spine.derivative(u, 1))
                .or_else(|| {
                    let (a, b) = (i.saturating_sub(1), (i + 1).min(rings - 1));
                    normalize(&sub(&points[b], &points[a]))
                })
                .or_else(|| tangents.last().copied())
                .unwrap_or([1.0, 0.0, 0.0]);
            tangents.push(d);
        }
        let frames = rotation_minimising_frames(&points, &tangents, closed);
        let mut vertices = Vec::with_capacity(rings * segments + 2);
        for (c, f) in points.iter().zip(&frames.frames) {
            for j in 0..segments {
                let (sin, cos) = (j as Real / segments as Real * std::f64::consts::TAU).sin_cos();
                let u = add_scaled(&scale(&f.r, cos), &f.s, sin);
                vertices.push(add_scaled(c, &u, radius));
            }
        }
        let v = |k: usize, j: usize| ((k % rings) * segments + j % segments) as u32;
        let mut triangles = Vec::new();
        let spans = if closed { rings } else { rings - 1 };
        for k in 0..spans {
            for j in 0..segments {
                triangles.push([v(k, j), v(k, j + 1), v(k + 1, j)]);
                triangles.push([v(k, j + 1), v(k + 1, j + 1), v(k + 1, j)]);
            }
        }
        if !closed {
            let start = vertices.len() as u32;
            vertices.push(points[0]);
            let end = vertices.len() as u32;
            vertices.push(points[rings - 1]);
            for j in 0..segments {
                triangles.push([start, v(0, j + 1), v(0, j)]);
                triangles.push([end, v(rings - 1, j), v(rings - 1, j + 1)]);
            }
        }
        Ok(TubeMesh {
            vertices,
            triangles,
            closed,
            closure_angle: frames.closure_angle,
        })
    }

    /// Unit normal of triangle `i` (zero for a degenerate one).
    pub fn triangle_normal(&self, i: usize) -> Point<3> {
        let [a, b, c] = self.triangles[i].map(|k| self.vertices[k as usize]);
        normalize(&cross(&sub(&b, &a), &sub(&c, &a))).unwrap_or([0.0; 3])
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::bspline::{fit, FitParams};
    use crate::point::{dist, dot};

    fn circle_spine() -> BSpline<3> {
        let pts: Vec<Point<3>> = (0..60)
            .map(|i| {
                let a = i as Real / 60.0 * std::f64::consts::TAU;
                [3.0 * a.cos(), 3.0 * a.sin(), 0.5 * (2.0 * a).sin()]
            })
            .collect();
        fit(
            &pts,
            &FitParams::default()
                .with_closed(true)
                .with_control_points(Some(30)),
        )
        .unwrap()
        .curve
    }

    #[test]
    fn closed_tube_has_no_caps_and_every_vertex_at_the_radius() {
        let spine = circle_spine();
        let m = TubeMesh::new(&spine, 0.4, 100, 12).unwrap();
        assert_eq!(m.vertices.len(), 1200);
        assert_eq!(m.triangles.len(), 2 * 1200);
        for v in &m.vertices {
            let (_, _, d) = spine.project(v);
            assert!((d - 0.4).abs() < 0.01, "{d}");
        }
        // Normals point away from the spine.
        for i in (0..m.triangles.len()).step_by(37) {
            let a = m.vertices[m.triangles[i][0] as usize];
            let (_, foot, _) = spine.project(&a);
            assert!(dot(&m.triangle_normal(i), &sub(&a, &foot)) > 0.0);
        }
        // No twist seam: the last ring's edges are as long as any other ring-to-ring edge.
        let seam = dist(&m.vertices[99 * 12], &m.vertices[0]);
        let inner = dist(&m.vertices[12], &m.vertices[0]);
        assert!(seam < 1.5 * inner, "{seam} vs {inner}");
    }

    #[test]
    fn open_tube_is_capped() {
        let pts: Vec<Point<3>> = (0..20).map(|i| [i as Real, 0.0, 0.0]).collect();
        let spine = fit(&pts, &FitParams::default()).unwrap().curve;
        let m = TubeMesh::new(&spine, 1.0, 10, 8).unwrap();
        assert_eq!(m.vertices.len(), 82);
        assert_eq!(m.triangles.len(), 2 * 9 * 8 + 2 * 8);
        // Each cap is a fan around the spine's end point.
        assert_eq!(m.vertices[80], spine.evaluate(spine.domain().0));
        assert!(m.triangles[144..].iter().all(|t| t[0] >= 80));
        assert!(TubeMesh::new(&spine, 1.0, 10, 2).is_err());
    }
}
