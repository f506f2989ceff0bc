//! Strength by three-dimensional linear elasticity: the print solid as a voxel mesh of cubic
//! elements with incompatible modes ([`element`], CalculiX's C3D8I), PLA's stiffness, each
//! element's as-printed weight times the drop factor pulling down, the bottom of the lowest layer
//! held by the build plate, solved by conjugate gradients with a multigrid preconditioner
//! ([`solve`]).
//!
//! Each element's stress is taken at its eight corners, where its own stress field is largest (a
//! wall bent across one element carries at its Gauss points only 1/√3 of its faces' stress); at
//! each, the principal stresses against the strength between layers where the principal direction
//! is nearer the vertical and along them otherwise give a safety factor. A re-entrant edge and the
//! rim of the clamped base are singular in elasticity (the stress there grows without end as the
//! mesh is refined), so, as engineers quote such results, only elements whose corners are all at
//! least [`QUOTED_FROM_SINGULAR_MM`] from every such edge are quoted; an element's safety factor is
//! the lowest of its corners'.
//!
//! ```
//! use printready_core::elasticity;
//! use printready_core::io::import::{ImportOptions, load_bytes};
//! use printready_core::volume::solid::Solid;
//! use printready_core::PrintProfile;
//!
//! // A 4 x 20 x 4 post, printed 20 mm tall.
//! let obj = "v 0 0 0\nv 4 0 0\nv 4 20 0\nv 0 20 0\nv 0 0 4\nv 4 0 4\nv 4 20 4\nv 0 20 4\n\
//!            f 1 4 3 2\nf 5 6 7 8\nf 1 2 6 5\nf 2 3 7 6\nf 3 4 8 7\nf 4 1 5 8\n";
//! let model = load_bytes(obj.as_bytes(), "post.obj", &ImportOptions::default()).unwrap().model;
//! let profile = PrintProfile { target_size_mm: 20.0, infill: 1.0, solid_cell_mm: 0.5, ..PrintProfile::default() };
//! let result = elasticity::analyse(&Solid::build(&model, &profile), &profile).unwrap();
//! // Its own weight times 150 over its section: 20 mm x 1.24 g/cm³ x 9.81 x 150 = 0.036 MPa at the foot.
//! assert!(result.converged());
//! assert!(result.min_safety_factor().unwrap() > 100.0);
//! ```

pub mod buckling;
pub mod calculix;
pub mod element;
pub mod mesh;
pub mod principal;
pub mod solve;

use crate::parallel;
use crate::profile::PrintProfile;
use crate::timing;
use crate::volume::solid::Solid;
use buckling::Buckling;
use element::{DOFS, Hexahedron, Material};
use foldhash::{HashMap, HashSet, HashSetExt};
use glam::DVec3;
use mesh::VoxelMesh;
use solve::{Displacements, Solver};

/// How far from a singular edge an element's corners must be for its stress to be quoted.
pub const QUOTED_FROM_SINGULAR_MM: f64 = 1.5;
/// Conjugate gradients stop when the residual force is this fraction of the load, or after so
/// many iterations. On the corpus the weakest safety factor is then within 2e-5 of a solve to
/// 1e-6, at the same element (but for a tie between mirror elements), for a fifth fewer
/// iterations: a median of 13, most models under 100, thin shells (a tube, a round tray) several
/// hundred, where the solve gives up and the sections decide.
const TOLERANCE: f64 = 1e-4;
const MAX_ITERATIONS: usize = 400;
const GRAVITY: f64 = 9.81;

/// The solved mesh, with each element's stresses and safety factor.
#[derive(Clone, Debug)]
pub struct Elasticity {
    pub mesh: VoxelMesh,
    pub solution: Displacements,
    /// Each element's stresses at its Gauss points, MPa, xx, yy, zz, xy, yz, zx, internal frame
    /// (what the geometric stiffness integrates).
    pub stresses: Vec<[[f64; 6]; 8]>,
    /// The same at its corners, in [`element::CORNERS`]' order.
    pub corner_stresses: Vec<[[f64; 6]; 8]>,
    /// Each element's lowest safety factor over its corners.
    pub safety: Vec<f64>,
    /// Whether each element is far enough from singular edges to be quoted.
    pub quoted: Vec<bool>,
    /// The first buckling mode under these stresses, where the solve converged and something is
    /// compressed.
    pub buckling: Option<Buckling>,
}

impl Elasticity {
    /// Whether the solve reached the check's tolerance.
    pub fn converged(&self) -> bool {
        self.solution.relative_residual <= TOLERANCE
    }

    /// The lowest quoted safety factor; none when no element is quoted or nothing is loaded.
    pub fn min_safety_factor(&self) -> Option<f64> {
        self.weakest().map(|e| self.safety[e])
    }

    /// The quoted element with the lowest safety factor.
    pub fn weakest(&self) -> Option<usize> {
        self.weakest_places(1, 0.0).first().copied()
    }

