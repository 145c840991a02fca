//! Raw command-line flags (clap derive). Checked and resolved in `resolve.rs`.
//!
//! A flag whose value the library chooses when it is absent is an `Option` without a clap
//! default: `resolve.rs` starts from the library's parameters and applies only the flags
//! given, and [`command`] writes the library's value into the flag's help.

use crate::resolve;
use clap::{Args, CommandFactory, FromArgMatches, Parser, Subcommand};
use std::path::PathBuf;

/// Parses the command line (exiting with clap's message and status 2 on a bad one).
pub fn parse() -> Cli {
    let mut cmd = command();
    let mut matches = cmd.get_matches_mut();
    Cli::from_arg_matches_mut(&mut matches).unwrap_or_else(|e| e.format(&mut cmd).exit())
}

/// The command line's definition, with `[default: …]` in the help of every flag whose
/// default is the library's, rendered from the library's value
/// ([`resolve::reconstruct_defaults`], [`resolve::pipe_defaults`],
/// [`resolve::graph_defaults`]).
pub fn command() -> clap::Command {
    Cli::command()
        .mut_subcommand("reconstruct", |c| {
            with_defaults(c, &resolve::reconstruct_defaults())
        })
        .mut_subcommand("pipe", |c| with_defaults(c, &resolve::pipe_defaults()))
        .mut_subcommand("graph", |c| with_defaults(c, &resolve::graph_defaults()))
        .mut_subcommand("revolve", |c| {
            with_defaults(c, &resolve::revolve_defaults())
        })
}

