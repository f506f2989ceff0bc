//! Connectedness: is the model one piece that touches the build plate?
//!
//! Two levels, both reported (DESIGN.md). As modelled (the thesis's method): components by shared
//! welded vertices, joined into groups by exact triangle contacts and containment. As printed: the
//! face-connected pieces of the solid at print scale; pieces that meet only along an edge or at a
//! point come out of the printer separate, and each such place is a weak joint; so is a neck
//! thinner than the minimum feature: a place where eroding the solid by half the minimum feature
//! splits a piece in two. (The thickness field flags every thin place, wedge tips and plate rims
//! too; only a thin place that holds two thick parts together is a joint.)

use crate::mesh::model::Model;
use crate::numbers::{round_point, round_to};
use crate::profile::PrintProfile;
use crate::spatial::bvh::TriangleTree;
use crate::spatial::contact::{ContactKind, triangle_contact};
use crate::spatial::union_find::UnionFind;
use crate::volume::runs::RowRuns;
use crate::volume::solid::{Cell, Solid, winding_number};
use glam::DVec3;
use rstar::{AABB, RTree, primitives::GeomWithData, primitives::Rectangle};
use serde::Serialize;
use std::collections::BTreeMap;

/// Two components that touch, by component index; for `inside`, `a` lies inside `b`.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Contact {
    pub a: usize,
    pub b: usize,
    pub kind: ContactKind,
}

/// Where printed pieces hold together by too little.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum WeakJointKind {
    Edge,
    Point,
    Neck,
}

#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct WeakJoint {
    pub kind: WeakJointKind,
    /// Millimetres at print scale, the file's axes.
    pub position_mm: [f64; 3],
}

/// One piece as printed; the list has the pieces on the plate first, each part largest first.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Group {
    pub triangles: usize,
    pub floating: bool,
    pub centroid_mm: [f64; 3],
    /// The longest side of the box around it, millimetres at print scale: how big it looks.
    pub extent_mm: f64,
}

/// The connectedness report.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Connectedness {
    pub approved: bool,
    pub components: usize,
    pub groups_modelled: usize,
    pub groups: usize,
    pub floating_groups: usize,
    pub weak_joints: Vec<WeakJoint>,
    pub contacts: Vec<Contact>,
    pub group_list: Vec<Group>,
    pub solid_cell_mm: f64,
    /// The printed group of each triangle (index into `group_list`), for colouring; `None` for a
    /// triangle with no solid beside it (a sheet, or a part thinner than a cell).
    #[serde(skip)]
    pub triangle_group: Vec<Option<u32>>,
}

/// Runs both levels of the analysis.
pub fn analyse(model: &Model, solid: &Solid, profile: &PrintProfile) -> Connectedness {
    let modelled = as_modelled(model);
    // Fragments smaller than the minimum feature (two nozzle widths across) are slivers of
    // rasterisation or of parts too thin to print, not pieces a child would find on the plate.
    let min_cells = ((profile.min_feature_mm() / solid.cell_mm).powi(3).ceil() as usize).max(1);
    let pieces = Pieces::of(solid, min_cells, profile.floor_tolerance_mm);
    let to_file_mm = |p: DVec3| model.up.to_file(p).to_array();

    let triangle_group = triangle_pieces(model, solid, &pieces);
    let group_list: Vec<Group> = (0..pieces.count)
        .map(|p| Group {
            triangles: triangle_group.iter().filter(|g| **g == Some(p as u32)).count(),
            floating: pieces.floating[p],
            centroid_mm: round_point(to_file_mm(pieces.centroid[p])),
            extent_mm: round_to(pieces.extent_mm[p], 1e-3),
        })
        .collect();
    let contacts_between_pieces = pieces.joints.values().map(|(kind, sum, n)| (*kind, *sum / *n as f64));
    let necks = necks(solid, &pieces, profile.nozzle_mm, min_cells).into_iter().map(|at| (WeakJointKind::Neck, at));
    let weak_joints: Vec<WeakJoint> = contacts_between_pieces
        .chain(necks)
        .map(|(kind, at)| WeakJoint { kind, position_mm: round_point(to_file_mm(at)) })
        .collect();
    let groups = pieces.count;
    let floating_groups = pieces.floating.iter().filter(|f| **f).count();
    Connectedness {
        approved: groups == 1 && weak_joints.is_empty(),
        components: modelled.components,
        groups_modelled: modelled.groups,
        groups,
        floating_groups,
        weak_joints,
        contacts: modelled.contacts,
        group_list,
        solid_cell_mm: solid.cell_mm,
        triangle_group,
    }
}

