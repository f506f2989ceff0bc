//! Why something could not be done, in the app's language: a file that does not open, a
//! correction refused, a print not saved. The core says each as a kind with its figures; the
//! English of its `Display` is for the command line and the log.

use super::lang::Texts;
use printready_core::edit::corrections::CorrectionError;
use printready_core::io::FileTrouble;
use printready_core::io::export::ExportError;
use printready_core::io::import::{Element, ImportError, Problem};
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
            t.fill("too_many_triangles", &[("n", triangles.to_string()), ("limit", limit.to_string())])
        }
    }
}

pub fn import_error(t: &Texts, error: &ImportError) -> String {
    let problem = import_problem(t, &error.problem);
    match error.line {
        Some(line) => t.fill("at_line", &[("line", line.to_string()), ("problem", problem)]),
        None => problem,
    }
}

fn import_problem(t: &Texts, problem: &Problem) -> String {
    let el = |e: &Element| ("element", element(t, *e));
    match problem {
        Problem::CannotOpen(trouble) => t.fill("problem_cannot_open", &[("why", file_trouble(t, trouble))]),
        Problem::CannotRead(trouble) => t.fill("problem_cannot_read", &[("why", file_trouble(t, trouble))]),
        Problem::Folder => t.get("problem_folder").to_owned(),
        Problem::TooLarge { gigabytes, limit_gb } => {
            t.fill("problem_too_large", &[("size", format!("{gigabytes:.1}")), ("limit", limit_gb.to_string())])
        }
        Problem::UnknownType => t.get("problem_unknown_type").to_owned(),
        Problem::Empty => t.get("problem_empty").to_owned(),
        Problem::NoTriangles => t.get("problem_no_triangles").to_owned(),
        Problem::AllZeroArea => t.get("problem_zero_area").to_owned(),
        Problem::NotText(format) => t.fill("problem_not_text", &[("format", format.to_string())]),
        // The reader's own words are English: the log has them.
        Problem::Unreadable { format, .. } => t.fill("problem_unreadable", &[("format", format.to_string())]),
        Problem::TooShort { bytes } => t.fill("problem_too_short", &[("bytes", bytes.to_string())]),
        Problem::Truncated { triangles, .. } => t.fill("problem_truncated", &[("n", triangles.to_string())]),
        Problem::WrongNumberCount { element: e, needed, found } => {
            t.fill("problem_number_count", &[el(e), ("needed", needed.to_string()), ("found", found.to_string())])
        }
        Problem::NotANumber { element: e, text } => t.fill("problem_not_a_number", &[el(e), ("text", text.clone())]),
        Problem::NotFinite { element: e, text } => t.fill("problem_not_finite", &[el(e), ("text", text.clone())]),
        Problem::TooFewCorners { element: e, found } => {
            t.fill("problem_few_corners", &[el(e), ("found", found.to_string())])
        }
        Problem::NotAnIndex { text } => t.fill("problem_not_an_index", &[("text", text.clone())]),
        Problem::BadReference { element: e, target, index, count, .. } => t.fill(
            "problem_bad_reference",
            &[el(e), ("target", element(t, *target)), ("index", index.to_string()), ("count", count.to_string())],
        ),
        Problem::Missing { element: e, number, what } => {
            t.fill("problem_missing", &[el(e), ("number", number.to_string()), ("what", (*what).to_owned())])
        }
        Problem::MissingObject { id } => t.fill("problem_missing_object", &[("id", id.to_string())]),
        Problem::NestedTooDeep { limit } => t.fill("problem_too_deep", &[("limit", limit.to_string())]),
        Problem::TooManyPlaced { limit } => t.fill("problem_too_many", &[("limit", limit.to_string())]),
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
    .to_owned()
}

fn file_trouble(t: &Texts, trouble: &FileTrouble) -> String {
    t.get(match trouble {
        FileTrouble::NotFound => "trouble_not_found",
        FileTrouble::NoPermission => "trouble_no_permission",
        FileTrouble::DiskFull => "trouble_disk_full",
        // The system's own words are English: the log has them.
        FileTrouble::Other(_) => "trouble_other",
    })
    .to_owned()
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
    .to_owned()
}

/// Why the print was not saved.
pub fn export_error(t: &Texts, error: &ExportError) -> String {
    match error {
        ExportError::Io { path, trouble } => {
            t.fill("export_cannot_write", &[("file", path.clone()), ("why", file_trouble(t, trouble))])
        }
        ExportError::Empty | ExportError::Union(UnionError::Empty) => t.get("export_empty").to_owned(),
        ExportError::Union(UnionError::NothingLeft) => t.get("nothing_to_print").to_owned(),
        // The engine's words are English: the log has them.
        ExportError::Union(UnionError::Engine(_)) => t.get("export_union_failed").to_owned(),
        ExportError::Usage(_) => t.get("export_failed").to_owned(),
    }
}
