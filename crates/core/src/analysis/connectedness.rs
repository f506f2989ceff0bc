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
use crate::volume::solid::{Solid, winding_number};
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
struct Pieces {
    count: usize,
    /// The piece of each cell, `u32::MAX` where empty.
    label: Vec<u32>,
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

/// Index offsets to half of the 20 neighbours that share only an edge or a corner (each pair of
/// cells is then seen once), with the kind of joint they make.
fn diagonal_offsets(solid: &Solid) -> Vec<(isize, WeakJointKind)> {
    let [x, y, _] = solid.dims.map(|d| d as isize);
    (0..27)
        .map(|k| [k % 3 - 1, (k / 3) % 3 - 1, k / 9 - 1])
        .filter(|d: &[isize; 3]| d.iter().filter(|&&v| v != 0).count() >= 2 && d.iter().find(|&&v| v != 0) == Some(&1))
        .map(|d| {
            let kind = if d.iter().all(|&v| v != 0) { WeakJointKind::Point } else { WeakJointKind::Edge };
            (d[0] + d[1] * x + d[2] * x * y, kind)
        })
        .collect()
}

fn step(n: usize, offset: isize) -> usize {
    n.wrapping_add_signed(offset)
}

impl Pieces {
    fn of(solid: &Solid, min_cells: usize, floor_tolerance_mm: f64) -> Pieces {
        let faces = face_offsets(solid);
        let filled = solid.filled_indices();
        let mut label = vec![u32::MAX; solid.cell_count()];
        let mut is_filled = vec![false; solid.cell_count()];
        filled.iter().for_each(|&n| is_filled[n] = true);
        let (mut sizes, mut lowest_cell) = (Vec::new(), Vec::new());
        let mut stack = Vec::new();
        for &start in &filled {
            if label[start] != u32::MAX {
                continue;
            }
            let piece = sizes.len() as u32;
            label[start] = piece;
            stack.push(start);
            let (mut size, mut lowest) = (0, usize::MAX);
            while let Some(n) = stack.pop() {
                size += 1;
                lowest = lowest.min(solid.cell_at(n)[1]);
                for &o in &faces {
                    let m = step(n, o);
                    if is_filled[m] && label[m] == u32::MAX {
                        label[m] = piece;
                        stack.push(m);
                    }
                }
            }
            sizes.push(size);
            lowest_cell.push(lowest);
        }
        // Those on the plate first (the main piece is one that stands there), largest first; of
        // equal ones the lowest, then the first found, so the order is the same on every run.
        let mut order: Vec<usize> = (0..sizes.len()).filter(|&p| sizes[p] >= min_cells).collect();
        let floor = order.iter().map(|&p| lowest_cell[p]).min().unwrap_or(0);
        let floats = |p: usize| (lowest_cell[p] - floor) as f64 * solid.cell_mm > floor_tolerance_mm;
        order.sort_by_key(|&p| (floats(p), std::cmp::Reverse(sizes[p]), lowest_cell[p]));
        let mut rank = vec![u32::MAX; sizes.len()];
        for (r, &p) in order.iter().enumerate() {
            rank[p] = r as u32;
        }
        filled.iter().for_each(|&n| label[n] = rank[label[n] as usize]);

        let count = order.len();
        let floating = order.iter().map(|&p| floats(p)).collect();
        let mut sum = vec![DVec3::ZERO; count];
        let mut cells = vec![0usize; count];
        let mut boxes = vec![(DVec3::INFINITY, DVec3::NEG_INFINITY); count];
        let mut joints = BTreeMap::new();
        let diagonals = diagonal_offsets(solid);
        for &n in &filled {
            let p = label[n];
            if p == u32::MAX {
                continue;
            }
            let centre = solid.centre(solid.cell_at(n));
            sum[p as usize] += centre;
            cells[p as usize] += 1;
            let (lo, hi) = &mut boxes[p as usize];
            (*lo, *hi) = (lo.min(centre), hi.max(centre));
            for &(o, kind) in &diagonals {
                let m = step(n, o);
                let q = label[m];
                if q == u32::MAX || q == p {
                    continue;
                }
                let at = (centre + solid.centre(solid.cell_at(m))) / 2.0;
                let entry = joints.entry((p.min(q), p.max(q))).or_insert((kind, DVec3::ZERO, 0));
                if kind == WeakJointKind::Edge && entry.0 == WeakJointKind::Point {
                    *entry = (kind, DVec3::ZERO, 0);
                }
                if entry.0 == kind {
                    entry.1 += at;
                    entry.2 += 1;
                }
            }
        }
        let centroid = (0..count).map(|p| sum[p] / cells[p] as f64).collect();
        // Cell centres span one cell less than the cells do.
        let extent_mm = boxes.iter().map(|(lo, hi)| (*hi - *lo).max_element() + solid.cell_mm).collect();
        Pieces { count, label, floating, centroid, extent_mm, joints }
    }
}

/// Necks: erode the solid by half the minimum feature (one nozzle width); where a piece falls
/// apart into several pieces of printable size, the places their regrowth fronts meet again are
/// the necks that held them.
fn necks(solid: &Solid, pieces: &Pieces, nozzle_mm: f64, min_cells: usize) -> Vec<DVec3> {
    let faces = face_offsets(solid);
    let steps = ((nozzle_mm / solid.cell_mm).round() as usize).max(1);
    let in_piece: Vec<usize> = (0..solid.cell_count()).filter(|&n| pieces.label[n] != u32::MAX).collect();
    let mut kept = vec![false; solid.cell_count()];
    in_piece.iter().for_each(|&n| kept[n] = true);
    for _ in 0..steps {
        let before = kept.clone();
        for &n in &in_piece {
            if before[n] && faces.iter().any(|&o| !before[step(n, o)]) {
                kept[n] = false;
            }
        }
    }
    // Label the eroded cores; cores too small to print are dropped.
    let mut core = vec![u32::MAX; solid.cell_count()];
    let mut next_id = 0;
    for &start in &in_piece {
        if !kept[start] || core[start] != u32::MAX {
            continue;
        }
        let mut members = vec![start];
        core[start] = next_id;
        let mut k = 0;
        while k < members.len() {
            for &o in &faces {
                let m = step(members[k], o);
                if kept[m] && core[m] == u32::MAX {
                    core[m] = next_id;
                    members.push(m);
                }
            }
            k += 1;
        }
        if members.len() < min_cells {
            members.iter().for_each(|&m| kept[m] = false);
        }
        next_id += 1;
    }
    in_piece.iter().filter(|&&n| !kept[n]).for_each(|&n| core[n] = u32::MAX);
    // Regrow every core through its piece breadth-first; fronts of different cores meet at necks.
    let mut queue: std::collections::VecDeque<usize> = in_piece.iter().copied().filter(|&n| kept[n]).collect();
    let mut meetings: BTreeMap<(u32, u32), (DVec3, usize)> = BTreeMap::new();
    while let Some(n) = queue.pop_front() {
        for &o in &faces {
            let m = step(n, o);
            if pieces.label[m] == u32::MAX {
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
            candidates
                .iter()
                .chain(&near)
                .filter_map(|&p| solid.cell_of(p))
                .map(|c| pieces.label[solid.index(c)])
                .find(|&l| l != u32::MAX)
        })
        .collect()
}
