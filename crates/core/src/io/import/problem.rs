//! Why a file could not be read, as a kind with its figures: the command line and the report say
//! it in English (its `Display`), the app in the child's language.

use super::Format;
use super::gltf::AccessorUse;
use crate::io::FileTrouble;
use crate::mesh::model::BuildError;
use std::fmt;

/// What in the file a problem is about.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Element {
    Vertex,
    TextureCoordinate,
    Normal,
    Colour,
    Face,
    Facet,
    Triangle,
    Object,
}

impl fmt::Display for Element {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            Element::Vertex => "vertex",
            Element::TextureCoordinate => "texture coordinate",
            Element::Normal => "normal",
            Element::Colour => "colour",
            Element::Face => "face",
            Element::Facet => "facet",
            Element::Triangle => "triangle",
            Element::Object => "object",
        })
    }
}

impl fmt::Display for Format {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            Format::Obj => "OBJ",
            Format::Stl => "STL",
            Format::Ply => "PLY",
            Format::ThreeMf => "3MF",
            Format::Gltf => "glTF",
        })
    }
}

/// Why a file is not a model printready can open.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum Problem {
    #[error("cannot open the file: {0}")]
    CannotOpen(FileTrouble),
    #[error("cannot read the file: {0}")]
    CannotRead(FileTrouble),
    #[error("this is a folder, not a model file")]
    Folder,
    #[error("the file is {gigabytes:.1} GB; printready opens models up to {limit_gb} GB")]
    TooLarge { gigabytes: f64, limit_gb: u64 },
    #[error("unknown file type: printready reads .obj, .stl, .ply, .3mf, .gltf and .glb files")]
    UnknownType,
    #[error("the file is empty")]
    Empty,
    #[error("the file has no triangles")]
    NoTriangles,
    #[error("every triangle of the file has zero area")]
    AllZeroArea,
    #[error("binary data: this is not a text {0} file")]
    NotText(Format),
    /// The reader's own words, English, for the command line.
    #[error("not a readable {format} file: {detail}")]
    Unreadable { format: Format, detail: String },
    #[error("too short to be an STL file ({bytes} bytes)")]
    TooShort { bytes: usize },
    #[error(
        "not an STL file, or a truncated binary STL: its header says {triangles} triangles, which take {needed} bytes, but the file has {bytes} bytes"
    )]
    Truncated { triangles: u32, needed: u64, bytes: usize },
    #[error("a {element} needs {needed} numbers, this one has {found}")]
    WrongNumberCount { element: Element, needed: usize, found: usize },
    #[error("'{text}' in a {element} is not a number")]
    NotANumber { element: Element, text: String },
    #[error("a {element} has the coordinate '{text}', which is not a finite number")]
    NotFinite { element: Element, text: String },
    #[error("a {element} needs at least 3 corners, this one has {found}")]
    TooFewCorners { element: Element, found: usize },
    #[error("face corner '{text}' is not a vertex number")]
    NotAnIndex { text: String },
    /// `number` is the element's own number where the format counts them (an OBJ names the line).
    #[error("{} refers to {target} {index}, but the file has {count}", which(.element, .number))]
    BadReference { element: Element, number: Option<usize>, target: Element, index: i64, count: usize },
    #[error("{element} {number} has no {what}")]
    Missing { element: Element, number: usize, what: &'static str },
    #[error("the 3MF file's build places object {id}, which is not there")]
    MissingObject { id: usize },
    #[error("3MF components nest more than {limit} deep (a cycle?)")]
    NestedTooDeep { limit: usize },
    #[error("3MF components place more than {limit} objects")]
    TooManyPlaced { limit: usize },
    /// `uri` is the file the glTF names, `None` for a GLB's own chunk; `trouble` why that file
    /// was not read, `None` when it was not looked for (a model read from memory).
    #[error("the glTF file's buffer {buffer} is not there{}", buffer_source(.uri, .trouble))]
    BufferMissing { buffer: usize, uri: Option<String>, trouble: Option<FileTrouble> },
    #[error("the glTF file's buffer {buffer} cannot be decoded: {why}")]
    BufferUnreadable { buffer: usize, why: String },
    #[error("the glTF file's buffer {buffer} should have {needed} bytes, it has {found}")]
    BufferTooShort { buffer: usize, needed: u64, found: u64 },
    #[error("glTF accessor {accessor} reads up to byte {end} of data that has {length} bytes")]
    AccessorOutOfRange { accessor: usize, end: u64, length: u64 },
    #[error("glTF accessor {accessor} should hold {}", what_it_holds(.purpose))]
    AccessorType { accessor: usize, purpose: AccessorUse },
    #[error("glTF accessor {accessor} is sparse, which printready does not read")]
    SparseAccessor { accessor: usize },
}

