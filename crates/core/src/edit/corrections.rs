//! Corrections: commands that change the model and can be undone exactly (the thesis used the
//! command pattern), kept in one [`History`].
//!
//! Every command keeps what it needs to undo itself: appended geometry is cut off again, moved
//! vertices get their old positions back, deleted triangles and vertices go back where they were,
//! so an undo gives back the model bit for bit.

use crate::analysis::balance::convex_hull;
use crate::analysis::connectedness::vertex_components;
use crate::mesh::model::{Model, Triangle};
use glam::{DVec2, DVec3};
use serde::{Deserialize, Serialize};
use std::sync::Arc;

/// Corrections kept for undo: far more than a session makes; past it the oldest are forgotten.
const MAX_STEPS: usize = 10_000;

/// Sides of a strut's round section: at least 32, so it is compared with its polygon's own area.
const STRUT_SIDES: u32 = 32;

/// A correction as the user asked for it, in model units and the internal Y-up frame.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub enum Correction {
    /// Remove the component (by shared welded vertices) holding this triangle.
    DeleteComponent { triangle: usize },
    /// Move every vertex below `fraction` of the model's height up to that level: a flat foot.
    FlattenGround { fraction: f64 },
    /// A prism this high under the convex hull of the whole model's footprint.
    AddPedestal { height: f64 },
    /// A closed cylinder from `from` to `to`, its ends sunk one radius into what they touch.
    AddStrut { from: DVec3, to: DVec3, radius: f64 },
    /// Push the vertices within `radius` of `centre` outward along their normals by up to
    /// `amount`, with a smooth falloff.
    Thicken { centre: DVec3, radius: f64, amount: f64 },
}

