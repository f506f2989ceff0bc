//! Buckling: how many times the drop load makes the print buckle, by linear buckling analysis of
//! the solved mesh: the smallest λ > 0 with `(K + λ K_G) φ = 0`, where `K_G` is the geometric
//! stiffness of the stresses the drop load causes (each Gauss point's stress; the trilinear shape
//! functions, the bubble modes left out of it as is usual) and `φ` the buckling mode.
//!
//! λ is `1 / μ` for the largest `μ` of `B φ = μ K φ` with `B = -K_G`, found by the locally
//! optimal preconditioned conjugate gradient method (Knyazev 2001) on one vector, preconditioned
//! by the static solve's multigrid cycle: each iteration costs one cycle and one product with each
//! of `K` and `K_G`, about what a conjugate-gradient iteration of the static solve costs.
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
use super::solve::{Solver, dot};
use glam::{DMat3, DVec3};

/// The lowest mode's residual, over the products it is the difference of, at which the search
/// stops (the load factor is then within 0.1 % of CalculiX's on the playground shapes), or after
/// so many iterations.
const TOLERANCE: f64 = 1e-3;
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
/// load); none where nothing is compressed enough to buckle at any load.
pub fn buckling(
    mesh: &VoxelMesh,
    hexahedron: &Hexahedron,
    stresses: &[[[f64; 6]; 8]],
    solver: &Solver,
) -> Option<Buckling> {
    let geometric = GeometricStiffness::new(mesh, stresses);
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
        vector(solver.precondition(&noise))
    });
    let (mut modes, mut mu, _) = rayleigh_ritz(orthonormal(starts.collect()), BLOCK);
    let mut steps: Vec<Vector> = Vec::new();
    let mut iterations = 0;
    let mut converged = false;
    while !modes.is_empty() && iterations < MAX_ITERATIONS {
        let residuals: Vec<Vec<DVec3>> =
            modes.iter().zip(&mu).map(|(x, &mu)| x.b.iter().zip(&x.k).map(|(b, k)| *b - mu * *k).collect()).collect();
        let scale = norm(&modes[0].b) + mu[0].abs() * norm(&modes[0].k);
        if norm(&residuals[0]) <= TOLERANCE * scale {
            converged = true;
            break;
        }
        iterations += 1;
        // The Rayleigh-Ritz step over the modes, their preconditioned residuals and their last
        // steps.
        let kept = modes.len();
        let mut basis = modes;
        basis.extend(residuals.iter().map(|r| vector(solver.precondition(r))));
        basis.append(&mut steps);
        (modes, mu, steps) = rayleigh_ritz(orthonormal(basis), kept);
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
    fn combination<'a>(vectors: impl Iterator<Item = &'a Vector>, weights: impl Iterator<Item = f64>) -> Vector {
        let mut sum: Option<Vector> = None;
        for (v, w) in vectors.zip(weights) {
            match &mut sum {
                None => sum = Some(Vector { at: scaled(&v.at, w), k: scaled(&v.k, w), b: scaled(&v.b, w) }),
                Some(sum) => sum.add(w, v),
            }
        }
        sum.expect("at least one vector")
    }

    /// `self += weight * other`.
    fn add(&mut self, weight: f64, other: &Vector) {
        for (mine, theirs) in [(&mut self.at, &other.at), (&mut self.k, &other.k), (&mut self.b, &other.b)] {
            mine.iter_mut().zip(theirs).for_each(|(m, t)| *m += weight * *t);
        }
    }

    fn scale(&mut self, factor: f64) {
        for part in [&mut self.at, &mut self.k, &mut self.b] {
            part.iter_mut().for_each(|v| *v *= factor);
        }
    }
}

fn scaled(v: &[DVec3], factor: f64) -> Vec<DVec3> {
    v.iter().map(|x| *x * factor).collect()
}

fn norm(v: &[DVec3]) -> f64 {
    dot(v, v).sqrt()
}

