//! OBJ through tobj, after a validation pass that names the first malformed line, and with comma
//! decimals (old Blocks exports from Dutch machines) turned into points first.

use super::{Element, Format, ImportError, Problem, Warning};
use crate::mesh::model::{Material, RawMesh};
use glam::DVec3;
use std::cell::RefCell;
use std::collections::HashMap;
use std::path::Path;

/// The colour of a triangle without a material, or with a broken one.
const GREY: [f32; 3] = [0.8; 3];

/// No material file is near this size; a larger one is not read.
const MAX_MATERIAL_FILE_BYTES: u64 = 16 << 20;

/// Keywords whose arguments are numbers, in OBJ and MTL files: where comma decimals appear.
const NUMERIC_KEYWORDS: &[&str] = &["v", "vt", "vn", "vp", "Ka", "Kd", "Ks", "Ke", "Ns", "Ni", "d", "Tr", "Tf"];

pub(super) fn read(bytes: &[u8], dir: Option<&Path>, warnings: &mut Vec<Warning>) -> Result<RawMesh, ImportError> {
    if let Some(line) = line_with_nul(bytes) {
        return Err(ImportError::at_line(line, Problem::NotText(Format::Obj)));
    }
    let text = prepare_lines(&String::from_utf8_lossy(bytes));
    let text = if has_comma_decimals(&text) {
        warnings.push(Warning::CommaDecimals);
        commas_to_points(&text)
    } else {
        text
    };
    validate(&text)?;

    let mtl_warnings = RefCell::new(Vec::new());
    let load_mtl = |name: &Path| {
        let file = name.display().to_string();
        let warn = |warning: Warning| {
            mtl_warnings.borrow_mut().push(warning);
            tobj::LoadError::OpenFileFailed
        };
        let Some(dir) = dir else { return Err(warn(Warning::MaterialsNotLookedFor { file })) };
        let bytes = read_material_file(&dir.join(name), &file).map_err(warn)?;
        let text = String::from_utf8_lossy(&bytes);
        let text = if has_comma_decimals(&text) { commas_to_points(&text) } else { text.into_owned() };
        let text = prepare_colours(&text)
            .map_err(|error| warn(Warning::MaterialsBadLine { file: file.clone(), error: Box::new(error) }))?;
        tobj::load_mtl_buf(&mut text.as_bytes())
            .map_err(|e| warn(Warning::MaterialsBroken { file: file.clone(), detail: e.to_string() }))
    };
    let options = tobj::LoadOptions {
        triangulate: true,
        ignore_points: true,
        ignore_lines: true,
        ..tobj::LoadOptions::default()
    };
    let (models, materials) = tobj::load_obj_buf(&mut text.as_bytes(), &options, load_mtl)
        .map_err(|e| ImportError::new(Problem::Unreadable { format: Format::Obj, detail: e.to_string() }))?;
    warnings.extend(mtl_warnings.into_inner());
    let materials: Vec<Material> = materials
        .unwrap_or_default()
        .into_iter()
        .map(|m| Material { color: m.diffuse.map_or(GREY, |c| c.map(colour_channel)), name: m.name })
        .collect();

    let mut raw = RawMesh { materials, ..RawMesh::default() };
    let mut part_index: HashMap<String, u32> = HashMap::new();
    for model in models {
        let name = if model.name.is_empty() { "model".to_owned() } else { model.name };
        let part = *part_index.entry(name.clone()).or_insert_with(|| {
            raw.parts.push(name);
            raw.parts.len() as u32 - 1
        });
        let base = raw.positions.len() as u32;
        let mesh = model.mesh;
        raw.positions.extend(mesh.positions.chunks_exact(3).map(|p| DVec3::new(p[0], p[1], p[2])));
        let material = mesh.material_id.map(|m| m as u32).filter(|&m| (m as usize) < raw.materials.len());
        for tri in mesh.indices.chunks_exact(3) {
            raw.triangles.push([base + tri[0], base + tri[1], base + tri[2]]);
            raw.triangle_material.push(material);
            raw.triangle_part.push(part);
        }
    }
    Ok(raw)
}

