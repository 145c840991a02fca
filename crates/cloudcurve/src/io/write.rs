//! Writers for points and polylines: XYZ, ASCII PLY, OBJ and CSV (and the lines the mesh
//! writers share with them).
//!
//! Numbers are written with Rust's shortest round-trip formatting (`{:?}` of `f64`: `0.1`,
//! `1.0`, `1e-17`), so reading a written file gives back the same bits. Each writer takes
//! `&mut dyn Write` and is meant to run inside [`write_atomic`](super::write_atomic), which
//! buffers; `D` must be 2 or 3 (checked at compile time).

use std::io::{self, Write};

use crate::point::{Point, Real};

/// Fails to compile for a dimension the formats cannot hold.
const fn assert_2d_or_3d<const D: usize>() {
    assert!(D == 2 || D == 3, "point writers take 2D or 3D points");
}

/// `p` as 3D coordinates, `z = 0` for 2D.
fn xyz<const D: usize>(p: &Point<D>) -> [Real; 3] {
    [p[0], p[1], p.get(2).copied().unwrap_or(0.0)]
}

/// One `PREFIX line` per line of `comment`; nothing for an empty comment.
pub(super) fn comment_lines(w: &mut dyn Write, prefix: &str, comment: &str) -> io::Result<()> {
    for line in comment.lines() {
        writeln!(w, "{prefix} {line}")?;
    }
    Ok(())
}

/// The PLY header up to and including the vertex properties.
pub(super) fn ply_vertex_header(
    w: &mut dyn Write,
    vertices: usize,
    comment: &str,
) -> io::Result<()> {
    writeln!(w, "ply\nformat ascii 1.0")?;
    comment_lines(w, "comment", comment)?;
    writeln!(
        w,
        "element vertex {vertices}\nproperty double x\nproperty double y\nproperty double z"
    )
}

/// One `PREFIXx y z` line a point (`z = 0` for 2D): PLY `vertex` rows with an empty
/// prefix, OBJ `v` lines with `"v "`.
pub(super) fn vertex_lines<const D: usize>(
    w: &mut dyn Write,
    prefix: &str,
    points: &[Point<D>],
) -> io::Result<()> {
    for p in points {
        let [x, y, z] = xyz(p);
        writeln!(w, "{prefix}{x:?} {y:?} {z:?}")?;
    }
    Ok(())
}

/// The polyline's edges as 0-based index pairs: `n − 1` for an open polyline, `n` for a
/// closed one (closing only with at least 3 points).
fn edges(n: usize, closed: bool) -> impl Iterator<Item = (usize, usize)> {
    let close = closed && n >= 3;
    (1..n).map(|i| (i - 1, i)).chain(close.then(|| (n - 1, 0)))
}

/// Writes points as text, one `x y [z]` row each (readable by [`read_points`](super::read_points)
/// as `.xyz`).
///
/// Other dimensions than 2 and 3 do not compile:
/// ```compile_fail
/// cloudcurve::io::write_points_xyz(&mut Vec::new(), &[[1.0, 2.0, 3.0, 4.0]]).unwrap();
/// ```
///
/// # Errors
/// Any error of `w`.
pub fn write_points_xyz<const D: usize>(w: &mut dyn Write, points: &[Point<D>]) -> io::Result<()> {
    const { assert_2d_or_3d::<D>() };
    for p in points {
        for (k, c) in p.iter().enumerate() {
            if k > 0 {
                w.write_all(b" ")?;
            }
            write!(w, "{c:?}")?;
        }
        w.write_all(b"\n")?;
    }
    Ok(())
}

/// Writes points as an ASCII PLY `vertex` element with `double` `x y z` (`z = 0` for 2D).
///
/// Each line of `comment` becomes a `comment` header line.
///
/// # Errors
/// Any error of `w`.
pub fn write_points_ply<const D: usize>(
    w: &mut dyn Write,
    points: &[Point<D>],
    comment: &str,
) -> io::Result<()> {
    const { assert_2d_or_3d::<D>() };
    ply_vertex_header(w, points.len(), comment)?;
    writeln!(w, "end_header")?;
    vertex_lines(w, "", points)
}

