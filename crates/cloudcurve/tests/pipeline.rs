//! Public-API tests of the whole pipeline: one test binary, a module per concern.

mod fuzz_lite;
mod invariance;
mod quality;
mod refusals;
