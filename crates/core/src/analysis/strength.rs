//! Strength: does the print survive handling and a drop from table height (thesis chapter 4.5,
//! and beyond it)?
//!
//! Three parts. The thesis's weakness detector runs as a baseline ([`crate::analysis::thesis_weakness`]):
//! reported, not judged by. Walls thinner than the minimum feature come from the thickness field
//! ([`crate::volume::thickness`]). Section loads follow Umetani and Schmidt 2013: the solid is cut by planes
//! along each axis; each region of a cut carries the piece of the solid that hangs on it (the
//! piece beyond the cut, attached to the region, that does not reach the build plate), that
//! piece's as-printed weight times the profile's drop factor acts at its centre of mass, and the
//! largest normal stress N/A + M c/I over the region, against the strength across layers for a
//! horizontal cut and along them otherwise, gives a safety factor. Regions that hold up the same
//! piece (a table's legs) carry it together, as one section. After a first pass at the profile's
//! spacing the search cuts every cell boundary around the weakest place, so a joint's root is not
//! missed between planes, and every plane a face lies in, where the section is what the two
//! sides share (a block on a wider one holds by their overlap, not by either's section). A region
//! whose pieces on both sides reach the build plate (a bridge's deck) carries what the two sides'
//! stiffness gives it, which cuts cannot tell: those are listed as left to the finite-element
//! solve, which takes elements small enough for two through each where that fits within twice
//! its budget, and lists those it cannot draw so.
//!
//! The verdict: no thin region, and a safety factor of at least 1 everywhere.

use crate::analysis::thesis_weakness::{self, ThesisWeakness};
use crate::elasticity::mesh::VoxelMesh;
use crate::elasticity::{self, Elasticity};
use crate::mesh::model::Model;
use crate::numbers::{round_point, round_significant, round_to};
use crate::parallel;
use crate::profile::PrintProfile;
use crate::spatial::union_find::UnionFind;
use crate::timing;
use crate::volume::sections::{Cut, Region, Section, Side, Slicer, in_plane_axes};
use crate::volume::solid::{Solid, Stretch};
use crate::volume::thickness;
use foldhash::HashMap;
use glam::{DVec2, DVec3};
use serde::Serialize;
use std::sync::Arc;

const GRAVITY: f64 = 9.81;
/// The weakest sections the report lists.
const REPORTED_SECTIONS: usize = 5;

#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Strength {
    pub approved: bool,
    pub thesis: ThesisWeakness,
    /// The thinnest wall measured; none where nothing was (a model of sheets only).
    pub min_thickness_mm: Option<f64>,
    pub thin_regions: Vec<ThinSpot>,
    /// Over every section that carries a hanging piece; none where nothing hangs.
    pub min_safety_factor: Option<f64>,
    /// Weakest first, each a different place.
    pub weakest_sections: Vec<WeakSection>,
    /// The sections held up from both sides, which the cuts leave to the finite-element solve;
    /// none where there are none.
    pub held_both_ways: Option<HeldBothWays>,
    /// The finite-element solve; none where the solid has no element on the plate.
    pub finite_elements: Option<FiniteElements>,
    /// What the verdict goes by; none where nothing is loaded.
    pub deciding: Option<Deciding>,
    pub drop_factor: f64,
    /// Every region that carries a load, internal frame: for the app's colours and section viewer.
    #[serde(skip)]
    pub loads: Vec<SectionLoad>,
    /// Every region held up from both sides, narrowest first, internal frame: the solve's mesh
    /// is chosen to draw them.
    #[serde(skip)]
    pub held: Vec<HeldRegion>,
    /// The solve's elements where it judges, for the app's colours and section viewer.
    #[serde(skip)]
    pub elements: Option<Arc<ElementSafety>>,
}

/// The solve's quoted elements by their place on its grid, internal frame.
#[derive(Clone, Debug, PartialEq)]
pub struct ElementSafety {
    /// The outer corner of element (0, 0, 0), and an element's side.
    pub origin: DVec3,
    pub side_mm: f64,
    /// Each quoted element's lowest safety factor over its corners, by its place.
    pub safety: HashMap<[i64; 3], f64>,
}

impl ElementSafety {
    fn of(result: &Elasticity) -> ElementSafety {
        let mesh = &result.mesh;
        let safety = (0..mesh.elements.len())
            .filter(|&e| result.quoted[e])
            .map(|e| (mesh.elements[e].map(i64::from), result.safety[e]))
            .collect();
        ElementSafety { origin: mesh.origin, side_mm: mesh.side_mm, safety }
    }

    /// The place on the grid of the element holding a point.
    fn place(&self, p: DVec3) -> [i64; 3] {
        ((p - self.origin) / self.side_mm).floor().to_array().map(|x| x as i64)
    }

    /// An element's centre.
    pub fn centre(&self, place: [i64; 3]) -> DVec3 {
        self.origin + (DVec3::from_array(place.map(|x| x as f64)) + 0.5) * self.side_mm
    }

    /// The quoted elements of the grid places a box meets: their centres and safety factors.
    fn in_box(&self, lo: DVec3, hi: DVec3) -> impl Iterator<Item = (DVec3, f64)> + '_ {
        let (first, last) = (self.place(lo), self.place(hi));
        (first[2]..=last[2])
            .flat_map(move |k| (first[1]..=last[1]).flat_map(move |j| (first[0]..=last[0]).map(move |i| [i, j, k])))
            .filter_map(|place| self.safety.get(&place).map(|&factor| (self.centre(place), factor)))
    }

    /// The lowest safety factor of the quoted elements within one element of a triangle (their
    /// centres within that of its plane and of its bounds); none where none is.
    pub fn near_triangle(&self, corners: [DVec3; 3]) -> Option<f64> {
        let reach = DVec3::splat(self.side_mm);
        let lo = corners[0].min(corners[1]).min(corners[2]) - reach;
        let hi = corners[0].max(corners[1]).max(corners[2]) + reach;
        let normal = (corners[1] - corners[0]).cross(corners[2] - corners[0]).normalize_or_zero();
        self.in_box(lo, hi)
            .filter(|(centre, _)| (*centre - corners[0]).dot(normal).abs() <= self.side_mm)
            .map(|(_, factor)| factor)
            .min_by(f64::total_cmp)
    }

    /// Whether the solve sees a loaded region: not where it is narrower than two elements across
    /// a square region (a neck, a thin spike), thinner than two elements where it bends (a plate,
    /// a thin wall, which the mesh draws a whole element or two thick), or where the solve quotes
    /// no element on it (all of it within reach of a singular edge, as a short strut between two
    /// blocks is).
    pub fn sees(&self, load: &SectionLoad) -> bool {
        let radius = (load.area_mm2 / std::f64::consts::PI).sqrt();
        two_elements_across(load.area_mm2.sqrt(), self.side_mm)
            && two_elements_across(load.thickness_mm, self.side_mm)
            && self.quotes_across(load.cut, load.centroid_mm, radius)
    }

    /// Whether the solve quotes an element on a cut's region: one whose centre lies within an
    /// element of the plane and within `radius` of the region's centroid across it.
    fn quotes_across(&self, cut: Cut, centroid: DVec3, radius: f64) -> bool {
        let (mut lo, mut hi) = (centroid - DVec3::splat(radius), centroid + DVec3::splat(radius));
        lo[cut.axis] = cut.offset - self.side_mm;
        hi[cut.axis] = cut.offset + self.side_mm;
        self.in_box(lo, hi).any(|(centre, _)| {
            let mut across = centre - centroid;
            across[cut.axis] = 0.0;
            (centre[cut.axis] - cut.offset).abs() <= self.side_mm && across.length() <= radius
        })
    }

    /// The quoted elements a plane across `axis` at `offset` passes through: their places and
    /// safety factors.
    pub fn on_plane(&self, axis: usize, offset: f64) -> Vec<([i64; 3], f64)> {
        let layer = ((offset - self.origin[axis]) / self.side_mm).floor() as i64;
        self.safety.iter().filter(|(place, _)| place[axis] == layer).map(|(&place, &factor)| (place, factor)).collect()
    }
}

