//! The PLY reader (ASCII, binary little and big endian) on any bytes: from memory (size
//! unknown), in small chunks, with tight limits, and from a file (size known, so header
//! counts are checked against it).
#![no_main]

use cloudcurve::io::{read_points_from_with, Format, ReadOptions};
use cloudcurve_fuzz::{assert_same_read, check_read, read_via_file, Chunked};
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let default = ReadOptions::default();
    let whole = read_points_from_with(data, Format::Ply, "f.ply", &default);
    check_read(&whole);
    let chunk = data.last().map_or(1, |&b| usize::from(b % 13) + 1);
    let slow = read_points_from_with(Chunked::new(data, chunk), Format::Ply, "f.ply", &default);
    assert_same_read(&whole, &slow);
    let tight = ReadOptions::default()
        .with_max_points(5)
        .with_max_line_bytes(60);
    let limited = read_points_from_with(data, Format::Ply, "f.ply", &tight);
    check_read(&limited);
    if let Ok(t) = &limited {
        assert!(t.len() <= 5);
        assert_same_read(&whole, &limited);
    }
    // From a file the reader knows the size; an accepted file reads the same either way.
    let from_file = read_via_file(data, "ply", "f.ply", &default);
    check_read(&from_file);
    match (&whole, from_file) {
        (Ok(_), Ok(named)) => assert_same_read(&whole, &Ok(named)),
        // Knowing the size may refuse earlier, never accept what the stream refuses.
        (Err(_), Ok(t)) => panic!("the file is accepted, the stream refused: {t:?}"),
        _ => {}
    }
});
