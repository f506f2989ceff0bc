//! The union of all shells as one closed manifold mesh: what `export --solid` writes.
//!
//! A Blocks model is a pile of overlapping primitives; a slicer has to guess what their overlaps
//! mean, and admesh and PrusaSlicer call the file broken. The union is computed by the robust
//! boolean engine of **manifold-rust** (a pure-Rust port of Manifold, the kernel OpenSCAD uses, plus
//! an engine on exact rational arithmetic after Zhou et al. 2016 that accepts self-intersecting,
//! overlapping and non-manifold soup as long as it is closed). Chosen over extracting a surface from
//! the voxel solid because it keeps the model's flat faces and sharp edges exactly, and over
//! boolmesh because that engine requires manifold, non-overlapping input.
//!
//! Blocks leaves T-junctions (a corner of one primitive lying on an edge of another) that make the
//! surface look open to an exact engine, so triangles are split at such corners first. Every output
//! triangle keeps the material and part of the input triangle it lies on.
//!
//! ```
//! use printready_core::PrintProfile;
//! use printready_core::io::import;
//! use printready_core::volume::union::union_of_shells;
//!
//! // Two unit cubes overlapping by half: 1.5 cubic units once united.
//! let cube = |x: f64, first: u32| {
//!     let mut obj = String::new();
//!     for i in 0..8 {
//!         obj += &format!("v {} {} {}\n", x + (i & 1) as f64, (i >> 1 & 1) as f64, (i >> 2 & 1) as f64);
//!     }
//!     for [a, b, c, d] in [[0, 2, 3, 1], [4, 5, 7, 6], [0, 1, 5, 4], [2, 6, 7, 3], [0, 4, 6, 2], [1, 3, 7, 5]] {
//!         obj += &format!("f {} {} {} {}\n", first + a, first + b, first + c, first + d);
//!     }
//!     obj
//! };
//! let obj = cube(0.0, 1) + &cube(0.5, 9);
//! let model = import::load_bytes(obj.as_bytes(), "two.obj", &import::ImportOptions::default()).unwrap().model;
//! let union = union_of_shells(&model, &PrintProfile::default()).unwrap().model;
//! assert!((union.signed_volume() - 1.5).abs() < 1e-9);
//! assert!(union.topology().closed);
//! ```

use crate::mesh::axes::UpAxis;
use crate::mesh::model::{Model, RawMesh};
use crate::profile::PrintProfile;
use crate::spatial::bvh::TriangleTree;
use crate::spatial::union_find::UnionFind;
use glam::DVec3;
use manifold_rust::manifold::Manifold;
use manifold_rust::types::{Error as ManifoldError, MeshGL64, WindingRule};
use rstar::primitives::GeomWithData;
use rstar::{AABB, RTree};
use std::collections::HashMap;

/// How far from an edge, as a fraction of the model's diagonal, a corner still counts as lying on
/// it: Blocks writes 7 significant digits, so a T-junction is off its edge by about 1e-7.
const ON_EDGE_TOLERANCE: f64 = 1e-5;

#[derive(Clone, Debug, thiserror::Error, PartialEq)]
pub enum UnionError {
    #[error("the model has no solid triangles")]
    Empty,
    #[error("nothing is left to print: every piece is smaller than the nozzle can print")]
    NothingLeft,
    #[error("the union failed: {0}")]
    Engine(String),
}

/// The united model and what had to be closed first.
#[derive(Clone, Debug)]
pub struct Union {
    /// One closed manifold surface per separate body, with the input's materials, parts and scale.
    pub model: Model,
    pub repairs: Repairs,
}

/// What the union had to change besides uniting.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Repairs {
    /// Holes in the surface (loops of open edges left after the T-junctions) closed with a patch.
    pub holes_filled: usize,
    /// Pairs of bodies a hairline apart, joined as the slicer would join them.
    pub gaps_closed: usize,
    /// Bodies left out because they are smaller than a cube of the minimum feature: slivers where
    /// two faces nearly coincide, which no printer can make.
    pub specks_left_out: usize,
    /// Hollows sealed inside the model, filled: nobody sees them, and a slicer takes each for a part.
    pub hollows_filled: usize,
}