/// A wall thinner than the minimum feature, the file's axes.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct ThinSpot {
    pub position_mm: [f64; 3],
    pub thickness_mm: f64,
}

/// A section in the report: which plane, in the file's axes, and how close it comes to breaking.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct WeakSection {
    pub axis: &'static str,
    pub offset_mm: f64,
    pub area_mm2: f64,
    pub safety_factor: f64,
    /// The region's centroid.
    pub position_mm: [f64; 3],
    pub stress_mpa: f64,
    /// The hanging piece's weight times the drop factor.
    pub load_n: f64,
}

/// The sections held up from both sides ([`SectionCuts::held_both_ways`]) in the report.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct HeldBothWays {
    /// How many regions of the cuts are held so.
    pub sections: usize,
    /// The narrowest, each a different place.
    pub narrowest: Vec<HeldSection>,
    /// The finite-element solve judged the verdict, these sections with it; where it did not,
    /// nothing checked them.
    pub judged_by_finite_elements: bool,
    /// Where the solve judged, the sections it drew with fewer than two elements through them
    /// (see [`HeldRegion::drawn_too_thick`]), thinnest first, each a different place: nothing
    /// checks them. The solve takes finer elements, within twice the element budget, where that
    /// leaves none ([`finite_elements`]), so these are left only where no such mesh does.
    pub too_thin_for_the_elements: Vec<HeldSection>,
}

/// A section held up from both sides: which plane, in the file's axes.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct HeldSection {
    pub axis: &'static str,
    pub offset_mm: f64,
    pub area_mm2: f64,
    pub thickness_mm: f64,
    /// The region's centroid.
    pub position_mm: [f64; 3],
}

/// The finite-element solve's result in the report ([`crate::elasticity`]).
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct FiniteElements {
    pub element_mm: f64,
    pub elements: usize,
    /// Left out: nothing joins them to the plate.
    pub loose_elements: usize,
    /// The share of the solid the elements hold (walls thinner than half an element are lost);
    /// under [`MESHED_ENOUGH`] the solve does not judge.
    pub solid_meshed: f64,
    /// The elements' cells over the solid's filled cells: a wall thinner than an element is drawn
    /// a whole element thick, and past 1 / [`MESHED_ENOUGH`] the solve overstates how stiff the
    /// thin walls are.
    pub solid_drawn: f64,
    pub iterations: usize,
    /// The residual fell to the solve's tolerance; where it did not, the verdict is the sections'.
    pub converged: bool,
    /// Stresses are quoted at elements' corners at least this far from re-entrant edges and the
    /// clamped base's rim, where elasticity's stress has no finite value.
    pub quoted_from_singular_mm: f64,
    /// Over the quoted elements; none where nothing is loaded.
    pub min_safety_factor: Option<f64>,
    /// Weakest first, each at least [`PLACES_APART_MM`] from the others.
    pub weakest_places: Vec<WeakPlace>,
    /// The first buckling mode; none where the solve did not converge or nothing is compressed.
    pub buckling: Option<Buckling>,
}

/// The first buckling mode ([`crate::elasticity::buckling`]), the file's axes.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Buckling {
    /// The drop load times this buckles the print: under 1, a drop buckles it.
    pub load_factor: f64,
    /// Where the mode bends most (that element's centre).
    pub position_mm: [f64; 3],
    pub iterations: usize,
    /// The mode settled; where it did not, buckling does not judge.
    pub converged: bool,
}

/// An element near breaking, the file's axes.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct WeakPlace {
    /// The element's centre.
    pub position_mm: [f64; 3],
    pub safety_factor: f64,
    /// The principal stress it is nearest breaking by, tension positive.
    pub stress_mpa: f64,
    /// Against the strength between layers (the stress's direction nearer the vertical).
    pub across_layers: bool,
}

/// The weakest place the verdict goes by. The solve judges what its mesh resolves, and buckling
/// where its mode settled; a section narrower than two elements across (a neck, a thin spike),
/// or on which it quotes no element, the solve cannot see, so the sections judge those, and
/// everything where the solve did not run, did not converge or holds less than
/// [`MESHED_ENOUGH`] of the solid.
#[derive(Clone, Debug, PartialEq, Serialize)]
#[serde(tag = "by", rename_all = "snake_case")]
pub enum Deciding {
    FiniteElements(WeakPlace),
    Sections(WeakSection),
    Buckling(Buckling),
}

impl Deciding {
    /// The drop load times this breaks or buckles the print.
    pub fn safety_factor(&self) -> f64 {
        match self {
            Deciding::FiniteElements(p) => p.safety_factor,
            Deciding::Sections(s) => s.safety_factor,
            Deciding::Buckling(b) => b.load_factor,
        }
    }

    /// Where: the section's centroid, the element's centre, or where the mode bends most.
    pub fn position_mm(&self) -> [f64; 3] {
        match self {
            Deciding::FiniteElements(p) => p.position_mm,
            Deciding::Sections(s) => s.position_mm,
            Deciding::Buckling(b) => b.position_mm,
        }
    }
}

pub use crate::elasticity::mesh::MESHED_ENOUGH;

/// How far apart the weakest places the report lists are.
pub const PLACES_APART_MM: f64 = 10.0;

/// One region of a cut with the load it carries, millimetres, internal frame.
#[derive(Clone, Debug, PartialEq)]
pub struct SectionLoad {
    pub cut: Cut,
    pub area_mm2: f64,
    /// Across the direction it bends most easily in ([`Region::bending_thickness`]).
    pub thickness_mm: f64,
    pub centroid_mm: DVec3,
    /// Mass of the hanging piece, grams, and its centre of mass.
    pub hanging_mass_g: f64,
    pub hanging_com_mm: DVec3,
    pub load_n: f64,
    /// The largest normal stress over the region, tension or compression.
    pub stress_mpa: f64,
    pub safety_factor: f64,
}

