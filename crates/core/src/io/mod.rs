//! Files: reading OBJ, STL, PLY and 3MF, writing STL, 3MF and OBJ, and finding the class's models
//! on disk.

pub mod export;
pub mod import;
pub mod library;
