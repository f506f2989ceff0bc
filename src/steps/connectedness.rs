//! The connectedness step: on every [`ModelChanged`] the core's analysis runs in the background;
//! its result colours the model as the thesis did, the main piece green, every other red, and at
//! this step each weak joint (where pieces meet only at an edge or a point, or hang on a neck) is
//! ringed in yellow, and each loose piece is ringed and numbered (the number its fix names),
//! however small it is; the piece whose fix is pointed at is picked out with an arrow.

use super::step::{Step, StepColours, analysed_at};
use crate::model::background::{AnalysisThreads, Background};
use crate::model::current::{CurrentModel, ModelChanged, Profile};
use crate::model::placement::ModelPlacement;
use crate::palette;
use crate::schedule::AppSystems;
use crate::text::words::piece_number;
use bevy::camera::RenderTarget;
use bevy::gizmos::GizmoPlugin;
use bevy::gizmos::config::GizmoConfigStore;
use bevy::math::DVec3;
use bevy::prelude::*;
use printready_core::analysis::connectedness::{self, AsModelled, Connectedness};
use std::sync::Arc;

/// Shared, so its colours are worked out in the background without a copy of it.
pub type ConnectednessAnalysis = Background<Arc<Connectedness>>;
/// The components as modelled, which need no solid: shown while the whole analysis runs.
pub type ConnectednessFirstLook = Background<AsModelled>;

pub(super) fn plugin(app: &mut App) {
    app.init_resource::<ConnectednessAnalysis>()
        .init_resource::<ConnectednessFirstLook>()
        .init_resource::<PointedPiece>()
        .add_systems(
            Update,
            (
                start_analysis.run_if(on_message::<ModelChanged>.and_then(analysed_at(Step::Connectedness))),
                finish_analysis,
            )
                .chain()
                .in_set(AppSystems::Analyse),
        )
        .add_systems(
            Update,
            (draw_weak_joints, draw_loose_pieces)
                .run_if(resource_exists::<GizmoConfigStore>.and_then(resource_equals(Step::Connectedness)))
                .in_set(AppSystems::Show),
        );
    // Where something is drawn (the headless tests draw nothing).
    if app.is_plugin_added::<GizmoPlugin>() {
        app.init_gizmo_group::<PieceNumbers>().add_systems(Startup, bold_numbers);
    }
}

fn start_analysis(
    current: Res<CurrentModel>,
    profile: Res<Profile>,
    threads: Res<AnalysisThreads>,
    mut analysis: ResMut<ConnectednessAnalysis>,
    mut first_look: ResMut<ConnectednessFirstLook>,
) {
    let model = current.shared();
    first_look.start(current.revision(), *threads, move || connectedness::as_modelled(&model));
    analysis.start_on(&current, &profile.0, *threads, |model, solid, profile| {
        Arc::new(connectedness::analyse(model, solid, profile))
    });
}

