//! Prints a fuzz input as the values a regression test needs: the cloud's points (as
//! round-tripping `f64` literals) and the resolved parameters.
//!
//! ```sh
//! cd fuzz && cargo run --example show -- reconstruct_2d artifacts/reconstruct_2d/crash-…
//! ```
//! (Plain stable cargo: no fuzzing flags are needed to decode an input.)

use arbitrary::{Arbitrary, Unstructured};
use cloudcurve_fuzz::{diagonal, ReconstructInput};

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let [_, target, path] = args.as_slice() else {
        eprintln!("usage: show reconstruct_2d|reconstruct_3d FILE");
        std::process::exit(2);
    };
    let data = std::fs::read(path).expect("read the input");
    // As libfuzzer-sys decodes a typed input.
    let input = ReconstructInput::arbitrary_take_rest(Unstructured::new(&data)).expect("decode");
    match target.as_str() {
        "reconstruct_2d" => print::<2>(&input),
        "reconstruct_3d" => print::<3>(&input),
        t => panic!("no printer for {t}"),
    }
}

fn print<const D: usize>(input: &ReconstructInput) {
    let points = input.cloud.points::<D>();
    let params = input.params.resolve(diagonal(&points));
    println!("// {} points", points.len());
    println!("let points: [[f64; {D}]; {}] = [", points.len());
    for p in &points {
        let coords: Vec<String> = p.iter().map(|c| format!("{c:?}")).collect();
        println!("    [{}],", coords.join(", "));
    }
    println!("];");
    println!("let params = {params:#?};");
    println!("// probes: {:?}", input.probes);
}
