//! [`write_step`]: the curve as a STEP AP214 `B_SPLINE_CURVE_WITH_KNOTS`.

use std::io::{self, Write};

use super::cad::{ascii_field, real, utc_date, CadCurve, CadHeader};
use crate::bspline::BSpline;

/// The AP214 schema name of the `FILE_SCHEMA` header entry.
pub(crate) const SCHEMA: &str = "AUTOMOTIVE_DESIGN { 1 0 10303 214 1 1 1 1 }";

/// A STEP string: `'text'` with the text made safe ([`ascii_field`], which also removes
/// quotes and backslashes, the characters STEP would need to escape).
pub(crate) fn string(text: &str) -> String {
    format!("'{}'", ascii_field(text, 256))
}

/// `(a,b,c)` of already formatted items.
pub(crate) fn list<I: IntoIterator<Item = String>>(items: I) -> String {
    format!("({})", items.into_iter().collect::<Vec<_>>().join(","))
}

/// Writes `curve` as a STEP file (ISO 10303-21, schema AP214 `AUTOMOTIVE_DESIGN`) holding one
/// `B_SPLINE_CURVE_WITH_KNOTS` in a `GEOMETRIC_CURVE_SET` of a
/// `GEOMETRICALLY_BOUNDED_WIREFRAME_SHAPE_REPRESENTATION`, attached to a product (`PRODUCT`,
/// its definition and shape) as a CAD importer expects.
///
/// # Format
/// The representation context is 3D with millimetre, radian and steradian units (the
/// coordinates are written as they are, unscaled) and an uncertainty of `1e-9` of the
/// curve's extent. The curve is the **clamped** form ([`clamped_form`](super::clamped_form)):
/// `degree`, the control points as `CARTESIAN_POINT`s (`z = 0` for 2D), `curve_form`
/// `.UNSPECIFIED.`, `closed_curve` `.T.` for a closed curve, `self_intersect` `.U.`, and the
/// knots as distinct values with multiplicities. Numbers are the shortest decimals that read
/// back to the same `f64`. The header carries the description, file name, date (ISO 8601,
/// UTC) and system.
///
/// ```
/// use cloudcurve::bspline::BSpline;
/// use cloudcurve::io::{write_step, CadHeader};
/// let curve = BSpline::new(2, vec![0.0, 0.0, 0.0, 1.0, 1.0, 1.0], vec![[0.0, 0.0], [1.0, 2.0], [2.0, 0.0]], false)?;
/// let mut out = Vec::new();
/// write_step(&mut out, &curve, &CadHeader::new("arc.step"))?;
/// let text = String::from_utf8(out).unwrap();
/// assert!(text.contains("B_SPLINE_CURVE_WITH_KNOTS('curve',2,(#"));
/// assert!(text.contains(".UNSPECIFIED.,.F.,.U.,(3,3),(0.0,1.0),.UNSPECIFIED.);"));
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
///
/// Other dimensions than 2 and 3 do not compile.
///
/// # Errors
/// Any error of `w`.
pub fn write_step<const D: usize>(
    w: &mut dyn Write,
    curve: &BSpline<D>,
    header: &CadHeader,
) -> io::Result<()> {
    write_step_curves(w, std::slice::from_ref(curve), header)
}