/// Writes a polyline as ASCII PLY: the vertices, then an `edge` element with `int vertex1`
/// and `int vertex2` (0-based), as MeshLab and CloudCompare read line sets.
///
/// A closed polyline (with at least 3 points) gets an edge from the last point back to the
/// first. Each line of `comment` becomes a `comment` header line.
///
/// # Errors
/// Any error of `w`.
pub fn write_polyline_ply<const D: usize>(
    w: &mut dyn Write,
    points: &[Point<D>],
    closed: bool,
    comment: &str,
) -> io::Result<()> {
    const { assert_2d_or_3d::<D>() };
    ply_vertex_header(w, points.len(), comment)?;
    let count = edges(points.len(), closed).count();
    writeln!(
        w,
        "element edge {count}\nproperty int vertex1\nproperty int vertex2\nend_header"
    )?;
    vertex_lines(w, "", points)?;
    for (a, b) in edges(points.len(), closed) {
        writeln!(w, "{a} {b}")?;
    }
    Ok(())
}

/// Writes several polylines into one ASCII PLY file: all their vertices (polyline after
/// polyline), then one `edge` element with each polyline's edges (0-based indices into the
/// common vertex list), as [`write_polyline_ply`] writes one (the same bytes for a single
/// polyline).
///
/// Each polyline is `(points, closed)`; a closed one (with at least 3 points) gets an edge
/// from its last point back to its first. Each line of `comment` becomes a `comment` header
/// line.
///
/// # Errors
/// Any error of `w`.
pub fn write_polylines_ply<const D: usize>(
    w: &mut dyn Write,
    polylines: &[(&[Point<D>], bool)],
    comment: &str,
) -> io::Result<()> {
    const { assert_2d_or_3d::<D>() };
    let vertices: usize = polylines.iter().map(|(p, _)| p.len()).sum();
    ply_vertex_header(w, vertices, comment)?;
    let count: usize = polylines
        .iter()
        .map(|&(p, closed)| edges(p.len(), closed).count())
        .sum();
    writeln!(
        w,
        "element edge {count}\nproperty int vertex1\nproperty int vertex2\nend_header"
    )?;
    for (p, _) in polylines {
        vertex_lines(w, "", p)?;
    }
    let mut offset = 0;
    for &(p, closed) in polylines {
        for (a, b) in edges(p.len(), closed) {
            writeln!(w, "{} {}", offset + a, offset + b)?;
        }
        offset += p.len();
    }
    Ok(())
}

/// Writes a polyline as Wavefront OBJ: one `v x y z` line a point (`z = 0` for 2D) and one
/// `l` line through all of them (1-based), repeating the first index when `closed` (with
/// at least 3 points). Fewer than 2 points give no `l` line.
///
/// Each line of `comment` becomes a `#` line at the top.
///
/// # Errors
/// Any error of `w`.
pub fn write_polyline_obj<const D: usize>(
    w: &mut dyn Write,
    points: &[Point<D>],
    closed: bool,
    comment: &str,
) -> io::Result<()> {
    const { assert_2d_or_3d::<D>() };
    comment_lines(w, "#", comment)?;
    vertex_lines(w, "v ", points)?;
    if points.len() >= 2 {
        w.write_all(b"l")?;
        for i in 1..=points.len() {
            write!(w, " {i}")?;
        }
        if closed && points.len() >= 3 {
            w.write_all(b" 1")?;
        }
        w.write_all(b"\n")?;
    }
    Ok(())
}

