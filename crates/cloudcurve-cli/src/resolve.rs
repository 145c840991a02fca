//! Raw flags → library parameters (ripgrep's LowArgs → HiArgs step). Range checks live in the
//! library, which names the offending parameter; this only maps spellings.
//!
//! Every default is the library's: the parameters start from its `Default` values and only
//! the flags given change them. The `*_defaults` functions render those same values for the
//! help (`[default: …]`), so the help cannot disagree with what a run uses.

use crate::args::{GraphArgs, PipeArgs, PipelineArgs, ReadArgs, ReconstructArgs, RevolveArgs};
use anyhow::{anyhow, Result};
use cloudcurve::graph::GraphParams;
use cloudcurve::io::ReadOptions;
use cloudcurve::pipe::{PipeParams, DEFAULT_MESH_SEGMENTS};
use cloudcurve::reconstruct::ReconstructParams;
use cloudcurve::revolve::{Kind, RevolveParams};

/// Builds the pipeline parameters from the `reconstruct` flags.
pub fn reconstruct_params(a: &ReconstructArgs) -> Result<ReconstructParams> {
    let mut p = pipeline_params(&a.pipeline)?;
    if a.closed {
        p.closed = Some(true);
    } else if a.open {
        p.closed = Some(false);
    }
    if let Some(x) = a.component {
        p.component = Some(x);
    }
    if a.no_corners {
        p.corners.enabled = false;
    }
    if a.no_refine {
        p.refine = false;
    }
    if let Some(x) = a.corner_angle {
        p.corners.min_angle_deg = x;
    }
    Ok(p)
}

/// Builds the network parameters from the `graph` flags.
pub fn graph_params(a: &GraphArgs) -> Result<GraphParams> {
    let mut p = GraphParams::default().with_reconstruct(pipeline_params(&a.pipeline)?);
    if let Some(x) = a.max_turn {
        p.max_turn_degrees = x;
    }
    if let Some(x) = a.spur_factor {
        p.spur_factor = x;
    }
    if let Some(x) = a.min_part {
        p.min_part = x;
    }
    Ok(p)
}

/// Applies the flags `reconstruct` and `graph` share onto the library's defaults.
fn pipeline_params(a: &PipelineArgs) -> Result<ReconstructParams> {
    let mut p = ReconstructParams::default();
    let thin = &mut p.thin;
    if let Some(x) = a.h0 {
        thin.h0 = Some(x);
    }
    if let Some(x) = a.eps_h {
        thin.eps_h = Some(x);
    }
    if let Some(x) = a.rho0 {
        thin.rho0 = x;
        // A given ρ₀ is used as given: no second attempt for very thick curves.
        thin.thick_retry = false;
    }
    if let Some(x) = a.h_max {
        thin.h_max = Some(x);
    }
    if a.fixed_h {
        thin.adaptive = false;
    }
    if let Some(x) = &a.neighbourhood {
        thin.neighbourhood = x.parse().map_err(|e: String| anyhow!(e))?;
    }
    if let Some(x) = &a.weight {
        thin.weight = x.parse().map_err(|e: String| anyhow!(e))?;
    }
    if let Some(x) = a.tolerance {
        thin.tolerance = Some(x);
    }
    if let Some(x) = a.passes {
        thin.max_passes = x;
    }
    if let Some(x) = a.min_neighbours {
        thin.min_neighbours = x;
    }
    if let Some(x) = a.max_neighbours {
        thin.max_neighbours = x;
    }
    if let Some(x) = a.work_points {
        thin.work_points = x;
    }

    if let Some(x) = a.h {
        p.order_h = Some(x);
    }
    if let Some(x) = a.seed {
        p.seed = x;
    }
    if let Some(x) = a.degree {
        p.degree = x;
    }
    if let Some(x) = a.control_points {
        p.control_points = Some(x);
    }
    if let Some(x) = a.fit_tolerance {
        p.fit_tolerance = Some(x);
    }
    if let Some(x) = a.samples {
        p.samples = x;
    }

    let outliers = &mut p.outliers;
    if a.keep_outliers {
        outliers.enabled = false;
    }
    if let Some(x) = a.outlier_k {
        outliers.k = x;
    }
    if let Some(x) = a.outlier_factor {
        outliers.factor = x;
    }
    if let Some(x) = a.outlier_local_factor {
        outliers.local_factor = x;
    }
    Ok(p)
}

/// Builds the pipe parameters from the `pipe` flags.
pub fn pipe_params(a: &PipeArgs) -> PipeParams {
    let mut p = PipeParams::default();
    if let Some(x) = a.radius {
        p.radius = Some(x);
    }
    if let Some(x) = a.seed {
        p.spine.seed = x;
    }
    p
}

/// Vertices per cross-section of the `pipe` mesh.
pub fn mesh_segments(a: &PipeArgs) -> usize {
    a.segments.unwrap_or(DEFAULT_MESH_SEGMENTS)
}