/// What a correction changed, to undo it exactly.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
enum Undo {
    /// Geometry was appended: cut back to these lengths.
    Truncate { positions: usize, triangles: usize, parts: usize },
    /// Vertices moved: their indices and old positions.
    Restore { moved: Vec<(u32, DVec3)> },
    /// Triangles and vertices were removed: the removed ones with their old indices, in order,
    /// and the remaining triangles' old vertex indices.
    Reinsert { triangles: Vec<(usize, Triangle)>, positions: Vec<(usize, DVec3)>, kept: Vec<[u32; 3]> },
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
struct Step {
    correction: Correction,
    undo: Undo,
}

/// Why a correction could not be applied; the model is left as it was.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum CorrectionError {
    #[error("there is no triangle {0}")]
    NoSuchTriangle(usize),
    #[error("the last component cannot be deleted")]
    LastComponent,
    #[error("{0} must be a positive number")]
    NotPositive(&'static str),
    #[error("flatten fraction must be between 0 and 1, not {0}")]
    Fraction(f64),
    #[error("a strut needs two different ends")]
    ZeroLength,
}

impl Correction {
    fn apply(&self, model: &mut Model) -> Result<Undo, CorrectionError> {
        let positive =
            |x: f64, what| if x.is_finite() && x > 0.0 { Ok(()) } else { Err(CorrectionError::NotPositive(what)) };
        match *self {
            Correction::DeleteComponent { triangle } => delete_component(model, triangle),
            Correction::FlattenGround { fraction } => {
                if !(fraction > 0.0 && fraction < 1.0) {
                    return Err(CorrectionError::Fraction(fraction));
                }
                let (lo, hi) = model.bounds();
                let level = lo.y + fraction * (hi.y - lo.y);
                Ok(move_vertices(model, |_, p| (p.y < level).then(|| DVec3::new(p.x, level, p.z))))
            }
            Correction::AddPedestal { height } => {
                positive(height, "pedestal height")?;
                let (lo, _) = model.bounds();
                let footprint: Vec<DVec2> = model.positions.iter().map(|p| DVec2::new(p.x, p.z)).collect();
                let hull = convex_hull(&footprint);
                // The top sinks a hair into the model so the two are one solid, not touching faces.
                let top = lo.y + height * 1e-3;
                Ok(append(model, "pedestal", &prism(&hull, lo.y - height, top)))
            }
            Correction::AddStrut { from, to, radius } => {
                positive(radius, "strut radius")?;
                let axis = to - from;
                if axis.length() <= 0.0 {
                    return Err(CorrectionError::ZeroLength);
                }
                let along = axis.normalize();
                Ok(append(model, "strut", &cylinder(from - along * radius, to + along * radius, radius)))
            }
            Correction::Thicken { centre, radius, amount } => {
                positive(radius, "thicken radius")?;
                positive(amount, "thicken amount")?;
                let normals = vertex_normals(model);
                Ok(move_vertices(model, |v, p| {
                    let d = p.distance(centre) / radius;
                    // Smoothstep falloff: full push at the centre, none at the radius.
                    (d < 1.0).then(|| p + normals[v] * amount * (1.0 - d * d * (3.0 - 2.0 * d)))
                }))
            }
        }
    }
}

fn undo(model: &mut Model, undo: &Undo) {
    match undo {
        Undo::Truncate { positions, triangles, parts } => {
            model.positions.truncate(*positions);
            model.triangles.truncate(*triangles);
            model.parts.truncate(*parts);
        }
        Undo::Restore { moved } => moved.iter().for_each(|&(v, p)| model.positions[v as usize] = p),
        Undo::Reinsert { triangles, positions, kept } => {
            for (t, old) in model.triangles.iter_mut().zip(kept) {
                t.vertices = *old;
            }
            for (i, p) in positions {
                model.positions.insert(*i, *p);
            }
            for (i, t) in triangles {
                model.triangles.insert(*i, *t);
            }
        }
    }
}

fn move_vertices(model: &mut Model, to: impl Fn(usize, DVec3) -> Option<DVec3>) -> Undo {
    let mut moved = Vec::new();
    for (v, p) in model.positions.iter_mut().enumerate() {
        if let Some(q) = to(v, *p) {
            moved.push((v as u32, *p));
            *p = q;
        }
    }
    Undo::Restore { moved }
}

/// Turns a closed mesh outward: its triangles are flipped when its signed volume is negative.
fn outward((positions, mut triangles): (Vec<DVec3>, Vec<[u32; 3]>)) -> (Vec<DVec3>, Vec<[u32; 3]>) {
    let volume: f64 = triangles
        .iter()
        .map(|t| {
            let [a, b, c] = t.map(|v| positions[v as usize]);
            a.dot(b.cross(c))
        })
        .sum();
    if volume < 0.0 {
        triangles.iter_mut().for_each(|t| t.swap(1, 2));
    }
    (positions, triangles)
}

fn append(model: &mut Model, part: &str, (positions, triangles): &(Vec<DVec3>, Vec<[u32; 3]>)) -> Undo {
    let undo =
        Undo::Truncate { positions: model.positions.len(), triangles: model.triangles.len(), parts: model.parts.len() };
    let base = model.positions.len() as u32;
    let part_index = model.parts.len() as u32;
    model.parts.push(part.to_owned());
    model.positions.extend(positions);
    model.triangles.extend(triangles.iter().map(|t| Triangle {
        vertices: t.map(|v| v + base),
        material: None,
        part: part_index,
        sheet: false,
    }));
    undo
}

fn delete_component(model: &mut Model, triangle: usize) -> Result<Undo, CorrectionError> {
    if triangle >= model.triangles.len() {
        return Err(CorrectionError::NoSuchTriangle(triangle));
    }
    let (component_of, count) = vertex_components(model);
    if count < 2 {
        return Err(CorrectionError::LastComponent);
    }
    let doomed = component_of[triangle];
    let kept_before: Vec<[u32; 3]> =
        model.triangles.iter().zip(&component_of).filter(|(_, c)| **c != doomed).map(|(t, _)| t.vertices).collect();
    let mut removed_triangles = Vec::new();
    let mut index = 0;
    model.triangles.retain(|t| {
        let keep = component_of[index] != doomed;
        if !keep {
            removed_triangles.push((index, *t));
        }
        index += 1;
        keep
    });
    // Compact the vertices: those no kept triangle uses go; the rest are renumbered in order.
    let mut used = vec![false; model.positions.len()];
    model.triangles.iter().flat_map(|t| t.vertices).for_each(|v| used[v as usize] = true);
    let mut renumber = vec![u32::MAX; model.positions.len()];
    let mut removed_positions = Vec::new();
    let mut next = 0;
    for (v, &u) in used.iter().enumerate() {
        if u {
            renumber[v] = next;
            next += 1;
        } else {
            removed_positions.push((v, model.positions[v]));
        }
    }
    let mut v = 0;
    model.positions.retain(|_| {
        v += 1;
        used[v - 1]
    });
    model.triangles.iter_mut().for_each(|t| t.vertices = t.vertices.map(|v| renumber[v as usize]));
    Ok(Undo::Reinsert { triangles: removed_triangles, positions: removed_positions, kept: kept_before })
}

/// Area-weighted vertex normals, unit length (zero for a vertex no triangle with area uses).
fn vertex_normals(model: &Model) -> Vec<DVec3> {
    let mut normals = vec![DVec3::ZERO; model.positions.len()];
    for t in model.triangles.iter().filter(|t| !t.sheet) {
        let [a, b, c] = t.vertices.map(|v| model.positions[v as usize]);
        let n = (b - a).cross(c - a);
        t.vertices.iter().for_each(|&v| normals[v as usize] += n);
    }
    normals.iter().map(|n| n.normalize_or_zero()).collect()
}

/// A closed solid between two rings of as many points (a convex section and its copy moved along
/// an axis): the band joining them and a fan over each, turned outward.
fn closed_between(bottom: Vec<DVec3>, top: Vec<DVec3>) -> (Vec<DVec3>, Vec<[u32; 3]>) {
    let n = bottom.len() as u32;
    let mut triangles = Vec::new();
    for k in 0..n {
        let m = (k + 1) % n;
        triangles.push([k, m, n + m]);
        triangles.push([k, n + m, n + k]);
    }
    for k in 1..n.saturating_sub(1) {
        triangles.push([0, k + 1, k]);
        triangles.push([n, n + k, n + k + 1]);
    }
    outward((bottom.into_iter().chain(top).collect(), triangles))
}

/// A closed prism over a convex polygon in (x, z) from `bottom` to `top`.
fn prism(polygon: &[DVec2], bottom: f64, top: f64) -> (Vec<DVec3>, Vec<[u32; 3]>) {
    let at = |y: f64| polygon.iter().map(|p| DVec3::new(p.x, y, p.y)).collect();
    closed_between(at(bottom), at(top))
}

/// A closed cylinder of `STRUT_SIDES` sides from `a` to `b`.
fn cylinder(a: DVec3, b: DVec3, radius: f64) -> (Vec<DVec3>, Vec<[u32; 3]>) {
    let (u, w) = (b - a).normalize().any_orthonormal_pair();
    let ring = |centre: DVec3| {
        (0..STRUT_SIDES)
            .map(|k| {
                let t = std::f64::consts::TAU * f64::from(k) / f64::from(STRUT_SIDES);
                centre + (u * t.cos() + w * t.sin()) * radius
            })
            .collect()
    };
    closed_between(ring(a), ring(b))
}

/// Every correction applied, with undo and redo, and a revision that increases with every change
/// (the app drops analysis results of older revisions by it).
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct History {
    /// Shared, so a copy of the history (for the autosave, for an edit made in the background)
    /// copies no step's undo data, which can be as large as the model.
    done: Vec<Arc<Step>>,
    undone: Vec<Arc<Step>>,
    revision: u64,
}

impl History {
    pub fn revision(&self) -> u64 {
        self.revision
    }