/// Appends ` [default: VALUE]` to the help of each flag `(id, VALUE)` of `defaults`, as clap
/// does for its own defaults. Panics on an id that is not a flag of `cmd`.
fn with_defaults(mut cmd: clap::Command, defaults: &[(&'static str, String)]) -> clap::Command {
    for (id, value) in defaults {
        cmd = cmd.mut_arg(*id, |arg| {
            let help = arg.get_help().map(ToString::to_string).unwrap_or_default();
            let long_help = arg.get_long_help().map(ToString::to_string);
            let arg = arg.help(format!("{help} [default: {value}]"));
            match long_help {
                Some(long) => arg.long_help(format!("{long} [default: {value}]")),
                None => arg,
            }
        });
    }
    cmd
}

/// Reconstruct smooth B-spline curves from unorganized, thick 2D/3D point clouds
/// (In-Kwon Lee, "Curve reconstruction from unorganized points", CAGD 2000).
#[derive(Debug, Parser)]
#[command(name = "cloudcurve", version, about, long_about = None)]
pub struct Cli {
    /// Worker threads [default: one per core; RAYON_NUM_THREADS also works].
    #[arg(long, global = true)]
    pub threads: Option<usize>,
    /// What to do.
    #[command(subcommand)]
    pub command: Command,
}

/// The subcommands.
#[derive(Debug, Subcommand)]
pub enum Command {
    /// Thin a point cloud, order it and fit a B-spline; write the result as JSON.
    #[command(
        allow_negative_numbers = true,
        after_help = "EXAMPLES:\n  \
        cloudcurve reconstruct data/spiral.xyz -o out/spiral.json --svg out/spiral.svg\n  \
        cloudcurve reconstruct scan.ply -o scan.json --rho0 0.8 --control-points 40\n  \
        cloudcurve reconstruct scan.xyz -o scan.json --cad scan.dxf --cad scan.igs --cad scan.step\n  \
        cat cloud.csv | cloudcurve reconstruct - -o result.json --fixed-h --h0 1.0"
    )]
    Reconstruct(Box<ReconstructArgs>),
    /// Write a seeded synthetic cloud with its true centre curve (paper §5).
    #[command(after_help = "EXAMPLES:\n  \
        cloudcurve generate spiral -n 1000 --seed 1 -o spiral.xyz --truth spiral-centre.xyz\n  \
        cloudcurve generate sine -n 10000 --thickness varying --ratio 3 -o sine.ply\n  \
        cloudcurve generate helix -n 5000 -o helix.xyz\n  \
        cloudcurve generate pipe --spine trefoil -n 1000 --radius 0.3 --perturbation 0.02 --random-normal-signs -o pipe.xyz\n\n\
        SHAPES:\n  2D: sine, spiral, arc, ellipse\n  3D: helix, trefoil, spiral3\n  \
        pipe: points with normals on a pipe surface around --spine (x y z nx ny nz)\n  \
        surface: points with normals on a kinematic --surface (vase, bottle, bowl, torus,\n  \
        goblet, screw, spring), for `cloudcurve revolve`")]
    Generate(GenerateArgs),
    /// Reconstruct a pipe surface from points with normals: radius, spine and a rebuilt
    /// pipe (paper §6, Fig. 17); refuses input that is not a pipe (exit status 2).
    #[command(after_help = "EXAMPLES:\n  \
        cloudcurve generate pipe --spine helix -n 1000 --radius 0.5 -o pipe.xyz\n  \
        cloudcurve pipe pipe.xyz -o pipe.json --svg pipe.svg --mesh pipe.stl\n  \
        cloudcurve pipe scan.ply -o scan.json --radius 2.5 --mesh scan.obj --segments 48\n  \
        cloudcurve pipe pipe.xyz -o pipe.json --cad spine.igs --cad spine.step\n\n\
        INPUT: 6 columns x y z nx ny nz (or PLY with nx ny nz); normals may point in or out,\n  \
        with any mix of signs. Without normals they are estimated by local PCA.")]
    Pipe(PipeArgs),
    /// Reconstruct a surface of revolution or a helical surface from points with normals:
    /// axis, pitch, profile curve and the rebuilt surface (the paper's Fig. 1); refuses a
    /// plane, a sphere or a free-form surface (exit status 2).
    #[command(after_help = "EXAMPLES:\n  \
        cloudcurve generate surface --surface vase -n 20000 -o vase.xyz\n  \
        cloudcurve revolve vase.xyz -o vase.json --svg vase.svg --mesh vase.stl\n  \
        cloudcurve revolve screw.ply -o screw.json --cad screw.step --cad screw.igs\n  \
        cloudcurve revolve part.xyz -o part.json --kind revolution --profile-cad profile.dxf\n\n\
        INPUT: 6 columns x y z nx ny nz (or PLY with nx ny nz); normals of any sign. Without\n  \
        normals they are estimated by local PCA. A scan of part of the way round is fine.\n\n\
        OUTPUT: the axis (point, direction, reference), the pitch (translation per radian;\n  \
        0 for a surface of revolution) and the profile (rho, z) in the half-plane of the\n  \
        reference, z along the direction from the axis point.")]
    Revolve(RevolveArgs),
    /// Reconstruct every curve of a cloud as a network: curves, their free ends, junctions
    /// and crossings; write the network as JSON.
    #[command(
        allow_negative_numbers = true,
        after_help = "EXAMPLES:\n  \
        cloudcurve graph wires.xyz -o wires.json --svg wires.svg\n  \
        cloudcurve graph tree.ply -o tree.json --swc tree.swc --ply tree-edges.ply\n  \
        cloudcurve graph strokes.xyz -o strokes.json --cad strokes.dxf --cad strokes.step --max-turn 30\n\n\
        NETWORK: each part of the cloud (cut at gaps wider than 2h) is a sub-network; parts of\n  \
        fewer than --min-part thin points are noise. A curve continues through a node when it\n  \
        turns there by less than --max-turn degrees, so an X is two curves and a T the bar plus\n  \
        the stem. Ends, junctions and crossings are the nodes."
    )]
    Graph(Box<GraphArgs>),
}

