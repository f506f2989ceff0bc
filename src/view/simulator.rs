//! The simulator's window: each simulated hand drawn where it is, pointing where its ray goes, and
//! the legend of the keys with the hands they drive now, and what is wrong with the room's scene
//! file if anything is (the camera is the head's, see `camera`).

use crate::input::controller::Controller;
use crate::input::simulator::{LEGEND, SimulatedHand, Steered};
use crate::model::room::RoomFile;
use crate::palette;
use crate::schedule::AppSystems;
use crate::text::lang::Texts;
use bevy::gizmos::config::GizmoConfigStore;
use bevy::prelude::*;

pub fn plugin(app: &mut App) {
    app.add_systems(Startup, show_legend).add_systems(
        Update,
        (draw_hands.run_if(resource_exists::<GizmoConfigStore>), update_legend).in_set(AppSystems::Show),
    );
}

/// How long a hand's pointing line is drawn.
const POINTING_M: f32 = 0.08;
/// The sphere at a hand's tip.
const HAND_RADIUS_M: f32 = 0.012;

/// The legend's text.
#[derive(Component)]
struct Legend;

/// The legend: the hands picked, the keys, and the room file's problem (in English, as the file's
/// format and Bevy's messages are) if it has one.
fn legend_text(t: &Texts, steered: Steered, room_problem: Option<&str>) -> String {
    let picked = match steered {
        Steered::Right => "sim_right",
        Steered::Left => "sim_left",
        Steered::Both => "sim_both",
    };
    let keys: Vec<String> = LEGEND.iter().map(|key| t.get(key)).collect();
    let problem = room_problem.map(|p| format!("\n\n{p}")).unwrap_or_default();
    format!("{}\n{}{problem}", t.fill("sim_picked", &[("hands", t.get(picked).into())]), keys.join("\n"))
}

fn show_legend(t: Res<Texts>, mut commands: Commands) {
    commands.spawn((
        Legend,
        Node {
            position_type: PositionType::Absolute,
            right: Val::Px(8.0),
            top: Val::Px(8.0),
            padding: UiRect::all(Val::Px(6.0)),
            ..default()
        },
        BackgroundColor(palette::LEGEND_BACKGROUND),
        Text::new(legend_text(&t, Steered::default(), None)),
        TextFont { font_size: FontSize::Px(13.0), ..default() },
    ));
}

/// The hands picked, and the room file's problem, when either changes.
fn update_legend(
    t: Res<Texts>,
    steered: Res<Steered>,
    room: Option<Res<RoomFile>>,
    mut legends: Query<&mut Text, With<Legend>>,
) {
    if steered.is_changed() || room.as_ref().is_some_and(|r| r.is_changed()) {
        for mut text in &mut legends {
            text.0 = legend_text(&t, *steered, room.as_ref().and_then(|r| r.problem.as_deref()));
        }
    }
}

fn draw_hands(steered: Res<Steered>, hands: Query<(&Controller, &Transform), With<SimulatedHand>>, mut gizmos: Gizmos) {
    for (controller, at) in &hands {
        let colour = match (controller.trigger || controller.grip, steered.includes(controller.hand)) {
            (true, _) => palette::HAND_PRESSING,
            (false, true) => palette::HAND_PICKED,
            (false, false) => palette::HAND,
        };
        gizmos.sphere(Isometry3d::new(at.translation, at.rotation), HAND_RADIUS_M, colour);
        gizmos.line(at.translation, at.translation + at.forward() * POINTING_M, colour);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::text::lang::Language;

    #[test]
    fn the_legend_names_the_hands_picked_every_key_and_the_room_files_problem() {
        let t = Texts::of(Language::Nl);
        let legend = legend_text(&t, Steered::Both, Some("scenes/headset.scn.ron: 3:1: expected ','"));
        assert!(legend.starts_with("Simulator: beide handen gekozen\n"), "{legend}");
        assert!(LEGEND.iter().all(|key| legend.contains(&t.get(key))), "{legend}");
        assert!(legend.ends_with("\n\nscenes/headset.scn.ron: 3:1: expected ','"), "{legend}");
        assert!(!legend_text(&t, Steered::Right, None).contains("scn.ron"));
    }
}
