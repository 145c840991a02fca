//! The network reconstruction (`cloudcurve graph`) on small 2D and 3D clouds (≤ 200 points,
//! often two pieces laid over each other) with fuzzed curve and network parameters.
#![no_main]

use cloudcurve_fuzz::{run_graph, GraphInput};
use libfuzzer_sys::fuzz_target;

fuzz_target!(|input: (bool, GraphInput)| {
    if input.0 {
        run_graph::<3>(&input.1)
    } else {
        run_graph::<2>(&input.1)
    }
});