/// The readers' options: the library's, with `--max-points` and `--class` when given.
pub fn read_options(a: &ReadArgs) -> ReadOptions {
    let mut options = ReadOptions::default();
    if let Some(n) = a.max_points {
        options = options.with_max_points(n);
    }
    if !a.classes.is_empty() {
        options = options.with_classes(Some(a.classes.clone()));
    }
    options
}

/// The library's value of every `reconstruct` flag that has one, by clap id (the field of
/// [`ReconstructArgs`]), as the help shows it.
pub fn reconstruct_defaults() -> Vec<(&'static str, String)> {
    let mut out = pipeline_defaults();
    out.push((
        "corner_angle",
        ReconstructParams::default()
            .corners
            .min_angle_deg
            .to_string(),
    ));
    out
}

/// The library's value of every `graph` flag that has one, by clap id (the field of
/// [`GraphArgs`] or of its flattened [`PipelineArgs`]), as the help shows it.
pub fn graph_defaults() -> Vec<(&'static str, String)> {
    let g = GraphParams::default();
    let mut out = pipeline_defaults();
    out.extend([
        ("max_turn", g.max_turn_degrees.to_string()),
        ("spur_factor", g.spur_factor.to_string()),
        ("min_part", g.min_part.to_string()),
    ]);
    out
}

/// The library's value of every flag of [`PipelineArgs`] that has one.
fn pipeline_defaults() -> Vec<(&'static str, String)> {
    let p = ReconstructParams::default();
    let (thin, outliers) = (&p.thin, &p.outliers);
    vec![
        ("max_points", ReadOptions::default().max_points.to_string()),
        ("seed", p.seed.to_string()),
        ("outlier_k", outliers.k.to_string()),
        ("outlier_factor", outliers.factor.to_string()),
        ("outlier_local_factor", outliers.local_factor.to_string()),
        ("rho0", thin.rho0.to_string()),
        ("neighbourhood", thin.neighbourhood.name().to_string()),
        ("weight", thin.weight.name().to_string()),
        ("passes", thin.max_passes.to_string()),
        ("min_neighbours", thin.min_neighbours.to_string()),
        ("max_neighbours", thin.max_neighbours.to_string()),
        ("work_points", thin.work_points.to_string()),
        ("degree", p.degree.to_string()),
        ("samples", p.samples.to_string()),
    ]
}

/// The library's value of every `pipe` flag that has one, by clap id (the field of
/// [`PipeArgs`]), as the help shows it.
pub fn pipe_defaults() -> Vec<(&'static str, String)> {
    vec![
        ("max_points", ReadOptions::default().max_points.to_string()),
        ("seed", PipeParams::default().spine.seed.to_string()),
        ("segments", DEFAULT_MESH_SEGMENTS.to_string()),
    ]
}

/// Mesh steps per turn of the `revolve` surface.
pub const DEFAULT_REVOLVE_SEGMENTS: usize = 96;

/// The library's parameters of `revolve`.
pub fn revolve_params(a: &RevolveArgs) -> RevolveParams {
    let mut p = RevolveParams::default();
    if let Some(x) = a.seed {
        p = p.with_seed(x);
    }
    if let Some(n) = a.refine_points {
        p = p.with_refine_points(n);
    }
    p.with_kind(match a.kind.as_deref() {
        Some("revolution") => Some(Kind::Revolution),
        Some("helical") => Some(Kind::Helical),
        _ => None,
    })
}

