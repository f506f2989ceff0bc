//! The displacements of the voxel mesh under its loads, by conjugate gradients preconditioned with
//! one geometric multigrid V-cycle, as large voxel finite-element codes solve: never assembling
//! the fine matrix (every element is the same cube, so the stiffness times a vector is, at each
//! node, the unit cube's rows for that corner times the displacements of the elements around it).
//!
//! Each coarser level merges the elements two by two by two; its stiffness is the Galerkin
//! product Pᵀ K P of the finer one with P the trilinear interpolation from the coarse corners,
//! formed element by element (a fine element's corners lie in its parent's cube), so the coarse
//! levels know exactly what the fine mesh holds, a wall of one element included. Smoothing works
//! on each node's 3 × 3 block: damped Jacobi on the fine level, a Chebyshev polynomial below it;
//! the coarsest level, a few hundred nodes, is solved exactly. Each core takes a run of nodes.
//! The cycle works in single precision, four lanes of the processor's vector unit a block row (a
//! preconditioner needs no more: conjugate gradients measure the residual and take their steps in
//! double precision, so the solve's tolerance is the same), at a third of the double-precision
//! product's instructions.

use super::element::{CORNERS, DOFS, Hexahedron};
use super::mesh::VoxelMesh;
use crate::parallel;
use foldhash::{HashMap, HashMapExt};
use glam::{DMat3, DVec3, Mat3A, Vec3A};
use std::ops::{Add, Mul};

/// How a multigrid cycle visits the coarse levels: once each on the way down and up (V), or
/// twice from each level above (W: the coarse levels' work doubles at each level down, for fewer
/// iterations). Conjugate gradients take the V: their iteration is one cycle and one product, and
/// a W costs more than the iterations it saves. The buckling search takes the W: its iteration is
/// two cycles, four products and a Rayleigh-Ritz step, and it needs a third fewer (on the bunny
/// 21 against 30, on the sign 50 against 81).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Cycle {
    V,
    W,
}

/// Where conjugate gradients stopped.
#[derive(Clone, Debug, PartialEq)]
pub struct Displacements {
    /// Millimetres, one per node.
    pub at_node: Vec<DVec3>,
    pub iterations: usize,
    /// The residual force over the load, both as lengths over all free degrees of freedom.
    pub relative_residual: f64,
}

type Matrix = [[f64; DOFS]; DOFS];

/// The smoothing before and after each coarse correction. On the finest level, where a product
/// costs the most, one damped Jacobi sweep. Below it, a Chebyshev polynomial of this degree in
/// the block-Jacobi operator D⁻¹ K (a product for each degree, as many as Jacobi sweeps), which
/// damps its eigenvalues from [`CHEBYSHEV_RANGE`] times less than the largest up to the largest
/// evenly: fewer iterations than three Jacobi sweeps there, for two thirds of their products.
const FINE_SWEEPS: usize = 1;
const COARSE_DEGREE: usize = 2;
const CHEBYSHEV_RANGE: f32 = 15.0;
/// The power iterations' estimate of the largest eigenvalue is a little low; the Chebyshev
/// polynomial grows fast past its range, so the range reaches this much higher.
const LARGEST_MARGIN: f32 = 1.1;
/// Power iterations that estimate the largest eigenvalue of each level's block-Jacobi operator,
/// which the smoothing is set from.
const POWER_ITERATIONS: usize = 12;
/// Levels with fewer nodes work on one thread.
const PARALLEL_NODES: usize = 4096;
/// The level with at most this many nodes is solved exactly.
const COARSEST_NODES: usize = 150;

/// The mesh's stiffness and its multigrid, built once for every solve on the mesh (the static
/// solve, then the buckling modes).
pub struct Solver {
    multigrid: Multigrid,
    fixed: Vec<bool>,
}

impl Solver {
    pub fn new(mesh: &VoxelMesh, hexahedron: &Hexahedron) -> Solver {
        let multigrid = Multigrid::new(mesh, hexahedron.stiffness.map(|row| row.map(|k| k * mesh.side_mm)));
        Solver { multigrid, fixed: mesh.fixed.clone() }
    }

