//! The rebuilt surface: the profile swept by the motion, as a triangle mesh.

use super::{Kind, Revolve};
use crate::error::{Error, Result};
use crate::pipe::TubeMesh;
use crate::point::{Point, Real};
use std::f64::consts::TAU;

/// Most profile vertices in a mesh (the profile's samples are thinned evenly to this).
pub const MAX_PROFILE_VERTICES: usize = 200;

impl Revolve {
    /// The rebuilt surface as a triangle mesh: the profile's samples (at most
    /// [`MAX_PROFILE_VERTICES`]) swept over [`Revolve::sweep`] with `segments` steps per turn.
    ///
    /// A surface of revolution is swept once round and joined without a seam; a closed
    /// profile then gives a closed (watertight) mesh, and an open profile whose end lies on
    /// the axis ([`Revolve::ends_on_axis`]) is closed there by a fan to a vertex on the axis,
    /// so a profile with both ends on the axis (a closed bottle) is watertight too. A helical
    /// surface is swept over the points' angles (its ends are open). `TubeMesh::closed` says
    /// whether the mesh is watertight; its `closure_angle` is 0.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] for `segments < 3` or more than `u32::MAX` vertices.
    pub fn mesh(&self, segments: usize) -> Result<TubeMesh> {
        if segments < 3 {
            return Err(Error::InvalidParameter {
                name: "segments",
                value: segments.to_string(),
                reason: "at least 3".into(),
            });
        }
        let samples = &self.profile.curve.samples;
        let closed_profile = self.profile.curve.closed;
        let step = samples.len().div_ceil(MAX_PROFILE_VERTICES).max(1);
        let mut profile: Vec<Point<2>> = samples.iter().step_by(step).copied().collect();
        if !closed_profile {
            if let Some(&last) = samples.last() {
                if profile.last() != Some(&last) {
                    profile.push(last);
                }
            }
        }
        let h = self.half_plane();
        let (start, end) = (self.sweep[0], self.sweep[1]);
        let full_turn = self.kind == Kind::Revolution;
        let rings = if full_turn {
            segments
        } else {
            ((end - start) / TAU * segments as Real).ceil().max(1.0) as usize + 1
        };
        let m = profile.len();
        let count = rings * m + 2;
        if count > u32::MAX as usize {
            return Err(Error::InvalidParameter {
                name: "segments",
                value: segments.to_string(),
                reason: "the mesh would have more than 2³² vertices".into(),
            });
        }
        let mut vertices = Vec::with_capacity(count);
        for r in 0..rings {
            let theta = if full_turn {
                TAU * r as Real / rings as Real
            } else {
                start + (end - start) * r as Real / (rings - 1) as Real
            };
            for p in &profile {
                vertices.push(h.point_at(p[0], p[1], theta));
            }
        }
        let id = |r: usize, j: usize| (r * m + j) as u32;
        let mut triangles = Vec::new();
        let ring_pairs = if full_turn { rings } else { rings - 1 };
        let profile_pairs = if closed_profile { m } else { m - 1 };
        for r in 0..ring_pairs {
            let r2 = (r + 1) % rings;
            for j in 0..profile_pairs {
                let j2 = (j + 1) % m;
                triangles.push([id(r, j), id(r2, j), id(r2, j2)]);
                triangles.push([id(r, j), id(r2, j2), id(r, j2)]);
            }
        }
        let mut watertight = full_turn && closed_profile;
        if full_turn && !closed_profile {
            for (end_index, on_axis) in self.ends_on_axis.iter().enumerate() {
                if !on_axis {
                    continue;
                }
                let j = if end_index == 0 { 0 } else { m - 1 };
                let centre = vertices.len() as u32;
                vertices.push(h.point_at(0.0, profile[j][1], 0.0));
                for r in 0..rings {
                    let r2 = (r + 1) % rings;
                    if end_index == 0 {
                        triangles.push([centre, id(r2, j), id(r, j)]);
                    } else {
                        triangles.push([centre, id(r, j), id(r2, j)]);
                    }
                }
            }
            watertight = self.ends_on_axis == [true, true];
        }
        // Winding: outward for a closed profile swept counter-clockwise in (ρ, z).
        if closed_profile && signed_area(&profile) < 0.0 {
            for t in &mut triangles {
                t.swap(1, 2);
            }
        }
        Ok(TubeMesh {
            vertices,
            triangles,
            closed: watertight,
            closure_angle: 0.0,
        })
    }
}

/// Twice the signed area of a closed polygon (positive counter-clockwise).
fn signed_area(p: &[Point<2>]) -> Real {
    let n = p.len();
    (0..n)
        .map(|i| {
            let (a, b) = (p[i], p[(i + 1) % n]);
            a[0] * b[1] - a[1] * b[0]
        })
        .sum()
}

