//! The reader of standard input, which tells PLY from text by the first bytes: it must
//! answer exactly as the reader of the format it sniffed, however the bytes arrive.
#![no_main]

use cloudcurve::io::{read_points_from_with, read_points_sniffed, sniff_format, ReadOptions};
use cloudcurve_fuzz::{assert_same_read, check_read, Chunked};
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let options = ReadOptions::default();
    let sniffed = read_points_sniffed(data, "<stdin>", &options);
    check_read(&sniffed);
    let format = sniff_format(&data[..data.len().min(4)]);
    let direct = read_points_from_with(data, format, "<stdin>", &options);
    assert_same_read(&sniffed, &direct);
    // One byte at a time, and in odd chunks.
    let trickled = read_points_sniffed(Chunked::new(data, 1), "<stdin>", &options);
    assert_same_read(&sniffed, &trickled);
    let chunk = data.get(4).map_or(2, |&b| usize::from(b % 5) + 2);
    let chunked = read_points_sniffed(Chunked::new(data, chunk), "<stdin>", &options);
    assert_same_read(&sniffed, &chunked);
});
