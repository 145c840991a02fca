//! Public-API tests of the whole pipeline: one test binary, a module per concern.

mod corners;
mod far_points;
mod fuzz_lite;
mod fuzz_regressions;
mod indices;
mod invariance;
mod network;
mod quality;
mod refusals;
mod sparse;
