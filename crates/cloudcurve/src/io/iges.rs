//! [`write_iges`]: the curve as an IGES 5.3 rational B-spline curve (entity 126).

use std::io::{self, Write};

use super::cad::{ascii_field, real, utc_date, CadCurve, CadHeader};
use crate::bspline::BSpline;

/// Columns of data on a Start or Global line (the rest: section letter and sequence number).
pub(crate) const DATA_COLUMNS: usize = 72;
/// Columns of data on a Parameter Data line (then the directory entry pointer in 65–72).
pub(crate) const PARAMETER_COLUMNS: usize = 64;
/// The longest string written in the Global section (so a field never spans two lines).
const MAX_STRING: usize = 60;

/// One 80-column line: `data` left-justified in columns 1–72, the section letter in 73 and
/// the sequence number right-justified in 74–80.
pub(crate) fn line(
    w: &mut dyn Write,
    data: &str,
    section: char,
    sequence: usize,
) -> io::Result<()> {
    debug_assert!(data.len() <= DATA_COLUMNS && data.is_ascii());
    writeln!(w, "{data:<72}{section}{sequence:>7}")
}

/// Packs `fields` into lines of at most `width` columns, each field followed by `,` and the
/// last by `;`, never splitting a field.
pub(crate) fn pack(fields: &[String], width: usize) -> Vec<String> {
    let mut lines = vec![String::new()];
    for (i, f) in fields.iter().enumerate() {
        let delimiter = if i + 1 == fields.len() { ';' } else { ',' };
        let current = lines.last_mut().expect("never empty");
        if !current.is_empty() && current.len() + f.len() + 1 > width {
            lines.push(String::new());
        }
        let current = lines.last_mut().expect("never empty");
        current.push_str(f);
        current.push(delimiter);
    }
    lines
}

/// An IGES string (Hollerith form `nHtext`) of `text` made safe ([`ascii_field`]); empty text
/// is an empty field, which IGES reads as the default.
pub(crate) fn hollerith(text: &str) -> String {
    let text = ascii_field(text, MAX_STRING);
    if text.is_empty() {
        text
    } else {
        format!("{}H{text}", text.len())
    }
}

/// An IGES date `15HYYYYMMDD.HHNNSS`.
pub(crate) fn date(timestamp: Option<i64>) -> String {
    let (y, mo, d, h, mi, s) = utc_date(timestamp.unwrap_or(0));
    format!("15H{y:04}{mo:02}{d:02}.{h:02}{mi:02}{s:02}")
}

/// Writes `curve` as an IGES 5.3 file holding one rational B-spline curve (entity 126,
/// form 0) with all weights 1.
///
/// # Format
/// Fixed 80-column ASCII lines in the five sections Start (the header's description), Global,
/// Directory Entry (two lines), Parameter Data and Terminate (the line counts of the other
/// four). Global declares `,` and `;` as delimiters, IGES 5.3 (version flag 11), model units
/// of millimetres (unit flag 2: the coordinates are written as they are, unscaled), 15
/// significant digits, the maximum coordinate, a resolution of `1e-9` of the curve's extent,
/// and the header's file name, system and date (`YYYYMMDD.HHNNSS`, UTC).
///
/// The parameter data is `126, K, M, PROP1–4, T(−M)…T(N+M), W(0)…W(K), X0,Y0,Z0 …, V(0),
/// V(1), XNORM, YNORM, ZNORM`, for the **clamped** form of the curve
/// ([`clamped_form`](super::clamped_form)), so a closed curve is a non-periodic spline whose
/// ends meet. PROP1 = 1 when the curve lies in a plane (always for 2D, written with `z = 0`),
/// with that plane's unit normal (otherwise the normal is 0, 0, 0); PROP2 = 1 for a closed
/// curve; PROP3 = 1 (polynomial: all weights equal); PROP4 = 0 (not periodic). Numbers are
/// the shortest decimals that read back to the same `f64`, with a decimal point and an `E`
/// exponent, and no number is split across lines.
///
/// ```
/// use cloudcurve::bspline::BSpline;
/// use cloudcurve::io::{write_iges, CadHeader};
/// let curve = BSpline::new(2, vec![0.0, 0.0, 0.0, 1.0, 1.0, 1.0], vec![[0.0, 0.0], [1.0, 2.0], [2.0, 0.0]], false)?;
/// let mut out = Vec::new();
/// write_iges(&mut out, &curve, &CadHeader::new("arc.igs"))?;
/// let text = String::from_utf8(out).unwrap();
/// assert!(text.lines().all(|l| l.len() == 80));
/// // Terminate: 1 Start line, 3 Global, 2 Directory Entry and 2 Parameter Data lines.
/// assert!(text.lines().last().unwrap().starts_with("S      1G      3D      2P      2"));
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
///
/// Other dimensions than 2 and 3 do not compile.
///
/// # Errors
/// Any error of `w`.
pub fn write_iges<const D: usize>(
    w: &mut dyn Write,
    curve: &BSpline<D>,
    header: &CadHeader,
) -> io::Result<()> {
    write_iges_curves(w, std::slice::from_ref(curve), header)
}

