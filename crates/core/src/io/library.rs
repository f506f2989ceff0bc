//! Finding the models a class has made, as they are on disk: a Blocks save folder is one model,
//! named by its folder, with Blocks' own thumbnail; Blocks' auto-saves are kept apart; any other
//! model file (OBJ, STL, PLY, 3MF, glTF) is a model of its own, named by its file. Newest first;
//! hidden folders such as printready's own `.printready/` are left out.
//!
//! Open Blocks saves each model in a folder named after it (`ExportUtils.SaveLocally`):
//! `model.obj` (Blocks' polygons), `model-triangulated.obj`, `materials.mtl`, `model.blocks`,
//! `model.gltf` with `model.bin`, `thumbnail.png` and `model.fbx`; and its last five auto-saves in
//! `Autosave/Autosave_<yyyy-MM-dd_HH-mm-ss>/`, each with `model.obj`, `materials.mtl` and
//! `model.blocks` only.
//!
//! ```
//! let class = tempfile::tempdir().unwrap();
//! let robot = class.path().join("Robot");
//! std::fs::create_dir_all(&robot).unwrap();
//! for file in ["model.obj", "model-triangulated.obj", "materials.mtl", "model.blocks", "thumbnail.png"] {
//!     std::fs::write(robot.join(file), "").unwrap();
//! }
//! std::fs::write(class.path().join("boat.stl"), "").unwrap();
//! let library = printready_core::io::library::find_models(&[class.path().to_path_buf()]);
//! let names: Vec<&str> = library.models.iter().map(|m| m.name.as_str()).collect();
//! assert_eq!(library.models.len(), 2);
//! assert!(names.contains(&"Robot") && names.contains(&"boat.stl"));
//! let robot = library.models.iter().find(|m| m.name == "Robot").unwrap();
//! assert!(robot.file.ends_with("Robot/model-triangulated.obj"));
//! assert!(robot.thumbnail.as_ref().unwrap().ends_with("Robot/thumbnail.png"));
//! ```

use crate::io::import::Format;
use serde::{Deserialize, Serialize};
use std::collections::HashSet;
use std::io::Write as _;
use std::path::{Path, PathBuf};
use std::time::SystemTime;

/// How deep under a folder models are looked for: Blocks keeps each model in a folder of its own,
/// and its auto-saves two folders down.
const DEPTH: usize = 3;

/// The files of a Blocks save that are the model, the one printready opens first. The
/// triangulated OBJ is the triangles Blocks itself draws: a bent or hollow face is then exactly
/// what the child saw, where the polygon OBJ leaves its triangulation to the reader (for a flat,
/// convex face both give the same surface).
const BLOCKS_MODEL_FILES: [&str; 3] = ["model-triangulated.obj", "model.obj", "model.gltf"];
/// What besides a model file tells a Blocks save folder.
const BLOCKS_MARKS: [&str; 2] = ["model.blocks", "materials.mtl"];
const BLOCKS_THUMBNAIL: &str = "thumbnail.png";
/// Blocks' auto-save folders: `Autosave/Autosave_<yyyy-MM-dd_HH-mm-ss>`.
const AUTOSAVES: &str = "Autosave";
const AUTOSAVE_PREFIX: &str = "Autosave_";

/// What a model on disk is.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Kind {
    /// A model the child saved in Blocks: a folder of its own.
    BlocksSave,
    /// One of Blocks' own auto-saves of the model being built.
    BlocksAutosave,
    /// A model file of its own (an export, a download).
    File,
}

/// One model of the class.
#[derive(Clone, Debug, PartialEq)]
pub struct Entry {
    /// What the class calls it: a Blocks save's folder, an auto-save's time, a file's name.
    pub name: String,
    /// The file printready opens.
    pub file: PathBuf,
    /// When it was last saved.
    pub modified: SystemTime,
    /// Its picture: Blocks' own, or the one printready rendered of it (while the model is not
    /// newer than it).
    pub thumbnail: Option<PathBuf>,
    pub kind: Kind,
    /// The verdicts of the last check of it, while the file is as it was then.
    pub verdicts: Option<Verdicts>,
}

