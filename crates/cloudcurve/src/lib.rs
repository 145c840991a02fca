//! # cloudcurve
//!
//! Curve reconstruction from unorganized, thick point clouds after In-Kwon Lee,
//! *Curve reconstruction from unorganized points*, CAGD 17 (2000) 161–177, and pipe-surface
//! reconstruction from points with normals (its §6).
//!
//! ```text
//! points ─► EMST ─► MLS thinning (adaptive H, iterated) ─► ordering ─► B-spline fit
//!   (§3 Fig. 4)     (§2, §3 Algorithms 1–2, §4 in 3D)       (§5)        (§5; Piegl & Tiller §9.4.1)
//! ```
//!
//! ```
//! use cloudcurve::generate::{curve2, GenerateParams, Shape2};
//! use cloudcurve::metrics::compare_polylines;
//! use cloudcurve::reconstruct::{reconstruct, ReconstructParams};
//!
//! // A seeded thick spiral with its true centre curve.
//! let cloud = curve2(Shape2::Spiral, &GenerateParams::new().with_points(2000).with_seed(1))?;
//! // Every parameter automatic; every value used is in `rec.cloud.params` and `rec.curve.params`.
//! let rec = reconstruct(&cloud.points, &ReconstructParams::default())?;
//! assert!(!rec.curve.closed);
//! assert_eq!(rec.curve.samples.len(), 1000);
//! let r = cloud.mean_half_thickness;
//! let err = compare_polylines(&rec.curve.samples, rec.curve.closed, &cloud.centre, cloud.closed, r);
//! assert!(err.hausdorff < r && err.mean_distance < 0.3 * r);
//!
//! // The fitted B-spline itself: evaluate it anywhere on its domain.
//! let curve = rec.bspline();
//! let (u0, u1) = curve.domain();
//! let mid = curve.evaluate(0.5 * (u0 + u1));
//! let (_, _, distance) = curve.project(&mid);
//! assert!(distance < 1e-6, "a point of the curve lies on the curve");
//! let start = curve.evaluate(u0); // the first of `rec.curve.samples`
//! let first = rec.curve.samples[0];
//! assert!((start[0] - first[0]).hypot(start[1] - first[1]) < 1e-9);
//!
//! // Every index names an input point: the ordered points are thin points of those.
//! assert_eq!(rec.curve.ordering.indices.len(), rec.curve.ordering.points.len());
//! # Ok::<(), cloudcurve::Error>(())
//! ```
//!
//! ## Modules, one per pipeline stage
//! - [`emst`]: exact Euclidean minimum spanning tree (2D Delaunay + Kruskal, kd-tree Borůvka in
//!   any dimension), the connectivity of the MLS neighbourhoods (§3).
//! - [`mls`]: moving least-squares thinning: EMST-guided neighbourhoods (Algorithm 1), radius by
//!   correlation (Algorithm 2), the local quadratic step (§2; §4 in 3D), iterated passes.
//! - [`ordering`]: the walk that orders a thin cloud and detects closed curves (§5).
//! - [`bspline`]: least-squares B-splines, open with end interpolation or periodic.
//! - [`reconstruct`]: the whole pipeline with automatic defaults and the refusals of clouds that
//!   are not curve-like; [`frame`]: the working frame and the limits of double precision;
//!   [`refine`]: the refinement of a large cloud's curve with every kept point.
//! - [`pipe`]: pipe surfaces — radius, spine, tube mesh, surface error (§6).
//! - [`generate`], [`metrics`]: seeded synthetic clouds with known centre curves, and how a
//!   fit is judged against them.
//! - [`io`] (feature `io`, default): XYZ/CSV/PLY readers, the `cloudcurve-result` JSON,
//!   PLY/OBJ/CSV writers, DXF/IGES/STEP writers of a B-spline, atomic file output. [`plot`] (feature `plot`, default): SVG figures.
//!
//! Feature `test-utils` exposes the brute-force oracles (EMST by Prim) to other crates' tests.
//!
//! Where we depart from the printed paper (each item documents it at the place): the weight's
//! `r` is a distance; Algorithm 2 grows `H` *while* `ρ < ρ₀`; regressions are orthogonal
//! (principal axes) rather than `y = ax + b` / `z = Ax + By + C`.
//!
//! ## Figures of each stage
//!
//! What the example at the top does, on 800 points of the same seeded spiral and of a 3D helix
//! (top, front and side views plus an isometric one): (a) the input cloud, (b) the thin cloud
//! after the MLS passes, (c) the ordered points, (d) the fitted B-spline over the input — as
//! in the paper's Figs. 13–16. The figures are made by [`plot::render_svg`] (see also
//! [`reconstruct::Reconstruction::figure_svg`], which overlays every layer in one picture) and
//! regenerated with `cargo run --release -p cloudcurve --example figures`; they are inlined
//! from `docs/figures/`.
//!
#![doc = "<style>.cloudcurve-figures { display: grid; grid-template-columns: repeat(2, minmax(0, 1fr)); gap: 8px; } .cloudcurve-figures svg { width: 100%; height: auto; border: 1px solid #ddd; }</style>"]
#![doc = "<div class=\"cloudcurve-figures\">"]
#![doc = include_str!("../docs/figures/spiral-input.svg")]
#![doc = include_str!("../docs/figures/spiral-thin.svg")]
#![doc = include_str!("../docs/figures/spiral-ordered.svg")]
#![doc = include_str!("../docs/figures/spiral-curve.svg")]
#![doc = include_str!("../docs/figures/helix-input.svg")]
#![doc = include_str!("../docs/figures/helix-thin.svg")]
#![doc = include_str!("../docs/figures/helix-ordered.svg")]
#![doc = include_str!("../docs/figures/helix-curve.svg")]
#![doc = "</div>"]
#![doc = ""]
//!
#![forbid(unsafe_code)]
#![deny(missing_docs)]
#![deny(rustdoc::broken_intra_doc_links)]

pub mod bspline;
pub mod corners;
pub mod emst;
pub mod error;
pub mod frame;
pub mod generate;
pub mod graph;
#[cfg(feature = "io")]
pub mod io;
pub mod linalg;
pub mod metrics;
pub mod mls;
pub mod neighbours;
pub mod ordering;
pub mod outliers;
pub mod pipe;
#[cfg(feature = "plot")]
pub mod plot;
pub mod point;
pub mod progress;
pub mod reconstruct;
pub mod refine;
pub mod revolve;
pub mod rng;
mod setters;
pub mod stats;
pub mod subset;

pub use error::{Error, Result};
pub use point::{Point, Real};
