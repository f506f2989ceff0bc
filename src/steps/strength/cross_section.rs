//! The cross-section viewer: a plane through the model, chosen in the panel by its direction and a
//! slider, drawn on the model in white with its area and how well the nearest cut the strength
//! analysis checked (within two section spacings) holds its load. The model is cut in the
//! background; the plane shown is the last one cut, and the latest asked for is cut next.

use super::analysis::StrengthAnalysis;
use crate::model::background::{AnalysisThreads, Background};
use crate::model::current::{CurrentModel, Profile};
use crate::model::placement::ModelPlacement;
use crate::palette;
use crate::schedule::AppSystems;
use bevy::gizmos::config::GizmoConfigStore;
use bevy::math::DVec3;
use bevy::prelude::*;
use printready_core::volume::sections::{Cut, Section, Side, Slicer};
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
/// at, and the nearest checked cut's safety factor.
#[derive(Resource, Default)]
pub struct CutView {
    pub section: Option<(u64, Section)>,
    pub plane: Option<CrossSection>,
    pub safety_factor: Option<f64>,
}

/// The cut being made: on the async compute pool, so dragging the slider never waits for it. One
/// runs at a time; the plane asked for last is cut next, and a cut of an older revision is dropped.
pub type Slicing = Background<(CrossSection, Section)>;

/// Where the plane cuts the model's axis, millimetres at print size, for a model of these bounds.
fn plane_offset(model: &Model, (lo, hi): (DVec3, DVec3), profile: &PrintProfile, plane: CrossSection) -> f64 {
    (lo[plane.axis] + (hi[plane.axis] - lo[plane.axis]) * f64::from(plane.along))
        * model.print_scale(profile.target_size_mm)
}

fn slice(model: &Model, bounds: (DVec3, DVec3), profile: &PrintProfile, plane: CrossSection) -> Section {
    let scale = model.print_scale(profile.target_size_mm);
    let positions: Vec<_> = model.positions.iter().map(|p| *p * scale).collect();
    let cut = Cut { axis: plane.axis, offset: plane_offset(model, bounds, profile, plane), side: Side::Above };
    Slicer::new(&positions, &model.solid_triangles()).section(cut)
}

fn cut_model(
    plane: Res<CrossSection>,
    current: Option<Res<CurrentModel>>,
    (profile, threads): (Res<Profile>, Res<AnalysisThreads>),
    strength: Res<StrengthAnalysis>,
    (mut view, mut slicing): (ResMut<CutView>, ResMut<Slicing>),
    mut asked: Local<Option<(u64, CrossSection)>>,
) {
    let Some(current) = current else { return };
    let revision = current.revision();
    if slicing.finish(Some(revision))
        && let Some((cut_for, (cut_plane, section))) = slicing.result.take()
    {
        view.section = Some((cut_for, section));
        view.plane = Some(cut_plane);
    }
    if plane.shown && *asked != Some((revision, *plane)) && !slicing.busy() {
        *asked = Some((revision, *plane));
        let (model, bounds, profile, wanted) = (current.shared(), current.bounds(), profile.0.clone(), *plane);
        slicing.start(revision, *threads, move || (wanted, slice(&model, bounds, &profile, wanted)));
    }
    let Some(cut_plane) = view.plane else { return };
    let offset = plane_offset(current.model(), current.bounds(), &profile.0, cut_plane);
    view.safety_factor = strength.current(revision).and_then(|s| {
        s.loads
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
}
