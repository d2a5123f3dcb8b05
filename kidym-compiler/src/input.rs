//! Reading the files the compiler is given, with a bound on their size.
//!
//! A model or URDF file is text of kilobytes; a path to the wrong thing (`/dev/zero`, a
//! disk image, a log that keeps growing) must be an error, not a read that takes all memory
//! before anything can be said about it.

use std::io::Read;

/// The largest file read: 256 MiB. Real models and URDF descriptions are below 1 MiB; a
/// 100 MB file (a huge comment) still compiles.
pub const MAX_FILE_BYTES: u64 = 256 << 20;

/// The bytes of the file at `path`, or an error if it cannot be read or holds more than
/// [`MAX_FILE_BYTES`] (found after reading at most one byte more, so an endless stream
/// such as `/dev/zero` ends too).
pub fn read_file(path: &std::path::Path) -> std::io::Result<Vec<u8>> {
    let file = std::fs::File::open(path)?;
    let mut bytes = Vec::new();
    file.take(MAX_FILE_BYTES + 1).read_to_end(&mut bytes)?;
    if bytes.len() as u64 > MAX_FILE_BYTES {
        return Err(std::io::Error::other(format!(
            "it holds more than {} MiB, far more than any model or URDF (is it the right file?)",
            MAX_FILE_BYTES >> 20
        )));
    }
    Ok(bytes)
}