/// Joins lines that end in a backslash with the next, as the OBJ format allows, and blanks a
/// `usemtl` with no name (tobj refuses it), keeping every line at its number.
fn prepare_lines(text: &str) -> String {
    let mut out = String::with_capacity(text.len());
    let mut pending_breaks = 0;
    for line in text.lines() {
        match line.strip_suffix('\\') {
            Some(head) => {
                out.push_str(head);
                out.push(' ');
                pending_breaks += 1;
            }
            None => {
                if line.split_whitespace().ne(["usemtl"]) {
                    out.push_str(line);
                }
                out.push('\n');
                out.extend(std::iter::repeat_n('\n', pending_breaks));
                pending_breaks = 0;
            }
        }
    }
    out
}

/// An MTL file's bytes, if it is a file of a plausible size (`mtllib` may name anything, a
/// device that never ends (`/dev/zero`) or a folder), or why they are not read; `file` is its
/// name as the OBJ gives it.
fn read_material_file(path: &Path, file: &str) -> Result<Vec<u8>, Warning> {
    let unread = |e: std::io::Error| Warning::MaterialsUnread { file: file.to_owned(), trouble: (&e).into() };
    let metadata = std::fs::metadata(path).map_err(unread)?;
    if !metadata.is_file() {
        return Err(Warning::MaterialsNotAFile { file: file.to_owned() });
    }
    if metadata.len() > MAX_MATERIAL_FILE_BYTES {
        return Err(Warning::MaterialsTooLarge { file: file.to_owned(), bytes: metadata.len() });
    }
    std::fs::read(path).map_err(unread)
}

/// Colour lines (`Kd`, `Ka`, `Ks`, `Ke`) with the three numbers tobj needs (it panics on fewer):
/// one number is a grey, as the MTL format says; two or none are an error naming the line.
fn prepare_colours(text: &str) -> Result<String, ImportError> {
    let mut out = String::with_capacity(text.len());
    for (number, line) in text.lines().enumerate() {
        let mut words = line.split_whitespace();
        match (words.next(), words.collect::<Vec<_>>().as_slice()) {
            (Some(key @ ("Ka" | "Kd" | "Ks" | "Ke")), [grey]) => out.push_str(&format!("{key} {grey} {grey} {grey}")),
            (Some("Ka" | "Kd" | "Ks" | "Ke"), args) if args.len() < 3 => {
                let problem = Problem::WrongNumberCount { element: Element::Colour, needed: 3, found: args.len() };
                return Err(ImportError::at_line(number + 1, problem));
            }
            _ => out.push_str(line),
        }
        out.push('\n');
    }
    Ok(out)
}

/// A colour channel the renderer can show: 0..1, a grey channel for one that is not a number.
fn colour_channel(x: f64) -> f32 {
    if x.is_finite() { x.clamp(0.0, 1.0) as f32 } else { GREY[0] }
}

fn line_with_nul(bytes: &[u8]) -> Option<usize> {
    let at = bytes.iter().position(|&b| b == 0)?;
    Some(1 + bytes[..at].iter().filter(|&&b| b == b'\n').count())
}

fn numeric_line(line: &str) -> bool {
    line.split_whitespace().next().is_some_and(|k| NUMERIC_KEYWORDS.contains(&k))
}

/// True when numbers are written with decimal commas (`v 0,5 1,25 0`) and never with points.
fn has_comma_decimals(text: &str) -> bool {
    let mut commas = false;
    for line in text.lines().filter(|l| numeric_line(l)) {
        let args = line.split_whitespace().skip(1);
        for arg in args {
            if arg.contains('.') {
                return false;
            }
            commas |= arg.contains(',');
        }
    }
    commas
}

fn commas_to_points(text: &str) -> String {
    let mut out = String::with_capacity(text.len());
    for line in text.lines() {
        if numeric_line(line) {
            out.push_str(&line.replace(',', "."));
        } else {
            out.push_str(line);
        }
        out.push('\n');
    }
    out
}

