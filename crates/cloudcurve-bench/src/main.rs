//! `cloudcurve-bench`: times the cloudcurve pipeline per stage on seeded generated clouds.
//!
//! For every dimension, shape and size it generates a cloud with
//! [`cloudcurve::generate`], writes it and its true centre to `.xyz` files, and measures it in
//! a fresh child process (this binary again, with the hidden `--single` flag), so that each
//! size's peak memory is its own. See `BENCHMARKS.md` at the repository root for the figures
//! and how to reproduce them.
//!
//! ```text
//! cargo run --release -p cloudcurve-bench -- --sizes 10000,100000 --dims 2,3 --out results.json
//! ```

mod measure;
mod report;
mod single;

use anyhow::{bail, Context, Result};
use clap::Parser;
use cloudcurve::generate::{curve2, tube3, GenerateParams, Shape2, Shape3, Synthetic};
use report::Case;
use single::{SingleJob, SingleResult};
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

/// Per-stage wall time, CPU time and peak memory of the cloudcurve pipeline on generated
/// clouds, each size measured in a fresh process.
#[derive(Debug, Parser)]
#[command(name = "cloudcurve-bench", version, about)]
struct Args {
    /// Cloud sizes (points), comma-separated.
    #[arg(long, value_delimiter = ',', default_values_t = [10_000usize, 100_000, 1_000_000])]
    sizes: Vec<usize>,
    /// Dimensions, comma-separated (2 and/or 3).
    #[arg(long, value_delimiter = ',', default_values_t = [2usize, 3])]
    dims: Vec<usize>,
    /// Shapes, comma-separated; each is used for the dimension it belongs to
    /// (2D: sine, spiral, arc, ellipse; 3D: helix, trefoil, spiral3).
    #[arg(long, value_delimiter = ',', default_values_t = ["spiral".to_string(), "helix".to_string()])]
    shape: Vec<String>,
    /// Seed of the generator and of the reconstruction.
    #[arg(long, default_value_t = 1)]
    seed: u64,
    /// Write every measurement here as JSON.
    #[arg(long)]
    out: Option<PathBuf>,
    /// Also write the markdown tables here.
    #[arg(long)]
    markdown: Option<PathBuf>,
    /// A size whose child runs longer than this many seconds is killed and reported as a
    /// timeout.
    #[arg(long, default_value_t = 1800)]
    timeout_s: u64,
    /// Time the thinning passes one by one only up to this many points (it reruns the
    /// thinning with 1, 2, …, P passes: P(P+1)/2 passes in all).
    #[arg(long, default_value_t = 100_000)]
    pass_detail_max: usize,
    /// Folder for the generated clouds and results [default: a fresh folder under the
    /// system temporary directory, removed at the end].
    #[arg(long)]
    workdir: Option<PathBuf>,

    /// Measure nothing: print the tables of earlier `--out` files (several are merged in
    /// order), e.g. of runs interrupted or split by size.
    #[arg(long, value_name = "RESULTS.json", num_args = 1..)]
    from_json: Vec<PathBuf>,

    /// Child mode: measure one cloud file and print the result as JSON on stdout.
    #[arg(long, hide = true)]
    single: bool,
    #[arg(long, hide = true)]
    cloud: Option<PathBuf>,
    #[arg(long, hide = true)]
    truth: Option<PathBuf>,
    #[arg(long, hide = true)]
    truth_closed: bool,
    #[arg(long, hide = true)]
    half_thickness: Option<f64>,
    #[arg(long, hide = true)]
    result: Option<PathBuf>,
}

fn main() -> Result<()> {
    let args = Args::parse();
    if args.single {
        let job = SingleJob {
            cloud: args.cloud.context("--cloud")?,
            truth: args.truth.context("--truth")?,
            truth_closed: args.truth_closed,
            half_thickness: args.half_thickness.context("--half-thickness")?,
            output: args.result.context("--result")?,
            seed: args.seed,
            pass_detail_max: args.pass_detail_max,
        };
        let r = single::run(&job)?;
        println!("{}", serde_json::to_string(&r)?);
        return Ok(());
    }
    if !args.from_json.is_empty() {
        let mut cases: Vec<Case> = Vec::new();
        for path in &args.from_json {
            let text = std::fs::read_to_string(path)
                .with_context(|| format!("reading {}", path.display()))?;
            cases.extend(serde_json::from_str::<Vec<Case>>(&text)?);
        }
        cases.sort_by(|a, b| {
            (a.dimension, &a.shape, a.points).cmp(&(b.dimension, &b.shape, b.points))
        });
        let md = report::markdown(&cases);
        print!("{md}");
        if let Some(path) = &args.markdown {
            std::fs::write(path, &md).with_context(|| format!("writing {}", path.display()))?;
        }
        return Ok(());
    }
    run_all(&args)
}

/// The cloud of one case, written to disk.
struct Written {
    cloud: PathBuf,
    truth: PathBuf,
    closed: bool,
    half_thickness: f64,
}

fn write_case<const D: usize>(dir: &Path, tag: &str, s: &Synthetic<D>) -> Result<Written> {
    let cloud = dir.join(format!("{tag}.xyz"));
    let truth = dir.join(format!("{tag}-truth.xyz"));
    single::write_xyz(&cloud, &s.points)?;
    single::write_xyz(&truth, &s.centre)?;
    Ok(Written {
        cloud,
        truth,
        closed: s.closed,
        half_thickness: s.mean_half_thickness,
    })
}