    /// Up to `count` quoted elements, weakest first, each at least `apart_mm` from those before.
    pub fn weakest_places(&self, count: usize, apart_mm: f64) -> Vec<usize> {
        let mut order: Vec<usize> =
            (0..self.safety.len()).filter(|&e| self.quoted[e] && self.safety[e].is_finite()).collect();
        order.sort_by(|&a, &b| self.safety[a].total_cmp(&self.safety[b]));
        let mut places: Vec<usize> = Vec::new();
        for e in order {
            if places.len() == count {
                break;
            }
            let centre = self.mesh.centre(e);
            if places.iter().all(|&p| self.mesh.centre(p).distance(centre) >= apart_mm) {
                places.push(e);
            }
        }
        places
    }

    /// The principal stress that element `e` is nearest breaking by, over its corners.
    pub fn governing(&self, e: usize, profile: &PrintProfile) -> Governing {
        governing_at_corners(&self.corner_stresses[e], profile)
    }
}

/// The principal stress nearest breaking over an element's corners.
fn governing_at_corners(stresses: &[[f64; 6]; 8], profile: &PrintProfile) -> Governing {
    stresses
        .iter()
        .map(|s| governing(*s, profile))
        .min_by(|a, b| a.safety_factor.total_cmp(&b.safety_factor))
        .expect("eight corners")
}

/// The material of the profile.
pub fn material(profile: &PrintProfile) -> Material {
    Material { youngs_modulus_mpa: profile.youngs_modulus_mpa, poisson_ratio: profile.poisson_ratio }
}

/// Solves the solid at the finest mesh the profile's element budget allows; none where no
/// element rests on the plate. Timed as the stages "finite elements" and "buckling".
pub fn analyse(solid: &Solid, profile: &PrintProfile) -> Option<Elasticity> {
    let mesh = timing::stage("finite elements", || VoxelMesh::within(solid, profile.max_elements));
    (!mesh.elements.is_empty()).then(|| analyse_mesh(mesh, profile))
}

/// Where the solve and the buckling search stop: the check's (the default), or tighter ones to
/// hold them against.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Tolerances {
    /// The residual force over the load.
    pub solve: f64,
    /// The lowest mode's residual over the products it is the difference of.
    pub buckling: f64,
}

impl Default for Tolerances {
    fn default() -> Self {
        Tolerances { solve: TOLERANCE, buckling: buckling::TOLERANCE }
    }
}

/// Solves the given mesh of a solid built for `profile`, then finds its first buckling mode
/// where the solve converged.
pub fn analyse_mesh(mesh: VoxelMesh, profile: &PrintProfile) -> Elasticity {
    analyse_mesh_to(mesh, profile, Tolerances::default())
}

/// [`analyse_mesh`], stopping at `tolerances`; the buckling search runs where the solve reached the
/// check's tolerance.
pub fn analyse_mesh_to(mesh: VoxelMesh, profile: &PrintProfile, tolerances: Tolerances) -> Elasticity {
    let hexahedron = Hexahedron::new(&material(profile));
    let (solver, mut result) = timing::stage("finite elements", || {
        let force = nodal_forces(&mesh, profile);
        let solver = Solver::new(&mesh, &hexahedron);
        let solution = solver.displacements(&force, tolerances.solve, MAX_ITERATIONS);
        let mut stresses = vec![([[0.0; 6]; 8], [[0.0; 6]; 8]); mesh.elements.len()];
        parallel::chunks(&mut stresses, |start, chunk| {
            for (corners, stress) in mesh.corners[start..].iter().zip(chunk) {
                let mut u = [0.0; DOFS];
                for (c, &n) in corners.iter().enumerate() {
                    u[3 * c..3 * c + 3].copy_from_slice(&solution.at_node[n as usize].to_array());
                }
                *stress = (hexahedron.stresses(&u, mesh.side_mm), hexahedron.corner_stresses(&u, mesh.side_mm));
            }
        });
        let (stresses, corner_stresses): (Vec<_>, Vec<_>) = stresses.into_iter().unzip();
        let mut safety = vec![0.0; mesh.elements.len()];
        parallel::chunks(&mut safety, |start, chunk| {
            for (at_corners, safety) in corner_stresses[start..].iter().zip(chunk) {
                *safety = governing_at_corners(at_corners, profile).safety_factor;
            }
        });
        let quoted = quoted(&mesh);
        (solver, Elasticity { mesh, solution, stresses, corner_stresses, safety, quoted, buckling: None })
    });
    if result.converged() {
        result.buckling = timing::stage("buckling", || {
            buckling::buckling(&result.mesh, &hexahedron, &result.stresses, &solver, tolerances.buckling)
        });
    }
    result
}

