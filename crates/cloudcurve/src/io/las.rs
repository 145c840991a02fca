//! The LAS/LAZ reader: ASPRS LAS 1.0–1.4, point formats 0–10, LAZ (LASzip) compressed or not.
//!
//! # What is read
//! Every point's `x y z`, with the file's scale and offset applied (`X · scale + offset`, as
//! the LAS specification defines the coordinates), as a 3-dimensional [`PointTable`]. With
//! [`ReadOptions::classes`] only the points of the listed ASPRS classes are kept (class 14 is
//! "wire conductor", 13 "wire guard", 15 "transmission tower"): for point formats 0–5 the
//! class is the low 5 bits of the classification byte, for 6–10 the whole byte. Nothing
//! else of a record is kept.
//!
//! # How
//! The `las` crate (with its `laz` feature, LASzip decompression spread over the rayon
//! threads) parses the header and decodes the records; this module reads them in blocks of
//! [`BLOCK_POINTS`] records (LAZ: larger blocks, so that several LASzip chunks are decoded
//! side by side), so the memory taken is the coordinates kept plus one block.
//!
//! # Resource guards
//! Before the file is handed to the decoder, its fixed header is read here and checked
//! against the size of the file and [`ReadOptions::max_points`]: the point count (an
//! uncompressed file must hold `count × record length` bytes of records), the extended
//! variable-length record after the points (LAS 1.4: its length is a 64-bit field), and for
//! LAZ the chunk table (its chunk count, and the points and bytes of its chunks). A broken
//! or hostile header is an error naming the file, never an allocation the file cannot back.
//! A decoder panic (a corrupt LASzip stream the checks above cannot foresee) is caught and
//! reported as [`ReadErrorKind::Las`].

use std::io::{self, Read, Seek, SeekFrom};
use std::panic::{catch_unwind, AssertUnwindSafe};

use super::error::{ReadError, ReadErrorKind};
use super::{PointTable, ReadOptions};
use crate::point::Real;
use crate::progress::Progress;

/// Records decoded per block, at most (fewer for records over [`BLOCK_BYTES`]` / 2¹⁶` bytes).
const BLOCK_POINTS: u64 = 1 << 16;

/// Bytes of records decoded per block, at most (a record takes up to 65,535 bytes).
const BLOCK_BYTES: u64 = 4 << 20;

/// Records decoded per block of a LAZ file, at most: ten LASzip chunks of the usual 50,000
/// points, which the decoder spreads over the rayon threads.
const LAZ_BLOCK_POINTS: u64 = 1 << 19;

/// Bytes of records decoded per block of a LAZ file, at most.
const LAZ_BLOCK_BYTES: u64 = 32 << 20;

/// The four bytes every LAS file starts with.
const LAS_MAGIC: &[u8; 4] = b"LASF";

/// Size of an extended variable-length record's header (LAS 1.4 §2.8).
const EVLR_HEADER_BYTES: u64 = 60;

/// What the fixed header says about the point records.
struct Layout {
    /// Points the header declares.
    count: u64,
    /// Byte offset of the first record.
    offset: u64,
}

