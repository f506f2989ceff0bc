//! The eight-node hexahedron with incompatible modes (Wilson, Taylor, Doherty and Ghaboussi 1973;
//! Taylor, Beresford and Wilson 1976), CalculiX's C3D8I, on a cube: besides the trilinear
//! displacements it has three bubble modes per direction (1 - ξ², 1 - η², 1 - ζ²), condensed out
//! of the stiffness, so that one element through a wall bends as a beam does instead of locking in
//! shear as the plain trilinear element would. Integrated at 2 × 2 × 2 Gauss points.
//!
//! Every element of the voxel mesh is the same cube, so the stiffness is computed once: a cube of
//! side `h` has `h` times the unit cube's stiffness, and its strains are `1 / h` times the unit
//! cube's for the same displacements.
//!
//! ```
//! use printready_core::elasticity::element::{Hexahedron, Material};
//!
//! let cube = Hexahedron::new(&Material { youngs_modulus_mpa: 3500.0, poisson_ratio: 0.35 });
//! // Stretched 1 % along x, every Gauss point feels it.
//! let mut u = [0.0; 24];
//! for (n, corner) in printready_core::elasticity::element::CORNERS.iter().enumerate() {
//!     u[3 * n] = 0.01 * (corner[0] + 1.0) / 2.0;
//! }
//! let strain = cube.strains(&u, 1.0);
//! assert!(strain.iter().all(|e| (e[0] - 0.01).abs() < 1e-12 && e[1].abs() < 1e-12));
//! ```

/// The corners in natural coordinates, in CalculiX's (and Abaqus's) order: the face ζ = -1
/// anticlockwise seen from +ζ, then the face ζ = +1.
pub const CORNERS: [[f64; 3]; 8] = [
    [-1.0, -1.0, -1.0],
    [1.0, -1.0, -1.0],
    [1.0, 1.0, -1.0],
    [-1.0, 1.0, -1.0],
    [-1.0, -1.0, 1.0],
    [1.0, -1.0, 1.0],
    [1.0, 1.0, 1.0],
    [-1.0, 1.0, 1.0],
];

/// Degrees of freedom of an element: three displacements at each corner.
pub const DOFS: usize = 24;
/// The bubble modes' amplitudes: three modes, each in three directions.
const MODES: usize = 9;

/// An isotropic linear-elastic material.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Material {
    pub youngs_modulus_mpa: f64,
    pub poisson_ratio: f64,
}

impl Material {
    /// Stress from strain, in the order xx, yy, zz, xy, yz, zx with engineering shear strains.
    pub fn elasticity(&self) -> [[f64; 6]; 6] {
        let (e, nu) = (self.youngs_modulus_mpa, self.poisson_ratio);
        let lambda = e * nu / ((1.0 + nu) * (1.0 - 2.0 * nu));
        let mu = e / (2.0 * (1.0 + nu));
        std::array::from_fn(|a| {
            std::array::from_fn(|b| match (a, b) {
                (0..3, 0..3) if a == b => lambda + 2.0 * mu,
                (0..3, 0..3) => lambda,
                _ if a == b => mu,
                _ => 0.0,
            })
        })
    }
}

/// The unit cube's condensed stiffness and strain recovery.
#[derive(Clone, Debug)]
pub struct Hexahedron {
    /// N/mm for a cube of side 1 mm, rows and columns in corner order, x, y, z at each corner.
    pub stiffness: [[f64; DOFS]; DOFS],
    /// At each Gauss point, strain from the corners' displacements with the bubble modes that
    /// those displacements leave at rest (the condensation's own recovery).
    strain: [Recovery; 8],
    /// The same at each corner.
    strain_at_corners: [Recovery; 8],
    pub elasticity: [[f64; 6]; 6],
}

impl Hexahedron {
    pub fn new(material: &Material) -> Hexahedron {
        let elasticity = material.elasticity();
        let points = gauss_points();
        // The unit cube's Jacobian is I / 2 (det 1 / 8); each Gauss weight is 1.
        let det = 0.125;
        let mut kuu = [[0.0; DOFS]; DOFS];
        let mut kua = [[0.0; MODES]; DOFS];
        let mut kaa = [[0.0; MODES]; MODES];
        for p in &points {
            let (bu, ba) = (corner_strain(*p), bubble_strain(*p));
            let (dbu, dba) = (times(&elasticity, &bu), times(&elasticity, &ba));
            for r in 0..DOFS {
                for c in 0..DOFS {
                    kuu[r][c] += det * (0..6).map(|s| bu[s][r] * dbu[s][c]).sum::<f64>();
                }
                for c in 0..MODES {
                    kua[r][c] += det * (0..6).map(|s| bu[s][r] * dba[s][c]).sum::<f64>();
                }
            }
            for r in 0..MODES {
                for c in 0..MODES {
                    kaa[r][c] += det * (0..6).map(|s| ba[s][r] * dba[s][c]).sum::<f64>();
                }
            }
        }
        // The bubble amplitudes that corner displacements u leave at rest: a = -Kaa⁻¹ Kau u.
        let factor = Cholesky::new(kaa);
        let mut rest = [[0.0; DOFS]; MODES];
        for c in 0..DOFS {
            let column = factor.solve(std::array::from_fn(|r| kua[c][r]));
            (0..MODES).for_each(|r| rest[r][c] = -column[r]);
        }
        let mut stiffness = kuu;
        for r in 0..DOFS {
            for c in 0..DOFS {
                stiffness[r][c] += (0..MODES).map(|m| kua[r][m] * rest[m][c]).sum::<f64>();
            }
        }
        let recovery = |p: [f64; 3]| -> Recovery {
            let (bu, ba) = (corner_strain(p), bubble_strain(p));
            std::array::from_fn(|s| {
                std::array::from_fn(|c| bu[s][c] + (0..MODES).map(|m| ba[s][m] * rest[m][c]).sum::<f64>())
            })
        };
        Hexahedron { stiffness, strain: points.map(recovery), strain_at_corners: CORNERS.map(recovery), elasticity }
    }

