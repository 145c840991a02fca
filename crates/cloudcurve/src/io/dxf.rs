//! [`write_dxf`]: the curve as one `SPLINE` entity in an ASCII DXF R2000 file.

use std::io::{self, Write};

use super::cad::{ascii_field, real, CadCurve, CadHeader};
use crate::bspline::BSpline;

/// DXF `SPLINE` flag: all control points lie in a plane (given by group codes 210–230).
const PLANAR: i64 = 8;

/// Group codes and values, and the handles given out so far.
struct Tags {
    out: Vec<(u16, String)>,
    next_handle: u32,
}

impl Tags {
    fn tag(&mut self, code: u16, value: impl Into<String>) {
        self.out.push((code, value.into()));
    }

    fn int(&mut self, code: u16, value: i64) {
        self.tag(code, value.to_string());
    }

    fn real(&mut self, code: u16, value: f64) {
        self.tag(code, real(value));
    }

    /// A point as group codes `code`, `code + 10`, `code + 20`.
    fn point(&mut self, code: u16, p: [f64; 3]) {
        for (k, c) in p.into_iter().enumerate() {
            self.real(code + 10 * k as u16, c);
        }
    }

    fn handle(&mut self) -> String {
        let h = format!("{:X}", self.next_handle);
        self.next_handle += 1;
        h
    }

    /// `0 TABLE` with its handle, `count` entries announced; returns the table's handle.
    fn table(&mut self, name: &str, count: i64) -> String {
        let h = self.handle();
        self.tag(0, "TABLE");
        self.tag(2, name);
        self.tag(5, h.clone());
        self.tag(330, "0");
        self.tag(100, "AcDbSymbolTable");
        self.int(70, count);
        h
    }

    /// The common start of a table record: entity type, handle, owner, subclass markers and
    /// name.
    fn record(&mut self, kind: &str, owner: &str, subclass: &str, name: &str) -> String {
        let h = self.handle();
        self.tag(0, kind);
        // DIMSTYLE records alone carry their handle in group code 105.
        self.tag(if kind == "DIMSTYLE" { 105 } else { 5 }, h.clone());
        self.tag(330, owner);
        self.tag(100, "AcDbSymbolTableRecord");
        self.tag(100, subclass);
        self.tag(2, name);
        h
    }

    /// A 2D point as group codes `code`, `code + 10`.
    fn point_xy(&mut self, code: u16, p: [f64; 2]) {
        self.real(code, p[0]);
        self.real(code + 10, p[1]);
    }

    fn section(&mut self, name: &str) {
        self.tag(0, "SECTION");
        self.tag(2, name);
    }
}

/// Writes `curve` as an ASCII DXF R2000 (`AC1015`) drawing holding one `SPLINE` entity
/// on layer `0` of model space: degree, knots and control points (no fit points, no
/// weights, since the curve is polynomial).
///
/// # Format
/// The file has what a DXF R2000 reader needs beyond the entity (ezdxf's "minimal DXF
/// content" for R13 and later): `HEADER` with `$ACADVER`, `$HANDSEED`, `$INSUNITS` = 0
/// (unitless) and `$EXTMIN`/`$EXTMAX`; an empty `CLASSES`; the `VPORT` (`*ACTIVE`, zoomed
/// on the curve), `LTYPE` (`ByBlock`, `ByLayer`, `Continuous`), `LAYER` (`0`), `STYLE`,
/// `VIEW`, `UCS`, `APPID` (`ACAD`), `DIMSTYLE` and `BLOCK_RECORD` tables; the
/// `*Model_Space` and `*Paper_Space` blocks; and the root dictionary with `ACAD_GROUP` in
/// `OBJECTS`. Every object has a handle and its owner's handle. The header's description is a
/// `999` comment line at the top.
///
/// The knots are the **clamped** form of the curve ([`clamped_form`](super::clamped_form)):
/// a closed curve is written as a spline whose first and last control points coincide,
/// without the closed and periodic flags (AutoCAD pairs those with its own unclamped
/// periodic knot convention, which other programs read differently). Coordinates are 3D,
/// `z = 0` for a 2D curve; a planar curve gets the planar flag (8) and its normal in group
/// codes 210–230. Numbers are the shortest decimals that read back to the same `f64`. The
/// knot tolerance (group code 42) is `1e-12` of the knot range, so a reader that rounds
/// knots to it (ezdxf does) moves them by less than that.
///
/// ```
/// use cloudcurve::bspline::BSpline;
/// use cloudcurve::io::{write_dxf, CadHeader};
/// let curve = BSpline::new(2, vec![0.0, 0.0, 0.0, 1.0, 1.0, 1.0], vec![[0.0, 0.0], [1.0, 2.0], [2.0, 0.0]], false)?;
/// let mut out = Vec::new();
/// write_dxf(&mut out, &curve, &CadHeader::default())?;
/// let text = String::from_utf8(out).unwrap();
/// assert!(text.contains("\n  0\nSPLINE\n") && text.ends_with("  0\nEOF\n"));
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
///
/// Other dimensions than 2 and 3 do not compile:
/// ```compile_fail
/// use cloudcurve::bspline::BSpline;
/// let c = BSpline::new(1, vec![0.0, 0.0, 1.0, 1.0], vec![[0.0; 4], [1.0; 4]], false).unwrap();
/// cloudcurve::io::write_dxf(&mut Vec::new(), &c, &Default::default()).unwrap();
/// ```
///
/// # Errors
/// Any error of `w`.
pub fn write_dxf<const D: usize>(
    w: &mut dyn Write,
    curve: &BSpline<D>,
    header: &CadHeader,
) -> io::Result<()> {
    write_dxf_curves(w, std::slice::from_ref(curve), header)
}

