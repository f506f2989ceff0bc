//! The model: welded, cleaned, indexed triangles in the internal Y-up frame.

use crate::mesh::axes::UpAxis;
use crate::mesh::topology::{EdgeTable, Topology, closed_shells, shells};
use crate::mesh::weld::weld;
use glam::DVec3;
use serde::{Deserialize, Serialize};
// foldhash: a key a vertex or triangle, by the million; SipHash's guard against crafted keys
// buys nothing here.
use foldhash::{HashMap, HashMapExt};

/// A material from the MTL file (or the format's own colours).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Material {
    pub name: String,
    /// Diffuse colour, linear 0..1 as the MTL `Kd` gives it.
    pub color: [f32; 3],
}

/// One triangle of the model.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub struct Triangle {
    /// Indices into [`Model::positions`], counter-clockwise seen from outside.
    pub vertices: [u32; 3],
    /// Index into [`Model::materials`].
    pub material: Option<u32>,
    /// Index into [`Model::parts`]: the OBJ `o`/`g` (or 3MF object) it came from.
    pub part: u32,
    /// Half of a double-sided sheet of zero thickness (it has a reversed twin): kept for display,
    /// left out of the solid.
    pub sheet: bool,
}

/// The unit a file states. Most formats state none (Blocks writes metres without saying so).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Unit {
    #[default]
    Unspecified,
    Micron,
    Millimetre,
    Centimetre,
    Metre,
    Inch,
    Foot,
}

/// What the clean-up on import found and did.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
pub struct Cleanup {
    /// Triangles in the file, after polygons were triangulated.
    #[serde(rename = "triangles")]
    pub triangles_read: usize,
    /// Triangles repeating another with the same vertices in the same cyclic order: ignored.
    pub duplicate_triangles: usize,
    /// Triangles whose corners weld into fewer than three vertices: ignored.
    pub degenerate_triangles: usize,
    /// Triangles in double-sided sheets (pairs in reversed order within one part).
    pub sheet_triangles: usize,
    /// Pairs in reversed order from different parts: faces where two primitives touch, inside
    /// the solid. Left out of the solid like sheets, but nothing is wrong with them.
    pub touching_face_triangles: usize,
    /// Triangles turned to agree with their shell's orientation.
    pub reoriented_triangles: usize,
    /// Closed shells turned outward because their signed volume was negative.
    pub flipped_shells: usize,
}

/// A triangle soup as a reader produces it, in the file's axes and units.
#[derive(Clone, Debug, Default)]
pub struct RawMesh {
    pub positions: Vec<DVec3>,
    pub triangles: Vec<[u32; 3]>,
    pub triangle_material: Vec<Option<u32>>,
    pub triangle_part: Vec<u32>,
    pub parts: Vec<String>,
    pub materials: Vec<Material>,
    pub unit: Unit,
}

/// Why a raw mesh cannot become a model.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum BuildError {
    #[error("vertex {vertex} has a coordinate that is not a finite number ({value:?})")]
    NonFinite { vertex: usize, value: [f64; 3] },
    #[error("triangle {triangle} refers to vertex {index}, but there are only {count} vertices")]
    IndexOutOfRange { triangle: usize, index: u32, count: usize },
}

/// An imported model, welded and cleaned, Y up (by default, an empty one).
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Model {
    /// Welded positions in model units, internal Y-up frame; every one is used by a triangle.
    pub positions: Vec<DVec3>,
    /// Triangles without duplicates and degenerate ones.
    pub triangles: Vec<Triangle>,
    pub parts: Vec<String>,
    pub materials: Vec<Material>,
    pub unit: Unit,
    /// The file's up axis: reports and exports turn back to it.
    pub up: UpAxis,
    /// Longest bounding-box extent as opened, in model units. The print scale is the target size
    /// over this, fixed for the session: corrections do not change it.
    pub opened_extent: f64,
    pub cleanup: Cleanup,
}

impl Model {
    /// Welds, cleans and turns a raw mesh into the internal frame, as DESIGN.md's conventions say.
    pub fn from_raw(raw: RawMesh, up: UpAxis) -> Result<Model, BuildError> {
        let mut model = Self::cleaned(raw, up)?;
        model.orient_shells();
        Ok(model)
    }

    /// As [`Model::from_raw`] for a mesh whose orientation is already right, voids turned inward
    /// included (a boolean's output): welds and cleans, but turns no triangle.
    pub fn from_oriented_raw(raw: RawMesh, up: UpAxis) -> Result<Model, BuildError> {
        Self::cleaned(raw, up)
    }