/// Flags of `cloudcurve reconstruct`.
#[derive(Debug, Args)]
pub struct ReconstructArgs {
    /// Input cloud: .xyz/.txt/.csv/.asc/.pts (2, 3 or 6 columns), .ply, or .las/.laz (LAS
    /// 1.0-1.4, LASzip; see --class); `-` reads standard input.
    pub input: PathBuf,
    /// Output JSON (`cloudcurve-result`), written atomically.
    #[arg(short, long)]
    pub output: PathBuf,
    /// Also write an SVG figure of every stage.
    #[arg(long, value_name = "FIG.svg")]
    pub svg: Option<PathBuf>,
    /// Also write the thin cloud as PLY.
    #[arg(long, value_name = "FILE.ply")]
    pub thin_ply: Option<PathBuf>,
    /// Also write the sampled curve as a PLY polyline (vertices and edges).
    #[arg(long, value_name = "FILE.ply")]
    pub curve_ply: Option<PathBuf>,
    /// Also write the sampled curve as an OBJ polyline (one `l` element).
    #[arg(long, value_name = "FILE.obj")]
    pub curve_obj: Option<PathBuf>,
    /// Also write the curve samples as CSV (x,y[,z],u: with their curve parameters).
    #[arg(long, value_name = "FILE.csv")]
    pub samples_csv: Option<PathBuf>,
    /// Also write the input cloud as PLY (z = 0 for 2D input).
    #[arg(long, value_name = "FILE.ply")]
    pub points_ply: Option<PathBuf>,
    /// Also write the fitted B-spline for CAD, format by extension: .dxf (DXF R2000 SPLINE),
    /// .igs/.iges (IGES entity 126), .step/.stp (STEP AP214); repeat for several files.
    #[arg(long, value_name = "FILE.dxf|igs|step")]
    pub cad: Vec<PathBuf>,
    /// Reconstruct only the K-th largest part of a cloud that falls apart into separate parts
    /// (0 = the largest); without it such a cloud is refused with the parts' sizes.
    #[arg(long, value_name = "K", help_heading = "Ordering and fit")]
    pub component: Option<usize>,
    /// The flags shared with `graph`: input limit, seed, outliers, thinning and fit.
    #[command(flatten)]
    pub pipeline: PipelineArgs,
    /// Force a closed curve.
    #[arg(long, conflicts_with = "open", help_heading = "Ordering and fit")]
    pub closed: bool,
    /// Force an open curve.
    #[arg(long, help_heading = "Ordering and fit")]
    pub open: bool,
    /// Keep the curve of the working subset: do not refine it with every kept point (by
    /// default a cloud of at least twice --work-points points is, docs/METHOD.md §2.8c).
    #[arg(long, help_heading = "Ordering and fit")]
    pub no_refine: bool,
    /// Fit one smooth curve: do not look for sharp corners (by default a corner, where the
    /// curve turns by at least --corner-angle within about a thickness, is kept sharp and
    /// listed in the JSON's "corners").
    #[arg(long, help_heading = "Corners")]
    pub no_corners: bool,
    /// Smallest turning angle of a sharp corner, in degrees (0 = straight on, 180 = back).
    #[arg(
        long,
        value_name = "DEGREES",
        conflicts_with = "no_corners",
        help_heading = "Corners"
    )]
    pub corner_angle: Option<f64>,

    /// Also write the arrays with one entry per kept input point: `thin_points` (where each
    /// point moved to) and `thin_indices` (which input point each is). Left out by default:
    /// at 10⁶ points they are most of a 65 MB document.
    #[arg(long)]
    pub per_point: bool,
    /// Add per-stage wall times to the JSON (makes the output differ between runs).
    #[arg(long)]
    pub timings: bool,
    /// Print nothing on success.
    #[arg(short, long)]
    pub quiet: bool,
}

