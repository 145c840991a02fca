//! Reading point clouds and writing results (cargo feature `io`, on by default).
//!
//! # Input (docs/METHOD.md §4.1)
//! - text: `.xyz`, `.txt`, `.csv`, `.asc`, `.pts` — 2, 3 or 6 numeric columns
//!   (`x y`, `x y z`, `x y z nx ny nz`), separated by whitespace, `,` or `;`, with `#`
//!   comments and one optional header line (rules in [`read_points_from`]);
//! - PLY: ASCII, binary little endian and binary big endian, element `vertex` with `x y`,
//!   optional `z`, optional `nx ny nz` (see the `ply` module source for why this is not
//!   read through `ply-rs-bw`);
//! - LAS/LAZ: `.las`, `.laz` — ASPRS LAS 1.0–1.4, LASzip compressed or not, the file's
//!   scale and offset applied, optionally only some classes ([`ReadOptions::classes`]; see
//!   the `las` module source for the checks made before decoding);
//! - `-`: standard input, PLY when it starts with the `ply` magic line, LAS/LAZ when it
//!   starts with `LASF`, text otherwise.
//!
//! Every failure is a [`ReadError`] that prints as one line naming the file and, where there
//! is one, the line: `cloud.xyz:12: column 3: "1.2.3" is not a number`. No input bytes make
//! a reader panic, and memory stays bounded by the input: lines are refused past
//! [`MAX_LINE_BYTES`] before they are held whole, and PLY header counts are checked against
//! the file size and [`DEFAULT_MAX_POINTS`] before anything is allocated from them.
//!
//! # Output
//! [`write_atomic`] writes any file through a temporary file and a rename, so a reader never
//! sees a half-written file ([`write_files_atomic`]: several files, all or none). The
//! `write_*` functions format points and polylines as XYZ, PLY, OBJ and CSV, and triangle
//! meshes (the rebuilt pipe, [`TubeMesh`]) as OBJ, PLY and binary STL ([`MeshFormat`]), into
//! any [`std::io::Write`]:
//!
//! ```no_run
//! use cloudcurve::io::{write_atomic, write_polyline_ply};
//! let polyline = [[0.0, 0.0], [1.0, 0.5], [2.0, 0.0]];
//! write_atomic("curve.ply".as_ref(), |w| write_polyline_ply(w, &polyline, false, "cloudcurve"))?;
//! # Ok::<(), cloudcurve::Error>(())
//! ```
//!
//! # CAD curves
//! [`write_dxf`] (DXF R2000 `SPLINE`), [`write_iges`] (IGES 5.3 entity 126) and
//! [`write_step`] (STEP AP214 `B_SPLINE_CURVE_WITH_KNOTS`) write a [`BSpline`] with its
//! degree, knots and control points at full precision; [`CurveFormat`] picks one by
//! extension. All three write the curve's [`clamped_form`], so that a closed (periodic)
//! curve is evaluated by every reader exactly as [`BSpline::evaluate`] does:
//!
//! ```no_run
//! use cloudcurve::bspline::{fit, FitParams};
//! use cloudcurve::io::{write_atomic, CadHeader, CurveFormat};
//! let points: Vec<[f64; 3]> = (0..100).map(|i| {
//!     let a = i as f64 * 0.1;
//!     [a.cos(), a.sin(), 0.1 * a]
//! }).collect();
//! let curve = fit(&points, &FitParams::default())?.curve;
//! let path = std::path::Path::new("helix.igs");
//! let format = CurveFormat::from_path(path)?;
//! write_atomic(path, |w| format.write(w, &curve, &CadHeader::new("helix.igs")))?;
//! # Ok::<(), cloudcurve::Error>(())
//! ```
//!
//! # CAD surfaces
//! [`write_swept_iges`] and [`write_swept_step`] write a [`SweptProfile`], a profile curve
//! swept by a rotation or a screw motion about an axis: a surface of revolution exactly (IGES
//! entity 120 of a line 110 and a curve 126; STEP `SURFACE_OF_REVOLUTION`), a helical surface
//! as its [`helical_bspline_surface`] within [`SWEPT_SURFACE_TOLERANCE`] of the largest
//! radius (IGES entity 128; STEP `B_SPLINE_SURFACE_WITH_KNOTS`).
//!
//! [`BSpline`]: crate::bspline::BSpline
//! [`TubeMesh`]: crate::pipe::TubeMesh
//! [`BSpline::evaluate`]: crate::bspline::BSpline::evaluate

