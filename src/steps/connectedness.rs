//! The connectedness step: on every [`ModelChanged`] the core's analysis runs in the background;
//! its result colours the model as the thesis did, the main piece green, every other red, and at
//! this step each weak joint (where pieces meet only at an edge or a point, or hang on a neck) is
//! ringed in yellow, and each loose piece is ringed and numbered (the number its fix names),
//! however small it is; the piece whose fix is pointed at is picked out with an arrow.

use super::step::{Step, StepColours};
use crate::model::background::{AnalysisThreads, Background};
use crate::model::current::{CurrentModel, ModelChanged, Profile};
use crate::model::placement::ModelPlacement;
use crate::palette;
use crate::schedule::AppSystems;
use crate::text::words::piece_number;
use bevy::camera::RenderTarget;
use bevy::gizmos::config::GizmoConfigStore;
use bevy::prelude::*;
use printready_core::analysis::connectedness::{self, AsModelled, Connectedness};

pub type ConnectednessAnalysis = Background<Connectedness>;
/// The components as modelled, which need no solid: shown while the whole analysis runs.
pub type ConnectednessFirstLook = Background<AsModelled>;

pub(super) fn plugin(app: &mut App) {
    app.init_resource::<ConnectednessAnalysis>()
        .init_resource::<ConnectednessFirstLook>()
        .init_resource::<PointedPiece>()
        .add_systems(
            Update,
            (start_analysis.run_if(on_message::<ModelChanged>), finish_analysis).chain().in_set(AppSystems::Analyse),
        )
        .add_systems(
            Update,
            (draw_weak_joints, draw_loose_pieces)
                .run_if(resource_exists::<GizmoConfigStore>.and_then(resource_equals(Step::Connectedness)))
                .in_set(AppSystems::Show),
        );
}

fn start_analysis(
    current: Res<CurrentModel>,
    profile: Res<Profile>,
    threads: Res<AnalysisThreads>,
    mut analysis: ResMut<ConnectednessAnalysis>,
    mut first_look: ResMut<ConnectednessFirstLook>,
) {
    let model = current.model().clone();
    first_look.start(current.revision(), *threads, move || connectedness::as_modelled(&model));
    analysis.start_on(&current, &profile.0, *threads, connectedness::analyse);
}

fn finish_analysis(
    current: Option<Res<CurrentModel>>,
    mut analysis: ResMut<ConnectednessAnalysis>,
    mut first_look: ResMut<ConnectednessFirstLook>,
    mut colours: ResMut<StepColours>,
) {
    let revision = current.map(|c| c.revision());
    first_look.finish(revision);
    if analysis.finish(revision)
        && let Some((revision, result)) = &analysis.result
    {
        colours.0.insert(Step::Connectedness, (*revision, palette::piece_colours(result)));
    }
}

fn draw_weak_joints(
    current: Option<Res<CurrentModel>>,
    analysis: Res<ConnectednessAnalysis>,
    placement: Option<Res<ModelPlacement>>,
    mut gizmos: Gizmos,
) {
    let (Some(current), Some(placement)) = (current, placement) else { return };
    let Some(result) = analysis.current(current.revision()) else { return };
    for joint in &result.weak_joints {
        let at = Isometry3d::from_translation(placement.report_point(joint.position_mm));
        gizmos.sphere(at, placement.marker(1.0 / 25.0), palette::WEAK_JOINT);
    }
}

/// The loose piece the child points at (its fix's button is hovered), as an index into the
/// connectedness report's `group_list`.
#[derive(Resource, Clone, Copy, Debug, Default, PartialEq)]
pub struct PointedPiece(pub Option<usize>);

/// How a loose piece is marked in the world: a ring around it that shows however small the piece
/// is, and whether it is the one pointed at.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PieceMark {
    pub piece: usize,
    pub centre: Vec3,
    pub radius: f32,
    pub pointed: bool,
}

/// The marks of every piece but the main one: around the piece, and at least a twentieth of the
/// model's size across, so that a speck on a large model can be found.
pub fn piece_marks(result: &Connectedness, placement: &ModelPlacement, pointed: PointedPiece) -> Vec<PieceMark> {
    let least = placement.marker(1.0 / 20.0);
    (1..result.group_list.len())
        .map(|piece| {
            let group = &result.group_list[piece];
            PieceMark {
                piece,
                centre: placement.report_point(group.centroid_mm),
                radius: placement.print_length(0.6 * group.extent_mm).max(least),
                pointed: pointed.0 == Some(piece),
            }
        })
        .collect()
}

fn draw_loose_pieces(
    current: Option<Res<CurrentModel>>,
    analysis: Res<ConnectednessAnalysis>,
    placement: Option<Res<ModelPlacement>>,
    pointed: Res<PointedPiece>,
    cameras: Query<(&GlobalTransform, Option<&RenderTarget>), With<Camera3d>>,
    mut gizmos: Gizmos,
) {
    let (Some(current), Some(placement)) = (current, placement) else { return };
    let Some(result) = analysis.current(current.revision()) else { return };
    // The numbers face the camera that shows the model (not the world panel's, which draws into a
    // picture).
    let Some((eye, _)) = cameras.iter().find(|(_, target)| !matches!(target, Some(RenderTarget::Image(_)))) else {
        return;
    };
    let (right, up) = (eye.right().as_vec3(), eye.up().as_vec3());
    let world_up = placement.transform.rotation * Vec3::Y;
    for mark in piece_marks(result, &placement, *pointed) {
        let colour = if mark.pointed { palette::POINTED_PIECE } else { palette::LOOSE_PIECE };
        gizmos.sphere(Isometry3d::from_translation(mark.centre), mark.radius, colour);
        let digit_height = mark.radius;
        let at = mark.centre + right * 1.2 * mark.radius - up * 0.5 * digit_height;
        draw_number(&mut gizmos, piece_number(mark.piece), at, right * digit_height, up * digit_height, colour);
        if mark.pointed {
            gizmos.arrow(
                mark.centre + world_up * 5.0 * mark.radius,
                mark.centre + world_up * 1.1 * mark.radius,
                colour,
            );
        }
    }
}

/// The segments of a seven-segment digit, each from one corner to another of a cell half as wide
/// as it is tall (corners: 0 top left, 1 top right, 2 middle left, 3 middle right, 4 bottom
/// left, 5 bottom right), and which of them each digit lights.
const SEGMENTS: [(usize, usize); 7] = [(0, 1), (1, 3), (3, 5), (4, 5), (2, 4), (0, 2), (2, 3)];
const DIGITS: [u8; 10] =
    [0b0111111, 0b0000110, 0b1011011, 0b1001111, 0b1100110, 0b1101101, 0b1111101, 0b0000111, 0b1111111, 0b1101111];

/// `text`'s digits drawn with lines from `at` (the first digit's bottom left corner), along
/// `across` (a digit's height, to the right) and `up` (its height, upwards).
fn draw_number(gizmos: &mut Gizmos, text: String, at: Vec3, across: Vec3, up: Vec3, colour: Color) {
    for (n, digit) in text.chars().filter_map(|c| c.to_digit(10)).enumerate() {
        let origin = at + across * 0.8 * n as f32;
        let corner = |c: usize| origin + across * 0.5 * (c % 2) as f32 + up * (1.0 - 0.5 * (c / 2) as f32);
        for (segment, (from, to)) in SEGMENTS.iter().enumerate() {
            if DIGITS[digit as usize] & (1 << segment) != 0 {
                gizmos.line(corner(*from), corner(*to), colour);
            }
        }
    }
}
