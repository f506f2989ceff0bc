//! Wall thickness at print scale, measured on the mesh with rays into the solid in a cone (as
//! Meshmixer's thickness and the shape diameter function do).
//!
//! Each sample point casts rays inward; a ray's length counts to where it leaves the solid (its
//! winding number along the ray drops to zero), so inner faces of overlapping primitives are
//! passed through. The thickness is the median of ray length times the cosine of the ray's angle
//! to the inward normal: on a plate every ray then gives the plate's thickness, where a plain
//! average of lengths would overstate it.

use crate::mesh::model::Model;
use crate::profile::PrintProfile;
use crate::spatial::bvh::TriangleTree;
use glam::DVec3;
use std::collections::HashMap;

/// Rays around the inward normal, and their angle to it.
const CONE_RAYS: usize = 8;
// Narrow enough that near a face's rim most rays still cross the wall rather than the rim.
const CONE_ANGLE_DEG: f64 = 20.0;
/// Samples are spread this far apart on the surface (millimetres at print scale), or farther
/// for a model so large the count would pass the cap.
const SAMPLE_SPACING_MM: f64 = 2.0;
const MAX_SAMPLES: f64 = 30_000.0;
/// Rays look this far for the far side of a wall: thicker than this, a wall is no concern, and
/// short rays pass few triangles.
const MAX_THICKNESS_MM: f64 = 20.0;

#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ThicknessSample {
    /// Millimetres at print scale, internal frame.
    pub position_mm: DVec3,
    pub triangle: usize,
    pub thickness_mm: f64,
}

/// A place thinner than the minimum feature.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ThinRegion {
    /// The region's centre, millimetres at print scale, internal frame.
    pub position_mm: DVec3,
    /// Its thinnest sample.
    pub thickness_mm: f64,
    pub samples: usize,
}

#[derive(Clone, Debug, PartialEq)]
pub struct ThicknessField {
    pub samples: Vec<ThicknessSample>,
    /// The thinnest sample on each model triangle; infinite where none was measured (sheets).
    pub triangle_min_mm: Vec<f64>,
    /// Two nozzle widths: anything thinner the printer cannot form reliably.
    pub min_feature_mm: f64,
    /// How far apart the samples are.
    pub spacing_mm: f64,
}

/// Measures the thickness field of `model` at the profile's print scale.
pub fn measure(model: &Model, profile: &PrintProfile) -> ThicknessField {
    let scale = model.print_scale(profile.target_size_mm);
    let solid: Vec<usize> = (0..model.triangles.len()).filter(|&t| !model.triangles[t].sheet).collect();
    let corners: Vec<[DVec3; 3]> =
        solid.iter().map(|&t| model.triangles[t].vertices.map(|v| model.positions[v as usize] * scale)).collect();
    let area: f64 = corners.iter().map(|[a, b, c]| (*b - *a).cross(*c - *a).length() / 2.0).sum();
    let spacing = SAMPLE_SPACING_MM.max((area / MAX_SAMPLES).sqrt());
    let tree = TriangleTree::new(corners, 0.0);

    // Where to measure: a lattice on each triangle large enough to hold samples at the spacing,
    // and on smaller triangles one sample at the centroid for each spacing squared of area they
    // add up to (in file order, where neighbours mostly follow each other), so a finely divided
    // surface is not measured more densely than a coarse one.
    let mut sites = Vec::new();
    let mut small_area = 0.0;
    for (k, &[a, b, c]) in tree.triangles.iter().enumerate() {
        let normal = (b - a).cross(c - a);
        let tri_area = normal.length() / 2.0;
        if tri_area == 0.0 {
            continue;
        }
        let inward = -normal.normalize();
        if tri_area < spacing * spacing {
            small_area += tri_area;
            if small_area >= spacing * spacing {
                small_area -= spacing * spacing;
                sites.push(((a + b + c) / 3.0, inward, solid[k]));
            }
            continue;
        }
        // A lattice of L * (L + 1) / 2 points at the centres of the triangle's sub-triangles.
        let levels = ((2.0 * tri_area / (spacing * spacing)).sqrt().ceil() as usize).clamp(1, 64);
        for i in 0..levels {
            for j in 0..levels - i {
                let (u, v) = ((i as f64 + 1.0 / 3.0) / levels as f64, (j as f64 + 1.0 / 3.0) / levels as f64);
                sites.push((a + (b - a) * u + (c - a) * v, inward, solid[k]));
            }
        }
    }
    let chunks: Vec<&[(DVec3, DVec3, usize)]> = sites.chunks(1024).collect();
    let samples: Vec<ThicknessSample> = crate::parallel::map(&chunks, |chunk| {
        chunk
            .iter()
            .filter_map(|&(position_mm, inward, triangle)| {
                thickness_at(&tree, position_mm, inward).map(|thickness_mm| ThicknessSample {
                    position_mm,
                    triangle,
                    thickness_mm,
                })
            })
            .collect::<Vec<_>>()
    })
    .into_iter()
    .flatten()
    .collect();
    let mut triangle_min_mm = vec![f64::INFINITY; model.triangles.len()];
    for s in &samples {
        triangle_min_mm[s.triangle] = triangle_min_mm[s.triangle].min(s.thickness_mm);
    }
    ThicknessField { samples, triangle_min_mm, min_feature_mm: profile.min_feature_mm(), spacing_mm: spacing }
}

