//! 3MF (core specification) through the threemf crate: every mesh object placed by the build
//! items, through components, with their transforms.

use super::{Element, Format, ImportError, Problem};
use crate::mesh::model::{RawMesh, Unit};
use glam::{DAffine3, DMat3, DVec3};
use threemf::model::{Model as ThreeMfModel, Object};

/// Components nest at most this deep...
const DEEPEST: usize = 16;
/// ...and place at most this many objects in all: a few components each, nested, would otherwise
/// place billions (ten of ten of ... sixteen deep).
const MOST_PLACED: usize = 100_000;

pub(super) fn read(bytes: &[u8]) -> Result<RawMesh, ImportError> {
    let models = threemf::read(std::io::Cursor::new(bytes))
        .map_err(|e| ImportError::new(Problem::Unreadable { format: Format::ThreeMf, detail: e.to_string() }))?;
    let mut raw = RawMesh::default();
    let mut placed = 0;
    for model in &models {
        raw.unit = unit(&model.unit);
        for item in &model.build.item {
            place(model, item.objectid, transform(item.transform), &mut raw, (0, &mut placed))?;
        }
    }
    Ok(raw)
}

fn unit(unit: &threemf::model::Unit) -> Unit {
    use threemf::model::Unit as U;
    match unit {
        U::Micron => Unit::Micron,
        U::Millimeter => Unit::Millimetre,
        U::Centimeter => Unit::Centimetre,
        U::Inch => Unit::Inch,
        U::Foot => Unit::Foot,
        U::Meter => Unit::Metre,
    }
}

/// 3MF writes a 3x4 matrix as m00 m01 m02 m10 m11 m12 m20 m21 m22 m30 m31 m32, applied to row vectors.
fn transform(m: Option<[f64; 12]>) -> DAffine3 {
    m.map_or(DAffine3::IDENTITY, |m| {
        DAffine3::from_mat3_translation(
            DMat3::from_cols(DVec3::new(m[0], m[1], m[2]), DVec3::new(m[3], m[4], m[5]), DVec3::new(m[6], m[7], m[8])),
            DVec3::new(m[9], m[10], m[11]),
        )
    })
}

/// Places object `id` and its components; `depth` is how deep it is nested, `placed` how many
/// objects are placed so far.
fn place(
    model: &ThreeMfModel,
    id: usize,
    at: DAffine3,
    raw: &mut RawMesh,
    (depth, placed): (usize, &mut usize),
) -> Result<(), ImportError> {
    if depth > DEEPEST {
        return Err(ImportError::new(Problem::NestedTooDeep { limit: DEEPEST }));
    }
    *placed += 1;
    if *placed > MOST_PLACED {
        return Err(ImportError::new(Problem::TooManyPlaced { limit: MOST_PLACED }));
    }
    let object: &Object = model
        .resources
        .object
        .iter()
        .find(|o| o.id == id)
        .ok_or_else(|| ImportError::new(Problem::MissingObject { id }))?;
    if let Some(mesh) = &object.mesh {
        let count = mesh.vertices.vertex.len();
        let part = raw.parts.len() as u32;
        raw.parts.push(object.name.clone().unwrap_or_else(|| format!("object {id}")));
        let base = raw.positions.len() as u32;
        raw.positions.extend(mesh.vertices.vertex.iter().map(|v| at.transform_point3(DVec3::new(v.x, v.y, v.z))));
        for t in &mesh.triangles.triangle {
            if let Some(&bad) = [t.v1, t.v2, t.v3].iter().find(|&&v| v >= count) {
                let (element, number, target, index) = (Element::Object, Some(id), Element::Vertex, bad as i64);
                return Err(ImportError::new(Problem::BadReference { element, number, target, index, count }));
            }
            raw.triangles.push([t.v1, t.v2, t.v3].map(|v| base + v as u32));
            raw.triangle_part.push(part);
            raw.triangle_material.push(None);
        }
    }
    for component in object.components.iter().flat_map(|c| &c.component) {
        place(model, component.objectid, at * transform(component.transform), raw, (depth + 1, &mut *placed))?;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use threemf::model::{Component, Components, Item, Mesh, Triangle, Triangles, Vertex, Vertices};

    /// A 3MF of one triangle, placed through `levels` objects of ten components each.
    fn nested(levels: usize) -> Vec<u8> {
        let vertex = |x, y| Vertex { x, y, z: 0.0 };
        let mesh = Mesh {
            vertices: Vertices { vertex: vec![vertex(0.0, 0.0), vertex(1.0, 0.0), vertex(0.0, 1.0)] },
            triangles: Triangles { triangle: vec![Triangle { v1: 0, v2: 1, v3: 2 }] },
        };
        let mut model = ThreeMfModel::default();
        model.resources.object.push(Object { id: 1, mesh: Some(mesh), ..Default::default() });
        for id in 2..=levels + 1 {
            let component = (0..10).map(|_| Component { objectid: id - 1, transform: None }).collect();
            model.resources.object.push(Object {
                id,
                components: Some(Components { component }),
                ..Default::default()
            });
        }
        model.build.item.push(Item { objectid: levels + 1, transform: None, partnumber: None });
        let mut bytes = std::io::Cursor::new(Vec::new());
        threemf::write(&mut bytes, model).unwrap();
        bytes.into_inner()
    }

    #[test]
    fn components_that_place_too_many_objects_are_an_error() {
        assert_eq!(read(&nested(2)).unwrap().triangles.len(), 100);
        let message = read(&nested(9)).unwrap_err().to_string();
        assert!(message.contains("more than 100000 objects"), "{message}");
    }
}
