//! What the CAD writers share: the format by extension, the header fields, the clamped form
//! of a curve, its plane, and the number and date formatting.

use std::io::{self, Write};
use std::path::Path;

use crate::bspline::BSpline;
use crate::error::{Error, Result};
use crate::linalg::{centroid, principal_axes};
use crate::point::{dist, Point, Real};

/// A CAD exchange format for one B-spline curve.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum CurveFormat {
    /// AutoCAD DXF R2000 (`AC1015`), ASCII, one `SPLINE` entity: [`write_dxf`](super::write_dxf).
    Dxf,
    /// IGES 5.3, one rational B-spline curve (entity 126): [`write_iges`](super::write_iges).
    Iges,
    /// STEP AP214, one `B_SPLINE_CURVE_WITH_KNOTS` in a wireframe shape representation:
    /// [`write_step`](super::write_step).
    Step,
}

/// The extensions [`CurveFormat::from_path`] knows, lower case, without the dot.
pub const CURVE_EXTENSIONS: [(&str, CurveFormat); 5] = [
    ("dxf", CurveFormat::Dxf),
    ("igs", CurveFormat::Iges),
    ("iges", CurveFormat::Iges),
    ("step", CurveFormat::Step),
    ("stp", CurveFormat::Step),
];

impl CurveFormat {
    /// The format for a path's extension: `.dxf`, `.igs`/`.iges`, `.step`/`.stp`, any case.
    ///
    /// ```
    /// use cloudcurve::io::CurveFormat;
    /// use std::path::Path;
    /// assert_eq!(CurveFormat::from_path(Path::new("out/curve.IGS"))?, CurveFormat::Iges);
    /// let e = CurveFormat::from_path(Path::new("curve.3dm")).unwrap_err();
    /// assert!(e.to_string().starts_with("parameter cad = curve.3dm is invalid"));
    /// # Ok::<(), cloudcurve::Error>(())
    /// ```
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] named `cad` (the command line's `--cad`) for another or
    /// a missing extension.
    pub fn from_path(path: &Path) -> Result<Self> {
        let ext = path.extension().and_then(|e| e.to_str());
        CURVE_EXTENSIONS
            .iter()
            .find(|(known, _)| ext.is_some_and(|e| e.eq_ignore_ascii_case(known)))
            .map(|&(_, format)| format)
            .ok_or_else(|| Error::InvalidParameter {
                name: "cad",
                value: path.display().to_string(),
                reason: "a CAD curve file must end in .dxf, .igs, .iges, .step or .stp".into(),
            })
    }

    /// Writes `curve` in this format: [`write_dxf`](super::write_dxf),
    /// [`write_iges`](super::write_iges) or [`write_step`](super::write_step).
    ///
    /// # Errors
    /// Any error of `w`.
    pub fn write<const D: usize>(
        self,
        w: &mut dyn Write,
        curve: &BSpline<D>,
        header: &CadHeader,
    ) -> io::Result<()> {
        match self {
            CurveFormat::Dxf => super::write_dxf(w, curve, header),
            CurveFormat::Iges => super::write_iges(w, curve, header),
            CurveFormat::Step => super::write_step(w, curve, header),
        }
    }

    /// Writes several curves into one file in this format:
    /// [`write_dxf_curves`](super::write_dxf_curves) (one `SPLINE` each),
    /// [`write_iges_curves`](super::write_iges_curves) (one entity 126 each) or
    /// [`write_step_curves`](super::write_step_curves) (one `B_SPLINE_CURVE_WITH_KNOTS`
    /// each). One curve gives the bytes of [`write`](Self::write).
    ///
    /// # Errors
    /// Any error of `w`; [`io::ErrorKind::InvalidInput`] for no curves.
    pub fn write_curves<const D: usize>(
        self,
        w: &mut dyn Write,
        curves: &[BSpline<D>],
        header: &CadHeader,
    ) -> io::Result<()> {
        match self {
            CurveFormat::Dxf => super::write_dxf_curves(w, curves, header),
            CurveFormat::Iges => super::write_iges_curves(w, curves, header),
            CurveFormat::Step => super::write_step_curves(w, curves, header),
        }
    }
}

