//! Files: reading OBJ, STL, PLY and 3MF, writing STL, 3MF and OBJ, and finding the class's models
//! on disk.

pub mod export;
pub mod import;
pub mod library;

use std::fmt;

/// Why a file could not be opened, read or written, as the system said.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum FileTrouble {
    NotFound,
    NoPermission,
    DiskFull,
    /// What the system said, in its own words.
    Other(String),
}

impl From<&std::io::Error> for FileTrouble {
    fn from(e: &std::io::Error) -> Self {
        match e.kind() {
            std::io::ErrorKind::NotFound => FileTrouble::NotFound,
            std::io::ErrorKind::PermissionDenied => FileTrouble::NoPermission,
            std::io::ErrorKind::StorageFull => FileTrouble::DiskFull,
            _ => FileTrouble::Other(e.to_string()),
        }
    }
}

impl fmt::Display for FileTrouble {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            FileTrouble::NotFound => f.write_str("there is no such file"),
            FileTrouble::NoPermission => f.write_str("printready is not allowed to"),
            FileTrouble::DiskFull => f.write_str("the disk is full"),
            FileTrouble::Other(said) => f.write_str(said),
        }
    }
}
