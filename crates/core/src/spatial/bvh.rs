//! A bounding-volume hierarchy over a model's triangles: an R-tree (the `rstar` crate) of their
//! boxes, queried by box (contacts), by ray (thickness, picking) or for the nearest point.

use glam::DVec3;
use rstar::{AABB, RTree, RTreeObject, SelectionFunction, primitives::GeomWithData, primitives::Rectangle};

type TriangleBox = GeomWithData<Rectangle<[f64; 3]>, usize>;

pub struct TriangleTree {
    tree: RTree<TriangleBox>,
    pub triangles: Vec<[DVec3; 3]>,
}

/// Where a ray meets a triangle.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Hit {
    pub triangle: usize,
    /// Distance along the ray (its direction is a unit vector).
    pub distance: f64,
    /// The ray leaves through the triangle's outside (it runs along the triangle's normal).
    pub exits: bool,
}

impl TriangleTree {
    /// `pad` grows each box, so triangles that touch have overlapping boxes despite rounding.
    pub fn new(triangles: Vec<[DVec3; 3]>, pad: f64) -> Self {
        let boxes = triangles
            .iter()
            .enumerate()
            .map(|(t, [a, b, c])| {
                let (lo, hi) = (a.min(*b).min(*c) - pad, a.max(*b).max(*c) + pad);
                GeomWithData::new(Rectangle::from_corners(lo.to_array(), hi.to_array()), t)
            })
            .collect();
        TriangleTree { tree: RTree::bulk_load(boxes), triangles }
    }

    /// Triangles whose boxes overlap the box of triangle `t`.
    pub fn near(&self, lo: DVec3, hi: DVec3) -> impl Iterator<Item = usize> + '_ {
        self.tree.locate_in_envelope_intersecting(AABB::from_corners(lo.to_array(), hi.to_array())).map(|b| b.data)
    }

    /// The nearest point to `p` within `within` on a triangle that `keep` accepts, and its triangle.
    pub fn nearest_where(&self, p: DVec3, within: f64, keep: impl Fn(usize) -> bool) -> Option<(usize, DVec3)> {
        self.near(p - within, p + within)
            .filter(|&t| keep(t))
            .map(|t| (t, closest_point_on_triangle(p, self.triangles[t])))
            .filter(|(_, q)| q.distance(p) <= within)
            .min_by(|(_, a), (_, b)| a.distance(p).total_cmp(&b.distance(p)))
    }

    /// Every triangle the ray from `origin` along unit `direction` meets, nearest first.
    pub fn ray_hits(&self, origin: DVec3, direction: DVec3) -> Vec<Hit> {
        self.ray_hits_within(origin, direction, f64::INFINITY)
    }

    /// The triangles the ray meets no farther than `length` from its origin, nearest first.
    pub fn ray_hits_within(&self, origin: DVec3, direction: DVec3, length: f64) -> Vec<Hit> {
        let inverse = direction.recip();
        let mut hits: Vec<Hit> = self
            .tree
            .locate_with_selection_function(RayBoxes { origin, inverse, length })
            .filter_map(|b| {
                let [p, q, r] = self.triangles[b.data];
                ray_triangle(origin, direction, p, q, r).map(|(distance, exits)| Hit {
                    triangle: b.data,
                    distance,
                    exits,
                })
            })
            .filter(|h| h.distance <= length)
            .collect();
        hits.sort_by(|a, b| a.distance.total_cmp(&b.distance));
        hits
    }
}

struct RayBoxes {
    origin: DVec3,
    inverse: DVec3,
    length: f64,
}

impl SelectionFunction<TriangleBox> for RayBoxes {
    fn should_unpack_parent(&self, envelope: &AABB<[f64; 3]>) -> bool {
        ray_meets_box(self.origin, self.inverse, self.length, envelope)
    }

    fn should_unpack_leaf(&self, leaf: &TriangleBox) -> bool {
        ray_meets_box(self.origin, self.inverse, self.length, &leaf.envelope())
    }
}

