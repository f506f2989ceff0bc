//! The strut tool: a strut from where the press was to where the release is, previewed as a rod
//! while the trigger is held; its ends sink into what they touch (the core's command).

use super::gesture::{Gesture, GestureEnded, Target, Tool, ToolSystems};
use crate::editing::history::Edit;
use crate::palette;
use bevy::prelude::*;
use printready_core::edit::corrections::Correction;
use printready_core::edit::suggestions::strut_radius_mm;

pub(super) fn plugin(app: &mut App) {
    app.add_systems(Update, (add_strut, show_preview).in_set(ToolSystems));
}

/// A strut shorter than this is a click, not a strut, in millimetres at print size.
const SHORTEST_STRUT_MM: f64 = 2.0;

fn add_strut(mut ended: MessageReader<GestureEnded>, target: Target, mut edits: MessageWriter<Edit>) {
    let Some(per_mm) = target.model_units_per_mm() else { return };
    let Some(placement) = &target.placement else { return };
    for GestureEnded { gesture, .. } in ended.read().filter(|e| e.tool == Tool::Strut) {
        let long_enough = gesture.start.distance(gesture.tip) >= placement.print_length(SHORTEST_STRUT_MM);
        if long_enough && target.touches(gesture.tip) {
            edits.write(Edit::Apply(Correction::AddStrut {
                from: placement.to_model(gesture.start),
                to: placement.to_model(gesture.tip),
                radius: strut_radius_mm(&target.profile.0) * per_mm,
            }));
        }
    }
}

/// The strut being drawn: a rod from the press to the tip.
#[derive(Component)]
pub struct StrutPreview;

fn show_preview(
    mut commands: Commands,
    tool: Res<Tool>,
    target: Target,
    gestures: Query<&Gesture>,
    mut previews: Query<(Entity, &mut Transform), With<StrutPreview>>,
    mut meshes: ResMut<Assets<Mesh>>,
    mut materials: ResMut<Assets<StandardMaterial>>,
) {
    let Some(placement) = &target.placement else { return };
    let drawn: Vec<&Gesture> = gestures.iter().filter(|_| *tool == Tool::Strut).collect();
    let mut previews = previews.iter_mut();
    for gesture in drawn {
        let length = gesture.start.distance(gesture.tip).max(1e-4);
        let along = (gesture.tip - gesture.start).normalize_or(Vec3::Y);
        let radius = placement.print_length(strut_radius_mm(&target.profile.0));
        let transform = Transform::from_translation((gesture.start + gesture.tip) / 2.0)
            .with_rotation(Quat::from_rotation_arc(Vec3::Y, along))
            .with_scale(Vec3::new(radius, length, radius));
        match previews.next() {
            Some((_, mut at)) => *at = transform,
            None => {
                commands.spawn((
                    StrutPreview,
                    Mesh3d(meshes.add(Cylinder::new(1.0, 1.0))),
                    MeshMaterial3d(materials.add(StandardMaterial {
                        base_color: palette::STRUT_PREVIEW,
                        alpha_mode: AlphaMode::Blend,
                        ..default()
                    })),
                    transform,
                ));
            }
        }
    }
    for (entity, _) in previews {
        commands.entity(entity).despawn();
    }
}