/// The reader flags every command that reads a cloud has (flattened into each).
#[derive(Debug, Args)]
pub struct ReadArgs {
    /// Refuse input files with more points than this (a guard against absurd inputs).
    #[arg(long, value_name = "N")]
    pub max_points: Option<usize>,
    /// LAS/LAZ input: keep only the points of these ASPRS classes (e.g. 14 wire conductors,
    /// 13 wire guards, 2 ground); repeat or separate with commas [default: every point].
    #[arg(long = "class", value_name = "N[,N...]", value_delimiter = ',')]
    pub classes: Vec<u8>,
}

/// The flags `reconstruct` and `graph` share (flattened into both): the input limit, the
/// seed and every outlier, thinning and fit flag.
#[derive(Debug, Args)]
pub struct PipelineArgs {
    #[command(flatten)]
    pub read: ReadArgs,
    /// Seed of every random choice (the ordering's start point).
    #[arg(long)]
    pub seed: Option<u64>,

    /// Keep every point: skip the density test that sets scattered outliers aside before
    /// thinning (points cut off from the cloud at --outlier-factor × the median k-th neighbour
    /// distance, or much sparser than their neighbours).
    #[arg(long, help_heading = "Outliers")]
    pub keep_outliers: bool,
    /// Neighbour k of the outlier density test.
    #[arg(long, help_heading = "Outliers")]
    pub outlier_k: Option<usize>,
    /// Points closer than this multiple of the median k-th neighbour distance are linked;
    /// parts of fewer than 2k linked points are outliers.
    #[arg(long, help_heading = "Outliers")]
    pub outlier_factor: Option<f64>,
    /// A point is also an outlier when its k-th neighbour distance exceeds this multiple of its
    /// neighbours' median.
    #[arg(long, help_heading = "Outliers")]
    pub outlier_local_factor: Option<f64>,

    /// Initial MLS radius H₀ [default: 0.4 × the median radius of a pilot run of Algorithm 2
    /// with ball neighbourhoods].
    #[arg(long, help_heading = "Thinning")]
    pub h0: Option<f64>,
    /// Increment ε_h of H in Algorithm 2 [default: H₀ / 4].
    #[arg(long, help_heading = "Thinning")]
    pub eps_h: Option<f64>,
    /// Correlation threshold ρ₀ in (0, 1): H grows while ρ < ρ₀.
    #[arg(long, help_heading = "Thinning")]
    pub rho0: Option<f64>,
    /// Largest H [default: 0.2 × bounding-box diagonal, at least 2 H₀].
    #[arg(long, help_heading = "Thinning")]
    pub h_max: Option<f64>,
    /// Use a fixed H = H₀ instead of Algorithm 2 (the paper's Fig. 8(b)).
    #[arg(long, help_heading = "Thinning")]
    pub fixed_h: bool,
    /// Neighbourhoods along the EMST (Algorithm 1) or plain balls (Fig. 5(a)).
    #[arg(long, value_parser = ["emst", "ball"], help_heading = "Thinning")]
    pub neighbourhood: Option<String>,
    /// Weight function: cubic (eq. 5) or gaussian (eq. 2).
    #[arg(long, value_parser = ["cubic", "gaussian"], help_heading = "Thinning")]
    pub weight: Option<String>,
    /// ε* tolerance: a point is moved while its error exceeds it [default: 0.1 × median ε* of pass 1].
    #[arg(long, help_heading = "Thinning")]
    pub tolerance: Option<f64>,
    /// Most thinning passes.
    #[arg(long, help_heading = "Thinning")]
    pub passes: Option<usize>,
    /// Fewest neighbours before the correlation is trusted.
    #[arg(long, help_heading = "Thinning")]
    pub min_neighbours: Option<usize>,
    /// A neighbourhood stops growing at this many points.
    #[arg(long, help_heading = "Thinning")]
    pub max_neighbours: Option<usize>,
    /// Larger clouds are thinned against an order-independent subsample of this many points.
    #[arg(long, help_heading = "Thinning")]
    pub work_points: Option<usize>,

