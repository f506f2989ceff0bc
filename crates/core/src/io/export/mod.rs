//! Writing models for the slicer: binary STL (default), ASCII STL, 3MF (millimetres) and OBJ with
//! its MTL, scaled to the target size, turned Z up (OBJ stays Y up) and written atomically.

mod obj;
mod stl;
mod threemf;

use crate::io::FileTrouble;
use crate::mesh::axes::UpAxis;
use crate::mesh::model::Model;
use crate::profile::PrintProfile;
use crate::volume::union::{Repairs, UnionError, union_of_shells};
use glam::DVec3;
use std::io::Write;
use std::path::{Path, PathBuf};

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ExportFormat {
    StlBinary,
    StlAscii,
    ThreeMf,
    Obj,
}

impl ExportFormat {
    /// The format for an output path's extension; `ascii` picks ASCII STL.
    pub fn for_path(path: &Path, ascii: bool) -> Result<ExportFormat, ExportError> {
        let ext = path.extension().and_then(|e| e.to_str()).map(str::to_ascii_lowercase);
        match (ext.as_deref(), ascii) {
            (Some("stl"), false) => Ok(ExportFormat::StlBinary),
            (Some("stl"), true) => Ok(ExportFormat::StlAscii),
            (Some("3mf"), false) => Ok(ExportFormat::ThreeMf),
            (Some("obj"), false) => Ok(ExportFormat::Obj),
            (Some("3mf" | "obj"), true) => Err(ExportError::Usage("--ascii is only for .stl files".to_owned())),
            _ => Err(ExportError::Usage(format!(
                "cannot tell the format of '{}': name it .stl, .3mf or .obj",
                path.display()
            ))),
        }
    }
}

#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum ExportError {
    #[error("{0}")]
    Usage(String),
    #[error("cannot write {path}: {trouble}")]
    Io { path: String, trouble: FileTrouble },
    #[error("the model has no solid triangles to export")]
    Empty,
    #[error("cannot make one solid of the model: {0}")]
    Union(#[from] UnionError),
}

/// What was written.
#[derive(Clone, Debug, PartialEq)]
pub struct Exported {
    pub files: Vec<PathBuf>,
    pub triangles: usize,
    /// The size of the print in millimetres, in the exported file's axes.
    pub size_mm: DVec3,
    /// What a solid export changed to make one closed surface (nothing otherwise).
    pub repairs: Repairs,
}

/// Positions and triangles as they go into the file: millimetres, in the file's axes.
pub(crate) struct PrintMesh<'a> {
    pub model: &'a Model,
    pub positions: Vec<DVec3>,
    /// Indices into `positions`, sheets left out (they have no thickness to print).
    pub triangles: Vec<usize>,
}

impl PrintMesh<'_> {
    pub fn corners(&self, t: usize) -> [DVec3; 3] {
        self.model.triangles[t].vertices.map(|v| self.positions[v as usize])
    }
}

/// Writes `model` scaled so its longest side as opened is `size_mm`.
pub fn export(model: &Model, path: &Path, format: ExportFormat, size_mm: f64) -> Result<Exported, ExportError> {
    let triangles: Vec<usize> = (0..model.triangles.len()).filter(|&t| !model.triangles[t].sheet).collect();
    if triangles.is_empty() {
        return Err(ExportError::Empty);
    }
    let scale = model.print_scale(size_mm);
    let axes = if format == ExportFormat::Obj { UpAxis::Y } else { UpAxis::Z };
    let positions: Vec<DVec3> = model.positions.iter().map(|p| axes.to_file(*p) * scale).collect();
    let mesh = PrintMesh { model, positions, triangles };

    let mut files = Vec::new();
    match format {
        ExportFormat::StlBinary => write_atomically(path, |w| stl::write_binary(&mesh, w))?,
        ExportFormat::StlAscii => write_atomically(path, |w| stl::write_ascii(&mesh, w))?,
        ExportFormat::ThreeMf => write_atomically(path, |w| threemf::write(&mesh, w))?,
        ExportFormat::Obj => {
            let mtl = path.with_extension("mtl");
            write_atomically(&mtl, |w| obj::write_mtl(model, w))?;
            files.push(mtl.clone());
            let mtl_name = mtl.file_name().map(|n| n.to_string_lossy().into_owned()).unwrap_or_default();
            write_atomically(path, |w| obj::write_obj(&mesh, &mtl_name, w))?;
        }
    }
    files.insert(0, path.to_path_buf());
    let (lo, hi) = mesh
        .triangles
        .iter()
        .flat_map(|&t| mesh.corners(t))
        .fold((DVec3::INFINITY, DVec3::NEG_INFINITY), |(lo, hi), p| (lo.min(p), hi.max(p)));
    Ok(Exported { files, triangles: mesh.triangles.len(), size_mm: hi - lo, repairs: Repairs::default() })
}

