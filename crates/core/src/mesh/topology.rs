//! Edges and shells of an indexed triangle mesh.

use crate::spatial::union_find::UnionFind;

/// Every undirected edge of a mesh with the triangles that use it.
///
/// Built by sorting, so the order is the same on every run.
pub struct EdgeTable {
    /// (edge key, triangle, directed: true when the triangle runs from the lower to the higher index)
    uses: Vec<(u64, u32, bool)>,
    /// Start of each distinct edge's run in `uses`, with a final end marker.
    starts: Vec<usize>,
}

/// A directed or undirected edge as one sortable key.
fn key(a: u32, b: u32) -> u64 {
    let (lo, hi) = if a < b { (a, b) } else { (b, a) };
    (u64::from(lo) << 32) | u64::from(hi)
}

impl EdgeTable {
    pub fn new(triangles: &[[u32; 3]]) -> Self {
        let mut uses = Vec::with_capacity(triangles.len() * 3);
        for (t, tri) in triangles.iter().enumerate() {
            for k in 0..3 {
                let (a, b) = (tri[k], tri[(k + 1) % 3]);
                uses.push((key(a, b), t as u32, a < b));
            }
        }
        uses.sort_unstable();
        let mut starts = Vec::new();
        for (i, u) in uses.iter().enumerate() {
            if i == 0 || uses[i - 1].0 != u.0 {
                starts.push(i);
            }
        }
        starts.push(uses.len());
        Self { uses, starts }
    }

    /// Each distinct edge's uses: (triangle, runs low to high).
    pub fn edges(&self) -> impl Iterator<Item = &[(u64, u32, bool)]> {
        self.starts.windows(2).map(|w| &self.uses[w[0]..w[1]])
    }

    /// Edges used by exactly one triangle.
    pub fn boundary_edges(&self) -> usize {
        self.edges().filter(|e| e.len() == 1).count()
    }

    /// Edges used by more than two triangles.
    pub fn nonmanifold_edges(&self) -> usize {
        self.edges().filter(|e| e.len() > 2).count()
    }
}

/// Topology facts of a mesh.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Topology {
    pub boundary_edges: usize,
    pub nonmanifold_edges: usize,
    /// Every edge is used by exactly two triangles.
    pub closed: bool,
}

impl Topology {
    pub fn of(triangles: &[[u32; 3]]) -> Self {
        let table = EdgeTable::new(triangles);
        let boundary_edges = table.boundary_edges();
        let nonmanifold_edges = table.nonmanifold_edges();
        Self {
            boundary_edges,
            nonmanifold_edges,
            closed: !triangles.is_empty() && boundary_edges == 0 && nonmanifold_edges == 0,
        }
    }
}

/// Groups triangles into shells: triangles joined through edges that exactly two triangles use.
///
/// Returns the shell index of each triangle and the number of shells.
pub fn shells(table: &EdgeTable, triangle_count: usize) -> (Vec<u32>, usize) {
    let mut sets = UnionFind::new(triangle_count);
    for edge in table.edges() {
        if let [(_, a, _), (_, b, _)] = edge {
            sets.union(*a as usize, *b as usize);
        }
    }
    let (shell, count) = sets.numbered(0..triangle_count);
    (shell.into_iter().map(|s| s as u32).collect(), count)
}

/// For each shell, whether it is closed: every edge of its triangles is used by exactly two
/// triangles (of any shell: an edge shared by three or more leaves every shell on it open).
pub fn closed_shells(table: &EdgeTable, shell_of: &[u32], shell_count: usize) -> Vec<bool> {
    let mut closed = vec![true; shell_count];
    for edge in table.edges().filter(|e| e.len() != 2) {
        for (_, t, _) in edge {
            closed[shell_of[*t as usize] as usize] = false;
        }
    }
    closed
}

#[cfg(test)]
mod tests {
    use super::*;

    const TETRA: [[u32; 3]; 4] = [[0, 2, 1], [0, 1, 3], [0, 3, 2], [1, 2, 3]];

    #[test]
    fn closed_tetrahedron() {
        let t = Topology::of(&TETRA);
        assert_eq!((t.boundary_edges, t.nonmanifold_edges, t.closed), (0, 0, true));
    }

    #[test]
    fn open_and_nonmanifold() {
        let open = Topology::of(&TETRA[..3]);
        assert_eq!((open.boundary_edges, open.closed), (3, false));
        // Three triangles on one edge (0, 1).
        let fan = Topology::of(&[[0, 1, 2], [1, 0, 3], [0, 1, 4]]);
        assert_eq!(fan.nonmanifold_edges, 1);
        assert_eq!(fan.boundary_edges, 6);
    }

    #[test]
    fn two_tetrahedra_are_two_shells() {
        let mut tris = TETRA.to_vec();
        tris.extend(TETRA.iter().map(|t| t.map(|v| v + 4)));
        let table = EdgeTable::new(&tris);
        let (shell, count) = shells(&table, tris.len());
        assert_eq!(count, 2);
        assert_eq!(shell, vec![0, 0, 0, 0, 1, 1, 1, 1]);
    }
}
