//! Markdown tables and the growth exponent.

use crate::single::SingleResult;
use serde::{Deserialize, Serialize};
use std::fmt::Write;

/// A table row's label and how to print its cell for one result.
type Cell = Box<dyn Fn(&SingleResult) -> String>;

/// The outcome of one (dimension, shape, size) case.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct Case {
    /// 2 or 3.
    pub dimension: usize,
    /// Shape name.
    pub shape: String,
    /// Requested number of points.
    pub points: usize,
    /// The measurements, or `None` when the child failed or timed out.
    pub result: Option<SingleResult>,
    /// Why there is no result.
    pub failure: Option<String>,
}

/// Least-squares slope of `log y` against `log x` (the growth exponent: 1 = linear,
/// ≈ 1.1 over 10⁴…10⁶ = N log N, 2 = quadratic). `None` for fewer than two usable points.
pub fn loglog_slope(xy: &[(f64, f64)]) -> Option<f64> {
    let pts: Vec<(f64, f64)> = xy
        .iter()
        .filter(|(x, y)| *x > 0.0 && *y > 0.0)
        .map(|(x, y)| (x.ln(), y.ln()))
        .collect();
    if pts.len() < 2 {
        return None;
    }
    let n = pts.len() as f64;
    let mx = pts.iter().map(|p| p.0).sum::<f64>() / n;
    let my = pts.iter().map(|p| p.1).sum::<f64>() / n;
    let sxx: f64 = pts.iter().map(|p| (p.0 - mx).powi(2)).sum();
    let sxy: f64 = pts.iter().map(|p| (p.0 - mx) * (p.1 - my)).sum();
    (sxx > 0.0).then(|| sxy / sxx)
}

fn ms(x: f64) -> String {
    if x >= 10_000.0 {
        format!("{:.1} s", x / 1e3)
    } else if x >= 100.0 {
        format!("{x:.0}")
    } else {
        format!("{x:.1}")
    }
}

fn cell(c: Option<crate::measure::Cost>) -> String {
    match c {
        Some(c) => format!("{} / {}", ms(c.wall_ms), ms(c.cpu_ms)),
        None => "—".to_string(),
    }
}

fn size_label(n: usize) -> String {
    let e = (n as f64).log10();
    if n >= 10 && (e - e.round()).abs() < 1e-9 {
        format!("10^{}", e.round() as i32)
    } else {
        n.to_string()
    }
}

