use super::PrintMesh;
use std::collections::HashMap;
use std::io::{self, Seek, Write};
use threemf::model::{Mesh, Triangle, Triangles, Vertex, Vertices};

/// A 3MF core document in millimetres (the crate's default unit) with one mesh object.
pub(super) fn write<W: Write + Seek>(mesh: &PrintMesh, w: W) -> io::Result<()> {
    let mut index: HashMap<u32, usize> = HashMap::new();
    let mut vertex = Vec::new();
    let mut triangle = Vec::with_capacity(mesh.triangles.len());
    for &t in &mesh.triangles {
        let [v1, v2, v3] = mesh.model.triangles[t].vertices.map(|v| {
            *index.entry(v).or_insert_with(|| {
                let p = mesh.positions[v as usize];
                vertex.push(Vertex { x: p.x, y: p.y, z: p.z });
                vertex.len() - 1
            })
        });
        triangle.push(Triangle { v1, v2, v3 });
    }
    let mesh = Mesh { vertices: Vertices { vertex }, triangles: Triangles { triangle } };
    threemf::write(w, mesh).map_err(io::Error::other)
}