mod atomic_write;
mod cad;
mod dxf;
mod error;
pub mod graph_json;
mod iges;
mod json_parts;
mod las;
mod lines;
mod mesh;
pub mod pipe_json;
mod ply;
pub mod result_json;
pub mod revolve_json;
mod step;
mod surface_cad;
mod swc;
mod write;
mod xyz;

use std::fs::File;
use std::io::{self, BufRead, BufReader, Cursor, Read};
use std::path::Path;

use crate::point::{points_from_flat, Point, Real};

pub use atomic_write::{stop_writes, write_atomic, write_files_atomic};
pub use cad::{clamped_form, CadHeader, CurveFormat, CURVE_EXTENSIONS};
pub use dxf::{write_dxf, write_dxf_curves};
pub use error::{ReadError, ReadErrorKind};
pub use iges::{write_iges, write_iges_curves};
pub use mesh::{write_mesh_obj, write_mesh_ply, write_mesh_stl, MeshFormat};
pub use step::{write_step, write_step_curves};
pub use surface_cad::{
    helical_bspline_surface, write_swept_iges, write_swept_step, BSplineSurface, SweptProfile,
    SWEPT_SURFACE_TOLERANCE,
};
pub use swc::{write_graph_swc, write_swc, SwcCurve};
pub use write::{
    write_points_ply, write_points_xyz, write_polyline_obj, write_polyline_ply,
    write_polylines_ply, write_samples_csv,
};

/// The default for [`ReadOptions::max_points`]: 50 million points (1.2 GB of 3D
/// coordinates), far above the paper's clouds, well below what would exhaust memory.
pub const DEFAULT_MAX_POINTS: usize = 50_000_000;

/// The default for [`ReadOptions::max_line_bytes`]: 1 MiB. A point row is tens of bytes; a
/// longer line means the file is not what its name says.
pub const MAX_LINE_BYTES: usize = 1 << 20;

/// Extensions the readers know (lower case, without the dot) and their format.
pub(crate) const KNOWN_EXTENSIONS: [(&str, Format); 8] = [
    ("xyz", Format::Text),
    ("txt", Format::Text),
    ("csv", Format::Text),
    ("asc", Format::Text),
    ("pts", Format::Text),
    ("ply", Format::Ply),
    ("las", Format::Las),
    ("laz", Format::Las),
];

/// The name errors use for standard input.
const STDIN_NAME: &str = "<stdin>";

/// A point file format.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Format {
    /// Columns of numbers: `.xyz`, `.txt`, `.csv`, `.asc`, `.pts`.
    Text,
    /// The Stanford polygon format `.ply`, ASCII or binary.
    Ply,
    /// The ASPRS lidar format `.las`, or `.laz` (LASzip compressed).
    Las,
}

/// The format of `path`, from its extension (case-insensitive).
///
/// `-` (standard input) has no extension: [`read_points`] tells its format from the content
/// instead, with [`sniff_format`].
///
/// # Errors
/// [`ReadErrorKind::IsDirectory`] for a directory, [`ReadErrorKind::UnknownExtension`]
/// naming the extension, or [`ReadErrorKind::NoExtension`]; both list the known extensions.
pub fn format_for_path(path: &Path) -> Result<Format, ReadError> {
    let name = path.display().to_string();
    if path.is_dir() {
        return Err(ReadError::new(&name, ReadErrorKind::IsDirectory));
    }
    let Some(extension) = path.extension() else {
        return Err(ReadError::new(&name, ReadErrorKind::NoExtension));
    };
    let extension = extension.to_string_lossy();
    KNOWN_EXTENSIONS
        .iter()
        .find(|(known, _)| extension.eq_ignore_ascii_case(known))
        .map(|&(_, format)| format)
        .ok_or_else(|| {
            let extension = error::shorten(&extension);
            ReadError::new(&name, ReadErrorKind::UnknownExtension { extension })
        })
}