/// Checks every `v`, `vt`, `vn` and `f` line, so a bad file is reported by line, which tobj cannot.
fn validate(text: &str) -> Result<(), ImportError> {
    let mut totals = [0usize; 3]; // v, vt, vn in the whole file: positive indices may point ahead
    for line in text.lines() {
        match line.split_whitespace().next() {
            Some("v") => totals[0] += 1,
            Some("vt") => totals[1] += 1,
            Some("vn") => totals[2] += 1,
            _ => {}
        }
    }
    let mut seen = [0usize; 3];
    let mut args: Vec<&str> = Vec::new();
    for (number, line) in text.lines().enumerate() {
        let number = number + 1;
        let mut words = line.split_whitespace();
        let Some(keyword) = words.next() else { continue };
        args.clear();
        args.extend(words);
        match keyword {
            "v" => {
                check_numbers(number, Element::Vertex, &args, 3, 6)?;
                seen[0] += 1;
            }
            "vt" => {
                check_numbers(number, Element::TextureCoordinate, &args, 2, 3)?;
                seen[1] += 1;
            }
            "vn" => {
                check_numbers(number, Element::Normal, &args, 3, 3)?;
                seen[2] += 1;
            }
            "f" => check_face(number, &args, seen, totals)?,
            _ => {}
        }
    }
    Ok(())
}

fn check_numbers(line: usize, element: Element, args: &[&str], min: usize, max: usize) -> Result<(), ImportError> {
    if args.len() < min || args.len() > max {
        let problem = Problem::WrongNumberCount { element, needed: min, found: args.len() };
        return Err(ImportError::at_line(line, problem));
    }
    for arg in args {
        let text = || arg.to_string();
        let value: f64 =
            arg.parse().map_err(|_| ImportError::at_line(line, Problem::NotANumber { element, text: text() }))?;
        if !value.is_finite() {
            return Err(ImportError::at_line(line, Problem::NotFinite { element, text: text() }));
        }
    }
    Ok(())
}

