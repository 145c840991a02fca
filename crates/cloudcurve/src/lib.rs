//! # cloudcurve
//!
//! Curve reconstruction from unorganized, thick point clouds after In-Kwon Lee,
//! *Curve reconstruction from unorganized points*, CAGD 17 (2000) 161–177.
//!
//! ```text
//! points ─► EMST ─► MLS thinning (adaptive H, iterated) ─► ordering ─► B-spline fit
//! ```
#![forbid(unsafe_code)]
#![deny(missing_docs)]
#![deny(rustdoc::broken_intra_doc_links)]

pub mod bspline;
pub mod emst;
pub mod error;
pub mod generate;
#[cfg(feature = "io")]
pub mod io;
pub mod linalg;
pub mod metrics;
pub mod mls;
pub mod neighbours;
pub mod ordering;
pub mod pipe;
#[cfg(feature = "plot")]
pub mod plot;
pub mod point;
pub mod reconstruct;
pub mod rng;

pub use error::{Error, Result};
pub use point::{Point, Real};
