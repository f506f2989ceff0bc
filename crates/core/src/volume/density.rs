//! How much of each filled cell the printer fills: walls and skins solid, infill inside.
//!
//! Walls are measured from where the surface is, not from where the cells end: the distances are
//! to where the surface crosses the rays through the cells' test points, the ends of the cells'
//! shares of the model (see [`coverage`](super::coverage)). Measured from the cells, a member's
//! walls and infill would sit up to half a cell off its sides, and its centre of mass with them.

use super::coverage::Shares;
use super::runs::RowRuns;
use super::solid::Solid;
use crate::profile::PrintProfile;

/// Distances are kept in cells to 1/256 of a cell, two bytes a cell of the grid; 0 is an empty
/// cell (a filled one is at least one unit from the surface).
const UNITS: f64 = 256.0;

/// How much of each filled cell the printer fills, 0..1, in index order: walls (perimeters x line
/// width, measured across each layer) and top and bottom skins (layers x layer height, measured up
/// and down) are solid, the rest is infill. A cell partly in the wall counts by the part that is.
///
/// Across a layer, a cell's distance to the surface is to the nearest crossing of the rays along x
/// through the cells of its layer within reach, or of its own ray along z; up and down, of its own
/// ray along y.
pub(super) fn print_density(solid: &Solid, shares: &Shares, profile: &PrintProfile) -> Vec<f64> {
    let c = solid.cell_mm;
    let wall = f64::from(profile.perimeters) * profile.line_width_mm;
    let skin = f64::from(profile.top_bottom_layers) * profile.layer_height_mm;
    let runs = solid.runs();
    let [dx, dy, dz] = solid.dims;
    let reach = (wall / c).ceil() as usize + 1;
    let vertical_reach = (skin / c).ceil() as usize + 1;
    // Distances capped past the reach, where no wall or skin reaches.
    let (far, vertical_far) = ((reach + 1).min(255), (vertical_reach + 1).min(255));
    // A distance in cells in units, rounded; then capped, and at least one unit for a filled cell.
    let units = |cells: f64| (cells * UNITS + 0.5) as usize;
    let capped_units = |units: usize, cap: usize| units.clamp(1, (cap as f64 * UNITS) as usize) as u16;
    let capped = |cells: f64, cap: usize| capped_units(units(cells), cap);
    let far_units = (far as f64 * UNITS) as u16;
    let step = |units: u16, cap: usize| units.saturating_add(UNITS as u16).min((cap as f64 * UNITS) as u16);
    // The part of a cell, whose centre is this far from the surface, that lies within `depth` of it.
    let part = |distance_to_surface: f64, depth: f64| ((depth - (distance_to_surface - c / 2.0)) / c).clamp(0.0, 1.0);

    // The number of each row's first cell: a cell on a side finds its share by it.
    let mut row_first = Vec::with_capacity(runs.rows() + 1);
    row_first.push(0);
    for (_, _, _, row) in runs.each_row() {
        row_first.push(row_first[row_first.len() - 1] + row.iter().map(|[s, e]| (e - s) as usize).sum::<usize>());
    }
    // Counted on from a neighbour's distance where the neighbour is filled (an empty cell's is 0,
    // a filled one's at least 1), or from the cell's own share's reach to the surface.
    let from_neighbour = |neighbour: u16, cap: usize, reach: &dyn Fn() -> f64| {
        if neighbour != 0 { step(neighbour, cap) } else { capped(reach(), cap) }
    };
    let planes: Vec<usize> = (0..dz).collect();
    // Along x, each cell's distance to the surface along its row, from its run's ends: a plane of
    // z at a time, on the cores, `dx * dy` cells each.
    let along_x: Vec<Vec<u16>> = crate::parallel::map(&planes, |&k| {
        let mut along = vec![0u16; dx * dy];
        for j in 0..dy {
            let r = k * dy + j;
            let mut number = row_first[r];
            for &[s, e] in runs.row(r).1 {
                let (s, e) = (s as usize, e as usize);
                // The ends in units, capped only after the whole cells on from them are added: a
                // cell a whole number of cells on is that far exactly.
                let start = units(shares.share(number).below(0));
                let end = units(shares.share(number + e - s - 1).above(0));
                let from = |end: usize, cells: usize| end + cells * UNITS as usize;
                for i in s..e {
                    along[j * dx + i] = capped_units(from(start, i - s).min(from(end, e - 1 - i)), far);
                }
                number += e - s;
            }
        }
        along
    });
    // Each filled cell's distance to the surface along the columns of one plane of the grid,
    // along `axis` (y or z): counted up from below, then down from above. The plane's `lines`
    // rows of cells along x are the solid's rows `row_of(line)`, and a line's neighbours are the
    // lines before and after it. The grid's margin is empty, so every filled cell has neighbours
    // both ways.
    let along_columns = |lines: usize, row_of: &dyn Fn(usize) -> usize, axis: usize, cap: usize| {
        let mut along = vec![0u16; dx * lines];
        for line in 0..lines {
            each_cell_of_row(runs, &row_first, row_of(line), |i, number| {
                let n = line * dx + i;
                along[n] = from_neighbour(along[n - dx], cap, &|| shares.share(number).below(axis));
            });
        }
        for line in (0..lines).rev() {
            each_cell_of_row(runs, &row_first, row_of(line), |i, number| {
                let n = line * dx + i;
                along[n] = along[n].min(from_neighbour(along[n + dx], cap, &|| shares.share(number).above(axis)));
            });
        }
        along
    };
    // Along z, a plane of y at a time, on the cores, `dx * dz` cells each.
    let rows_of_y: Vec<usize> = (0..dy).collect();
    let along_z: Vec<Vec<u16>> = crate::parallel::map(&rows_of_y, |&j| along_columns(dz, &|k| k * dy + j, 2, far));
    let (along_x, along_z) = (&along_x, &along_z);

    // A plane of z at a time, on the cores, each giving its cells in index order.
    crate::parallel::map(&planes, |&k| {
        let plane_rows = |j: usize| runs.row(k * dy + j).1;
        // Along y, the plane's own columns.
        let along_y = along_columns(dy, &|j| k * dy + j, 1, vertical_far);
        let vertical_far_units = (vertical_far as f64 * UNITS) as u16;
        let mut out = Vec::with_capacity(row_first[(k + 1) * dy] - row_first[k * dy]);
        // Across the layer, each cell's squared distance in cells to the surface.
        let mut nearest_squared = vec![f64::INFINITY; dx];
        let within_reach = k.saturating_sub(reach)..=(k + reach).min(dz - 1);
        for j in 0..dy {
            for &[s, e] in plane_rows(j) {
                let (s, e) = (s as usize, e as usize);
                // The nearest crossings of the rays along x of `rows`, for the cells `cells`.
                let over_rows = |nearest_squared: &mut [f64],
                                 rows: std::ops::RangeInclusive<usize>,
                                 cells: std::ops::Range<usize>| {
                    for kk in rows {
                        let dk = kk.abs_diff(k) as f64;
                        let along = &along_x[kk][j * dx + cells.start..j * dx + cells.end];
                        for (n, &a) in nearest_squared[cells.clone()].iter_mut().zip(along) {
                            if a != 0 && a < far_units {
                                let a = f64::from(a) / UNITS;
                                *n = n.min(a * a + dk * dk);
                            }
                        }
                    }
                };
                nearest_squared[s..e].fill(f64::INFINITY);
                // Where every row within reach is filled wherever this run is, a cell at least
                // `far` from its ends is at least as far from the surface in every direction,
                // past the wall (most of a bulky model's cells): only the ends need the rows.
                let covered = within_reach.clone().all(|kk| {
                    let runs = runs.row(kk * dy + j).1;
                    let at = runs.partition_point(|r| (r[1] as usize) <= s);
                    runs.get(at).is_some_and(|r| r[0] as usize <= s && r[1] as usize >= e)
                });
                if covered && e - s > 2 * far {
                    over_rows(&mut nearest_squared, k..=k, s..e);
                    over_rows(&mut nearest_squared, within_reach.clone(), s..s + far);
                    over_rows(&mut nearest_squared, within_reach.clone(), e - far..e);
                } else {
                    over_rows(&mut nearest_squared, within_reach.clone(), s..e);
                }
                for (n, &z) in nearest_squared[s..e].iter_mut().zip(&along_z[j][k * dx + s..k * dx + e]) {
                    if z < far_units {
                        let z = f64::from(z) / UNITS;
                        *n = n.min(z * z);
                    }
                }
                out.extend(nearest_squared[s..e].iter().zip(&along_y[j * dx + s..j * dx + e]).map(|(&n, &v)| {
                    if n == f64::INFINITY && v >= vertical_far_units {
                        return profile.infill; // no wall or skin reaches it
                    }
                    let vertical = if v < vertical_far_units { f64::from(v) / UNITS * c } else { f64::INFINITY };
                    let shell = part(n.sqrt() * c, wall).max(part(vertical, skin));
                    shell + (1.0 - shell) * profile.infill
                }));
            }
        }
        out
    })
    .concat()
}

/// Calls `visit(i, number)` for each filled cell of row `r`, in order: its place along x and its
/// number, on from `row_first[r]`.
fn each_cell_of_row(runs: &RowRuns, row_first: &[usize], r: usize, mut visit: impl FnMut(usize, usize)) {
    let mut number = row_first[r];
    for &[s, e] in runs.row(r).1 {
        (s as usize..e as usize).for_each(|i| visit(i, number + i - s as usize));
        number += (e - s) as usize;
    }
}