/// The median over a cone of rays of the projected distance to where each ray leaves the solid;
/// none where the face is hidden inside another part (just outside it is still solid).
fn thickness_at(tree: &TriangleTree, p: DVec3, inward: DVec3) -> Option<f64> {
    if winding(tree, p - inward * 1e-6, -inward) > 0 {
        return None;
    }
    // Start a hair inside, so the ray does not meet its own triangle.
    let origin = p + inward * 1e-6;
    let (side, up) = inward.any_orthonormal_pair();
    let (sin, cos) = CONE_ANGLE_DEG.to_radians().sin_cos();
    let directions = std::iter::once(inward).chain((0..CONE_RAYS).map(|k| {
        let a = std::f64::consts::TAU * k as f64 / CONE_RAYS as f64;
        inward * cos + (side * a.cos() + up * a.sin()) * sin
    }));
    // Only rays that leave through a face turned roughly away from the sample's own (within 60
    // degrees of opposite) cross a wall; near an acute edge the others leave through the next face,
    // and would make a corner look thin.
    let across = |t: usize| {
        let [a, b, c] = tree.triangles[t];
        (b - a).cross(c - a).normalize_or_zero().dot(inward) > 0.5
    };
    let mut lengths: Vec<f64> = directions
        .filter_map(|d| {
            exit_distance(tree, origin, d).filter(|&(_, t)| across(t)).map(|(length, _)| length * d.dot(inward))
        })
        .collect();
    if lengths.is_empty() {
        return None;
    }
    lengths.sort_by(f64::total_cmp);
    Some(lengths[lengths.len() / 2])
}

/// How far the ray goes before it leaves the solid, if it does within [`MAX_THICKNESS_MM`], and
/// through which triangle. The origin lies just inside one outer face, so its winding number is 1;
/// each hit moves it by one, and hits at the same place count together, so passing from one
/// primitive into another that touches it face to face is not leaving the solid.
fn exit_distance(tree: &TriangleTree, origin: DVec3, direction: DVec3) -> Option<(f64, usize)> {
    const SAME_PLACE_MM: f64 = 1e-6;
    let hits = tree.ray_hits_within(origin, direction, MAX_THICKNESS_MM);
    let mut winding = 1;
    for (k, h) in hits.iter().enumerate() {
        winding += if h.exits { -1 } else { 1 };
        let last_here = hits.get(k + 1).is_none_or(|next| next.distance - h.distance > SAME_PLACE_MM);
        if winding == 0 && last_here {
            return Some((h.distance, h.triangle));
        }
    }
    None
}

/// The winding number of the solid's surface about a point: exits minus entries along any ray.
fn winding(tree: &TriangleTree, origin: DVec3, direction: DVec3) -> i64 {
    let mut winding = 0;
    tree.each_ray_hit(origin, direction, f64::INFINITY, |h| winding += if h.exits { 1 } else { -1 });
    winding
}

impl ThicknessField {
    /// The thinnest measured place.
    pub fn min_thickness_mm(&self) -> Option<f64> {
        self.samples.iter().map(|s| s.thickness_mm).min_by(f64::total_cmp)
    }

