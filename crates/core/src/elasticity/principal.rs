//! Principal stresses and their directions, by Jacobi rotations of the symmetric 3 × 3 tensor.

use glam::{DMat3, DVec3};

/// A stress tensor's principal values (MPa) with their unit directions, largest first.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Principal {
    pub values: [f64; 3],
    pub directions: [DVec3; 3],
}

/// The principal stresses of `[xx, yy, zz, xy, yz, zx]`.
///
/// ```
/// use printready_core::elasticity::principal::principal;
///
/// // Pure shear in the x-y plane: 5 MPa along the diagonal, -5 across it.
/// let p = principal([0.0, 0.0, 0.0, 5.0, 0.0, 0.0]);
/// assert!((p.values[0] - 5.0).abs() < 1e-12 && (p.values[2] + 5.0).abs() < 1e-12);
/// assert!((p.directions[0].x.abs() - 0.5f64.sqrt()).abs() < 1e-9);
/// ```
pub fn principal([xx, yy, zz, xy, yz, zx]: [f64; 6]) -> Principal {
    let mut a = [xx, xy, zx, xy, yy, yz, zx, yz, zz];
    let mut v = DMat3::IDENTITY.to_cols_array();
    diagonalise(&mut a, &mut v, 3);
    let mut order = [0, 1, 2];
    order.sort_by(|&i, &j| a[4 * j].total_cmp(&a[4 * i]));
    let direction = |i: usize| DVec3::new(v[i], v[3 + i], v[6 + i]).normalize_or_zero();
    Principal { values: order.map(|i| a[4 * i]), directions: order.map(direction) }
}

/// Diagonalises the symmetric `n × n` matrix `a` (by rows) by cyclic Jacobi rotations: `a` ends
/// with the eigenvalues on its diagonal, and the rotations are applied to `v`'s columns (start it
/// as the identity and its columns become the eigenvectors).
pub fn diagonalise(a: &mut [f64], v: &mut [f64], n: usize) {
    let scale = a.iter().fold(0.0f64, |m, x| m.max(x.abs()));
    for _ in 0..100 {
        let off: f64 = (0..n).flat_map(|p| (p + 1..n).map(move |q| (p, q))).map(|(p, q)| a[p * n + q].abs()).sum();
        if off <= 1e-15 * scale || scale == 0.0 {
            break;
        }
        for p in 0..n {
            for q in p + 1..n {
                if a[p * n + q] == 0.0 {
                    continue;
                }
                // The rotation in the p-q plane that zeroes a[p][q].
                let theta = (a[q * n + q] - a[p * n + p]) / (2.0 * a[p * n + q]);
                let t = theta.signum() / (theta.abs() + (theta * theta + 1.0).sqrt());
                let c = 1.0 / (t * t + 1.0).sqrt();
                let s = t * c;
                for m in [&mut *a, &mut *v] {
                    for row in m.chunks_exact_mut(n) {
                        let (kp, kq) = (row[p], row[q]);
                        row[p] = c * kp - s * kq;
                        row[q] = s * kp + c * kq;
                    }
                }
                for k in 0..n {
                    let (pk, qk) = (a[p * n + k], a[q * n + k]);
                    a[p * n + k] = c * pk - s * qk;
                    a[q * n + k] = s * pk + c * qk;
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_tensor_is_rebuilt_from_its_principal_stresses() {
        let stress = [3.0, -1.0, 2.0, 0.7, -1.3, 0.4];
        let p = principal(stress);
        let mut rebuilt = DMat3::ZERO;
        for (value, n) in p.values.iter().zip(p.directions) {
            rebuilt += *value * DMat3::from_cols(n * n.x, n * n.y, n * n.z);
        }
        let [xx, yy, zz, xy, yz, zx] = stress;
        let want = DMat3::from_cols_array_2d(&[[xx, xy, zx], [xy, yy, yz], [zx, yz, zz]]);
        assert!(rebuilt.abs_diff_eq(want, 1e-9), "{rebuilt} against {want}");
        assert!(p.values[0] >= p.values[1] && p.values[1] >= p.values[2]);
    }
}
