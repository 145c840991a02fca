//! Writers for triangle meshes (the rebuilt pipe, [`TubeMesh`]): Wavefront OBJ, ASCII PLY and
//! binary STL.
//!
//! OBJ and PLY share their comment, header and vertex lines with the point and polyline
//! writers (`write.rs`): the same shortest round-trip numbers, so a mesh's vertices read back
//! bit for bit. STL stores `f32`, as the format requires.

use std::io::{self, Write};
use std::path::Path;

use super::write::{comment_lines, ply_vertex_header, vertex_lines};
use crate::error::{Error, Result};
use crate::pipe::TubeMesh;

/// The mesh file formats.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum MeshFormat {
    /// Wavefront OBJ (`v` and `f` lines): [`write_mesh_obj`].
    Obj,
    /// ASCII PLY with a `face` element: [`write_mesh_ply`].
    Ply,
    /// Binary STL: [`write_mesh_stl`].
    Stl,
}

impl MeshFormat {
    /// The format for a path's extension (`.obj`, `.ply`, `.stl`, any case).
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] named `mesh` for another extension.
    pub fn from_path(path: &Path) -> Result<Self> {
        let ext = path
            .extension()
            .and_then(|e| e.to_str())
            .map(str::to_ascii_lowercase);
        match ext.as_deref() {
            Some("obj") => Ok(MeshFormat::Obj),
            Some("ply") => Ok(MeshFormat::Ply),
            Some("stl") => Ok(MeshFormat::Stl),
            _ => Err(Error::InvalidParameter {
                name: "mesh",
                value: path.display().to_string(),
                reason: "the mesh file must end in .obj, .ply or .stl".into(),
            }),
        }
    }

    /// Writes `mesh` in this format: [`write_mesh_obj`], [`write_mesh_ply`] or
    /// [`write_mesh_stl`].
    ///
    /// # Errors
    /// Any error of `w`; for STL also those of [`write_mesh_stl`].
    pub fn write(self, w: &mut dyn Write, mesh: &TubeMesh, comment: &str) -> io::Result<()> {
        match self {
            MeshFormat::Obj => write_mesh_obj(w, mesh, comment),
            MeshFormat::Ply => write_mesh_ply(w, mesh, comment),
            MeshFormat::Stl => write_mesh_stl(w, mesh, comment),
        }
    }
}

/// Writes a mesh as Wavefront OBJ: each line of `comment` as a `#` line, `v x y z` lines,
/// then `f a b c` with 1-based indices.
///
/// # Errors
/// Any error of `w`.
pub fn write_mesh_obj(w: &mut dyn Write, mesh: &TubeMesh, comment: &str) -> io::Result<()> {
    comment_lines(w, "#", comment)?;
    vertex_lines(w, "v ", &mesh.vertices)?;
    for [a, b, c] in &mesh.triangles {
        writeln!(w, "f {} {} {}", a + 1, b + 1, c + 1)?;
    }
    Ok(())
}

/// Writes a mesh as ASCII PLY: `double x y z` vertices and a `face` element with
/// `property list uchar int vertex_indices` (0-based); each line of `comment` becomes a
/// `comment` header line.
///
/// # Errors
/// Any error of `w`.
pub fn write_mesh_ply(w: &mut dyn Write, mesh: &TubeMesh, comment: &str) -> io::Result<()> {
    ply_vertex_header(w, mesh.vertices.len(), comment)?;
    writeln!(
        w,
        "element face {}\nproperty list uchar int vertex_indices\nend_header",
        mesh.triangles.len()
    )?;
    vertex_lines(w, "", &mesh.vertices)?;
    for [a, b, c] in &mesh.triangles {
        writeln!(w, "3 {a} {b} {c}")?;
    }
    Ok(())
}