fn finish_analysis(
    current: Option<Res<CurrentModel>>,
    threads: Res<AnalysisThreads>,
    mut analysis: ResMut<ConnectednessAnalysis>,
    mut first_look: ResMut<ConnectednessFirstLook>,
    mut colours: ResMut<StepColours>,
) {
    let revision = current.map(|c| c.revision());
    first_look.finish(revision);
    if analysis.finish(revision)
        && let Some((revision, result)) = &analysis.result
    {
        let result = result.clone();
        colours.start(Step::Connectedness, *revision, *threads, move || palette::piece_colours(&result));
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

/// The pieces' numbers: drawn bold, over the model.
#[derive(Default, Reflect, GizmoConfigGroup)]
pub struct PieceNumbers;

fn bold_numbers(mut store: ResMut<GizmoConfigStore>) {
    let (config, _) = store.config_mut::<PieceNumbers>();
    config.line.width = 3.0;
    config.depth_bias = -1.0;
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
/// model's size across, so that a speck on a large model can be found; a piece too big for that
/// (which is seen anyway) gets a ring of twice the least size at its centre.
pub fn piece_marks(result: &Connectedness, placement: &ModelPlacement, pointed: PointedPiece) -> Vec<PieceMark> {
    let least = placement.marker(1.0 / 20.0);
    (1..result.group_list.len())
        .map(|piece| {
            let group = &result.group_list[piece];
            PieceMark {
                piece,
                centre: placement.report_point(group.centroid_mm),
                radius: placement.print_length(0.6 * group.extent_mm).clamp(least, 2.0 * least),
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
    mut numbers: Gizmos<PieceNumbers>,
) {
    let (Some(current), Some(placement)) = (current, placement) else { return };
    let Some(result) = analysis.current(current.revision()) else { return };
    // The numbers face whoever looks: the headset's eyes where there are (they draw into texture
    // views), the window's camera otherwise, never the world panel's (it draws into a picture).
    let looking = |wanted: fn(Option<&RenderTarget>) -> bool| cameras.iter().find(|(_, target)| wanted(*target));
    let eyes = looking(|target| matches!(target, Some(RenderTarget::TextureView(_))));
    let Some((eye, _)) = eyes.or_else(|| looking(|target| !matches!(target, Some(RenderTarget::Image(_))))) else {
        return;
    };
    let (right, up) = (eye.right().as_vec3(), eye.up().as_vec3());
    let world_up = placement.transform.rotation * Vec3::Y;
    let marks = piece_marks(result, &placement, *pointed);
    // One height for every number, half again the smallest ring's size, so all read alike.
    let height = 1.5 * placement.marker(1.0 / 20.0);
    let (lo, hi) = current.bounds();
    let corners = (0..8).map(|i| {
        let pick = |bit: usize, a: f64, b: f64| if i & bit == 0 { a } else { b };
        placement.to_world(DVec3::new(pick(1, lo.x, hi.x), pick(2, lo.y, hi.y), pick(4, lo.z, hi.z)))
    });
    let across =
        corners.map(|c| c.dot(right)).fold((f32::INFINITY, f32::NEG_INFINITY), |(a, b), x| (a.min(x), b.max(x)));
    for (mark, label) in marks.iter().zip(number_labels(&marks, right, up, height, across)) {
        let colour = if mark.pointed { palette::POINTED_PIECE } else { palette::LOOSE_PIECE };
        gizmos.sphere(Isometry3d::from_translation(mark.centre), mark.radius, colour);
        let number = piece_number(mark.piece);
        let width = NUMBER_WIDTH * height * number.len() as f32;
        // A line from the ring to the near end of its number.
        let near = if label.dot(right) > mark.centre.dot(right) { label } else { label + right * width };
        gizmos.line(mark.centre, near + up * 0.5 * height, colour);
        draw_number(&mut numbers, &number, label, right * height, up * height, colour);
        if mark.pointed {
            gizmos.arrow(
                mark.centre + world_up * 5.0 * mark.radius,
                mark.centre + world_up * 1.1 * mark.radius,
                colour,
            );
        }
    }
}

/// Where each mark's number goes (its bottom left corner), as seen from the camera (`right` and
/// `up`): in a column clear of the model, which spans `across` along `right`, on the side of the
/// model the piece is on, level with the piece, moved up past the numbers below it that it would
/// cover, so that pieces close together keep numbers that can be read.
pub fn number_labels(marks: &[PieceMark], right: Vec3, up: Vec3, height: f32, across: (f32, f32)) -> Vec<Vec3> {
    let middle = (across.0 + across.1) / 2.0;
    let mut labels = vec![Vec3::ZERO; marks.len()];
    for left in [true, false] {
        let mut side: Vec<usize> =
            (0..marks.len()).filter(|&i| (marks[i].centre.dot(right) < middle) == left).collect();
        side.sort_by(|&a, &b| marks[a].centre.dot(up).total_cmp(&marks[b].centre.dot(up)));
        let mut lowest_free = f32::NEG_INFINITY;
        for i in side {
            let mark = &marks[i];
            let width = NUMBER_WIDTH * height * piece_number(mark.piece).len() as f32;
            let x = if left { across.0 - 0.5 * height - width } else { across.1 + 0.5 * height };
            let y = (mark.centre.dot(up) - 0.5 * height).max(lowest_free);
            lowest_free = y + 1.3 * height;
            labels[i] = mark.centre + right * (x - mark.centre.dot(right)) + up * (y - mark.centre.dot(up));
        }
    }
    labels
}

/// A digit's advance along the line, as a share of its height.
const NUMBER_WIDTH: f32 = 0.8;

/// The segments of a seven-segment digit, each from one corner to another of a cell half as wide
/// as it is tall (corners: 0 top left, 1 top right, 2 middle left, 3 middle right, 4 bottom
/// left, 5 bottom right), and which of them each digit lights.
const SEGMENTS: [(usize, usize); 7] = [(0, 1), (1, 3), (3, 5), (4, 5), (2, 4), (0, 2), (2, 3)];
const DIGITS: [u8; 10] =
    [0b0111111, 0b0000110, 0b1011011, 0b1001111, 0b1100110, 0b1101101, 0b1111101, 0b0000111, 0b1111111, 0b1101111];

/// `text`'s digits drawn with lines from `at` (the first digit's bottom left corner), along
/// `across` (a digit's height, to the right) and `up` (its height, upwards).
fn draw_number(gizmos: &mut Gizmos<PieceNumbers>, text: &str, at: Vec3, across: Vec3, up: Vec3, colour: Color) {
    for (n, digit) in text.chars().filter_map(|c| c.to_digit(10)).enumerate() {
        let origin = at + across * NUMBER_WIDTH * n as f32;
        let corner = |c: usize| origin + across * 0.5 * (c % 2) as f32 + up * (1.0 - 0.5 * (c / 2) as f32);
        for (segment, (from, to)) in SEGMENTS.iter().enumerate() {
            if DIGITS[digit as usize] & (1 << segment) != 0 {
                gizmos.line(corner(*from), corner(*to), colour);
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_numbers_of_pieces_close_together_stand_clear_of_the_model_and_of_each_other() {
        let (right, up, height) = (Vec3::X, Vec3::Y, 0.01);
        let mark = |piece, x, y| PieceMark { piece, centre: Vec3::new(x, y, 0.0), radius: 0.004, pointed: false };
        // The model spans -0.1 to 0.1: three pieces on one spot on the right, one on the left.
        let marks = [mark(2, 0.05, 0.02), mark(3, 0.051, 0.02), mark(10, 0.05, 0.021), mark(4, -0.05, 0.03)];
        let labels = number_labels(&marks, right, up, height, (-0.1, 0.1));
        for (i, a) in labels.iter().enumerate().take(3) {
            assert!(a.x > 0.1, "{a} is over the model");
            for b in &labels[i + 1..3] {
                assert!((a.y - b.y).abs() >= height, "{a} and {b} cover each other");
            }
        }
        // Alone on its side: level with its piece, left of the model.
        assert!(
            labels[3]
                .abs_diff_eq(Vec3::new(-0.1 - 0.5 * height - NUMBER_WIDTH * height, 0.03 - 0.5 * height, 0.0), 1e-6)
        );
    }
}