/// Writes several curves into one STEP file, one `B_SPLINE_CURVE_WITH_KNOTS` each (named
/// `curve1`, `curve2`, … in the given order) in the one `GEOMETRIC_CURVE_SET`, as
/// [`write_step`] writes one (the same bytes for a single curve, named `curve`); the
/// uncertainty covers them all.
///
/// # Errors
/// Any error of `w`; [`io::ErrorKind::InvalidInput`] for no curves.
pub fn write_step_curves<const D: usize>(
    w: &mut dyn Write,
    curves: &[BSpline<D>],
    header: &CadHeader,
) -> io::Result<()> {
    let all: Vec<CadCurve> = curves.iter().map(CadCurve::new).collect();
    let Some(bounds) = CadCurve::union_box(&all) else {
        return Err(io::Error::new(
            io::ErrorKind::InvalidInput,
            "no curves to write",
        ));
    };
    let (y, mo, d, h, mi, s) = utc_date(header.timestamp.unwrap_or(0));
    let extent = bounds.extent();
    let uncertainty = if extent > 0.0 { 1e-9 * extent } else { 1e-9 };

    writeln!(w, "ISO-10303-21;\nHEADER;")?;
    writeln!(
        w,
        "FILE_DESCRIPTION(({}),'2;1');",
        string(&header.description)
    )?;
    writeln!(
        w,
        "FILE_NAME({},'{y:04}-{mo:02}-{d:02}T{h:02}:{mi:02}:{s:02}',(''),(''),{},{},'');",
        string(&header.file_name),
        string(&header.system),
        string(&header.system),
    )?;
    writeln!(w, "FILE_SCHEMA(('{SCHEMA}'));\nENDSEC;\nDATA;")?;
    let fixed = [
        "APPLICATION_CONTEXT('automotive design')".to_string(),
        "APPLICATION_PROTOCOL_DEFINITION('international standard','automotive_design',2000,#1)"
            .into(),
        "PRODUCT_CONTEXT('',#1,'mechanical')".into(),
        "PRODUCT('curve','curve','',(#3))".into(),
        "PRODUCT_DEFINITION_FORMATION('','',#4)".into(),
        "PRODUCT_DEFINITION_CONTEXT('part definition',#1,'design')".into(),
        "PRODUCT_DEFINITION('design','',#5,#6)".into(),
        "PRODUCT_DEFINITION_SHAPE('','',#7)".into(),
        "SHAPE_DEFINITION_REPRESENTATION(#8,#15)".into(),
        "(LENGTH_UNIT()NAMED_UNIT(*)SI_UNIT(.MILLI.,.METRE.))".into(),
        "(NAMED_UNIT(*)PLANE_ANGLE_UNIT()SI_UNIT($,.RADIAN.))".into(),
        "(NAMED_UNIT(*)SI_UNIT($,.STERADIAN.)SOLID_ANGLE_UNIT())".into(),
        format!(
            "UNCERTAINTY_MEASURE_WITH_UNIT(LENGTH_MEASURE({}),#10,'distance_accuracy_value','confusion accuracy')",
            real(uncertainty)
        ),
        "(GEOMETRIC_REPRESENTATION_CONTEXT(3)GLOBAL_UNCERTAINTY_ASSIGNED_CONTEXT((#13))\
         GLOBAL_UNIT_ASSIGNED_CONTEXT((#10,#11,#12))REPRESENTATION_CONTEXT('',''))"
            .into(),
        "GEOMETRICALLY_BOUNDED_WIREFRAME_SHAPE_REPRESENTATION('curve',(#16),#14)".into(),
    ];
    // Each curve's entity, then its control points.
    let mut ids = Vec::with_capacity(all.len());
    let mut next = fixed.len() + 2;
    for c in &all {
        ids.push(next);
        next += 1 + c.control_points.len();
    }
    let mut fixed = fixed.to_vec();
    fixed.push(format!(
        "GEOMETRIC_CURVE_SET('',{})",
        list(ids.iter().map(|id| format!("#{id}")))
    ));
    for (i, e) in fixed.iter().enumerate() {
        writeln!(w, "#{}={e};", i + 1)?;
    }
    for (i, (c, &id)) in all.iter().zip(&ids).enumerate() {
        let name = if all.len() == 1 {
            "curve".to_string()
        } else {
            format!("curve{}", i + 1)
        };
        let first_point = id + 1;
        let points = list((0..c.control_points.len()).map(|i| format!("#{}", first_point + i)));
        let (values, counts) = c.knot_multiplicities();
        writeln!(
            w,
            "#{id}=B_SPLINE_CURVE_WITH_KNOTS('{name}',{},{points},.UNSPECIFIED.,{},.U.,{},{},.UNSPECIFIED.);",
            c.degree,
            if c.closed { ".T." } else { ".F." },
            list(counts.iter().map(|m| m.to_string())),
            list(values.iter().map(|&t| real(t))),
        )?;
        for (i, p) in c.control_points.iter().enumerate() {
            writeln!(
                w,
                "#{}=CARTESIAN_POINT('',{});",
                first_point + i,
                list(p.iter().map(|&x| real(x)))
            )?;
        }
    }
    writeln!(w, "ENDSEC;\nEND-ISO-10303-21;")
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::point::Real;
    use std::collections::HashMap;

    fn write<const D: usize>(c: &BSpline<D>) -> String {
        let mut out = Vec::new();
        write_step(&mut out, c, &CadHeader::new("c.step")).unwrap();
        String::from_utf8(out).unwrap()
    }

    /// The DATA section as `id → entity text`.
    fn instances(text: &str) -> HashMap<usize, String> {
        let data = text
            .split("DATA;\n")
            .nth(1)
            .unwrap()
            .split("ENDSEC;")
            .next()
            .unwrap();
        data.lines()
            .map(|l| {
                let (id, rest) = l.strip_prefix('#').unwrap().split_once('=').unwrap();
                (
                    id.parse().unwrap(),
                    rest.strip_suffix(';').unwrap().to_string(),
                )
            })
            .collect()
    }

    /// The numbers inside the outermost parentheses of `s`, flattened.
    fn numbers(s: &str) -> Vec<Real> {
        s.split(['(', ')', ','])
            .filter_map(|x| x.parse().ok())
            .collect()
    }

    #[test]
    fn every_reference_resolves_and_the_curve_reads_back() {
        let c = super::super::cad::closed_3d_test_curve();
        let text = write(&c);
        assert!(
            text.starts_with("ISO-10303-21;\nHEADER;\n") && text.ends_with("END-ISO-10303-21;\n")
        );
        assert!(text.contains("FILE_NAME('c.step','1970-01-01T00:00:00',"));
        let all = instances(&text);
        for body in all.values() {
            for r in body.split('#').skip(1) {
                let id: usize = r
                    .chars()
                    .take_while(char::is_ascii_digit)
                    .collect::<String>()
                    .parse()
                    .unwrap();
                assert!(all.contains_key(&id), "#{id} in {body}");
            }
        }
        let (id, curve) = all
            .iter()
            .find(|(_, b)| b.starts_with("B_SPLINE_CURVE_WITH_KNOTS"))
            .unwrap();
        assert!(all
            .values()
            .any(|b| b == &format!("GEOMETRIC_CURVE_SET('',(#{id}))")));
        let k = crate::io::clamped_form(&c);
        let refs: Vec<usize> = curve
            .split('#')
            .skip(1)
            .map(|r| {
                r.chars()
                    .take_while(char::is_ascii_digit)
                    .collect::<String>()
                    .parse()
                    .unwrap()
            })
            .collect();
        assert_eq!(refs.len(), k.control_points().len());
        for (r, p) in refs.iter().zip(k.control_points()) {
            assert_eq!(numbers(&all[r]), p.to_vec());
        }
        let tail = curve.split(".U.,").nth(1).unwrap();
        assert!(curve.contains(",.UNSPECIFIED.,.T.,.U.,"), "{curve}");
        let (mults, values) = tail.split_once("),(").unwrap();
        let mults = numbers(&format!("{mults})"));
        let values = numbers(&format!("({values}"));
        let mut expanded = Vec::new();
        for (m, v) in mults.iter().zip(&values) {
            expanded.extend(std::iter::repeat_n(*v, *m as usize));
        }
        assert_eq!(expanded, k.knots());
    }

    #[test]
    fn text_fields_are_quoted_safely() {
        let c = BSpline::new(
            1,
            vec![0.0, 0.0, 1.0, 1.0],
            vec![[0.0, 0.0], [1.0, 1.0]],
            false,
        )
        .unwrap();
        let mut out = Vec::new();
        let header = CadHeader::new("it's \\odd.stp").with_description("a 'quoted' one");
        write_step(&mut out, &c, &header).unwrap();
        let text = String::from_utf8(out).unwrap();
        assert!(text.contains("FILE_DESCRIPTION(('a _quoted_ one'),'2;1');"));
        assert!(text.contains("FILE_NAME('it_s _odd.stp',"));
    }
}
