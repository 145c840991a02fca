//! Public-API tests of the whole pipeline: one test binary, a module per concern.

mod invariance;
mod quality;
mod refusals;