/// The vectors made orthonormal in K by Gram-Schmidt, twice over (once loses orthogonality when
/// a vector lies nearly in the span of those before it); a vector with nothing left is dropped.
fn orthonormal(vectors: Vec<Vector>) -> Vec<Vector> {
    let mut basis: Vec<Vector> = Vec::with_capacity(vectors.len());
    for mut v in vectors {
        let length = dot(&v.at, &v.k).sqrt();
        for _ in 0..2 {
            for u in &basis {
                v.add(-dot(&v.at, &u.k), u);
            }
        }
        let left = dot(&v.at, &v.k).max(0.0).sqrt();
        if left > 1e-8 * length {
            v.scale(1.0 / left);
            basis.push(v);
        }
    }
    basis
}

/// The Ritz vectors of `B x = μ K x` over a K-orthonormal basis: the [`BLOCK`] with the largest
/// values, largest first, the values, and each vector's part from the basis's vectors after the
/// first `kept` (its step, for the next iteration's basis).
fn rayleigh_ritz(basis: Vec<Vector>, kept: usize) -> (Vec<Vector>, Vec<f64>, Vec<Vector>) {
    let n = basis.len();
    let reduced: Vec<Vec<f64>> = (0..n)
        .map(|i| (0..n).map(|j| 0.5 * (dot(&basis[i].at, &basis[j].b) + dot(&basis[j].at, &basis[i].b))).collect())
        .collect();
    let (values, vectors) = symmetric_eigen(reduced);
    let wanted = BLOCK.min(n);
    let ritz =
        |j: usize, from: usize| Vector::combination(basis[from..].iter(), vectors[from..].iter().map(|row| row[j]));
    let modes = (0..wanted).map(|j| ritz(j, 0)).collect();
    let steps = if kept < n { (0..wanted).map(|j| ritz(j, kept)).collect() } else { Vec::new() };
    (modes, values[..wanted].to_vec(), steps)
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

/// Each element's geometric stiffness as its 8 × 8 scalar matrix (the same for each of the
/// three directions): `h / 8 Σ ∇Nₐᵀ σ ∇N_b` over the Gauss points of a cube of side `h`.
struct GeometricStiffness<'a> {
    mesh: &'a VoxelMesh,
    matrices: Vec<[[f64; 8]; 8]>,
}

impl<'a> GeometricStiffness<'a> {
    fn new(mesh: &'a VoxelMesh, stresses: &[[[f64; 6]; 8]]) -> GeometricStiffness<'a> {
        let gradients = gauss_points().map(|p| shape_gradients(p).map(DVec3::from_array));
        let matrices = stresses
            .iter()
            .map(|at_points| {
                let mut m = [[0.0; 8]; 8];
                for (point, &[xx, yy, zz, xy, yz, zx]) in at_points.iter().enumerate() {
                    let sigma = DMat3::from_cols_array_2d(&[[xx, xy, zx], [xy, yy, yz], [zx, yz, zz]]);
                    let g = &gradients[point];
                    for a in 0..8 {
                        let sigma_g = sigma * g[a];
                        for b in 0..8 {
                            m[a][b] += mesh.side_mm / 8.0 * sigma_g.dot(g[b]);
                        }
                    }
                }
                m
            })
            .collect();
        GeometricStiffness { mesh, matrices }
    }

    /// `-K_G x`, zero at the fixed nodes.
    fn negated_times(&self, x: &[DVec3]) -> Vec<DVec3> {
        let mut out = vec![DVec3::ZERO; x.len()];
        for (corners, m) in self.mesh.corners.iter().zip(&self.matrices) {
            for (a, &na) in corners.iter().enumerate() {
                out[na as usize] -= corners.iter().zip(&m[a]).map(|(&nb, &g)| g * x[nb as usize]).sum::<DVec3>();
            }
        }
        out.iter_mut().zip(&self.mesh.fixed).filter(|(_, fixed)| **fixed).for_each(|(v, _)| *v = DVec3::ZERO);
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