/// Bodies closer than this at print size are joined. PrusaSlicer closes gaps up to twice its
/// slice closing radius (0.049 mm) in every layer anyway; closing them in the file makes the
/// slicer see one part, as the connectedness analysis does.
const HAIRLINE_GAP_MM: f64 = 0.1;

/// How far a corner moved across a hairline gap goes into the other body, so the two overlap.
const GAP_OVERLAP_MM: f64 = 0.02;

/// Triangles of a mesh with the input triangle each lies on.
type Triangles = Vec<([u32; 3], usize)>;

/// The union of every shell of `model` (sheets left out, as in the solid) at `profile`'s size.
pub fn union_of_shells(model: &Model, profile: &PrintProfile) -> Result<Union, UnionError> {
    let mut triangles: Triangles = (0..model.triangles.len())
        .filter(|&t| !model.triangles[t].sheet)
        .map(|t| (model.triangles[t].vertices, t))
        .collect();
    if triangles.is_empty() {
        return Err(UnionError::Empty);
    }
    let mut positions = model.positions.clone();
    split_at_t_junctions(&positions, &mut triangles);
    let holes_filled = fill_holes(&mut positions, &mut triangles);

    let scale = model.print_scale(profile.target_size_mm);
    let smallest = (profile.min_feature_mm() / scale).powi(3);
    let (mut positions, mut triangles) = unite(&positions, &triangles)?;
    let mut bodies = Bodies::of(&positions, &triangles);
    let gaps_closed = close_hairline_gaps(
        &mut positions,
        &triangles,
        &bodies,
        smallest,
        HAIRLINE_GAP_MM / scale,
        GAP_OVERLAP_MM / scale,
    );
    if gaps_closed > 0 {
        (positions, triangles) = unite(&positions, &triangles)?;
        bodies = Bodies::of(&positions, &triangles);
    }
    let specks_left_out = bodies.volume.iter().filter(|&&v| (0.0..smallest).contains(&v)).count();
    let hollows_filled = bodies.volume.iter().filter(|&&v| v < 0.0).count();
    let mut body = bodies.of_triangle.iter();
    triangles.retain(|_| body.next().is_some_and(|&b| bodies.volume[b] >= smallest));
    if triangles.is_empty() {
        return Err(UnionError::NothingLeft);
    }

    let raw = RawMesh {
        positions,
        // Every output triangle names the input triangle it lies on.
        triangle_material: triangles
            .iter()
            .map(|&(_, source)| model.triangles.get(source).and_then(|t| t.material))
            .collect(),
        triangle_part: triangles.iter().map(|&(_, source)| model.triangles.get(source).map_or(0, |t| t.part)).collect(),
        triangles: triangles.into_iter().map(|(vertices, _)| vertices).collect(),
        parts: model.parts.clone(),
        materials: model.materials.clone(),
        unit: model.unit,
    };
    // Positions are already in the internal frame; the file's up axis and scale stay the model's.
    // Where two bodies touch face to face, the union gives each its own copy of the face: the
    // clean-up leaves both out as a sheet, which fuses the bodies as the slicer would.
    let mut united = Model::from_oriented_raw(raw, UpAxis::Y).map_err(|e| UnionError::Engine(e.to_string()))?;
    united.up = model.up;
    united.opened_extent = model.opened_extent;
    Ok(Union { model: united, repairs: Repairs { holes_filled, gaps_closed, specks_left_out, hollows_filled } })
}

