//! Cross-sections of the model by axis-aligned planes: closed outlines from the triangles the
//! plane cuts, the overlapping outlines of one plane unioned (nonzero rule, with `i_overlay`), and
//! per region its area, centroid and second moments of area.
//!
//! A plane never passes exactly through a vertex: a vertex on it counts as lying on the side the
//! cut looks at ([`Side`]), so every cut triangle gives one segment between two of its edges, and
//! segments chain through the edges they share. Where an edge has more than two triangles (Blocks
//! brush strokes keep a hidden ring polygon), the walk takes the rightmost turn, which keeps to the
//! outline, as the thesis's outline rule does.
//!
//! ```
//! use glam::DVec3;
//! use printready_core::volume::sections::{Cut, Side, Slicer};
//! // A unit cube's corners and its twelve triangles, facing out.
//! let p: Vec<DVec3> = (0..8).map(|i| DVec3::new((i & 1) as f64, (i >> 1 & 1) as f64, (i >> 2 & 1) as f64)).collect();
//! let t = [[0, 2, 1], [1, 2, 3], [4, 5, 6], [5, 7, 6], [0, 1, 4], [1, 5, 4],
//!          [2, 6, 3], [3, 6, 7], [0, 4, 2], [2, 4, 6], [1, 3, 5], [3, 7, 5]];
//! let slicer = Slicer::new(&p, &t);
//! let section = slicer.section(Cut { axis: 1, offset: 0.5, side: Side::Above });
//! assert_eq!(section.regions.len(), 1);
//! assert!((section.regions[0].area - 1.0).abs() < 1e-12);
//! ```

use crate::mesh::model::Model;
use crate::spatial::union_find::UnionFind;
use foldhash::{HashMap, HashMapExt, HashSet};
use glam::{DVec2, DVec3};
use i_overlay::core::fill_rule::FillRule;
use i_overlay::core::overlay_rule::OverlayRule;
use i_overlay::float::simplify::SimplifyShape;
use i_overlay::float::single::SingleFloatOverlay;
use std::sync::OnceLock;

/// Which side of the plane a cut looks at: its section is that of the material just beyond the
/// plane on that side, so a plane on the face between a cube and an arm sees the arm's root when
/// it looks toward the arm.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Side {
    /// Toward greater coordinates.
    Above,
    /// Toward smaller coordinates.
    Below,
}

impl Side {
    /// The unit normal's sign along the axis.
    pub fn sign(self) -> f64 {
        match self {
            Side::Above => 1.0,
            Side::Below => -1.0,
        }
    }
}

/// A plane perpendicular to `axis` (0, 1, 2 for x, y, z) at `offset`, looking toward `side`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Cut {
    pub axis: usize,
    pub offset: f64,
    pub side: Side,
}

/// The two in-plane axes (u, w) of a plane perpendicular to `axis`, ordered so that u x w points
/// along `axis`: section coordinates are then seen from the axis's positive side.
pub fn in_plane_axes(axis: usize) -> (usize, usize) {
    ((axis + 1) % 3, (axis + 2) % 3)
}

/// One connected region of a section: an outer outline and its holes.
#[derive(Clone, Debug, PartialEq)]
pub struct Region {
    /// Outline first, then holes; counterclockwise outlines, clockwise holes, in (u, w).
    pub contours: Vec<Vec<DVec2>>,
    pub area: f64,
    pub centroid: DVec2,
    /// Second moments of area about the centroid: the integrals of u², w² and u w.
    pub i_uu: f64,
    pub i_ww: f64,
    pub i_uw: f64,
}

impl Region {
    /// How thick the region is across the direction it bends most easily in: the side of the
    /// rectangle with its area and least second moment (`√(12 I_min / A)`), a square's side, a
    /// strip's thickness, 0.87 of a disc's diameter.
    ///
    /// ```
    /// use glam::DVec2;
    /// use printready_core::volume::sections::Region;
    ///
    /// // A strip 40 mm long and 2 mm thick.
    /// let (l, t) = (40.0_f64, 2.0_f64);
    /// let strip = Region {
    ///     contours: Vec::new(),
    ///     area: l * t,
    ///     centroid: DVec2::ZERO,
    ///     i_uu: t * l.powi(3) / 12.0,
    ///     i_ww: l * t.powi(3) / 12.0,
    ///     i_uw: 0.0,
    /// };
    /// assert!((strip.bending_thickness() - t).abs() < 1e-12);
    /// ```
    pub fn bending_thickness(&self) -> f64 {
        let (mean, half_gap) = ((self.i_uu + self.i_ww) / 2.0, ((self.i_uu - self.i_ww) / 2.0).hypot(self.i_uw));
        (12.0 * (mean - half_gap).max(0.0) / self.area).sqrt()
    }
}

