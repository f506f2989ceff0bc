//! How far the model reaches into the cells on the solid's sides: each such cell's share of the
//! model, so that the cells weigh a member where the member is, not where its cells are.
//!
//! The grid fills a cell whose centre is inside the model, so a member's cells can stand up to half
//! a cell off each of its sides, and a symmetric member's centre of mass moves with them: a post
//! under the middle of a table's top was loaded off its axis, and bent where nothing bends it.
//! Rays along each axis through the points the grid tests find where the surface crosses between a
//! cell on a side and the empty cell beyond it, and the side cell's share reaches that far: short
//! of its face, or past it into the empty cell. A share is a box, so a cell on a corner has the
//! product of its reaches. A reach past the face or short of it counts by how squarely the surface
//! faces the axis there (its unit normal's part along the axis, squared): a sloping surface is
//! crossed by the rays of two or three axes, and would otherwise be counted by each (a 50 mm
//! sphere, printed solid, weighed 0.19 % too much so, and weighs 0.03 % too much with the facing).
//!
//! ```
//! use glam::DVec3;
//! use printready_core::mesh::{axes::UpAxis, model::{Model, RawMesh}};
//! use printready_core::profile::PrintProfile;
//! use printready_core::volume::solid::{Solid, Stretch};
//!
//! // A cube 10.3 mm across: the cells whose centres are in it reach 0.1 mm past one face.
//! let corner = |i: u32| 10.3 * DVec3::new((i & 1) as f64, (i >> 1 & 1) as f64, (i >> 2 & 1) as f64);
//! let positions = (0..8).map(corner).collect();
//! let quads = [[0, 2, 3, 1], [4, 5, 7, 6], [0, 1, 5, 4], [2, 6, 7, 3], [0, 4, 6, 2], [1, 3, 7, 5]];
//! let triangles = quads.iter().flat_map(|q| [[q[0], q[1], q[2]], [q[0], q[2], q[3]]]).collect();
//! let cube = Model::from_raw(RawMesh { positions, triangles, ..RawMesh::default() }, UpAxis::Y).unwrap();
//! let solid = Solid::build(&cube, &PrintProfile { target_size_mm: 10.3, ..PrintProfile::default() });
//! let cell_volume = solid.cell_mm.powi(3);
//! assert!((solid.volume_mm3() - 10.4f64.powi(3)).abs() < 1e-6, "26 cells of 0.4 mm across");
//!
//! let (mut volume, mut moment) = (0.0, DVec3::ZERO);
//! let mut add = |fraction: f64, centre: DVec3| {
//!     volume += fraction * cell_volume;
//!     moment += fraction * cell_volume * centre;
//! };
//! solid.each_stretch(|stretch| match stretch {
//!     Stretch::Whole { first_cell: [s, j, k], length, .. } => {
//!         (s..s + length).for_each(|i| add(1.0, solid.centre([i, j, k])));
//!     }
//!     Stretch::Side { fraction, centre, .. } => add(fraction, centre),
//! });
//! assert!((volume - 10.3f64.powi(3)).abs() < 1e-3);
//! assert!((moment / volume - DVec3::splat(5.15)).length() < 1e-6);
//! ```

use super::solid::{Cell, Solid};
use glam::DVec3;

/// A filled cell's share of the model.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Share {
    /// Where the surface crosses the cell's ray along each axis back from its centre and on from
    /// it, in cells from the centre: half a cell where the cell is not on a side that way.
    low: [f32; 3],
    high: [f32; 3],
    /// How squarely the surface faces the axis there: 1 where the cell is not on a side that way.
    low_facing: [f32; 3],
    high_facing: [f32; 3],
}

impl Share {
    /// A cell inside the solid stands for itself.
    const WHOLE: Share = Share { low: [-0.5; 3], high: [0.5; 3], low_facing: [1.0; 3], high_facing: [1.0; 3] };

    /// The box it stands for along `axis`, in cells from the cell's centre: its reaches past the
    /// cell's faces (or short of them) by how squarely the surface faces the axis.
    fn extent(&self, axis: usize) -> [f64; 2] {
        let (low, high) = (f64::from(self.low[axis]), f64::from(self.high[axis]));
        [-0.5 + f64::from(self.low_facing[axis]) * (low + 0.5), 0.5 + f64::from(self.high_facing[axis]) * (high - 0.5)]
    }

