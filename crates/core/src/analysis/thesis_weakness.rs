//! The thesis's strength detector (chapter 4.5, Table 4.2), kept as a baseline: reported, never
//! used for the verdict.
//!
//! The model is normalised to a longest side of 1 and cut every `crossSectionDistance` along x,
//! y and z. The points where a cut crosses mesh edges form a graph (two points per cut triangle);
//! each connected part is reduced to its outline by walking from its lowest point and always
//! taking the neighbour at the largest clockwise angle (so a Blocks brush stroke, whose edges can
//! carry three triangles, still gives one outline). Each outline point gets weakness from a sharp
//! angle there and from every line of the outline that passes closer than `thinDistance`; the
//! weakness goes half to each of the two vertices of the edge the point lies on, more to the
//! nearer. A vertex whose weakness, summed over all cuts, passes `approvedWeakness` rejects the
//! model.
//!
//! Where the thesis's text leaves a detail open: the sharp-angle and thin-distance weights grow
//! linearly from 0 at the threshold to the full weight at an angle or distance of zero; a line
//! "goes in the direction of the point", and does not count, when it ends at the point or when the
//! way from its nearest point to the point is within 45 degrees of the line itself (as for the
//! next line along a finely divided straight run or curve); the walk's starting point is part of
//! the outline (the listing never adds it).

use crate::mesh::model::Model;
use serde::Serialize;
// foldhash: the points of a cut are hashed by the million, and SipHash's protection against
// crafted keys buys nothing here.
use foldhash::{HashMap, HashMapExt};
use std::collections::VecDeque;
use std::f64::consts::FRAC_1_SQRT_2;

/// Table 4.2.
pub const CROSS_SECTION_DISTANCE: f64 = 0.01;
pub const SHARP_ANGLE_DEG: f64 = 60.0;
pub const SHARP_ANGLE_WEIGHT: f64 = 1.0;
pub const THIN_DISTANCE: f64 = 0.005;
pub const THIN_DISTANCE_WEIGHT: f64 = 1.0;
pub const APPROVED_WEAKNESS: f64 = 100.0;

#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct ThesisWeakness {
    pub max_weakness: f64,
    /// Vertices over `approvedWeakness`.
    pub weak_vertices: usize,
    pub approved: bool,
    /// Each vertex's weakness, for colouring.
    #[serde(skip)]
    pub vertex_weakness: Vec<f64>,
}

/// A point where a cut crosses a mesh edge from `edge.0` to `edge.1`, a fraction `t` along it.
#[derive(Clone, Copy)]
struct Crossing {
    at: [f64; 2],
    edge: (u32, u32),
    t: f64,
}

/// Runs the thesis's detector on the whole mesh.
pub fn analyse(model: &Model) -> ThesisWeakness {
    let (lo, hi) = model.bounds();
    let longest = (hi - lo).max_element();
    let mut weakness = vec![0.0; model.positions.len()];
    if longest > 0.0 {
        let positions: Vec<[f64; 3]> = model.positions.iter().map(|p| ((*p - lo) / longest).to_array()).collect();
        let triangles: Vec<[u32; 3]> = model.triangles.iter().map(|t| t.vertices).collect();
        // Each axis's cuts in four interleaved shares, so that every core has work to the end.
        let tasks: Vec<(usize, usize)> = (0..3).flat_map(|axis| (0..SHARES).map(move |share| (axis, share))).collect();
        let per_task =
            crate::parallel::map(&tasks, |&(axis, share)| cuts_weakness(&positions, &triangles, axis, share));
        for w in per_task {
            weakness.iter_mut().zip(w).for_each(|(total, w)| *total += w);
        }
    }
    let max_weakness = weakness.iter().copied().fold(0.0, f64::max);
    let weak_vertices = weakness.iter().filter(|&&w| w > APPROVED_WEAKNESS).count();
    ThesisWeakness {
        max_weakness: crate::numbers::round_to(max_weakness, 1e-6),
        weak_vertices,
        approved: weak_vertices == 0,
        vertex_weakness: weakness,
    }
}