/// The union of a closed triangle soup, by the robust engine: every triangle of the result
/// still names the input triangle it lies on.
fn unite(positions: &[DVec3], triangles: &Triangles) -> Result<(Vec<DVec3>, Triangles), UnionError> {
    let mesh = MeshGL64 {
        num_prop: 3,
        vert_properties: positions.iter().flat_map(|p| p.to_array()).collect(),
        tri_verts: triangles.iter().flat_map(|(v, _)| v.map(u64::from)).collect(),
        face_id: triangles.iter().map(|&(_, source)| source as u64).collect(),
        ..MeshGL64::default()
    };
    let soup = Manifold::from_mesh_gl64_robust(&mesh);
    check(&soup)?;
    // Shells are turned outward, so the material is where the winding number is positive.
    let united = soup.rebuild_solid(WindingRule::Positive);
    check(&united)?;
    let out = united.get_mesh_gl64(-1);
    let stride = out.num_prop as usize;
    let positions = out.vert_properties.chunks_exact(stride).map(|p| DVec3::new(p[0], p[1], p[2])).collect();
    let triangles = out
        .tri_verts
        .chunks_exact(3)
        .zip(&out.face_id)
        .map(|(t, &source)| ([t[0], t[1], t[2]].map(|v| v as u32), source as usize))
        .collect();
    Ok((positions, triangles))
}

/// The separate bodies of a union: triangles joined through their corners.
struct Bodies {
    of_triangle: Vec<usize>,
    /// Signed: a hollow's inward surface has a negative volume.
    volume: Vec<f64>,
}

impl Bodies {
    fn of(positions: &[DVec3], triangles: &Triangles) -> Bodies {
        let mut corners = UnionFind::new(positions.len());
        for ([a, b, c], _) in triangles {
            corners.union(*a as usize, *b as usize);
            corners.union(*b as usize, *c as usize);
        }
        let (of_triangle, count) = corners.numbered(triangles.iter().map(|([a, _, _], _)| *a as usize));
        let mut volume = vec![0.0; count];
        for (([a, b, c], _), &body) in triangles.iter().zip(&of_triangle) {
            let [a, b, c] = [a, b, c].map(|&v| positions[v as usize]);
            volume[body] += a.dot(b.cross(c)) / 6.0;
        }
        Bodies { of_triangle, volume }
    }
}

/// Moves every corner of a body that lies within `gap` of another body (of at least `smallest`
/// volume) `overlap` into it. Returns how many pairs of bodies now overlap.
fn close_hairline_gaps(
    positions: &mut [DVec3],
    triangles: &Triangles,
    bodies: &Bodies,
    smallest: f64,
    gap: f64,
    overlap: f64,
) -> usize {
    let solid: Vec<usize> =
        (0..triangles.len()).filter(|&t| bodies.volume[bodies.of_triangle[t]] >= smallest).collect();
    if solid.iter().map(|&t| bodies.of_triangle[t]).collect::<std::collections::BTreeSet<_>>().len() < 2 {
        return 0;
    }
    let corners_of = |t: usize| triangles[t].0.map(|v| positions[v as usize]);
    let tree = TriangleTree::new(solid.iter().map(|&t| corners_of(t)).collect(), 0.0);
    let mut body_of_corner = vec![usize::MAX; positions.len()];
    for &t in &solid {
        for v in triangles[t].0 {
            body_of_corner[v as usize] = bodies.of_triangle[t];
        }
    }
    let mut moves = Vec::new();
    let mut joined = std::collections::BTreeSet::new();
    for (v, &body) in body_of_corner.iter().enumerate() {
        if body == usize::MAX {
            continue;
        }
        let p = positions[v];
        let nearest = tree.nearest_where(p, gap, |k| bodies.of_triangle[solid[k]] != body);
        if let Some((k, q)) = nearest.filter(|(_, q)| q.distance(p) > 0.0) {
            moves.push((v, q + (q - p).normalize() * overlap));
            let other = bodies.of_triangle[solid[k]];
            joined.insert((body.min(other), body.max(other)));
        }
    }
    for (v, to) in moves {
        positions[v] = to;
    }
    joined.len()
}

fn check(manifold: &Manifold) -> Result<(), UnionError> {
    match manifold.status() {
        ManifoldError::NoError => Ok(()),
        status => Err(UnionError::Engine(format!("{status:?}"))),
    }
}

