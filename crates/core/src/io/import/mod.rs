//! Reading models: OBJ (with MTL), STL (ASCII and binary), PLY, 3MF and glTF (`.gltf`, `.glb`).
//!
//! Every reader produces a [`RawMesh`] in the file's axes; [`Model::from_raw`] then welds, cleans
//! and turns it Y up. A file that cannot be read gives an [`ImportError`] naming the line where
//! the format has lines, never a panic.

mod gltf;
mod obj;
mod ply;
mod problem;
mod stl;
mod threemf;

pub use gltf::AccessorUse;
pub use problem::{Element, Problem, Warning};

use crate::mesh::axes::UpAxis;
use crate::mesh::model::{Model, RawMesh};
use std::fmt;
use std::io::Read;
use std::path::Path;

/// Files above this size are refused before they are read: a model this large is not a Blocks
/// model, and reading it would take the machine's memory.
pub const MAX_FILE_BYTES: u64 = 1 << 30;

/// The formats printready reads.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Format {
    Obj,
    Stl,
    Ply,
    ThreeMf,
    /// glTF 2.0, JSON (`.gltf`) or binary (`.glb`).
    Gltf,
}

impl Format {
    /// The format a file name's extension names.
    pub fn from_path(path: &Path) -> Option<Format> {
        let ext = path.extension()?.to_str()?.to_ascii_lowercase();
        match ext.as_str() {
            "obj" => Some(Format::Obj),
            "stl" => Some(Format::Stl),
            "ply" => Some(Format::Ply),
            "3mf" => Some(Format::ThreeMf),
            "gltf" | "glb" => Some(Format::Gltf),
            _ => None,
        }
    }

    /// OBJ files are Y up (Blocks and most modelling tools), glTF by its definition; the rest Z up.
    pub fn default_up(self) -> UpAxis {
        match self {
            Format::Obj | Format::Gltf => UpAxis::Y,
            Format::Stl | Format::Ply | Format::ThreeMf => UpAxis::Z,
        }
    }
}

#[derive(Clone, Debug, Default)]
pub struct ImportOptions {
    /// Overrides the format's up axis (`--up`).
    pub up: Option<UpAxis>,
}

/// A model read from a file, with what the reader noticed but could work around.
#[derive(Clone, Debug)]
pub struct Loaded {
    pub model: Model,
    pub format: Format,
    /// For example a missing MTL file, or comma decimals converted.
    pub warnings: Vec<Warning>,
}

/// Why a file could not be read, and where.
#[derive(Clone, Debug, PartialEq)]
pub struct ImportError {
    pub problem: Problem,
    /// 1-based line of the problem, where the format has lines.
    pub line: Option<usize>,
}

impl ImportError {
    pub(crate) fn new(problem: Problem) -> Self {
        Self { problem, line: None }
    }

    pub(crate) fn at_line(line: usize, problem: Problem) -> Self {
        Self { problem, line: Some(line) }
    }
}

impl fmt::Display for ImportError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self.line {
            Some(line) => write!(f, "line {line}: {}", self.problem),
            None => write!(f, "{}", self.problem),
        }
    }
}

impl std::error::Error for ImportError {}

/// Reads a model file; sibling files (an OBJ's MTL, a glTF's buffers) are looked up beside it.
pub fn load_path(path: &Path, options: &ImportOptions) -> Result<Loaded, ImportError> {
    load_file_bytes(&crate::timing::stage("read", || read_file(path))?, path, options)
}

/// Reads a model file as the triangle soup it holds, before welding and clean-up, in the file's
/// axes: what another tool that reads the same file sees.
pub fn read_raw_path(path: &Path) -> Result<(RawMesh, Format, Vec<Warning>), ImportError> {
    read_raw(&read_file(path)?, format_of(path)?, path.parent())
}

/// The bytes of a model file, or why printready does not open it (a type it does not read, a
/// folder, a file over the size it opens).
pub fn read_file(path: &Path) -> Result<Vec<u8>, ImportError> {
    Ok(read_file_in_chunks(path, |_, _| true)?.unwrap_or_default())
}