/// The header fields of a CAD file, besides the curve itself.
///
/// Text is written as ASCII: other characters, control characters, quotes and the IGES
/// delimiters `,` `;` become `_`, so that no reader (not even one that splits on every comma)
/// misparses a field.
///
/// ```
/// use cloudcurve::io::CadHeader;
/// let h = CadHeader::new("spiral.igs").with_description("fitted by cloudcurve").with_timestamp(Some(0));
/// assert_eq!(h.timestamp, Some(0));
/// ```
#[derive(Debug, Clone, PartialEq, Eq)]
#[non_exhaustive]
pub struct CadHeader {
    /// The file name recorded inside the file (IGES global field 4, STEP `FILE_NAME`); the
    /// last path component is enough. Default empty.
    pub file_name: String,
    /// One line saying what the file holds (DXF `999` comment, IGES start section, STEP
    /// `FILE_DESCRIPTION`). Default `"B-spline curve"`.
    pub description: String,
    /// The program that wrote the file (IGES system ID, STEP originating system). Default
    /// `cloudcurve` and the library version.
    pub system: String,
    /// Creation time in seconds since 1970-01-01 00:00 UTC, for the IGES and STEP date
    /// fields. `None` (the default) writes 1970-01-01 00:00:00 itself, so the same curve gives
    /// the same bytes; the command line passes `SOURCE_DATE_EPOCH` when it is set.
    pub timestamp: Option<i64>,
}

impl Default for CadHeader {
    fn default() -> Self {
        CadHeader {
            file_name: String::new(),
            description: "B-spline curve".into(),
            system: concat!("cloudcurve ", env!("CARGO_PKG_VERSION")).into(),
            timestamp: None,
        }
    }
}

impl CadHeader {
    /// The default header with [`file_name`](Self::file_name) set.
    pub fn new(file_name: &str) -> Self {
        CadHeader {
            file_name: file_name.into(),
            ..CadHeader::default()
        }
    }

    /// Sets [`description`](Self::description).
    pub fn with_description(mut self, description: &str) -> Self {
        self.description = description.into();
        self
    }

    /// Sets [`system`](Self::system).
    pub fn with_system(mut self, system: &str) -> Self {
        self.system = system.into();
        self
    }

    /// Sets [`timestamp`](Self::timestamp).
    pub fn with_timestamp(mut self, timestamp: Option<i64>) -> Self {
        self.timestamp = timestamp;
        self
    }
}

/// The same curve with a clamped knot vector: `p + 1` equal knots at each end of the domain,
/// so it starts at its first control point and ends at its last, the one representation
/// every CAD reader evaluates alike.
///
/// # Algorithm
/// Boehm knot insertion (Piegl & Tiller A5.1) of each domain end `t_p` and `t_n` until its
/// multiplicity is `p`, then the control points and knots outside the domain are dropped.
/// Insertion does not change the curve, so the result agrees with `curve` on the whole domain
/// to rounding (about `1e-15` of the control polygon's size), has the same domain and the
/// same number of control points. An already clamped curve comes back unchanged, bit for
/// bit. A closed (periodic, wrapped) curve becomes an open-flagged curve whose first and last
/// control points are the same point (set equal exactly), `C^{p−1}` across that seam as
/// before. `O(n p)` for `n` control points.
///
/// ```
/// use cloudcurve::bspline::BSpline;
/// use cloudcurve::io::clamped_form;
/// // A closed quadratic through a square's control polygon, stored wrapped.
/// let knots: Vec<f64> = (0..9).map(|i| i as f64 - 2.0).collect();
/// let cps = vec![[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0], [0.0, 0.0], [1.0, 0.0]];
/// let closed = BSpline::new(2, knots, cps, true)?;
/// let clamped = clamped_form(&closed);
/// assert_eq!(clamped.knots(), [0.0, 0.0, 0.0, 1.0, 2.0, 3.0, 4.0, 4.0, 4.0]);
/// assert_eq!(clamped.control_points()[0], clamped.control_points()[5]);
/// for i in 0..=40 {
///     let u = i as f64 / 10.0;
///     let (a, b) = (closed.evaluate(u), clamped.evaluate(u));
///     assert!((a[0] - b[0]).abs() < 1e-15 && (a[1] - b[1]).abs() < 1e-15);
/// }
/// # Ok::<(), cloudcurve::Error>(())
/// ```
pub fn clamped_form<const D: usize>(curve: &BSpline<D>) -> BSpline<D> {
    let p = curve.degree();
    let (a, b) = curve.domain();
    let mut knots = curve.knots().to_vec();
    let mut cps = curve.control_points().to_vec();
    insert_to_multiplicity(&mut knots, &mut cps, p, a);
    insert_to_multiplicity(&mut knots, &mut cps, p, b);
    // First control point: the one of the last knot equal to `a`; last: before the first
    // knot equal to `b`.
    let r = knots.iter().rposition(|&t| t == a).expect("a is a knot");
    let e = knots.iter().position(|&t| t == b).expect("b is a knot");
    let mut out_cps = cps[r - p..e].to_vec();
    let mut out_knots = Vec::with_capacity(out_cps.len() + p + 1);
    out_knots.push(a);
    out_knots.extend_from_slice(&knots[r - p + 1..e + p]);
    out_knots.push(b);
    if curve.is_closed() {
        let last = out_cps.len() - 1;
        out_cps[last] = out_cps[0];
    }
    BSpline::new(p, out_knots, out_cps, false).expect("knot insertion keeps a valid curve")
}