/// The library's value of every `revolve` flag that has one, by clap id.
pub fn revolve_defaults() -> Vec<(&'static str, String)> {
    vec![
        ("max_points", ReadOptions::default().max_points.to_string()),
        ("seed", RevolveParams::default().profile.seed.to_string()),
        ("segments", DEFAULT_REVOLVE_SEGMENTS.to_string()),
        (
            "refine_points",
            RevolveParams::default().refine_points.to_string(),
        ),
    ]
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::args::{Cli, Command};
    use clap::Parser;

    fn reconstruct(flags: &[&str]) -> ReconstructParams {
        let args = ["cloudcurve", "reconstruct", "in.xyz", "-o", "out.json"];
        let cli = Cli::try_parse_from(args.iter().chain(flags)).unwrap();
        match cli.command {
            Command::Reconstruct(a) => reconstruct_params(&a).unwrap(),
            _ => unreachable!(),
        }
    }

    fn pipe(flags: &[&str]) -> (PipeParams, usize, ReadOptions) {
        let args = ["cloudcurve", "pipe", "in.xyz", "-o", "out.json"];
        let cli = Cli::try_parse_from(args.iter().chain(flags)).unwrap();
        match cli.command {
            Command::Pipe(a) => (pipe_params(&a), mesh_segments(&a), read_options(&a.read)),
            _ => unreachable!(),
        }
    }

    #[test]
    fn without_flags_the_parameters_are_the_library_defaults() {
        assert_eq!(reconstruct(&[]), ReconstructParams::default());
        let (params, segments, options) = pipe(&[]);
        assert_eq!(params, PipeParams::default());
        assert_eq!(segments, DEFAULT_MESH_SEGMENTS);
        assert_eq!(options, ReadOptions::default());
    }

    #[test]
    fn every_reconstruct_flag_sets_its_parameter() {
        let p = reconstruct(&[
            "--h0=0.5",
            "--eps-h=0.125",
            "--rho0=0.8",
            "--h-max=9",
            "--fixed-h",
            "--neighbourhood=ball",
            "--weight=gaussian",
            "--tolerance=0.01",
            "--passes=3",
            "--min-neighbours=7",
            "--max-neighbours=500",
            "--work-points=1234",
            "--h=0.25",
            "--seed=5",
            "--degree=3",
            "--control-points=20",
            "--fit-tolerance=0.02",
            "--closed",
            "--samples=77",
            "--component=1",
            "--keep-outliers",
            "--outlier-k=5",
            "--outlier-factor=6",
            "--outlier-local-factor=7",
        ]);
        let mut want = ReconstructParams::default();
        want.thin.h0 = Some(0.5);
        want.thin.eps_h = Some(0.125);
        want.thin.rho0 = 0.8;
        want.thin.thick_retry = false; // a given ρ₀ is used as given
        want.thin.h_max = Some(9.0);
        want.thin.adaptive = false;
        want.thin.neighbourhood = "ball".parse().unwrap();
        want.thin.weight = "gaussian".parse().unwrap();
        want.thin.tolerance = Some(0.01);
        want.thin.max_passes = 3;
        want.thin.min_neighbours = 7;
        want.thin.max_neighbours = 500;
        want.thin.work_points = 1234;
        want.order_h = Some(0.25);
        want.seed = 5;
        want.degree = 3;
        want.control_points = Some(20);
        want.fit_tolerance = Some(0.02);
        want.closed = Some(true);
        want.samples = 77;
        want.component = Some(1);
        want.outliers.enabled = false;
        want.outliers.k = 5;
        want.outliers.factor = 6.0;
        want.outliers.local_factor = 7.0;
        assert_eq!(p, want);
        assert_eq!(reconstruct(&["--open"]).closed, Some(false));
    }

    fn graph(flags: &[&str]) -> (GraphParams, ReadOptions) {
        let args = ["cloudcurve", "graph", "in.xyz", "-o", "out.json"];
        let cli = Cli::try_parse_from(args.iter().chain(flags)).unwrap();
        match cli.command {
            Command::Graph(a) => (graph_params(&a).unwrap(), read_options(&a.pipeline.read)),
            _ => unreachable!(),
        }
    }

    #[test]
    fn every_graph_flag_sets_its_parameter() {
        let (p, options) = graph(&[]);
        assert_eq!(p, GraphParams::default());
        assert_eq!(options, ReadOptions::default());
        let (p, options) = graph(&[
            "--max-turn=30",
            "--spur-factor=1.5",
            "--min-part=40",
            "--h0=0.5",
            "--rho0=0.8",
            "--seed=3",
            "--keep-outliers",
            "--degree=3",
            "--samples=200",
            "--max-points=99",
        ]);
        let mut want = GraphParams::default();
        want.max_turn_degrees = 30.0;
        want.spur_factor = 1.5;
        want.min_part = 40;
        want.reconstruct.thin.h0 = Some(0.5);
        want.reconstruct.thin.rho0 = 0.8;
        want.reconstruct.thin.thick_retry = false;
        want.reconstruct.seed = 3;
        want.reconstruct.outliers.enabled = false;
        want.reconstruct.degree = 3;
        want.reconstruct.samples = 200;
        assert_eq!(p, want);
        assert_eq!(options, ReadOptions::default().with_max_points(99));
        // The flags that make no sense for a network are not offered.
        for flag in ["--component=1", "--closed", "--open"] {
            let args = ["cloudcurve", "graph", "in.xyz", "-o", "out.json", flag];
            assert!(Cli::try_parse_from(args).is_err(), "{flag}");
        }
    }

    #[test]
    fn every_pipe_flag_sets_its_parameter() {
        let (p, segments, options) = pipe(&[
            "--radius=0.5",
            "--seed=9",
            "--segments=7",
            "--max-points=99",
        ]);
        let want = PipeParams::default().with_radius(Some(0.5)).with_seed(9);
        assert_eq!(p, want);
        assert_eq!(segments, 7);
        assert_eq!(options, ReadOptions::default().with_max_points(99));
    }

    #[test]
    fn class_lists_repeat_and_split_on_commas() {
        let (_, _, options) = pipe(&["--class", "14,13", "--class=2"]);
        assert_eq!(
            options,
            ReadOptions::default().with_classes(Some(vec![14, 13, 2]))
        );
        for bad in ["--class=256", "--class=-1", "--class=wire", "--class=14,,2"] {
            let args = ["cloudcurve", "pipe", "in.las", "-o", "out.json", bad];
            assert!(Cli::try_parse_from(args).is_err(), "{bad}");
        }
    }

    #[test]
    fn the_help_defaults_name_existing_flags() {
        // `args::command` panics on an id that is not a flag; clap checks the rest.
        crate::args::command().debug_assert();
    }
}