    /// Solves `K u = f` for the nodes' displacements under the nodal forces `force` (N), the fixed
    /// nodes held still, until the residual is `tolerance` of the load or `max_iterations` have run.
    pub fn displacements(&self, force: &[DVec3], tolerance: f64, max_iterations: usize) -> Displacements {
        let nodes = self.fixed.len();
        let mut u = vec![DVec3::ZERO; nodes];
        let mut r: Vec<DVec3> = (0..nodes).map(|n| if self.fixed[n] { DVec3::ZERO } else { force[n] }).collect();
        let load = dot(&r, &r).sqrt();
        let mut residual = if load > 0.0 { 1.0 } else { 0.0 };
        let mut z = self.precondition(&r, Cycle::V);
        let mut p = z.clone();
        let mut kp = vec![DVec3::ZERO; nodes];
        let mut rz = dot(&r, &z);
        let mut last_r = r.clone();
        let mut iterations = 0;
        while residual > tolerance && iterations < max_iterations {
            self.stiffness_times(&p, &mut kp);
            let alpha = rz / dot(&p, &kp);
            for n in 0..nodes {
                u[n] += alpha * p[n];
                r[n] -= alpha * kp[n];
            }
            iterations += 1;
            residual = dot(&r, &r).sqrt() / load;
            if residual <= tolerance {
                break;
            }
            z = self.precondition(&r, Cycle::V);
            // Polak and Ribière's step (flexible conjugate gradients), which stays conjugate
            // though the single-precision cycle is not exactly the same linear map each time.
            let next = dot(&r, &z);
            let beta = (next - dot(&last_r, &z)) / rz;
            rz = next;
            last_r.copy_from_slice(&r);
            p.iter_mut().zip(&z).for_each(|(p, z)| *p = *z + beta * *p);
        }
        Displacements { at_node: u, iterations, relative_residual: residual }
    }

    /// Each node's 27 neighbours, x fastest, from -1 to 1 along each axis; a neighbour it shares
    /// no element with is itself.
    pub fn neighbours(&self) -> &[[u32; 27]] {
        &self.multigrid.levels[0].neighbours
    }

    /// `K x`, zero at the fixed nodes.
    pub fn stiffness_times(&self, x: &[DVec3], out: &mut [DVec3]) {
        self.multigrid.levels[0].apply(x, out);
    }

    /// One multigrid cycle on `r`: an approximation of `K⁻¹ r`, zero at the fixed nodes.
    pub fn precondition(&self, r: &[DVec3], shape: Cycle) -> Vec<DVec3> {
        let single: Vec<Vec3A> = r.iter().map(|r| r.as_vec3a()).collect();
        let z = self.multigrid.cycle(0, &single, shape);
        z.iter().zip(&self.fixed).map(|(z, &fixed)| if fixed { DVec3::ZERO } else { z.as_dvec3() }).collect()
    }
}

/// The dot product of two nodal vectors, all three components.
pub fn dot(a: &[DVec3], b: &[DVec3]) -> f64 {
    a.iter().zip(b).map(|(a, b)| a.dot(*b)).sum()
}

/// One level's element stiffnesses: a few distinct matrices, and which each element has. The
/// mesh's elements are all the same cube, and most coarse elements are full ones, so a level has
/// far fewer matrices than elements and they stay in the processor's cache.
struct Stiffnesses {
    matrices: Vec<Matrix>,
    of_element: Vec<u32>,
}

/// A mesh of cubes at one level: its elements' places and corners, its nodes, their stiffness.
struct Level {
    places: Vec<[u32; 3]>,
    corners: Vec<[u32; 8]>,
    nodes: Vec<[u32; 3]>,
    fixed: Vec<bool>,
    stiffness: Stiffnesses,
    /// A node's row of the stiffness is 27 blocks, one for itself and each neighbour, summed from
    /// the elements around it: half the work of going through the eight elements. Nodes with the
    /// same matrices around them (every inner node of the fine level, and each of the 255 ways
    /// its surface can pass a node) share one.
    stencils: Vec<[DMat3; 27]>,
    /// Each node's stencil and its 27 neighbours (x fastest, from -1 to 1); a neighbour it has no
    /// element with is itself, under a zero block.
    stencil_of: Vec<u32>,
    neighbours: Vec<[u32; 27]>,
    /// The stencils in single precision, for the cycle.
    single_stencils: Vec<[Mat3A; 27]>,
    /// Each node's diagonal block, inverted (zero at a fixed node), single precision.
    inverse_blocks: Vec<Mat3A>,
    /// The largest eigenvalue of D⁻¹ K, estimated (zero where every node is held).
    largest: f32,
}

