//! Finding the models a class has made: the OBJ files in some folders and the folders under them,
//! newest first, leaving out hidden folders such as printready's own `.printready/` (autosaves).
//!
//! ```
//! let dir = tempfile::tempdir().unwrap();
//! std::fs::create_dir_all(dir.path().join("robot/.printready")).unwrap();
//! std::fs::write(dir.path().join("robot/model.obj"), "").unwrap();
//! std::fs::write(dir.path().join("robot/.printready/model.obj"), "").unwrap();
//! let found = printready_core::io::library::find_models(&[dir.path().to_path_buf()]);
//! assert_eq!(found.len(), 1);
//! assert!(found[0].path.ends_with("robot/model.obj"));
//! ```

use std::path::{Path, PathBuf};
use std::time::SystemTime;

/// How deep under a folder models are looked for: Blocks keeps each model in a folder of its own.
const DEPTH: usize = 3;

#[derive(Clone, Debug, PartialEq, Eq)]
pub struct ModelFile {
    pub path: PathBuf,
    pub modified: SystemTime,
}

/// The OBJ files in `folders` (and up to three folders down), each once, newest first. Folders
/// that do not exist or cannot be read are skipped.
pub fn find_models(folders: &[PathBuf]) -> Vec<ModelFile> {
    let mut found = Vec::new();
    for folder in folders {
        collect(folder, DEPTH, &mut found);
    }
    found.sort_by(|a, b| b.modified.cmp(&a.modified).then_with(|| a.path.cmp(&b.path)));
    let mut seen = std::collections::HashSet::new();
    found.retain(|f| seen.insert(f.path.canonicalize().unwrap_or_else(|_| f.path.clone())));
    found
}

fn collect(folder: &Path, depth: usize, found: &mut Vec<ModelFile>) {
    let Ok(entries) = std::fs::read_dir(folder) else { return };
    for entry in entries.flatten() {
        let path = entry.path();
        let hidden = entry.file_name().to_string_lossy().starts_with('.');
        let Ok(meta) = entry.metadata() else { continue };
        if meta.is_dir() && !hidden && depth > 0 {
            collect(&path, depth - 1, found);
        } else if meta.is_file() && path.extension().is_some_and(|e| e.eq_ignore_ascii_case("obj")) {
            found.push(ModelFile { path, modified: meta.modified().unwrap_or(SystemTime::UNIX_EPOCH) });
        }
    }
}

/// Where Blocks saves models on this computer, of the usual places (Google Blocks and Open Blocks
/// under the user's Documents folder), those that exist.
pub fn blocks_save_folders() -> Vec<PathBuf> {
    let home = std::env::var_os("USERPROFILE").or_else(|| std::env::var_os("HOME")).map(PathBuf::from);
    let Some(documents) = home.map(|h| h.join("Documents")) else { return Vec::new() };
    ["Blocks", "Open Blocks"].iter().map(|name| documents.join(name)).filter(|p| p.is_dir()).collect()
}
