//! STL, ASCII and binary. Line ends may be LF, CRLF or CR. A binary file's triangle count is
//! checked against the file's size before anything is allocated.

use super::{Element, Format, ImportError, Problem};
use crate::mesh::model::RawMesh;
use glam::DVec3;

const HEADER: usize = 80;
const RECORD: u64 = 50;

pub(super) fn read(bytes: &[u8]) -> Result<RawMesh, ImportError> {
    let claimed = (bytes.len() >= HEADER + 4).then(|| u32::from_le_bytes([bytes[80], bytes[81], bytes[82], bytes[83]]));
    let binary_size = claimed.map(|n| (HEADER as u64 + 4) + RECORD * u64::from(n));
    // A binary file can start with "solid" too: its exact size decides.
    if binary_size == Some(bytes.len() as u64) {
        return Ok(read_binary(bytes, claimed.unwrap_or(0) as usize));
    }
    if looks_ascii(bytes) {
        return read_ascii(bytes);
    }
    match (claimed, binary_size) {
        (Some(triangles), Some(needed)) if needed > bytes.len() as u64 => {
            Err(ImportError::new(Problem::Truncated { triangles, needed, bytes: bytes.len() }))
        }
        // Trailing bytes after the last record: some exporters pad. The header's count is what
        // the file means.
        (Some(n), Some(_)) => Ok(read_binary(bytes, n as usize)),
        _ => Err(ImportError::new(Problem::TooShort { bytes: bytes.len() })),
    }
}

fn looks_ascii(bytes: &[u8]) -> bool {
    let start = bytes.iter().position(|b| !b.is_ascii_whitespace()).unwrap_or(bytes.len());
    bytes[start..].len() >= 5
        && bytes[start..start + 5].eq_ignore_ascii_case(b"solid")
        && bytes.iter().take(4096).all(|b| b.is_ascii() && *b != 0)
}

fn read_binary(bytes: &[u8], count: usize) -> RawMesh {
    let mut raw = RawMesh::default();
    raw.positions.reserve(count * 3);
    raw.triangles.reserve(count);
    for record in bytes[HEADER + 4..].chunks_exact(RECORD as usize).take(count) {
        let float = |k: usize| f32::from_le_bytes([record[k], record[k + 1], record[k + 2], record[k + 3]]) as f64;
        let base = raw.positions.len() as u32;
        for corner in 0..3 {
            let at = 12 + corner * 12;
            raw.positions.push(DVec3::new(float(at), float(at + 4), float(at + 8)));
        }
        raw.triangles.push([base, base + 1, base + 2]);
    }
    raw
}

/// Whitespace-separated words with their 1-based line; CR alone, LF and CRLF all end a line.
fn words(text: &str) -> impl Iterator<Item = (usize, &str)> {
    let mut line = 1;
    let mut rest = text;
    std::iter::from_fn(move || {
        loop {
            let c = rest.chars().next()?;
            if c.is_whitespace() {
                if c == '\n' || (c == '\r' && !rest[1..].starts_with('\n')) {
                    line += 1;
                }
                rest = &rest[c.len_utf8()..];
                continue;
            }
            let end = rest.find(char::is_whitespace).unwrap_or(rest.len());
            let (word, tail) = rest.split_at(end);
            rest = tail;
            return Some((line, word));
        }
    })
}

