//! Exact contact between two triangles, with exact orientation predicates (Shewchuk's, from the
//! `robust` crate), so touching faces of Blocks primitives are found however they are placed.

use glam::{DVec2, DVec3};
use robust::{Coord, Coord3D, orient2d, orient3d};
use serde::Serialize;

/// How two parts of a model touch, weakest first.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum ContactKind {
    /// They meet at a point.
    Point,
    /// They meet along a line.
    Edge,
    /// Faces lie on each other, outsides facing: touching solids.
    Face,
    /// The volumes interpenetrate.
    Overlap,
    /// One lies wholly inside the other, touching nowhere.
    Inside,
}

type Triangle = [DVec3; 3];

fn c3(p: DVec3) -> Coord3D<f64> {
    Coord3D { x: p.x, y: p.y, z: p.z }
}

/// The side of the plane of `t` that `p` is on: +1, -1, or 0 exactly on it.
fn side(t: &Triangle, p: DVec3) -> i32 {
    let o = orient3d(c3(t[0]), c3(t[1]), c3(t[2]), c3(p));
    (o > 0.0) as i32 - (o < 0.0) as i32
}

fn sign(x: f64) -> i32 {
    (x > 0.0) as i32 - (x < 0.0) as i32
}

/// How triangles `a` and `b` touch, or `None` when they do not (closed triangles: touching counts).
pub fn triangle_contact(a: &Triangle, b: &Triangle) -> Option<ContactKind> {
    let da = a.map(|p| side(b, p));
    let db = b.map(|p| side(a, p));
    let separated = |d: [i32; 3]| d.iter().all(|&s| s > 0) || d.iter().all(|&s| s < 0);
    if separated(da) || separated(db) {
        return None;
    }
    if da == [0, 0, 0] {
        return coplanar_contact(a, b);
    }
    let edges = |t: &Triangle| [(t[0], t[1]), (t[1], t[2]), (t[2], t[0])];
    if edges(a).iter().any(|&(p, q)| crosses_interior(p, q, b))
        || edges(b).iter().any(|&(p, q)| crosses_interior(p, q, a))
    {
        return Some(ContactKind::Overlap);
    }
    let touching =
        edges(a).iter().any(|&(p, q)| segment_meets(p, q, b)) || edges(b).iter().any(|&(p, q)| segment_meets(p, q, a));
    if !touching {
        return None;
    }
    let zeros = |d: [i32; 3]| d.iter().filter(|&&s| s == 0).count();
    Some(if zeros(da) >= 2 || zeros(db) >= 2 { ContactKind::Edge } else { ContactKind::Point })
}

/// Segment pq passes strictly through the inside of triangle t.
fn crosses_interior(p: DVec3, q: DVec3, t: &Triangle) -> bool {
    if side(t, p) * side(t, q) >= 0 {
        return false;
    }
    let o = [(t[0], t[1]), (t[1], t[2]), (t[2], t[0])].map(|(u, v)| sign(orient3d(c3(p), c3(q), c3(u), c3(v))));
    o.iter().all(|&s| s > 0) || o.iter().all(|&s| s < 0)
}

/// Segment pq meets closed triangle t.
fn segment_meets(p: DVec3, q: DVec3, t: &Triangle) -> bool {
    let (sp, sq) = (side(t, p), side(t, q));
    if sp * sq > 0 {
        return false;
    }
    if sp == 0 && sq == 0 {
        let (drop, _) = dominant_axis(t);
        let tri2 = t.map(|x| project(x, drop));
        return !separated_2d(&[project(p, drop), project(q, drop)], &tri2, false)
            && !separated_2d(&tri2, &[project(p, drop), project(q, drop)], false);
    }
    let o = [(t[0], t[1]), (t[1], t[2]), (t[2], t[0])].map(|(u, v)| sign(orient3d(c3(p), c3(q), c3(u), c3(v))));
    !(o.contains(&1) && o.contains(&-1))
}

fn normal(t: &Triangle) -> DVec3 {
    (t[1] - t[0]).cross(t[2] - t[0])
}

/// The axis to drop when projecting a plane to 2D (its normal's largest component), and the
/// normal's sign along it.
fn dominant_axis(t: &Triangle) -> (usize, f64) {
    let n = normal(t);
    let a = n.abs();
    let axis = if a.x >= a.y && a.x >= a.z {
        0
    } else if a.y >= a.z {
        1
    } else {
        2
    };
    (axis, n[axis].signum())
}

fn project(p: DVec3, drop: usize) -> DVec2 {
    match drop {
        0 => DVec2::new(p.y, p.z),
        1 => DVec2::new(p.z, p.x),
        _ => DVec2::new(p.x, p.y),
    }
}

