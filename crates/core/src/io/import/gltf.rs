//! glTF 2.0, as `.gltf` (JSON, its buffers in `.bin` files beside it or in data URIs) and `.glb`
//! (one binary file): the gltf crate parses and validates the document; the triangles of every
//! mesh placed by the scene's nodes are read here, each accessor checked against its buffer before
//! a byte of it is read. Y up and metres, as the format says; a material's base colour is the
//! triangles' colour.

use super::{Element, Format, ImportError, MAX_FILE_BYTES, Problem};
use crate::mesh::model::{Material, RawMesh, Unit};
use base64::Engine;
use glam::{DMat4, DVec3};
use gltf::accessor::{DataType, Dimensions};
use gltf::mesh::{Mode, Semantic};
use std::path::Path;

/// Nodes nest at most this deep (the format forbids cycles; a broken file may still have one)...
const DEEPEST: usize = 64;
/// ...and place at most this many meshes in all.
const MOST_PLACED: usize = 100_000;

/// What an accessor is read for: each use allows its own component types.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum AccessorUse {
    /// Three 32-bit floats per vertex.
    Positions,
    /// One unsigned whole number per corner.
    Indices,
}

pub(super) fn read(bytes: &[u8], dir: Option<&Path>) -> Result<RawMesh, ImportError> {
    let unreadable = |detail: String| ImportError::new(Problem::Unreadable { format: Format::Gltf, detail });
    let parsed = gltf::Gltf::from_slice_without_validation(bytes).map_err(|e| unreadable(e.to_string()))?;
    // The crate's validation looks up each primitive's positions without checking that they are
    // there (gltf-json 1.4.1 panics): checked first, here.
    let json = parsed.document.into_json();
    let accessors = json.accessors.len();
    let positions = json
        .meshes
        .iter()
        .flat_map(|m| &m.primitives)
        .filter_map(|p| p.attributes.get(&gltf::json::validation::Checked::Valid(Semantic::Positions)));
    if let Some(missing) = positions.map(|a| a.value()).find(|&a| a >= accessors) {
        return Err(unreadable(format!("positions from accessor {missing}, of {accessors}")));
    }
    let document = gltf::Document::from_json(json).map_err(|e| unreadable(e.to_string()))?;
    let gltf = gltf::Gltf { document, blob: parsed.blob };
    let buffers = gltf
        .document
        .buffers()
        .map(|buffer| buffer_data(&buffer, gltf.blob.as_deref(), dir))
        .collect::<Result<Vec<_>, _>>()?;
    let mut reader = Reader { buffers, raw: RawMesh { unit: Unit::Metre, ..RawMesh::default() }, placed: 0 };
    let mut materials = vec![None; gltf.document.materials().len()];
    // The default scene, or the first; a file without scenes shows nothing.
    let scene = gltf.document.default_scene().or_else(|| gltf.document.scenes().next());
    for node in scene.iter().flat_map(|scene| scene.nodes()) {
        reader.place(&node, DMat4::IDENTITY, 0, &mut materials)?;
    }
    Ok(reader.raw)
}

/// A buffer's bytes: the GLB's own chunk, a data URI, or a file beside the glTF.
fn buffer_data(buffer: &gltf::Buffer, blob: Option<&[u8]>, dir: Option<&Path>) -> Result<Vec<u8>, ImportError> {
    let index = buffer.index();
    let data = match buffer.source() {
        gltf::buffer::Source::Bin => blob
            .ok_or_else(|| ImportError::new(Problem::BufferMissing { buffer: index, uri: None, trouble: None }))?
            .to_vec(),
        gltf::buffer::Source::Uri(uri) => match uri.strip_prefix("data:") {
            Some(data_uri) => {
                let encoded = data_uri.split_once(";base64,").map(|(_, data)| data).ok_or_else(|| {
                    ImportError::new(Problem::BufferUnreadable { buffer: index, why: "not base64".to_owned() })
                })?;
                base64::engine::general_purpose::STANDARD
                    .decode(encoded)
                    .map_err(|e| ImportError::new(Problem::BufferUnreadable { buffer: index, why: e.to_string() }))?
            }
            None => read_buffer_file(index, uri, dir)?,
        },
    };
    if data.len() < buffer.length() {
        return Err(ImportError::new(Problem::BufferTooShort {
            buffer: index,
            needed: buffer.length() as u64,
            found: data.len() as u64,
        }));
    }
    Ok(data)
}