#[derive(Clone, Debug, PartialEq)]
pub struct Section {
    pub cut: Cut,
    pub regions: Vec<Region>,
}

impl Section {
    pub fn area(&self) -> f64 {
        self.regions.iter().map(|r| r.area).sum()
    }

    /// The same regions, the cut looking toward `side`.
    pub fn looking(&self, side: Side) -> Section {
        Section { cut: Cut { side, ..self.cut }, regions: self.regions.clone() }
    }

    /// A point in section coordinates, as a point in space on the plane.
    pub fn point(&self, p: DVec2) -> DVec3 {
        let (u, w) = in_plane_axes(self.cut.axis);
        let mut out = [0.0; 3];
        out[self.cut.axis] = self.cut.offset;
        out[u] = p.x;
        out[w] = p.y;
        DVec3::from_array(out)
    }
}

/// The section of `model`'s solid surface by one plane, at print scale (`scale` millimetres a
/// model unit), the cut in millimetres: one cut where no slicer is kept.
pub fn print_section(model: &Model, scale: f64, cut: Cut) -> Section {
    let positions: Vec<DVec3> = model.positions.iter().map(|p| *p * scale).collect();
    Slicer::new(&positions, &model.solid_triangles()).section(cut)
}

/// The most face planes along each axis that [`Slicer::face_planes`] gives.
pub const MOST_FACE_PLANES: usize = 128;

/// Cuts one triangle mesh (positions and outward-facing triangles, as indices) by planes.
pub struct Slicer<'a> {
    positions: &'a [DVec3],
    triangles: &'a [[u32; 3]],
    /// A vertex this close to a plane lies on it: planes placed by arithmetic (on a grid's cell
    /// boundaries) miss a face at a round coordinate by a rounding error.
    on_plane: f64,
    /// The vertices' coordinates along each axis, sorted.
    sorted: [Vec<f64>; 3],
    /// Each vertex's piece of the mesh (the vertices joined by its triangles' edges), worked out
    /// for the first joints.
    pieces: OnceLock<Vec<u32>>,
}

/// A point where the plane crosses a mesh edge, named by the edge's vertices (lower first).
type Node = (u32, u32);

/// One cut triangle's piece of outline, from where the triangle enters the cut to where it leaves.
#[derive(Clone, Copy)]
struct Segment {
    from: Node,
    to: Node,
}

impl<'a> Slicer<'a> {
    pub fn new(positions: &'a [DVec3], triangles: &'a [[u32; 3]]) -> Self {
        let (lo, hi) =
            positions.iter().fold((DVec3::INFINITY, DVec3::NEG_INFINITY), |(lo, hi), &p| (lo.min(p), hi.max(p)));
        let on_plane = if lo.x <= hi.x { 1e-9 * (hi - lo).length() } else { 0.0 };
        let sorted = std::array::from_fn(|axis| {
            let mut along: Vec<f64> = positions.iter().map(|p| p[axis]).collect();
            along.sort_by(f64::total_cmp);
            along
        });
        Slicer { positions, triangles, on_plane, sorted, pieces: OnceLock::new() }
    }

    /// The section of the mesh by one plane, testing every triangle.
    pub fn section(&self, cut: Cut) -> Section {
        self.section_of(cut, 0..self.triangles.len())
    }

    /// Sections by many planes perpendicular to one axis: each triangle is handed only to the
    /// planes between its lowest and highest corner.
    pub fn sections(&self, axis: usize, offsets: &[f64], side: Side) -> Vec<Section> {
        offsets
            .iter()
            .zip(self.candidates(axis, offsets))
            .map(|(&offset, triangles)| self.section_of(Cut { axis, offset, side }, triangles.into_iter()))
            .collect()
    }