const NONE: u32 = u32::MAX;

impl Level {
    fn new(
        places: Vec<[u32; 3]>,
        corners: Vec<[u32; 8]>,
        nodes: Vec<[u32; 3]>,
        fixed: Vec<bool>,
        stiffness: Stiffnesses,
    ) -> Level {
        let mut around = vec![[NONE; 8]; nodes.len()];
        for (e, element) in corners.iter().enumerate() {
            for (c, &n) in element.iter().enumerate() {
                around[n as usize][c] = e as u32;
            }
        }
        let (stencils, stencil_of, neighbours) = stencils(&around, &corners, &stiffness);
        let single_stencils = stencils.iter().map(|blocks| blocks.map(|b| Mat3A::from(b.as_mat3()))).collect();
        let mut level = Level {
            places,
            corners,
            nodes,
            fixed,
            stiffness,
            stencils,
            stencil_of,
            neighbours,
            single_stencils,
            inverse_blocks: Vec::new(),
            largest: 0.0,
        };
        let blocks: Vec<DMat3> = (0..level.nodes.len()).map(|n| level.block(n)).collect();
        // A coarse node that only fine fixed nodes depend on has no stiffness: it is fixed too.
        let largest = blocks.iter().map(|b| b.x_axis.x.max(b.y_axis.y).max(b.z_axis.z)).fold(0.0, f64::max);
        for (n, block) in blocks.iter().enumerate() {
            if block.determinant().abs() <= 1e-12 * largest.powi(3) {
                level.fixed[n] = true;
            }
        }
        level.inverse_blocks = blocks
            .iter()
            .zip(&level.fixed)
            .map(|(b, &fixed)| if fixed { Mat3A::ZERO } else { Mat3A::from(b.inverse().as_mat3()) })
            .collect();
        level.largest = level.largest_eigenvalue();
        level
    }

    /// The largest eigenvalue of D⁻¹ K, by power iteration from a rough vector.
    fn largest_eigenvalue(&self) -> f32 {
        let mut x: Vec<Vec3A> = (0..self.nodes.len())
            .map(|n| {
                if self.fixed[n] {
                    Vec3A::ZERO
                } else {
                    Vec3A::new(1.0, -0.7, 0.3) * if n % 2 == 0 { 1.0 } else { -1.0 }
                }
            })
            .collect();
        let mut kx = vec![Vec3A::ZERO; x.len()];
        let mut estimate = 1.0;
        for _ in 0..POWER_ITERATIONS {
            let length = x.iter().map(|v| v.length_squared()).sum::<f32>().sqrt();
            if length == 0.0 {
                break;
            }
            self.apply_single(&x, &mut kx);
            for n in 0..x.len() {
                x[n] = self.inverse_blocks[n] * kx[n] / length;
            }
            estimate = x.iter().map(|v| v.length_squared()).sum::<f32>().sqrt();
        }
        estimate
    }

    fn matrix(&self, element: usize) -> &Matrix {
        &self.stiffness.matrices[self.stiffness.of_element[element] as usize]
    }

    /// Node `n`'s 3 × 3 block of the diagonal: its stencil's middle.
    fn block(&self, n: usize) -> DMat3 {
        self.stencils[self.stencil_of[n] as usize][13]
    }

    /// `out = K x` at the free nodes, zero at the fixed.
    fn apply(&self, x: &[DVec3], out: &mut [DVec3]) {
        self.product(&self.stencils, x, out);
    }

    /// [`Level::apply`] in single precision.
    fn apply_single(&self, x: &[Vec3A], out: &mut [Vec3A]) {
        self.product(&self.single_stencils, x, out);
    }