/// For every edge whose two directions are used a different number of times (where the surface
/// is open), the half-edges that would balance it, each with a triangle on that edge.
fn missing_half_edges(triangles: &[([u32; 3], usize)]) -> Vec<((u32, u32), usize)> {
    let mut net: HashMap<(u32, u32), (i32, usize)> = HashMap::new();
    for &(vertices, source) in triangles {
        for (from, to) in edges_of(vertices) {
            let entry = net.entry((from.min(to), from.max(to))).or_insert((0, source));
            entry.0 += if from < to { 1 } else { -1 };
        }
    }
    let mut missing = Vec::new();
    for ((low, high), (n, source)) in net {
        let half_edge = if n > 0 { (high, low) } else { (low, high) };
        missing.extend(std::iter::repeat_n((half_edge, source), n.unsigned_abs() as usize));
    }
    missing.sort_unstable();
    missing
}

/// Closes every loop of missing half-edges with a patch: a triangle for three edges, otherwise a
/// fan around the loop's centre. Every triangle uses each of its corners once going out and once
/// coming in, so the missing half-edges do too and always form loops. Returns the loops closed.
fn fill_holes(positions: &mut Vec<DVec3>, triangles: &mut Triangles) -> usize {
    let missing = missing_half_edges(triangles);
    let mut leaving: HashMap<u32, Vec<usize>> = HashMap::new();
    for (index, &((from, _), _)) in missing.iter().enumerate() {
        leaving.entry(from).or_default().push(index);
    }
    let mut used = vec![false; missing.len()];
    let mut holes = 0;
    for start in 0..missing.len() {
        if used[start] {
            continue;
        }
        let mut lap = Vec::new();
        let mut next = Some(start);
        while let Some(edge) = next {
            used[edge] = true;
            lap.push(edge);
            let ((first, _), _) = missing[start];
            let ((_, to), _) = missing[edge];
            next = if to == first { None } else { leaving[&to].iter().copied().find(|&e| !used[e]) };
        }
        let corners: Vec<u32> = lap.iter().map(|&e| missing[e].0.0).collect();
        let source = missing[start].1;
        if let [a, b, c] = corners[..] {
            triangles.push(([a, b, c], source));
        } else {
            let centre = corners.iter().map(|&v| positions[v as usize]).sum::<DVec3>() / corners.len() as f64;
            positions.push(centre);
            let centre = (positions.len() - 1) as u32;
            for (i, &a) in corners.iter().enumerate() {
                triangles.push(([a, corners[(i + 1) % corners.len()], centre], source));
            }
        }
        holes += 1;
    }
    holes
}

/// Splits every triangle with an open edge at the corners that lie on that edge, so the two sides
/// of a T-junction meet edge to edge. Repeats while that closes edges (a split can expose another).
fn split_at_t_junctions(positions: &[DVec3], triangles: &mut Triangles) {
    let mut used = vec![false; positions.len()];
    for ([a, b, c], _) in triangles.iter() {
        for v in [a, b, c] {
            used[*v as usize] = true;
        }
    }
    let corners: RTree<GeomWithData<[f64; 3], u32>> = RTree::bulk_load(
        (0..positions.len())
            .filter(|&v| used[v])
            .map(|v| GeomWithData::new(positions[v].to_array(), v as u32))
            .collect(),
    );
    let (lo, hi) = positions
        .iter()
        .zip(&used)
        .filter(|(_, u)| **u)
        .fold((DVec3::INFINITY, DVec3::NEG_INFINITY), |(lo, hi), (p, _)| (lo.min(*p), hi.max(*p)));
    let tolerance = (hi - lo).length() * ON_EDGE_TOLERANCE;

    let open_edges = |triangles: &[([u32; 3], usize)]| {
        let mut edges: Vec<(u32, u32)> =
            missing_half_edges(triangles).iter().map(|&((a, b), _)| (a.min(b), a.max(b))).collect();
        edges.dedup();
        edges
    };
    let mut open = open_edges(triangles);
    while !open.is_empty() {
        let mut corners_on: HashMap<(u32, u32), Vec<u32>> = HashMap::new();
        for &(a, b) in &open {
            let (pa, pb) = (positions[a as usize], positions[b as usize]);
            let envelope = AABB::from_corners(
                (pa.min(pb) - DVec3::splat(tolerance)).to_array(),
                (pa.max(pb) + DVec3::splat(tolerance)).to_array(),
            );
            let on: Vec<u32> = corners
                .locate_in_envelope(envelope)
                .map(|c| c.data)
                .filter(|&v| v != a && v != b && lies_inside_edge(positions[v as usize], pa, pb, tolerance))
                .collect();
            if !on.is_empty() {
                corners_on.insert((a, b), on);
            }
        }
        if corners_on.is_empty() {
            return;
        }
        let mut split = Vec::with_capacity(triangles.len());
        for &(vertices, source) in triangles.iter() {
            let mut pieces = vec![vertices];
            for (from, to) in edges_of(vertices) {
                for &corner in corners_on.get(&(from.min(to), from.max(to))).into_iter().flatten() {
                    split_piece_at(&mut pieces, corner, positions, tolerance);
                }
            }
            split.extend(pieces.into_iter().map(|p| (p, source)));
        }
        *triangles = split;
        let still_open = open_edges(triangles);
        if still_open.len() >= open.len() {
            return;
        }
        open = still_open;
    }
}