/// Writes several curves into one DXF drawing, one `SPLINE` entity each in the given order,
/// as [`write_dxf`] writes one (the same bytes for a single curve); the extents and the
/// viewport cover them all.
///
/// # Errors
/// Any error of `w`; [`io::ErrorKind::InvalidInput`] for no curves.
pub fn write_dxf_curves<const D: usize>(
    w: &mut dyn Write,
    curves: &[BSpline<D>],
    header: &CadHeader,
) -> io::Result<()> {
    let all: Vec<CadCurve> = curves.iter().map(CadCurve::new).collect();
    let Some(c) = CadCurve::union_box(&all) else {
        return Err(io::Error::new(
            io::ErrorKind::InvalidInput,
            "no curves to write",
        ));
    };
    let size: usize = all
        .iter()
        .map(|c| c.knots.len() + 3 * c.control_points.len())
        .sum();
    let mut t = Tags {
        out: Vec::with_capacity(200 + size),
        next_handle: 0x10,
    };
    t.tag(999, ascii_field(&header.description, 250));

    t.section("HEADER");
    t.tag(9, "$ACADVER");
    t.tag(1, "AC1015");
    t.tag(9, "$HANDSEED");
    let seed_at = t.out.len();
    t.tag(5, "");
    t.tag(9, "$INSUNITS");
    t.int(70, 0);
    t.tag(9, "$EXTMIN");
    t.point(10, c.min);
    t.tag(9, "$EXTMAX");
    t.point(10, c.max);
    t.tag(0, "ENDSEC");

    t.section("CLASSES");
    t.tag(0, "ENDSEC");

    t.section("TABLES");
    let vport = t.table("VPORT", 1);
    t.record("VPORT", &vport, "AcDbViewportTableRecord", "*ACTIVE");
    t.int(70, 0);
    t.point(10, [0.0, 0.0, 0.0]);
    t.point_xy(11, [1.0, 1.0]);
    let centre = [0.5 * (c.min[0] + c.max[0]), 0.5 * (c.min[1] + c.max[1])];
    t.point_xy(12, centre);
    let size = (c.max[0] - c.min[0]).max(c.max[1] - c.min[1]);
    t.real(40, if size > 0.0 { 1.1 * size } else { 1.0 });
    t.real(41, 1.0);
    t.tag(0, "ENDTAB");

    let ltype = t.table("LTYPE", 3);
    for (name, description) in [
        ("ByBlock", ""),
        ("ByLayer", ""),
        ("Continuous", "Solid line"),
    ] {
        t.record("LTYPE", &ltype, "AcDbLinetypeTableRecord", name);
        t.int(70, 0);
        t.tag(3, description);
        t.int(72, 65);
        t.int(73, 0);
        t.real(40, 0.0);
    }
    t.tag(0, "ENDTAB");

    let layer = t.table("LAYER", 1);
    t.record("LAYER", &layer, "AcDbLayerTableRecord", "0");
    t.int(70, 0);
    t.int(62, 7);
    t.tag(6, "Continuous");
    t.tag(0, "ENDTAB");

    let style = t.table("STYLE", 1);
    t.record("STYLE", &style, "AcDbTextStyleTableRecord", "Standard");
    t.int(70, 0);
    t.real(40, 0.0);
    t.real(41, 1.0);
    t.real(50, 0.0);
    t.int(71, 0);
    t.real(42, 2.5);
    t.tag(3, "txt");
    t.tag(4, "");
    t.tag(0, "ENDTAB");

    for empty in ["VIEW", "UCS"] {
        t.table(empty, 0);
        t.tag(0, "ENDTAB");
    }

    let appid = t.table("APPID", 1);
    t.record("APPID", &appid, "AcDbRegAppTableRecord", "ACAD");
    t.int(70, 0);
    t.tag(0, "ENDTAB");

    let dimstyle = t.table("DIMSTYLE", 1);
    t.tag(100, "AcDbDimStyleTable");
    t.int(71, 1);
    t.record("DIMSTYLE", &dimstyle, "AcDbDimStyleTableRecord", "Standard");
    t.int(70, 0);
    t.tag(0, "ENDTAB");

    let block_records = t.table("BLOCK_RECORD", 2);
    let model = t.record(
        "BLOCK_RECORD",
        &block_records,
        "AcDbBlockTableRecord",
        "*Model_Space",
    );
    let paper = t.record(
        "BLOCK_RECORD",
        &block_records,
        "AcDbBlockTableRecord",
        "*Paper_Space",
    );
    t.tag(0, "ENDTAB");
    t.tag(0, "ENDSEC");

    t.section("BLOCKS");
    for (name, owner, paper_space) in [
        ("*Model_Space", &model, false),
        ("*Paper_Space", &paper, true),
    ] {
        for (kind, subclass) in [("BLOCK", "AcDbBlockBegin"), ("ENDBLK", "AcDbBlockEnd")] {
            let h = t.handle();
            t.tag(0, kind);
            t.tag(5, h);
            t.tag(330, owner.as_str());
            t.tag(100, "AcDbEntity");
            if paper_space {
                t.int(67, 1);
            }
            t.tag(8, "0");
            t.tag(100, subclass);
            if kind == "BLOCK" {
                t.tag(2, name);
                t.int(70, 0);
                t.point(10, [0.0, 0.0, 0.0]);
                t.tag(3, name);
                t.tag(1, "");
            }
        }
    }
    t.tag(0, "ENDSEC");

    t.section("ENTITIES");
    for c in &all {
        let h = t.handle();
        t.tag(0, "SPLINE");
        t.tag(5, h);
        t.tag(330, model.as_str());
        t.tag(100, "AcDbEntity");
        t.tag(8, "0");
        t.tag(100, "AcDbSpline");
        if let Some(n) = c.normal {
            t.point(210, n);
        }
        t.int(70, if c.normal.is_some() { PLANAR } else { 0 });
        t.int(71, c.degree as i64);
        t.int(72, c.knots.len() as i64);
        t.int(73, c.control_points.len() as i64);
        t.int(74, 0);
        let (first, last) = (c.knots[0], c.knots[c.knots.len() - 1]);
        let knot_scale = (last - first).max(first.abs()).max(last.abs());
        t.real(42, 1e-12 * knot_scale);
        t.real(43, 1e-10);
        for &k in &c.knots {
            t.real(40, k);
        }
        for &p in &c.control_points {
            t.point(10, p);
        }
    }
    t.tag(0, "ENDSEC");

    t.section("OBJECTS");
    let (root, group) = (t.handle(), t.handle());
    t.tag(0, "DICTIONARY");
    t.tag(5, root.clone());
    t.tag(330, "0");
    t.tag(100, "AcDbDictionary");
    t.int(281, 1);
    t.tag(3, "ACAD_GROUP");
    t.tag(350, group.clone());
    t.tag(0, "DICTIONARY");
    t.tag(5, group);
    t.tag(330, root);
    t.tag(100, "AcDbDictionary");
    t.int(281, 1);
    t.tag(0, "ENDSEC");
    t.tag(0, "EOF");

    let seed = format!("{:X}", t.next_handle);
    t.out[seed_at].1 = seed;
    for (code, value) in &t.out {
        writeln!(w, "{code:>3}\n{value}")?;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::bspline::{fit, FitParams};
    use crate::point::{Point, Real};

    /// The (code, value) pairs of a written file.
    fn parse(text: &str) -> Vec<(u16, String)> {
        let lines: Vec<&str> = text.lines().collect();
        assert_eq!(lines.len() % 2, 0, "odd number of lines");
        lines
            .chunks(2)
            .map(|p| (p[0].trim().parse().unwrap(), p[1].to_string()))
            .collect()
    }

    fn write<const D: usize>(c: &BSpline<D>) -> String {
        let mut out = Vec::new();
        write_dxf(&mut out, c, &CadHeader::default()).unwrap();
        String::from_utf8(out).unwrap()
    }

    /// Knots, control points, degree and flags of the file's SPLINE.
    fn spline(tags: &[(u16, String)]) -> (usize, i64, Vec<Real>, Vec<[Real; 3]>) {
        let start = tags.iter().position(|t| t.1 == "SPLINE").unwrap();
        let end = start + tags[start..].iter().position(|t| t.1 == "ENDSEC").unwrap();
        let body = &tags[start..end];
        let get = |code: u16| -> Vec<&str> {
            body.iter()
                .filter(|t| t.0 == code)
                .map(|t| t.1.as_str())
                .collect()
        };
        let num = |s: &&str| s.parse::<Real>().unwrap();
        let degree = get(71)[0].parse().unwrap();
        let flags = get(70)[0].parse().unwrap();
        let knots: Vec<Real> = get(40).iter().map(num).collect();
        let (x, y, z) = (get(10), get(20), get(30));
        let cps = (0..x.len())
            .map(|i| [num(&x[i]), num(&y[i]), num(&z[i])])
            .collect();
        assert_eq!(get(72)[0].parse::<usize>().unwrap(), knots.len());
        (degree, flags, knots, cps)
    }

    #[test]
    fn open_2d_curve_reads_back_exactly() {
        let pts: Vec<Point<2>> = (0..50)
            .map(|i| [i as Real * 0.1, (i as Real * 0.2).sin() / 3.0])
            .collect();
        let c = fit(&pts, &FitParams::default().with_control_points(Some(12)))
            .unwrap()
            .curve;
        let tags = parse(&write(&c));
        let (degree, flags, knots, cps) = spline(&tags);
        assert_eq!((degree, flags), (2, PLANAR));
        assert_eq!(knots, c.knots());
        let expected: Vec<[Real; 3]> = c
            .control_points()
            .iter()
            .map(|q| [q[0], q[1], 0.0])
            .collect();
        assert_eq!(cps, expected);
    }

    #[test]
    fn structure_sections_handles_and_seed() {
        let c = BSpline::new(
            2,
            vec![0.0, 0.0, 0.0, 1.0, 1.0, 1.0],
            vec![[0.0, 0.0], [1.0, 2.0], [2.0, 0.0]],
            false,
        )
        .unwrap();
        let tags = parse(&write(&c));
        assert_eq!(tags[0].0, 999);
        let sections: Vec<&str> = tags
            .windows(2)
            .filter(|w| w[0] == (0, "SECTION".into()))
            .map(|w| w[1].1.as_str())
            .collect();
        assert_eq!(
            sections,
            ["HEADER", "CLASSES", "TABLES", "BLOCKS", "ENTITIES", "OBJECTS"]
        );
        assert_eq!(tags.last().unwrap(), &(0, "EOF".to_string()));
        let tables: Vec<&str> = tags
            .windows(2)
            .filter(|w| w[0] == (0, "TABLE".into()))
            .map(|w| w[1].1.as_str())
            .collect();
        assert_eq!(
            tables,
            [
                "VPORT",
                "LTYPE",
                "LAYER",
                "STYLE",
                "VIEW",
                "UCS",
                "APPID",
                "DIMSTYLE",
                "BLOCK_RECORD"
            ]
        );
        // Handles are unique, and the seed is above all of them.
        let mut handles: Vec<u32> = tags
            .iter()
            .filter(|t| t.0 == 5 || t.0 == 105)
            .filter(|t| !t.1.is_empty())
            .map(|t| u32::from_str_radix(&t.1, 16).unwrap())
            .collect();
        let seed_pos = tags.iter().position(|t| t.1 == "$HANDSEED").unwrap();
        let seed = u32::from_str_radix(&tags[seed_pos + 1].1, 16).unwrap();
        let seed_index = handles.iter().position(|&h| h == seed).unwrap();
        handles.remove(seed_index);
        let n = handles.len();
        handles.sort_unstable();
        handles.dedup();
        assert_eq!(handles.len(), n);
        assert!(handles.iter().all(|&h| h < seed));
        // Every owner (330) is a handle of the file, or 0.
        for t in tags.iter().filter(|t| t.0 == 330) {
            let h = u32::from_str_radix(&t.1, 16).unwrap();
            assert!(h == 0 || handles.contains(&h), "owner {}", t.1);
        }
    }

    #[test]
    fn closed_3d_curve_is_written_clamped_and_not_planar() {
        let c = super::super::cad::closed_3d_test_curve();
        let text = write(&c);
        let tags = parse(&text);
        let (degree, flags, knots, cps) = spline(&tags);
        assert_eq!((degree, flags), (2, 0));
        assert!(!tags.iter().any(|t| t.0 == 210));
        let k = crate::io::clamped_form(&c);
        assert_eq!(knots, k.knots());
        assert_eq!(cps.len(), k.control_points().len());
        assert_eq!(cps[0], cps[cps.len() - 1]);
        for (a, b) in cps.iter().zip(k.control_points()) {
            assert_eq!(a, b);
        }
    }
}