fn read_buffer_file(index: usize, uri: &str, dir: Option<&Path>) -> Result<Vec<u8>, ImportError> {
    let missing =
        |trouble| ImportError::new(Problem::BufferMissing { buffer: index, uri: Some(uri.to_owned()), trouble });
    let Some(dir) = dir else { return Err(missing(None)) };
    let name = percent_encoding::percent_decode_str(uri).decode_utf8_lossy();
    let path = dir.join(name.as_ref());
    let size = std::fs::metadata(&path).map_err(|e| missing(Some((&e).into())))?.len();
    if size > MAX_FILE_BYTES {
        return Err(ImportError::new(Problem::TooLarge {
            gigabytes: size as f64 / 1e9,
            limit_gb: MAX_FILE_BYTES >> 30,
        }));
    }
    std::fs::read(&path).map_err(|e| missing(Some((&e).into())))
}

struct Reader {
    buffers: Vec<Vec<u8>>,
    raw: RawMesh,
    placed: usize,
}

impl Reader {
    /// Places `node`'s mesh and its children's, `parent` being where its parent is placed.
    fn place(
        &mut self,
        node: &gltf::Node,
        parent: DMat4,
        depth: usize,
        materials: &mut Vec<Option<u32>>,
    ) -> Result<(), ImportError> {
        if depth > DEEPEST {
            return Err(ImportError::new(Problem::NestedTooDeep { limit: DEEPEST }));
        }
        let at = parent * DMat4::from_cols_array_2d(&node.transform().matrix().map(|c| c.map(f64::from)));
        if let Some(mesh) = node.mesh() {
            self.placed += 1;
            if self.placed > MOST_PLACED {
                return Err(ImportError::new(Problem::TooManyPlaced { limit: MOST_PLACED }));
            }
            let part = self.raw.parts.len() as u32;
            let name = mesh.name().or(node.name()).map_or_else(|| format!("mesh {}", mesh.index()), str::to_owned);
            self.raw.parts.push(name);
            for primitive in mesh.primitives() {
                self.primitive(&primitive, at, part, materials)?;
            }
        }
        for child in node.children() {
            self.place(&child, at, depth + 1, materials)?;
        }
        Ok(())
    }

    fn primitive(
        &mut self,
        primitive: &gltf::Primitive,
        at: DMat4,
        part: u32,
        materials: &mut [Option<u32>],
    ) -> Result<(), ImportError> {
        // Points and lines have no surface to print.
        if !matches!(primitive.mode(), Mode::Triangles | Mode::TriangleStrip | Mode::TriangleFan) {
            return Ok(());
        }
        let Some(positions) = primitive.get(&Semantic::Positions) else { return Ok(()) };
        let corners = self.accessor(&positions, AccessorUse::Positions)?;
        let count = corners.len() / 3;
        let base = self.raw.positions.len() as u32;
        self.raw.positions.extend(corners.chunks_exact(3).map(|p| at.transform_point3(DVec3::new(p[0], p[1], p[2]))));
        let indices: Vec<u32> = match primitive.indices() {
            Some(indices) => self.accessor(&indices, AccessorUse::Indices)?.into_iter().map(|i| i as u32).collect(),
            None => (0..count as u32).collect(),
        };
        if let Some(&bad) = indices.iter().find(|&&i| i as usize >= count) {
            return Err(ImportError::new(Problem::BadReference {
                element: Element::Triangle,
                number: None,
                target: Element::Vertex,
                index: i64::from(bad),
                count,
            }));
        }
        let material = primitive.material().index().map(|m| {
            *materials[m].get_or_insert_with(|| {
                let material = primitive.material();
                let [r, g, b, _] = material.pbr_metallic_roughness().base_color_factor();
                self.raw.materials.push(Material {
                    name: material.name().map_or_else(|| format!("material {m}"), str::to_owned),
                    color: [r, g, b],
                });
                self.raw.materials.len() as u32 - 1
            })
        });
        // A mirroring transform turns every triangle inside out: its corners go the other way.
        let mirrored = at.determinant() < 0.0;
        for [a, b, c] in triangles(primitive.mode(), &indices) {
            let [a, b, c] = [a, b, c].map(|i| base + i);
            self.raw.triangles.push(if mirrored { [a, c, b] } else { [a, b, c] });
            self.raw.triangle_part.push(part);
            self.raw.triangle_material.push(material);
        }
        Ok(())
    }

