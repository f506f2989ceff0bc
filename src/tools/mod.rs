//! The tools: one plugin per correction (`strut`, `thicken`, `delete_component`, `pedestal`,
//! `flatten_ground`), each a system over the core command of that name. The first three use one
//! gesture of any [`Controller`]: press on the model, move, release; this module follows each
//! controller's gesture and says when one ends. The last two are sliders in the panel, previewed
//! live as a [`Draft`].

mod delete_component;
mod draft;
mod flatten_ground;
mod pedestal;
mod strut;
mod thicken;

use crate::controllers::{Controller, MouseController};
use crate::model::{AppSystems, ControllerSystems, CurrentModel, ModelPlacement, Profile};
use bevy::ecs::system::SystemParam;
use bevy::gizmos::config::GizmoConfigStore;
use bevy::prelude::*;

pub use draft::{Draft, DraftView};
pub use flatten_ground::FlattenPercent;
pub use pedestal::PedestalHeight;
pub use strut::StrutPreview;

pub fn plugin(app: &mut App) {
    app.init_resource::<Tool>()
        .add_message::<GestureEnded>()
        .configure_sets(Update, ToolSystems.in_set(ControllerSystems::Use))
        .add_systems(Update, follow_gestures.before(ToolSystems).in_set(ControllerSystems::Use))
        .add_systems(Update, draw_tips.run_if(resource_exists::<GizmoConfigStore>).in_set(AppSystems::Show))
        .add_plugins((strut::plugin, thicken::plugin, delete_component::plugin))
        .add_plugins((draft::plugin, pedestal::plugin, flatten_ground::plugin));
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
struct ToolSystems;

/// How near the model a controller's tip must be for a press to grab it, in metres.
const REACH_M: f32 = 0.005;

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
struct GestureEnded {
    tool: Tool,
    gesture: Gesture,
}

/// The model the tools work on, where it is shown, and the profile its sizes come from.
#[derive(SystemParam)]
struct Target<'w> {
    current: Option<Res<'w, CurrentModel>>,
    placement: Option<Res<'w, ModelPlacement>>,
    profile: Res<'w, Profile>,
}

impl Target<'_> {
    /// Model units per millimetre of print (the world is in metres).
    fn model_units_per_mm(&self) -> Option<f64> {
        self.placement.as_ref().map(|p| p.model_units_per_mm())
    }

    /// Whether a controller's tip is at the model.
    fn touches(&self, tip: Vec3) -> bool {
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
    let colour = Color::srgb(1.0, 0.85, 0.2);
    for (controller, at) in &controllers {
        let radius = if controller.trigger { 0.003 } else { 0.002 };
        gizmos.sphere(Isometry3d::from_translation(at.translation), radius, colour);
        if *tool == Tool::Strut {
            gizmos.line(at.translation, at.translation + at.forward() * AIMING_RAY_M, colour);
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