impl Strength {
    /// For each triangle of `model` (printed `scale` mm per unit), the lowest safety factor near
    /// it: of the solve's quoted elements within one element of it where the solve judges, and
    /// of the loaded cuts through it that the solve does not see (all of them where it does not
    /// judge: those whose plane crosses the triangle near the cut region, within twice the radius
    /// of a round region of its area), as the verdict weighs them. None where nothing near is
    /// loaded or quoted.
    pub fn triangle_safety_factors(&self, model: &Model, scale: f64) -> Vec<Option<f64>> {
        let unseen = self.loads.iter().filter(|l| self.elements.as_ref().is_none_or(|e| !e.sees(l)));
        let by_sections = sections_through_triangles(unseen, model, scale);
        let Some(elements) = &self.elements else { return by_sections };
        model
            .triangles
            .iter()
            .zip(by_sections)
            .map(|(t, section)| {
                let near = elements.near_triangle(t.vertices.map(|v| model.positions[v as usize] * scale));
                near.into_iter().chain(section).min_by(f64::total_cmp)
            })
            .collect()
    }
}

/// For each triangle of `model` (printed `scale` mm per unit), the lowest safety factor of
/// `loads` whose plane crosses it near the cut region (within twice the radius of a round region
/// of the load's area).
fn sections_through_triangles<'a>(
    loads: impl Iterator<Item = &'a SectionLoad>,
    model: &Model,
    scale: f64,
) -> Vec<Option<f64>> {
    let mut by_axis: [Vec<&SectionLoad>; 3] = Default::default();
    for load in loads {
        by_axis[load.cut.axis].push(load);
    }
    for loads in &mut by_axis {
        loads.sort_by(|a, b| a.cut.offset.total_cmp(&b.cut.offset));
    }
    model
        .triangles
        .iter()
        .map(|t| {
            let corners = t.vertices.map(|v| model.positions[v as usize] * scale);
            let (lo, hi) = (corners[0].min(corners[1]).min(corners[2]), corners[0].max(corners[1]).max(corners[2]));
            let centre = (corners[0] + corners[1] + corners[2]) / 3.0;
            let size = (hi - lo).length();
            (0..3)
                .flat_map(|axis| {
                    let loads = &by_axis[axis];
                    let first = loads.partition_point(|l| l.cut.offset < lo[axis]);
                    let last = loads.partition_point(|l| l.cut.offset <= hi[axis]);
                    loads[first..last].iter().filter(move |l| {
                        // A plane through a triangle's edge or corner (a joint on the face
                        // it stands on) cuts it only where the triangle lies on the side that
                        // hangs; one flat in the plane it does not cut.
                        let offset = l.cut.offset;
                        let through = match l.cut.side {
                            Side::Above => lo[axis] <= offset && offset < hi[axis],
                            Side::Below => lo[axis] < offset && offset <= hi[axis],
                        };
                        if !through {
                            return false;
                        }
                        let mut apart = centre - l.centroid_mm;
                        apart[axis] = 0.0;
                        apart.length() <= 2.0 * (l.area_mm2 / std::f64::consts::PI).sqrt() + size
                    })
                })
                .map(|l| l.safety_factor)
                .min_by(f64::total_cmp)
        })
        .collect()
}

/// What the strength analysis measures on the surface alone, with no solid: the thesis's baseline
/// and the thickness field, so a check can measure them while the solid is built.
pub struct SurfaceMeasures {
    thesis: ThesisWeakness,
    field: thickness::ThicknessField,
}

impl SurfaceMeasures {
    /// Both at once: each spreads over the cores, and together they leave none idle while one of
    /// them finishes its last task.
    pub fn measure(model: &Model, profile: &PrintProfile) -> SurfaceMeasures {
        let (thesis, field) = parallel::join(
            || timing::stage("thesis baseline", || thesis_weakness::analyse(model)),
            || timing::stage("thickness", || thickness::measure(model, profile)),
        );
        SurfaceMeasures { thesis, field }
    }
}

/// Runs the strength analysis: the surface's measures and the sections' loads at once, then the
/// finite-element solve.
pub fn analyse(model: &Model, solid: &Solid, profile: &PrintProfile) -> Strength {
    let (surface, cuts) = surface_and_cuts(model, solid, profile);
    let elasticity = finite_elements(solid, profile, &cuts.held_both_ways);
    from_parts(model, profile, surface, cuts, elasticity)
}

/// The fast first look: the surface's measures and the sections' loads, no finite elements (the
/// suggestions try their fixes with it).
pub fn first_look(model: &Model, solid: &Solid, profile: &PrintProfile) -> Strength {
    let (surface, cuts) = surface_and_cuts(model, solid, profile);
    from_parts(model, profile, surface, cuts, None)
}

fn surface_and_cuts(model: &Model, solid: &Solid, profile: &PrintProfile) -> (SurfaceMeasures, SectionCuts) {
    parallel::join(|| SurfaceMeasures::measure(model, profile), || section_loads(model, solid, profile))
}

/// The finite-element solve of the solid within the profile's element budget, on smaller
/// elements where the regions `held` up from both sides need them (see [`finer_for_held`]);
/// none where no element rests on the plate.
pub fn finite_elements(solid: &Solid, profile: &PrintProfile, held: &[HeldRegion]) -> Option<Elasticity> {
    let mesh = timing::stage("finite elements", || {
        let mesh = VoxelMesh::within(solid, profile.max_elements);
        finer_for_held(&mesh, held, solid, profile).unwrap_or(mesh)
    });
    (!mesh.elements.is_empty()).then(|| elasticity::analyse_mesh(mesh, profile))
}

/// A solve made within the element budget before the cuts were in ([`elasticity::analyse`]),
/// solved again on smaller elements where the regions `held` up from both sides need them.
pub fn solved_again_for_held(
    solved: Option<Elasticity>,
    held: &[HeldRegion],
    solid: &Solid,
    profile: &PrintProfile,
) -> Option<Elasticity> {
    let finer = solved
        .as_ref()
        .and_then(|e| timing::stage("finite elements", || finer_for_held(&e.mesh, held, solid, profile)));
    match finer {
        Some(mesh) => Some(elasticity::analyse_mesh(mesh, profile)),
        None => solved,
    }
}

/// Where `mesh` draws a region held up from both sides with fewer than two elements through it
/// ([`HeldRegion::drawn_too_thick`]), which nothing else checks, the coarsest finer mesh within
/// twice the element budget (as [`VoxelMesh::within`] allows for a thin wall) that draws none
/// so; none where it draws none so, or no such mesh fits.
fn finer_for_held(mesh: &VoxelMesh, held: &[HeldRegion], solid: &Solid, profile: &PrintProfile) -> Option<VoxelMesh> {
    let draws_all = |side_mm: f64| !held.iter().any(|h| h.drawn_too_thick(side_mm));
    if draws_all(mesh.side_mm) {
        return None;
    }
    mesh.finer_within(solid, 2 * profile.max_elements, draws_all)
}