    fn cleaned(raw: RawMesh, up: UpAxis) -> Result<Model, BuildError> {
        let count = raw.positions.len();
        let mut used = vec![false; count];
        for (t, tri) in raw.triangles.iter().enumerate() {
            for &index in tri {
                if index as usize >= count {
                    return Err(BuildError::IndexOutOfRange { triangle: t, index, count });
                }
                used[index as usize] = true;
            }
        }
        for (vertex, p) in raw.positions.iter().enumerate() {
            if used[vertex] && !p.is_finite() {
                return Err(BuildError::NonFinite { vertex, value: p.to_array() });
            }
        }
        let internal: Vec<DVec3> = raw.positions.iter().map(|p| up.to_internal(*p)).collect();
        let (positions, remap) = weld(&internal, &used);

        let mut cleanup = Cleanup { triangles_read: raw.triangles.len(), ..Cleanup::default() };
        let mut triangles = Vec::with_capacity(raw.triangles.len());
        // Key: the triangle rotated so its smallest index comes first (keeps the cyclic order).
        let mut seen: HashMap<[u32; 3], usize> = HashMap::new();
        for (t, tri) in raw.triangles.iter().enumerate() {
            let v = tri.map(|i| remap[i as usize]);
            if v[0] == v[1] || v[1] == v[2] || v[2] == v[0] {
                cleanup.degenerate_triangles += 1;
                continue;
            }
            let key = rotate_smallest_first(v);
            if seen.contains_key(&key) {
                cleanup.duplicate_triangles += 1;
                continue;
            }
            let twin = seen.get(&rotate_smallest_first([v[0], v[2], v[1]])).copied();
            let sheet = twin.is_some();
            if let Some(twin) = twin {
                let twin_triangle: &mut Triangle = &mut triangles[twin];
                twin_triangle.sheet = true;
            }
            seen.insert(key, triangles.len());
            triangles.push(Triangle {
                vertices: v,
                material: raw.triangle_material.get(t).copied().flatten(),
                part: raw.triangle_part.get(t).copied().unwrap_or(0),
                sheet,
            });
        }
        for t in triangles.iter().filter(|t| t.sheet) {
            let twin = seen[&rotate_smallest_first([t.vertices[0], t.vertices[2], t.vertices[1]])];
            if triangles[twin].part == t.part {
                cleanup.sheet_triangles += 1;
            } else {
                cleanup.touching_face_triangles += 1;
            }
        }

        let (lo, hi) = bounds(&positions);
        let opened_extent = if positions.is_empty() { 0.0 } else { (up.to_file(hi - lo)).abs().max_element() };
        let mut parts = raw.parts;
        if parts.is_empty() {
            parts.push("model".to_owned());
        }
        Ok(Model { positions, triangles, parts, materials: raw.materials, unit: raw.unit, up, opened_extent, cleanup })
    }

    /// Vertex indices of the triangles that form the solid (sheets left out).
    pub fn solid_triangles(&self) -> Vec<[u32; 3]> {
        self.triangles.iter().filter(|t| !t.sheet).map(|t| t.vertices).collect()
    }

    /// Signed volume of the solid triangles in model units cubed: positive for outward shells.
    pub fn signed_volume(&self) -> f64 {
        self.triangles
            .iter()
            .filter(|t| !t.sheet)
            .map(|t| {
                let [a, b, c] = t.vertices.map(|v| self.positions[v as usize]);
                a.dot(b.cross(c)) / 6.0
            })
            .sum()
    }

    /// Vertex indices of every triangle.
    pub fn triangle_indices(&self) -> Vec<[u32; 3]> {
        self.triangles.iter().map(|t| t.vertices).collect()
    }

    /// Edge facts of the whole surface, sheets included.
    pub fn topology(&self) -> Topology {
        Topology::of(&self.triangle_indices())
    }

    /// Axis-aligned bounds in the internal frame, model units.
    pub fn bounds(&self) -> (DVec3, DVec3) {
        bounds(&self.positions)
    }

    /// Axis-aligned bounds in the file's own axes, model units.
    pub fn file_bounds(&self) -> (DVec3, DVec3) {
        self.up.to_file_box(self.bounds())
    }

    /// Millimetres per model unit at print scale for a target size.
    pub fn print_scale(&self, target_size_mm: f64) -> f64 {
        if self.opened_extent > 0.0 { target_size_mm / self.opened_extent } else { 1.0 }
    }