    /// The strains at the eight Gauss points (ordered as [`CORNERS`], each at ±1/√3) of a cube of
    /// side `side` whose corners move by `u`.
    pub fn strains(&self, u: &[f64; DOFS], side: f64) -> [[f64; 6]; 8] {
        recover(&self.strain, u, side)
    }

    /// The stresses at the eight Gauss points, MPa.
    pub fn stresses(&self, u: &[f64; DOFS], side: f64) -> [[f64; 6]; 8] {
        self.strains(u, side).map(|e| self.stress(e))
    }

    /// The stresses at the eight corners, MPa: the element's own stress field (each component at
    /// most trilinear, so the same as extrapolating the Gauss points' values), whose extremes in
    /// the element lie there. Where a wall bends, its faces carry the most; at the Gauss points of
    /// one element through it the stress is 1/√3 of theirs.
    pub fn corner_stresses(&self, u: &[f64; DOFS], side: f64) -> [[f64; 6]; 8] {
        recover(&self.strain_at_corners, u, side).map(|e| self.stress(e))
    }

    fn stress(&self, strain: [f64; 6]) -> [f64; 6] {
        std::array::from_fn(|s| (0..6).map(|t| self.elasticity[s][t] * strain[t]).sum())
    }
}

/// Strain (6 components) from the corners' displacements at one point of the unit cube.
type Recovery = [[f64; DOFS]; 6];

/// The strains at each of `points` of a cube of side `side` whose corners move by `u`.
fn recover(points: &[Recovery; 8], u: &[f64; DOFS], side: f64) -> [[f64; 6]; 8] {
    points.each_ref().map(|b| std::array::from_fn(|s| b[s].iter().zip(u).map(|(b, u)| b * u).sum::<f64>() / side))
}

/// The Gauss points in natural coordinates, in the corners' order, each at ±1/√3.
pub fn gauss_points() -> [[f64; 3]; 8] {
    CORNERS.map(|c| c.map(|x| x / 3f64.sqrt()))
}

/// The shape functions' gradients at natural point `p`, on the unit cube (d/dx = 2 d/dξ).
pub fn shape_gradients([x, y, z]: [f64; 3]) -> [[f64; 3]; 8] {
    CORNERS.map(|c| {
        [
            0.25 * c[0] * (1.0 + c[1] * y) * (1.0 + c[2] * z),
            0.25 * c[1] * (1.0 + c[0] * x) * (1.0 + c[2] * z),
            0.25 * c[2] * (1.0 + c[0] * x) * (1.0 + c[1] * y),
        ]
    })
}

/// Strain from the corners' displacements at natural point `p` of the unit cube (6 × 24).
fn corner_strain(p: [f64; 3]) -> Vec<[f64; DOFS]> {
    let mut b = vec![[0.0; DOFS]; 6];
    for (n, gradient) in shape_gradients(p).into_iter().enumerate() {
        place(&mut b, 3 * n, gradient);
    }
    b
}

/// Strain from the bubble modes' amplitudes at `p` (6 × 9): mode `m` is 1 - (its coordinate)².
fn bubble_strain(p: [f64; 3]) -> Vec<[f64; MODES]> {
    let mut b = vec![[0.0; MODES]; 6];
    for m in 0..3 {
        let mut gradient = [0.0; 3];
        gradient[m] = -4.0 * p[m];
        place(&mut b, 3 * m, gradient);
    }
    b
}

/// Writes a shape function's gradient into the strain matrix's three columns from `column`.
fn place<const N: usize>(b: &mut [[f64; N]], column: usize, [gx, gy, gz]: [f64; 3]) {
    b[0][column] = gx;
    b[1][column + 1] = gy;
    b[2][column + 2] = gz;
    b[3][column] = gy;
    b[3][column + 1] = gx;
    b[4][column + 1] = gz;
    b[4][column + 2] = gy;
    b[5][column] = gz;
    b[5][column + 2] = gx;
}