    /// An accessor's numbers, every component of every element in order, checked to lie inside
    /// its buffer view and to be of a type `purpose` allows.
    fn accessor(&self, accessor: &gltf::Accessor, purpose: AccessorUse) -> Result<Vec<f64>, ImportError> {
        let index = accessor.index();
        let wrong = || ImportError::new(Problem::AccessorType { accessor: index, purpose });
        let allowed = match purpose {
            AccessorUse::Positions => {
                accessor.dimensions() == Dimensions::Vec3 && accessor.data_type() == DataType::F32
            }
            AccessorUse::Indices => {
                accessor.dimensions() == Dimensions::Scalar
                    && matches!(accessor.data_type(), DataType::U8 | DataType::U16 | DataType::U32)
            }
        };
        if !allowed {
            return Err(wrong());
        }
        if accessor.sparse().is_some() {
            return Err(ImportError::new(Problem::SparseAccessor { accessor: index }));
        }
        let components = accessor.dimensions().multiplicity();
        let component = accessor.data_type().size();
        let element = components * component;
        let count = accessor.count();
        // An accessor without a view is all zeros, as the format says: no surface, so it is read
        // as a view of no bytes, out of range unless it is empty.
        let view_bytes = match accessor.view() {
            Some(view) => {
                let data = &self.buffers[view.buffer().index()];
                let end = view.offset().checked_add(view.length());
                end.and_then(|end| data.get(view.offset()..end)).ok_or_else(|| {
                    ImportError::new(Problem::AccessorOutOfRange {
                        accessor: index,
                        end: (view.offset() as u64).saturating_add(view.length() as u64),
                        length: data.len() as u64,
                    })
                })?
            }
            None => &[][..],
        };
        let stride = accessor.view().and_then(|v| v.stride()).unwrap_or(element);
        let end = match count {
            0 => 0,
            n => (n as u64 - 1)
                .saturating_mul(stride as u64)
                .saturating_add((accessor.offset() as u64).saturating_add(element as u64)),
        };
        if end > view_bytes.len() as u64 {
            return Err(ImportError::new(Problem::AccessorOutOfRange {
                accessor: index,
                end,
                length: view_bytes.len() as u64,
            }));
        }
        let mut numbers = Vec::with_capacity(count * components);
        for n in 0..count {
            let start = accessor.offset() + n * stride;
            for k in 0..components {
                let at = start + k * component;
                let b = &view_bytes[at..at + component];
                numbers.push(match accessor.data_type() {
                    DataType::U8 => f64::from(b[0]),
                    DataType::U16 => f64::from(u16::from_le_bytes([b[0], b[1]])),
                    DataType::U32 => f64::from(u32::from_le_bytes([b[0], b[1], b[2], b[3]])),
                    DataType::F32 => f64::from(f32::from_le_bytes([b[0], b[1], b[2], b[3]])),
                    DataType::I8 | DataType::I16 => return Err(wrong()),
                });
            }
        }
        Ok(numbers)
    }
}

/// The triangles a primitive's corners make in its mode.
fn triangles(mode: Mode, indices: &[u32]) -> Vec<[u32; 3]> {
    match mode {
        Mode::TriangleStrip => indices
            .windows(3)
            .enumerate()
            .map(|(n, w)| if n % 2 == 0 { [w[0], w[1], w[2]] } else { [w[1], w[0], w[2]] })
            .collect(),
        Mode::TriangleFan => {
            indices.get(1..).unwrap_or_default().windows(2).map(|w| [indices[0], w[0], w[1]]).collect()
        }
        _ => indices.chunks_exact(3).map(|c| [c[0], c[1], c[2]]).collect(),
    }
}