/// The strength report from the surface's measures, the cuts of `section_loads` and the
/// finite-element solve where it ran.
pub fn from_parts(
    model: &Model,
    profile: &PrintProfile,
    SurfaceMeasures { thesis, field }: SurfaceMeasures,
    SectionCuts { mut loads, mut held_both_ways }: SectionCuts,
    elasticity: Option<Elasticity>,
) -> Strength {
    loads.sort_by(|a, b| a.safety_factor.total_cmp(&b.safety_factor));
    held_both_ways.sort_by(|a, b| a.area_mm2.total_cmp(&b.area_mm2));

    let to_file = |p: DVec3| round_point(model.up.to_file(p).to_array());
    let thin_regions: Vec<ThinSpot> = field
        .thin_regions()
        .iter()
        .map(|r| ThinSpot { position_mm: to_file(r.position_mm), thickness_mm: round_to(r.thickness_mm, 1e-3) })
        .collect();
    let weakest_sections = different_places(&loads, |l| (l.cut.axis, l.centroid_mm), profile)
        .into_iter()
        .map(|l| weak_section(l, model))
        .collect();
    let held_sections = (!held_both_ways.is_empty()).then(|| HeldBothWays {
        sections: held_both_ways.len(),
        narrowest: held_at_different_places(&held_both_ways, model, profile),
        judged_by_finite_elements: false,
        too_thin_for_the_elements: Vec::new(),
    });
    let first_look = Strength {
        approved: false,
        thesis,
        min_thickness_mm: field.min_thickness_mm().map(|t| round_to(t, 1e-3)),
        thin_regions,
        min_safety_factor: loads.first().map(|l| round_significant(l.safety_factor)),
        weakest_sections,
        held_both_ways: held_sections,
        finite_elements: None,
        deciding: None,
        drop_factor: profile.drop_factor,
        loads,
        held: held_both_ways,
        elements: None,
    };
    first_look.judged_by(elasticity, model, profile)
}

impl Strength {
    /// This first look with the finite-element solve's result where it ran: what decides the
    /// verdict, and the verdict, as [`analyse`] gives them, without cutting and measuring again.
    pub fn judged_by(mut self, elasticity: Option<Elasticity>, model: &Model, profile: &PrintProfile) -> Strength {
        self.finite_elements = elasticity.as_ref().map(|e| finite_elements_report(e, model, profile));
        let judging = elasticity.as_ref().filter(|e| judges(e));
        if let Some(held) = &mut self.held_both_ways {
            held.judged_by_finite_elements = judging.is_some();
            held.too_thin_for_the_elements = match judging {
                Some(e) => {
                    let mut too_thin: Vec<HeldRegion> =
                        self.held.iter().filter(|h| h.drawn_too_thick(e.mesh.side_mm)).cloned().collect();
                    too_thin.sort_by(|a, b| a.thickness_mm.total_cmp(&b.thickness_mm));
                    held_at_different_places(&too_thin, model, profile)
                }
                None => Vec::new(),
            };
        }
        self.elements = judging.map(|e| Arc::new(ElementSafety::of(e)));
        self.deciding = deciding(&self.loads, self.elements.as_deref(), self.finite_elements.as_ref(), model);
        self.approved = self.thin_regions.is_empty() && self.deciding.as_ref().is_none_or(|d| d.safety_factor() >= 1.0);
        self
    }
}

/// The first of the held regions at different places (see [`different_places`]), in the file's
/// axes.
fn held_at_different_places(held: &[HeldRegion], model: &Model, profile: &PrintProfile) -> Vec<HeldSection> {
    different_places(held, |h| (h.cut.axis, h.centroid_mm), profile)
        .into_iter()
        .map(|h| {
            let (axis, offset_mm, position_mm) = in_file(h.cut, h.centroid_mm, model);
            let (area_mm2, thickness_mm) = (round_to(h.area_mm2, 1e-3), round_to(h.thickness_mm, 1e-3));
            HeldSection { axis, offset_mm, area_mm2, thickness_mm, position_mm }
        })
        .collect()
}

/// The first [`REPORTED_SECTIONS`] of `cuts` at different places: each on another axis than
/// those taken or further than two section spacings from them.
fn different_places<'a, T>(cuts: &'a [T], at: impl Fn(&T) -> (usize, DVec3), profile: &PrintProfile) -> Vec<&'a T> {
    let mut taken: Vec<&T> = Vec::new();
    for cut in cuts {
        let (axis, centroid) = at(cut);
        let apart = |t: &&T| {
            let (other_axis, other) = at(t);
            other_axis != axis || (other - centroid).length() > 2.0 * profile.section_spacing_mm
        };
        if taken.len() < REPORTED_SECTIONS && taken.iter().all(apart) {
            taken.push(cut);
        }
    }
    taken
}

/// Whether the solve judges: one that did not converge, quotes no element (everything within
/// reach of a singular edge), or whose elements miss much of the solid (walls thinner than they
/// are) judges nothing.
fn judges(elasticity: &Elasticity) -> bool {
    elasticity.converged() && elasticity.weakest().is_some() && elasticity.mesh.holds_enough()
}

/// The weakest of the solve's weakest place, its buckling and the sections it cannot see (all of
/// them where the solve does not judge); `loads` weakest first.
fn deciding(
    loads: &[SectionLoad],
    solved: Option<&ElementSafety>,
    report: Option<&FiniteElements>,
    model: &Model,
) -> Option<Deciding> {
    let section = loads.iter().find(|l| solved.is_none_or(|e| !e.sees(l)));
    let report = solved.and(report);
    let place = report.and_then(|r| r.weakest_places.first());
    let breaking = match (section, place) {
        (Some(section), Some(place)) if section.safety_factor >= place.safety_factor => {
            Some(Deciding::FiniteElements(place.clone()))
        }
        (Some(section), _) => Some(Deciding::Sections(weak_section(section, model))),
        (None, Some(place)) => Some(Deciding::FiniteElements(place.clone())),
        (None, None) => None,
    };
    let buckling = report.and_then(|r| r.buckling.as_ref()).filter(|b| b.converged);
    match (breaking, buckling) {
        (Some(breaking), Some(b)) if breaking.safety_factor() <= b.load_factor => Some(breaking),
        (_, Some(b)) => Some(Deciding::Buckling(b.clone())),
        (breaking, None) => breaking,
    }
}

fn finite_elements_report(result: &Elasticity, model: &Model, profile: &PrintProfile) -> FiniteElements {
    let weakest_places = result
        .weakest_places(REPORTED_SECTIONS, PLACES_APART_MM)
        .into_iter()
        .map(|e| {
            let governing = result.governing(e, profile);
            WeakPlace {
                position_mm: round_point(model.up.to_file(result.mesh.centre(e)).to_array()),
                safety_factor: round_significant(governing.safety_factor),
                stress_mpa: round_significant(governing.stress_mpa),
                across_layers: governing.across_layers,
            }
        })
        .collect();
    FiniteElements {
        element_mm: round_to(result.mesh.side_mm, 1e-6),
        elements: result.mesh.elements.len(),
        loose_elements: result.mesh.loose_elements,
        solid_meshed: round_to(result.mesh.cells_kept, 1e-3),
        solid_drawn: round_to(result.mesh.cells_drawn, 1e-3),
        iterations: result.solution.iterations,
        converged: result.converged(),
        quoted_from_singular_mm: elasticity::QUOTED_FROM_SINGULAR_MM,
        min_safety_factor: result.min_safety_factor().map(round_significant),
        weakest_places,
        buckling: result.buckling.as_ref().map(|b| Buckling {
            load_factor: round_significant(b.load_factor),
            position_mm: round_point(model.up.to_file(result.mesh.centre(b.element)).to_array()),
            iterations: b.iterations,
            converged: b.converged,
        }),
    }
}

