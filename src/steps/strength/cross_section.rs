//! The cross-section viewer: a plane through the model, chosen in the panel by its direction and a
//! slider, drawn on the model in white with its area and how well it holds its load: once the
//! finite-element solve judges, by the elements the plane passes through, each drawn on the cut
//! as a square green to red by its safety factor; before, by the nearest cut the sections checked
//! (within two section spacings). The model is cut in the background; the plane shown is the last
//! one cut, and the latest asked for is cut next.

use super::analysis::{StrengthAnalysis, StrengthFirstLook};
use crate::model::background::{AnalysisThreads, Background};
use crate::model::current::{CurrentModel, Profile};
use crate::model::placement::ModelPlacement;
use crate::palette;
use crate::schedule::AppSystems;
use bevy::gizmos::config::GizmoConfigStore;
use bevy::math::DVec3;
use bevy::prelude::*;
use printready_core::analysis::strength::ElementSafety;
use printready_core::volume::sections::{Cut, Section, Side, print_section};
use printready_core::{Model, PrintProfile};

pub(super) fn plugin(app: &mut App) {
    app.init_resource::<CrossSection>()
        .init_resource::<CutView>()
        .init_resource::<Slicing>()
        .add_systems(Update, cut_model.in_set(AppSystems::Analyse))
        .add_systems(Update, draw_cut.run_if(resource_exists::<GizmoConfigStore>).in_set(AppSystems::Show));
}

/// Where the plane is: across which internal axis (0 x, 1 up, 2 z), and how far along the model's
/// extent on that axis (0 to 1).
#[derive(Resource, Clone, Copy, Debug, PartialEq)]
pub struct CrossSection {
    pub shown: bool,
    pub axis: usize,
    pub along: f32,
}

impl Default for CrossSection {
    fn default() -> Self {
        CrossSection { shown: false, axis: 1, along: 0.5 }
    }
}

/// The section at the plane, millimetres at print size, for the revision and the plane it was cut
/// at, the solve's elements on it, and how well it holds.
#[derive(Resource, Default)]
pub struct CutView {
    pub section: Option<(u64, Section)>,
    pub plane: Option<CrossSection>,
    pub elements: ElementsOnCut,
    /// The lowest safety factor of the elements on the cut, or of the nearest checked cut.
    pub safety_factor: Option<f64>,
}

/// The solve's quoted elements a cut passes through: each one's centre on the plane, millimetres
/// at print size, and its colour by its safety factor.
#[derive(Clone, Debug, Default)]
pub struct ElementsOnCut {
    pub side_mm: f64,
    pub squares: Vec<(DVec3, palette::Srgb, f64)>,
}

/// The cut being made: on the async compute pool, so dragging the slider never waits for it. One
/// runs at a time; the plane asked for last is cut next, and a cut of an older revision is dropped.
pub type Slicing = Background<(CrossSection, Section, ElementsOnCut)>;

/// Where the plane cuts the model's axis, millimetres at print size, for a model of these bounds.
fn plane_offset(model: &Model, (lo, hi): (DVec3, DVec3), profile: &PrintProfile, plane: CrossSection) -> f64 {
    (lo[plane.axis] + (hi[plane.axis] - lo[plane.axis]) * f64::from(plane.along))
        * model.print_scale(profile.target_size_mm)
}

fn slice(model: &Model, bounds: (DVec3, DVec3), profile: &PrintProfile, plane: CrossSection) -> Section {
    let cut = Cut { axis: plane.axis, offset: plane_offset(model, bounds, profile, plane), side: Side::Above };
    print_section(model, model.print_scale(profile.target_size_mm), cut)
}

/// The elements the plane at `offset` passes through, each a square on the plane.
fn elements_on(elements: &ElementSafety, axis: usize, offset: f64) -> ElementsOnCut {
    let on_plane = elements.on_plane(axis, offset);
    let colours = palette::strength_colours(&on_plane.iter().map(|(_, f)| Some(*f)).collect::<Vec<_>>());
    let squares = on_plane
        .iter()
        .zip(colours)
        .map(|((place, factor), colour)| {
            let mut centre = elements.centre(*place);
            centre[axis] = offset;
            (centre, colour, *factor)
        })
        .collect();
    ElementsOnCut { side_mm: elements.side_mm, squares }
}

fn cut_model(
    plane: Res<CrossSection>,
    current: Option<Res<CurrentModel>>,
    (profile, threads): (Res<Profile>, Res<AnalysisThreads>),
    (first_look, verdict): (Res<StrengthFirstLook>, Res<StrengthAnalysis>),
    (mut view, mut slicing): (ResMut<CutView>, ResMut<Slicing>),
    mut asked: Local<Option<(u64, CrossSection, bool)>>,
) {
    let Some(current) = current else { return };
    let revision = current.revision();
    if slicing.finish(Some(revision))
        && let Some((cut_for, (cut_plane, section, elements))) = slicing.result.take()
    {
        view.section = Some((cut_for, section));
        view.plane = Some(cut_plane);
        view.elements = elements;
    }
    let strength = first_look.latest(&verdict, revision);
    let solved = strength.and_then(|s| s.elements.clone());
    // Cut again when the plane moves, and when the solve's elements arrive.
    let wanted = (revision, *plane, solved.is_some());
    if plane.shown && *asked != Some(wanted) && !slicing.busy() {
        *asked = Some(wanted);
        let (model, bounds, profile, plane) = (current.shared(), current.bounds(), profile.0.clone(), *plane);
        slicing.start(revision, *threads, move || {
            let section = slice(&model, bounds, &profile, plane);
            let elements = solved.map(|e| elements_on(&e, plane.axis, section.cut.offset)).unwrap_or_default();
            (plane, section, elements)
        });
    }
    let Some(cut_plane) = view.plane else { return };
    let offset = plane_offset(current.model(), current.bounds(), &profile.0, cut_plane);
    let on_elements = view.elements.squares.iter().map(|(_, _, f)| *f).min_by(f64::total_cmp);
    view.safety_factor = on_elements.or_else(|| {
        strength?
            .loads
            .iter()
            .filter(|l| {
                l.cut.axis == cut_plane.axis && (l.cut.offset - offset).abs() <= 2.0 * profile.0.section_spacing_mm
            })
            .min_by(|a, b| (a.cut.offset - offset).abs().total_cmp(&(b.cut.offset - offset).abs()))
            .map(|l| l.safety_factor)
    });
}

fn draw_cut(
    plane: Res<CrossSection>,
    view: Res<CutView>,
    current: Option<Res<CurrentModel>>,
    placement: Option<Res<ModelPlacement>>,
    mut gizmos: Gizmos,
) {
    let (Some(current), Some(placement)) = (current, placement) else { return };
    let Some((revision, section)) = &view.section else { return };
    if !plane.shown || *revision != current.revision() {
        return;
    }
    for contour in section.regions.iter().flat_map(|r| &r.contours) {
        let points = contour.iter().chain(contour.first()).map(|p| placement.print_point(section.point(*p)));
        gizmos.linestrip(points, palette::OUTLINE);
    }
    let mut normal = Vec3::ZERO;
    normal[section.cut.axis] = 1.0;
    let rotation = Quat::from_rotation_arc(Vec3::Z, normal);
    let side = Vec2::splat(placement.print_length(view.elements.side_mm));
    for (centre, colour, _) in &view.elements.squares {
        let colour = Color::srgb(colour[0], colour[1], colour[2]);
        gizmos.rect(Isometry3d::new(placement.print_point(*centre), rotation), side, colour);
    }
}