/// Writes several curves into one IGES file, one entity 126 each in the given order (two
/// Directory Entry lines each, their Parameter Data one after the other), as [`write_iges`]
/// writes one (the same bytes for a single curve); the maximum coordinate and the resolution
/// of the Global section cover them all.
///
/// # Errors
/// Any error of `w`; [`io::ErrorKind::InvalidInput`] for no curves.
pub fn write_iges_curves<const D: usize>(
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

    let description = ascii_field(&header.description, usize::MAX);
    let mut start: Vec<String> = description
        .as_bytes()
        .chunks(DATA_COLUMNS)
        .map(|b| String::from_utf8_lossy(b).into_owned())
        .collect();
    if start.is_empty() {
        start.push(String::new());
    }

    let max_coordinate = all
        .iter()
        .flat_map(|c| c.control_points.iter().flatten())
        .fold(0.0_f64, |m, x| m.max(x.abs()));
    let extent = bounds.extent();
    let resolution = if extent > 0.0 { 1e-9 * extent } else { 1e-9 };
    let product = if header.file_name.is_empty() {
        "curve"
    } else {
        header.file_name.as_str()
    };
    let global: Vec<String> = vec![
        "1H,".into(),
        "1H;".into(),
        hollerith(product),
        hollerith(&header.file_name),
        hollerith(&header.system),
        hollerith(&header.system),
        "32".into(),
        "38".into(),
        "6".into(),
        "308".into(),
        "15".into(),
        hollerith(product),
        real(1.0),
        "2".into(),
        "2HMM".into(),
        "1".into(),
        real(1.0),
        date(header.timestamp),
        real(resolution),
        real(max_coordinate),
        String::new(),
        String::new(),
        "11".into(),
        "0".into(),
        date(header.timestamp),
    ];
    let global = pack(&global, DATA_COLUMNS);

    let parameters: Vec<Vec<String>> = all
        .iter()
        .zip(curves)
        .map(|(c, curve)| {
            let k = c.control_points.len() - 1;
            let mut fields: Vec<String> = vec![
                "126".into(),
                k.to_string(),
                c.degree.to_string(),
                u8::from(c.normal.is_some()).to_string(),
                u8::from(c.closed).to_string(),
                "1".into(),
                "0".into(),
            ];
            fields.extend(c.knots.iter().map(|&t| real(t)));
            fields.extend((0..=k).map(|_| real(1.0)));
            fields.extend(c.control_points.iter().flatten().map(|&x| real(x)));
            let (u0, u1) = curve.domain();
            fields.push(real(u0));
            fields.push(real(u1));
            fields.extend(c.normal.unwrap_or([0.0; 3]).iter().map(|&x| real(x)));
            pack(&fields, PARAMETER_COLUMNS)
        })
        .collect();

    for (i, s) in start.iter().enumerate() {
        line(w, s, 'S', i + 1)?;
    }
    for (i, g) in global.iter().enumerate() {
        line(w, g, 'G', i + 1)?;
    }
    let field = |s: &str| format!("{s:>8}");
    let mut first_line = 1;
    for (i, p) in parameters.iter().enumerate() {
        let de1: String = [
            "126".to_string(),
            first_line.to_string(),
            "0".into(),
            "0".into(),
            "0".into(),
            "0".into(),
            "0".into(),
            "0".into(),
            "00000000".into(),
        ]
        .map(|s| field(&s))
        .concat();
        let de2: String = [
            "126".to_string(),
            "0".into(),
            "0".into(),
            p.len().to_string(),
            "0".into(),
            String::new(),
            String::new(),
            "B-SPLINE".into(),
            "0".into(),
        ]
        .map(|s| field(&s))
        .concat();
        line(w, &de1, 'D', 2 * i + 1)?;
        line(w, &de2, 'D', 2 * i + 2)?;
        first_line += p.len();
    }
    let mut sequence = 1;
    for (i, p) in parameters.iter().enumerate() {
        for data in p {
            line(w, &format!("{data:<64}{:>8}", 2 * i + 1), 'P', sequence)?;
            sequence += 1;
        }
    }
    let terminate = format!(
        "S{:>7}G{:>7}D{:>7}P{:>7}",
        start.len(),
        global.len(),
        2 * parameters.len(),
        sequence - 1
    );
    line(w, &terminate, 'T', 1)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::bspline::{fit, FitParams};
    use crate::point::{Point, Real};

    fn write<const D: usize>(c: &BSpline<D>, header: &CadHeader) -> String {
        let mut out = Vec::new();
        write_iges(&mut out, c, header).unwrap();
        String::from_utf8(out).unwrap()
    }

    /// The parameter fields of the file's one entity, as a simple reader would take them.
    fn entity(text: &str) -> Vec<String> {
        let mut data = String::new();
        for l in text.lines().filter(|l| &l[72..73] == "P") {
            assert_eq!(l[64..72].trim(), "1", "directory pointer");
            data.push_str(l[..64].trim_end());
        }
        let data = data.strip_suffix(';').expect("record delimiter");
        data.split(',').map(str::to_string).collect()
    }

    fn spiral_2d() -> BSpline<2> {
        let pts: Vec<Point<2>> = (0..120)
            .map(|i| {
                let a = i as Real * 0.1;
                [a * a.cos(), a * a.sin()]
            })
            .collect();
        fit(&pts, &FitParams::default().with_control_points(Some(40)))
            .unwrap()
            .curve
    }

    #[test]
    fn every_line_has_80_columns_and_the_sections_in_order() {
        let text = write(
            &spiral_2d(),
            &CadHeader::new("spiral.igs").with_timestamp(Some(1_798_761_599)),
        );
        let mut last = ('S', 0);
        let order = "SGDPT";
        for l in text.lines() {
            assert_eq!(l.len(), 80, "{l:?}");
            let section = l.as_bytes()[72] as char;
            let seq: usize = l[73..].trim().parse().unwrap();
            let (s0, n0) = last;
            if section == s0 {
                assert_eq!(seq, n0 + 1, "{l}");
            } else {
                assert!(order.find(section) > order.find(s0), "{l}");
                assert_eq!(seq, 1, "{l}");
            }
            last = (section, seq);
        }
        let count = |s: char| {
            text.lines()
                .filter(|l| l.as_bytes()[72] as char == s)
                .count()
        };
        let t = text.lines().last().unwrap();
        assert_eq!(
            &t[..32],
            format!(
                "S{:>7}G{:>7}D{:>7}P{:>7}",
                count('S'),
                count('G'),
                count('D'),
                count('P')
            )
        );
        assert_eq!(count('D'), 2);
        assert!(count('P') > 10);
        let global: String = text
            .lines()
            .filter(|l| &l[72..73] == "G")
            .map(|l| l[..72].trim_end())
            .collect();
        assert!(
            global.starts_with("1H,,1H;,10Hspiral.igs,10Hspiral.igs,"),
            "{global}"
        );
        assert!(global.contains(",15H20261231.235959,"), "{global}");
        assert!(
            global.trim_end().ends_with(",11,0,15H20261231.235959;"),
            "{global}"
        );
    }

    #[test]
    fn directory_entry_points_at_the_parameter_data() {
        let text = write(&spiral_2d(), &CadHeader::default());
        let d: Vec<&str> = text.lines().filter(|l| &l[72..73] == "D").collect();
        let field = |l: &str, i: usize| l[8 * i..8 * i + 8].trim().to_string();
        assert_eq!(field(d[0], 0), "126");
        assert_eq!(field(d[0], 1), "1");
        assert_eq!(field(d[0], 8), "00000000");
        assert_eq!(field(d[1], 0), "126");
        let p_lines = text.lines().filter(|l| &l[72..73] == "P").count();
        assert_eq!(field(d[1], 3), p_lines.to_string());
        assert_eq!(field(d[1], 4), "0");
    }

    #[test]
    fn parameter_data_reads_back_to_the_same_curve() {
        let c = spiral_2d();
        let f = entity(&write(&c, &CadHeader::default()));
        let int = |i: usize| f[i].parse::<usize>().unwrap();
        let num = |i: usize| f[i].parse::<Real>().unwrap();
        assert_eq!(int(0), 126);
        let (k, m) = (int(1), int(2));
        assert_eq!((k + 1, m), (c.control_points().len(), 2));
        assert_eq!((int(3), int(4), int(5), int(6)), (1, 0, 1, 0));
        let a = k + m + 1; // N + 2M with N = 1 + K − M
        let knots: Vec<Real> = (7..=7 + a).map(num).collect();
        assert_eq!(knots, c.knots());
        assert!((8 + a..=8 + a + k).all(|i| num(i) == 1.0));
        let cps: Vec<[Real; 3]> = (0..=k)
            .map(|j| {
                let i = 9 + a + k + 3 * j;
                [num(i), num(i + 1), num(i + 2)]
            })
            .collect();
        for (q, p) in cps.iter().zip(c.control_points()) {
            assert_eq!(q, &[p[0], p[1], 0.0]);
        }
        let v = 12 + a + 4 * k;
        assert_eq!((num(v), num(v + 1)), c.domain());
        assert_eq!((num(v + 2), num(v + 3), num(v + 4)), (0.0, 0.0, 1.0));
        assert_eq!(f.len(), v + 5);
    }

    #[test]
    fn closed_spatial_curve_flags() {
        let c = super::super::cad::closed_3d_test_curve();
        let f = entity(&write(&c, &CadHeader::default()));
        assert_eq!(&f[3..7], ["0", "1", "1", "0"]);
        let n = f.len();
        assert_eq!(&f[n - 3..], ["0.0", "0.0", "0.0"]);
    }

    #[test]
    fn long_and_odd_header_text_is_kept_in_bounds() {
        let header = CadHeader::new(&"x,y;é".repeat(40)).with_description(&"d".repeat(200));
        let text = write(&spiral_2d(), &header);
        assert!(text.lines().all(|l| l.len() == 80 && l.is_ascii()));
        assert_eq!(text.lines().filter(|l| &l[72..73] == "S").count(), 3);
        assert!(!text.contains('é'));
    }
}
