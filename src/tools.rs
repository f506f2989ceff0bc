//! The tools plugin: the strut, thicken and delete tools, each one gesture of any [`Controller`]:
//! press on the model, move, release. The strut runs from where the press was to where the release
//! is, previewed while the trigger is held; thicken grows the longer it is held; delete removes the
//! piece pressed on.

use crate::controllers::Controller;
use crate::history::Edit;
use crate::model::{CurrentModel, ModelPlacement, Profile};
use bevy::ecs::system::SystemParam;
use bevy::prelude::*;
use printready_core::corrections::Correction;
use printready_core::suggestions::STRUT_RADIUS_MM;

pub fn plugin(app: &mut App) {
    app.init_resource::<Tool>().add_systems(Update, (use_tools, show_preview).chain());
}

/// The tool the controllers' triggers use.
#[derive(Resource, Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Tool {
    #[default]
    Strut,
    Thicken,
    Delete,
}

/// How near the model a controller's tip must be for a press to grab it, in metres.
const REACH_M: f32 = 0.005;
/// Thickening grows by this much per second held, up to its most, millimetres at print scale.
const THICKEN_MM_PER_S: f32 = 1.0;
const THICKEN_MOST_MM: f32 = 3.0;
/// Thickening reaches this far around the place pressed.
const THICKEN_RADIUS_MM: f64 = 6.0;
/// A strut shorter than this is a click, not a strut.
const SHORTEST_STRUT_MM: f32 = 2.0;

/// A press in progress: where on the model it started, how long it has been held, and where the
/// controller's tip is now.
#[derive(Component, Clone, Debug, PartialEq)]
pub struct Gesture {
    pub start: Vec3,
    pub held_s: f32,
    pub tip: Vec3,
}

/// The model the tools work on, where it is shown, and the profile its sizes come from.
#[derive(SystemParam)]
struct Target<'w> {
    current: Option<Res<'w, CurrentModel>>,
    placement: Option<Res<'w, ModelPlacement>>,
    profile: Res<'w, Profile>,
}

fn use_tools(
    mut commands: Commands,
    time: Res<Time>,
    tool: Res<Tool>,
    target: Target,
    mut controllers: Query<(Entity, &Controller, &Transform, Option<&mut Gesture>)>,
    mut edits: MessageWriter<Edit>,
) {
    let (Some(current), Some(placement), profile) = (target.current, target.placement, target.profile) else { return };
    // Metres in the world per millimetre of print.
    let metres_per_mm = 1e-3;
    let model_units_per_mm = f64::from(metres_per_mm / placement.scale);
    for (entity, controller, transform, gesture) in &mut controllers {
        let tip = transform.translation;
        match (controller.trigger, gesture) {
            (true, None) => {
                if placement.nearest_triangle(tip, REACH_M).is_some() {
                    commands.entity(entity).insert(Gesture { start: tip, held_s: 0.0, tip });
                }
            }
            (true, Some(mut gesture)) => {
                gesture.held_s += time.delta_secs();
                gesture.tip = tip;
            }
            (false, Some(gesture)) => {
                commands.entity(entity).remove::<Gesture>();
                let correction = match *tool {
                    Tool::Strut => (gesture.start.distance(tip) >= SHORTEST_STRUT_MM * metres_per_mm
                        && placement.nearest_triangle(tip, REACH_M).is_some())
                    .then(|| Correction::AddStrut {
                        from: placement.to_model(gesture.start),
                        to: placement.to_model(tip),
                        radius: STRUT_RADIUS_MM.max(profile.0.min_feature_mm()) * model_units_per_mm,
                    }),
                    Tool::Thicken => Some(Correction::Thicken {
                        centre: placement.to_model(gesture.start),
                        radius: THICKEN_RADIUS_MM * model_units_per_mm,
                        amount: f64::from((gesture.held_s * THICKEN_MM_PER_S).clamp(0.5, THICKEN_MOST_MM))
                            * model_units_per_mm,
                    }),
                    Tool::Delete => placement
                        .nearest_triangle(gesture.start, REACH_M)
                        .filter(|&t| t < current.model.triangles.len())
                        .map(|triangle| Correction::DeleteComponent { triangle }),
                };
                edits.write_batch(correction.map(Edit::Apply));
            }
            (false, None) => {}
        }
    }
}

/// The strut being drawn: a rod from the press to the tip.
#[derive(Component)]
pub struct StrutPreview;

fn show_preview(
    mut commands: Commands,
    tool: Res<Tool>,
    gestures: Query<&Gesture>,
    mut previews: Query<(Entity, &mut Transform), With<StrutPreview>>,
    mut meshes: ResMut<Assets<Mesh>>,
    mut materials: ResMut<Assets<StandardMaterial>>,
) {
    let drawn: Vec<&Gesture> = gestures.iter().filter(|_| *tool == Tool::Strut).collect();
    let mut previews = previews.iter_mut();
    for gesture in drawn {
        let length = gesture.start.distance(gesture.tip).max(1e-4);
        let middle = (gesture.start + gesture.tip) / 2.0;
        let along = (gesture.tip - gesture.start).normalize_or(Vec3::Y);
        let radius = (STRUT_RADIUS_MM * 1e-3) as f32;
        let transform = Transform::from_translation(middle)
            .with_rotation(Quat::from_rotation_arc(Vec3::Y, along))
            .with_scale(Vec3::new(radius, length, radius));
        match previews.next() {
            Some((_, mut at)) => *at = transform,
            None => {
                commands.spawn((
                    StrutPreview,
                    Mesh3d(meshes.add(Cylinder::new(1.0, 1.0))),
                    MeshMaterial3d(materials.add(StandardMaterial {
                        base_color: Color::srgba(1.0, 0.85, 0.2, 0.7),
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
