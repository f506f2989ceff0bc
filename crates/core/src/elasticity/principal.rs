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
    let mut a = [[xx, xy, zx], [xy, yy, yz], [zx, yz, zz]];
    // The rotations so far, by rows: its columns become the directions.
    let mut v = DMat3::IDENTITY.to_cols_array_2d();
    let scale = a.iter().flatten().fold(0.0f64, |m, x| m.max(x.abs()));
    for _ in 0..50 {
        let off = a[0][1].abs() + a[1][2].abs() + a[0][2].abs();
        if off <= 1e-15 * scale || scale == 0.0 {
            break;
        }
        for (p, q) in [(0, 1), (1, 2), (0, 2)] {
            if a[p][q] == 0.0 {
                continue;
            }
            // The rotation in the p-q plane that zeroes a[p][q].
            let theta = (a[q][q] - a[p][p]) / (2.0 * a[p][q]);
            let t = theta.signum() / (theta.abs() + (theta * theta + 1.0).sqrt());
            let c = 1.0 / (t * t + 1.0).sqrt();
            let s = t * c;
            for row in &mut a {
                let (akp, akq) = (row[p], row[q]);
                row[p] = c * akp - s * akq;
                row[q] = s * akp + c * akq;
            }
            let (row_p, row_q) = (a[p], a[q]);
            a[p] = std::array::from_fn(|k| c * row_p[k] - s * row_q[k]);
            a[q] = std::array::from_fn(|k| s * row_p[k] + c * row_q[k]);
            for row in &mut v {
                let (vp, vq) = (row[p], row[q]);
                row[p] = c * vp - s * vq;
                row[q] = s * vp + c * vq;
            }
        }
    }
    let mut order = [0, 1, 2];
    order.sort_by(|&i, &j| a[j][j].total_cmp(&a[i][i]));
    let direction = |i: usize| DVec3::new(v[0][i], v[1][i], v[2][i]).normalize_or_zero();
    Principal { values: order.map(|i| a[i][i]), directions: order.map(direction) }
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