fn times<const N: usize>(d: &[[f64; 6]; 6], b: &[[f64; N]]) -> Vec<[f64; N]> {
    (0..6).map(|r| std::array::from_fn(|c| (0..6).map(|s| d[r][s] * b[s][c]).sum())).collect()
}

/// The Cholesky factor of the bubble modes' (symmetric, positive definite) stiffness.
struct Cholesky([[f64; MODES]; MODES]);

impl Cholesky {
    fn new(a: [[f64; MODES]; MODES]) -> Cholesky {
        let mut l = [[0.0; MODES]; MODES];
        for r in 0..MODES {
            for c in 0..=r {
                let sum = a[r][c] - (0..c).map(|k| l[r][k] * l[c][k]).sum::<f64>();
                l[r][c] = if r == c { sum.sqrt() } else { sum / l[c][c] };
            }
        }
        Cholesky(l)
    }

    fn solve(&self, b: [f64; MODES]) -> [f64; MODES] {
        let l = &self.0;
        let mut y = [0.0; MODES];
        for r in 0..MODES {
            y[r] = (b[r] - (0..r).map(|k| l[r][k] * y[k]).sum::<f64>()) / l[r][r];
        }
        let mut x = [0.0; MODES];
        for r in (0..MODES).rev() {
            x[r] = (y[r] - (r + 1..MODES).map(|k| l[k][r] * x[k]).sum::<f64>()) / l[r][r];
        }
        x
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const PLA: Material = Material { youngs_modulus_mpa: 3500.0, poisson_ratio: 0.35 };

    /// Corner displacements of a field u(x) on the unit cube (corners at 0 and 1).
    fn field(u: impl Fn([f64; 3]) -> [f64; 3]) -> [f64; DOFS] {
        let mut out = [0.0; DOFS];
        for (n, c) in CORNERS.iter().enumerate() {
            let moved = u(c.map(|x| (x + 1.0) / 2.0));
            out[3 * n..3 * n + 3].copy_from_slice(&moved);
        }
        out
    }

    #[test]
    fn the_stiffness_is_symmetric_and_rigid_motions_cost_nothing() {
        let k = Hexahedron::new(&PLA).stiffness;
        for r in 0..DOFS {
            for c in 0..DOFS {
                assert!((k[r][c] - k[c][r]).abs() < 1e-9 * k[0][0], "K[{r}][{c}]");
            }
        }
        // Three translations and three rotations.
        type Motion = Box<dyn Fn([f64; 3]) -> [f64; 3]>;
        let motions: [Motion; 6] = [
            Box::new(|_| [1.0, 0.0, 0.0]),
            Box::new(|_| [0.0, 1.0, 0.0]),
            Box::new(|_| [0.0, 0.0, 1.0]),
            Box::new(|[_, y, z]| [0.0, -z, y]),
            Box::new(|[x, _, z]| [z, 0.0, -x]),
            Box::new(|[x, y, _]| [-y, x, 0.0]),
        ];
        for motion in motions {
            let u = field(motion);
            let force: Vec<f64> = k.iter().map(|row| row.iter().zip(&u).map(|(k, u)| k * u).sum()).collect();
            assert!(force.iter().all(|f| f.abs() < 1e-9 * k[0][0]), "{force:?}");
        }
    }

    /// The unit cube bent about z: u = -x y, v = x² / 2 + ν (y² - z²) / 2, w = ν y z about its
    /// centre, the pure bending field of a beam along x.
    fn bent() -> [f64; DOFS] {
        let nu = PLA.poisson_ratio;
        field(|[x, y, z]| {
            let (x, y, z) = (x - 0.5, y - 0.5, z - 0.5);
            [-x * y, (x * x + nu * (y * y - z * z)) / 2.0, nu * y * z]
        })
    }

    /// The bent cube is strained exactly as the beam: εxx = -y at every Gauss point, no shear.
    /// The plain trilinear cube would show shear there, the locking the bubble modes remove.
    #[test]
    fn one_cube_bends_without_shear() {
        let g = 0.5 / 3f64.sqrt();
        for (p, strain) in Hexahedron::new(&PLA).strains(&bent(), 1.0).iter().enumerate() {
            let y = CORNERS[p][1] * g;
            assert!((strain[0] + y).abs() < 1e-12, "εxx {} at y {y}", strain[0]);
            assert!(strain[3..].iter().all(|s| s.abs() < 1e-12), "shear {strain:?}");
        }
    }

    /// The bent cube's stress at its corners is the beam's at its faces, σxx = -E y at y = ±1/2,
    /// the rest nothing: √3 times what its Gauss points carry.
    #[test]
    fn one_cube_bent_carries_the_beams_stress_at_its_faces() {
        for (p, stress) in Hexahedron::new(&PLA).corner_stresses(&bent(), 1.0).iter().enumerate() {
            let beam = -PLA.youngs_modulus_mpa * CORNERS[p][1] / 2.0;
            assert!((stress[0] - beam).abs() < 1e-9, "σxx {} at corner {p}, beam {beam}", stress[0]);
            assert!(stress[1..].iter().all(|s| s.abs() < 1e-9), "{stress:?}");
        }
    }
}