/// Reads a LAS or LAZ stream of `size` bytes; `source_name` is what errors call it.
///
/// # Errors
/// [`ReadErrorKind::NotLas`], [`Las`](ReadErrorKind::Las) (a header the decoder refuses, a
/// corrupt compressed stream), [`LasCountExceedsFile`](ReadErrorKind::LasCountExceedsFile),
/// [`LasTruncated`](ReadErrorKind::LasTruncated),
/// [`LasNonFinite`](ReadErrorKind::LasNonFinite), [`TooManyPoints`](ReadErrorKind::TooManyPoints),
/// [`NoPoints`](ReadErrorKind::NoPoints), [`NoPointOfClass`](ReadErrorKind::NoPointOfClass),
/// [`Io`](ReadErrorKind::Io).
pub(crate) fn read_las<R>(
    mut source: R,
    size: u64,
    source_name: &str,
    options: &ReadOptions,
    progress: &dyn Progress,
) -> Result<PointTable, ReadError>
where
    R: Read + Seek + Send + Sync + 'static,
{
    let err = |kind| ReadError::new(source_name, kind);
    let layout = check_layout(&mut source, size, options).map_err(err)?;
    source
        .seek(SeekFrom::Start(0))
        .map_err(|e| err(ReadErrorKind::Io(e)))?;
    let decoded = catch_unwind(AssertUnwindSafe(|| {
        decode(source, &layout, size, options, progress)
    }));
    let (coords, histogram) = match decoded {
        Ok(result) => result.map_err(err)?,
        Err(_) => {
            return Err(err(ReadErrorKind::Las {
                message: "the LASzip decoder failed on corrupt point data".into(),
            }))
        }
    };
    if coords.is_empty() {
        return Err(err(match &options.classes {
            Some(classes) if layout.count > 0 => ReadErrorKind::NoPointOfClass {
                wanted: class_list(classes.iter().map(|&c| (c, None))),
                present: class_list(
                    (0..=255u8)
                        .filter(|&c| histogram[c as usize] > 0)
                        .map(|c| (c, Some(histogram[c as usize]))),
                ),
                total: layout.count,
            },
            _ => ReadErrorKind::NoPoints,
        }));
    }
    Ok(PointTable {
        dimension: 3,
        coords,
        normals: None,
        source_name: source_name.to_owned(),
        header: None,
    })
}

/// `14, 13` or, with counts, `2 (1200), 14 (35)`.
fn class_list(classes: impl Iterator<Item = (u8, Option<u64>)>) -> String {
    let parts: Vec<String> = classes
        .map(|(c, n)| match n {
            Some(n) => format!("{c} ({n})"),
            None => c.to_string(),
        })
        .collect();
    parts.join(", ")
}

/// Reads the fixed header (and, for LAZ, the chunk table) and checks them against the file.
fn check_layout<R: Read + Seek>(
    source: &mut R,
    size: u64,
    options: &ReadOptions,
) -> Result<Layout, ReadErrorKind> {
    let mut magic = [0u8; 4];
    match source.read_exact(&mut magic) {
        Ok(()) if &magic == LAS_MAGIC => {}
        Ok(()) => return Err(ReadErrorKind::NotLas),
        Err(e) if e.kind() == io::ErrorKind::UnexpectedEof => return Err(ReadErrorKind::NotLas),
        Err(e) => return Err(ReadErrorKind::Io(e)),
    }
    source.seek(SeekFrom::Start(0)).map_err(ReadErrorKind::Io)?;
    let raw = las::raw::Header::read_from(&mut *source).map_err(|e| header_error(&e))?;
    let legacy = u64::from(raw.number_of_point_records);
    let count = match raw.large_file {
        Some(large) if legacy == 0 => large.number_of_point_records,
        _ => legacy,
    };
    // With a class filter the limit applies to the points kept (checked as they are decoded):
    // a large survey may hold a few wires.
    if count > options.max_points as u64 && options.classes.is_none() {
        return Err(ReadErrorKind::TooManyPoints {
            limit: options.max_points,
        });
    }
    let las_error = |message: String| ReadErrorKind::Las { message };
    let offset = u64::from(raw.offset_to_point_data);
    if offset > size {
        return Err(las_error(format!(
            "the point records would start at byte {offset}, past the end of the file \
             ({size} bytes)"
        )));
    }
    let record_length = u64::from(raw.point_data_record_length);
    let compressed = raw.point_data_record_format & 0x80 != 0;
    // The decoder computes offset + count × record length (the end of the uncompressed
    // records) for every file: it must not overflow.
    let records_end = count
        .checked_mul(record_length)
        .and_then(|bytes| bytes.checked_add(offset));
    let Some(records_end) = records_end else {
        return Err(las_error(format!(
            "{count} point records of {record_length} bytes cannot be addressed"
        )));
    };
    if !compressed && records_end > size {
        let available = size - offset;
        return Err(ReadErrorKind::LasCountExceedsFile {
            count,
            record_length,
            available,
            max: available / record_length.max(1),
        });
    }
    if let Some(evlr) = raw.evlr.filter(|e| e.number_of_evlrs > 0) {
        check_evlr(source, size, evlr.start_of_first_evlr)?;
    }
    if compressed {
        check_chunk_table(source, size, offset, count)?;
    }
    Ok(Layout { count, offset })
}