/// The three checks' verdicts.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub struct Verdicts {
    pub one_piece: bool,
    pub stands: bool,
    pub strong: bool,
}

/// A class's models, each newest first.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Library {
    /// The children's models: Blocks saves and model files.
    pub models: Vec<Entry>,
    /// Blocks' own auto-saves, apart: not models a child chose to save.
    pub autosaves: Vec<Entry>,
}

/// The models in `folders` (and up to three folders down), each once. Folders that do not exist
/// or cannot be read are skipped.
pub fn find_models(folders: &[PathBuf]) -> Library {
    let mut found = Vec::new();
    for folder in folders {
        collect(folder, DEPTH, &mut found);
    }
    found.sort_by(|a, b| b.modified.cmp(&a.modified).then_with(|| a.file.cmp(&b.file)));
    let mut seen = HashSet::new();
    found.retain(|e| seen.insert(e.file.canonicalize().unwrap_or_else(|_| e.file.clone())));
    let (autosaves, models) = found.into_iter().partition(|e| e.kind == Kind::BlocksAutosave);
    Library { models, autosaves }
}

fn collect(folder: &Path, depth: usize, found: &mut Vec<Entry>) {
    let Ok(entries) = std::fs::read_dir(folder) else { return };
    let mut files = Vec::new();
    for entry in entries.flatten() {
        let path = entry.path();
        let hidden = entry.file_name().to_string_lossy().starts_with('.');
        let Ok(meta) = entry.metadata() else { continue };
        if meta.is_dir() && !hidden && depth > 0 {
            collect(&path, depth - 1, found);
        } else if meta.is_file() && Format::from_path(&path).is_some() {
            files.push((path, meta.modified().unwrap_or(SystemTime::UNIX_EPOCH)));
        }
    }
    let named = |name: &str| files.iter().find(|(path, _)| path.file_name().is_some_and(|n| n == name));
    let is_save = BLOCKS_MARKS.iter().any(|mark| folder.join(mark).is_file());
    let save_file = BLOCKS_MODEL_FILES.iter().find_map(|name| named(name)).filter(|_| is_save).cloned();
    if let Some((file, _)) = save_file {
        let own = |path: &Path| BLOCKS_MODEL_FILES.iter().any(|name| path.ends_with(name));
        let modified =
            files.iter().filter(|(path, _)| own(path)).map(|(_, at)| *at).max().unwrap_or(SystemTime::UNIX_EPOCH);
        found.push(blocks_save(folder, file, modified));
        files.retain(|(path, _)| !own(path));
    }
    for (file, modified) in files {
        let name = loose_file_name(&file);
        let thumbnail = fresh(rendered_thumbnail(&file), modified);
        let verdicts = recalled_verdicts(&file, modified);
        found.push(Entry { name, file, modified, thumbnail, kind: Kind::File, verdicts });
    }
}

/// A model file's name, but for one of Blocks' own names, which every model of a class has: that
/// one is named by its folder too ("Rocket (model.obj)").
fn loose_file_name(file: &Path) -> String {
    let name = file_name(file);
    let folder = file.parent().and_then(Path::file_name).map(|f| f.to_string_lossy());
    match folder {
        Some(folder) if BLOCKS_MODEL_FILES.contains(&name.as_str()) => format!("{folder} ({name})"),
        _ => name,
    }
}