/// Writes a mesh as binary STL: an 80-byte header (`binary STL: ` and the start of
/// `comment`, zero padded), the little-endian `u32` triangle count, then per triangle its
/// unit normal ([`TubeMesh::triangle_normal`]) and three vertices as `f32` and a zero `u16`
/// attribute (50 bytes).
///
/// # Errors
/// Any error of `w`; [`io::ErrorKind::InvalidInput`] for more than `u32::MAX` triangles.
pub fn write_mesh_stl(w: &mut dyn Write, mesh: &TubeMesh, comment: &str) -> io::Result<()> {
    let mut header = [0u8; 80];
    // "solid" at the start would make some readers take the file for ASCII STL.
    let text = format!("binary STL: {comment}");
    let bytes = text.as_bytes();
    let n = bytes.len().min(80);
    header[..n].copy_from_slice(&bytes[..n]);
    w.write_all(&header)?;
    let count = u32::try_from(mesh.triangles.len())
        .map_err(|_| io::Error::new(io::ErrorKind::InvalidInput, "too many triangles"))?;
    w.write_all(&count.to_le_bytes())?;
    for (i, tri) in mesh.triangles.iter().enumerate() {
        let mut rec = Vec::with_capacity(50);
        let normal = mesh.triangle_normal(i);
        for p in std::iter::once(normal).chain(tri.iter().map(|&k| mesh.vertices[k as usize])) {
            for c in p {
                rec.extend_from_slice(&(c as f32).to_le_bytes());
            }
        }
        rec.extend_from_slice(&0u16.to_le_bytes());
        w.write_all(&rec)?;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    /// One triangle in the `z = 0` plane, counter-clockwise seen from `+z`.
    fn triangle() -> TubeMesh {
        TubeMesh {
            vertices: vec![[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 0.5, 0.0]],
            triangles: vec![[0, 1, 2]],
            closed: false,
            closure_angle: 0.0,
        }
    }

    fn written(format: MeshFormat, comment: &str) -> Vec<u8> {
        let mut b = Vec::new();
        format.write(&mut b, &triangle(), comment).unwrap();
        b
    }

    #[test]
    fn obj_and_ply_lines() {
        assert_eq!(
            String::from_utf8(written(MeshFormat::Obj, "a\nb")).unwrap(),
            "# a\n# b\nv 0.0 0.0 0.0\nv 1.0 0.0 0.0\nv 0.0 0.5 0.0\nf 1 2 3\n"
        );
        assert_eq!(
            String::from_utf8(written(MeshFormat::Ply, "pipe")).unwrap(),
            "ply\nformat ascii 1.0\ncomment pipe\nelement vertex 3\nproperty double x\n\
             property double y\nproperty double z\nelement face 1\n\
             property list uchar int vertex_indices\nend_header\n\
             0.0 0.0 0.0\n1.0 0.0 0.0\n0.0 0.5 0.0\n3 0 1 2\n"
        );
    }

    #[test]
    fn stl_has_a_header_a_count_and_fifty_bytes_a_triangle() {
        let b = written(MeshFormat::Stl, "test");
        assert_eq!(b.len(), 84 + 50);
        assert!(b.starts_with(b"binary STL: test\0"));
        assert_eq!(u32::from_le_bytes(b[80..84].try_into().unwrap()), 1);
        let f = |k: usize| f32::from_le_bytes(b[84 + 4 * k..88 + 4 * k].try_into().unwrap());
        assert_eq!([f(0), f(1), f(2)], [0.0, 0.0, 1.0]);
        assert_eq!([f(6), f(7), f(8), f(10)], [1.0, 0.0, 0.0, 0.5]);
        assert_eq!(&b[132..134], &[0, 0]);
        // A long comment is cut at 80 bytes.
        assert_eq!(written(MeshFormat::Stl, &"x".repeat(200)).len(), 134);
    }

    #[test]
    fn format_by_extension() {
        assert_eq!(
            MeshFormat::from_path(Path::new("a.STL")).unwrap(),
            MeshFormat::Stl
        );
        assert_eq!(
            MeshFormat::from_path(Path::new("d/a.obj")).unwrap(),
            MeshFormat::Obj
        );
        assert!(MeshFormat::from_path(Path::new("a.off")).is_err());
        assert!(MeshFormat::from_path(Path::new("ply")).is_err());
    }
}
