//! Reading a whole text file with a size cap, so that a file given as an input (a share
//! to merge, a table) cannot make a command read without bound: a regular file larger
//! than the cap is refused before it is read, and a FIFO or a device is read up to the cap
//! and refused when it has more.

use std::fs::File;
use std::io::Read;
use std::path::Path;

/// The largest JSON file a command reads whole (256 MiB): a reference table of the
/// largest grid (1000 × 1000 cells, four numbers each, pretty-printed) is about half that.
pub const MAX_JSON_BYTES: u64 = 256 << 20;

pub use super::error::{BoundedReadError, ReadTextError};

/// Reads the whole of `path` as UTF-8 text, refusing more than `limit` bytes. The error
/// names the file and, when it is too large, the limit: `cannot read a.json: …` or
/// `a.json is larger than the limit of 268435456 bytes (256 MiB)`.
pub fn read_text_within(path: &Path, limit: u64) -> Result<String, ReadTextError> {
    read_within(path, limit).map_err(|e| match e {
        BoundedReadError::Io(source) => ReadTextError::Io {
            path: path.to_path_buf(),
            source,
        },
        BoundedReadError::TooLarge { limit } => ReadTextError::TooLarge {
            path: path.to_path_buf(),
            limit,
        },
    })
}

/// [`read_text_within`] with the error as a value.
pub fn read_within(path: &Path, limit: u64) -> Result<String, BoundedReadError> {
    let file = File::open(path).map_err(BoundedReadError::Io)?;
    let meta = file.metadata().map_err(BoundedReadError::Io)?;
    if meta.is_file() && meta.len() > limit {
        return Err(BoundedReadError::TooLarge { limit });
    }
    let mut text = String::new();
    file.take(limit.saturating_add(1))
        .read_to_string(&mut text)
        .map_err(BoundedReadError::Io)?;
    if text.len() as u64 > limit {
        return Err(BoundedReadError::TooLarge { limit });
    }
    Ok(text)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_file_within_the_cap_is_read_and_a_larger_one_refused_by_name() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("part.json");
        std::fs::write(&path, "0123456789").unwrap();
        assert_eq!(read_text_within(&path, 10).unwrap(), "0123456789");
        let err = read_text_within(&path, 9).unwrap_err().to_string();
        assert!(
            err.contains("part.json") && err.contains("limit of 9 bytes"),
            "{err}"
        );
        // A device is read up to the cap, not to its end.
        let err = read_text_within(Path::new("/dev/zero"), 1 << 10)
            .unwrap_err()
            .to_string();
        assert!(err.contains("limit of 1024 bytes"), "{err}");
        let err = read_text_within(&dir.path().join("nope.json"), 10)
            .unwrap_err()
            .to_string();
        assert!(
            err.starts_with("cannot read ") && err.contains("nope.json"),
            "{err}"
        );
    }
}