fn read_ascii(bytes: &[u8]) -> Result<RawMesh, ImportError> {
    let text = std::str::from_utf8(bytes).map_err(|_| ImportError::new(Problem::NotText(Format::Stl)))?;
    let mut raw = RawMesh::default();
    let mut words = words(text).peekable();
    let mut facet: Vec<DVec3> = Vec::new();
    let mut facet_line = 1;
    while let Some((line, word)) = words.next() {
        // Keywords are case-insensitive: some exporters write SOLID, FACET, VERTEX.
        match word.to_ascii_lowercase().as_str() {
            "solid" | "endsolid" => {
                // The name runs to the end of its line.
                while words.peek().is_some_and(|(l, _)| *l == line) {
                    words.next();
                }
            }
            "facet" => {
                facet.clear();
                facet_line = line;
            }
            "vertex" => {
                let mut p = [0.0; 3];
                for (found, slot) in p.iter_mut().enumerate() {
                    let element = Element::Vertex;
                    let (l, w) = words.next().ok_or_else(|| {
                        ImportError::at_line(line, Problem::WrongNumberCount { element, needed: 3, found })
                    })?;
                    let text = w.to_string();
                    let value: f64 = w
                        .parse()
                        .map_err(|_| ImportError::at_line(l, Problem::NotANumber { element, text: text.clone() }))?;
                    if !value.is_finite() {
                        return Err(ImportError::at_line(l, Problem::NotFinite { element, text }));
                    }
                    *slot = value;
                }
                facet.push(DVec3::from_array(p));
            }
            "endfacet" => {
                if facet.len() < 3 {
                    let problem = Problem::TooFewCorners { element: Element::Facet, found: facet.len() };
                    return Err(ImportError::at_line(facet_line, problem));
                }
                let base = raw.positions.len() as u32;
                raw.positions.append(&mut facet);
                let n = raw.positions.len() as u32 - base;
                raw.triangles.extend((1..n - 1).map(|k| [base, base + k, base + k + 1]));
            }
            // Normals are recomputed from the winding (some files write +inf or words there).
            "normal" => {
                for _ in 0..3 {
                    words.next_if(|(l, _)| *l == line);
                }
            }
            // Everything else carries nothing: PrusaSlicer, too, reads files with words after
            // `endloop` and `endfacet`.
            _ => {}
        }
    }
    Ok(raw)
}

#[cfg(test)]
mod tests {
    use super::*;

    const ASCII: &str = "solid t\nfacet normal 0 0 1\n outer loop\n  vertex 0 0 0\n  vertex 1 0 0\n  vertex 0 1 0\n endloop\nendfacet\nendsolid t\n";

    #[test]
    fn ascii_with_any_line_end() {
        for text in [ASCII.to_owned(), ASCII.replace('\n', "\r\n"), ASCII.replace('\n', "\r")] {
            let raw = read(text.as_bytes()).unwrap();
            assert_eq!(raw.triangles.len(), 1);
            assert_eq!(raw.positions[1], DVec3::X);
        }
    }

    #[test]
    fn ascii_keywords_in_any_case_and_odd_normals() {
        let text = ASCII.to_uppercase().replace("NORMAL 0 0 1", "NORMAL +inf -inf weirdvalue");
        assert_eq!(read(text.as_bytes()).unwrap().triangles.len(), 1);
    }

    #[test]
    fn ascii_errors_name_the_line_whatever_the_line_end() {
        let bad = ASCII.replace("vertex 1 0 0", "vertex 1 zero 0");
        for text in [bad.clone(), bad.replace('\n', "\r")] {
            let err = read(text.as_bytes()).unwrap_err();
            assert_eq!(err.line, Some(5), "{err}");
        }
    }

    fn binary(triangles: u32, records: usize) -> Vec<u8> {
        let mut bytes = vec![0u8; 80];
        bytes.extend(triangles.to_le_bytes());
        for _ in 0..records {
            let mut record = [0u8; 50];
            record[24..28].copy_from_slice(&1.0f32.to_le_bytes()); // second corner x = 1
            record[40..44].copy_from_slice(&1.0f32.to_le_bytes()); // third corner y = 1
            bytes.extend(record);
        }
        bytes
    }

    #[test]
    fn binary_reads_records() {
        let raw = read(&binary(2, 2)).unwrap();
        assert_eq!(raw.triangles.len(), 2);
        assert_eq!(raw.positions[1], DVec3::X);
        assert_eq!(raw.positions[2], DVec3::Y);
    }

    #[test]
    fn binary_starting_with_solid_is_binary() {
        let mut bytes = binary(1, 1);
        bytes[..5].copy_from_slice(b"solid");
        assert_eq!(read(&bytes).unwrap().triangles.len(), 1);
    }

    #[test]
    fn truncated_and_lying_headers_are_refused_before_allocating() {
        let err = read(&binary(3, 2)).unwrap_err();
        assert!(err.problem.to_string().contains("truncated"), "{err}");
        let err = read(&binary(u32::MAX, 1)).unwrap_err();
        assert!(err.problem.to_string().contains("4294967295 triangles"), "{err}");
        let err = read(b"tiny").unwrap_err();
        assert!(err.problem.to_string().contains("too short"), "{err}");
    }
}