    /// Ordering ball radius h (§5) [default: median MLS radius of the last pass, at least
    /// 3 × the median nearest-neighbour spacing].
    #[arg(long, help_heading = "Ordering and fit")]
    pub h: Option<f64>,
    /// B-spline degree.
    #[arg(long, help_heading = "Ordering and fit")]
    pub degree: Option<usize>,
    /// Number of control points [default: fewest meeting --fit-tolerance, at most half the fit
    /// points].
    #[arg(long, help_heading = "Ordering and fit")]
    pub control_points: Option<usize>,
    /// Largest RMS distance of the fit points from the curve, with an automatic number of
    /// control points [default: max(0.05 × max(estimated half-thickness, point spacing),
    /// roughness of the fit points, residual of the thin cloud)].
    #[arg(long, help_heading = "Ordering and fit")]
    pub fit_tolerance: Option<f64>,
    /// Number of curve samples in the result.
    #[arg(long, help_heading = "Ordering and fit")]
    pub samples: Option<usize>,
}

/// Flags of `cloudcurve graph`.
#[derive(Debug, Args)]
pub struct GraphArgs {
    /// Input cloud: .xyz/.txt/.csv/.asc/.pts (2, 3 or 6 columns), .ply, or .las/.laz (LAS
    /// 1.0-1.4, LASzip; see --class); `-` reads standard input.
    pub input: PathBuf,
    /// Output JSON (`cloudcurve-graph`), written atomically.
    #[arg(short, long)]
    pub output: PathBuf,
    /// Also write an SVG figure: the input, each curve in its own colour, and the nodes
    /// (ends as rings, junctions as squares, crossings as diamonds).
    #[arg(long, value_name = "FIG.svg")]
    pub svg: Option<PathBuf>,
    /// Also write every curve's B-spline into one CAD file, format by extension: .dxf (one
    /// SPLINE each), .igs/.iges (one entity 126 each), .step/.stp (one
    /// B_SPLINE_CURVE_WITH_KNOTS each); repeat for several files.
    #[arg(long, value_name = "FILE.dxf|igs|step")]
    pub cad: Vec<PathBuf>,
    /// Also write the sampled curves as PLY polylines (vertices and edges, every curve in one
    /// file).
    #[arg(long, value_name = "EDGES.ply")]
    pub ply: Option<PathBuf>,
    /// Also write the network as an SWC skeleton (id type x y z radius parent): each curve a
    /// chain of its samples with their half-thickness as radius, joined at the nodes.
    #[arg(long, value_name = "TREE.swc")]
    pub swc: Option<PathBuf>,
    /// The flags shared with `reconstruct`: input limit, seed, outliers, thinning and fit.
    #[command(flatten)]
    pub pipeline: PipelineArgs,
    /// Largest turn, in degrees, between two arms at a node for one to continue the other.
    #[arg(long, value_name = "DEGREES", help_heading = "Network")]
    pub max_turn: Option<f64>,
    /// Spurs shorter than this multiple of the estimated half-thickness (and than 2h) are
    /// pruned; so are spurs of stray points, however long.
    #[arg(long, help_heading = "Network")]
    pub spur_factor: Option<f64>,
    /// Parts with fewer thin points than this (or than 2 % of the largest part's) are noise,
    /// not curves.
    #[arg(long, value_name = "N", help_heading = "Network")]
    pub min_part: Option<usize>,
    /// Also write the arrays with one entry per input point: each curve's `point_indices`
    /// (the input points assigned to it) and `diagnostics.noise_indices`. Left out by default.
    #[arg(long)]
    pub per_point: bool,
    /// Add the wall time of the reconstruction to the JSON (makes the output differ between
    /// runs).
    #[arg(long)]
    pub timings: bool,
    /// Print nothing on success.
    #[arg(short, long)]
    pub quiet: bool,
}