/// The decoder reads the first extended variable-length record whole: its 64-bit length
/// must fit in the file.
fn check_evlr<R: Read + Seek>(source: &mut R, size: u64, start: u64) -> Result<(), ReadErrorKind> {
    let beyond = |what: &str| ReadErrorKind::Las {
        message: format!("the extended variable-length record at byte {start} {what}"),
    };
    if start
        .checked_add(EVLR_HEADER_BYTES)
        .is_none_or(|end| end > size)
    {
        return Err(beyond(&format!(
            "starts past the end of the file ({size} bytes)"
        )));
    }
    source
        .seek(SeekFrom::Start(start + 20))
        .map_err(ReadErrorKind::Io)?;
    let length = read_u64(source)?;
    if length > size - start - EVLR_HEADER_BYTES {
        return Err(beyond(&format!(
            "declares {length} bytes, more than the file holds after it"
        )));
    }
    Ok(())
}

/// The LASzip chunk table: its chunk count, then (decoded) the points and bytes of every
/// chunk, against the file size and the point count.
fn check_chunk_table<R: Read + Seek>(
    source: &mut R,
    size: u64,
    offset: u64,
    count: u64,
) -> Result<(), ReadErrorKind> {
    // The first 8 bytes of the compressed data point to the table; a writer that could not
    // go back to fill them in left it in the last 8 bytes of the file instead.
    if offset + 8 > size {
        return Err(ReadErrorKind::LasTruncated {
            expected: count,
            found: 0,
        });
    }
    source
        .seek(SeekFrom::Start(offset))
        .map_err(ReadErrorKind::Io)?;
    let mut table = read_u64(source)? as i64;
    if table <= offset as i64 {
        source.seek(SeekFrom::End(-8)).map_err(ReadErrorKind::Io)?;
        table = read_u64(source)? as i64;
        if table <= offset as i64 {
            // No table: the decoder reads the chunks in sequence and stops at the end.
            return Ok(());
        }
    }
    let table = table as u64;
    if table.checked_add(8).is_none_or(|end| end > size) {
        return Err(corrupt_table(format!(
            "it would start at byte {table}, past the end of the file ({size} bytes)"
        )));
    }
    source
        .seek(SeekFrom::Start(table + 4))
        .map_err(ReadErrorKind::Io)?;
    let mut chunks = [0u8; 4];
    source.read_exact(&mut chunks).map_err(ReadErrorKind::Io)?;
    let chunks = u64::from(u32::from_le_bytes(chunks));
    // Every chunk holds at least one point and takes at least one byte.
    if chunks > count.max(1) || chunks > size - offset {
        return Err(corrupt_table(format!(
            "{chunks} chunks for {count} points in {} bytes",
            size - offset
        )));
    }
    Ok(())
}

/// The decoded chunk table against the points and bytes the file has.
fn check_chunk_entries(
    table: &laz::laszip::ChunkTable,
    size: u64,
    count: u64,
) -> Result<(), ReadErrorKind> {
    let mut bytes = 0u64;
    let mut points = 0u64;
    for entry in table.as_ref() {
        bytes = bytes.saturating_add(entry.byte_count);
        points = points.saturating_add(entry.point_count);
        // A chunk decodes into a buffer of its points: no more than the file's points
        // (or the default LASzip chunk, for a file smaller than one).
        if entry.point_count > count.max(50_000) {
            return Err(corrupt_table(format!(
                "a chunk of {} points in a file of {count}",
                entry.point_count
            )));
        }
    }
    if bytes > size {
        return Err(corrupt_table(format!(
            "its chunks take {bytes} bytes, the file has {size}"
        )));
    }
    // The decoder sizes its last buffer from the chunks' points: they must cover the count.
    if points < count && !table.as_ref().is_empty() {
        return Err(corrupt_table(format!(
            "its chunks hold {points} points, the header declares {count}"
        )));
    }
    Ok(())
}

