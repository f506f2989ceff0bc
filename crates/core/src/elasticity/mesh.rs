//! The voxel mesh: the print solid's cells gathered into cubic elements of a whole number of cells
//! a side, each kept when at least half its cells are filled, carrying the print mass of its cells
//! as its weight (a cell on the solid's side weighs its share of the model, as balance weighs it);
//! the elements not joined face to face to the build plate are left out (a loose piece has no
//! stiffness against its weight, and connectedness reports it).

use super::element::CORNERS;
use crate::spatial::union_find::UnionFind;
use crate::volume::solid::Solid;
use foldhash::{HashMap, HashMapExt};
use glam::DVec3;

/// Cubic elements on a grid, internal Y-up frame, millimetres.
#[derive(Clone, Debug)]
pub struct VoxelMesh {
    /// Solid cells per element side.
    pub cells_per_side: usize,
    pub side_mm: f64,
    /// The outer corner of element (0, 0, 0).
    pub origin: DVec3,
    /// Each element's place on the grid.
    pub elements: Vec<[u32; 3]>,
    /// Each element's corners as node numbers, in [`CORNERS`] order.
    pub corners: Vec<[u32; 8]>,
    /// Each node's place on the grid of corners.
    pub nodes: Vec<[u32; 3]>,
    /// Each element's printed mass as a fraction of solid PLA filling it.
    pub density: Vec<f64>,
    /// The nodes the build plate holds: the bottom corners of the lowest layer of elements.
    pub fixed: Vec<bool>,
    /// Elements left out because nothing joins them to the plate.
    pub loose_elements: usize,
    /// The share of the solid's filled cells inside the elements kept: walls thinner than half an
    /// element are lost, and the mesh then does not stand for the print.
    pub cells_kept: f64,
    /// The elements' cells over the solid's filled cells: a wall thinner than an element is drawn
    /// a whole element thick, and bends as a thicker wall would.
    pub cells_drawn: f64,
}

impl VoxelMesh {
    /// The mesh of `solid` with elements `cells_per_side` cells a side.
    pub fn new(solid: &Solid, cells_per_side: usize) -> VoxelMesh {
        let k = cells_per_side.max(1);
        let (blocks, density, filled) = blocks(solid, k);
        let element_of: HashMap<[u32; 3], usize> = blocks.iter().enumerate().map(|(e, &b)| (b, e)).collect();
        // Face neighbours join; the pieces that reach the lowest layer stay.
        let mut pieces = UnionFind::new(blocks.len());
        for (e, b) in blocks.iter().enumerate() {
            for axis in 0..3 {
                let mut next = *b;
                next[axis] += 1;
                if let Some(&n) = element_of.get(&next) {
                    pieces.union(e, n);
                }
            }
        }
        let floor = blocks.iter().map(|b| b[1]).min().unwrap_or(0);
        let mut held = vec![false; blocks.len()];
        for (e, b) in blocks.iter().enumerate() {
            if b[1] == floor {
                held[pieces.find(e)] = true;
            }
        }
        let mut mesh = VoxelMesh {
            cells_per_side: k,
            side_mm: solid.cell_mm * k as f64,
            // The grid's empty margin cell is no element's.
            origin: solid.origin + solid.cell_mm,
            elements: Vec::new(),
            corners: Vec::new(),
            nodes: Vec::new(),
            density: Vec::new(),
            fixed: Vec::new(),
            loose_elements: 0,
            cells_kept: 0.0,
            cells_drawn: 0.0,
        };
        let mut kept = 0;
        let mut node_of: HashMap<[u32; 3], u32> = HashMap::with_capacity(2 * blocks.len());
        for (e, b) in blocks.iter().enumerate() {
            if !held[pieces.find(e)] {
                mesh.loose_elements += 1;
                continue;
            }
            let corners = CORNERS.map(|c| {
                let at = [0, 1, 2].map(|a| b[a] + u32::from(c[a] > 0.0));
                *node_of.entry(at).or_insert_with(|| {
                    mesh.nodes.push(at);
                    mesh.fixed.push(false);
                    (mesh.nodes.len() - 1) as u32
                })
            });
            if b[1] == floor {
                // The first four corners are the face ζ = -1; y is η, so the face η = -1 is
                // corners 0, 1, 4 and 5.
                [0, 1, 4, 5].iter().for_each(|&c| mesh.fixed[corners[c] as usize] = true);
            }
            kept += filled[e];
            mesh.elements.push(*b);
            mesh.corners.push(corners);
            mesh.density.push(density[e]);
        }
        let filled_cells = solid.filled_cells().max(1) as f64;
        mesh.cells_kept = kept as f64 / filled_cells;
        mesh.cells_drawn = (mesh.elements.len() * k * k * k) as f64 / filled_cells;
        mesh
    }

    /// Whether the mesh holds at least [`MESHED_ENOUGH`] of the solid, enough for the solve to
    /// judge the print.
    pub fn holds_enough(&self) -> bool {
        self.cells_kept >= MESHED_ENOUGH
    }

    /// Whether the mesh draws the solid closely enough to stand for it: it holds enough and draws
    /// no more than the solid over [`MESHED_ENOUGH`].
    pub fn stands_for_the_solid(&self) -> bool {
        self.holds_enough() && self.cells_drawn <= 1.0 / MESHED_ENOUGH
    }