/// Flags of `cloudcurve generate`.
#[derive(Debug, Args)]
pub struct GenerateArgs {
    /// Shape: sine, spiral, arc, ellipse (2D); helix, trefoil, spiral3 (3D); pipe (points with
    /// normals on a pipe surface around --spine).
    pub shape: String,
    /// Number of points.
    #[arg(short = 'n', long, default_value_t = 1000)]
    pub points: usize,
    /// Seed.
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// Thickness profile along the curve.
    #[arg(long, default_value = "constant", value_parser = ["constant", "varying"])]
    pub thickness: String,
    /// Ratio of largest to smallest half-thickness for `--thickness varying`.
    #[arg(long, default_value_t = 3.0)]
    pub ratio: f64,
    /// Mean half-thickness (tube radius in 3D) [default: the shape's].
    #[arg(long)]
    pub half_thickness: Option<f64>,
    /// Add this fraction of the points again as outliers, uniform over the bounding box
    /// (e.g. 0.02); the true centre curve is unchanged.
    #[arg(long, default_value_t = 0.0)]
    pub outliers: f64,
    /// Output cloud: .xyz/.txt/.csv or .ply.
    #[arg(short, long)]
    pub output: PathBuf,
    /// Also write the true centre curve (dense polyline) here.
    #[arg(long, value_name = "FILE")]
    pub truth: Option<PathBuf>,
    /// `pipe` only: the spine (helix, trefoil, spiral3).
    #[arg(long, default_value = "helix", help_heading = "Pipe surface")]
    pub spine: String,
    /// `pipe` only: the pipe radius [default: the spine's default tube radius].
    #[arg(long, help_heading = "Pipe surface")]
    pub radius: Option<f64>,
    /// `pipe` only: perturbation of positions and normals, as a fraction of the radius.
    #[arg(long, default_value_t = 0.02, help_heading = "Pipe surface")]
    pub perturbation: f64,
    /// `pipe` only: flip each normal with probability ½ (unoriented normals).
    #[arg(long, help_heading = "Pipe surface")]
    pub random_normal_signs: bool,
    /// `surface` only: the kinematic surface (vase, bottle, bowl, torus, goblet: surfaces of
    /// revolution; screw, spring: helical), at a random place and direction.
    #[arg(long, default_value = "vase", help_heading = "Kinematic surface")]
    pub surface: String,
    /// `surface` only: swept angle the scan covers, in degrees.
    #[arg(long, default_value_t = 360.0, help_heading = "Kinematic surface")]
    pub coverage: f64,
    /// `surface` only: position noise (standard deviation per coordinate, share of the size).
    #[arg(long, default_value_t = 0.005, help_heading = "Kinematic surface")]
    pub noise: f64,
    /// `surface` only: normal noise (radians per tangent direction); normals get random signs.
    #[arg(long, default_value_t = 0.02, help_heading = "Kinematic surface")]
    pub normal_noise: f64,
    /// Print nothing on success.
    #[arg(short, long)]
    pub quiet: bool,
}

