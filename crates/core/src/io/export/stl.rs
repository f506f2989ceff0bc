use super::PrintMesh;
use glam::{DVec3, Vec3};
use std::io::{self, Write};

/// The facets as the file keeps them, normal first: corners rounded to 32 bits, the normal of the
/// rounded corners as admesh checks it (edges in 32 bits, zero for a sliver of no measurable
/// area), and no triangle that rounding collapses.
fn facets<'a>(mesh: &'a PrintMesh) -> impl Iterator<Item = [Vec3; 4]> + 'a {
    mesh.triangles.iter().filter_map(|&t| {
        let [a, b, c] = mesh.corners(t).map(|p| p.as_vec3());
        let cross = (b - a).as_dvec3().cross((c - a).as_dvec3());
        let normal = if cross.length() < 1e-12 { DVec3::ZERO } else { cross.normalize() };
        (a != b && b != c && c != a).then_some([normal.as_vec3(), a, b, c])
    })
}

pub(super) fn write_binary(mesh: &PrintMesh, w: &mut impl Write) -> io::Result<()> {
    let mut header = [b' '; 80];
    let title = b"binary STL written by printready";
    header[..title.len()].copy_from_slice(title);
    w.write_all(&header)?;
    let count = u32::try_from(facets(mesh).count()).map_err(io::Error::other)?;
    w.write_all(&count.to_le_bytes())?;
    for facet in facets(mesh) {
        for x in facet.iter().flat_map(|v| v.to_array()) {
            w.write_all(&x.to_le_bytes())?;
        }
        w.write_all(&[0, 0])?;
    }
    Ok(())
}

pub(super) fn write_ascii(mesh: &PrintMesh, w: &mut impl Write) -> io::Result<()> {
    writeln!(w, "solid printready")?;
    for [n, corners @ ..] in facets(mesh) {
        writeln!(w, "  facet normal {:e} {:e} {:e}\n    outer loop", n.x, n.y, n.z)?;
        for p in corners {
            // f32 precision, as a binary STL keeps, written so it reads back exactly.
            writeln!(w, "      vertex {:e} {:e} {:e}", p.x, p.y, p.z)?;
        }
        writeln!(w, "    endloop\n  endfacet")?;
    }
    writeln!(w, "endsolid printready")
}