    /// `out = K x` at the free nodes, zero at the fixed, by the stencils `blocks` (the level's, in
    /// either precision).
    fn product<M, V>(&self, blocks: &[[M; 27]], x: &[V], out: &mut [V])
    where
        M: Copy + Sync + Mul<V, Output = V>,
        V: Copy + Send + Sync + Default + Add<Output = V>,
    {
        let rows = |start: usize, chunk: &mut [V]| {
            for (offset, y) in chunk.iter_mut().enumerate() {
                let n = start + offset;
                *y = V::default();
                if self.fixed[n] {
                    continue;
                }
                let stencil = &blocks[self.stencil_of[n] as usize];
                let neighbours = &self.neighbours[n];
                // Three sums side by side: one would wait on each addition before the next.
                let mut sums = [V::default(); 3];
                for i in 0..9 {
                    for (j, sum) in sums.iter_mut().enumerate() {
                        *sum = *sum + stencil[3 * i + j] * x[neighbours[3 * i + j] as usize];
                    }
                }
                *y = sums[0] + sums[1] + sums[2];
            }
        };
        // Starting threads costs more than a small level's product.
        if out.len() < PARALLEL_NODES {
            rows(0, out);
        } else {
            parallel::chunks(out, rows);
        }
    }

    /// `sweeps` damped Jacobi sweeps on `K x = b` from `x` (from zero when `from_zero`, which
    /// saves the first product). The damping, 4 / 3 over the largest eigenvalue of D⁻¹ K, damps
    /// the upper two thirds of the spectrum, what the coarser levels cannot see.
    fn jacobi(&self, b: &[Vec3A], x: &mut [Vec3A], scratch: &mut [Vec3A], sweeps: usize, from_zero: bool) {
        // A level whose nodes are all held has nothing to smooth.
        if self.largest == 0.0 {
            return;
        }
        let damping = 4.0 / 3.0 / self.largest;
        for sweep in 0..sweeps {
            if from_zero && sweep == 0 {
                scratch.fill(Vec3A::ZERO);
            } else {
                self.apply_single(x, scratch);
            }
            for n in 0..x.len() {
                x[n] += damping * (self.inverse_blocks[n] * (b[n] - scratch[n]));
            }
        }
    }

    /// The Chebyshev polynomial of `degree` in D⁻¹ K that is least on the eigenvalues from
    /// [`CHEBYSHEV_RANGE`] times less than the largest to the largest, applied to the error of `x`
    /// in `K x = b` (from zero when `from_zero`, which saves the first product), by Saad's
    /// three-term recurrence (Iterative Methods for Sparse Linear Systems, algorithm 12.1).
    fn chebyshev(&self, b: &[Vec3A], x: &mut [Vec3A], scratch: &mut [Vec3A], degree: usize, from_zero: bool) {
        if self.largest == 0.0 {
            return;
        }
        let high = LARGEST_MARGIN * self.largest;
        let low = high / CHEBYSHEV_RANGE;
        let (middle, half_width) = ((high + low) / 2.0, (high - low) / 2.0);
        let sigma = middle / half_width;
        if from_zero {
            scratch.fill(Vec3A::ZERO);
        } else {
            self.apply_single(x, scratch);
        }
        let mut residual: Vec<Vec3A> = b.iter().zip(scratch.iter()).map(|(b, kx)| *b - *kx).collect();
        let mut step: Vec<Vec3A> = residual.iter().zip(&self.inverse_blocks).map(|(r, d)| *d * *r / middle).collect();
        let mut rho = 1.0 / sigma;
        for k in 0..degree {
            x.iter_mut().zip(&step).for_each(|(x, step)| *x += *step);
            if k + 1 == degree {
                break;
            }
            self.apply_single(&step, scratch);
            let next = 1.0 / (2.0 * sigma - rho);
            for n in 0..x.len() {
                residual[n] -= scratch[n];
                step[n] = next * rho * step[n] + 2.0 * next / half_width * (self.inverse_blocks[n] * residual[n]);
            }
            rho = next;
        }
    }

    /// The smoothing of level `l` (see [`COARSE_DEGREE`]).
    fn smooth(&self, l: usize, b: &[Vec3A], x: &mut [Vec3A], scratch: &mut [Vec3A], from_zero: bool) {
        if l == 0 {
            self.jacobi(b, x, scratch, FINE_SWEEPS, from_zero);
        } else {
            self.chebyshev(b, x, scratch, COARSE_DEGREE, from_zero);
        }
    }
}

/// The 3 × 3 block of an element matrix that couples corner `row`'s displacement to corner
/// `column`'s.
fn corner_block(k: &Matrix, row: usize, column: usize) -> DMat3 {
    DMat3::from_cols_array_2d(&std::array::from_fn(|col| std::array::from_fn(|r| k[3 * row + r][3 * column + col])))
}