/// A cut's plane in the file's axes: its axis's name and offset, and a point on it (internal frame).
/// The report's names of the file's axes, in order.
pub const FILE_AXES: [&str; 3] = ["x", "y", "z"];

fn in_file(cut: Cut, point: DVec3, model: &Model) -> (&'static str, f64, [f64; 3]) {
    // The up-axis turn is a rotation, so the cut's axis is one file axis, maybe reversed.
    let mut normal = DVec3::ZERO;
    normal[cut.axis] = 1.0;
    let file_normal = model.up.to_file(normal).to_array();
    let axis = (0..3).find(|&a| file_normal[a] != 0.0).unwrap_or(cut.axis);
    let position = model.up.to_file(point);
    (FILE_AXES[axis], round_to(position[axis], 1e-3), round_point(position.to_array()))
}

fn weak_section(load: &SectionLoad, model: &Model) -> WeakSection {
    let (axis, offset_mm, position_mm) = in_file(load.cut, load.centroid_mm, model);
    WeakSection {
        axis,
        offset_mm,
        area_mm2: round_to(load.area_mm2, 1e-3),
        safety_factor: round_significant(load.safety_factor),
        position_mm,
        stress_mpa: round_significant(load.stress_mpa),
        load_n: round_significant(load.load_n),
    }
}

/// What the cuts found: the regions that carry a hanging piece, and those held up from both sides.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct SectionCuts {
    pub loads: Vec<SectionLoad>,
    /// Regions whose pieces on both sides reach the build plate, themselves clear of it (a
    /// bridge's deck, a frame's corner): what each carries depends on how stiff the two sides
    /// are, which a cut cannot tell, so the finite-element solve judges them.
    pub held_both_ways: Vec<HeldRegion>,
}

/// A region of a cut held up from both sides, millimetres, internal frame.
#[derive(Clone, Debug, PartialEq)]
pub struct HeldRegion {
    pub cut: Cut,
    pub area_mm2: f64,
    /// Across the direction it bends most easily in ([`Region::bending_thickness`]).
    pub thickness_mm: f64,
    pub centroid_mm: DVec3,
}

impl HeldRegion {
    /// Whether elements `side_mm` a side draw the region with fewer than two through its
    /// thickness: rounded to whole elements, it is drawn stiffer and stronger than it is. A region
    /// narrower than two elements across a square of its area (a sliver where a cut grazes a
    /// curve) is not counted, as [`ElementSafety::sees`] does not count it.
    pub fn drawn_too_thick(&self, side_mm: f64) -> bool {
        two_elements_across(self.area_mm2.sqrt(), side_mm) && !two_elements_across(self.thickness_mm, side_mm)
    }
}

/// Whether a length spans at least two elements `side_mm` a side. A wall two elements thick on
/// the grid measures that to within rounding (the union of a cut's outlines puts their points on
/// an integer grid), and counts.
fn two_elements_across(length_mm: f64, side_mm: f64) -> bool {
    length_mm >= 2.0 * side_mm * (1.0 - 1e-6)
}

/// Every region of the cuts along all three axes, looking both ways, refined around the weakest
/// place of each axis and side, and on every plane a face of the model lies in.
pub fn section_loads(model: &Model, solid: &Solid, profile: &PrintProfile) -> SectionCuts {
    let positions: Vec<DVec3> = model.positions.iter().map(|p| *p * solid.scale).collect();
    let triangles = model.solid_triangles();
    let step = ((profile.section_spacing_mm / solid.cell_mm).round() as usize).max(1);
    let slicer = timing::stage("sections", || Slicer::new(&positions, &triangles));
    let first_pass = timing::stage("sections", || first_pass_cuts(&slicer, solid, step));
    timing::stage("section loads", || {
        let grid = MassGrid::new(solid, profile, positions.iter().map(|p| p.y).fold(f64::INFINITY, f64::min));
        loads_of_cuts(&slicer, &first_pass, &grid, solid, profile, step)
    })
}

/// One axis's first pass: the cell boundaries cut, with their sections looking up and down, and
/// the joints on the face planes, with the cell boundary nearest each.
struct FirstPass {
    ks: Vec<usize>,
    above: Vec<Section>,
    below: Vec<Section>,
    joint_ks: Vec<usize>,
    joints: Vec<Section>,
}

/// Where cell boundary `k` along `axis` lies, in millimetres.
fn boundary(solid: &Solid, axis: usize, k: usize) -> f64 {
    solid.origin[axis] + k as f64 * solid.cell_mm
}

/// The first pass's cuts along each axis: every `step` cells, looking up (above) and down
/// (below), and the joints on every face plane. A joint's cells beyond it are those beyond the
/// cell boundary nearest it.
fn first_pass_cuts(slicer: &Slicer, solid: &Solid, step: usize) -> Vec<FirstPass> {
    parallel::map(&[0, 1, 2], |&axis| {
        let ks: Vec<usize> = (step / 2..solid.dims[axis]).step_by(step).filter(|&k| k > 0).collect();
        let offsets: Vec<f64> = ks.iter().map(|&k| boundary(solid, axis, k)).collect();
        // Looking the other way differs only where a vertex lies on the plane.
        let above = slicer.sections(axis, &offsets, Side::Above);
        let mut below: Vec<Section> = above.iter().map(|s| s.looking(Side::Below)).collect();
        let touching: Vec<usize> = (0..ks.len()).filter(|&i| slicer.touches_vertex(axis, offsets[i])).collect();
        let touching_offsets: Vec<f64> = touching.iter().map(|&i| offsets[i]).collect();
        for (i, section) in touching.into_iter().zip(slicer.sections(axis, &touching_offsets, Side::Below)) {
            below[i] = section;
        }
        let faces = slicer.face_planes(axis);
        let joint_ks = faces
            .iter()
            .map(|&offset| {
                (((offset - solid.origin[axis]) / solid.cell_mm).round() as usize).clamp(1, solid.dims[axis] - 1)
            })
            .collect();
        FirstPass { ks, above, below, joint_ks, joints: slicer.joints(axis, &faces) }
    })
}

/// The loads on the first pass's cuts, on every cell boundary around the weakest of each axis
/// and side, and on the joints.
fn loads_of_cuts(
    slicer: &Slicer,
    first_pass: &[FirstPass],
    grid: &MassGrid,
    solid: &Solid,
    profile: &PrintProfile,
    step: usize,
) -> SectionCuts {
    let runs = Runs::of(grid);
    let per_axis = parallel::map(&[0, 1, 2], |&axis| {
        let (up, down) = parallel::join(
            || PiecesBeyond::sweep(&runs[axis], Side::Above),
            || PiecesBeyond::sweep(&runs[axis], Side::Below),
        );
        let pass = &first_pass[axis];
        let looking = |side: Side| {
            let (pieces, behind, sections) = match side {
                Side::Above => (&up, &down, &pass.above),
                Side::Below => (&down, &up, &pass.below),
            };
            let mut cuts = Cuts { pieces, behind, grid, profile, found: Vec::new(), held: Vec::new() };
            for (&k, section) in pass.ks.iter().zip(sections) {
                cuts.add(section, k);
            }
            // Then every cell boundary around the weakest cut of the first pass.
            let weakest = cuts.found.iter().min_by(|a, b| a.1.safety_factor.total_cmp(&b.1.safety_factor));
            if let Some(&(k, _)) = weakest {
                let around: Vec<usize> = (k.saturating_sub(step - 1).max(1)..(k + step).min(solid.dims[axis]))
                    .filter(|j| !pass.ks.contains(j))
                    .collect();
                let offsets: Vec<f64> = around.iter().map(|&k| boundary(solid, axis, k)).collect();
                for (&k, section) in around.iter().zip(&slicer.sections(axis, &offsets, side)) {
                    cuts.add(section, k);
                }
            }
            for (&k, joint) in pass.joint_ks.iter().zip(&pass.joints) {
                cuts.add(&joint.looking(side), k);
            }
            (cuts.found, cuts.held)
        };
        parallel::join(|| looking(Side::Above), || looking(Side::Below))
    });
    let mut out = SectionCuts::default();
    for ((found_up, held_up), (found_down, held_down)) in per_axis {
        out.loads.extend(found_up.into_iter().chain(found_down).map(|(_, l)| l));
        out.held_both_ways.extend(held_up.into_iter().chain(held_down));
    }
    out
}

