//! The whole curve pipeline on small 3D clouds (≤ 200 points) with fuzzed parameters.
#![no_main]

use cloudcurve_fuzz::{run_reconstruct, ReconstructInput};
use libfuzzer_sys::fuzz_target;

fuzz_target!(|input: ReconstructInput| run_reconstruct::<3>(&input));
