use super::PrintMesh;
use glam::DVec3;
use std::io::{self, Write};

fn normal([a, b, c]: [DVec3; 3]) -> DVec3 {
    (b - a).cross(c - a).normalize_or_zero()
}

pub(super) fn write_binary(mesh: &PrintMesh, w: &mut impl Write) -> io::Result<()> {
    let mut header = [b' '; 80];
    let title = b"binary STL written by printready";
    header[..title.len()].copy_from_slice(title);
    w.write_all(&header)?;
    let count = u32::try_from(mesh.triangles.len()).map_err(io::Error::other)?;
    w.write_all(&count.to_le_bytes())?;
    for &t in &mesh.triangles {
        let corners = mesh.corners(t);
        for v in std::iter::once(normal(corners)).chain(corners) {
            for x in v.to_array() {
                w.write_all(&(x as f32).to_le_bytes())?;
            }
        }
        w.write_all(&[0, 0])?;
    }
    Ok(())
}

pub(super) fn write_ascii(mesh: &PrintMesh, w: &mut impl Write) -> io::Result<()> {
    writeln!(w, "solid printready")?;
    for &t in &mesh.triangles {
        let corners = mesh.corners(t);
        let n = normal(corners);
        writeln!(w, "  facet normal {:e} {:e} {:e}\n    outer loop", n.x, n.y, n.z)?;
        for p in corners {
            // f32 precision, as a binary STL keeps, written so it reads back exactly.
            writeln!(w, "      vertex {:e} {:e} {:e}", p.x as f32, p.y as f32, p.z as f32)?;
        }
        writeln!(w, "    endloop\n  endfacet")?;
    }
    writeln!(w, "endsolid printready")
}