const SHARES: usize = 4;

/// The weakness that one share of the cuts along an axis (those numbered `share` modulo
/// [`SHARES`]) gives each vertex.
fn cuts_weakness(positions: &[[f64; 3]], triangles: &[[u32; 3]], axis: usize, share: usize) -> Vec<f64> {
    let extent = positions.iter().map(|p| p[axis]).fold(0.0, f64::max);
    // count = (highest - lowest) / crossSectionDistance, cuts at lowest + i * distance.
    let count = (extent / CROSS_SECTION_DISTANCE) as usize;
    let mut per_cut: Vec<Vec<usize>> = vec![Vec::new(); count];
    for (t, tri) in triangles.iter().enumerate() {
        let h = tri.map(|v| positions[v as usize][axis]);
        let (lo, hi) = (h[0].min(h[1]).min(h[2]), h[0].max(h[1]).max(h[2]));
        let first = (lo / CROSS_SECTION_DISTANCE).floor().max(0.0) as usize;
        let last = ((hi / CROSS_SECTION_DISTANCE).ceil() as usize).min(count);
        for (i, cut) in per_cut.iter_mut().enumerate().take(last).skip(first) {
            if i % SHARES == share {
                cut.push(t);
            }
        }
    }
    // In-plane axes as the thesis walks them: "lowest" is y for cuts along x and z, z along y.
    let (right, up) = match axis {
        0 => (2, 1),
        1 => (0, 2),
        _ => (0, 1),
    };
    let mut weakness = vec![0.0; positions.len()];
    for (i, candidates) in per_cut.iter().enumerate().skip(share).step_by(SHARES) {
        let height = i as f64 * CROSS_SECTION_DISTANCE;
        // Points are told apart by position (to a billionth of the model, past rounding), as the
        // thesis's graph is a set of points: where the cut passes through a vertex, the crossings
        // of its edges are one point.
        let mut points: Vec<Crossing> = Vec::new();
        let mut number: HashMap<[i64; 2], usize> = HashMap::with_capacity(2 * candidates.len());
        let mut node = |(a, b): (u32, u32)| {
            let (pa, pb) = (positions[a as usize], positions[b as usize]);
            let t = (height - pa[axis]) / (pb[axis] - pa[axis]);
            let along = |c: usize| pa[c] + (pb[c] - pa[c]) * t;
            let at = [along(right), along(up)];
            *number.entry(at.map(|x| (x * 1e9).round() as i64)).or_insert_with(|| {
                points.push(Crossing { at, edge: (a, b), t });
                points.len() - 1
            })
        };
        let mut edges = Vec::new();
        for &t in candidates {
            let tri = triangles[t];
            let above = tri.map(|v| positions[v as usize][axis] > height);
            // A plane crosses none or two of a triangle's edges.
            let mut crossed = (0..3).filter(|&k| above[k] != above[(k + 1) % 3]);
            if let (Some(k), Some(l)) = (crossed.next(), crossed.next()) {
                let (a, b) = (node((tri[k], tri[(k + 1) % 3])), node((tri[l], tri[(l + 1) % 3])));
                if a != b {
                    edges.push((a, b));
                }
            }
        }
        let graph = Graph::new(points.len(), &edges);
        for part in connected_parts(&graph) {
            let outline = find_outline(&graph, &part, |n| points[n].at);
            let at: Vec<[f64; 2]> = outline.iter().map(|&n| points[n].at).collect();
            for (&n, w) in outline.iter().zip(outline_weakness(&at)) {
                let Crossing { edge: (a, b), t, .. } = points[n];
                // Half to each source vertex, more to the nearer one.
                weakness[a as usize] += w / 2.0 * (1.0 - t);
                weakness[b as usize] += w / 2.0 * t;
            }
        }
    }
    weakness
}

