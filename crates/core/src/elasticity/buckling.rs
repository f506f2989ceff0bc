//! Buckling: how many times the drop load makes the print buckle, by linear buckling analysis of
//! the solved mesh: the smallest λ > 0 with `(K + λ K_G) φ = 0`, where `K_G` is the geometric
//! stiffness of the stresses the drop load causes (each Gauss point's stress; the trilinear shape
//! functions, the bubble modes left out of it as is usual) and `φ` the buckling mode.
//!
//! λ is `1 / μ` for the largest `μ` of `B φ = μ K φ` with `B = -K_G`, found by the locally
//! optimal preconditioned conjugate gradient method (Knyazev 2001) on two vectors, each
//! preconditioned by a W-cycle of the static solve's multigrid: each iteration costs, for each
//! vector, one cycle and one product with each of `K` and `K_G`.
//!
//! ```
//! use printready_core::elasticity;
//! use printready_core::io::import::{ImportOptions, load_bytes};
//! use printready_core::volume::solid::Solid;
//! use printready_core::PrintProfile;
//!
//! // A 2 x 2 post 60 mm tall under a 40 x 4 x 40 table top, printed solid.
//! let obj = "v 19 0 19\nv 21 0 19\nv 21 60 19\nv 19 60 19\nv 19 0 21\nv 21 0 21\nv 21 60 21\nv 19 60 21\n\
//!            f 1 4 3 2\nf 5 6 7 8\nf 1 2 6 5\nf 2 3 7 6\nf 3 4 8 7\nf 4 1 5 8\n\
//!            v 0 60 0\nv 40 60 0\nv 40 64 0\nv 0 64 0\nv 0 60 40\nv 40 60 40\nv 40 64 40\nv 0 64 40\n\
//!            f 9 12 11 10\nf 13 14 15 16\nf 9 10 14 13\nf 10 11 15 14\nf 11 12 16 15\nf 12 9 13 16\n";
//! let model = load_bytes(obj.as_bytes(), "table.obj", &ImportOptions::default()).unwrap().model;
//! let profile = PrintProfile { target_size_mm: 64.0, infill: 1.0, solid_cell_mm: 0.5, ..PrintProfile::default() };
//! let result = elasticity::analyse(&Solid::build(&model, &profile), &profile).unwrap();
//! // Euler: π² E I / (4 L²) = 3.2 N holds the post up; the top's weight times 150 is 11.7 N.
//! let buckling = result.buckling.unwrap();
//! assert!(buckling.converged && buckling.load_factor < 0.5);
//! ```

use super::element::{Hexahedron, gauss_points, shape_gradients};
use super::mesh::VoxelMesh;
use super::principal::diagonalise;
use super::solve::{Cycle, Solver, dot, slot};
use crate::parallel;
use glam::{DMat3, DVec3};

/// The lowest mode's residual, over the products it is the difference of, at which the search
/// stops, or after so many iterations. The load factor's error goes as the residual's square: on
/// the corpus it is then within 0.15 % of a search to 1e-3, for a quarter fewer iterations.
pub(super) const TOLERANCE: f64 = 1e-2;
const MAX_ITERATIONS: usize = 200;
/// Modes sought at once: a symmetric print's first mode comes as a pair (a square leg bends either
/// way), and two converge in fewer iterations than one (the plate shape at 100 mm: 29 against 51).
const BLOCK: usize = 2;

/// The first buckling mode of a solved mesh.
#[derive(Clone, Debug)]
pub struct Buckling {
    /// The drop load times this makes the print buckle: its safety factor against buckling.
    pub load_factor: f64,
    /// The element the mode bends most (the most strain energy): where the print gives way.
    pub element: usize,
    pub iterations: usize,
    pub converged: bool,
}