fn blocks_save(folder: &Path, file: PathBuf, modified: SystemTime) -> Entry {
    let folder_name = file_name(folder);
    let in_autosaves = folder.parent().and_then(Path::file_name).is_some_and(|n| n == AUTOSAVES);
    let autosaved = folder_name.strip_prefix(AUTOSAVE_PREFIX).filter(|_| in_autosaves);
    let (kind, name) = match autosaved {
        Some(time) => (Kind::BlocksAutosave, autosave_time(time)),
        None => (Kind::BlocksSave, folder_name),
    };
    let thumbnail = Some(folder.join(BLOCKS_THUMBNAIL))
        .filter(|p| p.is_file())
        .or_else(|| fresh(rendered_thumbnail(&file), modified));
    let verdicts = recalled_verdicts(&file, modified);
    Entry { name, file, modified, thumbnail, kind, verdicts }
}

/// `2026-12-15_10-42-07` as `2026-12-15 10:42:07`; any other text as it is.
fn autosave_time(stamp: &str) -> String {
    match stamp.split_once('_') {
        Some((date, time)) if time.len() == 8 => format!("{date} {}", time.replace('-', ":")),
        _ => stamp.to_owned(),
    }
}

/// `path`, if it was written no earlier than `modified`.
fn fresh(path: PathBuf, modified: SystemTime) -> Option<PathBuf> {
    let written = std::fs::metadata(&path).and_then(|m| m.modified()).ok()?;
    (written >= modified).then_some(path)
}

/// printready's own folder beside a model: hidden, so never listed.
fn own_folder(file: &Path, what: &str) -> PathBuf {
    file.parent().unwrap_or(Path::new(".")).join(".printready").join(what)
}

fn file_name(file: &Path) -> String {
    file.file_name().map_or_else(String::new, |n| n.to_string_lossy().into_owned())
}

/// Where printready keeps the picture it renders of a model without one of Blocks'.
pub fn rendered_thumbnail(file: &Path) -> PathBuf {
    own_folder(file, "thumbnails").join(format!("{}.png", file_name(file)))
}

fn verdicts_file(file: &Path) -> PathBuf {
    own_folder(file, "checks").join(format!("{}.json", file_name(file)))
}

/// What is kept of a check: the verdicts, and when the model file was written then.
#[derive(Serialize, Deserialize)]
struct Remembered {
    modified_ns: u128,
    verdicts: Verdicts,
}

fn nanos(time: SystemTime) -> u128 {
    time.duration_since(SystemTime::UNIX_EPOCH).map_or(0, |d| d.as_nanos())
}

/// Keeps the verdicts of a check of `file` as it is now, for the library to show beside it. A
/// folder that cannot be written to (a read-only share) keeps nothing: the error says why.
pub fn remember_verdicts(file: &Path, verdicts: Verdicts) -> std::io::Result<()> {
    let modified = std::fs::metadata(file)?.modified()?;
    let kept = verdicts_file(file);
    std::fs::create_dir_all(kept.parent().unwrap_or(Path::new(".")))?;
    let text = serde_json::to_string(&Remembered { modified_ns: nanos(modified), verdicts })?;
    crate::io::export::write_atomically(&kept, |w| w.write_all(text.as_bytes()))
        .map_err(|e| std::io::Error::other(e.to_string()))
}

/// The verdicts kept of `file`, if it has not been written since.
fn recalled_verdicts(file: &Path, modified: SystemTime) -> Option<Verdicts> {
    let kept: Remembered = serde_json::from_str(&std::fs::read_to_string(verdicts_file(file)).ok()?).ok()?;
    (kept.modified_ns == nanos(modified)).then_some(kept.verdicts)
}

/// Where Blocks saves models on this computer, of the usual places (Google Blocks and Open Blocks
/// under the user's Documents folder), those that exist.
pub fn blocks_save_folders() -> Vec<PathBuf> {
    let home = std::env::var_os("USERPROFILE").or_else(|| std::env::var_os("HOME")).map(PathBuf::from);
    let Some(documents) = home.map(|h| h.join("Documents")) else { return Vec::new() };
    ["Blocks", "Open Blocks"].iter().map(|name| documents.join(name)).filter(|p| p.is_dir()).collect()
}