    /// Samples under the minimum feature, grouped into regions of samples near each other.
    pub fn thin_regions(&self) -> Vec<ThinRegion> {
        let thin: Vec<&ThicknessSample> =
            self.samples.iter().filter(|s| s.thickness_mm < self.min_feature_mm).collect();
        // Cells of twice the sample spacing: samples in touching cells are one region.
        let cell = 2.0 * self.spacing_mm;
        let key = |p: DVec3| (p / cell).floor().as_i64vec3().to_array();
        let mut cells: HashMap<[i64; 3], Vec<usize>> = HashMap::new();
        for (i, s) in thin.iter().enumerate() {
            cells.entry(key(s.position_mm)).or_default().push(i);
        }
        let mut region = vec![usize::MAX; thin.len()];
        let mut regions = Vec::new();
        for start in 0..thin.len() {
            if region[start] != usize::MAX {
                continue;
            }
            let id = regions.len();
            region[start] = id;
            let mut stack = vec![start];
            let (mut sum, mut min, mut count) = (DVec3::ZERO, f64::INFINITY, 0);
            while let Some(i) = stack.pop() {
                sum += thin[i].position_mm;
                min = min.min(thin[i].thickness_mm);
                count += 1;
                let c = key(thin[i].position_mm);
                for d in 0..27 {
                    let n = [c[0] + d % 3 - 1, c[1] + (d / 3) % 3 - 1, c[2] + d / 9 - 1];
                    for &j in cells.get(&n).into_iter().flatten() {
                        if region[j] == usize::MAX {
                            region[j] = id;
                            stack.push(j);
                        }
                    }
                }
            }
            regions.push(ThinRegion { position_mm: sum / count as f64, thickness_mm: min, samples: count });
        }
        regions
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::mesh::axes::UpAxis;
    use crate::mesh::model::tests::raw_cube;

    fn plate(thickness: f64) -> Model {
        let mut raw = raw_cube(DVec3::ZERO, 1.0);
        raw.positions.iter_mut().for_each(|p| *p *= DVec3::new(40.0, thickness, 40.0));
        Model::from_raw(raw, UpAxis::Y).unwrap()
    }

    #[test]
    fn plates_measure_to_five_hundredths() {
        for thickness in [0.6, 1.0, 2.0, 5.0] {
            let model = plate(thickness);
            let field = measure(&model, &PrintProfile { target_size_mm: 40.0, ..PrintProfile::default() });
            // The broad faces: away from the rim every ray crosses the plate.
            let broad: Vec<f64> = field
                .samples
                .iter()
                .filter(|s| (s.position_mm.x - 20.0).abs() < 12.0 && (s.position_mm.z - 20.0).abs() < 12.0)
                .map(|s| s.thickness_mm)
                .collect();
            assert!(!broad.is_empty());
            for t in broad {
                assert!((t - thickness).abs() <= 0.05, "{thickness} mm plate measured {t}");
            }
        }
    }

    #[test]
    fn overlapping_boxes_are_measured_through_their_inner_faces() {
        // Two 10 x 30 x 30 slabs overlapping by 6 mm: 14 mm through, with an inner face at 10.
        let slab = |x: f64| {
            let mut raw = raw_cube(DVec3::ZERO, 1.0);
            raw.positions.iter_mut().for_each(|p| *p = *p * DVec3::new(10.0, 30.0, 30.0) + DVec3::X * x);
            raw
        };
        let mut raw = slab(0.0);
        let other = slab(4.0);
        let base = raw.positions.len() as u32;
        raw.positions.extend(other.positions);
        raw.triangles.extend(other.triangles.iter().map(|t| t.map(|v| v + base)));
        let model = Model::from_raw(raw, UpAxis::Y).unwrap();
        let field = measure(&model, &PrintProfile { target_size_mm: 30.0, ..PrintProfile::default() });
        let left: Vec<f64> = field
            .samples
            .iter()
            .filter(|s| {
                let p = s.position_mm;
                p.x.abs() < 1e-9 && (p.y - 15.0).abs() < 6.0 && (p.z - 15.0).abs() < 6.0
            })
            .map(|s| s.thickness_mm)
            .collect();
        assert!(!left.is_empty());
        assert!(left.iter().all(|t| (t - 14.0).abs() <= 0.05), "{left:?}");
        assert!(field.thin_regions().is_empty());
    }

    #[test]
    fn a_thin_plate_is_one_thin_region() {
        let field = measure(&plate(0.4), &PrintProfile { target_size_mm: 40.0, ..PrintProfile::default() });
        let regions = field.thin_regions();
        assert_eq!(regions.len(), 1);
        assert!((regions[0].thickness_mm - 0.4).abs() < 0.05, "{:?}", regions[0]);
    }
}