/// Each node's share of the weight times the drop factor of the elements around it, N, downward.
pub fn nodal_forces(mesh: &VoxelMesh, profile: &PrintProfile) -> Vec<DVec3> {
    let per_mm3 = body_force_n_mm3(profile);
    let mut force = vec![DVec3::ZERO; mesh.nodes.len()];
    for (corners, density) in mesh.corners.iter().zip(&mesh.density) {
        let share = per_mm3 * density * mesh.side_mm.powi(3) / 8.0;
        corners.iter().for_each(|&n| force[n as usize].y -= share);
    }
    force
}

/// Solid PLA's weight times the drop factor, N per mm³.
pub fn body_force_n_mm3(profile: &PrintProfile) -> f64 {
    profile.density_g_cm3 * 1e-6 * GRAVITY * profile.drop_factor
}

/// The principal stress that a stress state is nearest breaking by.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Governing {
    pub safety_factor: f64,
    /// MPa, tension positive.
    pub stress_mpa: f64,
    /// Against the strength between layers (its direction nearer the vertical).
    pub across_layers: bool,
}

/// The principal stress of `stress` with the lowest safety factor, and that factor.
pub fn governing(stress: [f64; 6], profile: &PrintProfile) -> Governing {
    let p = principal::principal(stress);
    p.values
        .iter()
        .zip(p.directions)
        .map(|(&value, direction)| {
            let across_layers = direction.y.abs() > std::f64::consts::FRAC_1_SQRT_2;
            let strength =
                if across_layers { profile.strength_between_layers_mpa } else { profile.strength_in_plane_mpa };
            Governing { safety_factor: strength / value.abs(), stress_mpa: value, across_layers }
        })
        .min_by(|a, b| a.safety_factor.total_cmp(&b.safety_factor))
        .expect("three principal stresses")
}

/// An edge of the grid of corners: its lower end and the axis it runs along.
type Edge = ([u32; 3], usize);

/// Whether each element's corners are all at least [`QUOTED_FROM_SINGULAR_MM`] from every
/// singular edge: a re-entrant edge (three of the four elements around it there, or two across a
/// diagonal) or the clamped base's rim (an edge of the base with an element on one side only).
fn quoted(mesh: &VoxelMesh) -> Vec<bool> {
    let at: HashSet<[u32; 3]> = mesh.elements.iter().copied().collect();
    let floor = mesh.elements.iter().map(|e| e[1]).min().unwrap_or(0);
    let mut seen: HashSet<Edge> = HashSet::with_capacity(3 * mesh.elements.len());
    let mut singular: Vec<Edge> = Vec::new();
    for element in &mesh.elements {
        for axis in 0..3 {
            let (b, c) = ((axis + 1) % 3, (axis + 2) % 3);
            for (db, dc) in [(0, 0), (1, 0), (0, 1), (1, 1)] {
                let mut start = *element;
                start[b] += db;
                start[c] += dc;
                if !seen.insert((start, axis)) {
                    continue;
                }
                // The four elements around the edge: below and above it in b and in c.
                let around = [(1, 1), (0, 1), (0, 0), (1, 0)].map(|(ob, oc)| {
                    let mut e = start;
                    (start[b] >= ob && start[c] >= oc) && {
                        e[b] -= ob;
                        e[c] -= oc;
                        at.contains(&e)
                    }
                });
                let count = around.iter().filter(|&&x| x).count();
                let diagonal = count == 2 && around[0] == around[2];
                let rim = axis != 1 && start[1] == floor && count == 1;
                if count == 3 || diagonal || rim {
                    singular.push((start, axis));
                }
            }
        }
    }
    // Every element with a corner within reach of a singular edge (in element sides).
    let index: HashMap<[u32; 3], usize> = mesh.elements.iter().enumerate().map(|(e, &at)| (at, e)).collect();
    let reach = QUOTED_FROM_SINGULAR_MM / mesh.side_mm;
    let span = reach.ceil() as u32 + 1;
    let mut quoted = vec![true; mesh.elements.len()];
    for (start, axis) in singular {
        let edge_start = DVec3::from_array(start.map(f64::from));
        let (lo, hi) = (start.map(|s| s.saturating_sub(span)), start.map(|s| s + span));
        for x in lo[0]..=hi[0] {
            for y in lo[1]..=hi[1] {
                for z in lo[2]..=hi[2] {
                    let Some(&e) = index.get(&[x, y, z]) else { continue };
                    let centre = DVec3::new(f64::from(x), f64::from(y), f64::from(z)) + 0.5;
                    let near = element::CORNERS.iter().any(|c| {
                        let point = centre + DVec3::from_array(*c) * 0.5;
                        // The edge's nearest point: it is one element long.
                        let mut nearest = edge_start;
                        nearest[axis] += (point[axis] - edge_start[axis]).clamp(0.0, 1.0);
                        point.distance(nearest) < reach
                    });
                    if near {
                        quoted[e] = false;
                    }
                }
            }
        }
    }
    quoted
}