    /// Turns the triangles of each shell to agree with each other, then closed shells outward.
    fn orient_shells(&mut self) {
        let solid: Vec<usize> = (0..self.triangles.len()).filter(|&t| !self.triangles[t].sheet).collect();
        let mut tris: Vec<[u32; 3]> = solid.iter().map(|&t| self.triangles[t].vertices).collect();
        let table = EdgeTable::new(&tris);
        let (shell_of, shell_count) = shells(&table, tris.len());

        // Neighbours across edges used by exactly two triangles (one an edge, three at most), with
        // whether they run the edge the same way (then one of them is turned the wrong way).
        let mut neighbours: Vec<[Option<(u32, bool)>; 3]> = vec![[None; 3]; tris.len()];
        let mut add = |t: u32, neighbour: (u32, bool)| {
            if let Some(slot) = neighbours[t as usize].iter_mut().find(|n| n.is_none()) {
                *slot = Some(neighbour);
            }
        };
        for edge in table.edges() {
            if let [(_, a, da), (_, b, db)] = edge {
                add(*a, (*b, da == db));
                add(*b, (*a, da == db));
            }
        }
        let closed = closed_shells(&table, &shell_of, shell_count);
        // Breadth-first from the first triangle of each shell; a non-orientable shell keeps what
        // the walk reached first.
        let mut flip = vec![false; tris.len()];
        let mut visited = vec![false; tris.len()];
        let mut queue = std::collections::VecDeque::new();
        for start in 0..tris.len() {
            if visited[start] {
                continue;
            }
            visited[start] = true;
            queue.push_back(start);
            while let Some(t) = queue.pop_front() {
                for &(n, same_direction) in neighbours[t].iter().flatten() {
                    let n = n as usize;
                    if !visited[n] {
                        visited[n] = true;
                        flip[n] = flip[t] ^ same_direction;
                        queue.push_back(n);
                    }
                }
            }
        }
        for (t, tri) in tris.iter_mut().enumerate() {
            if flip[t] {
                tri.swap(1, 2);
            }
        }
        // A shell turned wholesale is a choice of seed, not a repair: count the smaller side.
        let mut flipped_per_shell = vec![0usize; shell_count];
        let mut size_per_shell = vec![0usize; shell_count];
        for t in 0..tris.len() {
            size_per_shell[shell_of[t] as usize] += 1;
            flipped_per_shell[shell_of[t] as usize] += usize::from(flip[t]);
        }
        self.cleanup.reoriented_triangles =
            (0..shell_count).map(|s| flipped_per_shell[s].min(size_per_shell[s] - flipped_per_shell[s])).sum();

        let mut volume = vec![0.0; shell_count];
        for (t, tri) in tris.iter().enumerate() {
            let [a, b, c] = tri.map(|i| self.positions[i as usize]);
            volume[shell_of[t] as usize] += a.dot(b.cross(c)) / 6.0;
        }
        for s in 0..shell_count {
            if closed[s] && volume[s] < 0.0 {
                self.cleanup.flipped_shells += 1;
            }
        }
        for (t, tri) in tris.iter_mut().enumerate() {
            let s = shell_of[t] as usize;
            if closed[s] && volume[s] < 0.0 {
                tri.swap(1, 2);
            }
        }
        for (k, &t) in solid.iter().enumerate() {
            self.triangles[t].vertices = tris[k];
        }
    }
}

fn rotate_smallest_first(v: [u32; 3]) -> [u32; 3] {
    let k = (0..3).min_by_key(|&k| v[k]).unwrap_or(0);
    [v[k], v[(k + 1) % 3], v[(k + 2) % 3]]
}