    pub fn can_undo(&self) -> bool {
        !self.done.is_empty()
    }

    pub fn can_redo(&self) -> bool {
        !self.undone.is_empty()
    }

    /// Applies a correction; a new one clears what was undone.
    pub fn apply(&mut self, model: &mut Model, correction: Correction) -> Result<(), CorrectionError> {
        let undo = correction.apply(model)?;
        self.done.push(Arc::new(Step { correction, undo }));
        if self.done.len() > MAX_STEPS {
            self.done.remove(0);
        }
        self.undone.clear();
        self.revision += 1;
        Ok(())
    }

    /// Undoes the last correction; false when there is none.
    pub fn undo(&mut self, model: &mut Model) -> bool {
        let Some(step) = self.done.pop() else { return false };
        undo(model, &step.undo);
        self.undone.push(step);
        self.revision += 1;
        true
    }

    /// Applies again the last correction undone; false when there is none.
    pub fn redo(&mut self, model: &mut Model) -> bool {
        let Some(step) = self.undone.pop() else { return false };
        // It applied once on this very model, so it applies again.
        let correction = step.correction.clone();
        let Ok(undo) = correction.apply(model) else { return false };
        self.done.push(Arc::new(Step { correction, undo }));
        self.revision += 1;
        true
    }

    /// The corrections in force, oldest first.
    pub fn corrections(&self) -> impl Iterator<Item = &Correction> {
        self.done.iter().map(|s| &s.correction)
    }
}
