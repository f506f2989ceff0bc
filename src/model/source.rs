//! The file a model was read from, known by its size, when it was written and its contents'
//! hash: an autosave of corrections belongs to the file it was made from, not to a newer save of
//! the same name.

use serde::{Deserialize, Serialize};
use std::path::Path;
use std::time::UNIX_EPOCH;

/// A model file as it was when read.
#[derive(Clone, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub struct SourceFile {
    pub size: u64,
    /// When it was last written, seconds since 1970, where the file system says.
    pub modified_unix_s: Option<u64>,
    /// Its contents' BLAKE3 hash, in hex.
    pub blake3: String,
}

impl SourceFile {
    /// The file at `path`, whose contents were read as `bytes` (the very bytes the model came from).
    pub fn of(path: &Path, bytes: &[u8]) -> SourceFile {
        let modified = std::fs::metadata(path).and_then(|m| m.modified()).ok();
        SourceFile {
            size: bytes.len() as u64,
            modified_unix_s: modified.and_then(|t| t.duration_since(UNIX_EPOCH).ok()).map(|d| d.as_secs()),
            blake3: blake3::hash(bytes).to_hex().to_string(),
        }
    }

    /// The same contents: the same size and hash, whenever it was written (a copy is the same file).
    pub fn same_contents(&self, other: &SourceFile) -> bool {
        self.size == other.size && self.blake3 == other.blake3
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_file_is_known_by_its_contents() {
        let dir = tempfile::tempdir().unwrap();
        let (a, b) = (dir.path().join("a.obj"), dir.path().join("b.obj"));
        std::fs::write(&a, "v 0 0 0\n").unwrap();
        let first = SourceFile::of(&a, b"v 0 0 0\n");
        assert!(first.modified_unix_s.is_some() && first.size == 8);
        assert!(first.same_contents(&SourceFile::of(&b, b"v 0 0 0\n")), "a copy, not yet written anywhere");
        assert!(!first.same_contents(&SourceFile::of(&b, b"v 0 0 1\n")), "one byte changed");
    }
}
