//! Why something could not be done, in the app's language: a file that does not open, a
//! correction refused, a print not saved. The core says each as a kind with its figures; the
//! English of its `Display` is for the command line and the log.

use super::lang::{Texts, figure};
use printready_core::edit::corrections::CorrectionError;
use printready_core::io::FileTrouble;
use printready_core::io::export::ExportError;
use printready_core::io::import::{AccessorUse, Element, ImportError, Problem, Warning};
use printready_core::volume::union::UnionError;

/// Why the app did not open a file.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum LoadError {
    #[error("{0}")]
    Import(#[from] ImportError),
    #[error(
        "it has {triangles} triangles, more than the {limit} the app works with at once; make it simpler in Blocks, or check it with `printready check`, which has no limit"
    )]
    TooManyTriangles { triangles: usize, limit: usize },
}

pub fn load_error(t: &Texts, error: &LoadError) -> String {
    match error {
        LoadError::Import(e) => import_error(t, e),
        LoadError::TooManyTriangles { triangles, limit } => {
            t.fill("too_many_triangles", &[("triangles", (*triangles).into()), ("limit", (*limit).into())])
        }
    }
}

pub fn import_error(t: &Texts, error: &ImportError) -> String {
    let problem = import_problem(t, &error.problem);
    match error.line {
        Some(line) => t.fill("at_line", &[("line", line.into()), ("problem", problem.into())]),
        None => problem,
    }
}

fn import_problem(t: &Texts, problem: &Problem) -> String {
    let el = |e: &Element| ("element", element(t, *e).into());
    match problem {
        Problem::CannotOpen(trouble) => t.fill("problem_cannot_open", &[("why", file_trouble(t, trouble).into())]),
        Problem::CannotRead(trouble) => t.fill("problem_cannot_read", &[("why", file_trouble(t, trouble).into())]),
        Problem::Folder => t.get("problem_folder"),
        Problem::TooLarge { gigabytes, limit_gb } => {
            t.fill("problem_too_large", &[("size_gb", figure(*gigabytes, 1)), ("limit_gb", (*limit_gb).into())])
        }
        Problem::UnknownType => t.get("problem_unknown_type"),
        Problem::Empty => t.get("problem_empty"),
        Problem::NoTriangles => t.get("problem_no_triangles"),
        Problem::AllZeroArea => t.get("problem_zero_area"),
        Problem::NotText(format) => t.fill("problem_not_text", &[("format", format.to_string().into())]),
        // The reader's own words are English: the log has them.
        Problem::Unreadable { format, .. } => t.fill("problem_unreadable", &[("format", format.to_string().into())]),
        Problem::TooShort { bytes } => t.fill("problem_too_short", &[("bytes", (*bytes).into())]),
        Problem::Truncated { triangles, .. } => t.fill("problem_truncated", &[("triangles", (*triangles).into())]),
        Problem::WrongNumberCount { element: e, needed, found } => {
            t.fill("problem_number_count", &[el(e), ("needed", (*needed).into()), ("found", (*found).into())])
        }
        Problem::NotANumber { element: e, text } => {
            t.fill("problem_not_a_number", &[el(e), ("text", text.as_str().into())])
        }
        Problem::NotFinite { element: e, text } => {
            t.fill("problem_not_finite", &[el(e), ("text", text.as_str().into())])
        }
        Problem::TooFewCorners { element: e, found } => {
            t.fill("problem_few_corners", &[el(e), ("found", (*found).into())])
        }
        Problem::NotAnIndex { text } => t.fill("problem_not_an_index", &[("text", text.as_str().into())]),
        Problem::BadReference { element: e, target, index, count, .. } => t.fill(
            "problem_bad_reference",
            &[el(e), ("target", element(t, *target).into()), ("index", (*index).into()), ("count", (*count).into())],
        ),
        Problem::Missing { element: e, number, what } => {
            t.fill("problem_missing", &[el(e), ("number", (*number).into()), ("field", (*what).into())])
        }
        Problem::MissingObject { id } => t.fill("problem_missing_object", &[("id", (*id).into())]),
        Problem::NestedTooDeep { limit } => t.fill("problem_too_deep", &[("levels", (*limit).into())]),
        Problem::TooManyPlaced { limit } => t.fill("problem_too_many", &[("objects", (*limit).into())]),
        Problem::BufferMissing { buffer, uri, trouble } => {
            let buffer = ("buffer", (*buffer).into());
            match (uri, trouble) {
                (None, _) => t.fill("problem_buffer_not_in_glb", &[buffer]),
                (Some(uri), None) => t.fill("problem_buffer_not_looked_for", &[buffer, ("file", uri.as_str().into())]),
                (Some(uri), Some(trouble)) => t.fill(
                    "problem_buffer_missing",
                    &[buffer, ("file", uri.as_str().into()), ("why", file_trouble(t, trouble).into())],
                ),
            }
        }
        // The decoder's own words are English: the log has them.
        Problem::BufferUnreadable { buffer, .. } => {
            t.fill("problem_buffer_unreadable", &[("buffer", (*buffer).into())])
        }
        Problem::BufferTooShort { buffer, needed, found } => t.fill(
            "problem_buffer_too_short",
            &[("buffer", (*buffer).into()), ("needed", (*needed).into()), ("found", (*found).into())],
        ),
        Problem::AccessorOutOfRange { accessor, end, length } => t.fill(
            "problem_accessor_out_of_range",
            &[("accessor", (*accessor).into()), ("end", (*end).into()), ("length", (*length).into())],
        ),
        Problem::AccessorType { accessor, purpose } => t.fill(
            match purpose {
                AccessorUse::Positions => "problem_accessor_positions",
                AccessorUse::Indices => "problem_accessor_indices",
            },
            &[("accessor", (*accessor).into())],
        ),
        Problem::SparseAccessor { accessor } => t.fill("problem_accessor_sparse", &[("accessor", (*accessor).into())]),
    }
}