    /// Reaches from the cell, which has an empty neighbour along `axis` (the one after it, or
    /// before), to where the surface crosses its ray between them, if it does.
    fn reach_to_surface(&mut self, solid: &Solid, crossings: &Crossings, cell: Cell, axis: usize, after: bool) {
        let centre = solid.centre(cell)[axis];
        let tested = centre + solid.test_offset()[axis];
        let on_ray = crossings.on(ray(solid, axis, cell));
        let at = if after {
            // The last crossing short of the empty cell's test point is where the model ends.
            let last = on_ray.partition_point(|c| c.0 < tested + solid.cell_mm).checked_sub(1);
            last.map(|n| on_ray[n]).filter(|c| c.0 >= tested)
        } else {
            // The first crossing past the empty cell's test point is where the model begins.
            let first = on_ray.partition_point(|c| c.0 <= tested - solid.cell_mm);
            on_ray.get(first).copied().filter(|c| c.0 <= tested)
        };
        if let Some((at, facing)) = at {
            let reach = ((at - centre) / solid.cell_mm) as f32;
            if after {
                (self.high[axis], self.high_facing[axis]) = (reach, facing);
            } else {
                (self.low[axis], self.low_facing[axis]) = (reach, facing);
            }
        }
    }

    /// Its volume, as a fraction of a cell's.
    pub fn fraction(&self) -> f64 {
        (0..3).map(|a| self.extent(a)).map(|[low, high]| high - low).product()
    }

    /// How far it reaches back along `axis` from the cell's centre, in cells.
    pub fn below(&self, axis: usize) -> f64 {
        -f64::from(self.low[axis])
    }

    /// How far it reaches on along `axis` from the cell's centre, in cells.
    pub fn above(&self, axis: usize) -> f64 {
        f64::from(self.high[axis])
    }

    /// Its centre, in cells from the cell's centre.
    pub fn offset(&self) -> DVec3 {
        DVec3::from_array(std::array::from_fn(|a| self.extent(a)).map(|[low, high]| (low + high) / 2.0))
    }
}

/// The shares of the cells on the solid's sides that are not whole, by the cells' numbers in
/// index order (the order of the solid's runs).
#[derive(Clone, Debug, Default)]
pub struct Shares {
    sides: Vec<(u32, Share)>,
}

impl Shares {
    /// The shares of the filled cells of `solid`, whose surface is `triangles` (at print scale)
    /// and crosses its columns along y at `along_y` (as the fill found them).
    pub(super) fn of(solid: &Solid, triangles: &[[DVec3; 3]], along_y: Crossings) -> Shares {
        let [along_x, along_z] = crate::parallel::map(&[0, 2], |&axis| Crossings::along(solid, axis, triangles))
            .try_into()
            .unwrap_or_else(|_| unreachable!("two axes"));
        let crossings = [along_x, along_y, along_z];
        let runs = solid.runs();
        let mut sides = Vec::new();
        // The row's cells with an empty neighbour: (place along x, axis, whether it is the one after).
        let mut exposed: Vec<(u32, usize, bool)> = Vec::new();
        let mut row_first = 0;
        for (j, k, _, row) in runs.each_row() {
            if row.is_empty() {
                continue;
            }
            exposed.clear();
            for &[s, e] in row {
                exposed.extend([(s, 0, false), (e - 1, 0, true)]);
            }
            // The grid's margin is empty, so a filled row has neighbouring rows every way.
            for (axis, after, nj, nk) in
                [(1, false, j - 1, k), (1, true, j + 1, k), (2, false, j, k - 1), (2, true, j, k + 1)]
            {
                let neighbour = runs.row_index(nj as isize, nk as isize).map_or(&[][..], |n| runs.row(n).1);
                uncovered(row, neighbour, |i| exposed.push((i, axis, after)));
            }
            exposed.sort_unstable();
            // Each exposed cell's number: its run's first number and its place in the run.
            let (mut run, mut run_first) = (0, row_first);
            for group in exposed.chunk_by(|a, b| a.0 == b.0) {
                let i = group[0].0;
                while row[run][1] <= i {
                    run_first += (row[run][1] - row[run][0]) as usize;
                    run += 1;
                }
                let cell = [i as usize, j, k];
                let mut share = Share::WHOLE;
                for &(_, axis, after) in group {
                    share.reach_to_surface(solid, &crossings[axis], cell, axis, after);
                }
                if share != Share::WHOLE {
                    sides.push(((run_first + (i - row[run][0]) as usize) as u32, share));
                }
            }
            row_first += row.iter().map(|[s, e]| (e - s) as usize).sum::<usize>();
        }
        Shares { sides }
    }

    /// The share of the filled cell numbered `number`.
    pub fn share(&self, number: usize) -> Share {
        let at = self.sides.partition_point(|&(n, _)| (n as usize) < number);
        self.sides.get(at).filter(|&&(n, _)| n as usize == number).map_or(Share::WHOLE, |&(_, share)| share)
    }

    /// The shares one cell at a time, for cells taken in index order.
    pub fn in_order(&self) -> InOrder<'_> {
        InOrder { sides: &self.sides, next: 0 }
    }
}