/// Flags of `cloudcurve pipe`.
#[derive(Debug, Args)]
pub struct PipeArgs {
    /// Input: .xyz/.txt/.csv/.asc/.pts with 6 columns x y z nx ny nz or 3 (normals estimated),
    /// .ply, or .las/.laz (no normals: estimated); `-` reads standard input.
    pub input: PathBuf,
    /// Output JSON (`cloudcurve-result` with `radius`, `spine`, `surface_error`), atomically.
    #[arg(short, long)]
    pub output: PathBuf,
    /// Also write an SVG figure like Fig. 17(c)–(e): translated points, thin cloud, spine.
    #[arg(long, value_name = "FIG.svg")]
    pub svg: Option<PathBuf>,
    /// Also write the rebuilt pipe as a mesh: .obj, .ply or .stl (binary); repeat for
    /// several files.
    #[arg(long, value_name = "PIPE.obj|ply|stl")]
    pub mesh: Vec<PathBuf>,
    /// Also write the spine B-spline for CAD, format by extension: .dxf (DXF R2000 SPLINE),
    /// .igs/.iges (IGES entity 126), .step/.stp (STEP AP214); repeat for several files.
    #[arg(long, value_name = "FILE.dxf|igs|step")]
    pub cad: Vec<PathBuf>,
    /// The pipe radius [default: estimated from the normals and the spine].
    #[arg(long)]
    pub radius: Option<f64>,
    #[command(flatten)]
    pub read: ReadArgs,
    /// Seed of every random choice (the spine ordering's start point).
    #[arg(long)]
    pub seed: Option<u64>,
    /// Vertices per cross-section of the mesh.
    #[arg(long)]
    pub segments: Option<usize>,
    /// Also write the arrays with one entry per kept input point: `thin_points` (where each
    /// point moved to) and `thin_indices` (which input point each is). Left out by default:
    /// at 10⁶ points they are most of a 65 MB document.
    #[arg(long)]
    pub per_point: bool,
    /// Add per-stage wall times to the JSON (makes the output differ between runs).
    #[arg(long)]
    pub timings: bool,
    /// Print nothing on success.
    #[arg(short, long)]
    pub quiet: bool,
}

/// Flags of `cloudcurve revolve`.
#[derive(Debug, Args)]
pub struct RevolveArgs {
    /// Input: .xyz/.txt/.csv/.asc/.pts with 6 columns x y z nx ny nz or 3 (normals estimated),
    /// .ply, or .las/.laz (no normals: estimated); `-` reads standard input.
    pub input: PathBuf,
    /// Output JSON (`cloudcurve-revolve`), written atomically.
    #[arg(short, long)]
    pub output: PathBuf,
    /// Also write an SVG figure: the half-plane cloud with the fitted profile (Fig. 1(b)) and
    /// the rebuilt surface from three views.
    #[arg(long, value_name = "FIG.svg")]
    pub svg: Option<PathBuf>,
    /// Also write the rebuilt surface as a mesh: .obj, .ply or .stl (binary); repeat for
    /// several files.
    #[arg(long, value_name = "S.obj|ply|stl")]
    pub mesh: Vec<PathBuf>,
    /// Also write the rebuilt surface for CAD, format by extension: .igs/.iges (IGES 120
    /// surface of revolution, or 128 B-spline surface when helical), .step/.stp (STEP
    /// SURFACE_OF_REVOLUTION or B_SPLINE_SURFACE_WITH_KNOTS); repeat for several files.
    #[arg(long, value_name = "S.igs|step")]
    pub cad: Vec<PathBuf>,
    /// Also write the profile curve, placed in its half-plane in space, for CAD: .dxf, .igs
    /// or .step, as the curve exports; repeat for several files.
    #[arg(long, value_name = "FILE.dxf|igs|step")]
    pub profile_cad: Vec<PathBuf>,
    /// The kind of surface: revolution or helical [default: decided from the points].
    #[arg(long, value_parser = ["revolution", "helical"])]
    pub kind: Option<String>,
    /// Points used to refine the axis and pitch (a seeded sample when there are more).
    #[arg(long, value_name = "N")]
    pub refine_points: Option<usize>,
    #[command(flatten)]
    pub read: ReadArgs,
    /// Seed of every random choice.
    #[arg(long)]
    pub seed: Option<u64>,
    /// Mesh steps per turn about the axis.
    #[arg(long)]
    pub segments: Option<usize>,
    /// Also write the arrays with one entry per input point: `profile_cloud` (each point in
    /// the half-plane) and `angles`.
    #[arg(long)]
    pub per_point: bool,
    /// Add per-stage wall times to the JSON (makes the output differ between runs).
    #[arg(long)]
    pub timings: bool,
    /// Print nothing on success.
    #[arg(short, long)]
    pub quiet: bool,
}