/// The format of a stream from its first bytes: [`Format::Ply`] when they are the `ply`
/// magic line (`ply\n` or `ply\r\n`), [`Format::Las`] when they are `LASF`,
/// [`Format::Text`] otherwise.
///
/// Four bytes are enough to decide.
pub fn sniff_format(prefix: &[u8]) -> Format {
    match prefix {
        [b'p', b'l', b'y', b'\n' | b'\r', ..] | [b'p', b'l', b'y'] => Format::Ply,
        [b'L', b'A', b'S', b'F', ..] => Format::Las,
        _ => Format::Text,
    }
}

/// Limits of the readers.
///
/// ```
/// use cloudcurve::io::ReadOptions;
/// let options = ReadOptions::default().with_max_points(1_000);
/// assert_eq!(options.max_points, 1_000);
/// ```
#[derive(Debug, Clone, PartialEq, Eq)]
#[non_exhaustive]
pub struct ReadOptions {
    /// Most points a file may hold; more is an error. Default [`DEFAULT_MAX_POINTS`].
    pub max_points: usize,
    /// Longest line (text rows, PLY header and ASCII rows) in bytes. Default
    /// [`MAX_LINE_BYTES`].
    pub max_line_bytes: usize,
    /// LAS/LAZ input: keep only the points of these ASPRS classes (e.g. `[14]`, wire
    /// conductors); `None` (the default) keeps every point. Other formats have no classes:
    /// setting this for them is [`ReadErrorKind::ClassesWithoutLas`].
    pub classes: Option<Vec<u8>>,
}

impl Default for ReadOptions {
    fn default() -> Self {
        ReadOptions {
            max_points: DEFAULT_MAX_POINTS,
            max_line_bytes: MAX_LINE_BYTES,
            classes: None,
        }
    }
}

impl ReadOptions {
    /// Sets [`max_points`](Self::max_points).
    pub fn with_max_points(mut self, max_points: usize) -> Self {
        self.max_points = max_points;
        self
    }

    /// Sets [`max_line_bytes`](Self::max_line_bytes).
    pub fn with_max_line_bytes(mut self, max_line_bytes: usize) -> Self {
        self.max_line_bytes = max_line_bytes;
        self
    }

    /// Sets [`classes`](Self::classes).
    pub fn with_classes(mut self, classes: Option<Vec<u8>>) -> Self {
        self.classes = classes;
        self
    }
}

/// Points read from a file, with the dimension the file has (known only at run time).
#[derive(Debug, Clone, PartialEq)]
pub struct PointTable {
    /// 2 or 3.
    pub dimension: usize,
    /// Coordinates, row-major, `dimension` values a point.
    pub coords: Vec<Real>,
    /// One normal a point, as read (not normalised), when the file has them (6 text columns,
    /// or PLY `nx ny nz`).
    pub normals: Option<Vec<[Real; 3]>>,
    /// The file name, or `<stdin>`.
    pub source_name: String,
    /// The column names of a text header line, quotes removed; `None` without one (always
    /// for PLY).
    pub header: Option<Vec<String>>,
}

impl PointTable {
    /// Number of points.
    pub fn len(&self) -> usize {
        self.coords.len() / self.dimension.max(1)
    }

