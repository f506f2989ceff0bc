//! 3MF (core specification) through the threemf crate: every mesh object placed by the build
//! items, through components, with their transforms.

use super::ImportError;
use crate::mesh::model::{RawMesh, Unit};
use glam::{DAffine3, DMat3, DVec3};
use threemf::model::{Model as ThreeMfModel, Object};

pub(super) fn read(bytes: &[u8]) -> Result<RawMesh, ImportError> {
    let models = threemf::read(std::io::Cursor::new(bytes))
        .map_err(|e| ImportError::new(format!("not a readable 3MF file: {e}")))?;
    let mut raw = RawMesh::default();
    for model in &models {
        raw.unit = unit(&model.unit);
        for item in &model.build.item {
            place(model, item.objectid, transform(item.transform), &mut raw, 0)?;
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

fn place(model: &ThreeMfModel, id: usize, at: DAffine3, raw: &mut RawMesh, depth: usize) -> Result<(), ImportError> {
    if depth > 16 {
        return Err(ImportError::new("3MF components nest too deep (a cycle?)"));
    }
    let object: &Object = model
        .resources
        .object
        .iter()
        .find(|o| o.id == id)
        .ok_or_else(|| ImportError::new(format!("3MF build refers to object {id}, which is not there")))?;
    if let Some(mesh) = &object.mesh {
        let count = mesh.vertices.vertex.len();
        let part = raw.parts.len() as u32;
        raw.parts.push(object.name.clone().unwrap_or_else(|| format!("object {id}")));
        let base = raw.positions.len() as u32;
        raw.positions.extend(mesh.vertices.vertex.iter().map(|v| at.transform_point3(DVec3::new(v.x, v.y, v.z))));
        for t in &mesh.triangles.triangle {
            if let Some(&bad) = [t.v1, t.v2, t.v3].iter().find(|&&v| v >= count) {
                return Err(ImportError::new(format!("3MF object {id} has a triangle on vertex {bad} of {count}")));
            }
            raw.triangles.push([t.v1, t.v2, t.v3].map(|v| base + v as u32));
            raw.triangle_part.push(part);
            raw.triangle_material.push(None);
        }
    }
    for component in object.components.iter().flat_map(|c| &c.component) {
        place(model, component.objectid, at * transform(component.transform), raw, depth + 1)?;
    }
    Ok(())
}