/// The cuts of one axis looking one way, and what they found.
struct Cuts<'a> {
    /// The pieces beyond the cuts, and behind them (the sweep looking the other way).
    pieces: &'a PiecesBeyond<'a>,
    behind: &'a PiecesBeyond<'a>,
    grid: &'a MassGrid<'a>,
    profile: &'a PrintProfile,
    /// Each loaded region with the cell boundary its cut is at.
    found: Vec<(usize, SectionLoad)>,
    held: Vec<HeldRegion>,
}

impl Cuts<'_> {
    /// The regions of one cut at cell boundary `k`: those holding up a piece, grouped by the
    /// piece (each group one section), and those held up from both sides (counted looking up
    /// only, so each once).
    fn add(&mut self, section: &Section, k: usize) {
        let cut = section.cut;
        // The first layer of cells beyond the plane, and the first behind it.
        let (layer, behind) = match cut.side {
            Side::Above => (k, k - 1),
            Side::Below => (k - 1, k),
        };
        let mut groups: Vec<(u32, Vec<&Region>)> = Vec::new();
        for region in &section.regions {
            let Some(id) = self.pieces.piece_at(self.grid, layer, region) else { continue };
            let piece = self.pieces.layers[layer][id as usize];
            if piece.on_floor {
                // The build plate holds it up, not this section: unless it holds up the other
                // side too, from a region clear of the plate.
                let held_both_ways = || {
                    region.contours.iter().flatten().all(|&p| section.point(p).y > self.grid.floor_y)
                        && self
                            .behind
                            .piece_at(self.grid, behind, region)
                            .is_some_and(|b| self.behind.layers[behind][b as usize].on_floor)
                };
                if cut.side == Side::Above && held_both_ways() {
                    let centroid_mm = section.point(region.centroid);
                    let thickness_mm = region.bending_thickness();
                    self.held.push(HeldRegion { cut, area_mm2: region.area, thickness_mm, centroid_mm });
                }
                continue;
            }
            match groups.iter_mut().find(|(g, _)| *g == id) {
                Some((_, members)) => members.push(region),
                None => groups.push((id, vec![region])),
            }
        }
        let profile = self.profile;
        let strength = if cut.axis == 1 { profile.strength_between_layers_mpa } else { profile.strength_in_plane_mpa };
        for (id, regions) in groups {
            let piece = self.pieces.layers[layer][id as usize];
            if piece.mass_g <= 0.0 {
                continue;
            }
            let load_n = piece.mass_g * 1e-3 * GRAVITY * profile.drop_factor;
            let com = piece.moment / piece.mass_g;
            let stress = Stress::new(&regions, cut, load_n, com);
            for region in regions {
                let stress_mpa = stress.largest_on(region);
                if stress_mpa <= 0.0 {
                    continue; // the piece hangs straight over the region's centroid and pulls it evenly: nothing limits
                }
                self.found.push((
                    k,
                    SectionLoad {
                        cut,
                        area_mm2: region.area,
                        thickness_mm: region.bending_thickness(),
                        centroid_mm: section.point(region.centroid),
                        hanging_mass_g: piece.mass_g,
                        hanging_com_mm: com,
                        load_n,
                        stress_mpa,
                        safety_factor: strength / stress_mpa,
                    },
                ));
            }
        }
    }
}

/// The normal stress over a section carrying a downward load at a point: σ = N/A + a u + b w about
/// the section's centroid, with (a, b) from the bending moment and the second moments of area.
struct Stress {
    centroid: DVec2,
    axial: f64,
    gradient: DVec2,
}

impl Stress {
    fn new(regions: &[&Region], cut: Cut, load_n: f64, at: DVec3) -> Stress {
        let area: f64 = regions.iter().map(|r| r.area).sum();
        let centroid = regions.iter().map(|r| r.centroid * r.area).sum::<DVec2>() / area;
        // Second moments of the whole section about its centroid (parallel axes).
        let (mut i_uu, mut i_ww, mut i_uw) = (0.0, 0.0, 0.0);
        for r in regions {
            let d = r.centroid - centroid;
            i_uu += r.i_uu + r.area * d.x * d.x;
            i_ww += r.i_ww + r.area * d.y * d.y;
            i_uw += r.i_uw + r.area * d.x * d.y;
        }
        let (u, w) = in_plane_axes(cut.axis);
        let mut origin = [0.0; 3];
        origin[cut.axis] = cut.offset;
        origin[u] = centroid.x;
        origin[w] = centroid.y;
        let force = DVec3::new(0.0, -load_n, 0.0);
        let moment = (at - DVec3::from_array(origin)).cross(force);
        // The section's normal points toward the hanging piece. Balancing the piece: the normal
        // force is the load along it, and the stresses' moments give
        //   ∫σ u dA = -s M·e_w,  ∫σ w dA = s M·e_u,  with s the normal's sign along the axis.
        let s = cut.side.sign();
        let axial = s * force[cut.axis] / area;
        let (m_u, m_w) = (-s * moment[w], s * moment[u]);
        let det = i_uu * i_ww - i_uw * i_uw;
        let gradient = if det > 0.0 {
            DVec2::new((m_u * i_ww - m_w * i_uw) / det, (m_w * i_uu - m_u * i_uw) / det)
        } else {
            DVec2::ZERO
        };
        Stress { centroid, axial, gradient }
    }

    /// The largest stress magnitude over a region: the stress is linear, so at a corner.
    fn largest_on(&self, region: &Region) -> f64 {
        region
            .contours
            .iter()
            .flatten()
            .map(|&p| (self.axial + self.gradient.dot(p - self.centroid)).abs())
            .fold(0.0, f64::max)
    }
}

/// The solid's filled cells with their as-printed masses.
struct MassGrid<'a> {
    solid: &'a Solid,
    /// How much of each filled cell the printer fills, in index order.
    density: &'a [f64],
    grams_per_cell: f64,
    /// Cells whose centre lies below this stand on the build plate.
    floor_y: f64,
}

