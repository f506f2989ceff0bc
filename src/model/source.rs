//! The file a model was read from, known by its size, when it was written and its contents'
//! hash: an autosave of corrections belongs to the file it was made from, not to a newer save of
//! the same name.

use serde::{Deserialize, Serialize};
use std::io::Read as _;
use std::path::Path;
use std::time::UNIX_EPOCH;

/// A model file as it was when read.
#[derive(Clone, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub struct SourceFile {
    pub size: u64,
    /// When it was last written, seconds since 1970.
    pub modified_unix_s: u64,
    /// Its contents' BLAKE3 hash, in hex.
    pub blake3: String,
}

impl SourceFile {
    /// The file at `path` as it is now.
    pub fn of(path: &Path) -> std::io::Result<SourceFile> {
        let mut file = std::fs::File::open(path)?;
        let metadata = file.metadata()?;
        let modified_unix_s = metadata.modified()?.duration_since(UNIX_EPOCH).map_or(0, |d| d.as_secs());
        let mut hasher = blake3::Hasher::new();
        let mut chunk = vec![0; 1 << 20];
        loop {
            let n = file.read(&mut chunk)?;
            if n == 0 {
                break;
            }
            hasher.update(&chunk[..n]);
        }
        Ok(SourceFile { size: metadata.len(), modified_unix_s, blake3: hasher.finalize().to_hex().to_string() })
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
        std::fs::write(&b, "v 0 0 0\n").unwrap();
        let (first, copy) = (SourceFile::of(&a).unwrap(), SourceFile::of(&b).unwrap());
        assert!(first.same_contents(&copy));
        std::fs::write(&b, "v 0 0 1\n").unwrap();
        assert!(!first.same_contents(&SourceFile::of(&b).unwrap()), "one byte changed");
        assert!(SourceFile::of(&dir.path().join("none.obj")).is_err());
    }
}