/// Where in a node's 27 neighbours (x fastest, from -1 to 1) corner `m` of an element lies
/// whose corner `c` the node is.
pub(super) fn slot(c: usize, m: usize) -> usize {
    let offset = |c: usize| CORNERS[c].map(|x| usize::from(x > 0.0));
    let (from, to) = (offset(c), offset(m));
    (0..3).rev().fold(0, |s, a| 3 * s + (to[a] + 1 - from[a]))
}

/// Each node's stencil (nodes with the same matrices around them share one) and neighbours.
fn stencils(
    around: &[[u32; 8]],
    corners: &[[u32; 8]],
    stiffness: &Stiffnesses,
) -> (Vec<[DMat3; 27]>, Vec<u32>, Vec<[u32; 27]>) {
    let mut stencil_for: HashMap<[u32; 8], u32> = HashMap::new();
    let mut stencils = Vec::new();
    let mut stencil_of = Vec::with_capacity(around.len());
    let mut neighbours = Vec::with_capacity(around.len());
    for (n, elements) in around.iter().enumerate() {
        let present = || elements.iter().enumerate().filter(|(_, e)| **e != NONE);
        let mut slots = [n as u32; 27];
        for (c, &e) in present() {
            for (m, &node) in corners[e as usize].iter().enumerate() {
                slots[slot(c, m)] = node;
            }
        }
        neighbours.push(slots);
        let matrices = elements.map(|e| if e == NONE { NONE } else { stiffness.of_element[e as usize] });
        stencil_of.push(*stencil_for.entry(matrices).or_insert_with(|| {
            let mut blocks = [DMat3::ZERO; 27];
            for (c, &e) in present() {
                let k = &stiffness.matrices[stiffness.of_element[e as usize] as usize];
                for m in 0..8 {
                    blocks[slot(c, m)] += corner_block(k, c, m);
                }
            }
            stencils.push(blocks);
            (stencils.len() - 1) as u32
        }));
    }
    (stencils, stencil_of, neighbours)
}

/// From a level to the next coarser: each fine node's value from up to eight coarse nodes.
struct Interpolation(Vec<[(u32, f32); 8]>);

/// The levels, finest first, the interpolations between them, and the coarsest level's factor.
struct Multigrid {
    levels: Vec<Level>,
    interpolations: Vec<Interpolation>,
    coarsest: DenseCholesky,
}

impl Multigrid {
    fn new(mesh: &VoxelMesh, element: Matrix) -> Multigrid {
        let fine = Level::new(
            mesh.elements.clone(),
            mesh.corners.clone(),
            mesh.nodes.clone(),
            mesh.fixed.clone(),
            Stiffnesses { matrices: vec![element], of_element: vec![0; mesh.elements.len()] },
        );
        let mut levels = vec![fine];
        let mut interpolations = Vec::new();
        let weights = octant_weights();
        loop {
            let finer = levels.last().expect("the fine level");
            if finer.nodes.len() <= COARSEST_NODES {
                break;
            }
            let (coarse, interpolation) = coarsen(finer, &weights);
            if coarse.nodes.len() >= finer.nodes.len() {
                break;
            }
            levels.push(coarse);
            interpolations.push(interpolation);
        }
        let coarsest = DenseCholesky::new(levels.last().expect("the fine level"));
        Multigrid { levels, interpolations, coarsest }
    }