/// Writes the union of all shells of `model` as one closed manifold mesh ([`crate::volume::union`]), so a
/// slicer finds nothing to repair where primitives overlap; otherwise as [`export`].
pub fn export_solid(
    model: &Model,
    path: &Path,
    format: ExportFormat,
    profile: &PrintProfile,
) -> Result<Exported, ExportError> {
    let union = union_of_shells(model, profile)?;
    let done = export(&union.model, path, format, profile.target_size_mm)?;
    Ok(Exported { repairs: union.repairs, ..done })
}

/// Writes into a temporary file beside `path` and renames it over `path` only when complete, so a
/// failed export leaves no half file and keeps an earlier one.
pub fn write_atomically(
    path: &Path,
    write: impl FnOnce(&mut std::io::BufWriter<&mut std::fs::File>) -> std::io::Result<()>,
) -> Result<(), ExportError> {
    let io_error = |e: std::io::Error| ExportError::Io { path: path.display().to_string(), trouble: (&e).into() };
    let dir = match path.parent() {
        Some(d) if !d.as_os_str().is_empty() => d,
        _ => Path::new("."),
    };
    let mut file =
        tempfile::Builder::new().prefix(".printready-").suffix(".part").tempfile_in(dir).map_err(io_error)?;
    {
        let mut w = std::io::BufWriter::new(file.as_file_mut());
        write(&mut w).map_err(io_error)?;
        w.flush().map_err(io_error)?;
    }
    file.as_file().sync_all().map_err(io_error)?;
    // A file for others to open (a slicer, a browser), not the private one a temporary file is.
    #[cfg(unix)]
    std::fs::set_permissions(file.path(), std::os::unix::fs::PermissionsExt::from_mode(0o644)).map_err(io_error)?;
    file.persist(path).map_err(|e| io_error(e.error))?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn format_from_extension() {
        assert_eq!(ExportFormat::for_path(Path::new("a.STL"), false).unwrap(), ExportFormat::StlBinary);
        assert_eq!(ExportFormat::for_path(Path::new("a.stl"), true).unwrap(), ExportFormat::StlAscii);
        assert_eq!(ExportFormat::for_path(Path::new("a.3mf"), false).unwrap(), ExportFormat::ThreeMf);
        assert!(ExportFormat::for_path(Path::new("a.obj"), true).is_err());
        assert!(ExportFormat::for_path(Path::new("a.gcode"), false).is_err());
    }

    #[test]
    fn a_failed_write_keeps_the_earlier_file() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("out.stl");
        std::fs::write(&path, b"earlier export").unwrap();
        let result = write_atomically(&path, |w| {
            w.write_all(b"half a fi")?;
            Err(std::io::Error::other("disk full"))
        });
        assert!(result.is_err());
        assert_eq!(std::fs::read(&path).unwrap(), b"earlier export");
        let leftovers: Vec<_> = std::fs::read_dir(dir.path()).unwrap().collect();
        assert_eq!(leftovers.len(), 1, "no temporary file is left behind");
    }

    #[cfg(unix)]
    #[test]
    fn a_written_file_is_readable_by_others() {
        use std::os::unix::fs::PermissionsExt;
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("out.stl");
        write_atomically(&path, |w| w.write_all(b"solid")).unwrap();
        assert_eq!(std::fs::metadata(&path).unwrap().permissions().mode() & 0o777, 0o644);
    }
}
