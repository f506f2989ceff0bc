//! The solid's filled cells as runs along x, row by row: a row of a few hundred cells is a run or
//! two, so labelling pieces, eroding them and finding where they touch work on runs, not cells.
//!
//! ```
//! use printready_core::volume::runs::RowRuns;
//!
//! // Two rows of a 4-cell-wide grid: cells 1..3 of the first, 0..4 of the second.
//! let runs = RowRuns::from_rows([4, 2, 1], |row, out| out.push(if row == 0 { [1, 3] } else { [0, 4] }));
//! assert_eq!(runs.cells(), 6);
//! assert_eq!(runs.components().1, 1, "the rows overlap: one piece");
//! assert_eq!(runs.find([0, 0, 0]), None);
//! ```

use super::solid::{Cell, Solid};
use crate::spatial::union_find::UnionFind;

/// Runs of cells `[start, end)` along x, by row (rows along y, then z, as the grid's index), each
/// row's by start.
#[derive(Clone, Debug, PartialEq)]
pub struct RowRuns {
    pub dims: [usize; 3],
    /// Row `r`'s runs are `runs[row_start[r]..row_start[r + 1]]`; row `r` is `(j, k)` with
    /// `r = k * dims[1] + j`.
    row_start: Vec<usize>,
    runs: Vec<[u32; 2]>,
}

impl RowRuns {
    /// The solid's filled cells.
    pub fn of(solid: &Solid) -> RowRuns {
        let dims = solid.dims;
        let mut runs: Vec<[u32; 2]> = Vec::new();
        let mut row_of_run: Vec<usize> = Vec::new();
        // The filled cells come in index order, so the runs of each row come in order. A run
        // never crosses a row's end: the grid's margin is empty.
        let mut extend = |n: usize, length: usize| {
            let (row, i) = (n / dims[0], (n % dims[0]) as u32);
            match runs.last_mut() {
                Some([_, end]) if *row_of_run.last().unwrap_or(&usize::MAX) == row && *end == i => {
                    *end += length as u32
                }
                _ => {
                    runs.push([i, i + length as u32]);
                    row_of_run.push(row);
                }
            }
        };
        for (w, &word) in solid.filled_words().iter().enumerate() {
            let mut bits = word;
            while bits != 0 {
                let start = bits.trailing_zeros() as usize;
                let length = (!(bits >> start)).trailing_zeros().min(64 - start as u32) as usize;
                extend(w * 64 + start, length);
                bits &= if start + length == 64 { 0 } else { !0u64 << (start + length) };
            }
        }
        let rows = dims[1] * dims[2];
        let mut row_start = vec![0; rows + 1];
        row_of_run.iter().for_each(|&r| row_start[r + 1] += 1);
        (0..rows).for_each(|r| row_start[r + 1] += row_start[r]);
        RowRuns { dims, row_start, runs }
    }

    /// Runs made row by row: `row(r, out)` pushes row `r`'s runs, in order and apart.
    pub fn from_rows(dims: [usize; 3], mut row: impl FnMut(usize, &mut Vec<[u32; 2]>)) -> RowRuns {
        let rows = dims[1] * dims[2];
        let (mut row_start, mut runs) = (Vec::with_capacity(rows + 1), Vec::new());
        row_start.push(0);
        for r in 0..rows {
            row(r, &mut runs);
            row_start.push(runs.len());
        }
        RowRuns { dims, row_start, runs }
    }

    pub fn rows(&self) -> usize {
        self.dims[1] * self.dims[2]
    }

    /// Row `(j, k)`'s index, if it is in the grid.
    pub fn row_index(&self, j: isize, k: isize) -> Option<usize> {
        let inside = j >= 0 && k >= 0 && (j as usize) < self.dims[1] && (k as usize) < self.dims[2];
        inside.then(|| k as usize * self.dims[1] + j as usize)
    }

    /// The runs of row `r`, and the index of the first of them.
    pub fn row(&self, r: usize) -> (usize, &[[u32; 2]]) {
        let (first, end) = (self.row_start[r], self.row_start[r + 1]);
        (first, &self.runs[first..end])
    }

    pub fn runs(&self) -> &[[u32; 2]] {
        &self.runs
    }

    /// Every row as its place `(j, k)` in the grid, its first run's index and its runs.
    pub fn each_row(&self) -> impl Iterator<Item = (usize, usize, usize, &[[u32; 2]])> {
        (0..self.rows()).map(|r| {
            let (first, runs) = self.row(r);
            (r % self.dims[1], r / self.dims[1], first, runs)
        })
    }

    pub fn cells(&self) -> usize {
        self.runs.iter().map(|[s, e]| (e - s) as usize).sum()
    }

    /// The run holding `cell`, if one does.
    pub fn find(&self, [i, j, k]: Cell) -> Option<usize> {
        let (first, runs) = self.row(self.row_index(j as isize, k as isize)?);
        let i = i as u32;
        let at = runs.partition_point(|[_, end]| *end <= i);
        (at < runs.len() && runs[at][0] <= i).then_some(first + at)
    }

