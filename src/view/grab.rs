//! The grab: holding both grips moves, turns and scales the workspace about the hands'
//! midpoint; holding one moves and turns it with that hand. After the thesis's chapter 4.1, with its
//! formulas corrected: the scale is the starting scale times the ratio of the hands' distance to
//! their starting distance (the thesis added the difference, which can go negative), and the turn
//! from the starting hand direction to the current one is applied in world space (`diff * start`).
//! Any [`Controller`] grabs: the VR hands, or a test.

use crate::input::controller::{Controller, ControllerSystems};
use crate::model::placement::Workspace;
use bevy::prelude::*;

pub(super) fn plugin(app: &mut App) {
    app.add_systems(Update, grab_workspace.in_set(ControllerSystems::Use));
}

/// The workspace after a two-hand grab from hands at `from` to hands at `to`.
pub fn two_hand_grab(start: Transform, from: [Vec3; 2], to: [Vec3; 2]) -> Transform {
    let (before, after) = (from[1] - from[0], to[1] - to[0]);
    let ratio = after.length() / before.length().max(1e-6);
    let turn = Quat::from_rotation_arc(before.normalize_or(Vec3::X), after.normalize_or(Vec3::X));
    let (middle_before, middle_after) = ((from[0] + from[1]) / 2.0, (to[0] + to[1]) / 2.0);
    Transform {
        translation: middle_after + turn * ((start.translation - middle_before) * ratio),
        rotation: turn * start.rotation,
        scale: start.scale * ratio,
    }
}

/// The workspace after a one-hand grab from the hand's pose `from` to `to`: it follows the hand.
pub fn one_hand_grab(start: Transform, from: Transform, to: Transform) -> Transform {
    let turn = to.rotation * from.rotation.inverse();
    Transform {
        translation: to.translation + turn * (start.translation - from.translation),
        rotation: turn * start.rotation,
        scale: start.scale,
    }
}

/// A grab in progress: the workspace and the gripping hands' poses when it began.
#[derive(Clone, Debug, PartialEq)]
enum Grab {
    One { start: Transform, hand: Entity, from: Transform },
    Two { start: Transform, hands: [Entity; 2], from: [Vec3; 2] },
}

fn grab_workspace(
    controllers: Query<(Entity, &Controller, &Transform)>,
    mut workspace: ResMut<Workspace>,
    mut grab: Local<Option<Grab>>,
) {
    let gripping: Vec<(Entity, Transform)> =
        controllers.iter().filter(|(_, c, _)| c.grip).map(|(e, _, t)| (e, *t)).collect();
    let pose = |entity: Entity| gripping.iter().find(|(e, _)| *e == entity).map(|(_, t)| *t);
    // A grab goes on while the same hands hold; any change of hands starts it again from here.
    let going_on = match &*grab {
        Some(Grab::One { hand, .. }) => gripping.len() == 1 && pose(*hand).is_some(),
        Some(Grab::Two { hands, .. }) => gripping.len() == 2 && hands.iter().all(|h| pose(*h).is_some()),
        None => false,
    };
    if !going_on {
        *grab = match gripping.as_slice() {
            [(hand, from)] => Some(Grab::One { start: workspace.0, hand: *hand, from: *from }),
            [(a, at_a), (b, at_b), ..] => {
                Some(Grab::Two { start: workspace.0, hands: [*a, *b], from: [at_a.translation, at_b.translation] })
            }
            [] => None,
        };
        return;
    }
    let moved = match grab.as_ref() {
        Some(Grab::One { start, hand, from }) => pose(*hand).map(|to| one_hand_grab(*start, *from, to)),
        Some(Grab::Two { start, hands, from }) => {
            let to = hands.map(|h| pose(h).map_or(Vec3::ZERO, |t| t.translation));
            Some(two_hand_grab(*start, *from, to))
        }
        None => None,
    };
    if let Some(moved) = moved.filter(|m| *m != workspace.0) {
        workspace.0 = moved;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn close(a: Vec3, b: Vec3) -> bool {
        a.distance(b) < 1e-5
    }

    #[test]
    fn hands_twice_as_far_apart_scale_the_workspace_twice_about_their_midpoint() {
        let start = Transform::from_xyz(0.0, 1.0, 0.0);
        let moved = two_hand_grab(
            start,
            [Vec3::new(-0.1, 1.0, 0.0), Vec3::new(0.1, 1.0, 0.0)],
            [Vec3::new(-0.2, 1.0, 0.0), Vec3::new(0.2, 1.0, 0.0)],
        );
        assert!(close(moved.scale, Vec3::splat(2.0)));
        assert!(close(moved.translation, Vec3::new(0.0, 1.0, 0.0)), "the midpoint stays put: {moved:?}");
        // The thesis's sum of differences would go negative here; the ratio stays positive.
        let near = two_hand_grab(
            start,
            [Vec3::new(-0.3, 1.0, 0.0), Vec3::new(0.3, 1.0, 0.0)],
            [Vec3::new(-0.01, 1.0, 0.0), Vec3::new(0.01, 1.0, 0.0)],
        );
        assert!(near.scale.x > 0.0 && (near.scale.x - 1.0 / 30.0).abs() < 1e-5);
    }

    #[test]
    fn turning_the_hands_turns_the_workspace_in_world_space() {
        // Already turned 90 degrees about x; the hands then turn 90 degrees about y.
        let start = Transform::from_rotation(Quat::from_rotation_x(std::f32::consts::FRAC_PI_2));
        let moved = two_hand_grab(
            start,
            [Vec3::new(-1.0, 0.0, 0.0), Vec3::new(1.0, 0.0, 0.0)],
            [Vec3::new(0.0, 0.0, 1.0), Vec3::new(0.0, 0.0, -1.0)],
        );
        let turn = Quat::from_rotation_y(std::f32::consts::FRAC_PI_2);
        let same = |a: Quat, b: Quat| a.dot(b).abs() > 1.0 - 1e-6;
        assert!(same(moved.rotation, turn * start.rotation), "diff * start");
        assert!(!same(moved.rotation, start.rotation * turn), "not start * diff");
    }

    #[test]
    fn one_hand_carries_the_workspace() {
        let start = Transform::from_xyz(0.0, 0.0, -1.0);
        let from = Transform::from_xyz(0.0, 1.0, 0.0);
        let to = Transform::from_xyz(0.5, 1.0, 0.0).with_rotation(Quat::from_rotation_y(std::f32::consts::PI));
        let moved = one_hand_grab(start, from, to);
        // The workspace was 1 m in front of and below the hand; it turns half round with it.
        assert!(close(moved.translation, Vec3::new(0.5, 0.0, 1.0)), "{moved:?}");
        assert_eq!(moved.scale, start.scale);
    }
}