/// Inserts the knot `u` (a knot already, inside the knot vector's span) until it occurs `p`
/// times (Piegl & Tiller A5.1, one insertion at a time).
fn insert_to_multiplicity<const D: usize>(
    knots: &mut Vec<Real>,
    cps: &mut Vec<Point<D>>,
    p: usize,
    u: Real,
) {
    loop {
        let s = knots.iter().filter(|&&t| t == u).count();
        if s >= p {
            return;
        }
        // Span k: the last knot equal to u, with a larger knot after it (s < p ≤ the p knots
        // after a domain end, so one exists).
        let k = knots.iter().rposition(|&t| t == u).expect("u is a knot");
        let mut next = Vec::with_capacity(cps.len() + 1);
        next.extend_from_slice(&cps[..=k - p]);
        for i in k - p + 1..=k - s {
            let alpha = (u - knots[i]) / (knots[i + p] - knots[i]);
            let mut q = [0.0; D];
            for c in 0..D {
                q[c] = alpha * cps[i][c] + (1.0 - alpha) * cps[i - 1][c];
            }
            next.push(q);
        }
        next.extend_from_slice(&cps[k - s..]);
        knots.insert(k + 1, u);
        *cps = next;
    }
}

/// A curve as the CAD writers put it in a file: clamped, in 3D (`z = 0` for 2D).
pub(crate) struct CadCurve {
    pub degree: usize,
    pub knots: Vec<Real>,
    pub control_points: Vec<[Real; 3]>,
    /// Geometrically closed: the first and last control points are the same.
    pub closed: bool,
    /// Unit normal of the curve's plane, when it lies in one: `(0, 0, 1)` for 2D.
    pub normal: Option<[Real; 3]>,
    /// Bounding box of the control points (it holds the curve).
    pub min: [Real; 3],
    /// See [`min`](Self::min).
    pub max: [Real; 3],
}

impl CadCurve {
    pub fn new<const D: usize>(curve: &BSpline<D>) -> Self {
        const { assert!(D == 2 || D == 3, "CAD writers take 2D or 3D curves") };
        let clamped = clamped_form(curve);
        let control_points: Vec<[Real; 3]> = clamped
            .control_points()
            .iter()
            .map(|q| [q[0], q[1], q.get(2).copied().unwrap_or(0.0)])
            .collect();
        let mut min = [Real::INFINITY; 3];
        let mut max = [Real::NEG_INFINITY; 3];
        for q in &control_points {
            for k in 0..3 {
                min[k] = min[k].min(q[k]);
                max[k] = max[k].max(q[k]);
            }
        }
        let normal = if D == 2 {
            Some([0.0, 0.0, 1.0])
        } else {
            plane_normal(&control_points)
        };
        let closed = control_points.first() == control_points.last();
        CadCurve {
            degree: clamped.degree(),
            knots: clamped.knots().to_vec(),
            control_points,
            closed,
            normal,
            min,
            max,
        }
    }

    /// The bounding box of all `curves` (`min`, `max`; the other fields unused), `None` for
    /// none.
    pub fn union_box(curves: &[CadCurve]) -> Option<BoundingBox> {
        let first = curves.first()?;
        let mut b = BoundingBox {
            min: first.min,
            max: first.max,
        };
        for c in &curves[1..] {
            for k in 0..3 {
                b.min[k] = b.min[k].min(c.min[k]);
                b.max[k] = b.max[k].max(c.max[k]);
            }
        }
        Some(b)
    }