    /// The runs `keep` accepts, by index.
    pub fn only(&self, keep: impl Fn(usize) -> bool) -> RowRuns {
        RowRuns::from_rows(self.dims, |r, out| {
            let (first, runs) = self.row(r);
            out.extend(runs.iter().enumerate().filter(|(n, _)| keep(first + n)).map(|(_, run)| *run));
        })
    }

    /// The cells whose six face neighbours are all cells too: the runs one cell thinner.
    pub fn eroded(&self) -> RowRuns {
        let dy = self.dims[1];
        let (mut from, mut to) = (Vec::new(), Vec::new());
        RowRuns::from_rows(self.dims, |r, out| {
            let (j, k) = ((r % dy) as isize, (r / dy) as isize);
            from.clear();
            from.extend(self.row(r).1.iter().filter(|[s, e]| e - s > 2).map(|[s, e]| [s + 1, e - 1]));
            for (nj, nk) in [(j - 1, k), (j + 1, k), (j, k - 1), (j, k + 1)] {
                let neighbour = self.row_index(nj, nk).map_or(&[][..], |n| self.row(n).1);
                intersect(&from, neighbour, &mut to);
                std::mem::swap(&mut from, &mut to);
            }
            out.extend_from_slice(&from);
        })
    }

    /// The face-connected component of each run, numbered in the order of their first cells in
    /// the grid's index order, and how many there are.
    pub fn components(&self) -> (Vec<usize>, usize) {
        let mut sets = UnionFind::new(self.runs.len());
        for (j, k, first, runs) in self.each_row() {
            let (j, k) = (j as isize, k as isize);
            for (nj, nk) in [(j - 1, k), (j, k - 1)] {
                let Some(n) = self.row_index(nj, nk) else { continue };
                let (other_first, others) = self.row(n);
                overlapping(runs, others, |a, b| {
                    sets.union(first + a, other_first + b);
                });
            }
        }
        sets.numbered(0..self.runs.len())
    }
}

/// Calls `meet(a, b)` for each run `a` of `one` that shares a cell with run `b` of `other`.
fn overlapping(one: &[[u32; 2]], other: &[[u32; 2]], mut meet: impl FnMut(usize, usize)) {
    let (mut a, mut b) = (0, 0);
    while a < one.len() && b < other.len() {
        if one[a][0].max(other[b][0]) < one[a][1].min(other[b][1]) {
            meet(a, b);
        }
        if one[a][1] < other[b][1] { a += 1 } else { b += 1 }
    }
}

/// The cells in both `one` and `other`, as runs, into `out`.
fn intersect(one: &[[u32; 2]], other: &[[u32; 2]], out: &mut Vec<[u32; 2]>) {
    out.clear();
    let (mut a, mut b) = (0, 0);
    while a < one.len() && b < other.len() {
        let (start, end) = (one[a][0].max(other[b][0]), one[a][1].min(other[b][1]));
        if start < end {
            out.push([start, end]);
        }
        if one[a][1] < other[b][1] { a += 1 } else { b += 1 }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::mesh::axes::UpAxis;
    use crate::mesh::model::tests::raw_cube;
    use crate::{Model, PrintProfile};
    use glam::DVec3;

    fn cube_solid() -> Solid {
        let model = Model::from_raw(raw_cube(DVec3::ZERO, 10.0), UpAxis::Y).unwrap();
        Solid::build(&model, &PrintProfile { target_size_mm: 10.0, solid_cell_mm: 0.5, ..PrintProfile::default() })
    }

    #[test]
    fn the_runs_hold_the_filled_cells() {
        let solid = cube_solid();
        let runs = RowRuns::of(&solid);
        assert_eq!(runs.cells(), solid.filled_cells());
        assert_eq!(runs.runs().len(), 20 * 20, "one run a row through the cube");
        for cell in [[0, 5, 5], [1, 5, 5], [20, 20, 20], [21, 1, 1], [5, 0, 5]] {
            assert_eq!(runs.find(cell).is_some(), solid.is_filled(cell), "{cell:?}");
        }
    }

    #[test]
    fn erosion_peels_one_cell_off_every_face() {
        let runs = RowRuns::of(&cube_solid());
        assert_eq!(runs.eroded().cells(), 18 * 18 * 18);
        assert_eq!(runs.eroded().eroded().cells(), 16 * 16 * 16);
    }

    #[test]
    fn components_join_runs_through_faces_only() {
        // Rows (j, k) of a 6-wide grid: (0, 0) holds 0..2 and 4..6; (1, 0) holds 1..5, joining
        // both; (0, 1) holds 5..6, under the second; (1, 1) holds 0..1, touching (1, 0)'s run only
        // at an edge.
        let rows = [vec![[0, 2], [4, 6]], vec![[1, 5]], vec![[5, 6]], vec![[0, 1]]];
        let runs = RowRuns::from_rows([6, 2, 2], |r, out| out.extend_from_slice(&rows[r]));
        let (component, count) = runs.components();
        assert_eq!(count, 2);
        assert_eq!(component, vec![0, 0, 0, 0, 1]);
    }
}