/// The first level, the thesis's: needs no solid, so the app can show it within a frame.
#[derive(Clone, Debug, PartialEq)]
pub struct AsModelled {
    pub components: usize,
    pub contacts: Vec<Contact>,
    /// Components joined by any contact or containment.
    pub groups: usize,
}

pub fn as_modelled(model: &Model) -> AsModelled {
    let (component_of, components) = vertex_components(model);
    let contacts = contacts(model, &component_of, components);
    let mut groups = UnionFind::new(components);
    for c in &contacts {
        groups.union(c.a, c.b);
    }
    AsModelled { components, groups: groups.count(), contacts }
}

/// Components by shared welded vertices: the component of each triangle, and how many.
pub fn vertex_components(model: &Model) -> (Vec<usize>, usize) {
    let mut uf = UnionFind::new(model.positions.len());
    for t in &model.triangles {
        uf.union(t.vertices[0] as usize, t.vertices[1] as usize);
        uf.union(t.vertices[0] as usize, t.vertices[2] as usize);
    }
    uf.numbered(model.triangles.iter().map(|t| t.vertices[0] as usize))
}

/// Each component's triangles in a tree of their own, and the components' boxes in one more, so
/// contacts are only looked for where two components' boxes overlap.
struct ComponentGeometry {
    boxes: Vec<(DVec3, DVec3)>,
    trees: Vec<TriangleTree>,
    /// Triangles that bound the solid (sheets left out), for containment.
    solid: Vec<Vec<[DVec3; 3]>>,
    /// A vertex of each component.
    probe: Vec<DVec3>,
    box_tree: RTree<GeomWithData<Rectangle<[f64; 3]>, usize>>,
}

impl ComponentGeometry {
    fn new(model: &Model, component_of: &[usize], components: usize) -> Self {
        let (lo, hi) = model.bounds();
        // Boxes grow by a hair so touching triangles' boxes overlap despite rounding.
        let pad = (hi - lo).length() * 1e-9;
        let mut all: Vec<Vec<[DVec3; 3]>> = vec![Vec::new(); components];
        let mut solid: Vec<Vec<[DVec3; 3]>> = vec![Vec::new(); components];
        for (t, tri) in model.triangles.iter().enumerate() {
            let corners = tri.vertices.map(|v| model.positions[v as usize]);
            all[component_of[t]].push(corners);
            if !tri.sheet {
                solid[component_of[t]].push(corners);
            }
        }
        let boxes: Vec<(DVec3, DVec3)> = all
            .iter()
            .map(|tris| {
                let corners = tris.iter().flatten();
                let lo = corners.clone().fold(DVec3::INFINITY, |a, p| a.min(*p)) - pad;
                (lo, corners.fold(DVec3::NEG_INFINITY, |a, p| a.max(*p)) + pad)
            })
            .collect();
        let probe = all.iter().map(|tris| tris[0][0]).collect();
        let box_tree = RTree::bulk_load(
            boxes
                .iter()
                .enumerate()
                .map(|(c, (lo, hi))| GeomWithData::new(Rectangle::from_corners(lo.to_array(), hi.to_array()), c))
                .collect(),
        );
        let trees = all.into_iter().map(|tris| TriangleTree::new(tris, pad)).collect();
        ComponentGeometry { boxes, trees, solid, probe, box_tree }
    }