/// Writes curve samples as CSV with a header line `x,y[,z][,u]`, `u` being the curve
/// parameter of each sample when `parameters` is given.
///
/// # Errors
/// [`io::ErrorKind::InvalidInput`] (before writing anything) when `parameters` does not
/// have one value a point; otherwise any error of `w`.
pub fn write_samples_csv<const D: usize>(
    w: &mut dyn Write,
    points: &[Point<D>],
    parameters: Option<&[Real]>,
) -> io::Result<()> {
    const { assert_2d_or_3d::<D>() };
    if let Some(u) = parameters {
        if u.len() != points.len() {
            return Err(io::Error::new(
                io::ErrorKind::InvalidInput,
                format!("{} curve parameters for {} samples", u.len(), points.len()),
            ));
        }
    }
    w.write_all(if D == 2 { b"x,y" } else { b"x,y,z" })?;
    w.write_all(if parameters.is_some() { b",u\n" } else { b"\n" })?;
    for (i, p) in points.iter().enumerate() {
        for (k, c) in p.iter().enumerate() {
            if k > 0 {
                w.write_all(b",")?;
            }
            write!(w, "{c:?}")?;
        }
        if let Some(u) = parameters.and_then(|u| u.get(i)) {
            write!(w, ",{u:?}")?;
        }
        w.write_all(b"\n")?;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn text(f: impl FnOnce(&mut dyn Write) -> io::Result<()>) -> String {
        let mut out = Vec::new();
        f(&mut out).unwrap();
        String::from_utf8(out).unwrap()
    }

    #[test]
    fn xyz_rows() {
        assert_eq!(
            text(|w| write_points_xyz(w, &[[1.0, 0.5], [-2.0, 1e-20]])),
            "1.0 0.5\n-2.0 1e-20\n"
        );
        assert_eq!(text(|w| write_points_xyz::<3>(w, &[])), "");
    }

    #[test]
    fn ply_points_2d_get_zero_z_and_comments() {
        assert_eq!(
            text(|w| write_points_ply(w, &[[1.0, 2.0]], "made by\ncloudcurve")),
            "ply\nformat ascii 1.0\ncomment made by\ncomment cloudcurve\nelement vertex 1\n\
             property double x\nproperty double y\nproperty double z\nend_header\n1.0 2.0 0.0\n"
        );
    }

    #[test]
    fn ply_polylines_share_one_vertex_list() {
        let open: [[Real; 2]; 2] = [[0.0, 0.0], [1.0, 0.5]];
        let triangle = [[2.0, 0.0], [3.0, 0.0], [3.0, 1.0]];
        assert_eq!(
            text(|w| write_polylines_ply(w, &[(&open, false), (&triangle, true)], "two")),
            "ply\nformat ascii 1.0\ncomment two\nelement vertex 5\nproperty double x\n\
             property double y\nproperty double z\nelement edge 4\nproperty int vertex1\n\
             property int vertex2\nend_header\n0.0 0.0 0.0\n1.0 0.5 0.0\n2.0 0.0 0.0\n\
             3.0 0.0 0.0\n3.0 1.0 0.0\n0 1\n2 3\n3 4\n4 2\n"
        );
        let one = text(|w| write_polyline_ply(w, &triangle, true, "c"));
        assert_eq!(
            text(|w| write_polylines_ply(w, &[(&triangle, true)], "c")),
            one
        );
    }

    #[test]
    fn ply_polyline_open_and_closed() {
        let square = [[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [1.0, 1.0, 0.0]];
        let open = text(|w| write_polyline_ply(w, &square, false, ""));
        assert!(open.contains("element vertex 3\n"));
        assert!(open
            .contains("element edge 2\nproperty int vertex1\nproperty int vertex2\nend_header\n"));
        assert!(open.ends_with("1.0 1.0 0.0\n0 1\n1 2\n"));
        let closed = text(|w| write_polyline_ply(w, &square, true, ""));
        assert!(closed.contains("element edge 3\n") && closed.ends_with("1 2\n2 0\n"));
        let single = text(|w| write_polyline_ply(w, &square[..1], true, ""));
        assert!(single.contains("element edge 0\n"));
    }

    #[test]
    fn ply_polyline_reads_back_as_points() {
        let pts = [[0.0, 1.0], [2.0, 3.0], [4.0, 5.0]];
        let bytes = text(|w| write_polyline_ply(w, &pts, true, "x"));
        let t =
            super::super::read_points_from(bytes.as_bytes(), super::super::Format::Ply, "p.ply")
                .unwrap();
        assert_eq!(
            t.points::<3>(),
            [[0.0, 1.0, 0.0], [2.0, 3.0, 0.0], [4.0, 5.0, 0.0]]
        );
    }

    #[test]
    fn obj_polyline_open_closed_and_degenerate() {
        let pts = [[0.0, 0.0], [1.0, 0.0], [1.0, 1.0]];
        assert_eq!(
            text(|w| write_polyline_obj(w, &pts, false, "spine")),
            "# spine\nv 0.0 0.0 0.0\nv 1.0 0.0 0.0\nv 1.0 1.0 0.0\nl 1 2 3\n"
        );
        assert!(text(|w| write_polyline_obj(w, &pts, true, "")).ends_with("l 1 2 3 1\n"));
        assert_eq!(
            text(|w| write_polyline_obj(w, &pts[..1], true, "")),
            "v 0.0 0.0 0.0\n"
        );
    }

    #[test]
    fn csv_with_and_without_parameters() {
        assert_eq!(
            text(|w| write_samples_csv(w, &[[1.0, 2.0, 3.0]], None)),
            "x,y,z\n1.0,2.0,3.0\n"
        );
        assert_eq!(
            text(|w| write_samples_csv(w, &[[1.0, 2.0], [3.0, 4.0]], Some(&[0.0, 1.0]))),
            "x,y,u\n1.0,2.0,0.0\n3.0,4.0,1.0\n"
        );
        let mut out = Vec::new();
        let e = write_samples_csv(&mut out, &[[1.0, 2.0]], Some(&[])).unwrap_err();
        assert_eq!(e.kind(), io::ErrorKind::InvalidInput);
        assert!(out.is_empty());
    }
}