/// The chunks of a layered LAZ file (point formats 6–10) start with the byte sizes of
/// their layers, which the decoder allocates before it reads them: their sum must fit in the
/// chunk.
fn check_layer_sizes<R: Read + Seek>(
    source: &mut R,
    vlr: &laz::LazVlr,
    table: &laz::laszip::ChunkTable,
    offset: u64,
) -> Result<(), ReadErrorKind> {
    use laz::LazItemType as T;
    let layers: u64 = vlr
        .items()
        .iter()
        .map(|item| match item.item_type() {
            T::Point14 => 9,
            T::RGB14 | T::WavePacket14 => 1,
            T::RGBNIR14 => 2,
            T::Byte14(n) => u64::from(n),
            _ => 0,
        })
        .sum();
    if layers == 0 {
        return Ok(());
    }
    let first_point: u64 = vlr.items().iter().map(|item| u64::from(item.size())).sum();
    let mut start = offset + 8;
    let mut sizes = vec![0u8; 4 * layers as usize];
    for (k, entry) in table.as_ref().iter().enumerate() {
        source
            .seek(SeekFrom::Start(start + first_point + 4))
            .map_err(ReadErrorKind::Io)?;
        if source.read_exact(&mut sizes).is_err() {
            // A chunk cut short: the decoder reports it.
            return Ok(());
        }
        let total: u64 = sizes
            .chunks_exact(4)
            .map(|b| u64::from(u32::from_le_bytes([b[0], b[1], b[2], b[3]])))
            .sum();
        if total > entry.byte_count {
            return Err(ReadErrorKind::Las {
                message: format!(
                    "corrupt LAZ chunk {k}: its layers take {total} bytes, the chunk {}",
                    entry.byte_count
                ),
            });
        }
        start += entry.byte_count;
    }
    Ok(())
}

/// A LAZ chunk table that cannot describe the file.
fn corrupt_table(what: String) -> ReadErrorKind {
    ReadErrorKind::Las {
        message: format!("corrupt LAZ chunk table: {what}"),
    }
}

fn read_u64<R: Read>(source: &mut R) -> Result<u64, ReadErrorKind> {
    let mut bytes = [0u8; 8];
    source.read_exact(&mut bytes).map_err(ReadErrorKind::Io)?;
    Ok(u64::from_le_bytes(bytes))
}

/// A header error of the `las` crate as one of ours.
fn header_error(e: &las::Error) -> ReadErrorKind {
    match e {
        las::Error::Io(io) if io.kind() == io::ErrorKind::UnexpectedEof => ReadErrorKind::Las {
            message: "the file ends inside the LAS header".into(),
        },
        las::Error::InvalidFileSignature(_) => ReadErrorKind::NotLas,
        other => ReadErrorKind::Las {
            message: decoder_message(other),
        },
    }
}

/// A decoder error's message on one line of at most 160 characters (some quote raw bytes).
fn decoder_message(e: &las::Error) -> String {
    let text = e.to_string().replace(['\n', '\r'], " ");
    match text.char_indices().nth(160) {
        Some((cut, _)) => format!("{}…", &text[..cut]),
        None => text,
    }
}

/// An error of the `las` crate while the records are read, with the points read so far.
fn body_error(e: las::Error, expected: u64, found: u64) -> ReadErrorKind {
    let eof = |io: &io::Error| io.kind() == io::ErrorKind::UnexpectedEof;
    match e {
        las::Error::Io(io) if eof(&io) => ReadErrorKind::LasTruncated { expected, found },
        las::Error::LasZipError(laz::LasZipError::IoError(io)) if eof(&io) => {
            ReadErrorKind::LasTruncated { expected, found }
        }
        las::Error::Io(io) => ReadErrorKind::Io(io),
        other => ReadErrorKind::Las {
            message: decoder_message(&other),
        },
    }
}

