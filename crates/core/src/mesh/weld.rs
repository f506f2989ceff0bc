//! Welding: positions within a tolerance of each other become one vertex.

use glam::DVec3;
// foldhash: a key a vertex or triangle, by the million; SipHash's guard against crafted keys
// buys nothing here.
use foldhash::{HashMap, HashMapExt};

/// The relative tolerance of DESIGN.md: positions closer than this times the bounding-box diagonal
/// are one vertex.
pub const WELD_TOLERANCE: f64 = 1e-8;

/// Welds `positions`, keeping only those in `used` (indices into `positions`, any order).
///
/// Returns the welded positions, in order of first use by ascending index, and for every input
/// index the welded index (`u32::MAX` for an unused one).
pub fn weld(positions: &[DVec3], used: &[bool]) -> (Vec<DVec3>, Vec<u32>) {
    let (lo, hi) = positions
        .iter()
        .zip(used)
        .filter(|(_, u)| **u)
        .fold((DVec3::INFINITY, DVec3::NEG_INFINITY), |(lo, hi), (p, _)| (lo.min(*p), hi.max(*p)));
    let tolerance = if lo.x.is_finite() { (hi - lo).length() * WELD_TOLERANCE } else { 0.0 };

    let mut welded: Vec<DVec3> = Vec::new();
    let mut remap = vec![u32::MAX; positions.len()];
    // Cells of the tolerance's size: a match lies in the cell of the point or one of its 26
    // neighbours. Each cell keeps its first welded vertex, each welded vertex the cell's next one.
    let mut cells: HashMap<[i64; 3], u32> = HashMap::with_capacity(positions.len());
    let mut next_in_cell: Vec<u32> = Vec::new();
    let cell_of = |p: DVec3| -> [i64; 3] {
        if tolerance > 0.0 {
            let c = ((p - lo) / tolerance).floor();
            [c.x as i64, c.y as i64, c.z as i64]
        } else {
            [p.x.to_bits() as i64, p.y.to_bits() as i64, p.z.to_bits() as i64]
        }
    };
    for (i, p) in positions.iter().enumerate() {
        if !used[i] {
            continue;
        }
        let cell = cell_of(*p);
        let found = if tolerance > 0.0 {
            neighbours(cell).find_map(|n| {
                in_cell(cells.get(&n).copied(), &next_in_cell).find(|&w| welded[w as usize].distance(*p) <= tolerance)
            })
        } else {
            cells.get(&cell).copied()
        };
        remap[i] = match found {
            Some(w) => w,
            None => {
                let w = welded.len() as u32;
                welded.push(*p);
                next_in_cell.push(u32::MAX);
                // Appended at the cell's end, so its vertices are tried in the order they came.
                match in_cell(cells.get(&cell).copied(), &next_in_cell).last() {
                    Some(last) => next_in_cell[last as usize] = w,
                    None => {
                        cells.insert(cell, w);
                    }
                }
                w
            }
        };
    }
    (welded, remap)
}

/// The welded vertices of a cell from its first, in the order they were welded.
fn in_cell(first: Option<u32>, next_in_cell: &[u32]) -> impl Iterator<Item = u32> + '_ {
    std::iter::successors(first, |&w| Some(next_in_cell[w as usize]).filter(|&n| n != u32::MAX))
}

fn neighbours(c: [i64; 3]) -> impl Iterator<Item = [i64; 3]> {
    (0..27).map(move |k| [c[0] + k % 3 - 1, c[1] + (k / 3) % 3 - 1, c[2] + k / 9 - 1])
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn merges_within_tolerance_only() {
        let diag_scale = DVec3::new(1.0, 0.0, 0.0);
        let points = [
            DVec3::ZERO,
            DVec3::splat(1e-10), // within 1e-8 of a diagonal of about 1: merged
            diag_scale,
            DVec3::new(1.0, 1e-6, 0.0), // 1e-6 away: kept
        ];
        let (welded, remap) = weld(&points, &[true; 4]);
        assert_eq!(welded.len(), 3);
        assert_eq!(remap, vec![0, 0, 1, 2]);
    }

    #[test]
    fn unused_points_are_dropped() {
        let points = [DVec3::ZERO, DVec3::ONE, DVec3::X];
        let (welded, remap) = weld(&points, &[true, false, true]);
        assert_eq!(welded, vec![DVec3::ZERO, DVec3::X]);
        assert_eq!(remap, vec![0, u32::MAX, 1]);
    }

    #[test]
    fn all_points_equal() {
        let points = [DVec3::ONE; 3];
        let (welded, _) = weld(&points, &[true; 3]);
        assert_eq!(welded.len(), 1);
    }
}