fn check_face(line: usize, args: &[&str], seen: [usize; 3], totals: [usize; 3]) -> Result<(), ImportError> {
    if args.len() < 3 {
        return Err(ImportError::at_line(line, Problem::TooFewCorners { element: Element::Face, found: args.len() }));
    }
    const TARGET: [Element; 3] = [Element::Vertex, Element::TextureCoordinate, Element::Normal];
    for arg in args {
        for (slot, reference) in arg.split('/').enumerate().take(3) {
            if reference.is_empty() && slot > 0 {
                continue;
            }
            let index: i64 = reference
                .parse()
                .map_err(|_| ImportError::at_line(line, Problem::NotAnIndex { text: arg.to_string() }))?;
            let ok = match index {
                0 => false,
                i if i < 0 => i.unsigned_abs() as usize <= seen[slot],
                i => i as usize <= totals[slot],
            };
            if !ok {
                let count = if index < 0 { seen[slot] } else { totals[slot] };
                let (element, target) = (Element::Face, TARGET[slot]);
                let problem = Problem::BadReference { element, number: None, target, index, count };
                return Err(ImportError::at_line(line, problem));
            }
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn read_str(text: &str) -> Result<RawMesh, ImportError> {
        read(text.as_bytes(), None, &mut Vec::new())
    }

    const QUAD: &str = "o quad\nv 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nf 1 2 3 4\n";

    #[test]
    fn polygons_are_triangulated_and_parts_kept() {
        let text = format!("{QUAD}g second\nv 0 0 1\nv 1 0 1\nv 0 1 1\nf -3 -2 -1\n");
        let raw = read_str(&text).unwrap();
        assert_eq!(raw.triangles.len(), 3);
        assert_eq!(raw.parts, vec!["quad", "second"]);
        assert_eq!(raw.triangle_part, vec![0, 0, 1]);
    }

    #[test]
    fn continued_lines_are_joined_and_keep_numbers() {
        let raw = read_str("usemtl \nv 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nf 1 2 \\\n 3 4\nf 1 2 3\n").unwrap();
        assert_eq!(raw.triangles.len(), 3);
        let err = read_str("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 \\\n 2 3\nv 1 x 0\n").unwrap_err();
        assert_eq!(err.line, Some(6));
    }

    #[test]
    fn comma_decimals_are_read() {
        let raw = read_str("v 0,5 0 0\nv 1,25 0 0\nv 0 -0,75 0\nf 1 2 3\n").unwrap();
        assert_eq!(raw.positions[1].x, 1.25);
        assert_eq!(raw.positions[2].y, -0.75);
    }

    #[test]
    fn malformed_lines_are_named() {
        let err = read_str("v 0 0 0\nv 1 0\nv 0 1 0\nf 1 2 3\n").unwrap_err();
        assert_eq!(err.line, Some(2));
        let err = read_str("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 4\n").unwrap_err();
        assert_eq!(err.line, Some(4));
        assert!(err.problem.to_string().contains("has 3"), "{err}");
        let err = read_str("v 0 0 0\nv 1 nan 0\nv 0 1 0\nf 1 2 3\n").unwrap_err();
        assert_eq!(err.line, Some(2));
        assert!(err.problem.to_string().contains("finite"), "{err}");
        let err = read_str("v 0 0 0\nv inf 0 0\nv 0 1 0\nf 1 2 3\n").unwrap_err();
        assert!(err.problem.to_string().contains("finite"), "{err}");
        let err = read_str("v 0 0 0\nf 1 x 3\n").unwrap_err();
        assert_eq!(err.line, Some(2));
        let err = read(b"v 0 0 0\n\0\x01\x02", None, &mut Vec::new()).unwrap_err();
        assert_eq!(err.line, Some(2));
    }

    #[test]
    fn missing_mtl_is_a_warning() {
        let dir = tempfile::tempdir().unwrap();
        let mut warnings = Vec::new();
        let text = format!("mtllib nowhere.mtl\nusemtl red\n{QUAD}");
        let raw = read(text.as_bytes(), Some(dir.path()), &mut warnings).unwrap();
        assert_eq!(raw.triangles.len(), 2);
        assert!(warnings.iter().any(|w| w.to_string().contains("nowhere.mtl")), "{warnings:?}");
    }

    #[test]
    fn broken_or_endless_mtl_files_are_warnings() {
        let dir = tempfile::tempdir().unwrap();
        std::fs::write(dir.path().join("short.mtl"), "newmtl red\nKd 0.9 0.1\n").unwrap();
        std::fs::write(dir.path().join("grey.mtl"), "newmtl grey\nKd 0.5\nnewmtl odd\nKd nan 2 -1\n").unwrap();
        let read_with = |mtl: &str| {
            let mut warnings = Vec::new();
            let raw = read(format!("mtllib {mtl}\nusemtl red\n{QUAD}").as_bytes(), Some(dir.path()), &mut warnings);
            (raw.unwrap(), warnings)
        };
        // The fuzzer's find: tobj panics on a colour of fewer than three numbers.
        let (raw, warnings) = read_with("short.mtl");
        assert!(raw.materials.is_empty());
        assert!(warnings.iter().any(|w| w.to_string().contains("line 2: a colour needs 3 numbers")), "{warnings:?}");
        let (raw, warnings) = read_with("grey.mtl");
        assert_eq!(raw.materials[0].color, [0.5; 3], "{warnings:?}");
        assert_eq!(raw.materials[1].color, [0.8, 1.0, 0.0], "shown as colours can be");
        // A material 'file' that never ends, and a folder.
        for endless in ["/dev/zero", "."] {
            let (raw, warnings) = read_with(endless);
            assert_eq!(raw.triangles.len(), 2);
            assert!(warnings.iter().any(|w| w.to_string().contains("not a file")), "{warnings:?}");
        }
    }

    #[test]
    fn mtl_colours_are_read() {
        let dir = tempfile::tempdir().unwrap();
        std::fs::write(dir.path().join("m.mtl"), "newmtl red\nKd 0,9 0,1 0,1\n").unwrap();
        let text = format!("mtllib m.mtl\nusemtl red\n{QUAD}");
        let raw = read(text.as_bytes(), Some(dir.path()), &mut Vec::new()).unwrap();
        assert_eq!(raw.materials.len(), 1);
        assert!((raw.materials[0].color[0] - 0.9).abs() < 1e-6);
        assert_eq!(raw.triangle_material, vec![Some(0), Some(0)]);
    }
}
