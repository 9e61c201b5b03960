//! Reading a whole input file with a size cap: a file larger than any
//! honest input (or an endless one such as `/dev/zero`) is refused after
//! reading at most one byte past the cap, instead of filling memory first.

use std::io::Read;
use std::path::Path;
use thiserror::Error;

/// Why a capped read gave no bytes.
#[derive(Debug, Error)]
pub enum ReadError {
    /// The file could not be opened or read.
    #[error("{0}")]
    Io(#[from] std::io::Error),
    /// The file holds more than the cap.
    #[error("larger than {cap} bytes, the most this kind of file may hold")]
    TooLarge {
        /// The cap, bytes.
        cap: u64,
    },
}

/// The bytes of `path`, if it holds at most `cap` of them.
pub fn read_capped(path: &Path, cap: u64) -> Result<Vec<u8>, ReadError> {
    let mut bytes = Vec::new();
    std::fs::File::open(path)?.take(cap.saturating_add(1)).read_to_end(&mut bytes)?;
    if bytes.len() as u64 > cap {
        return Err(ReadError::TooLarge { cap });
    }
    Ok(bytes)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_file_at_the_cap_is_read_and_one_past_it_refused() {
        let dir = std::env::temp_dir().join(format!("opmodel-input-{}", std::process::id()));
        std::fs::create_dir_all(&dir).expect("a temporary folder");
        let f = dir.join("ten");
        std::fs::write(&f, b"0123456789").expect("write ten bytes");
        assert_eq!(read_capped(&f, 10).expect("ten bytes fit a cap of ten").len(), 10);
        let e = read_capped(&f, 9).expect_err("ten bytes do not fit nine");
        assert!(matches!(e, ReadError::TooLarge { cap: 9 }), "{e}");
        assert!(matches!(read_capped(&dir.join("none"), 9), Err(ReadError::Io(_))));
        std::fs::remove_dir_all(&dir).ok();
    }

    #[cfg(unix)]
    #[test]
    fn an_endless_file_is_refused_after_the_cap() {
        let e = read_capped(Path::new("/dev/zero"), 1 << 20).expect_err("/dev/zero never ends");
        assert!(matches!(e, ReadError::TooLarge { cap } if cap == 1 << 20), "{e}");
    }
}
