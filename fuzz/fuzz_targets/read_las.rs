//! The LAS/LAZ reader on any bytes: from memory, with a class filter and tight limits, and
//! from a file. No input may panic (a decoder panic surfaces as an error, never a crash) or
//! allocate more than the file can back (run under `-rss_limit_mb`).
#![no_main]

use cloudcurve::io::{read_points_from_with, Format, ReadOptions};
use cloudcurve_fuzz::{assert_same_read, check_read, read_via_file};
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let default = ReadOptions::default();
    let whole = read_points_from_with(data, Format::Las, "f.las", &default);
    check_read(&whole);
    if let Ok(t) = &whole {
        assert_eq!(t.dimension, 3);
        assert!(t.normals.is_none());
    }
    let wires = ReadOptions::default().with_classes(Some(vec![14]));
    let filtered = read_points_from_with(data, Format::Las, "f.las", &wires);
    check_read(&filtered);
    if let (Ok(all), Ok(some)) = (&whole, &filtered) {
        assert!(some.len() <= all.len());
    }
    let tight = ReadOptions::default().with_max_points(5);
    let limited = read_points_from_with(data, Format::Las, "f.las", &tight);
    check_read(&limited);
    if let Ok(t) = &limited {
        assert!(t.len() <= 5);
    }
    let from_file = read_via_file(data, "laz", "f.las", &default);
    check_read(&from_file);
    if let (Ok(_), Ok(named)) = (&whole, from_file) {
        assert_same_read(&whole, &Ok(named));
    }
});