/// The first buckling mode under `stresses` (each element's, at its Gauss points, from the drop
/// load), searched until its residual is `tolerance` (the check's: [`super::Tolerances`]); none
/// where nothing is compressed enough to buckle at any load.
pub fn buckling(
    mesh: &VoxelMesh,
    hexahedron: &Hexahedron,
    stresses: &[[[f64; 6]; 8]],
    solver: &Solver,
    tolerance: f64,
) -> Option<Buckling> {
    let geometric = GeometricStiffness::new(mesh, stresses, solver);
    let nodes = mesh.nodes.len() as u64;
    let vector = |at: Vec<DVec3>| {
        let mut k = vec![DVec3::ZERO; at.len()];
        solver.stiffness_times(&at, &mut k);
        let b = geometric.negated_times(&at);
        Vector { at, k, b }
    };
    // Smooth starts with some of every low mode in them: noise through one multigrid cycle.
    let starts = (0..BLOCK as u64).map(|m| {
        let seed = |n: u64, axis: u64| noise((m * nodes + n) * 3 + axis);
        let noise: Vec<DVec3> = (0..nodes).map(|n| DVec3::new(seed(n, 0), seed(n, 1), seed(n, 2))).collect();
        vector(solver.precondition(&noise, Cycle::W))
    });
    let (mut modes, mut mu, _) = rayleigh_ritz(starts.collect(), BLOCK);
    let mut steps: Vec<Vector> = Vec::new();
    let mut iterations = 0;
    let mut converged = false;
    while !modes.is_empty() && iterations < MAX_ITERATIONS {
        let residuals: Vec<Vec<DVec3>> =
            modes.iter().zip(&mu).map(|(x, &mu)| x.b.iter().zip(&x.k).map(|(b, k)| *b - mu * *k).collect()).collect();
        let scale = norm(&modes[0].b) + mu[0].abs() * norm(&modes[0].k);
        if norm(&residuals[0]) <= tolerance * scale {
            converged = true;
            break;
        }
        iterations += 1;
        // The Rayleigh-Ritz step over the modes, their preconditioned residuals and their last
        // steps.
        let kept = modes.len();
        let mut basis = modes;
        // Each mode's cycle and products on a core of its own: a cycle's coarse levels and its
        // vector updates would leave the other idle.
        basis.extend(parallel::map(&residuals, |r| {
            parallel::with_threads(1, || vector(solver.precondition(r, Cycle::W)))
        }));
        basis.append(&mut steps);
        (modes, mu, steps) = rayleigh_ritz(basis, kept);
    }
    let (mode, &mu) = (modes.into_iter().next()?, mu.first()?);
    if mu <= 0.0 {
        return None;
    }
    let energies: Vec<f64> = (0..mesh.elements.len()).map(|e| element_energy(mesh, hexahedron, &mode.at, e)).collect();
    let element =
        (0..energies.len()).max_by(|&a, &b| energies[a].total_cmp(&energies[b])).expect("a mesh with elements");
    Some(Buckling { load_factor: 1.0 / mu, element, iterations, converged })
}

/// A vector with its products by `K` and by `B = -K_G`, kept together through the linear
/// combinations so that neither is applied again.
#[derive(Clone)]
struct Vector {
    at: Vec<DVec3>,
    k: Vec<DVec3>,
    b: Vec<DVec3>,
}

impl Vector {
    /// The sum of `vectors` with these weights.
    fn combination(vectors: &[Vector], weights: &[f64]) -> Vector {
        let part = |of: fn(&Vector) -> &[DVec3]| {
            let mut sum: Vec<DVec3> = of(&vectors[0]).iter().map(|x| weights[0] * *x).collect();
            for (v, &w) in vectors.iter().zip(weights).skip(1) {
                sum.iter_mut().zip(of(v)).for_each(|(s, x)| *s += w * *x);
            }
            sum
        };
        Vector { at: part(|v| &v.at), k: part(|v| &v.k), b: part(|v| &v.b) }
    }
}

fn norm(v: &[DVec3]) -> f64 {
    dot(v, v).sqrt()
}