/// `width` and `height` of a rendered SVG document (its root element's attributes).
#[cfg(feature = "plot")]
fn svg_size(svg: &str) -> (Real, Real) {
    let head = &svg[..svg.find('>').unwrap_or(svg.len())];
    let attr = |name: &str| {
        head.find(&format!(" {name}=\""))
            .and_then(|i| {
                let rest = &head[i + name.len() + 3..];
                rest[..rest.find('"')?].parse::<Real>().ok()
            })
            .unwrap_or(0.0)
    };
    (attr("width"), attr("height"))
}

#[cfg(feature = "plot")]
impl Revolve {
    /// An SVG figure of the result: on top the half-plane cloud `(ρ, z)` with the fitted
    /// profile (the paper's Fig. 1(b)); below, the rebuilt surface (a wireframe of meridians
    /// and parallels) over a sample of the input points, in three orthographic views and an
    /// isometric one. The two panels are nested `<svg>` documents of one file.
    pub fn figure_svg(&self, title: &str) -> String {
        let kind = match self.kind {
            Kind::Revolution => "surface of revolution".to_string(),
            Kind::Helical => format!("helical surface, pitch {:.6} per radian", self.pitch),
        };
        let subtitle = format!(
            "{} points · {kind} · scanned {:.0}° about the axis · profile {} with {} control points · surface error mean {:.5}, max {:.5}",
            self.profile_cloud.len(),
            self.angular_coverage.to_degrees(),
            if self.profile.curve.closed { "closed" } else { "open" },
            self.profile.curve.params.control_points,
            self.surface_error.mean,
            self.surface_error.max,
        );
        let step = self.profile_cloud.len().div_ceil(6_000).max(1);
        let cloud: Vec<Point<2>> = self.profile_cloud.iter().step_by(step).copied().collect();
        let top = crate::plot::Figure::new(format!(
            "{title}: (a) the points in the half-plane (ρ, z) and the profile"
        ))
        .with_subtitle(subtitle)
        .with_input(&cloud)
        .with_curve(&self.profile.curve.samples)
        .with_closed(self.profile.curve.closed);
        let top = crate::plot::render_svg(&top);
        // The wireframe: 12 meridians (per turn) and 8 parallels.
        let h = self.half_plane();
        let samples = &self.profile.curve.samples;
        let (start, end) = (self.sweep[0], self.sweep[1]);
        let turns = ((end - start) / TAU).max(1e-9);
        let meridians = (12.0 * turns).ceil().clamp(1.0, 120.0) as usize;
        let mut lines: Vec<Vec<Point<3>>> = Vec::new();
        for k in 0..meridians {
            let theta = start + (end - start) * k as Real / meridians as Real;
            lines.push(
                samples
                    .iter()
                    .map(|p| h.point_at(p[0], p[1], theta))
                    .collect(),
            );
        }
        let along = (48.0 * turns).ceil().clamp(16.0, 1024.0) as usize;
        for j in 0..8 {
            let p = samples[(j * (samples.len() - 1)) / 7];
            lines.push(
                (0..=along)
                    .map(|i| {
                        h.point_at(
                            p[0],
                            p[1],
                            start + (end - start) * i as Real / along as Real,
                        )
                    })
                    .collect(),
            );
        }
        let points: Vec<Point<3>> = {
            let mapped = &self.profile_cloud;
            let step = mapped.len().div_ceil(3_000).max(1);
            mapped
                .iter()
                .zip(&self.angles)
                .step_by(step)
                .map(|(u, &t)| h.point_at(u[0], u[1], t))
                .collect()
        };
        let curves = lines
            .iter()
            .map(|l| crate::plot::PlotCurve {
                samples: l,
                closed: false,
            })
            .collect();
        let bottom = crate::plot::Figure::new(format!("{title}: (b) the rebuilt surface"))
            .with_subtitle(format!(
                "axis through ({:.4}, {:.4}, {:.4}) along ({:.4}, {:.4}, {:.4})",
                self.axis_point[0],
                self.axis_point[1],
                self.axis_point[2],
                self.axis_direction[0],
                self.axis_direction[1],
                self.axis_direction[2]
            ))
            .with_input(&points)
            .with_curves(curves);
        let bottom = crate::plot::render_svg(&bottom);
        let (w1, h1) = svg_size(&top);
        let (w2, h2) = svg_size(&bottom);
        let (w, hh) = (w1.max(w2), h1 + h2);
        format!(
            "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{w}\" height=\"{hh}\" viewBox=\"0 0 {w} {hh}\">\n<title>{}</title>\n<svg x=\"0\" y=\"0\"{}\n<svg x=\"0\" y=\"{h1}\"{}\n</svg>\n",
            xml_escape(title),
            &top[4..],
            &bottom[4..]
        )
    }
}

#[cfg(feature = "plot")]
fn xml_escape(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
}
