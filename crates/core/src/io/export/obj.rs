use super::PrintMesh;
use crate::mesh::model::Model;
use std::collections::HashMap;
use std::io::{self, Write};

pub(super) fn write_mtl(model: &Model, w: &mut impl Write) -> io::Result<()> {
    writeln!(w, "# written by printready")?;
    for m in &model.materials {
        let [r, g, b] = m.color;
        writeln!(w, "newmtl {}\nKd {r} {g} {b}\n", m.name)?;
    }
    Ok(())
}

/// One `o` per part, `usemtl` where the material changes, millimetres, Y up.
pub(super) fn write_obj(mesh: &PrintMesh, mtl_name: &str, w: &mut impl Write) -> io::Result<()> {
    let model = mesh.model;
    writeln!(w, "# written by printready, millimetres, Y up\nmtllib {mtl_name}")?;
    let mut index: HashMap<u32, usize> = HashMap::new();
    for &t in &mesh.triangles {
        for v in model.triangles[t].vertices {
            if !index.contains_key(&v) {
                let p = mesh.positions[v as usize];
                writeln!(w, "v {} {} {}", p.x, p.y, p.z)?;
                index.insert(v, index.len() + 1);
            }
        }
    }
    let mut by_part: Vec<usize> = mesh.triangles.clone();
    by_part.sort_by_key(|&t| model.triangles[t].part); // stable: file order within a part
    let (mut part, mut material) = (None, None);
    for t in by_part {
        let tri = &model.triangles[t];
        if part != Some(tri.part) {
            writeln!(w, "o {}", model.parts.get(tri.part as usize).map_or("part", String::as_str))?;
            part = Some(tri.part);
            material = None;
        }
        if material != Some(tri.material)
            && let Some(m) = tri.material.and_then(|m| model.materials.get(m as usize))
        {
            writeln!(w, "usemtl {}", m.name)?;
        }
        material = Some(tri.material);
        let [a, b, c] = tri.vertices.map(|v| index[&v]);
        writeln!(w, "f {a} {b} {c}")?;
    }
    Ok(())
}