/// The shares of cells taken in index order.
pub struct InOrder<'a> {
    sides: &'a [(u32, Share)],
    next: usize,
}

impl InOrder<'_> {
    /// The next cell on a side not whole, if its number is below `end`: its number and share.
    pub fn next_below(&mut self, end: usize) -> Option<(usize, Share)> {
        let &(number, share) = self.sides.get(self.next).filter(|&&(n, _)| (n as usize) < end)?;
        self.next += 1;
        Some((number as usize, share))
    }
}

/// The number of the ray along `axis` through `cell`, as [`Solid::rasterise`] numbers them.
fn ray(solid: &Solid, axis: usize, [i, j, k]: Cell) -> usize {
    match axis {
        0 => k * solid.dims[1] + j,
        1 => k * solid.dims[0] + i,
        _ => j * solid.dims[0] + i,
    }
}

/// Where the surface crosses a ray along an axis, whether it enters the model there (+1) or leaves
/// (-1), and how squarely it faces the axis.
pub(super) type SurfaceCrossing = (f64, i32, f32);

/// How squarely `triangle` faces `axis`: its unit normal's part along the axis, squared.
pub(super) fn facing(triangle: &[DVec3; 3], axis: usize) -> f32 {
    let normal = (triangle[1] - triangle[0]).cross(triangle[2] - triangle[0]).normalize_or_zero();
    (normal[axis] * normal[axis]) as f32
}

/// Where the surface crosses each ray along one axis, by ray, in order along it, and how squarely
/// it faces the axis there.
pub(super) struct Crossings {
    /// Ray `r`'s crossings are `at[ray_start[r]..ray_start[r + 1]]`.
    ray_start: Vec<usize>,
    at: Vec<(f64, f32)>,
}

impl Crossings {
    fn along(solid: &Solid, axis: usize, triangles: &[[DVec3; 3]]) -> Crossings {
        // Counted by ray, then placed by ray (the triangles rasterised twice take less time and
        // memory than sorting all the crossings), then each ray's few sorted along it.
        let rays = solid.cell_count() / solid.dims[axis];
        let mut ray_start = vec![0; rays + 1];
        for triangle in triangles {
            solid.rasterise(axis, triangle, |ray, _, _| ray_start[ray + 1] += 1);
        }
        (0..rays).for_each(|r| ray_start[r + 1] += ray_start[r]);
        let mut next = ray_start.clone();
        let mut at = vec![(0.0, 0.0); ray_start[rays]];
        for triangle in triangles {
            let facing = facing(triangle, axis);
            solid.rasterise(axis, triangle, |ray, crossing, _| {
                at[next[ray]] = (crossing, facing);
                next[ray] += 1;
            });
        }
        for r in 0..rays {
            at[ray_start[r]..ray_start[r + 1]].sort_unstable_by(|a, b| a.0.total_cmp(&b.0));
        }
        Crossings { ray_start, at }
    }

    /// The crossings of each ray from two lists by ray (the fill's, of the closed shells and of
    /// the open ones).
    pub(super) fn merged(a: &[Vec<SurfaceCrossing>], b: &[Vec<SurfaceCrossing>]) -> Crossings {
        let mut ray_start = Vec::with_capacity(a.len() + 1);
        let mut at = Vec::with_capacity(a.iter().chain(b).map(Vec::len).sum());
        ray_start.push(0);
        for (a, b) in a.iter().zip(b) {
            let first = at.len();
            at.extend(a.iter().chain(b).map(|&(t, _, facing)| (t, facing)));
            at[first..].sort_unstable_by(|x, y| x.0.total_cmp(&y.0));
            ray_start.push(at.len());
        }
        Crossings { ray_start, at }
    }

    /// The crossings of ray `ray`, and how squarely the surface faces the axis at each.
    fn on(&self, ray: usize) -> &[(f64, f32)] {
        &self.at[self.ray_start[ray]..self.ray_start[ray + 1]]
    }
}

/// Calls `visit(i)` for each cell of `row`'s runs that `other`'s runs (a neighbouring row's) do
/// not hold.
fn uncovered(row: &[[u32; 2]], other: &[[u32; 2]], mut visit: impl FnMut(u32)) {
    let mut o = 0;
    for &[s, e] in row {
        let mut i = s;
        while i < e {
            while o < other.len() && other[o][1] <= i {
                o += 1;
            }
            let stop = match other.get(o) {
                Some(&[os, oe]) if os <= i => {
                    i = oe.min(e);
                    continue;
                }
                Some(&[os, _]) => os.min(e),
                None => e,
            };
            (i..stop).for_each(&mut visit);
            i = stop;
        }
    }
}
