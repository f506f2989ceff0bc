//! The displacements of the voxel mesh under its loads, by conjugate gradients preconditioned with
//! each node's own 3 × 3 block of the stiffness, never assembling the matrix: every element is the
//! same cube, so the stiffness times a vector is, at each node, the unit cube's rows for that
//! corner times the displacements of the elements around it. Each core takes a run of nodes.

use super::element::{DOFS, Hexahedron};
use super::mesh::VoxelMesh;
use crate::parallel;
use glam::{DMat3, DVec3};

/// Where conjugate gradients stopped.
#[derive(Clone, Debug, PartialEq)]
pub struct Displacements {
    /// Millimetres, one per node.
    pub at_node: Vec<DVec3>,
    pub iterations: usize,
    /// The residual force over the load, both as lengths over all free degrees of freedom.
    pub relative_residual: f64,
}

/// The elements around each node, by the corner the node is of each: `around[n][c]` is the element
/// whose corner `c` node `n` is, or `NONE`.
struct Around(Vec<[u32; 8]>);

const NONE: u32 = u32::MAX;

impl Around {
    fn new(mesh: &VoxelMesh) -> Around {
        let mut around = vec![[NONE; 8]; mesh.nodes.len()];
        for (e, corners) in mesh.corners.iter().enumerate() {
            for (c, &n) in corners.iter().enumerate() {
                around[n as usize][c] = e as u32;
            }
        }
        Around(around)
    }
}

/// The stiffness of the mesh, applied without being assembled.
struct Stiffness<'a> {
    mesh: &'a VoxelMesh,
    /// The unit cube's stiffness times the element side.
    element: [[f64; DOFS]; DOFS],
    around: Around,
}

impl Stiffness<'_> {
    /// `out = K x` at the free nodes, zero at the fixed.
    fn apply(&self, x: &[DVec3], out: &mut [DVec3]) {
        parallel::chunks(out, |start, chunk| {
            for (offset, y) in chunk.iter_mut().enumerate() {
                let n = start + offset;
                *y = DVec3::ZERO;
                if self.mesh.fixed[n] {
                    continue;
                }
                for (c, &e) in self.around.0[n].iter().enumerate() {
                    if e == NONE {
                        continue;
                    }
                    let rows = &self.element[3 * c..3 * c + 3];
                    for (m, &node) in self.mesh.corners[e as usize].iter().enumerate() {
                        let v = x[node as usize];
                        for (a, row) in rows.iter().enumerate() {
                            y[a] += row[3 * m] * v.x + row[3 * m + 1] * v.y + row[3 * m + 2] * v.z;
                        }
                    }
                }
            }
        });
    }

    /// Each free node's block of the diagonal, inverted.
    fn block_preconditioner(&self) -> Vec<DMat3> {
        (0..self.mesh.nodes.len())
            .map(|n| {
                if self.mesh.fixed[n] {
                    return DMat3::ZERO;
                }
                let mut block = DMat3::ZERO;
                for (c, &e) in self.around.0[n].iter().enumerate() {
                    if e != NONE {
                        let k = &self.element;
                        block += DMat3::from_cols_array_2d(&std::array::from_fn(|col| {
                            std::array::from_fn(|row| k[3 * c + row][3 * c + col])
                        }));
                    }
                }
                block.inverse()
            })
            .collect()
    }
}

/// Solves `K u = f` for the nodes' displacements under the nodal forces `force` (N), the fixed
/// nodes held still, until the residual is `tolerance` of the load or `max_iterations` have run.
pub fn displacements(
    mesh: &VoxelMesh,
    hexahedron: &Hexahedron,
    force: &[DVec3],
    tolerance: f64,
    max_iterations: usize,
) -> Displacements {
    let side = mesh.side_mm;
    let stiffness =
        Stiffness { mesh, element: hexahedron.stiffness.map(|row| row.map(|k| k * side)), around: Around::new(mesh) };
    let precondition = stiffness.block_preconditioner();
    let nodes = mesh.nodes.len();
    let free = |n: usize| !mesh.fixed[n];
    let dot = |a: &[DVec3], b: &[DVec3]| a.iter().zip(b).map(|(a, b)| a.dot(*b)).sum::<f64>();

    let mut u = vec![DVec3::ZERO; nodes];
    let mut r: Vec<DVec3> = (0..nodes).map(|n| if free(n) { force[n] } else { DVec3::ZERO }).collect();
    let load = dot(&r, &r).sqrt();
    let mut z: Vec<DVec3> = r.iter().zip(&precondition).map(|(r, m)| *m * *r).collect();
    let mut p = z.clone();
    let mut kp = vec![DVec3::ZERO; nodes];
    let mut rz = dot(&r, &z);
    let mut iterations = 0;
    let mut residual = if load > 0.0 { 1.0 } else { 0.0 };
    while residual > tolerance && iterations < max_iterations {
        stiffness.apply(&p, &mut kp);
        let alpha = rz / dot(&p, &kp);
        for n in 0..nodes {
            u[n] += alpha * p[n];
            r[n] -= alpha * kp[n];
            z[n] = precondition[n] * r[n];
        }
        let next = dot(&r, &z);
        let beta = next / rz;
        rz = next;
        p.iter_mut().zip(&z).for_each(|(p, z)| *p = *z + beta * *p);
        iterations += 1;
        residual = dot(&r, &r).sqrt() / load;
    }
    Displacements { at_node: u, iterations, relative_residual: residual }
}