/// Decodes the records: the kept coordinates and the class histogram of all points.
fn decode<R>(
    mut source: R,
    layout: &Layout,
    size: u64,
    options: &ReadOptions,
    progress: &dyn Progress,
) -> Result<(Vec<Real>, Box<[u64; 256]>), ReadErrorKind>
where
    R: Read + Seek + Send + Sync + 'static,
{
    let header = las::Header::new(&mut source).map_err(|e| header_error(&e))?;
    if header.point_format().is_compressed {
        let vlr = header.laz_vlr().map_err(|e| header_error(&e))?;
        let items: u64 = vlr.items().iter().map(|item| u64::from(item.size())).sum();
        let record = u64::from(header.point_format().len());
        if items != record {
            return Err(ReadErrorKind::Las {
                message: format!(
                    "the LASzip record items take {items} bytes, the point records {record}"
                ),
            });
        }
        source
            .seek(SeekFrom::Start(layout.offset))
            .map_err(ReadErrorKind::Io)?;
        if let Ok(table) = laz::laszip::ChunkTable::read_from(&mut source, &vlr) {
            check_chunk_entries(&table, size, layout.count)?;
            check_layer_sizes(&mut source, &vlr, &table, layout.offset)?;
        }
    }
    for (axis, t) in ["x", "y", "z"].into_iter().zip([
        header.transforms().x,
        header.transforms().y,
        header.transforms().z,
    ]) {
        if !(t.scale.is_finite() && t.scale != 0.0 && t.offset.is_finite()) {
            return Err(ReadErrorKind::Las {
                message: format!(
                    "the {axis} scale factor ({}) and offset ({}) must be finite, the scale \
                     non-zero",
                    t.scale, t.offset
                ),
            });
        }
    }
    source.seek(SeekFrom::Start(0)).map_err(ReadErrorKind::Io)?;
    let mut reader = las::Reader::new(io::BufReader::with_capacity(1 << 16, source))
        .map_err(|e| header_error(&e))?;
    let count = layout.count;
    let mut keep = [options.classes.is_none(); 256];
    for &c in options.classes.iter().flatten() {
        keep[c as usize] = true;
    }
    // Nothing is reserved from the header count beyond what the file can back: an
    // uncompressed count was checked against the size; a compressed one grows as decoded.
    let reserve = if header.point_format().is_compressed {
        count.min(1 << 20)
    } else {
        count
    };
    let mut coords: Vec<Real> = Vec::with_capacity(if options.classes.is_some() {
        0
    } else {
        3 * reserve as usize
    });
    let mut histogram = Box::new([0u64; 256]);
    let mut block = las::PointDataBuilder::new().for_header(&header).build();
    let (most_bytes, most_points) = if header.point_format().is_compressed {
        (LAZ_BLOCK_BYTES, LAZ_BLOCK_POINTS)
    } else {
        (BLOCK_BYTES, BLOCK_POINTS)
    };
    let block_points = (most_bytes / block.record_len().max(1) as u64).clamp(1, most_points);
    let mut read = 0u64;
    let mut reported = 0u64;
    while read < count {
        let n = reader
            .fill_points(block_points.min(count - read), &mut block)
            .map_err(|e| body_error(e, count, read))?;
        if n == 0 {
            return Err(ReadErrorKind::LasTruncated {
                expected: count,
                found: read,
            });
        }
        for (k, (((x, y), z), class)) in block
            .x()
            .zip(block.y())
            .zip(block.z())
            .zip(block.classification())
            .enumerate()
        {
            histogram[class as usize] += 1;
            if !keep[class as usize] {
                continue;
            }
            for (axis, value) in ["x", "y", "z"].into_iter().zip([x, y, z]) {
                if !value.is_finite() {
                    return Err(ReadErrorKind::LasNonFinite {
                        point: read + k as u64,
                        axis,
                        value,
                    });
                }
            }
            if coords.len() == 3 * options.max_points {
                return Err(ReadErrorKind::TooManyPoints {
                    limit: options.max_points,
                });
            }
            coords.extend_from_slice(&[x, y, z]);
        }
        read += n;
        // Progress in file bytes, in proportion to the points decoded.
        let now = (size as u128 * read as u128 / count.max(1) as u128) as u64;
        progress.advance(now - reported);
        reported = now;
    }
    Ok((coords, histogram))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::io::{read_points_from_with, read_points_sniffed, Format};
    use las::point::Classification;
    use std::io::Cursor;

    /// A LAS (or LAZ) file of `n` points of a helix, classes cycling through `classes`,
    /// written by the `las` crate with a scale of 1 mm and an offset of (1000, −2000, 30).
    fn write_las(
        n: usize,
        version: (u8, u8),
        format: u8,
        compressed: bool,
        classes: &[u8],
    ) -> Vec<u8> {
        let mut builder = las::Builder::from(version);
        builder.point_format = las::point::Format::new(format).unwrap();
        builder.point_format.is_compressed = compressed;
        let t = |offset| las::Transform {
            scale: 0.001,
            offset,
        };
        builder.transforms = las::Vector {
            x: t(1000.0),
            y: t(-2000.0),
            z: t(30.0),
        };
        let f = builder.point_format;
        let header = builder.into_header().unwrap();
        let mut writer = las::Writer::new(Cursor::new(Vec::new()), header).unwrap();
        for i in 0..n {
            let a = i as f64 * 0.01;
            let point = las::Point {
                x: 1000.0 + 5.0 * a.cos(),
                y: -2000.0 + 5.0 * a.sin(),
                z: 30.0 + 0.2 * a,
                classification: Classification::new(classes[i % classes.len()]).unwrap(),
                gps_time: f.has_gps_time.then_some(i as f64),
                color: f.has_color.then_some(las::Color::new(1, 2, 3)),
                nir: f.has_nir.then_some(7),
                ..Default::default()
            };
            writer.write_point(point).unwrap();
        }
        writer.close().unwrap();
        writer.into_inner().unwrap().into_inner()
    }

    /// What the `las` crate itself reads from `bytes`, class filter applied.
    fn expected(bytes: &[u8], classes: Option<&[u8]>) -> Vec<f64> {
        let mut reader = las::Reader::new(Cursor::new(bytes.to_vec())).unwrap();
        let data = reader.read_all().unwrap();
        let mut out = Vec::new();
        for p in data.points() {
            let p = p.unwrap();
            if classes.is_none_or(|c| c.contains(&u8::from(p.classification))) {
                out.extend([p.x, p.y, p.z]);
            }
        }
        out
    }

    fn read(bytes: &[u8], options: &ReadOptions) -> Result<PointTable, ReadError> {
        read_points_from_with(Cursor::new(bytes), Format::Las, "t.las", options)
    }

    #[test]
    fn every_version_and_format_reads_the_scaled_points() {
        for (version, format) in [
            ((1, 0), 0),
            ((1, 2), 1),
            ((1, 2), 3),
            ((1, 3), 1),
            ((1, 4), 6),
            ((1, 4), 8),
        ] {
            for compressed in [false, true] {
                let bytes = write_las(3000, version, format, compressed, &[2]);
                let t = read(&bytes, &ReadOptions::default()).unwrap();
                assert_eq!(t.dimension, 3);
                assert_eq!(t.len(), 3000, "{version:?} {format} {compressed}");
                assert_eq!(
                    t.coords,
                    expected(&bytes, None),
                    "{version:?} {format} {compressed}"
                );
                // Scale and offset applied: the first point is at (1005, −2000, 30).
                assert!((t.coords[0] - 1005.0).abs() < 1e-9, "{}", t.coords[0]);
                assert!((t.coords[1] + 2000.0).abs() < 1e-9);
                assert!((t.coords[2] - 30.0).abs() < 1e-9);
            }
        }
    }

    #[test]
    fn a_class_filter_keeps_those_classes_and_names_the_present_ones_when_empty() {
        for compressed in [false, true] {
            let bytes = write_las(1000, (1, 4), 6, compressed, &[2, 14, 14, 5]);
            let options = ReadOptions::default().with_classes(Some(vec![14]));
            let t = read(&bytes, &options).unwrap();
            assert_eq!(t.len(), 500);
            assert_eq!(t.coords, expected(&bytes, Some(&[14])));
            let options = ReadOptions::default().with_classes(Some(vec![5, 2]));
            assert_eq!(read(&bytes, &options).unwrap().len(), 500);

            let options = ReadOptions::default().with_classes(Some(vec![13, 15]));
            let e = read(&bytes, &options).unwrap_err();
            assert_eq!(
                e.to_string(),
                "t.las: no point of class 13, 15 among the file's 1000 points (classes \
                 present: 2 (250), 5 (250), 14 (500); choose with --class)"
            );
        }
        let options = ReadOptions::default().with_classes(Some(vec![14]));
        let e = read_points_from_with(Cursor::new("1 2 3\n"), Format::Text, "a.xyz", &options)
            .unwrap_err();
        assert!(matches!(e.kind, ReadErrorKind::ClassesWithoutLas), "{e}");
    }

    #[test]
    fn standard_input_is_sniffed_and_limits_hold() {
        let bytes = write_las(100, (1, 2), 0, true, &[1]);
        let t =
            read_points_sniffed(Cursor::new(&bytes), "<stdin>", &ReadOptions::default()).unwrap();
        assert_eq!(t.coords, expected(&bytes, None));
        let e = read(&bytes, &ReadOptions::default().with_max_points(99)).unwrap_err();
        assert!(
            matches!(e.kind, ReadErrorKind::TooManyPoints { limit: 99 }),
            "{e}"
        );
        // With a class filter, the limit is on the points kept.
        let bytes = write_las(100, (1, 2), 0, true, &[1, 14, 14, 14]);
        let wires = ReadOptions::default().with_classes(Some(vec![14]));
        assert_eq!(
            read(&bytes, &wires.clone().with_max_points(75))
                .unwrap()
                .len(),
            75
        );
        let e = read(&bytes, &wires.with_max_points(74)).unwrap_err();
        assert!(
            matches!(e.kind, ReadErrorKind::TooManyPoints { limit: 74 }),
            "{e}"
        );
        let e = read(
            &write_las(0, (1, 2), 0, false, &[1]),
            &ReadOptions::default(),
        )
        .unwrap_err();
        assert!(matches!(e.kind, ReadErrorKind::NoPoints), "{e}");
        let e = read(b"LASF", &ReadOptions::default()).unwrap_err();
        assert_eq!(
            e.to_string(),
            "t.las: invalid LAS/LAZ file: the file ends inside the LAS header"
        );
        let e = read(b"ply\nformat ascii 1.0\n", &ReadOptions::default()).unwrap_err();
        assert_eq!(
            e.to_string(),
            "t.las: not a LAS file: it does not start with \"LASF\""
        );
    }

    #[test]
    fn truncated_files_are_refused_with_the_counts() {
        let bytes = write_las(1000, (1, 2), 1, false, &[1]);
        let cut = &bytes[..bytes.len() - 100];
        let e = read(cut, &ReadOptions::default()).unwrap_err();
        assert!(
            matches!(
                e.kind,
                ReadErrorKind::LasCountExceedsFile {
                    count: 1000,
                    max: 996,
                    ..
                }
            ),
            "{e}"
        );
        let bytes = write_las(200_000, (1, 2), 1, true, &[1]);
        for keep in [bytes.len() / 2, bytes.len() - 9, 400] {
            let e = read(&bytes[..keep], &ReadOptions::default()).unwrap_err();
            assert!(
                matches!(
                    e.kind,
                    ReadErrorKind::LasTruncated { .. } | ReadErrorKind::Las { .. }
                ),
                "{keep}: {e}"
            );
        }
    }

    #[test]
    fn a_huge_extended_record_or_chunk_count_is_refused_before_any_allocation() {
        // LAS 1.4 header: start of the first EVLR at byte 235, its count at 243.
        let mut bytes = write_las(10, (1, 4), 6, false, &[1]);
        let end = bytes.len() as u64;
        bytes[235..243].copy_from_slice(&end.to_le_bytes());
        bytes[243..247].copy_from_slice(&1u32.to_le_bytes());
        let mut evlr = vec![0u8; 60];
        evlr[20..28].copy_from_slice(&(u64::MAX / 2).to_le_bytes());
        bytes.extend(evlr);
        let e = read(&bytes, &ReadOptions::default()).unwrap_err();
        assert!(
            e.to_string().contains("declares 9223372036854775807 bytes"),
            "{e}"
        );

        // LAZ: the chunk count of the chunk table set to 2³² − 1.
        let mut bytes = write_las(10, (1, 2), 1, true, &[1]);
        let offset = u32::from_le_bytes(bytes[96..100].try_into().unwrap()) as usize;
        let table = u64::from_le_bytes(bytes[offset..offset + 8].try_into().unwrap()) as usize;
        bytes[table + 4..table + 8].copy_from_slice(&u32::MAX.to_le_bytes());
        let e = read(&bytes, &ReadOptions::default()).unwrap_err();
        assert!(
            e.to_string()
                .contains("corrupt LAZ chunk table: 4294967295 chunks"),
            "{e}"
        );

        // A point count of 2⁶⁴ − 1 in the LAS 1.4 field.
        let mut bytes = write_las(10, (1, 4), 6, false, &[1]);
        bytes[107..111].copy_from_slice(&0u32.to_le_bytes());
        bytes[247..255].copy_from_slice(&u64::MAX.to_le_bytes());
        let e = read(&bytes, &ReadOptions::default().with_max_points(usize::MAX)).unwrap_err();
        assert!(matches!(e.kind, ReadErrorKind::Las { .. }), "{e}");
    }

    #[test]
    fn corrupted_bytes_give_errors_never_panics() {
        // Seeded byte flips and truncations of LAS and LAZ files, 250 of each by default
        // (`LAS_FUZZ_ROUNDS` for more). Before the checks of `check_layout`, `check_chunk_*`
        // and `check_layer_sizes`, such files made the decoder allocate gigabytes or panic.
        let mut state = 0x9e37_79b9_7f4a_7c15u64;
        let mut next = move || {
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            state
        };
        let rounds: usize = std::env::var("LAS_FUZZ_ROUNDS").map_or(250, |v| v.parse().unwrap());
        for (version, format, compressed) in [
            ((1, 4), 6, false),
            ((1, 4), 6, true),
            ((1, 2), 3, true),
            ((1, 4), 8, true),
        ] {
            let clean = write_las(3000, version, format, compressed, &[1, 14]);
            for _ in 0..rounds {
                let mut bytes = clean.clone();
                for _ in 0..1 + next() % 4 {
                    // Mostly the header, VLRs and the chunk table, where the structure is.
                    let at = if next() % 2 == 0 {
                        (next() % 400) as usize
                    } else {
                        (next() % bytes.len() as u64) as usize
                    };
                    let last = bytes.len() - 1;
                    bytes[at.min(last)] = next() as u8;
                }
                if next() % 4 == 0 {
                    bytes.truncate((next() % bytes.len() as u64) as usize);
                }
                let options = ReadOptions::default().with_max_points(1 << 24);
                if let Ok(t) = read(&bytes, &options) {
                    assert!(t.coords.iter().all(|c| c.is_finite()));
                }
            }
        }
    }
}