    /// The distinct knots and their multiplicities.
    pub fn knot_multiplicities(&self) -> (Vec<Real>, Vec<usize>) {
        let mut values: Vec<Real> = Vec::new();
        let mut counts: Vec<usize> = Vec::new();
        for &t in &self.knots {
            if values.last() == Some(&t) {
                *counts.last_mut().expect("counts follow values") += 1;
            } else {
                values.push(t);
                counts.push(1);
            }
        }
        (values, counts)
    }
}

/// The bounding box of several curves' control points.
pub(crate) struct BoundingBox {
    pub min: [Real; 3],
    pub max: [Real; 3],
}

impl BoundingBox {
    /// Length of the diagonal.
    pub fn extent(&self) -> Real {
        dist(&self.min, &self.max)
    }
}

/// Relative flatness below which control points count as lying in a plane: their largest
/// distance from the principal plane over their extent. A B-spline lies in a plane exactly
/// when its control points do (the basis functions are linearly independent), so this
/// decides for the curve; the margin covers rounding in a curve fitted in the plane.
const PLANAR_TOLERANCE: Real = 1e-12;

/// The unit normal of the plane the points lie in (to [`PLANAR_TOLERANCE`]), `None` when they
/// do not lie in one or span less than a plane (then every plane holds them; the writers
/// call such a curve non-planar rather than pick one).
fn plane_normal(points: &[[Real; 3]]) -> Option<[Real; 3]> {
    let n = points.len() as Real;
    let centre = centroid(points.iter().copied());
    let eig = principal_axes(points.iter().copied(), &centre);
    let normal = eig.vectors[2];
    let extent = points.iter().map(|q| dist(q, &centre)).fold(0.0, Real::max);
    let off = points
        .iter()
        .map(|q| {
            ((q[0] - centre[0]) * normal[0]
                + (q[1] - centre[1]) * normal[1]
                + (q[2] - centre[2]) * normal[2])
                .abs()
        })
        .fold(0.0, Real::max);
    let second = eig.values[1].max(0.0).sqrt();
    let spans_a_plane = second > PLANAR_TOLERANCE * extent * n.sqrt();
    (extent > 0.0 && spans_a_plane && off <= PLANAR_TOLERANCE * extent).then(|| {
        // A fixed sign (the first largest component positive) keeps the output independent of the
        // eigen solver's choice.
        let mut k = 0;
        for i in 1..3 {
            if normal[i].abs() > normal[k].abs() {
                k = i;
            }
        }
        if normal[k] < 0.0 {
            normal.map(|c| -c)
        } else {
            normal
        }
    })
}

/// `x` as the shortest decimal that reads back to the same `f64`, always with a decimal
/// point and an upper-case `E` exponent when there is one (`0.1`, `1.0`, `1.0E-17`,
/// `-2.5E20`): the form IGES, STEP and DXF readers all accept as a real.
pub(crate) fn real(x: Real) -> String {
    let s = format!("{x:?}");
    match s.split_once('e') {
        Some((mantissa, exponent)) if mantissa.contains('.') => format!("{mantissa}E{exponent}"),
        Some((mantissa, exponent)) => format!("{mantissa}.0E{exponent}"),
        None => s,
    }
}

/// `text` with every character outside printable ASCII, and `"` `'` `,` `;` `\`, replaced by
/// `_`, cut to `max` characters.
pub(crate) fn ascii_field(text: &str, max: usize) -> String {
    text.chars()
        .map(|c| match c {
            ' '..='~' if !matches!(c, '"' | '\'' | ',' | ';' | '\\') => c,
            _ => '_',
        })
        .take(max)
        .collect()
}