    /// Components whose boxes overlap component `c`'s.
    fn overlapping(&self, c: usize) -> impl Iterator<Item = usize> + '_ {
        let (lo, hi) = self.boxes[c];
        self.box_tree.locate_in_envelope_intersecting(AABB::from_corners(lo.to_array(), hi.to_array())).map(|b| b.data)
    }

    /// The strongest contact between components `a` and `b`, searching only where their boxes meet.
    fn contact(&self, a: usize, b: usize) -> Option<ContactKind> {
        let (lo, hi) = (self.boxes[a].0.max(self.boxes[b].0), self.boxes[a].1.min(self.boxes[b].1));
        let mut strongest = None;
        for t in self.trees[a].near(lo, hi) {
            let tri = &self.trees[a].triangles[t];
            let (tlo, thi) = (tri[0].min(tri[1]).min(tri[2]), tri[0].max(tri[1]).max(tri[2]));
            for u in self.trees[b].near(tlo.max(lo), thi.min(hi)) {
                if let Some(kind) = triangle_contact(tri, &self.trees[b].triangles[u]) {
                    strongest = strongest.max(Some(kind));
                    if kind == ContactKind::Overlap {
                        return strongest;
                    }
                }
            }
        }
        strongest
    }
}

/// Contacts between components: exact triangle tests where their boxes overlap, and containment
/// (one point tested by the winding number) where one box holds another without a contact.
fn contacts(model: &Model, component_of: &[usize], components: usize) -> Vec<Contact> {
    let geometry = ComponentGeometry::new(model, component_of, components);
    let mut list = Vec::new();
    for a in 0..components {
        for b in geometry.overlapping(a).filter(|&b| b > a) {
            if let Some(kind) = geometry.contact(a, b) {
                list.push(Contact { a, b, kind });
                continue;
            }
            let holds = |(ol, oh): (DVec3, DVec3), (il, ih): (DVec3, DVec3)| il.cmpge(ol).all() && ih.cmple(oh).all();
            for (inner, outer) in [(a, b), (b, a)] {
                let inside = holds(geometry.boxes[outer], geometry.boxes[inner])
                    && winding_number(&geometry.solid[outer], geometry.probe[inner]).abs() >= 0.5;
                if inside {
                    list.push(Contact { a: inner, b: outer, kind: ContactKind::Inside });
                }
            }
        }
    }
    list.sort_by_key(|c| (c.a.min(c.b), c.a.max(c.b)));
    list
}

/// The face-connected pieces of the solid, those on the plate first, with the weak joints between them.
struct Pieces<'a> {
    count: usize,
    /// The solid's cells as runs, and the piece of each run (`u32::MAX` for a fragment too small
    /// to count).
    runs: &'a RowRuns,
    run_piece: Vec<u32>,
    /// No cell within the floor tolerance of the lowest piece's lowest cell.
    floating: Vec<bool>,
    centroid: Vec<DVec3>,
    /// The longest side of the box around its cells, millimetres.
    extent_mm: Vec<f64>,
    /// Per pair of pieces: the joint's kind, the sum of its contact points and their number.
    joints: BTreeMap<(u32, u32), (WeakJointKind, DVec3, usize)>,
}

/// Index offsets to the 6 face neighbours of a cell. Filled cells never touch the grid's edge (it
/// has a margin of empty cells), so a filled cell's neighbours are always in the grid.
fn face_offsets(solid: &Solid) -> [isize; 6] {
    let [x, y, _] = solid.dims.map(|d| d as isize);
    [1, -1, x, -x, x * y, -x * y]
}

/// Half of the 20 neighbours that share only an edge or a corner (each pair of cells is then seen
/// once), as steps along x, y and z, with the kind of joint they make.
fn diagonal_steps() -> impl Iterator<Item = ([isize; 3], WeakJointKind)> {
    (0..27)
        .map(|k| [k % 3 - 1, (k / 3) % 3 - 1, k / 9 - 1])
        .filter(|d: &[isize; 3]| d.iter().filter(|&&v| v != 0).count() >= 2 && d.iter().find(|&&v| v != 0) == Some(&1))
        .map(|d| (d, if d.iter().all(|&v| v != 0) { WeakJointKind::Point } else { WeakJointKind::Edge }))
}

fn step(n: usize, offset: isize) -> usize {
    n.wrapping_add_signed(offset)
}

