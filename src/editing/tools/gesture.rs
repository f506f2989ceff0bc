//! The one gesture every tool that works on the model uses, by any [`Controller`]: press on the
//! model, move, release. Each controller's gesture is followed here, and its end is sent to the
//! tool in hand.

use crate::input::controller::{Controller, ControllerSystems};
use crate::input::mouse::MouseController;
use crate::model::current::{CurrentModel, Profile};
use crate::model::placement::ModelPlacement;
use crate::palette;
use crate::schedule::AppSystems;
use bevy::ecs::system::SystemParam;
use bevy::gizmos::config::GizmoConfigStore;
use bevy::prelude::*;

pub(super) fn plugin(app: &mut App) {
    app.init_resource::<Tool>()
        .add_message::<GestureEnded>()
        .configure_sets(Update, ToolSystems.in_set(ControllerSystems::Use))
        .add_systems(Update, follow_gestures.before(ToolSystems).in_set(ControllerSystems::Use))
        .add_systems(Update, draw_tips.run_if(resource_exists::<GizmoConfigStore>).in_set(AppSystems::Show));
}

/// The tool the controllers' triggers use.
#[derive(Resource, Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Tool {
    #[default]
    Strut,
    Thicken,
    Delete,
}

/// The tools' own systems, which run after the gestures are followed.
#[derive(SystemSet, Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub(super) struct ToolSystems;

/// How near the model a controller's tip must be for a press to grab it, in metres.
pub(super) const REACH_M: f32 = 0.005;

/// A press in progress: where on the model it started, how long it has been held, and where the
/// controller's tip is now.
#[derive(Component, Clone, Debug, PartialEq)]
pub struct Gesture {
    pub start: Vec3,
    pub held_s: f32,
    pub tip: Vec3,
}

/// A gesture that has ended: the tool in hand then and the gesture's last state.
#[derive(Message, Clone, Debug, PartialEq)]
pub(super) struct GestureEnded {
    pub tool: Tool,
    pub gesture: Gesture,
}

/// The model the tools work on, where it is shown, and the profile its sizes come from.
#[derive(SystemParam)]
pub(super) struct Target<'w> {
    pub current: Option<Res<'w, CurrentModel>>,
    pub placement: Option<Res<'w, ModelPlacement>>,
    pub profile: Res<'w, Profile>,
}

impl Target<'_> {
    /// Model units per millimetre of print (the world is in metres).
    pub fn model_units_per_mm(&self) -> Option<f64> {
        self.placement.as_ref().map(|p| p.model_units_per_mm())
    }

    /// Whether a controller's tip is at the model.
    pub fn touches(&self, tip: Vec3) -> bool {
        self.placement.as_ref().is_some_and(|p| p.nearest_triangle(tip, REACH_M).is_some())
    }
}

/// How far the aiming ray reaches ahead of a controller with the strut tool: the thesis's children
/// did not see that the strut starts at the controller.
const AIMING_RAY_M: f32 = 0.05;

/// A dot at each hand's tip, and with the strut tool a short ray ahead of it (the mouse has its
/// cursor).
fn draw_tips(
    tool: Res<Tool>,
    controllers: Query<(&Controller, &Transform), Without<MouseController>>,
    mut gizmos: Gizmos,
) {
    for (controller, at) in &controllers {
        let radius = if controller.trigger { 0.003 } else { 0.002 };
        gizmos.sphere(Isometry3d::from_translation(at.translation), radius, palette::TOOL);
        if *tool == Tool::Strut {
            gizmos.line(at.translation, at.translation + at.forward() * AIMING_RAY_M, palette::TOOL);
        }
    }
}

fn follow_gestures(
    mut commands: Commands,
    time: Res<Time>,
    tool: Res<Tool>,
    target: Target,
    mut controllers: Query<(Entity, &Controller, &Transform, Option<&mut Gesture>)>,
    mut ended: MessageWriter<GestureEnded>,
) {
    for (entity, controller, transform, gesture) in &mut controllers {
        let tip = transform.translation;
        match (controller.trigger, gesture) {
            (true, None) if target.touches(tip) => {
                commands.entity(entity).insert(Gesture { start: tip, held_s: 0.0, tip });
            }
            (true, Some(mut gesture)) => {
                gesture.held_s += time.delta_secs();
                gesture.tip = tip;
            }
            (false, Some(gesture)) => {
                commands.entity(entity).remove::<Gesture>();
                ended.write(GestureEnded { tool: *tool, gesture: Gesture { tip, ..gesture.clone() } });
            }
            _ => {}
        }
    }
}