    /// One cycle from level `l` on the residual `b`: the correction it proposes.
    fn cycle(&self, l: usize, b: &[Vec3A], shape: Cycle) -> Vec<Vec3A> {
        if l + 1 == self.levels.len() {
            return self.coarsest.solve(b);
        }
        let level = &self.levels[l];
        let mut x = vec![Vec3A::ZERO; b.len()];
        let mut scratch = vec![Vec3A::ZERO; b.len()];
        level.smooth(l, b, &mut x, &mut scratch, true);
        level.apply_single(&x, &mut scratch);
        let interpolation = &self.interpolations[l];
        let mut coarse_b = vec![Vec3A::ZERO; self.levels[l + 1].nodes.len()];
        for (n, weights) in interpolation.0.iter().enumerate() {
            let residual = b[n] - scratch[n];
            for &(c, w) in weights.iter().filter(|(_, w)| *w != 0.0) {
                coarse_b[c as usize] += w * residual;
            }
        }
        let coarse = &self.levels[l + 1];
        coarse_b.iter_mut().zip(&coarse.fixed).filter(|(_, fixed)| **fixed).for_each(|(b, _)| *b = Vec3A::ZERO);
        let mut correction = self.cycle(l + 1, &coarse_b, shape);
        // A W-cycle corrects the coarse level twice; once above the coarsest, which is exact.
        if shape == Cycle::W && l + 2 < self.levels.len() {
            let mut done = vec![Vec3A::ZERO; correction.len()];
            coarse.apply_single(&correction, &mut done);
            let rest: Vec<Vec3A> = coarse_b
                .iter()
                .zip(&done)
                .zip(&coarse.fixed)
                .map(|((b, done), &fixed)| if fixed { Vec3A::ZERO } else { *b - *done })
                .collect();
            let more = self.cycle(l + 1, &rest, shape);
            correction.iter_mut().zip(more).for_each(|(c, more)| *c += more);
        }
        for (n, weights) in interpolation.0.iter().enumerate() {
            x[n] += weights.iter().map(|&(c, w)| w * correction[c as usize]).sum::<Vec3A>();
        }
        level.smooth(l, b, &mut x, &mut scratch, false);
        x
    }
}

/// For a fine element in each octant of its parent (octant bits x, y, z as in the corner's
/// place), the weight of each parent corner at each fine corner: `w[octant][fine][coarse]`.
fn octant_weights() -> [[[f64; 8]; 8]; 8] {
    let offset = |c: usize| CORNERS[c].map(|x| usize::from(x > 0.0));
    std::array::from_fn(|octant| {
        let o = [octant & 1, (octant >> 1) & 1, (octant >> 2) & 1];
        std::array::from_fn(|fine| {
            let at = offset(fine);
            std::array::from_fn(|coarse| {
                let corner = offset(coarse);
                (0..3)
                    .map(|a| {
                        let t = (o[a] + at[a]) as f64 / 2.0;
                        if corner[a] == 1 { t } else { 1.0 - t }
                    })
                    .product()
            })
        })
    })
}

/// The next coarser level of `fine` and the interpolation to it.
fn coarsen(fine: &Level, weights: &[[[f64; 8]; 8]; 8]) -> (Level, Interpolation) {
    let mut parent_of: HashMap<[u32; 3], usize> = HashMap::with_capacity(fine.places.len() / 4);
    let mut places = Vec::new();
    let parents: Vec<usize> = fine
        .places
        .iter()
        .map(|p| {
            let parent = p.map(|x| x / 2);
            *parent_of.entry(parent).or_insert_with(|| {
                places.push(parent);
                places.len() - 1
            })
        })
        .collect();
    let mut node_of: HashMap<[u32; 3], u32> = HashMap::with_capacity(2 * places.len());
    let mut nodes = Vec::new();
    let corners: Vec<[u32; 8]> = places
        .iter()
        .map(|place| {
            CORNERS.map(|c| {
                let at = [0, 1, 2].map(|a| place[a] + u32::from(c[a] > 0.0));
                *node_of.entry(at).or_insert_with(|| {
                    nodes.push(at);
                    (nodes.len() - 1) as u32
                })
            })
        })
        .collect();
    let octant = |p: [u32; 3]| (p[0] & 1 | (p[1] & 1) << 1 | (p[2] & 1) << 2) as usize;
    // Each parent's stiffness is the sum over its children of Wᵀ K W, the fine fixed corners' rows
    // and columns left out. Each product is made once for each child's matrix, octant and fixed
    // corners, and each sum once for each set of products.
    let mut product_of: HashMap<(u32, usize, u8), u32> = HashMap::new();
    let mut products: Vec<Matrix> = Vec::new();
    let mut children = vec![[NONE; 8]; places.len()];
    for (e, place) in fine.places.iter().enumerate() {
        let fixed_corners =
            fine.corners[e].iter().enumerate().fold(0u8, |m, (c, &n)| m | u8::from(fine.fixed[n as usize]) << c);
        let key = (fine.stiffness.of_element[e], octant(*place), fixed_corners);
        let product = *product_of.entry(key).or_insert_with(|| {
            products.push(galerkin(fine.matrix(e), &weights[key.1], fixed_corners));
            (products.len() - 1) as u32
        });
        children[parents[e]][key.1] = product;
    }
    let mut matrix_of: HashMap<[u32; 8], u32> = HashMap::new();
    let mut matrices: Vec<Matrix> = Vec::new();
    let of_element = children
        .iter()
        .map(|present| {
            *matrix_of.entry(*present).or_insert_with(|| {
                let mut sum = [[0.0; DOFS]; DOFS];
                for &p in present.iter().filter(|&&p| p != NONE) {
                    for (row, add) in sum.iter_mut().zip(&products[p as usize]) {
                        row.iter_mut().zip(add).for_each(|(s, a)| *s += a);
                    }
                }
                matrices.push(sum);
                (matrices.len() - 1) as u32
            })
        })
        .collect();
    let mut interpolation = vec![[(0u32, 0.0f32); 8]; fine.nodes.len()];
    let mut done = vec![false; fine.nodes.len()];
    for (e, place) in fine.places.iter().enumerate() {
        let w = &weights[octant(*place)];
        for (f, &n) in fine.corners[e].iter().enumerate() {
            let n = n as usize;
            if done[n] || fine.fixed[n] {
                continue;
            }
            done[n] = true;
            interpolation[n] = std::array::from_fn(|coarse| (corners[parents[e]][coarse], w[f][coarse] as f32));
        }
    }
    let fixed = vec![false; nodes.len()];
    let stiffness = Stiffnesses { matrices, of_element };
    (Level::new(places, corners, nodes, fixed, stiffness), Interpolation(interpolation))
}