    /// The triangles each plane perpendicular to `axis` may cut: those between whose lowest and
    /// highest corner it lies.
    fn candidates(&self, axis: usize, offsets: &[f64]) -> Vec<Vec<usize>> {
        let mut order: Vec<usize> = (0..offsets.len()).collect();
        order.sort_by(|&a, &b| offsets[a].total_cmp(&offsets[b]));
        let sorted: Vec<f64> = order.iter().map(|&k| offsets[k]).collect();
        let mut candidates: Vec<Vec<usize>> = vec![Vec::new(); offsets.len()];
        for (t, tri) in self.triangles.iter().enumerate() {
            let h = tri.map(|v| self.positions[v as usize][axis]);
            let (lo, hi) = (h[0].min(h[1]).min(h[2]), h[0].max(h[1]).max(h[2]));
            let (lo, hi) = (lo - self.on_plane, hi + self.on_plane);
            for k in sorted.partition_point(|&o| o < lo)..sorted.partition_point(|&o| o <= hi) {
                candidates[order[k]].push(t);
            }
        }
        candidates
    }

    /// The planes perpendicular to `axis` that faces lie in, each once, in order: where more than
    /// [`MOST_FACE_PLANES`] do, those with the most face area in them. A model of blocks has a few
    /// dozen a side (the corpus at most 113, the ogre's); a scene of ten thousand prisms has two
    /// for each, and cutting them all would take minutes.
    pub fn face_planes(&self, axis: usize) -> Vec<f64> {
        let mut planes: Vec<(f64, f64)> = self
            .triangles
            .iter()
            .map(|t| t.map(|v| self.positions[v as usize]))
            .filter(|p| {
                let h = p.map(|p| p[axis]);
                h[0].max(h[1]).max(h[2]) - h[0].min(h[1]).min(h[2]) <= self.on_plane
            })
            .map(|[a, b, c]| (a[axis], 0.5 * (b - a).cross(c - a).length()))
            .collect();
        planes.sort_by(|a, b| a.0.total_cmp(&b.0));
        planes.dedup_by(|later, kept| {
            let same = later.0 - kept.0 <= self.on_plane;
            if same {
                kept.1 += later.1;
            }
            same
        });
        if planes.len() > MOST_FACE_PLANES {
            planes.sort_by(|a, b| b.1.total_cmp(&a.1));
            planes.truncate(MOST_FACE_PLANES);
            planes.sort_by(|a, b| a.0.total_cmp(&b.0));
        }
        planes.into_iter().map(|(offset, _)| offset).collect()
    }

    /// Where the material on the two sides of each plane touches: the section looking up
    /// intersected with the one looking down. On a face plane the two differ: a block standing
    /// on a wider one has its own section just above the plane and the wider one's just below,
    /// and they hold together only where those overlap. The sections are marked as looking up.
    ///
    /// They differ only in the pieces of the mesh with a vertex on the plane. Every other piece
    /// cuts the same both ways, and as a closed shell facing out it adds its own region to the
    /// section's, so the joint is the union of those pieces' section with the intersection of
    /// the touching pieces' two (`(C ∪ X) ∩ (C ∪ Y) = C ∪ (X ∩ Y)`): one large overlay, not
    /// three. The planes are cut on the cores.
    pub fn joints(&self, axis: usize, offsets: &[f64]) -> Vec<Section> {
        let pieces = self.pieces.get_or_init(|| self.vertex_pieces());
        let planes: Vec<(f64, Vec<usize>)> = offsets.iter().copied().zip(self.candidates(axis, offsets)).collect();
        crate::parallel::map(&planes, |(offset, triangles)| {
            let cut = Cut { axis, offset: *offset, side: Side::Above };
            let on_plane = |v: u32| (self.positions[v as usize][axis] - offset).abs() <= self.on_plane;
            let touching: HashSet<u32> = triangles
                .iter()
                .flat_map(|&t| self.triangles[t])
                .filter(|&v| on_plane(v))
                .map(|v| pieces[v as usize])
                .collect();
            let (near, apart): (Vec<usize>, Vec<usize>) =
                triangles.iter().partition(|&&t| touching.contains(&pieces[self.triangles[t][0] as usize]));
            if near.is_empty() {
                return self.section_of(cut, apart.into_iter());
            }
            let both_ways = self.outlines(cut, apart.into_iter());
            let up = self.outlines(cut, near.iter().copied());
            let down = self.outlines(Cut { side: Side::Below, ..cut }, near.into_iter());
            let touching_both: Vec<Vec<[f64; 2]>> =
                up.overlay(&down, OverlayRule::Intersect, FillRule::NonZero).into_iter().flatten().collect();
            Section { cut, regions: regions(both_ways.overlay(&touching_both, OverlayRule::Union, FillRule::NonZero)) }
        })
    }

