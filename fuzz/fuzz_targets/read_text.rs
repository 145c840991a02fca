//! The text reader (`.xyz`, `.csv`, …) on any bytes: default and tight limits, whole and
//! in small chunks (a pipe), which must agree.
#![no_main]

use cloudcurve::io::{read_points_from_with, Format, ReadOptions};
use cloudcurve_fuzz::{assert_same_read, check_read, Chunked};
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let default = ReadOptions::default();
    let whole = read_points_from_with(data, Format::Text, "f.xyz", &default);
    check_read(&whole);
    // The same bytes delivered a few at a time give the same answer.
    let chunk = data.first().map_or(1, |&b| usize::from(b % 7) + 1);
    let slow = read_points_from_with(Chunked::new(data, chunk), Format::Text, "f.xyz", &default);
    assert_same_read(&whole, &slow);
    let tight = ReadOptions::default()
        .with_max_points(5)
        .with_max_line_bytes(40);
    let limited = read_points_from_with(data, Format::Text, "f.xyz", &tight);
    check_read(&limited);
    if let Ok(t) = &limited {
        assert!(t.len() <= 5);
        // Within the limits, the limits change nothing.
        assert_same_read(&whole, &limited);
    }
});
