//! The cross-section viewer: a plane through the model, chosen in the panel by its direction and a
//! slider, drawn on the model in white with its area and how well the nearest cut the strength
//! analysis checked (within two section spacings) holds its load.

use super::analysis::StrengthAnalysis;
use crate::model::current::{CurrentModel, Profile};
use crate::model::placement::ModelPlacement;
use crate::palette;
use crate::schedule::AppSystems;
use bevy::gizmos::config::GizmoConfigStore;
use bevy::prelude::*;
use printready_core::volume::sections::{Cut, Section, Side, Slicer};

pub(super) fn plugin(app: &mut App) {
    app.init_resource::<CrossSection>()
        .init_resource::<CutView>()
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

/// The section at the plane, millimetres at print size, and the nearest checked cut's safety
/// factor, for the revision they were made for.
#[derive(Resource, Default)]
pub struct CutView {
    pub section: Option<(u64, Section)>,
    pub safety_factor: Option<f64>,
}

fn cut_model(
    plane: Res<CrossSection>,
    current: Option<Res<CurrentModel>>,
    profile: Res<Profile>,
    strength: Res<StrengthAnalysis>,
    mut view: ResMut<CutView>,
    mut cut_for: Local<Option<(u64, CrossSection, bool)>>,
) {
    let Some(current) = current else { return };
    let key = Some((current.revision(), *plane, strength.current(current.revision()).is_some()));
    if !plane.shown || *cut_for == key {
        return;
    }
    *cut_for = key;
    let scale = current.model().print_scale(profile.0.target_size_mm);
    let positions: Vec<_> = current.model().positions.iter().map(|p| *p * scale).collect();
    let triangles = current.model().solid_triangles();
    let (lo, hi) = current.model().bounds();
    let offset = (lo[plane.axis] + (hi[plane.axis] - lo[plane.axis]) * f64::from(plane.along)) * scale;
    let cut = Cut { axis: plane.axis, offset, side: Side::Above };
    view.section = Some((current.revision(), Slicer::new(&positions, &triangles).section(cut)));
    view.safety_factor = strength.current(current.revision()).and_then(|s| {
        s.loads
            .iter()
            .filter(|l| l.cut.axis == plane.axis && (l.cut.offset - offset).abs() <= 2.0 * profile.0.section_spacing_mm)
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