    /// Each vertex's piece of the mesh, numbered from 0.
    fn vertex_pieces(&self) -> Vec<u32> {
        let mut sets = UnionFind::new(self.positions.len());
        for &[a, b, c] in self.triangles {
            sets.union(a as usize, b as usize);
            sets.union(a as usize, c as usize);
        }
        let (pieces, _) = sets.numbered(0..self.positions.len());
        pieces.into_iter().map(|p| p as u32).collect()
    }

    fn section_of(&self, cut: Cut, triangles: impl Iterator<Item = usize>) -> Section {
        Section { cut, regions: regions(self.outlines(cut, triangles).simplify_shape(FillRule::NonZero)) }
    }

    /// Whether a vertex lies above the plane moved a hair toward the side the cut looks at.
    fn above(&self, v: u32, cut: Cut) -> bool {
        let h = self.positions[v as usize][cut.axis] - cut.offset;
        match cut.side {
            Side::Above => h > self.on_plane,
            Side::Below => h >= -self.on_plane,
        }
    }

    /// Whether some vertex lies on the plane, so that the cuts looking either way differ.
    pub fn touches_vertex(&self, axis: usize, offset: f64) -> bool {
        let along = &self.sorted[axis];
        along.get(along.partition_point(|&x| x < offset - self.on_plane)).is_some_and(|&x| x <= offset + self.on_plane)
    }

    fn crossing(&self, (a, b): Node, cut: Cut) -> [f64; 2] {
        let (pa, pb) = (self.positions[a as usize], self.positions[b as usize]);
        let t = (cut.offset - pa[cut.axis]) / (pb[cut.axis] - pa[cut.axis]);
        let p = pa + (pb - pa) * t.clamp(0.0, 1.0);
        let (u, w) = in_plane_axes(cut.axis);
        [p[u], p[w]]
    }

    /// The closed outlines of the cut, as polygons in section coordinates. An open run (a mesh
    /// with holes) is closed by a straight line from its end back to its start.
    fn outlines(&self, cut: Cut, triangles: impl Iterator<Item = usize>) -> Vec<Vec<[f64; 2]>> {
        let mut segments = Vec::new();
        for t in triangles {
            let tri = self.triangles[t];
            let above = tri.map(|v| self.above(v, cut));
            if above[0] == above[1] && above[1] == above[2] {
                continue;
            }
            // Going round the triangle (counterclockwise seen from outside), the outline of the
            // section runs from the edge that leaves the far side to the edge that returns to it:
            // that keeps the material on its left seen from the positive side of the axis.
            let edge = |k: usize| {
                let (a, b) = (tri[k], tri[(k + 1) % 3]);
                (a.min(b), a.max(b))
            };
            let leaving = (0..3).find(|&k| above[k] && !above[(k + 1) % 3]).map(edge);
            let returning = (0..3).find(|&k| !above[k] && above[(k + 1) % 3]).map(edge);
            let (Some(from), Some(to)) = (leaving, returning) else { continue };
            segments.push(Segment { from, to });
        }
        let mut outgoing: HashMap<Node, Vec<usize>> = HashMap::with_capacity(segments.len());
        for (s, seg) in segments.iter().enumerate() {
            outgoing.entry(seg.from).or_default().push(s);
        }
        let point = |n: Node| DVec2::from(self.crossing(n, cut));
        let mut used = vec![false; segments.len()];
        let mut contours = Vec::new();
        for start in 0..segments.len() {
            if used[start] {
                continue;
            }
            used[start] = true;
            let mut contour = vec![self.crossing(segments[start].from, cut)];
            let mut current = start;
            loop {
                let seg = segments[current];
                if seg.to == segments[start].from {
                    break;
                }
                contour.push(self.crossing(seg.to, cut));
                let heading = point(seg.to) - point(seg.from);
                let next =
                    outgoing.get(&seg.to).into_iter().flatten().copied().filter(|&s| !used[s]).max_by(|&a, &b| {
                        let turn = |s: usize| right_turn(heading, point(segments[s].to) - point(segments[s].from));
                        turn(a).total_cmp(&turn(b))
                    });
                let Some(next) = next else { break };
                used[next] = true;
                current = next;
            }
            if contour.len() >= 3 {
                contours.push(contour);
            }
        }
        contours
    }
}