    /// The mesh with the smallest elements that keeps to `budget` elements (at least one cell a
    /// side). Where it does not [stand for the solid](Self::stands_for_the_solid) (a slender leg,
    /// a thin wall lost between its elements, or a thin sheet drawn an element thick and so too
    /// stiff), the coarsest finer one within twice the budget that does; failing that, where the
    /// mesh holds under [`MESHED_ENOUGH`] of the solid, the coarsest finer one that holds enough.
    pub fn within(solid: &Solid, budget: usize) -> VoxelMesh {
        let cells = solid.filled_cells() as f64;
        let mut k = ((cells / budget.max(1) as f64).cbrt().floor() as usize).max(1);
        // Counting the blocks takes a pass over the runs, building a mesh one over the cells.
        while blocks_at_least_half_filled(solid, k) > budget {
            k += 1;
        }
        let mut mesh = VoxelMesh::new(solid, k);
        if !mesh.stands_for_the_solid() {
            let mut holds_enough = None;
            // Counted before each is built, so the first past twice the budget is not.
            let within_twice_the_budget = |k: &usize| blocks_at_least_half_filled(solid, *k) <= 2 * budget;
            for smaller in (1..k).rev().take_while(within_twice_the_budget) {
                let candidate = VoxelMesh::new(solid, smaller);
                if candidate.stands_for_the_solid() {
                    return candidate;
                }
                if holds_enough.is_none() && candidate.holds_enough() {
                    holds_enough = Some(candidate);
                }
            }
            if !mesh.holds_enough() {
                mesh = holds_enough.unwrap_or(mesh);
            }
        }
        mesh
    }

    /// The coarsest mesh finer than this one, within `budget` elements, whose element side (mm)
    /// `fits`; none where none does.
    pub fn finer_within(&self, solid: &Solid, budget: usize, fits: impl Fn(f64) -> bool) -> Option<VoxelMesh> {
        // Counted only where it fits: each finer mesh has more elements, so the first past the
        // budget ends the search.
        (1..self.cells_per_side)
            .rev()
            .filter(|&k| fits(k as f64 * solid.cell_mm))
            .take_while(|&k| blocks_at_least_half_filled(solid, k) <= budget)
            .map(|k| VoxelMesh::new(solid, k))
            .next()
    }

    /// A node's position, millimetres, internal frame.
    pub fn position(&self, node: usize) -> DVec3 {
        self.origin + DVec3::from_array(self.nodes[node].map(f64::from)) * self.side_mm
    }

    /// An element's centre, millimetres, internal frame.
    pub fn centre(&self, element: usize) -> DVec3 {
        self.origin + (DVec3::from_array(self.elements[element].map(f64::from)) + 0.5) * self.side_mm
    }
}

/// The share of the solid a mesh must hold for the solve to judge the print.
pub const MESHED_ENOUGH: f64 = 0.9;

/// The blocks of `k` × `k` × `k` cells at least half filled, with the mean print density of their
/// cells (an empty cell weighs nothing, a cell on the solid's side its share) and how many are
/// filled, in grid order.
fn blocks(solid: &Solid, k: usize) -> (Vec<[u32; 3]>, Vec<f64>, Vec<usize>) {
    let density = solid.print_density();
    let mut sides = solid.shares().in_order();
    let (mut found, mut weights, mut filled) = (Vec::new(), Vec::new(), Vec::new());
    let mut cell = 0;
    each_layer_of_blocks(
        solid,
        k,
        |n, length, mass| {
            let end = cell + length;
            mass[n] += density[cell..end].iter().sum::<f64>();
            while let Some((number, share)) = sides.next_below(end) {
                mass[n] += density[number] * (share.fraction() - 1.0);
            }
            cell = end;
        },
        |place, count, mass| {
            found.push(place);
            weights.push(mass / (k * k * k) as f64);
            filled.push(count);
        },
    );
    (found, weights, filled)
}

/// How many blocks of `k` × `k` × `k` cells are at least half filled.
fn blocks_at_least_half_filled(solid: &Solid, k: usize) -> usize {
    let mut blocks = 0;
    each_layer_of_blocks(solid, k, |_, _, _| {}, |_, _, _| blocks += 1);
    blocks
}

/// Walks the solid's runs a layer of blocks at a time (the rows come by z, then y), each run cut
/// where it crosses from one block to the next: `segment(block, cells, masses)` for each piece of
/// a run, in the cells' order, which may add to the layer's masses; then `block(place, filled
/// cells, mass)` for each block at least half filled.
fn each_layer_of_blocks(
    solid: &Solid,
    k: usize,
    mut segment: impl FnMut(usize, usize, &mut [f64]),
    mut block: impl FnMut([u32; 3], usize, f64),
) {
    // Blocks start after the grid's empty margin, at the model's lowest corner, so that its faces
    // on whole elements from there are faces of elements.
    let [dx, dy, _] = solid.dims;
    let (bx, by) = ((dx - 1).div_ceil(k), (dy - 1).div_ceil(k));
    let mut count = vec![0u32; bx * by];
    let mut mass = vec![0.0; bx * by];
    let mut layer = 0;
    let of = |at: usize| (at - 1) / k;
    let mut flush = |layer: usize, count: &mut [u32], mass: &mut [f64]| {
        for (n, c) in count.iter_mut().enumerate() {
            if 2 * *c as usize >= k * k * k {
                block([(n % bx) as u32, (n / bx) as u32, layer as u32], *c as usize, mass[n]);
            }
            *c = 0;
            mass[n] = 0.0;
        }
    };
    for (j, z, _, row) in solid.runs().each_row() {
        if row.is_empty() {
            continue;
        }
        if of(z) != layer {
            flush(layer, &mut count, &mut mass);
            layer = of(z);
        }
        for &[s, e] in row {
            let mut i = s as usize;
            while i < e as usize {
                // To the end of this block or of the run.
                let end = (1 + (of(i) + 1) * k).min(e as usize);
                let n = of(j) * bx + of(i);
                count[n] += (end - i) as u32;
                segment(n, end - i, &mut mass);
                i = end;
            }
        }
    }
    flush(layer, &mut count, &mut mass);
}