/// The Ritz vectors of `B x = μ K x` over the span of `basis`: the [`BLOCK`] with the largest
/// values, largest first, K-orthonormal, the values, and each vector's part from the basis's
/// vectors after the first `kept` (its step, for the next iteration's basis).
///
/// The small problem comes from the basis's Gram matrices in K and B rather than from a
/// K-orthonormal basis, which takes a pass over the nodes for each vector's part along each
/// other, twice, and for each of the vector's three parts. The K Gram matrix, scaled to a unit
/// diagonal, is diagonalised and its directions of no length dropped (a step that has come to lie
/// in the span of the others), which keeps the problem well posed where a Cholesky factor of it
/// would fail.
fn rayleigh_ritz(basis: Vec<Vector>, kept: usize) -> (Vec<Vector>, Vec<f64>, Vec<Vector>) {
    let n = basis.len();
    let (gram_k, gram_b) = gram_matrices(&basis);
    let unit: Vec<f64> = (0..n).map(|i| 1.0 / gram_k[i][i].max(f64::MIN_POSITIVE).sqrt()).collect();
    let scaled = |g: &[Vec<f64>]| -> Vec<Vec<f64>> {
        (0..n).map(|i| (0..n).map(|j| g[i][j] * unit[i] * unit[j]).collect()).collect()
    };
    let (lengths, directions) = symmetric_eigen(scaled(&gram_k));
    // Each kept direction of the basis, K-normalised: columns of `t`.
    let kept_directions: Vec<usize> = (0..n).filter(|&d| lengths[d] > INDEPENDENT * lengths[0]).collect();
    let t: Vec<Vec<f64>> =
        (0..n).map(|i| kept_directions.iter().map(|&d| directions[i][d] / lengths[d].sqrt()).collect()).collect();
    let gb = scaled(&gram_b);
    let m = kept_directions.len();
    let reduced: Vec<Vec<f64>> = (0..m)
        .map(|a| {
            (0..m).map(|b| (0..n).map(|i| t[i][a] * (0..n).map(|j| gb[i][j] * t[j][b]).sum::<f64>()).sum()).collect()
        })
        .collect();
    let (values, vectors) = symmetric_eigen(reduced);
    let wanted = BLOCK.min(m);
    // Ritz vector j's weight on basis vector i.
    let weight = |i: usize, j: usize| unit[i] * (0..m).map(|a| t[i][a] * vectors[a][j]).sum::<f64>();
    let ritz = |j: usize, from: usize| {
        let weights: Vec<f64> = (from..n).map(|i| weight(i, j)).collect();
        Vector::combination(&basis[from..], &weights)
    };
    let mut wanted_vectors: Vec<(usize, usize)> = (0..wanted).map(|j| (j, 0)).collect();
    if kept < n {
        wanted_vectors.extend((0..wanted).map(|j| (j, kept)));
    }
    let mut modes = parallel::map(&wanted_vectors, |&(j, from)| ritz(j, from));
    let steps = modes.split_off(wanted);
    (modes, values[..wanted].to_vec(), steps)
}

/// Directions of the scaled K Gram matrix shorter than this, against its longest, are dropped:
/// their vectors' parts outside the others are lost to rounding.
const INDEPENDENT: f64 = 1e-12;

/// `xᵢ · K xⱼ` and `xᵢ · B xⱼ` over the basis, symmetric.
fn gram_matrices(basis: &[Vector]) -> (Vec<Vec<f64>>, Vec<Vec<f64>>) {
    let n = basis.len();
    let (mut k, mut b) = (vec![vec![0.0; n]; n], vec![vec![0.0; n]; n]);
    for i in 0..n {
        for j in i..n {
            (k[i][j], b[i][j]) = (dot(&basis[i].at, &basis[j].k), dot(&basis[i].at, &basis[j].b));
            (k[j][i], b[j][i]) = (k[i][j], b[i][j]);
        }
    }
    (k, b)
}