/// A cut's points and the lines between them: each point's neighbours, in the order the lines
/// were added.
struct Graph {
    /// Point `n`'s neighbours are `neighbours[first[n]..first[n + 1]]`.
    first: Vec<usize>,
    neighbours: Vec<usize>,
}

impl Graph {
    fn new(points: usize, lines: &[(usize, usize)]) -> Graph {
        let mut first = vec![0; points + 1];
        for &(a, b) in lines {
            first[a + 1] += 1;
            first[b + 1] += 1;
        }
        for n in 0..points {
            first[n + 1] += first[n];
        }
        let mut next = first.clone();
        let mut neighbours = vec![0; first[points]];
        for &(a, b) in lines {
            for (from, to) in [(a, b), (b, a)] {
                neighbours[next[from]] = to;
                next[from] += 1;
            }
        }
        Graph { first, neighbours }
    }

    fn len(&self) -> usize {
        self.first.len() - 1
    }

    fn of(&self, n: usize) -> &[usize] {
        &self.neighbours[self.first[n]..self.first[n + 1]]
    }
}

/// The connected parts of a cut's graph (the thesis's FindConnectedGraph), in a fixed order.
fn connected_parts(graph: &Graph) -> Vec<Vec<usize>> {
    let mut seen = vec![false; graph.len()];
    let mut parts = Vec::new();
    for start in 0..graph.len() {
        if seen[start] || graph.of(start).is_empty() {
            continue;
        }
        seen[start] = true;
        let mut part = vec![start];
        let mut queue = VecDeque::from([start]);
        while let Some(n) = queue.pop_front() {
            for &m in graph.of(n) {
                if !seen[m] {
                    seen[m] = true;
                    part.push(m);
                    queue.push_back(m);
                }
            }
        }
        parts.push(part);
    }
    parts
}

/// The thesis's FindOutline: from the lowest point, with the previous point one unit to its
/// right, always on to the neighbour at the largest clockwise angle.
fn find_outline(graph: &Graph, part: &[usize], point: impl Fn(usize) -> [f64; 2]) -> Vec<usize> {
    let start = *part
        .iter()
        .min_by(|&&a, &&b| {
            let (pa, pb) = (point(a), point(b));
            pa[1].total_cmp(&pb[1]).then(pa[0].total_cmp(&pb[0]))
        })
        .expect("a part has a point");
    let mut outline = vec![start];
    let mut previous = {
        let p = point(start);
        [p[0] + 1.0, p[1]]
    };
    let mut current = start;
    loop {
        let c = point(current);
        let back = [previous[0] - c[0], previous[1] - c[1]];
        let next = graph.of(current).iter().copied().max_by(|&a, &b| {
            let angle = |n: usize| {
                let p = point(n);
                clockwise_angle(back, [p[0] - c[0], p[1] - c[1]])
            };
            angle(a).total_cmp(&angle(b))
        });
        let Some(next) = next else { break };
        previous = c;
        current = next;
        if current == start || outline.len() >= part.len() {
            break;
        }
        outline.push(current);
    }
    outline
}

/// The angle from `a` to `b` turning clockwise, in [0, 2π).
fn clockwise_angle(a: [f64; 2], b: [f64; 2]) -> f64 {
    let counterclockwise = (a[0] * b[1] - a[1] * b[0]).atan2(a[0] * b[0] + a[1] * b[1]);
    (-counterclockwise).rem_euclid(std::f64::consts::TAU)
}

