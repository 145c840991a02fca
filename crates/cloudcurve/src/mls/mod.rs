//! Moving least-squares thinning (paper §2–§4): EMST-guided neighbourhoods, adaptive radius
//! by correlation and iterated refinement.

pub mod adaptive_radius;
pub mod collect;
pub mod regression;
pub mod thinning;
pub mod weights;

pub use adaptive_radius::{collect_adaptive, RadiusOutcome, RadiusSearch, MAX_RADIUS_STEPS};
pub use collect::{Collector, Connectivity, Neighbourhood};
pub use regression::{mls_step, Step};
pub use thinning::{
    ball_elongated_share, thin, thin_with, PassReport, ThinParams, Thinning, THICK_H_MAX_SHARE,
    THICK_RHO0,
};
pub use weights::Weight;