/// The eigenvalues of a small symmetric matrix, largest first, and its eigenvectors as columns
/// (`vectors[i][j]` is entry `i` of the `j`-th).
fn symmetric_eigen(a: Vec<Vec<f64>>) -> (Vec<f64>, Vec<Vec<f64>>) {
    let n = a.len();
    let mut a: Vec<f64> = a.concat();
    let mut v: Vec<f64> = (0..n * n).map(|i| f64::from(u8::from(i % (n + 1) == 0))).collect();
    diagonalise(&mut a, &mut v, n);
    let mut order: Vec<usize> = (0..n).collect();
    order.sort_by(|&i, &j| a[j * (n + 1)].total_cmp(&a[i * (n + 1)]));
    let values = order.iter().map(|&i| a[i * (n + 1)]).collect();
    let vectors = (0..n).map(|row| order.iter().map(|&j| v[row * n + j]).collect()).collect();
    (values, vectors)
}

/// The geometric stiffness, the same for each of the three directions: each node's row of it as
/// 27 numbers, one for each neighbour, summed from each element's 8 × 8 scalar matrix
/// `h / 8 Σ ∇Nₐᵀ σ ∇N_b` over the Gauss points of a cube of side `h`.
struct GeometricStiffness<'a> {
    rows: Vec<[f64; 27]>,
    neighbours: &'a [[u32; 27]],
    fixed: &'a [bool],
}

impl<'a> GeometricStiffness<'a> {
    fn new(mesh: &'a VoxelMesh, stresses: &[[[f64; 6]; 8]], solver: &'a Solver) -> GeometricStiffness<'a> {
        let gradients = gauss_points().map(|p| shape_gradients(p).map(DVec3::from_array));
        let mut rows = vec![[0.0; 27]; mesh.nodes.len()];
        for (at_points, corners) in stresses.iter().zip(&mesh.corners) {
            for (point, &[xx, yy, zz, xy, yz, zx]) in at_points.iter().enumerate() {
                let sigma = DMat3::from_cols_array_2d(&[[xx, xy, zx], [xy, yy, yz], [zx, yz, zz]]);
                let g = &gradients[point];
                for a in 0..8 {
                    let sigma_g = sigma * g[a];
                    let row = &mut rows[corners[a] as usize];
                    for b in 0..8 {
                        row[slot(a, b)] += mesh.side_mm / 8.0 * sigma_g.dot(g[b]);
                    }
                }
            }
        }
        GeometricStiffness { rows, neighbours: solver.neighbours(), fixed: &mesh.fixed }
    }

    /// `-K_G x`, zero at the fixed nodes.
    fn negated_times(&self, x: &[DVec3]) -> Vec<DVec3> {
        let mut out = vec![DVec3::ZERO; x.len()];
        parallel::chunks(&mut out, |start, chunk| {
            for (offset, y) in chunk.iter_mut().enumerate() {
                let n = start + offset;
                if !self.fixed[n] {
                    *y = -self.rows[n].iter().zip(&self.neighbours[n]).map(|(&g, &m)| g * x[m as usize]).sum::<DVec3>();
                }
            }
        });
        out
    }
}

/// The strain energy of element `e` in the displacements `u`.
fn element_energy(mesh: &VoxelMesh, hexahedron: &Hexahedron, u: &[DVec3], e: usize) -> f64 {
    let local: Vec<f64> = mesh.corners[e].iter().flat_map(|&n| u[n as usize].to_array()).collect();
    let k = &hexahedron.stiffness;
    (0..local.len()).map(|r| local[r] * k[r].iter().zip(&local).map(|(k, u)| k * u).sum::<f64>()).sum::<f64>()
        * mesh.side_mm
}

/// A number in [-0.5, 0.5) that looks random, the same on every run (SplitMix64).
fn noise(seed: u64) -> f64 {
    let mut z = seed.wrapping_add(0x9E37_79B9_7F4A_7C15);
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^= z >> 31;
    (z >> 11) as f64 / (1u64 << 53) as f64 - 0.5
}
