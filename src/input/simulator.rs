//! The simulated headset: a head and two hands driven by the keyboard and the mouse, to playtest
//! the headset's scene on a desktop, as the thesis's VRTK simulator did (and Unity's XR Device
//! Simulator does). The hands are [`Controller`]s like the headset's, so the tools, the world
//! panel, the grab and the stick's undo run the headset's code.
//!
//! The keys ([`LEGEND`]): W, A, S, D move the head, Q and E lower and raise it, the right mouse
//! button held turns it; Tab picks the right hand, the left or both; the mouse moves the hands
//! picked across the view and the wheel nearer or farther (with both, the mouse's left-right
//! spreads them apart or together, for the two-hand grab's scaling); R held turns them instead;
//! the left mouse button is their trigger, G their grip, Z and X push their stick left and right.

use super::controller::{Controller, ControllerSystems, Hand};
use super::desk::{Desk, DeskTaken};
use bevy::prelude::*;

pub fn plugin(app: &mut App) {
    app.register_type::<Steered>()
        .register_type::<SimulatedHead>()
        .register_type::<SimulatedHand>()
        .init_resource::<Steered>()
        .init_resource::<DeskTaken>()
        .add_systems(Startup, spawn_head_and_hands)
        .add_systems(
            Update,
            (pick_hands, move_head, move_hands, press_buttons).chain().in_set(ControllerSystems::Read),
        );
}

/// What each key does, as the simulator's legend shows it: a line each, their keys in the
/// language files.
pub const LEGEND: &[&str] = &[
    "sim_head_move",
    "sim_head_height",
    "sim_head_turn",
    "sim_pick",
    "sim_hands_move",
    "sim_hands_depth",
    "sim_hands_turn",
    "sim_trigger",
    "sim_grip",
    "sim_stick",
    "sim_inspector",
];

/// Where the head starts: standing at the table, eyes 1.5 m up (where the world panel is turned
/// to), looking down between the model on it and the panel.
const HEAD_START: Vec3 = Vec3::new(0.0, 1.5, 0.0);
const LOOKING_AT: Vec3 = Vec3::new(-0.2, 0.95, -0.5);
/// Where the hands start: held in front, over the table, in the head's view.
const LEFT_START: Vec3 = Vec3::new(-0.2, 1.1, -0.35);
const RIGHT_START: Vec3 = Vec3::new(0.2, 1.1, -0.35);
const HEAD_M_PER_S: f32 = 1.0;
const TURN_RAD_PER_PIXEL: f32 = 0.004;
const HAND_M_PER_PIXEL: f32 = 0.001;
const HAND_M_PER_WHEEL_LINE: f32 = 0.02;

/// The simulated head: the eyes the simulator's window looks through.
#[derive(Component, Reflect, Clone, Copy, Debug, Default)]
#[reflect(Component)]
#[require(Transform)]
pub struct SimulatedHead;

/// A simulated hand.
#[derive(Component, Reflect, Clone, Copy, Debug, Default)]
#[reflect(Component)]
pub struct SimulatedHand;

/// The hands the mouse and the buttons drive.
#[derive(Resource, Reflect, Clone, Copy, Debug, Default, PartialEq, Eq)]
#[reflect(Resource)]
pub enum Steered {
    #[default]
    Right,
    Left,
    Both,
}

/// Whether the simulator drives the hands (its plugin is added): the flat screen's mouse and
/// camera give way to it.
pub fn simulating(steered: Option<Res<Steered>>) -> bool {
    steered.is_some()
}

impl Steered {
    /// Whether `hand` is one of those picked.
    pub fn includes(self, hand: Hand) -> bool {
        match self {
            Steered::Both => true,
            Steered::Right => hand == Hand::Right,
            Steered::Left => hand == Hand::Left,
        }
    }
}