/// Wᵀ K W for a child element of stiffness `k` whose corners' values come from its parent's by
/// the weights `w[fine][coarse]`, the corners in the bit mask `fixed` held still.
fn galerkin(k: &Matrix, w: &[[f64; 8]; 8], fixed: u8) -> Matrix {
    let free = |corner: usize| fixed >> corner & 1 == 0;
    let mut kw = [[0.0; DOFS]; DOFS];
    for (r, row) in k.iter().enumerate().filter(|(r, _)| free(r / 3)) {
        for coarse in 0..8 {
            for a in 0..3 {
                kw[r][3 * coarse + a] = (0..8).filter(|&f| free(f)).map(|f| row[3 * f + a] * w[f][coarse]).sum::<f64>();
            }
        }
    }
    let mut product = [[0.0; DOFS]; DOFS];
    for coarse in 0..8 {
        for a in 0..3 {
            for (column, value) in product[3 * coarse + a].iter_mut().enumerate() {
                *value = (0..8).map(|f| w[f][coarse] * kw[3 * f + a][column]).sum::<f64>();
            }
        }
    }
    product
}

/// The coarsest level's stiffness over its free degrees of freedom, assembled and factored.
struct DenseCholesky {
    /// Each node's first degree of freedom in the factor, or `NONE` when fixed.
    first: Vec<u32>,
    size: usize,
    factor: Vec<f64>,
    /// Degrees of freedom left out, as adding nothing to the stiffness.
    dropped: Vec<bool>,
}

impl DenseCholesky {
    fn new(level: &Level) -> DenseCholesky {
        let mut first = vec![NONE; level.nodes.len()];
        let mut size = 0;
        for (n, f) in first.iter_mut().enumerate() {
            if !level.fixed[n] {
                *f = size as u32;
                size += 3;
            }
        }
        let mut a = vec![0.0; size * size];
        for (e, corners) in level.corners.iter().enumerate() {
            let k = level.matrix(e);
            for (r, &row_node) in corners.iter().enumerate() {
                for (c, &column_node) in corners.iter().enumerate() {
                    let (i, j) = (first[row_node as usize], first[column_node as usize]);
                    if i == NONE || j == NONE {
                        continue;
                    }
                    for a_ in 0..3 {
                        for b in 0..3 {
                            a[(i as usize + a_) * size + j as usize + b] += k[3 * r + a_][3 * c + b];
                        }
                    }
                }
            }
        }
        // A pivot that vanishes to rounding (met on the bunny's coarsest level) belongs to a degree
        // of freedom that adds no stiffness the others do not: it is left out of the solve.
        let mut dropped = vec![false; size];
        for j in 0..size {
            let diagonal = a[j * size + j];
            let pivot = diagonal - (0..j).map(|k| a[j * size + k] * a[j * size + k]).sum::<f64>();
            if pivot <= 1e-9 * diagonal {
                dropped[j] = true;
                a[j * size + j] = 1.0;
                (j + 1..size).for_each(|i| a[i * size + j] = 0.0);
                continue;
            }
            let d = pivot.sqrt();
            a[j * size + j] = d;
            for i in j + 1..size {
                let s = a[i * size + j] - (0..j).map(|k| a[i * size + k] * a[j * size + k]).sum::<f64>();
                a[i * size + j] = s / d;
            }
        }
        DenseCholesky { first, size, factor: a, dropped }
    }