impl Pieces<'_> {
    fn of(solid: &Solid, min_cells: usize, floor_tolerance_mm: f64) -> Pieces<'_> {
        let runs = solid.runs();
        let (component, components) = runs.components();
        let (mut sizes, mut lowest_cell) = (vec![0; components], vec![usize::MAX; components]);
        for (j, _, first, row) in runs.each_row() {
            for (n, [s, e]) in row.iter().enumerate() {
                sizes[component[first + n]] += (e - s) as usize;
                lowest_cell[component[first + n]] = lowest_cell[component[first + n]].min(j);
            }
        }
        // Those on the plate first (the main piece is one that stands there), largest first; of
        // equal ones the lowest, then the first found, so the order is the same on every run.
        let mut order: Vec<usize> = (0..components).filter(|&p| sizes[p] >= min_cells).collect();
        let floor = order.iter().map(|&p| lowest_cell[p]).min().unwrap_or(0);
        let floats = |p: usize| (lowest_cell[p] - floor) as f64 * solid.cell_mm > floor_tolerance_mm;
        order.sort_by_key(|&p| (floats(p), std::cmp::Reverse(sizes[p]), lowest_cell[p]));
        let mut rank = vec![u32::MAX; components];
        for (r, &p) in order.iter().enumerate() {
            rank[p] = r as u32;
        }
        let run_piece: Vec<u32> = component.iter().map(|&c| rank[c]).collect();

        let count = order.len();
        let floating = order.iter().map(|&p| floats(p)).collect();
        let mut sum = vec![DVec3::ZERO; count];
        let mut cells = vec![0usize; count];
        let mut boxes = vec![(DVec3::INFINITY, DVec3::NEG_INFINITY); count];
        // Per pair of pieces, the sum and number of the points where they meet along an edge,
        // and the same where they meet at a corner: a pair that meets along an edge is an edge
        // joint, one meeting at corners only a point joint.
        let mut meetings: BTreeMap<(u32, u32), [(DVec3, usize); 2]> = BTreeMap::new();
        let diagonals: Vec<_> = diagonal_steps().collect();
        let c = solid.cell_mm;
        for (j, k, first, row) in runs.each_row() {
            for (n, &[s, e]) in row.iter().enumerate() {
                let p = run_piece[first + n];
                if p == u32::MAX {
                    continue;
                }
                let length = (e - s) as usize;
                let (start, end) = (solid.centre([s as usize, j, k]), solid.centre([e as usize - 1, j, k]));
                sum[p as usize] += (start + end) / 2.0 * length as f64;
                cells[p as usize] += length;
                let (lo, hi) = &mut boxes[p as usize];
                (*lo, *hi) = (lo.min(start), hi.max(end));
                for &([dx, dj, dk], kind) in &diagonals {
                    let Some(other_row) = runs.row_index(j as isize + dj, k as isize + dk) else { continue };
                    let (other_first, others) = runs.row(other_row);
                    for (m, &[os, oe]) in others.iter().enumerate() {
                        let q = run_piece[other_first + m];
                        // The cells i of this run whose neighbour i + dx is in the other run.
                        let (from, to) =
                            (i64::from(s).max(i64::from(os) - dx as i64), i64::from(e).min(i64::from(oe) - dx as i64));
                        if q == u32::MAX || q == p || from >= to {
                            continue;
                        }
                        let pairs = (to - from) as usize;
                        // The points halfway between each cell and its neighbour, summed.
                        let half_step = DVec3::new(dx as f64, dj as f64, dk as f64) * c / 2.0;
                        let middle =
                            (solid.centre([from as usize, j, k]) + solid.centre([to as usize - 1, j, k])) / 2.0;
                        let entry = meetings.entry((p.min(q), p.max(q))).or_default();
                        let at = &mut entry[usize::from(kind == WeakJointKind::Point)];
                        at.0 += (middle + half_step) * pairs as f64;
                        at.1 += pairs;
                    }
                }
            }
        }
        let joints = meetings
            .into_iter()
            .map(|(pair, [edge, point])| {
                let (kind, (at, n)) =
                    if edge.1 > 0 { (WeakJointKind::Edge, edge) } else { (WeakJointKind::Point, point) };
                (pair, (kind, at, n))
            })
            .collect();
        let centroid = (0..count).map(|p| sum[p] / cells[p] as f64).collect();
        // Cell centres span one cell less than the cells do.
        let extent_mm = boxes.iter().map(|(lo, hi)| (*hi - *lo).max_element() + solid.cell_mm).collect();
        Pieces { count, runs, run_piece, floating, centroid, extent_mm, joints }
    }

    /// The piece of `cell`, if it is in one.
    fn at(&self, cell: Cell) -> Option<u32> {
        self.runs.find(cell).map(|r| self.run_piece[r]).filter(|&p| p != u32::MAX)
    }
}