/// What a reader worked around in a file it could read.
pub fn warning(t: &Texts, warning: &Warning) -> String {
    let file = |file: &String| ("file", file.as_str().into());
    match warning {
        Warning::CommaDecimals => t.get("warning_comma_decimals"),
        Warning::MaterialsNotLookedFor { file: f } => t.fill("warning_materials_not_looked_for", &[file(f)]),
        Warning::MaterialsUnread { file: f, trouble } => {
            t.fill("warning_materials_unread", &[file(f), ("why", file_trouble(t, trouble).into())])
        }
        Warning::MaterialsNotAFile { file: f } => t.fill("warning_materials_not_a_file", &[file(f)]),
        Warning::MaterialsTooLarge { file: f, bytes } => {
            t.fill("warning_materials_too_large", &[file(f), ("bytes", (*bytes).into())])
        }
        Warning::MaterialsBadLine { file: f, error } => {
            t.fill("warning_materials_broken", &[file(f), ("why", import_error(t, error).into())])
        }
        // The MTL reader's own words are English: the log has them.
        Warning::MaterialsBroken { file: f, .. } => t.fill("warning_materials_unreadable", &[file(f)]),
    }
}

fn element(t: &Texts, element: Element) -> String {
    t.get(match element {
        Element::Vertex => "element_vertex",
        Element::TextureCoordinate => "element_texture_coordinate",
        Element::Normal => "element_normal",
        Element::Colour => "element_colour",
        Element::Face => "element_face",
        Element::Facet => "element_facet",
        Element::Triangle => "element_triangle",
        Element::Object => "element_object",
    })
}

fn file_trouble(t: &Texts, trouble: &FileTrouble) -> String {
    t.get(match trouble {
        FileTrouble::NotFound => "trouble_not_found",
        FileTrouble::NoPermission => "trouble_no_permission",
        FileTrouble::DiskFull => "trouble_disk_full",
        // The system's own words are English: the log has them.
        FileTrouble::Other(_) => "trouble_other",
    })
}

/// Why a correction was not made.
pub fn correction_error(t: &Texts, error: &CorrectionError) -> String {
    t.get(match error {
        CorrectionError::NoSuchTriangle(_) => "refused_nothing_there",
        CorrectionError::LastComponent => "refused_last_piece",
        CorrectionError::NotPositive(_) => "refused_too_small",
        CorrectionError::Fraction(_) => "refused_flatten",
        CorrectionError::ZeroLength => "refused_strut_ends",
    })
}

/// Why the print was not saved.
pub fn export_error(t: &Texts, error: &ExportError) -> String {
    match error {
        ExportError::Io { path, trouble } => {
            t.fill("export_cannot_write", &[("file", path.as_str().into()), ("why", file_trouble(t, trouble).into())])
        }
        ExportError::Empty | ExportError::Union(UnionError::Empty) => t.get("export_empty"),
        ExportError::Union(UnionError::NothingLeft) => t.get("nothing_to_print"),
        // The engine's words are English: the log has them.
        ExportError::Union(UnionError::Engine(_)) => t.get("export_union_failed"),
        ExportError::Usage(_) => t.get("export_failed"),
    }
}