impl<'a> MassGrid<'a> {
    /// `lowest_y`: the model's lowest point; cells whose centre is within the floor tolerance of it
    /// stand on the build plate.
    fn new(solid: &'a Solid, profile: &PrintProfile, lowest_y: f64) -> Self {
        MassGrid {
            solid,
            density: solid.print_density(),
            grams_per_cell: profile.density_g_cm3 * 1e-3 * solid.cell_mm.powi(3),
            floor_y: lowest_y + profile.floor_tolerance_mm,
        }
    }

    /// Every filled cell with its place and what it weighs (its share of the model as printed),
    /// in index order.
    fn each_cell(&self, mut visit: impl FnMut([usize; 3], Piece)) {
        self.solid.each_stretch(|stretch| match stretch {
            Stretch::Whole { first_cell: [s, j, k], first_number, length } => {
                let on_floor = self.on_floor([s, j, k]);
                for (i, &d) in (s..).zip(&self.density[first_number..first_number + length]) {
                    let mass_g = d * self.grams_per_cell;
                    visit([i, j, k], Piece { mass_g, moment: self.solid.centre([i, j, k]) * mass_g, on_floor });
                }
            }
            Stretch::Side { number, cell, fraction, centre } => {
                visit(cell, self.side_piece(number, cell, fraction, centre))
            }
        });
    }

    /// The filled cells in index order as stretches along x, each with its first cell, its length
    /// and what its cells weigh together.
    fn each_stretch(&self, mut visit: impl FnMut([usize; 3], usize, Piece)) {
        self.solid.each_stretch(|stretch| match stretch {
            Stretch::Whole { first_cell: [s, j, k], first_number, length } => {
                let (mut mass_g, mut moment_x) = (0.0, 0.0);
                for (i, &d) in (s..).zip(&self.density[first_number..first_number + length]) {
                    let cell_g = d * self.grams_per_cell;
                    mass_g += cell_g;
                    moment_x += cell_g * self.solid.centre([i, j, k]).x;
                }
                let centre = self.solid.centre([s, j, k]);
                let moment = DVec3::new(moment_x, centre.y * mass_g, centre.z * mass_g);
                visit([s, j, k], length, Piece { mass_g, moment, on_floor: self.on_floor([s, j, k]) });
            }
            Stretch::Side { number, cell, fraction, centre } => {
                visit(cell, 1, self.side_piece(number, cell, fraction, centre))
            }
        });
    }

    /// What a cell on the solid's side weighs: its share of the model, `fraction` of the cell
    /// centred at `centre`.
    fn side_piece(&self, number: usize, cell: [usize; 3], fraction: f64, centre: DVec3) -> Piece {
        let mass_g = self.density[number] * fraction * self.grams_per_cell;
        Piece { mass_g, moment: centre * mass_g, on_floor: self.on_floor(cell) }
    }

    /// Whether a cell stands on the build plate.
    fn on_floor(&self, cell: [usize; 3]) -> bool {
        self.solid.centre(cell).y < self.floor_y
    }
}

/// What hangs on a cut: mass, first moment of mass (g mm), and whether it reaches the build plate.
#[derive(Clone, Copy, Debug, Default)]
struct Piece {
    mass_g: f64,
    moment: DVec3,
    on_floor: bool,
}

impl Piece {
    fn add(&mut self, other: Piece) {
        self.mass_g += other.mass_g;
        self.moment += other.moment;
        self.on_floor |= other.on_floor;
    }
}

/// A run of filled cells along a row of one layer: cells `start..end` along the run axis.
#[derive(Clone, Copy)]
struct Run {
    row: u32,
    start: u32,
    end: u32,
    piece: Piece,
}

/// The solid's filled cells as runs, layer by layer along one axis: far fewer than cells, so the
/// sweeps join runs rather than cells.
struct Runs {
    axis: usize,
    /// The in-layer axis runs go along, and the one rows are counted along.
    run_axis: usize,
    row_axis: usize,
    /// Runs of layer `l` are `runs[layer_start[l]..layer_start[l + 1]]`, by row, then start.
    layer_start: Vec<usize>,
    runs: Vec<Run>,
}

impl Runs {
    /// The runs for each of the three axes. Runs go along x where the layers allow it (along y
    /// for layers across x), rows along the remaining axis.
    fn of(grid: &MassGrid) -> [Runs; 3] {
        let (across_x, across_z) = parallel::join(|| Runs::across_x(grid), || Runs::across_z(grid));
        let across_y = across_z.regrouped(grid.solid.dims[1]);
        [across_x, across_y, across_z]
    }

    /// The runs of the layers across x: the cells of each column along y, rows along z.
    fn across_x(grid: &MassGrid) -> Runs {
        Runs::across(grid, [0, 1, 2])
    }

    /// The runs of the layers across z: the solid's runs along x, rows along y.
    fn across_z(grid: &MassGrid) -> Runs {
        Runs::across(grid, [2, 0, 1])
    }

    /// The runs of the layers across `axis`, along `run_axis`, rows along `row_axis`, each weighed
    /// by its cells' shares. The cells come in index order (z, then y, then x), so with rows along
    /// the slower axis each layer's runs come by row, then start.
    fn across(grid: &MassGrid, [axis, run_axis, row_axis]: [usize; 3]) -> Runs {
        let mut layers: Vec<Vec<Run>> = vec![Vec::new(); grid.solid.dims[axis]];
        // Adds `length` cells from `cell` on along the run axis, weighing `piece` together.
        let mut add = |cell: [usize; 3], length: usize, piece: Piece| {
            let (row, along, length) = (cell[row_axis] as u32, cell[run_axis] as u32, length as u32);
            let layer = &mut layers[cell[axis]];
            match layer.last_mut() {
                Some(run) if run.row == row && run.end == along => {
                    run.end += length;
                    run.piece.add(piece);
                }
                _ => layer.push(Run { row, start: along, end: along + length, piece }),
            }
        };
        // Runs along x take the solid's stretches whole; others cross them, a cell at a time.
        if run_axis == 0 {
            grid.each_stretch(add);
        } else {
            grid.each_cell(|cell, piece| add(cell, 1, piece));
        }
        let mut layer_start = vec![0];
        layer_start.extend(layers.iter().scan(0, |end, layer| {
            *end += layer.len();
            Some(*end)
        }));
        Runs { axis, run_axis, row_axis, layer_start, runs: layers.concat() }
    }

    /// The runs along x of layers across z, regrouped as the runs of the `layers` layers across
    /// y: the same runs, with their row (y) as the layer and their layer (z) as the row.
    fn regrouped(&self, layers: usize) -> Runs {
        let mut next = vec![0usize; layers + 1];
        for r in &self.runs {
            next[r.row as usize + 1] += 1;
        }
        for l in 0..layers {
            next[l + 1] += next[l];
        }
        let layer_start = next.clone();
        let mut runs = vec![Run { row: 0, start: 0, end: 0, piece: Piece::default() }; self.runs.len()];
        for z in 0..self.layer_start.len() - 1 {
            for r in &self.runs[self.layer(z)] {
                runs[next[r.row as usize]] = Run { row: z as u32, ..*r };
                next[r.row as usize] += 1;
            }
        }
        Runs { axis: 1, run_axis: 0, row_axis: 2, layer_start, runs }
    }