/// `(year, month, day, hour, minute, second)` in UTC of `seconds` since 1970-01-01 00:00 UTC
/// (proleptic Gregorian; Hinnant's `civil_from_days`).
pub(crate) fn utc_date(seconds: i64) -> (i64, u32, u32, u32, u32, u32) {
    let days = seconds.div_euclid(86_400);
    let secs = seconds.rem_euclid(86_400) as u32;
    let z = days + 719_468;
    let era = z.div_euclid(146_097);
    let doe = z.rem_euclid(146_097);
    let yoe = (doe - doe / 1460 + doe / 36_524 - doe / 146_096) / 365;
    let doy = doe - (365 * yoe + yoe / 4 - yoe / 100);
    let mp = (5 * doy + 2) / 153;
    let day = (doy - (153 * mp + 2) / 5 + 1) as u32;
    let month = if mp < 10 { mp + 3 } else { mp - 9 } as u32;
    let year = yoe + era * 400 + i64::from(month <= 2);
    (year, month, day, secs / 3600, secs / 60 % 60, secs % 60)
}

/// A closed, non-planar quadratic test curve (a wavy circle, 14 control points) shared by the
/// tests of the CAD writers.
#[cfg(test)]
pub(crate) fn closed_3d_test_curve() -> crate::bspline::BSpline<3> {
    use crate::bspline::{fit, FitParams};
    let pts: Vec<crate::point::Point<3>> = (0..60)
        .map(|i| {
            let a = i as Real / 60.0 * std::f64::consts::TAU;
            [a.cos(), a.sin(), 0.3 * (2.0 * a).cos()]
        })
        .collect();
    fit(
        &pts,
        &FitParams::default()
            .with_closed(true)
            .with_control_points(Some(14)),
    )
    .unwrap()
    .curve
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::bspline::{fit, FitParams};
    use crate::point::dist;

    fn closed_fit_3d() -> BSpline<3> {
        let pts: Vec<Point<3>> = (0..80)
            .map(|i| {
                let a = i as Real / 80.0 * std::f64::consts::TAU;
                [
                    10.0 + 3.0 * a.cos(),
                    -4.0 + 2.0 * a.sin(),
                    0.7 * (3.0 * a).sin(),
                ]
            })
            .collect();
        let params = FitParams::default()
            .with_closed(true)
            .with_degree(3)
            .with_control_points(Some(17));
        fit(&pts, &params).unwrap().curve
    }

    fn max_difference<const D: usize>(a: &BSpline<D>, b: &BSpline<D>) -> Real {
        let (u0, u1) = a.domain();
        (0..=2000)
            .map(|i| {
                let u = u0 + (u1 - u0) * i as Real / 2000.0;
                dist(&a.evaluate(u), &b.evaluate(u))
            })
            .fold(0.0, Real::max)
    }

    #[test]
    fn clamped_form_of_a_closed_curve_is_the_same_curve() {
        let c = closed_fit_3d();
        let k = clamped_form(&c);
        assert!(!k.is_closed());
        assert_eq!(k.domain(), c.domain());
        assert_eq!(k.control_points().len(), c.control_points().len());
        let p = k.degree();
        let t = k.knots();
        assert!(t[..=p].iter().all(|&x| x == t[0]));
        assert!(t[t.len() - 1 - p..].iter().all(|&x| x == t[t.len() - 1]));
        assert_eq!(k.control_points()[0], *k.control_points().last().unwrap());
        assert!(max_difference(&c, &k) < 1e-13, "{}", max_difference(&c, &k));
    }

    #[test]
    fn clamped_form_of_a_clamped_curve_is_unchanged() {
        let pts: Vec<Point<2>> = (0..40)
            .map(|i| [i as Real, (i as Real * 0.3).sin()])
            .collect();
        let c = fit(&pts, &FitParams::default()).unwrap().curve;
        assert_eq!(clamped_form(&c), c);
    }

    #[test]
    fn clamped_form_of_an_unclamped_open_curve() {
        // Uniform knots, open: the domain is [t_p, t_n] = [2, 6].
        let t: Vec<Real> = (0..9).map(|i| i as Real).collect();
        let cps = vec![
            [0.0, 0.0],
            [1.0, 2.0],
            [2.0, -1.0],
            [4.0, 0.5],
            [5.0, 3.0],
            [6.0, 0.0],
        ];
        let c = BSpline::new(2, t, cps, false).unwrap();
        let k = clamped_form(&c);
        assert_eq!(k.knots(), [2.0, 2.0, 2.0, 3.0, 4.0, 5.0, 6.0, 6.0, 6.0]);
        assert_eq!((k.control_points().len(), k.domain()), (6, (2.0, 6.0)));
        assert!(max_difference(&c, &k) < 1e-14);
        assert_eq!(k.control_points()[0], c.evaluate(2.0));
    }

    #[test]
    fn plane_normal_of_planar_and_spatial_points() {
        let s = 0.5_f64.sqrt();
        // The plane x = y, tilted.
        let pts = [
            [0.0, 0.0, 0.0],
            [1.0, 1.0, 0.0],
            [2.0, 2.0, 3.0],
            [0.5, 0.5, -1.0],
        ];
        let n = plane_normal(&pts).unwrap();
        assert!((n[0] * s - n[1] * s).abs() > 1.0 - 1e-12, "{n:?}");
        let largest = n
            .iter()
            .copied()
            .fold(0.0, |m: Real, c| if c.abs() > m.abs() { c } else { m });
        assert!(largest > 0.0, "{n:?}");
        let spatial = [
            [0.0, 0.0, 0.0],
            [1.0, 0.0, 0.0],
            [0.0, 1.0, 0.0],
            [0.0, 0.0, 1.0],
        ];
        assert_eq!(plane_normal(&spatial), None);
        let line = [[0.0, 0.0, 0.0], [1.0, 1.0, 1.0], [2.0, 2.0, 2.0]];
        assert_eq!(plane_normal(&line), None);
        assert!(CadCurve::new(&closed_fit_3d()).normal.is_none());
    }

    #[test]
    fn reals_have_a_point_and_read_back() {
        for (x, s) in [
            (0.1, "0.1"),
            (1.0, "1.0"),
            (-0.0, "-0.0"),
            (1e-17, "1.0E-17"),
            (-2.5e20, "-2.5E20"),
            (123456.789, "123456.789"),
        ] {
            assert_eq!(real(x), s);
        }
        for x in [1.0 / 3.0, -7.0e-300, 5e-324, Real::MAX, 0.30000000000000004] {
            assert_eq!(real(x).parse::<Real>().unwrap().to_bits(), x.to_bits());
        }
    }

    #[test]
    fn ascii_fields_are_cleaned_and_cut() {
        assert_eq!(ascii_field("a,b;c\"d'é\n", 100), "a_b_c_d___");
        assert_eq!(ascii_field("abcdef", 3), "abc");
    }

    #[test]
    fn utc_dates() {
        assert_eq!(utc_date(0), (1970, 1, 1, 0, 0, 0));
        assert_eq!(utc_date(951_782_400), (2000, 2, 29, 0, 0, 0));
        assert_eq!(utc_date(1_798_761_599), (2026, 12, 31, 23, 59, 59));
        assert_eq!(utc_date(-1), (1969, 12, 31, 23, 59, 59));
    }

    #[test]
    fn formats_from_extensions() {
        for (name, f) in [
            ("a.dxf", CurveFormat::Dxf),
            ("a.DXF", CurveFormat::Dxf),
            ("d/a.igs", CurveFormat::Iges),
            ("a.Iges", CurveFormat::Iges),
            ("a.step", CurveFormat::Step),
            ("a.STP", CurveFormat::Step),
        ] {
            assert_eq!(
                CurveFormat::from_path(Path::new(name)).unwrap(),
                f,
                "{name}"
            );
        }
        for bad in ["a.obj", "a", "a.dxf.gz"] {
            let e = CurveFormat::from_path(Path::new(bad)).unwrap_err();
            assert!(
                matches!(e, Error::InvalidParameter { name: "cad", .. }),
                "{e}"
            );
        }
    }

    /// Two straight segments, the second in 3D above the first.
    fn two_segments() -> [BSpline<3>; 2] {
        let knots = vec![0.0, 0.0, 1.0, 1.0];
        [
            BSpline::new(
                1,
                knots.clone(),
                vec![[0.0, 0.0, 0.0], [1.0, 0.0, 0.0]],
                false,
            )
            .unwrap(),
            BSpline::new(1, knots, vec![[0.0, 1.0, 2.0], [0.5, 3.0, 2.0]], false).unwrap(),
        ]
    }

    fn written(format: CurveFormat, curves: &[BSpline<3>]) -> String {
        let mut out = Vec::new();
        format
            .write_curves(&mut out, curves, &CadHeader::new("two"))
            .unwrap();
        String::from_utf8(out).unwrap()
    }

    #[test]
    fn one_curve_of_write_curves_is_the_bytes_of_write() {
        let c = closed_3d_test_curve();
        for format in [CurveFormat::Dxf, CurveFormat::Iges, CurveFormat::Step] {
            let mut one = Vec::new();
            format.write(&mut one, &c, &CadHeader::new("two")).unwrap();
            assert_eq!(
                String::from_utf8(one).unwrap(),
                written(format, std::slice::from_ref(&c))
            );
            let e = format
                .write_curves::<3>(&mut Vec::new(), &[], &CadHeader::default())
                .unwrap_err();
            assert_eq!(e.kind(), io::ErrorKind::InvalidInput);
        }
    }

    #[test]
    fn dxf_with_two_splines() {
        let text = written(CurveFormat::Dxf, &two_segments());
        assert_eq!(text.matches("\n  0\nSPLINE\n").count(), 2);
        // Extents over both curves.
        assert!(text.contains("$EXTMIN\n 10\n0.0\n 20\n0.0\n 30\n0.0\n"));
        assert!(text.contains("$EXTMAX\n 10\n1.0\n 20\n3.0\n 30\n2.0\n"));
        // Distinct handles.
        let lines: Vec<&str> = text.lines().collect();
        let handles: Vec<&str> = lines
            .windows(4)
            .filter(|w| w[0] == "  0" && w[1] == "SPLINE" && w[2] == "  5")
            .map(|w| w[3])
            .collect();
        assert_eq!(handles.len(), 2);
        assert_ne!(handles[0], handles[1]);
    }

    #[test]
    fn iges_with_two_entities() {
        let text = written(CurveFormat::Iges, &two_segments());
        assert!(text.lines().all(|l| l.len() == 80));
        let section = |c: &str| -> Vec<&str> { text.lines().filter(|l| &l[72..73] == c).collect() };
        let (d, p) = (section("D"), section("P"));
        assert_eq!(d.len(), 4);
        // Each entity's directory entry points at its first parameter line, and each
        // parameter line back at its entry.
        let first: Vec<usize> = [d[0], d[2]]
            .iter()
            .map(|l| l[8..16].trim().parse().unwrap())
            .collect();
        let count: Vec<usize> = [d[1], d[3]]
            .iter()
            .map(|l| l[24..32].trim().parse().unwrap())
            .collect();
        assert_eq!(first[0], 1);
        assert_eq!(first[1], 1 + count[0]);
        assert_eq!(count[0] + count[1], p.len());
        for (i, l) in p.iter().enumerate() {
            let owner: usize = l[64..72].trim().parse().unwrap();
            assert_eq!(owner, if i < count[0] { 1 } else { 3 });
            assert_eq!(l[73..].trim().parse::<usize>().unwrap(), i + 1);
        }
        assert!(p[count[0]].starts_with("126,1,1,0,0,1,0,0.0,0.0,1.0,1.0,1.0,1.0,0.0,1.0,2.0,"));
        let t = text.lines().last().unwrap();
        assert!(
            t.starts_with(&format!("S      1G      3D      4P{:>7}", p.len())),
            "{t}"
        );
    }

    #[test]
    fn step_with_two_curves_exactly() {
        let text = written(CurveFormat::Step, &two_segments());
        let data = text.split("DATA;\n").nth(1).unwrap();
        let want = "\
#15=GEOMETRICALLY_BOUNDED_WIREFRAME_SHAPE_REPRESENTATION('curve',(#16),#14);
#16=GEOMETRIC_CURVE_SET('',(#17,#20));
#17=B_SPLINE_CURVE_WITH_KNOTS('curve1',1,(#18,#19),.UNSPECIFIED.,.F.,.U.,(2,2),(0.0,1.0),.UNSPECIFIED.);
#18=CARTESIAN_POINT('',(0.0,0.0,0.0));
#19=CARTESIAN_POINT('',(1.0,0.0,0.0));
#20=B_SPLINE_CURVE_WITH_KNOTS('curve2',1,(#21,#22),.UNSPECIFIED.,.F.,.U.,(2,2),(0.0,1.0),.UNSPECIFIED.);
#21=CARTESIAN_POINT('',(0.0,1.0,2.0));
#22=CARTESIAN_POINT('',(0.5,3.0,2.0));
ENDSEC;
END-ISO-10303-21;
";
        let tail = &data[data.find("#15=").unwrap()..];
        assert_eq!(tail, want);
    }
}
