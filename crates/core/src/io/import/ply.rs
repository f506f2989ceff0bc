//! PLY, ASCII and binary, through ply-rs-bw.

use super::{Element, Format, ImportError, Problem};
use crate::mesh::model::RawMesh;
use glam::DVec3;
use ply_rs_bw::parser::{Parser, Reader};
use ply_rs_bw::ply::{DefaultElement, Encoding, Header, Property, PropertyType, ScalarType};

pub(super) fn read(bytes: &[u8]) -> Result<RawMesh, ImportError> {
    let parser = Parser::<DefaultElement>::new();
    let mut reader = Reader::new(std::io::Cursor::new(bytes));
    let header = parser.read_header(&mut reader).map_err(|e| unreadable(e.to_string()))?;
    check_counts(&header, bytes.len())?;
    let payload = parser.read_payload(&mut reader, &header).map_err(|e| unreadable(e.to_string()))?;
    let vertices = payload.get("vertex").ok_or_else(|| unreadable("it has no vertex element".to_owned()))?;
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
    for (f, face) in payload.get("face").into_iter().flatten().enumerate() {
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

/// Refuses a header promising more elements than the file can hold: the parser reads elements
/// until their count, and a binary element without properties takes no bytes, so a count in the
/// billions would fill the memory before the file ran out.
fn check_counts(header: &Header, file_bytes: usize) -> Result<(), ImportError> {
    for element in header.elements.values() {
        let least_bytes: usize = element
            .properties
            .values()
            .map(|property| match (&header.encoding, &property.data_type) {
                // A number and the space or line end after it.
                (Encoding::Ascii, _) => 2,
                (_, PropertyType::Scalar(scalar)) => scalar_bytes(scalar),
                // An empty list is its length alone.
                (_, PropertyType::List(length, _)) => scalar_bytes(length),
            })
            .sum();
        if element.count.saturating_mul(least_bytes.max(1)) > file_bytes {
            return Err(unreadable(format!(
                "its header promises {} '{}' elements, more than its {file_bytes} bytes can hold",
                element.count, element.name
            )));
        }
    }
    Ok(())
}

fn scalar_bytes(scalar: &ScalarType) -> usize {
    match scalar {
        ScalarType::Char | ScalarType::UChar => 1,
        ScalarType::Short | ScalarType::UShort => 2,
        ScalarType::Int | ScalarType::UInt | ScalarType::Float => 4,
        ScalarType::Double => 8,
    }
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

    #[test]
    fn a_count_beyond_the_file_is_refused_before_reading() {
        let empty_elements = b"ply\nformat binary_little_endian 1.0\nelement nothing 6666666666\nend_header\n";
        let error = read(empty_elements).unwrap_err().to_string();
        assert!(error.contains("promises 6666666666 'nothing' elements"), "{error}");
        let faces = "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n\
                     element face 1000\nproperty list uchar int vertex_indices\nend_header\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n";
        assert!(read(faces.as_bytes()).unwrap_err().to_string().contains("1000 'face' elements"));
    }
}