fn edges_of([a, b, c]: [u32; 3]) -> [(u32, u32); 3] {
    [(a, b), (b, c), (c, a)]
}

/// Whether `p` lies within `tolerance` of the segment from `a` to `b`, strictly between its ends.
fn lies_inside_edge(p: DVec3, a: DVec3, b: DVec3, tolerance: f64) -> bool {
    let along = b - a;
    let t = (p - a).dot(along) / along.length_squared();
    t > 0.0
        && t < 1.0
        && (a + along * t).distance(p) <= tolerance
        && p.distance(a) > tolerance
        && p.distance(b) > tolerance
}

/// Splits the piece of a triangle with an edge through `corner` into two at `corner`.
fn split_piece_at(pieces: &mut Vec<[u32; 3]>, corner: u32, positions: &[DVec3], tolerance: f64) {
    let at = |v: u32| positions[v as usize];
    for index in 0..pieces.len() {
        let [a, b, c] = pieces[index];
        for [u, v, w] in [[a, b, c], [b, c, a], [c, a, b]] {
            if lies_inside_edge(at(corner), at(u), at(v), tolerance) {
                pieces[index] = [u, corner, w];
                pieces.push([corner, v, w]);
                return;
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn open_edges(triangles: &[([u32; 3], usize)]) -> Vec<(u32, u32)> {
        missing_half_edges(triangles).into_iter().map(|(edge, _)| edge).collect()
    }

    #[test]
    fn t_junction_is_split_so_both_sides_meet_edge_to_edge() {
        // A square of two triangles beside a strip whose edge has a corner (4) halfway along x = 1.
        let positions =
            [[0., 0., 0.], [1., 0., 0.], [1., 1., 0.], [0., 1., 0.], [1., 0.5, 0.], [2., 0., 0.], [2., 1., 0.]]
                .map(DVec3::from_array)
                .to_vec();
        let mut triangles = vec![([0, 1, 2], 0), ([0, 2, 3], 1), ([1, 5, 4], 2), ([4, 5, 6], 3), ([4, 6, 2], 4)];
        assert!(open_edges(&triangles).contains(&(2, 1)));
        split_at_t_junctions(&positions, &mut triangles);
        let open = open_edges(&triangles);
        assert!(!open.iter().any(|&(a, b)| a.min(b) == 1 && a.max(b) == 2), "the long edge is split");
        assert!(!open.contains(&(4, 1)) && !open.contains(&(2, 4)), "its halves meet the strip: {open:?}");
        assert_eq!(triangles.iter().filter(|(_, source)| *source == 0).count(), 2, "both halves keep their source");
    }

    #[test]
    fn an_open_box_is_closed_with_one_patch() {
        // A unit cube without its top (z = 1) leaves one loop of four open edges.
        let mut positions: Vec<DVec3> =
            (0..8).map(|i| DVec3::new((i & 1) as f64, (i >> 1 & 1) as f64, (i >> 2 & 1) as f64)).collect();
        let quads = [[0, 2, 3, 1], [0, 1, 5, 4], [2, 6, 7, 3], [0, 4, 6, 2], [1, 3, 7, 5]];
        let mut triangles: Vec<([u32; 3], usize)> =
            quads.iter().enumerate().flat_map(|(i, [a, b, c, d])| [([*a, *b, *c], i), ([*a, *c, *d], i)]).collect();
        assert_eq!(open_edges(&triangles).len(), 4);
        assert_eq!(fill_holes(&mut positions, &mut triangles), 1);
        assert!(open_edges(&triangles).is_empty());
        assert_eq!(positions.len(), 9, "a fan around the hole's centre");
    }

    /// Boxes as closed outward shells, each `(low corner, size)`.
    fn boxes(boxes: &[(DVec3, DVec3)]) -> Model {
        let mut raw = RawMesh::default();
        for &(lo, size) in boxes {
            let first = raw.positions.len() as u32;
            raw.positions.extend(
                (0..8).map(|i| lo + size * DVec3::new((i & 1) as f64, (i >> 1 & 1) as f64, (i >> 2 & 1) as f64)),
            );
            for [a, b, c, d] in [[0, 2, 3, 1], [4, 5, 7, 6], [0, 1, 5, 4], [2, 6, 7, 3], [0, 4, 6, 2], [1, 3, 7, 5]] {
                raw.triangles.extend([[a, b, c], [a, c, d]].map(|t| t.map(|v| first + v)));
            }
        }
        Model::from_raw(raw, UpAxis::Y).unwrap()
    }

    fn body_count(model: &Model) -> usize {
        let triangles = model.triangle_indices();
        crate::mesh::topology::shells(&crate::mesh::topology::EdgeTable::new(&triangles), triangles.len()).1
    }

    fn united(model: &Model) -> Union {
        let union = union_of_shells(model, &PrintProfile::default()).unwrap();
        let topology = union.model.topology();
        assert!(topology.closed && topology.nonmanifold_edges == 0, "{topology:?}");
        union
    }

    #[test]
    fn pieces_a_hairline_apart_are_joined_and_farther_ones_are_not() {
        // 2 units across make 100 mm: 50 mm per unit.
        let apart = |gap: f64| boxes(&[(DVec3::ZERO, DVec3::ONE), (DVec3::new(1.0 + gap, 0.0, 0.0), DVec3::ONE)]);
        let near = united(&apart(0.0005));
        assert_eq!(near.repairs.gaps_closed, 1, "0.025 mm apart");
        assert_eq!(body_count(&near.model), 1);
        let far = united(&apart(0.01));
        assert_eq!(far.repairs.gaps_closed, 0, "0.5 mm apart");
        assert_eq!(body_count(&far.model), 2);
        assert!((far.model.signed_volume() - 2.0).abs() < 1e-9);
    }

    #[test]
    fn a_sealed_hollow_is_filled_and_a_speck_left_out() {
        // Six walls 0.2 thick around a hollow, and a speck 0.01 across (0.5 mm at 50 mm per unit).
        let (t, w) = (0.2, 2.0);
        let model = boxes(&[
            (DVec3::ZERO, DVec3::new(w, w, t)),
            (DVec3::new(0.0, 0.0, w - t), DVec3::new(w, w, t)),
            (DVec3::ZERO, DVec3::new(w, t, w)),
            (DVec3::new(0.0, w - t, 0.0), DVec3::new(w, t, w)),
            (DVec3::ZERO, DVec3::new(t, w, w)),
            (DVec3::new(w - t, 0.0, 0.0), DVec3::new(t, w, w)),
            (DVec3::splat(-1.0), DVec3::splat(0.01)),
        ]);
        let union = united(&model);
        assert_eq!(union.repairs.hollows_filled, 1);
        assert_eq!(union.repairs.specks_left_out, 1);
        assert!((union.model.signed_volume() - w * w * w).abs() < 1e-9, "the box is solid");
    }
}