/// How far `next` turns clockwise from `heading`, in (-pi, pi]: larger is further right.
fn right_turn(heading: DVec2, next: DVec2) -> f64 {
    -heading.perp_dot(next).atan2(heading.dot(next))
}

/// The regions of the shapes an overlay gives (each an outline and its holes); those of no area
/// left out.
fn regions(shapes: Vec<Vec<Vec<[f64; 2]>>>) -> Vec<Region> {
    shapes
        .into_iter()
        .filter_map(|shape| region(shape.into_iter().map(|c| c.into_iter().map(DVec2::from).collect()).collect()))
        .collect()
}

/// Area, centroid and second moments of a polygon with holes (any orientation of the outline;
/// holes run the other way, as `i_overlay` returns them).
fn region(contours: Vec<Vec<DVec2>>) -> Option<Region> {
    // Integrals over the polygon of 1, u, w, u², w², u w by the shoelace sums of Green's theorem.
    let mut sums = [0.0f64; 6];
    for contour in &contours {
        for (k, &a) in contour.iter().enumerate() {
            let b = contour[(k + 1) % contour.len()];
            let cross = a.perp_dot(b);
            sums[0] += cross / 2.0;
            sums[1] += cross * (a.x + b.x) / 6.0;
            sums[2] += cross * (a.y + b.y) / 6.0;
            sums[3] += cross * (a.x * a.x + a.x * b.x + b.x * b.x) / 12.0;
            sums[4] += cross * (a.y * a.y + a.y * b.y + b.y * b.y) / 12.0;
            sums[5] += cross * (a.x * b.y + 2.0 * a.x * a.y + 2.0 * b.x * b.y + b.x * a.y) / 24.0;
        }
    }
    let sign = sums[0].signum();
    let [area, su, sw, suu, sww, suw] = sums.map(|s| s * sign);
    if area <= 0.0 {
        return None;
    }
    let centroid = DVec2::new(su / area, sw / area);
    Some(Region {
        contours,
        area,
        centroid,
        i_uu: suu - area * centroid.x * centroid.x,
        i_ww: sww - area * centroid.y * centroid.y,
        i_uw: suw - area * centroid.x * centroid.y,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_rectangles_second_moments_are_the_textbook_ones() {
        let r = region(vec![vec![
            DVec2::new(1.0, 2.0),
            DVec2::new(4.0, 2.0),
            DVec2::new(4.0, 10.0),
            DVec2::new(1.0, 10.0),
        ]])
        .unwrap();
        assert!((r.area - 24.0).abs() < 1e-12);
        assert!((r.centroid - DVec2::new(2.5, 6.0)).length() < 1e-12);
        // b h³ / 12 about each centroidal axis, and no product for a symmetric section.
        assert!((r.i_uu - 8.0 * 27.0 / 12.0).abs() < 1e-9);
        assert!((r.i_ww - 3.0 * 512.0 / 12.0).abs() < 1e-9);
        assert!(r.i_uw.abs() < 1e-9);
    }

    #[test]
    fn a_right_triangles_product_moment() {
        // Legs b along u and h along w: I_uw about the centroid is -b² h² / 72.
        let r = region(vec![vec![DVec2::ZERO, DVec2::new(3.0, 0.0), DVec2::new(0.0, 6.0)]]).unwrap();
        assert!((r.i_uw + 9.0 * 36.0 / 72.0).abs() < 1e-9, "{}", r.i_uw);
    }

    #[test]
    fn past_the_most_face_planes_those_with_the_most_face_area_are_cut() {
        // Flat squares one above another: 100 of side 1, then 100 of side 2.
        let mut positions = Vec::new();
        let mut triangles = Vec::new();
        for i in 0..200u32 {
            let (y, side) = (f64::from(i), if i < 100 { 1.0 } else { 2.0 });
            let base = positions.len() as u32;
            positions.extend([[0.0, 0.0], [side, 0.0], [side, side], [0.0, side]].map(|[x, z]| DVec3::new(x, y, z)));
            triangles.extend([[base, base + 1, base + 2], [base, base + 2, base + 3]]);
        }
        let planes = Slicer::new(&positions, &triangles).face_planes(1);
        assert_eq!(planes.len(), MOST_FACE_PLANES);
        assert!(planes.windows(2).all(|w| w[0] < w[1]), "in order");
        assert!((100..200).all(|y| planes.contains(&f64::from(y))), "every larger square's plane is cut");
        assert!(Slicer::new(&positions, &triangles).face_planes(0).is_empty(), "no face is upright");
    }

    /// A box's twelve triangles facing out, its corners numbered x + 2 y + 4 z.
    const CUBE: [[u32; 3]; 12] = [
        [0, 2, 1],
        [1, 2, 3],
        [4, 5, 6],
        [5, 7, 6],
        [0, 1, 4],
        [1, 5, 4],
        [2, 6, 3],
        [3, 6, 7],
        [0, 4, 2],
        [2, 4, 6],
        [1, 3, 5],
        [3, 7, 5],
    ];

    /// Boxes from their lowest corner and size.
    fn boxes(list: &[([i32; 3], [i32; 3])]) -> (Vec<DVec3>, Vec<[u32; 3]>) {
        let (mut positions, mut triangles) = (Vec::new(), Vec::new());
        for &(lo, size) in list {
            let base = positions.len() as u32;
            positions.extend(
                (0..8).map(|i| DVec3::from_array([0, 1, 2].map(|a| f64::from(lo[a] + size[a] * ((i >> a) & 1))))),
            );
            triangles.extend(CUBE.map(|t| t.map(|c| base + c)));
        }
        (positions, triangles)
    }

    /// Area and polar second moment of a section's regions.
    fn measures(regions: &[Region]) -> (f64, f64) {
        regions.iter().fold((0.0, 0.0), |(a, i), r| {
            let d = r.centroid.length_squared() * r.area;
            (a + r.area, i + r.i_uu + r.i_ww + d)
        })
    }

    proptest::proptest! {
        /// The joint, made from the touching pieces alone, is the whole section looking up
        /// intersected with the whole section looking down.
        #[test]
        fn a_joint_is_where_the_sections_looking_up_and_down_overlap(
            list in proptest::collection::vec(
                (proptest::array::uniform3(0i32..4), proptest::array::uniform3(1i32..4)), 1..6)
        ) {
            let (positions, triangles) = boxes(&list);
            let slicer = Slicer::new(&positions, &triangles);
            let outlines = |s: &Section| -> Vec<Vec<[f64; 2]>> {
                s.regions.iter().flat_map(|r| &r.contours).map(|c| c.iter().map(|p| p.to_array()).collect()).collect()
            };
            for axis in 0..3 {
                let planes = slicer.face_planes(axis);
                let above = slicer.sections(axis, &planes, Side::Above);
                let below = slicer.sections(axis, &planes, Side::Below);
                for ((joint, above), below) in slicer.joints(axis, &planes).iter().zip(&above).zip(&below) {
                    let overlap = regions(outlines(above).overlay(&outlines(below), OverlayRule::Intersect, FillRule::NonZero));
                    let ((area, moment), (expected_area, expected_moment)) = (measures(&joint.regions), measures(&overlap));
                    proptest::prop_assert!((area - expected_area).abs() < 1e-9, "{:?}: {area} against {expected_area}", joint.cut);
                    proptest::prop_assert!((moment - expected_moment).abs() < 1e-7 * expected_moment.max(1.0));
                }
            }
        }
    }

    #[test]
    fn right_turns_rank_above_left_turns() {
        let east = DVec2::X;
        assert!(right_turn(east, -DVec2::Y) > right_turn(east, DVec2::X));
        assert!(right_turn(east, DVec2::X) > right_turn(east, DVec2::Y));
    }
}