    /// `true` when there are no points (never for a table a reader returned).
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// The points as `D`-dimensional arrays.
    ///
    /// # Panics
    /// When `D != self.dimension`: dispatch on [`dimension`](Self::dimension) first, e.g.
    /// `match table.dimension { 2 => run(table.points::<2>()), _ => run(table.points::<3>()) }`.
    pub fn points<const D: usize>(&self) -> Vec<Point<D>> {
        assert_eq!(
            D, self.dimension,
            "PointTable::points::<{D}>() on a {}-dimensional table from {}",
            self.dimension, self.source_name
        );
        points_from_flat(&self.coords)
    }

    /// The points as `D`-dimensional arrays, moved out: [`coords`](Self::coords) is left
    /// empty and its memory freed, so a caller that keeps the table (for its name and
    /// normals) does not hold the cloud twice.
    ///
    /// # Panics
    /// As [`points`](Self::points).
    pub fn take_points<const D: usize>(&mut self) -> Vec<Point<D>> {
        let points = self.points::<D>();
        self.coords = Vec::new();
        points
    }
}

/// Reads a point file with the default [`ReadOptions`]; `-` reads standard input.
///
/// # Algorithm
/// As [`read_points_with`] (input handling, not part of the paper).
///
/// # Errors
/// See [`read_points_with`].
pub fn read_points(path: &Path) -> Result<PointTable, ReadError> {
    read_points_with(path, &ReadOptions::default())
}

/// Reads a point file; `-` reads standard input (format from [`sniff_format`]).
///
/// # Algorithm
/// The format comes from the extension ([`format_for_path`]). For a regular file, PLY header
/// counts are also checked against the file size before reading the body. The rows are
/// parsed by [`read_points_from_with`]. Input handling only, not part of the paper.
///
/// # Errors
/// A [`ReadError`] naming the file (and line, where there is one): unknown extension, the
/// file cannot be opened or read, or any content error of [`read_points_from_with`].
pub fn read_points_with(path: &Path, options: &ReadOptions) -> Result<PointTable, ReadError> {
    read_points_with_progress(path, options, &crate::progress::NoProgress)
}

/// Bytes read between two [`crate::progress::Progress::advance`] calls of
/// [`read_points_with_progress`].
const READ_PROGRESS_BYTES: u64 = 1 << 20;

/// A reader that reports the bytes it has read to a [`crate::progress::Progress`].
struct Counting<'a, R> {
    inner: R,
    progress: &'a dyn crate::progress::Progress,
    unreported: u64,
}

impl<R: io::Read> io::Read for Counting<'_, R> {
    fn read(&mut self, buf: &mut [u8]) -> io::Result<usize> {
        let n = self.inner.read(buf)?;
        self.unreported += n as u64;
        if self.unreported >= READ_PROGRESS_BYTES || (n == 0 && self.unreported > 0) {
            self.progress.advance(self.unreported);
            self.unreported = 0;
        }
        Ok(n)
    }
}

/// [`read_points_with`], reporting the bytes read to `progress` as the stage `"reading"`
/// (its total is the file's size; 0 for standard input, whose size is unknown).
///
/// # Algorithm
/// As [`read_points_with`]; `progress` only observes.
///
/// # Errors
/// As [`read_points_with`].
pub fn read_points_with_progress(
    path: &Path,
    options: &ReadOptions,
    progress: &dyn crate::progress::Progress,
) -> Result<PointTable, ReadError> {
    if path.as_os_str() == "-" {
        progress.start_bytes("reading", 0);
        let stdin = io::stdin().lock();
        let reader = BufReader::with_capacity(
            1 << 16,
            Counting {
                inner: stdin,
                progress,
                unreported: 0,
            },
        );
        let table = read_points_sniffed(reader, STDIN_NAME, options);
        progress.finish();
        return table;
    }
    let format = format_for_path(path)?;
    let name = path.display().to_string();
    let file = File::open(path).map_err(|e| ReadError::new(&name, ReadErrorKind::Open(e)))?;
    let metadata = file.metadata().ok();
    if metadata.as_ref().is_some_and(|m| m.is_dir()) {
        let e = io::Error::new(io::ErrorKind::IsADirectory, "it is a directory, not a file");
        return Err(ReadError::new(&name, ReadErrorKind::Open(e)));
    }
    let size = metadata.filter(|m| m.is_file()).map(|m| m.len());
    progress.start_bytes("reading", size.unwrap_or(0));
    if let (Format::Las, Some(size)) = (format, size) {
        check_classes(format, &name, options)?;
        let table = las::read_las(file, size, &name, options, progress);
        progress.finish();
        return table;
    }
    let reader = BufReader::with_capacity(
        1 << 16,
        Counting {
            inner: file,
            progress,
            unreported: 0,
        },
    );
    let table = read_any(reader, format, &name, options, size);
    progress.finish();
    table
}