/// Necks: erode the solid by half the minimum feature (one nozzle width); where a piece falls
/// apart into several pieces of printable size, the places their regrowth fronts meet again are
/// the necks that held them.
fn necks(solid: &Solid, pieces: &Pieces, nozzle_mm: f64, min_cells: usize) -> Vec<DVec3> {
    let steps = ((nozzle_mm / solid.cell_mm).round() as usize).max(1);
    let in_pieces = pieces.runs.only(|r| pieces.run_piece[r] != u32::MAX);
    let mut eroded = in_pieces.clone();
    for _ in 0..steps {
        eroded = eroded.eroded();
    }
    // The eroded cores; those too small to print are dropped.
    let (core_of_run, cores) = eroded.components();
    let mut size = vec![0; cores];
    let mut piece = vec![u32::MAX; cores];
    for (j, k, first, row) in eroded.each_row() {
        for (n, &[s, e]) in row.iter().enumerate() {
            size[core_of_run[first + n]] += (e - s) as usize;
            piece[core_of_run[first + n]] = pieces.at([s as usize, j, k]).unwrap_or(u32::MAX);
        }
    }
    let printable = |core: usize| size[core] >= min_cells;
    let mut cores_in_piece = vec![0; pieces.count];
    (0..cores).filter(|&core| printable(core)).for_each(|core| cores_in_piece[piece[core] as usize] += 1);
    // Regrowth within a piece meets another front only where the piece has two cores or more.
    if cores_in_piece.iter().all(|&n| n < 2) {
        return Vec::new();
    }

    // Regrow every core through its piece breadth-first, cell by cell; fronts of different cores
    // meet at necks.
    let faces = face_offsets(solid);
    let mut in_piece = vec![false; solid.cell_count()];
    let mut core = vec![u32::MAX; solid.cell_count()];
    let mut queue = std::collections::VecDeque::new();
    for (j, k, _, row) in in_pieces.each_row() {
        for &[s, e] in row {
            let n = solid.index([s as usize, j, k]);
            in_piece[n..n + (e - s) as usize].fill(true);
        }
    }
    for (j, k, first, row) in eroded.each_row() {
        for (m, &[s, e]) in row.iter().enumerate() {
            if printable(core_of_run[first + m]) {
                let n = solid.index([s as usize, j, k]);
                core[n..n + (e - s) as usize].fill(core_of_run[first + m] as u32);
                queue.extend(n..n + (e - s) as usize);
            }
        }
    }
    let mut meetings: BTreeMap<(u32, u32), (DVec3, usize)> = BTreeMap::new();
    while let Some(n) = queue.pop_front() {
        for &o in &faces {
            let m = step(n, o);
            if !in_piece[m] {
                continue;
            }
            if core[m] == u32::MAX {
                core[m] = core[n];
                queue.push_back(m);
            } else if core[m] != core[n] {
                let entry = meetings.entry((core[n].min(core[m]), core[n].max(core[m]))).or_insert((DVec3::ZERO, 0));
                entry.0 += (solid.centre(solid.cell_at(n)) + solid.centre(solid.cell_at(m))) / 2.0;
                entry.1 += 1;
            }
        }
    }
    meetings.values().map(|(sum, n)| *sum / *n as f64).collect()
}

/// The printed piece of each triangle: the one holding the solid just inside its centre.
fn triangle_pieces(model: &Model, solid: &Solid, pieces: &Pieces) -> Vec<Option<u32>> {
    model
        .triangles
        .iter()
        .map(|t| {
            let [a, b, c] = t.vertices.map(|v| model.positions[v as usize] * solid.scale);
            let centre = (a + b + c) / 3.0;
            let inward = -(b - a).cross(c - a).normalize_or_zero() * solid.cell_mm * 0.5;
            let candidates = [centre + inward, centre, centre - inward];
            let near = [DVec3::X, DVec3::NEG_X, DVec3::Y, DVec3::NEG_Y, DVec3::Z, DVec3::NEG_Z]
                .map(|d| centre + d * solid.cell_mm);
            candidates.iter().chain(&near).filter_map(|&p| solid.cell_of(p)).find_map(|c| pieces.at(c))
        })
        .collect()
}