/// The per-stage table (rows = stages, columns = sizes; "wall / CPU" in ms) of the cases of
/// one dimension and shape, followed by the summary table and the growth exponents.
pub fn markdown(cases: &[Case]) -> String {
    let mut out = String::new();
    let mut groups: Vec<(usize, String)> = Vec::new();
    for c in cases {
        if !groups.contains(&(c.dimension, c.shape.clone())) {
            groups.push((c.dimension, c.shape.clone()));
        }
    }
    for (dim, shape) in groups {
        let group: Vec<&Case> = cases
            .iter()
            .filter(|c| c.dimension == dim && c.shape == shape)
            .collect();
        let _ = writeln!(out, "### {dim}D {shape}\n");
        let _ = writeln!(
            out,
            "Per stage, wall ms / CPU ms (user+sys, all threads). \"alone\" = the stage run again by itself after the pipeline.\n"
        );
        let mut header = "| stage |".to_string();
        let mut rule = "|---|".to_string();
        for c in &group {
            let _ = write!(header, " {} |", size_label(c.points));
            rule.push_str("---:|");
        }
        let _ = writeln!(out, "{header}\n{rule}");
        let max_passes = group
            .iter()
            .filter_map(|c| c.result.as_ref().map(|r| r.passes.len()))
            .max()
            .unwrap_or(0);
        let mut rows: Vec<(String, Cell)> = vec![
            (
                "read (file → points)".into(),
                Box::new(|r| cell(Some(r.read))),
            ),
            (
                "EMST of all input points (alone; the pipeline builds it only on the working subset)".into(),
                Box::new(|r| cell(Some(r.emst))),
            ),
        ];
        for k in 0..max_passes {
            rows.push((
                format!("thinning pass {} (alone)", k + 1),
                Box::new(move |r| match r.passes.get(k) {
                    Some(p) => format!(
                        "{} · {}k moved · {} nbrs",
                        cell(p.cost),
                        (p.moved as f64 / 1e3).round(),
                        p.median_neighbours
                    ),
                    None => "—".into(),
                }),
            ));
        }
        rows.extend([
            (
                "thinning, all passes (alone)".to_string(),
                Box::new(|r: &SingleResult| cell(r.thinning_alone))
                    as Box<dyn Fn(&SingleResult) -> String>,
            ),
            (
                "thinning in the pipeline (wall)".into(),
                Box::new(|r| ms(r.pipeline_stage_wall_ms[0])),
            ),
            (
                "ordering (alone)".into(),
                Box::new(|r| cell(Some(r.ordering))),
            ),
            (
                "ordering in the pipeline (wall)".into(),
                Box::new(|r| ms(r.pipeline_stage_wall_ms[1])),
            ),
            ("fit (alone)".into(), Box::new(|r| cell(Some(r.fit)))),
            (
                "fit in the pipeline (wall)".into(),
                Box::new(|r| ms(r.pipeline_stage_wall_ms[2])),
            ),
            ("JSON write".into(), Box::new(|r| cell(Some(r.write)))),
            (
                "**total: file in → result out**".into(),
                Box::new(|r| format!("**{}**", cell(Some(r.total)))),
            ),
        ]);
        for (name, f) in &rows {
            let mut line = format!("| {name} |");
            for c in &group {
                let v = match (&c.result, &c.failure) {
                    (Some(r), _) => f(r),
                    (None, Some(why)) => why.clone(),
                    (None, None) => "—".into(),
                };
                let _ = write!(line, " {v} |");
            }
            let _ = writeln!(out, "{line}");
        }
        let _ = writeln!(out);
        let _ = writeln!(
            out,
            "| points | total wall s | total CPU s | CPU/wall | peak RSS MiB | peak bytes/point | … before JSON | passes | ordered pts | ctrl pts | Hausdorff/r | mean/r | coverage |\n|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|"
        );
        for c in &group {
            match &c.result {
                Some(r) => {
                    let peak = r.peak_rss_pipeline.unwrap_or(0) as f64;
                    let _ = writeln!(
                        out,
                        "| {} | {:.2} | {:.2} | {:.2} | {:.0} | {:.0} | {} | {} | {} | {} | {:.3} | {:.3} | {:.1}% |",
                        r.points,
                        r.total.wall_ms / 1e3,
                        r.total.cpu_ms / 1e3,
                        r.total.cpu_ms / r.total.wall_ms,
                        peak / (1024.0 * 1024.0),
                        peak / r.points as f64,
                        r.peak_rss_reconstruct
                            .map_or("—".to_string(), |b| format!("{:.0}", b as f64 / r.points as f64)),
                        r.passes.len(),
                        r.ordered_points,
                        r.control_points,
                        r.hausdorff_r,
                        r.mean_r,
                        100.0 * r.coverage
                    );
                }
                None => {
                    let _ = writeln!(
                        out,
                        "| {} | {} | | | | | | | | | | | |",
                        c.points,
                        c.failure.as_deref().unwrap_or("—")
                    );
                }
            }
        }
        let ok: Vec<&SingleResult> = group.iter().filter_map(|c| c.result.as_ref()).collect();
        let series = |f: &dyn Fn(&SingleResult) -> f64| -> Vec<(f64, f64)> {
            ok.iter().map(|r| (r.points as f64, f(r))).collect()
        };
        let fmt = |s: Option<f64>| s.map_or("—".into(), |s| format!("{s:.2}"));
        let _ = writeln!(
            out,
            "\nGrowth exponent (log-log least-squares slope over {} sizes): total wall {}, total CPU {}, EMST wall {}, thinning wall {}.\n",
            ok.len(),
            fmt(loglog_slope(&series(&|r| r.total.wall_ms))),
            fmt(loglog_slope(&series(&|r| r.total.cpu_ms))),
            fmt(loglog_slope(&series(&|r| r.emst.wall_ms))),
            fmt(loglog_slope(&series(&|r| r.pipeline_stage_wall_ms[0]))),
        );
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn slope_of_a_power_law_is_its_exponent() {
        let xy: Vec<(f64, f64)> = [1e4, 1e5, 1e6].iter().map(|&x| (x, 3.0 * x * x)).collect();
        assert!((loglog_slope(&xy).unwrap() - 2.0).abs() < 1e-12);
    }

    #[test]
    fn slope_needs_two_points() {
        assert_eq!(loglog_slope(&[(10.0, 1.0)]), None);
        assert_eq!(loglog_slope(&[(10.0, 1.0), (10.0, 2.0)]), None);
    }

    #[test]
    fn sizes_are_labelled_as_powers_of_ten() {
        assert_eq!(size_label(100_000), "10^5");
        assert_eq!(size_label(2500), "2500");
    }

    #[test]
    fn a_failed_case_shows_its_reason() {
        let md = markdown(&[Case {
            dimension: 2,
            shape: "spiral".into(),
            points: 1000,
            result: None,
            failure: Some("timeout after 5 s".into()),
        }]);
        assert!(md.contains("timeout after 5 s"));
    }
}
