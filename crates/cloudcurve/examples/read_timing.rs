//! Times the point readers: `read_timing FILE… [--class N]` reads each file three times and
//! prints the points, the best wall time and the rate (BENCHMARKS.md, "Reading").

use std::time::Instant;

use cloudcurve::io::{read_points_with, ReadOptions};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let mut files = Vec::new();
    let mut classes = None;
    let mut args = std::env::args().skip(1);
    while let Some(a) = args.next() {
        if a == "--class" {
            let list = args.next().ok_or("--class needs a value")?;
            classes = Some(
                list.split(',')
                    .map(str::parse)
                    .collect::<Result<Vec<u8>, _>>()?,
            );
        } else {
            files.push(a);
        }
    }
    if files.is_empty() {
        return Err("usage: read_timing FILE… [--class N[,N…]]".into());
    }
    let options = ReadOptions::default().with_classes(classes);
    println!("| file | bytes | points | best of 3 (s) | M points/s |");
    println!("|---|---:|---:|---:|---:|");
    for file in &files {
        let path = std::path::Path::new(file);
        let bytes = std::fs::metadata(path)?.len();
        let mut best = f64::INFINITY;
        let mut points = 0;
        for _ in 0..3 {
            let start = Instant::now();
            let table = read_points_with(path, &options)?;
            best = best.min(start.elapsed().as_secs_f64());
            points = table.len();
        }
        let name = path
            .file_name()
            .map_or(file.clone(), |n| n.to_string_lossy().into());
        println!(
            "| {name} | {bytes} | {points} | {best:.2} | {:.1} |",
            points as f64 / best / 1e6
        );
    }
    Ok(())
}