/// Each outline point's weakness: from a sharp angle at it, and from each line of the outline
/// that passes it closer than the thin distance.
fn outline_weakness(points: &[[f64; 2]]) -> Vec<f64> {
    let n = points.len();
    if n < 3 {
        return vec![0.0; n];
    }
    let sub = |a: [f64; 2], b: [f64; 2]| [a[0] - b[0], a[1] - b[1]];
    let dot = |a: [f64; 2], b: [f64; 2]| a[0] * b[0] + a[1] * b[1];
    // The lines in cells of the thin distance, so each point looks only at lines near it.
    let cell = |p: [f64; 2]| ((p[0] / THIN_DISTANCE).floor() as i64, (p[1] / THIN_DISTANCE).floor() as i64);
    let mut line_cells: Vec<((i64, i64), usize)> = Vec::with_capacity(n);
    for j in 0..n {
        let (a, b) = (cell(points[j]), cell(points[(j + 1) % n]));
        for x in a.0.min(b.0)..=a.0.max(b.0) {
            for y in a.1.min(b.1)..=a.1.max(b.1) {
                line_cells.push(((x, y), j));
            }
        }
    }
    // Each cell's lines, in the order of the outline, as a stretch of the sorted list.
    line_cells.sort_unstable();
    let mut lines: HashMap<(i64, i64), std::ops::Range<usize>> = HashMap::with_capacity(line_cells.len());
    for (k, &(c, _)) in line_cells.iter().enumerate() {
        lines.entry(c).or_insert(k..k).end = k + 1;
    }
    let mut seen = vec![usize::MAX; n];
    (0..n)
        .map(|i| {
            let p = points[i];
            let (prev, next) = (points[(i + n - 1) % n], points[(i + 1) % n]);
            let (a, b) = (sub(prev, p), sub(next, p));
            let lengths = dot(a, a).sqrt() * dot(b, b).sqrt();
            let mut w = 0.0;
            if lengths > 0.0 {
                let angle = (dot(a, b) / lengths).clamp(-1.0, 1.0).acos().to_degrees();
                if angle < SHARP_ANGLE_DEG {
                    w += SHARP_ANGLE_WEIGHT * (SHARP_ANGLE_DEG - angle) / SHARP_ANGLE_DEG;
                }
            }
            let (cx, cy) = cell(p);
            for x in cx - 1..=cx + 1 {
                for y in cy - 1..=cy + 1 {
                    for &(_, j) in lines.get(&(x, y)).map_or(&[][..], |r| &line_cells[r.clone()]) {
                        if seen[j] == i || j == i || (j + 1) % n == i {
                            continue;
                        }
                        seen[j] = i;
                        let (s, e) = (points[j], points[(j + 1) % n]);
                        let d = sub(e, s);
                        let length2 = dot(d, d);
                        if length2 == 0.0 {
                            continue;
                        }
                        let t = (dot(sub(p, s), d) / length2).clamp(0.0, 1.0);
                        let foot = [s[0] + d[0] * t, s[1] + d[1] * t];
                        let away = sub(p, foot);
                        let distance = dot(away, away).sqrt();
                        let heading_at_point = dot(away, d).abs() > FRAC_1_SQRT_2 * distance * length2.sqrt();
                        if distance < THIN_DISTANCE && !heading_at_point {
                            w += THIN_DISTANCE_WEIGHT * (THIN_DISTANCE - distance) / THIN_DISTANCE;
                        }
                    }
                }
            }
            w
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn clockwise_angles() {
        let east = [1.0, 0.0];
        assert!((clockwise_angle(east, [0.0, -1.0]) - std::f64::consts::FRAC_PI_2).abs() < 1e-12);
        assert!((clockwise_angle(east, [0.0, 1.0]) - 3.0 * std::f64::consts::FRAC_PI_2).abs() < 1e-12);
        assert_eq!(clockwise_angle(east, east), 0.0);
    }

    #[test]
    fn a_square_has_no_weak_point_and_a_sliver_is_weak_everywhere() {
        let square = [[0.0, 0.0], [0.1, 0.0], [0.1, 0.1], [0.0, 0.1]];
        assert!(outline_weakness(&square).iter().all(|&w| w == 0.0));
        // A 0.002-wide sliver: each long side passes the other's corners within the thin distance.
        let sliver = [[0.0, 0.0], [0.05, 0.0], [0.1, 0.0], [0.1, 0.002], [0.05, 0.002], [0.0, 0.002]];
        let w = outline_weakness(&sliver);
        assert!(w[1] > 0.5 && w[4] > 0.5, "{w:?}");
    }
}
