//! PLY, ASCII and binary, through ply-rs-bw.

use super::{Element, Format, ImportError, Problem};
use crate::mesh::model::RawMesh;
use glam::DVec3;
use ply_rs_bw::parser::Parser;
use ply_rs_bw::ply::{DefaultElement, Property};

pub(super) fn read(bytes: &[u8]) -> Result<RawMesh, ImportError> {
    let parser = Parser::<DefaultElement>::new();
    let ply = parser.read_ply(&mut std::io::Cursor::new(bytes)).map_err(|e| unreadable(e.to_string()))?;
    let vertices = ply.payload.get("vertex").ok_or_else(|| unreadable("it has no vertex element".to_owned()))?;
    let mut raw = RawMesh::default();
    for (i, v) in vertices.iter().enumerate() {
        let coordinate = |name: &'static str| {
            v.get(name)
                .and_then(scalar)
                .ok_or_else(|| ImportError::new(Problem::Missing { element: Element::Vertex, number: i, what: name }))
        };
        raw.positions.push(DVec3::new(coordinate("x")?, coordinate("y")?, coordinate("z")?));
    }
    let count = raw.positions.len();
    for (f, face) in ply.payload.get("face").into_iter().flatten().enumerate() {
        let list =
            face.get("vertex_indices").or_else(|| face.get("vertex_index")).and_then(indices).ok_or_else(|| {
                ImportError::new(Problem::Missing { element: Element::Face, number: f, what: "vertex_indices" })
            })?;
        if let Some(&bad) = list.iter().find(|&&i| i < 0 || i as usize >= count) {
            let (element, number, target) = (Element::Face, Some(f), Element::Vertex);
            return Err(ImportError::new(Problem::BadReference { element, number, target, index: bad, count }));
        }
        let list: Vec<u32> = list.iter().map(|&i| i as u32).collect();
        for k in 1..list.len().saturating_sub(1) {
            raw.triangles.push([list[0], list[k], list[k + 1]]);
        }
    }
    Ok(raw)
}

fn unreadable(detail: String) -> ImportError {
    ImportError::new(Problem::Unreadable { format: Format::Ply, detail })
}

fn scalar(p: &Property) -> Option<f64> {
    Some(match *p {
        Property::Char(x) => x.into(),
        Property::UChar(x) => x.into(),
        Property::Short(x) => x.into(),
        Property::UShort(x) => x.into(),
        Property::Int(x) => x.into(),
        Property::UInt(x) => x.into(),
        Property::Float(x) => x.into(),
        Property::Double(x) => x,
        _ => return None,
    })
}

fn indices(p: &Property) -> Option<Vec<i64>> {
    Some(match p {
        Property::ListChar(v) => v.iter().map(|&x| x.into()).collect(),
        Property::ListUChar(v) => v.iter().map(|&x| x.into()).collect(),
        Property::ListShort(v) => v.iter().map(|&x| x.into()).collect(),
        Property::ListUShort(v) => v.iter().map(|&x| x.into()).collect(),
        Property::ListInt(v) => v.iter().map(|&x| x.into()).collect(),
        Property::ListUInt(v) => v.iter().map(|&x| x.into()).collect(),
        _ => return None,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ascii_ply_with_a_quad() {
        let text = "ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\nproperty float y\nproperty float z\n\
                    element face 1\nproperty list uchar int vertex_indices\nend_header\n\
                    0 0 0\n1 0 0\n1 1 0\n0 1 0\n4 0 1 2 3\n";
        let raw = read(text.as_bytes()).unwrap();
        assert_eq!(raw.triangles, vec![[0, 1, 2], [0, 2, 3]]);
    }

    #[test]
    fn bad_ply_is_an_error() {
        assert!(read(b"ply\nformat ascii 1.0\nelement vertex 1\nend_header\n").is_err());
        assert!(read(b"\x01\x02garbage").is_err());
    }
}