impl From<BuildError> for Problem {
    fn from(e: BuildError) -> Self {
        match e {
            BuildError::NonFinite { value, .. } => {
                let text = value.iter().find(|x| !x.is_finite()).map_or_else(String::new, |x| x.to_string());
                Problem::NotFinite { element: Element::Vertex, text }
            }
            BuildError::IndexOutOfRange { triangle, index, count } => Problem::BadReference {
                element: Element::Triangle,
                number: Some(triangle),
                target: Element::Vertex,
                index: i64::from(index),
                count,
            },
        }
    }
}

fn buffer_source(uri: &Option<String>, trouble: &Option<FileTrouble>) -> String {
    match (uri, trouble) {
        (None, _) => " (a GLB file without its binary chunk)".to_owned(),
        (Some(uri), None) => format!(" ({uri} not looked for)"),
        (Some(uri), Some(trouble)) => format!(" ({uri}: {trouble})"),
    }
}

fn what_it_holds(purpose: &AccessorUse) -> &'static str {
    match purpose {
        AccessorUse::Positions => "positions, three 32-bit floats each",
        AccessorUse::Indices => "corner numbers, unsigned whole numbers",
    }
}

fn which(element: &Element, number: &Option<usize>) -> String {
    match number {
        Some(n) => format!("{element} {n}"),
        None => format!("a {element}"),
    }
}

/// What a reader noticed in a file it could still read, and worked around: as a kind with its
/// figures, like a [`Problem`], so the app and the terminal say it in the user's language.
#[derive(Clone, Debug, PartialEq)]
pub enum Warning {
    /// Numbers such as `1,5`, read as `1.5`.
    CommaDecimals,
    /// The OBJ names a materials file, but was read without a folder to look for it in.
    MaterialsNotLookedFor { file: String },
    /// The materials file could not be opened or read.
    MaterialsUnread { file: String, trouble: FileTrouble },
    /// The materials file's name is a folder or another thing that is not a file.
    MaterialsNotAFile { file: String },
    /// The materials file is larger than one ever is.
    MaterialsTooLarge { file: String, bytes: u64 },
    /// A line of the materials file is wrong.
    MaterialsBadLine { file: String, error: Box<super::ImportError> },
    /// The MTL reader could not read the materials file, in its own words (`detail`, English).
    MaterialsBroken { file: String, detail: String },
}

impl fmt::Display for Warning {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Warning::CommaDecimals => f.write_str("numbers use a comma as decimal separator; read as points"),
            Warning::MaterialsNotLookedFor { file } => write!(f, "material file {file} not looked for"),
            Warning::MaterialsUnread { file, trouble } => {
                write!(f, "material file {file} not read ({trouble}): colours left grey")
            }
            Warning::MaterialsNotAFile { file } => {
                write!(f, "material file {file} not read (not a file): colours left grey")
            }
            Warning::MaterialsTooLarge { file, bytes } => {
                write!(
                    f,
                    "material file {file} not read ({bytes} bytes, more than a material file has): colours left grey"
                )
            }
            Warning::MaterialsBadLine { file, error } => {
                write!(f, "material file {file} is broken ({error}): colours left grey")
            }
            Warning::MaterialsBroken { file, detail } => {
                write!(f, "material file {file} is broken ({detail}): colours left grey")
            }
        }
    }
}