    fn layer(&self, layer: usize) -> std::ops::Range<usize> {
        self.layer_start[layer]..self.layer_start[layer + 1]
    }

    /// The run holding a cell of a layer, by its row and place along the run axis.
    fn run_at(&self, layer: usize, row: usize, along: usize) -> Option<usize> {
        let range = self.layer(layer);
        let runs = &self.runs[range.clone()];
        let k = runs.partition_point(|r| (r.row as usize, r.start as usize) <= (row, along));
        (k > 0 && runs[k - 1].row as usize == row && along < runs[k - 1].end as usize).then(|| range.start + k - 1)
    }
}

/// Calls `join` for every pair of runs, one from each list, that share a cell along the run axis
/// (each list of one row, by start).
fn overlapping(a: std::ops::Range<usize>, b: std::ops::Range<usize>, runs: &[Run], mut join: impl FnMut(usize, usize)) {
    let (mut i, mut j) = (a.start, b.start);
    while i < a.end && j < b.end {
        let (x, y) = (runs[i], runs[j]);
        if x.start < y.end && y.start < x.end {
            join(i, j);
        }
        if x.end <= y.end { i += 1 } else { j += 1 }
    }
}

/// Joins the pieces of two runs, adding up what the piece kept holds.
fn join(sets: &mut UnionFind, totals: &mut [Piece], a: usize, b: usize) {
    if let Some((kept, joined)) = sets.union(a, b) {
        let moved = totals[joined];
        totals[kept].add(moved);
    }
}

/// The rows of a layer's runs: for each row, its runs' range.
fn rows(runs: &[Run], range: std::ops::Range<usize>) -> Vec<(u32, std::ops::Range<usize>)> {
    let mut out: Vec<(u32, std::ops::Range<usize>)> = Vec::new();
    for k in range {
        match out.last_mut() {
            Some((row, r)) if *row == runs[k].row => r.end = k + 1,
            _ => out.push((runs[k].row, k..k + 1)),
        }
    }
    out
}

/// The connected pieces of the solid beyond every cell boundary along one axis, looking toward
/// one side, from one sweep that adds the layers one by one to a union-find of runs.
struct PiecesBeyond<'r> {
    runs: &'r Runs,
    /// For each run: the number, within its layer's list, of the piece that holds it when its
    /// layer is the first beyond the cut.
    piece_of: Vec<u32>,
    /// For each layer: the pieces of all the layers from it onward.
    layers: Vec<Vec<Piece>>,
}

impl<'r> PiecesBeyond<'r> {
    fn sweep(runs: &'r Runs, side: Side) -> PiecesBeyond<'r> {
        let count = runs.layer_start.len() - 1;
        let order: Vec<usize> = match side {
            Side::Above => (0..count).rev().collect(),
            Side::Below => (0..count).collect(),
        };
        let all = &runs.runs;
        let mut sets = UnionFind::new(all.len());
        let mut totals: Vec<Piece> = all.iter().map(|r| r.piece).collect();
        let mut piece_of = vec![0u32; all.len()];
        let mut layers = vec![Vec::new(); count];
        let mut seen_in = vec![usize::MAX; all.len()];
        let mut local = vec![0u32; all.len()];
        let mut previous_rows: Vec<(u32, std::ops::Range<usize>)> = Vec::new();
        for &layer in &order {
            let current_rows = rows(all, runs.layer(layer));
            // Within the layer: runs of neighbouring rows that overlap.
            for pair in current_rows.windows(2) {
                if pair[1].0 == pair[0].0 + 1 {
                    overlapping(pair[0].1.clone(), pair[1].1.clone(), all, |a, b| join(&mut sets, &mut totals, a, b));
                }
            }
            // With the layer added before: runs of the same row that overlap.
            let mut p = 0;
            for (row, range) in &current_rows {
                while p < previous_rows.len() && previous_rows[p].0 < *row {
                    p += 1;
                }
                if p < previous_rows.len() && previous_rows[p].0 == *row {
                    overlapping(range.clone(), previous_rows[p].1.clone(), all, |a, b| {
                        join(&mut sets, &mut totals, a, b)
                    });
                }
            }
            for k in runs.layer(layer) {
                let root = sets.find(k);
                if seen_in[root] != layer {
                    seen_in[root] = layer;
                    local[root] = layers[layer].len() as u32;
                    layers[layer].push(totals[root]);
                }
                piece_of[k] = local[root];
            }
            previous_rows = current_rows;
        }
        PiecesBeyond { runs, piece_of, layers }
    }

    /// The piece that a region of the cut holds up: the one holding the filled cells of the first
    /// layer beyond it whose centres lie in the region (a region narrower than a cell takes the
    /// filled cell nearest its centroid).
    fn piece_at(&self, grid: &MassGrid, layer: usize, region: &Region) -> Option<u32> {
        let solid = grid.solid;
        let (u, w) = in_plane_axes(self.runs.axis);
        let (lo, hi) = region
            .contours
            .iter()
            .flatten()
            .fold((DVec2::INFINITY, DVec2::NEG_INFINITY), |(lo, hi), &p| (lo.min(p), hi.max(p)));
        let to_index = |x: f64, a: usize| ((x - solid.origin[a]) / solid.cell_mm - 0.5).round();
        let range = |a: usize, lo: f64, hi: f64| {
            let first = to_index(lo, a).max(0.0) as usize;
            let last = (to_index(hi, a).max(0.0) as usize).min(solid.dims[a] - 1);
            first..=last
        };
        let piece_of_cell = |iu: usize, iw: usize| {
            let mut cell = [0; 3];
            cell[u] = iu;
            cell[w] = iw;
            let run = self.runs.run_at(layer, cell[self.runs.row_axis], cell[self.runs.run_axis])?;
            Some(self.piece_of[run])
        };
        let centre = |i: usize, a: usize| solid.origin[a] + (i as f64 + 0.5) * solid.cell_mm;
        for iu in range(u, lo.x, hi.x) {
            for iw in range(w, lo.y, hi.y) {
                if let Some(piece) = piece_of_cell(iu, iw)
                    && inside(region, DVec2::new(centre(iu, u), centre(iw, w)))
                {
                    return Some(piece);
                }
            }
        }
        let c = region.centroid;
        let near = |a: usize, x: f64| range(a, x - solid.cell_mm, x + solid.cell_mm);
        near(u, c.x)
            .flat_map(|iu| near(w, c.y).map(move |iw| (iu, iw)))
            .filter_map(|(iu, iw)| {
                piece_of_cell(iu, iw).map(|piece| (piece, (DVec2::new(centre(iu, u), centre(iw, w)) - c).length()))
            })
            .min_by(|a, b| a.1.total_cmp(&b.1))
            .map(|(piece, _)| piece)
    }
}

/// Whether a point lies in a region (even-odd over its outline and holes).
fn inside(region: &Region, p: DVec2) -> bool {
    let mut odd = false;
    for contour in &region.contours {
        for (k, &a) in contour.iter().enumerate() {
            let b = contour[(k + 1) % contour.len()];
            if (a.y > p.y) != (b.y > p.y) && p.x < a.x + (p.y - a.y) / (b.y - a.y) * (b.x - a.x) {
                odd = !odd;
            }
        }
    }
    odd
}