/// Reads points in `format` from `reader` with the default [`ReadOptions`].
///
/// # Algorithm
/// As [`read_points_from_with`] (input handling, not part of the paper).
///
/// # Errors
/// See [`read_points_from_with`].
pub fn read_points_from<R: BufRead>(
    reader: R,
    format: Format,
    source_name: &str,
) -> Result<PointTable, ReadError> {
    read_points_from_with(reader, format, source_name, &ReadOptions::default())
}

/// Reads points in `format` from `reader`; `source_name` is what errors call the input.
///
/// # Algorithm
/// Input handling, not part of the paper: text is read line by line under the text rules
/// below; PLY (ASCII or binary) by its header, then the `vertex` rows under the PLY rules.
///
/// # Text rules
/// - 2, 3 or 6 numeric columns (`x y`, `x y z`, `x y z nx ny nz`), the same on every row;
/// - fields separated by runs of spaces or tabs, or by one `,` or `;` (with optional
///   whitespace around it); a trailing separator is allowed, an empty field is not;
/// - `#` starts a comment (whole line or trailing); blank lines are skipped; line endings
///   `\n` or `\r\n`; a UTF-8 byte order mark is skipped;
/// - one optional header line: the first non-comment line, when none of its fields is a
///   number (a first line mixing numbers and words is an error, so a typo in the first
///   row cannot silently drop a point). Its names go to [`PointTable::header`];
/// - numbers as [`str::parse::<f64>`] reads them (`1e-3`, `+2`, `.5`); NaN and infinities are
///   refused.
///
/// # PLY rules
/// Element `vertex` with scalar properties `x`, `y`, optional `z` (dimension 3 when present,
/// 2 otherwise), optional `nx ny nz` (all three or none), any scalar type; other
/// properties and elements are checked against the header and skipped. Without a known
/// input size, nothing is allocated from the header counts beyond 2²⁰ rows up front.
///
/// # Errors
/// A [`ReadError`] naming `source_name` and the 1-based physical line, where there is one
/// (the binary PLY body has none). Kinds: [`ReadErrorKind::NotText`] (NUL byte or invalid
/// UTF-8), [`LineTooLong`](ReadErrorKind::LineTooLong),
/// [`ColumnCount`](ReadErrorKind::ColumnCount),
/// [`InconsistentColumns`](ReadErrorKind::InconsistentColumns),
/// [`NotANumber`](ReadErrorKind::NotANumber), [`EmptyField`](ReadErrorKind::EmptyField),
/// [`NonFinite`](ReadErrorKind::NonFinite), [`SecondHeader`](ReadErrorKind::SecondHeader),
/// [`NoPoints`](ReadErrorKind::NoPoints), [`TooManyPoints`](ReadErrorKind::TooManyPoints),
/// [`Io`](ReadErrorKind::Io), and for PLY [`NotPly`](ReadErrorKind::NotPly),
/// [`PlyHeader`](ReadErrorKind::PlyHeader), [`NoVertexElement`](ReadErrorKind::NoVertexElement),
/// [`MissingProperty`](ReadErrorKind::MissingProperty),
/// [`PartialNormals`](ReadErrorKind::PartialNormals),
/// [`TruncatedBody`](ReadErrorKind::TruncatedBody), [`PlyBody`](ReadErrorKind::PlyBody),
/// [`PlyNonFinite`](ReadErrorKind::PlyNonFinite),
/// [`TrailingData`](ReadErrorKind::TrailingData).
///
/// # Examples
/// ```
/// use cloudcurve::io::{read_points_from, Format};
/// let table = read_points_from("x,y\n0,0\n1,0.5 # tip\n".as_bytes(), Format::Text, "a.csv")?;
/// assert_eq!((table.dimension, table.len()), (2, 2));
/// assert_eq!(table.points::<2>()[1], [1.0, 0.5]);
///
/// let err = read_points_from("1 2 3\n4 5\n".as_bytes(), Format::Text, "b.xyz").unwrap_err();
/// assert_eq!(
///     err.to_string(),
///     "b.xyz:2: expected 2, 3 or 6 numbers per row like the first row (3), found 2"
/// );
/// # Ok::<(), cloudcurve::io::ReadError>(())
/// ```
pub fn read_points_from_with<R: BufRead>(
    reader: R,
    format: Format,
    source_name: &str,
    options: &ReadOptions,
) -> Result<PointTable, ReadError> {
    read_any(reader, format, source_name, options, None)
}