    fn solve(&self, b: &[Vec3A]) -> Vec<Vec3A> {
        let (n, l) = (self.size, &self.factor);
        let mut y = vec![0.0; n];
        for (node, &f) in self.first.iter().enumerate() {
            if f != NONE {
                y[f as usize..f as usize + 3].copy_from_slice(&b[node].as_dvec3().to_array());
            }
        }
        for i in 0..n {
            y[i] = if self.dropped[i] {
                0.0
            } else {
                (y[i] - (0..i).map(|k| l[i * n + k] * y[k]).sum::<f64>()) / l[i * n + i]
            };
        }
        for i in (0..n).rev() {
            y[i] = if self.dropped[i] {
                0.0
            } else {
                (y[i] - (i + 1..n).map(|k| l[k * n + i] * y[k]).sum::<f64>()) / l[i * n + i]
            };
        }
        self.first
            .iter()
            .map(
                |&f| if f == NONE { Vec3A::ZERO } else { DVec3::from_slice(&y[f as usize..f as usize + 3]).as_vec3a() },
            )
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::elasticity::element::Material;

    /// A mesh of `n` × `n` × `n` elements, its base held.
    fn block(n: u32) -> VoxelMesh {
        let mut node_of = HashMap::new();
        let mut nodes = Vec::new();
        let mut elements = Vec::new();
        let mut corners = Vec::new();
        for z in 0..n {
            for y in 0..n {
                for x in 0..n {
                    elements.push([x, y, z]);
                    corners.push(CORNERS.map(|c| {
                        let at = [x + u32::from(c[0] > 0.0), y + u32::from(c[1] > 0.0), z + u32::from(c[2] > 0.0)];
                        *node_of.entry(at).or_insert_with(|| {
                            nodes.push(at);
                            (nodes.len() - 1) as u32
                        })
                    }));
                }
            }
        }
        let fixed = nodes.iter().map(|p: &[u32; 3]| p[1] == 0).collect();
        let density = vec![1.0; elements.len()];
        VoxelMesh {
            cells_per_side: 1,
            side_mm: 1.0,
            origin: DVec3::ZERO,
            elements,
            corners,
            nodes,
            density,
            fixed,
            loose_elements: 0,
            cells_kept: 1.0,
            cells_drawn: 1.0,
        }
    }

    #[test]
    fn the_coarse_stiffness_is_the_galerkin_product() {
        let mesh = block(8);
        let k = Hexahedron::new(&Material { youngs_modulus_mpa: 1.0, poisson_ratio: 0.3 }).stiffness;
        let multigrid = Multigrid::new(&mesh, k);
        let (fine, coarse, p) = (&multigrid.levels[0], &multigrid.levels[1], &multigrid.interpolations[0]);
        let v: Vec<DVec3> = (0..coarse.nodes.len())
            .map(|n| if coarse.fixed[n] { DVec3::ZERO } else { DVec3::new(n as f64 % 7.0, (n * n) as f64 % 5.0, 1.0) })
            .collect();
        let fine_v: Vec<DVec3> =
            p.0.iter().map(|w| w.iter().map(|&(c, w)| f64::from(w) * v[c as usize]).sum::<DVec3>()).collect();
        let mut kv = vec![DVec3::ZERO; fine.nodes.len()];
        fine.apply(&fine_v, &mut kv);
        let mut galerkin = vec![DVec3::ZERO; coarse.nodes.len()];
        for (n, w) in p.0.iter().enumerate() {
            for &(c, w) in w {
                galerkin[c as usize] += f64::from(w) * kv[n];
            }
        }
        let mut direct = vec![DVec3::ZERO; coarse.nodes.len()];
        coarse.apply(&v, &mut direct);
        for n in 0..coarse.nodes.len() {
            assert!(galerkin[n].abs_diff_eq(direct[n], 1e-9), "node {n}: {} against {}", galerkin[n], direct[n]);
        }
    }
}