/// [`read_file`] a mebibyte at a time, telling `progress` the bytes read so far and the file's
/// size after each; it stops, with `None`, as soon as `progress` says not to go on (a newer file
/// was asked for).
pub fn read_file_in_chunks(
    path: &Path,
    mut progress: impl FnMut(u64, u64) -> bool,
) -> Result<Option<Vec<u8>>, ImportError> {
    format_of(path)?;
    let metadata = std::fs::metadata(path).map_err(|e| ImportError::new(Problem::CannotOpen((&e).into())))?;
    if metadata.is_dir() {
        return Err(ImportError::new(Problem::Folder));
    }
    if metadata.len() > MAX_FILE_BYTES {
        return Err(ImportError::new(Problem::TooLarge {
            gigabytes: metadata.len() as f64 / 1e9,
            limit_gb: MAX_FILE_BYTES >> 30,
        }));
    }
    let cannot_read = |e: std::io::Error| ImportError::new(Problem::CannotRead((&e).into()));
    let mut file = std::fs::File::open(path).map_err(cannot_read)?;
    let mut bytes = Vec::with_capacity(metadata.len() as usize);
    let mut chunk = vec![0; 1 << 20];
    loop {
        let n = file.read(&mut chunk).map_err(cannot_read)?;
        if n == 0 {
            return Ok(Some(bytes));
        }
        bytes.extend_from_slice(&chunk[..n]);
        // A file that grows while it is read counts to what has been read.
        if !progress(bytes.len() as u64, metadata.len().max(bytes.len() as u64)) {
            return Ok(None);
        }
        if bytes.len() as u64 > MAX_FILE_BYTES {
            let gigabytes = bytes.len() as f64 / 1e9;
            return Err(ImportError::new(Problem::TooLarge { gigabytes, limit_gb: MAX_FILE_BYTES >> 30 }));
        }
    }
}

/// A model from the bytes [`read_file`] read of the file at `path`: sibling files (an OBJ's MTL)
/// are looked up beside it. For a caller that needs the bytes too, without reading them twice.
pub fn load_file_bytes(bytes: &[u8], path: &Path, options: &ImportOptions) -> Result<Loaded, ImportError> {
    let format = format_of(path)?;
    let (raw, format, warnings) = crate::timing::stage("read", || read_raw(bytes, format, path.parent()))?;
    build(raw, format, warnings, options)
}

fn format_of(path: &Path) -> Result<Format, ImportError> {
    Format::from_path(path).ok_or_else(|| ImportError::new(Problem::UnknownType))
}

/// Reads a model from memory; `name` gives the format by its extension. An OBJ's MTL and a glTF's
/// buffer files are not looked for.
pub fn load_bytes(bytes: &[u8], name: &str, options: &ImportOptions) -> Result<Loaded, ImportError> {
    let format = Format::from_path(Path::new(name)).ok_or_else(|| ImportError::new(Problem::UnknownType))?;
    let (raw, format, warnings) = read_raw(bytes, format, None)?;
    build(raw, format, warnings, options)
}

fn read_raw(bytes: &[u8], format: Format, dir: Option<&Path>) -> Result<(RawMesh, Format, Vec<Warning>), ImportError> {
    if bytes.is_empty() {
        return Err(ImportError::new(Problem::Empty));
    }
    let mut warnings = Vec::new();
    let raw: RawMesh = match format {
        Format::Obj => obj::read(bytes, dir, &mut warnings)?,
        Format::Stl => stl::read(bytes)?,
        Format::Ply => ply::read(bytes)?,
        Format::ThreeMf => threemf::read(bytes)?,
        Format::Gltf => gltf::read(bytes, dir)?,
    };
    if raw.triangles.is_empty() {
        return Err(ImportError::new(Problem::NoTriangles));
    }
    Ok((raw, format, warnings))
}

fn build(raw: RawMesh, format: Format, warnings: Vec<Warning>, options: &ImportOptions) -> Result<Loaded, ImportError> {
    let up = options.up.unwrap_or(format.default_up());
    let model =
        crate::timing::stage("weld and clean", || Model::from_raw(raw, up)).map_err(|e| ImportError::new(e.into()))?;
    if model.triangles.is_empty() {
        return Err(ImportError::new(Problem::AllZeroArea));
    }
    Ok(Loaded { model, format, warnings })
}
