//! A bounding-volume hierarchy over a model's triangles, queried by box (contacts), by ray
//! (thickness, picking) or for the nearest point.
//!
//! A flat binary tree of boxes split at the median of the triangles' centres along the longest
//! side, walked with a stack on the thread's own stack: the thickness field casts about ten rays
//! per sample. On the bunny's field (58,910 rays) an `rstar` R-tree took about 5,900
//! instructions a ray and 0.20 billion to build; this tree takes about 3,900 a ray and 0.12
//! billion to build (callgrind).

use glam::DVec3;

pub struct TriangleTree {
    /// The root first; a node's first child follows it.
    nodes: Vec<Node>,
    /// Triangle numbers in the order the leaves hold them.
    order: Vec<u32>,
    pub triangles: Vec<[DVec3; 3]>,
    /// How much each triangle's box is grown.
    pad: f64,
}

#[derive(Clone, Copy)]
struct Node {
    lo: DVec3,
    hi: DVec3,
    /// A leaf: its triangles are `order[start..start + count]`. Otherwise (count 0) `start` is
    /// its second child; the first follows the node.
    start: u32,
    count: u32,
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

/// Deeper than any tree of up to 2^32 triangles split at the median.
const STACK: usize = 64;
/// Leaves hold at most this many triangles.
const LEAF: usize = 4;

impl TriangleTree {
    /// `pad` grows each box, so triangles that touch have overlapping boxes despite rounding.
    pub fn new(triangles: Vec<[DVec3; 3]>, pad: f64) -> Self {
        let boxes: Vec<(DVec3, DVec3)> =
            triangles.iter().map(|[a, b, c]| (a.min(*b).min(*c) - pad, a.max(*b).max(*c) + pad)).collect();
        let centres: Vec<DVec3> = boxes.iter().map(|(lo, hi)| lo + hi).collect();
        let mut order: Vec<u32> = (0..triangles.len() as u32).collect();
        let mut nodes = Vec::with_capacity(2 * triangles.len() / LEAF + 1);
        if !triangles.is_empty() {
            build(&boxes, &centres, &mut order, 0, &mut nodes);
        }
        TriangleTree { nodes, order, triangles, pad }
    }

    /// Calls `visit(t)` for each triangle in a leaf whose box `enter` accepts, with every node on
    /// the way accepted too.
    fn walk(&self, enter: impl Fn(&Node) -> bool, mut visit: impl FnMut(usize)) {
        if self.nodes.is_empty() {
            return;
        }
        let mut stack = [0u32; STACK];
        let mut depth = 1;
        while depth > 0 {
            depth -= 1;
            let at = stack[depth] as usize;
            let node = &self.nodes[at];
            if !enter(node) {
                continue;
            }
            if node.count > 0 {
                let leaf = node.start as usize..(node.start + node.count) as usize;
                self.order[leaf].iter().for_each(|&t| visit(t as usize));
            } else {
                stack[depth] = node.start;
                stack[depth + 1] = at as u32 + 1;
                depth += 2;
            }
        }
    }

    /// Triangles whose boxes overlap the box from `lo` to `hi`.
    pub fn near(&self, lo: DVec3, hi: DVec3) -> impl Iterator<Item = usize> + '_ {
        let mut found = Vec::new();
        self.walk(|n| n.lo.cmple(hi).all() && n.hi.cmpge(lo).all(), |t| found.push(t));
        // A leaf's box holds several triangles: keep only those whose own box overlaps.
        found.into_iter().filter(move |&t| {
            let [a, b, c] = self.triangles[t];
            (a.min(b).min(c) - self.pad).cmple(hi).all() && (a.max(b).max(c) + self.pad).cmpge(lo).all()
        })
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
        let mut hits = Vec::new();
        self.each_ray_hit(origin, direction, length, |hit| hits.push(hit));
        hits.sort_by(|a, b| a.distance.total_cmp(&b.distance));
        hits
    }

    /// Calls `hit` for each triangle the ray meets no farther than `length` from its origin, in no
    /// particular order.
    pub fn each_ray_hit(&self, origin: DVec3, direction: DVec3, length: f64, mut hit: impl FnMut(Hit)) {
        let inverse = direction.recip();
        self.walk(
            |n| ray_meets_box(origin, inverse, length, n.lo, n.hi),
            |t| {
                let [p, q, r] = self.triangles[t];
                if let Some((distance, exits)) = ray_triangle(origin, direction, p, q, r)
                    && distance <= length
                {
                    hit(Hit { triangle: t, distance, exits });
                }
            },
        );
    }
}

/// Adds the node of the triangles `order` holds (from `first` on in the whole list) and, past a
/// leaf's size, its two halves split at the median of their boxes' centres (`centres`, doubled)
/// along the longest side of the centres' box.
fn build(boxes: &[(DVec3, DVec3)], centres: &[DVec3], order: &mut [u32], first: usize, nodes: &mut Vec<Node>) {
    let (mut lo, mut hi) = (DVec3::INFINITY, DVec3::NEG_INFINITY);
    let (mut centre_lo, mut centre_hi) = (DVec3::INFINITY, DVec3::NEG_INFINITY);
    for &t in order.iter() {
        let (a, b) = boxes[t as usize];
        (lo, hi) = (lo.min(a), hi.max(b));
        let c = centres[t as usize];
        (centre_lo, centre_hi) = (centre_lo.min(c), centre_hi.max(c));
    }
    let at = nodes.len();
    if order.len() <= LEAF {
        nodes.push(Node { lo, hi, start: first as u32, count: order.len() as u32 });
        return;
    }
    nodes.push(Node { lo, hi, start: 0, count: 0 });
    let axis = (centre_hi - centre_lo).max_position();
    let half = order.len() / 2;
    order.select_nth_unstable_by(half, |&a, &b| centres[a as usize][axis].total_cmp(&centres[b as usize][axis]));
    let (first_half, second_half) = order.split_at_mut(half);
    build(boxes, centres, first_half, first, nodes);
    nodes[at].start = nodes.len() as u32;
    build(boxes, centres, second_half, first + half, nodes);
}

/// The slab test: does the ray meet the box at a distance from zero to `length`?
fn ray_meets_box(origin: DVec3, inverse: DVec3, length: f64, lo: DVec3, hi: DVec3) -> bool {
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