fn generate(dir: &Path, dim: usize, shape: &str, n: usize, seed: u64) -> Result<Written> {
    let params = GenerateParams::new().with_points(n).with_seed(seed);
    let tag = format!("{shape}-{n}");
    match dim {
        2 => write_case(dir, &tag, &curve2(shape.parse::<Shape2>()?, &params)?),
        3 => write_case(dir, &tag, &tube3(shape.parse::<Shape3>()?, &params)?),
        d => bail!("dimension {d} is not supported (2 or 3)"),
    }
}

fn shapes_for(dim: usize, names: &[String]) -> Vec<String> {
    names
        .iter()
        .filter(|s| match dim {
            2 => s.parse::<Shape2>().is_ok(),
            3 => s.parse::<Shape3>().is_ok(),
            _ => false,
        })
        .cloned()
        .collect()
}

/// Runs one child and waits at most `timeout`.
fn run_child(args: &Args, w: &Written, result: &Path) -> Result<SingleResult, String> {
    let exe = std::env::current_exe().map_err(|e| e.to_string())?;
    let mut cmd = Command::new(exe);
    cmd.arg("--single")
        .arg("--cloud")
        .arg(&w.cloud)
        .arg("--truth")
        .arg(&w.truth)
        .arg("--half-thickness")
        .arg(w.half_thickness.to_string())
        .arg("--result")
        .arg(result)
        .arg("--seed")
        .arg(args.seed.to_string())
        .arg("--pass-detail-max")
        .arg(args.pass_detail_max.to_string())
        .stdout(Stdio::piped())
        .stderr(Stdio::inherit());
    if w.closed {
        cmd.arg("--truth-closed");
    }
    let mut child = cmd.spawn().map_err(|e| format!("spawn failed: {e}"))?;
    // Read stdout on a thread so a large output never blocks the child.
    let mut stdout = child.stdout.take().expect("piped");
    let reader = std::thread::spawn(move || {
        let mut s = String::new();
        std::io::Read::read_to_string(&mut stdout, &mut s).map(|_| s)
    });
    let start = Instant::now();
    let timeout = Duration::from_secs(args.timeout_s);
    let status = loop {
        match child.try_wait() {
            Ok(Some(status)) => break status,
            Ok(None) if start.elapsed() > timeout => {
                let _ = child.kill();
                let _ = child.wait();
                return Err(format!("timeout after {} s", args.timeout_s));
            }
            Ok(None) => std::thread::sleep(Duration::from_millis(50)),
            Err(e) => return Err(format!("wait failed: {e}")),
        }
    };
    let out = reader
        .join()
        .map_err(|_| "reader panicked".to_string())?
        .map_err(|e| e.to_string())?;
    if !status.success() {
        return Err(format!("failed ({status})"));
    }
    serde_json::from_str(out.trim()).map_err(|e| format!("bad child output: {e}"))
}

fn run_all(args: &Args) -> Result<()> {
    let (dir, remove) = match &args.workdir {
        Some(d) => (d.clone(), false),
        None => (
            std::env::temp_dir().join(format!("cloudcurve-bench-{}", std::process::id())),
            true,
        ),
    };
    std::fs::create_dir_all(&dir).with_context(|| format!("creating {}", dir.display()))?;
    let mut cases = Vec::new();
    for &dim in &args.dims {
        let shapes = shapes_for(dim, &args.shape);
        if shapes.is_empty() {
            eprintln!(
                "cloudcurve-bench: no {dim}D shape among {:?}; skipped",
                args.shape
            );
        }
        for shape in shapes {
            for &n in &args.sizes {
                eprintln!("cloudcurve-bench: {dim}D {shape} n={n}: generating");
                let w = generate(&dir, dim, &shape, n, args.seed)?;
                eprintln!("cloudcurve-bench: {dim}D {shape} n={n}: measuring");
                let result_path = dir.join(format!("{shape}-{n}-result.json"));
                let outcome = run_child(args, &w, &result_path);
                if remove {
                    for p in [&w.cloud, &w.truth, &result_path] {
                        let _ = std::fs::remove_file(p);
                    }
                }
                let (result, failure) = match outcome {
                    Ok(r) => {
                        eprintln!(
                            "cloudcurve-bench: {dim}D {shape} n={n}: {:.2} s wall, {:.2} s CPU",
                            r.total.wall_ms / 1e3,
                            r.total.cpu_ms / 1e3
                        );
                        (Some(r), None)
                    }
                    Err(why) => {
                        eprintln!("cloudcurve-bench: {dim}D {shape} n={n}: {why}");
                        (None, Some(why))
                    }
                };
                cases.push(Case {
                    dimension: dim,
                    shape: shape.clone(),
                    points: n,
                    result,
                    failure,
                });
                // Keep what we have if a later, larger size is interrupted.
                if let Some(out) = &args.out {
                    std::fs::write(out, serde_json::to_string_pretty(&cases)?)
                        .with_context(|| format!("writing {}", out.display()))?;
                }
            }
        }
    }
    if remove {
        let _ = std::fs::remove_dir(&dir);
    }
    let md = report::markdown(&cases);
    print!("{md}");
    if let Some(path) = &args.markdown {
        std::fs::write(path, &md).with_context(|| format!("writing {}", path.display()))?;
    }
    Ok(())
}