/// Reads points from `reader`, telling the format from the first bytes ([`sniff_format`]),
/// as [`read_points`] does for standard input.
///
/// # Algorithm
/// [`sniff_format`] on the buffered first bytes, then [`read_points_from_with`] (input
/// handling, not part of the paper).
///
/// # Errors
/// As [`read_points_from_with`].
pub fn read_points_sniffed<R: BufRead>(
    mut reader: R,
    source_name: &str,
    options: &ReadOptions,
) -> Result<PointTable, ReadError> {
    // A pipe may deliver fewer bytes than asked for: gather up to four.
    let mut prefix = Vec::with_capacity(4);
    while prefix.len() < 4 {
        let available = match reader.fill_buf() {
            Ok(b) => b,
            Err(e) if e.kind() == io::ErrorKind::Interrupted => continue,
            Err(e) => return Err(ReadError::new(source_name, ReadErrorKind::Io(e))),
        };
        if available.is_empty() {
            break;
        }
        let take = available.len().min(4 - prefix.len());
        prefix.extend_from_slice(&available[..take]);
        reader.consume(take);
    }
    let format = sniff_format(&prefix);
    read_any(
        Cursor::new(prefix).chain(reader),
        format,
        source_name,
        options,
        None,
    )
}

fn read_any<R: BufRead>(
    reader: R,
    format: Format,
    source_name: &str,
    options: &ReadOptions,
    size: Option<u64>,
) -> Result<PointTable, ReadError> {
    check_classes(format, source_name, options)?;
    match format {
        Format::Text => xyz::read_text(reader, source_name, options),
        Format::Ply => ply::read_ply(reader, source_name, options, size),
        Format::Las => {
            // The LAS decoder seeks (LAZ keeps its chunk table at the end): a stream is read
            // into memory first.
            let mut bytes = Vec::new();
            let mut reader = reader;
            reader
                .read_to_end(&mut bytes)
                .map_err(|e| ReadError::new(source_name, ReadErrorKind::Io(e)))?;
            let size = bytes.len() as u64;
            let progress = crate::progress::NoProgress;
            las::read_las(Cursor::new(bytes), size, source_name, options, &progress)
        }
    }
}