fn spawn_head_and_hands(mut commands: Commands) {
    commands.spawn((
        Name::new("head"),
        SimulatedHead,
        Transform::from_translation(HEAD_START).looking_at(LOOKING_AT, Vec3::Y),
    ));
    for (hand, at, name) in [(Hand::Left, LEFT_START, "left hand"), (Hand::Right, RIGHT_START, "right hand")] {
        commands.spawn((
            Name::new(name),
            SimulatedHand,
            Controller { hand, ..default() },
            Transform::from_translation(at).looking_to(Vec3::NEG_Z, Vec3::Y),
        ));
    }
}

fn pick_hands(desk: Desk, mut steered: ResMut<Steered>) {
    if desk.keys().is_some_and(|k| k.just_pressed(KeyCode::Tab)) {
        *steered = match *steered {
            Steered::Right => Steered::Left,
            Steered::Left => Steered::Both,
            Steered::Both => Steered::Right,
        };
    }
}

/// W, A, S, D and Q, E move the head along its view (kept level); the right button turns it.
fn move_head(desk: Desk, time: Res<Time>, mut head: Query<&mut Transform, With<SimulatedHead>>) {
    let Ok(mut head) = head.single_mut() else { return };
    let forward = head.forward().with_y(0.0).normalize_or_zero();
    let right = head.right().with_y(0.0).normalize_or_zero();
    let step = forward * desk.axis(KeyCode::KeyS, KeyCode::KeyW)
        + right * desk.axis(KeyCode::KeyA, KeyCode::KeyD)
        + Vec3::Y * desk.axis(KeyCode::KeyQ, KeyCode::KeyE);
    head.translation += step * HEAD_M_PER_S * time.delta_secs();
    if desk.clicked(MouseButton::Right) {
        let turn = desk.motion() * TURN_RAD_PER_PIXEL;
        let (yaw, pitch, _) = head.rotation.to_euler(EulerRot::YXZ);
        head.rotation = Quat::from_euler(EulerRot::YXZ, yaw - turn.x, (pitch - turn.y).clamp(-1.4, 1.4), 0.0);
    }
}

/// The simulated hands, apart from the head.
type Hands<'w, 's, C> = Query<'w, 's, (C, &'static mut Transform), (With<SimulatedHand>, Without<SimulatedHead>)>;

/// The mouse moves the hands picked across the head's view, the wheel along it; R held turns them.
fn move_hands(
    desk: Desk,
    steered: Res<Steered>,
    head: Query<&Transform, With<SimulatedHead>>,
    mut hands: Hands<&Controller>,
) {
    let Ok(head) = head.single() else { return };
    // The right button turns the head, not the hands.
    if desk.clicked(MouseButton::Right) {
        return;
    }
    let (delta, wheel) = (desk.motion(), desk.wheel());
    for (controller, mut hand) in hands.iter_mut().filter(|(c, _)| steered.includes(c.hand)) {
        if desk.held(KeyCode::KeyR) {
            let turn = Quat::from_axis_angle(*head.up(), -delta.x * TURN_RAD_PER_PIXEL)
                * Quat::from_axis_angle(*head.right(), -delta.y * TURN_RAD_PER_PIXEL);
            hand.rotation = turn * hand.rotation;
            continue;
        }
        // With both hands picked, left-right moves them apart or together.
        let across = if *steered == Steered::Both && controller.hand == Hand::Left { -delta.x } else { delta.x };
        hand.translation += (head.right() * across - head.up() * delta.y) * HAND_M_PER_PIXEL
            + head.forward() * wheel * HAND_M_PER_WHEEL_LINE;
    }
}

/// The left mouse button, G, Z and X on the hands picked; the others let go.
fn press_buttons(desk: Desk, steered: Res<Steered>, mut hands: Query<&mut Controller, With<SimulatedHand>>) {
    let stick = Vec2::new(desk.axis(KeyCode::KeyZ, KeyCode::KeyX), 0.0);
    for mut controller in &mut hands {
        let picked = steered.includes(controller.hand);
        controller.trigger = picked && desk.clicked(MouseButton::Left);
        controller.grip = picked && desk.held(KeyCode::KeyG);
        controller.stick = if picked { stick } else { Vec2::ZERO };
    }
}