fn bounds(points: &[DVec3]) -> (DVec3, DVec3) {
    if points.is_empty() {
        return (DVec3::ZERO, DVec3::ZERO);
    }
    points.iter().fold((DVec3::INFINITY, DVec3::NEG_INFINITY), |(lo, hi), p| (lo.min(*p), hi.max(*p)))
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;

    /// A unit cube as a raw soup with 24 unshared corners (Blocks style), outward.
    pub(crate) fn raw_cube(offset: DVec3, size: f64) -> RawMesh {
        let corner = |i: u32| offset + size * DVec3::new((i & 1) as f64, ((i >> 1) & 1) as f64, ((i >> 2) & 1) as f64);
        // Quads of corner indices, counter-clockwise seen from outside.
        let quads = [[0, 2, 3, 1], [4, 5, 7, 6], [0, 1, 5, 4], [2, 6, 7, 3], [0, 4, 6, 2], [1, 3, 7, 5]];
        let mut raw = RawMesh::default();
        for q in quads {
            let base = raw.positions.len() as u32;
            raw.positions.extend(q.iter().map(|&i| corner(i)));
            raw.triangles.push([base, base + 1, base + 2]);
            raw.triangles.push([base, base + 2, base + 3]);
        }
        raw
    }

    #[test]
    fn blocks_cube_welds_to_eight_vertices() {
        let model = Model::from_raw(raw_cube(DVec3::ZERO, 1.0), UpAxis::Y).unwrap();
        assert_eq!(model.positions.len(), 8);
        assert_eq!(model.triangles.len(), 12);
        assert!(model.topology().closed);
        assert!((model.signed_volume() - 1.0).abs() < 1e-12);
        assert_eq!(model.cleanup.flipped_shells, 0);
    }

    #[test]
    fn inside_out_cube_is_turned_outward() {
        let mut raw = raw_cube(DVec3::ZERO, 2.0);
        raw.triangles.iter_mut().for_each(|t| t.swap(1, 2));
        let model = Model::from_raw(raw, UpAxis::Y).unwrap();
        assert_eq!(model.cleanup.flipped_shells, 1);
        assert!((model.signed_volume() - 8.0).abs() < 1e-12);
    }

    #[test]
    fn one_wrong_triangle_is_reoriented() {
        let mut raw = raw_cube(DVec3::ZERO, 1.0);
        raw.triangles[3].swap(1, 2);
        let model = Model::from_raw(raw, UpAxis::Y).unwrap();
        assert_eq!(model.cleanup.reoriented_triangles, 1);
        assert_eq!(model.cleanup.flipped_shells, 0);
        assert!((model.signed_volume() - 1.0).abs() < 1e-12);
    }

    #[test]
    fn duplicates_are_counted_and_ignored() {
        let mut raw = raw_cube(DVec3::ZERO, 1.0);
        let first = raw.triangles[0];
        raw.triangles.push(first);
        raw.triangles.push([first[1], first[2], first[0]]); // same cyclic order
        let model = Model::from_raw(raw, UpAxis::Y).unwrap();
        assert_eq!(model.cleanup.triangles_read, 14);
        assert_eq!(model.cleanup.duplicate_triangles, 2);
        assert_eq!(model.triangles.len(), 12);
        assert!(model.topology().closed);
    }

    #[test]
    fn reversed_pair_is_a_sheet() {
        let mut raw = raw_cube(DVec3::ZERO, 1.0);
        let n = raw.positions.len() as u32;
        raw.positions.extend([DVec3::new(3.0, 0.0, 0.0), DVec3::new(4.0, 0.0, 0.0), DVec3::new(3.0, 1.0, 0.0)]);
        raw.triangles.push([n, n + 1, n + 2]);
        raw.triangles.push([n, n + 2, n + 1]);
        let model = Model::from_raw(raw, UpAxis::Y).unwrap();
        assert_eq!(model.cleanup.sheet_triangles, 2);
        assert_eq!(model.solid_triangles().len(), 12);
        assert_eq!(model.cleanup.flipped_shells, 0);
    }

    #[test]
    fn z_up_is_rotated_and_bounds_stay_in_file_axes() {
        let mut raw = raw_cube(DVec3::ZERO, 1.0);
        raw.positions.iter_mut().for_each(|p| *p *= DVec3::new(1.0, 2.0, 3.0));
        let model = Model::from_raw(raw, UpAxis::Z).unwrap();
        let (lo, hi) = model.bounds();
        assert_eq!(hi - lo, DVec3::new(1.0, 3.0, 2.0)); // file Z (3) is internal Y
        let (flo, fhi) = model.file_bounds();
        assert_eq!((flo, fhi), (DVec3::ZERO, DVec3::new(1.0, 2.0, 3.0)));
        assert_eq!(model.opened_extent, 3.0);
        assert!((model.signed_volume() - 6.0).abs() < 1e-12, "a rotation keeps the shell outward");
    }

    #[test]
    fn bad_raw_meshes_are_errors() {
        let mut raw = raw_cube(DVec3::ZERO, 1.0);
        raw.positions[5].y = f64::NAN;
        assert!(matches!(Model::from_raw(raw, UpAxis::Y), Err(BuildError::NonFinite { vertex: 5, .. })));
        let mut raw = raw_cube(DVec3::ZERO, 1.0);
        raw.triangles[2][1] = 99;
        assert!(matches!(Model::from_raw(raw, UpAxis::Y), Err(BuildError::IndexOutOfRange { index: 99, .. })));
    }
}