/// [`ReadOptions::classes`] is for LAS/LAZ input only.
fn check_classes(
    format: Format,
    source_name: &str,
    options: &ReadOptions,
) -> Result<(), ReadError> {
    match (&options.classes, format) {
        (Some(_), Format::Text | Format::Ply) => Err(ReadError::new(
            source_name,
            ReadErrorKind::ClassesWithoutLas,
        )),
        _ => Ok(()),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::path::PathBuf;

    /// A fresh directory under the system temp dir, removed at the end of the test.
    struct TempDir(PathBuf);

    impl TempDir {
        fn new(name: &str) -> Self {
            let dir =
                std::env::temp_dir().join(format!("cloudcurve-io-{name}-{}", std::process::id()));
            let _ = std::fs::remove_dir_all(&dir);
            std::fs::create_dir_all(&dir).unwrap();
            TempDir(dir)
        }
    }

    impl Drop for TempDir {
        fn drop(&mut self) {
            let _ = std::fs::remove_dir_all(&self.0);
        }
    }

    /// Delivers its bytes one at a time, as a slow pipe might.
    struct Trickle<'a>(&'a [u8]);

    impl Read for Trickle<'_> {
        fn read(&mut self, buf: &mut [u8]) -> io::Result<usize> {
            match (self.0.split_first(), buf.first_mut()) {
                (Some((&b, rest)), Some(out)) => {
                    *out = b;
                    self.0 = rest;
                    Ok(1)
                }
                _ => Ok(0),
            }
        }
    }

    #[test]
    fn format_from_extension_case_insensitive() {
        for (name, format) in [
            ("a.xyz", Format::Text),
            ("dir.d/a.TXT", Format::Text),
            ("a.Csv", Format::Text),
            ("a.asc", Format::Text),
            ("a.pts", Format::Text),
            ("a.PLY", Format::Ply),
        ] {
            assert_eq!(format_for_path(Path::new(name)).unwrap(), format, "{name}");
        }
    }

    #[test]
    fn unknown_extension_is_named_with_the_known_ones() {
        let e = format_for_path(Path::new("scan.obj")).unwrap_err();
        assert_eq!(
            e.to_string(),
            "scan.obj: unknown file extension \".obj\": expected one of .xyz, .txt, .csv, \
             .asc, .pts, .ply, .las, .laz (or - for standard input)"
        );
        let e = format_for_path(Path::new("scan")).unwrap_err();
        assert!(matches!(e.kind, ReadErrorKind::NoExtension));
        assert!(e.to_string().starts_with("scan: no file extension"));
    }

    #[test]
    fn sniff_ply_magic() {
        assert_eq!(sniff_format(b"ply\nformat"), Format::Ply);
        assert_eq!(sniff_format(b"ply\r\n"), Format::Ply);
        assert_eq!(sniff_format(b"ply"), Format::Ply);
        assert_eq!(sniff_format(b"plyx"), Format::Text);
        assert_eq!(sniff_format(b"1 2 3\n"), Format::Text);
        assert_eq!(sniff_format(b""), Format::Text);
    }

    #[test]
    fn stdin_sniffing_reads_ply_and_text_from_a_stream() {
        let ply = b"ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\n\
            property float y\nend_header\n3 4\n";
        let options = ReadOptions::default();
        let t = read_points_sniffed(Cursor::new(&ply[..]), "<stdin>", &options).unwrap();
        assert_eq!((t.dimension, t.coords.clone()), (2, vec![3.0, 4.0]));
        let slow = BufReader::with_capacity(1, Trickle(ply));
        assert_eq!(read_points_sniffed(slow, "<stdin>", &options).unwrap(), t);

        let text = b"1 2 3\n";
        let slow = BufReader::with_capacity(1, Trickle(text));
        let t = read_points_sniffed(slow, "<stdin>", &options).unwrap();
        assert_eq!(t.coords, [1.0, 2.0, 3.0]);
        let e = read_points_sniffed(Cursor::new(b"1 2 3\n1 2\n"), "<stdin>", &options).unwrap_err();
        assert!(e.to_string().starts_with("<stdin>:2: "), "{e}");
        // Fewer than four bytes in all.
        let t = read_points_sniffed(Cursor::new(b"1 2"), "<stdin>", &options).unwrap();
        assert_eq!(t.coords, [1.0, 2.0]);
    }

    #[test]
    fn read_points_from_with_a_cursor() {
        let t = read_points_from(Cursor::new("0 0\n1 1\n"), Format::Text, "mem").unwrap();
        assert_eq!(t.len(), 2);
        assert!(!t.is_empty());
    }

    #[test]
    fn take_points_moves_the_coordinates_out() {
        let mut t = read_points_from(Cursor::new("0 1\n2 3\n"), Format::Text, "mem").unwrap();
        assert_eq!(t.take_points::<2>(), [[0.0, 1.0], [2.0, 3.0]]);
        assert!(t.coords.is_empty() && t.coords.capacity() == 0);
        assert_eq!(t.source_name, "mem");
    }

    #[test]
    #[should_panic(expected = "PointTable::points::<3>() on a 2-dimensional table")]
    fn points_with_the_wrong_dimension_panics() {
        let t = read_points_from(Cursor::new("0 0\n"), Format::Text, "mem").unwrap();
        t.points::<3>();
    }

    #[test]
    fn round_trip_write_points_ply_then_read() {
        let points = [[0.1, -2.5, 3.0], [1e-17, 4.0, 5.5], [6.0, 7.0, -8.125]];
        let mut bytes = Vec::new();
        write_points_ply(&mut bytes, &points, "round trip\nsecond line").unwrap();
        let t = read_points_from(Cursor::new(&bytes), Format::Ply, "rt.ply").unwrap();
        assert_eq!(t.points::<3>(), points);

        let flat = [[1.5, 2.25], [3.0, -4.0]];
        let mut bytes = Vec::new();
        write_points_ply(&mut bytes, &flat, "").unwrap();
        let t = read_points_from(Cursor::new(&bytes), Format::Ply, "rt.ply").unwrap();
        assert_eq!(t.points::<3>(), [[1.5, 2.25, 0.0], [3.0, -4.0, 0.0]]);
    }

    #[test]
    fn round_trip_write_points_xyz_then_read() {
        let points = [[0.1, 0.2], [1.0 / 3.0, -1e300]];
        let mut bytes = Vec::new();
        write_points_xyz(&mut bytes, &points).unwrap();
        let t = read_points_from(Cursor::new(&bytes), Format::Text, "rt.xyz").unwrap();
        assert_eq!(t.points::<2>(), points);
    }

    #[test]
    fn read_points_from_files_by_extension() {
        let dir = TempDir::new("files");
        let xyz = dir.0.join("a.XYZ");
        std::fs::write(&xyz, "1 2 3\n").unwrap();
        let t = read_points(&xyz).unwrap();
        assert_eq!(t.source_name, xyz.display().to_string());
        assert_eq!(t.coords, [1.0, 2.0, 3.0]);

        let ply = dir.0.join("b.ply");
        write_atomic(&ply, |w| write_points_ply(w, &[[1.0, 2.0]], "c")).unwrap();
        assert_eq!(read_points(&ply).unwrap().coords, [1.0, 2.0, 0.0]);

        let missing = dir.0.join("missing.xyz");
        let e = read_points(&missing).unwrap_err();
        assert!(matches!(e.kind, ReadErrorKind::Open(_)));
        assert!(e
            .to_string()
            .starts_with(&format!("{}: cannot open: ", missing.display())));
    }

    #[test]
    fn ply_count_beyond_file_size_is_refused_for_files() {
        let dir = TempDir::new("plysize");
        let path = dir.0.join("lie.ply");
        let text = "ply\nformat binary_little_endian 1.0\nelement vertex 40000000\n\
            property double x\nproperty double y\nend_header\n";
        std::fs::write(&path, text).unwrap();
        let e = read_points(&path).unwrap_err();
        assert!(
            matches!(e.kind, ReadErrorKind::CountExceedsFile { max: 0, .. }),
            "{e}"
        );
        assert_eq!(e.line, Some(3));
    }
}