fn o2(a: DVec2, b: DVec2, c: DVec2) -> i32 {
    sign(orient2d(Coord { x: a.x, y: a.y }, Coord { x: b.x, y: b.y }, Coord { x: c.x, y: c.y }))
}

/// Whether an edge of polygon `by` (a triangle or a segment) separates `other` from it:
/// strictly when `strict`, or with `other` allowed to touch the edge's line.
fn separated_2d(by: &[DVec2], other: &[DVec2], strict: bool) -> bool {
    let n = by.len();
    // A triangle's edges are walked counter-clockwise; a segment's line is tried on both sides.
    let orientation = if n == 3 { o2(by[0], by[1], by[2]) } else { 1 };
    if orientation == 0 {
        return false;
    }
    let pairs: Vec<(DVec2, DVec2)> =
        if n == 3 { (0..3).map(|k| (by[k], by[(k + 1) % 3])).collect() } else { vec![(by[0], by[1]), (by[1], by[0])] };
    pairs.iter().any(|&(u, v)| {
        other.iter().all(|&w| {
            let s = o2(u, v, w) * orientation;
            if strict { s < 0 } else { s <= 0 }
        })
    })
}

fn coplanar_contact(a: &Triangle, b: &Triangle) -> Option<ContactKind> {
    let (drop, _) = dominant_axis(a);
    let (pa, pb) = (a.map(|p| project(p, drop)), b.map(|p| project(p, drop)));
    if separated_2d(&pa, &pb, true) || separated_2d(&pb, &pa, true) {
        return None;
    }
    let interiors_overlap = !separated_2d(&pa, &pb, false) && !separated_2d(&pb, &pa, false);
    if interiors_overlap {
        // Facing the same way, both solids are on the same side: they overlap.
        return Some(if normal(a).dot(normal(b)) > 0.0 { ContactKind::Overlap } else { ContactKind::Face });
    }
    let on_line = |by: &[DVec2; 3], other: &[DVec2; 3]| {
        (0..3).any(|k| other.iter().filter(|&&w| o2(by[k], by[(k + 1) % 3], w) == 0).count() >= 2)
    };
    Some(if on_line(&pa, &pb) || on_line(&pb, &pa) { ContactKind::Edge } else { ContactKind::Point })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn t(a: [f64; 3], b: [f64; 3], c: [f64; 3]) -> Triangle {
        [DVec3::from_array(a), DVec3::from_array(b), DVec3::from_array(c)]
    }

    #[test]
    fn separate_triangles() {
        let a = t([0., 0., 0.], [1., 0., 0.], [0., 1., 0.]);
        let b = t([0., 0., 1.], [1., 0., 1.], [0., 1., 1.]);
        assert_eq!(triangle_contact(&a, &b), None);
        let c = t([2., 0., 0.], [3., 0., 0.], [2., 1., 0.]);
        assert_eq!(triangle_contact(&a, &c), None, "coplanar, apart");
    }

    #[test]
    fn piercing_triangles_overlap() {
        let a = t([0., 0., 0.], [2., 0., 0.], [0., 2., 0.]);
        let b = t([0.5, 0.5, -1.], [0.5, 0.5, 1.], [1.5, 0.2, 0.]);
        assert_eq!(triangle_contact(&a, &b), Some(ContactKind::Overlap));
    }

    #[test]
    fn facing_coplanar_triangles_touch_by_face() {
        let a = t([0., 0., 0.], [2., 0., 0.], [0., 2., 0.]);
        let b = t([0., 0., 0.], [0., 2., 0.], [2., 0., 0.]); // reversed: outsides face each other
        assert_eq!(triangle_contact(&a, &b), Some(ContactKind::Face));
        assert_eq!(triangle_contact(&a, &a), Some(ContactKind::Overlap));
    }

    #[test]
    fn edge_and_point_contacts() {
        let a = t([0., 0., 0.], [1., 0., 0.], [0., 1., 0.]);
        let along_edge = t([0., 0., 0.], [1., 0., 0.], [0., 0., 1.]);
        assert_eq!(triangle_contact(&a, &along_edge), Some(ContactKind::Edge));
        let coplanar_edge = t([0., 0., 0.], [1., 0., 0.], [0., -1., 0.]);
        assert_eq!(triangle_contact(&a, &coplanar_edge), Some(ContactKind::Edge));
        let at_corner = t([1., 0., 0.], [2., 0., 1.], [2., 1., 1.]);
        assert_eq!(triangle_contact(&a, &at_corner), Some(ContactKind::Point));
    }
}