/// The slab test: does the ray meet the box at a distance from zero to `length`?
fn ray_meets_box(origin: DVec3, inverse: DVec3, length: f64, envelope: &AABB<[f64; 3]>) -> bool {
    let (lo, hi) = (DVec3::from_array(envelope.lower()), DVec3::from_array(envelope.upper()));
    let (t1, t2) = ((lo - origin) * inverse, (hi - origin) * inverse);
    // NaN (a zero direction component on a slab face) is skipped by min/max.
    let near = t1.min(t2).max_element();
    let far = t1.max(t2).min_element();
    far >= near.max(0.0) && near <= length
}

/// Möller-Trumbore: the distance to the triangle, and whether the ray runs along its normal.
fn ray_triangle(origin: DVec3, direction: DVec3, a: DVec3, b: DVec3, c: DVec3) -> Option<(f64, bool)> {
    let (e1, e2) = (b - a, c - a);
    let p = direction.cross(e2);
    let det = e1.dot(p);
    if det.abs() < 1e-14 * e1.length_squared().max(e2.length_squared()) {
        return None;
    }
    let s = origin - a;
    let u = s.dot(p) / det;
    if !(0.0..=1.0).contains(&u) {
        return None;
    }
    let q = s.cross(e1);
    let v = direction.dot(q) / det;
    if v < 0.0 || u + v > 1.0 {
        return None;
    }
    let t = e2.dot(q) / det;
    // det < 0: the ray runs along the normal e1 x e2, out of the triangle's solid.
    (t > 0.0).then_some((t, det < 0.0))
}

/// The point of triangle `[a, b, c]` nearest to `p` (Ericson, Real-Time Collision Detection 5.1.5).
fn closest_point_on_triangle(p: DVec3, [a, b, c]: [DVec3; 3]) -> DVec3 {
    let (ab, ac, ap) = (b - a, c - a, p - a);
    let (d1, d2) = (ab.dot(ap), ac.dot(ap));
    if d1 <= 0.0 && d2 <= 0.0 {
        return a;
    }
    let bp = p - b;
    let (d3, d4) = (ab.dot(bp), ac.dot(bp));
    if d3 >= 0.0 && d4 <= d3 {
        return b;
    }
    let vc = d1 * d4 - d3 * d2;
    if vc <= 0.0 && d1 >= 0.0 && d3 <= 0.0 {
        return a + ab * (d1 / (d1 - d3));
    }
    let cp = p - c;
    let (d5, d6) = (ab.dot(cp), ac.dot(cp));
    if d6 >= 0.0 && d5 <= d6 {
        return c;
    }
    let vb = d5 * d2 - d1 * d6;
    if vb <= 0.0 && d2 >= 0.0 && d6 <= 0.0 {
        return a + ac * (d2 / (d2 - d6));
    }
    let va = d3 * d6 - d5 * d4;
    if va <= 0.0 && d4 - d3 >= 0.0 && d5 - d6 >= 0.0 {
        return b + (c - b) * ((d4 - d3) / ((d4 - d3) + (d5 - d6)));
    }
    let denominator = 1.0 / (va + vb + vc);
    a + ab * (vb * denominator) + ac * (vc * denominator)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ray_hits_in_order_with_direction() {
        let floor = [DVec3::new(-1., 0., -1.), DVec3::new(-1., 0., 1.), DVec3::new(1., 0., 0.)]; // normal +y
        let ceiling = floor.map(|p| p + DVec3::Y * 2.0);
        let tree = TriangleTree::new(vec![ceiling, floor], 0.0);
        let hits = tree.ray_hits(DVec3::new(0.0, -1.0, 0.0), DVec3::Y);
        assert_eq!(hits.len(), 2);
        assert_eq!((hits[0].triangle, hits[0].distance, hits[0].exits), (1, 1.0, true));
        assert_eq!((hits[1].triangle, hits[1].distance), (0, 3.0));
        assert!(tree.ray_hits(DVec3::new(5.0, -1.0, 0.0), DVec3::Y).is_empty());
        assert!(tree.ray_hits(DVec3::new(0.0, 5.0, 0.0), DVec3::Y).is_empty(), "behind the origin");
    }
}
