//! The desktop's keyboard and mouse, as the simulator and the open day's demo read them: where
//! there are any (a headless test adds them), and unless a window of the desktop's own (the
//! inspector) has them this frame.

use bevy::ecs::system::SystemParam;
use bevy::input::mouse::{AccumulatedMouseMotion, AccumulatedMouseScroll};
use bevy::prelude::*;

/// Whether a window drawn on the desktop itself (the inspector) has the mouse or the keyboard
/// this frame: the simulator leaves them to it.
#[derive(Resource, Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct DeskTaken {
    pub pointer: bool,
    pub keyboard: bool,
}

/// The keyboard and the mouse.
#[derive(SystemParam)]
pub struct Desk<'w> {
    keys: Option<Res<'w, ButtonInput<KeyCode>>>,
    buttons: Option<Res<'w, ButtonInput<MouseButton>>>,
    motion: Option<Res<'w, AccumulatedMouseMotion>>,
    scroll: Option<Res<'w, AccumulatedMouseScroll>>,
    taken: Option<Res<'w, DeskTaken>>,
}

impl Desk<'_> {
    fn taken(&self) -> DeskTaken {
        self.taken.as_deref().copied().unwrap_or_default()
    }

    pub fn keys(&self) -> Option<&ButtonInput<KeyCode>> {
        self.keys.as_deref().filter(|_| !self.taken().keyboard)
    }

    pub fn held(&self, key: KeyCode) -> bool {
        self.keys().is_some_and(|k| k.pressed(key))
    }

    /// -1, 0 or 1: `minus` or `plus` held.
    pub fn axis(&self, minus: KeyCode, plus: KeyCode) -> f32 {
        f32::from(u8::from(self.held(plus))) - f32::from(u8::from(self.held(minus)))
    }

    fn buttons(&self) -> Option<&ButtonInput<MouseButton>> {
        self.buttons.as_deref().filter(|_| !self.taken().pointer)
    }

    pub fn clicked(&self, button: MouseButton) -> bool {
        self.buttons().is_some_and(|b| b.pressed(button))
    }

    /// The mouse's motion this frame, in pixels.
    pub fn motion(&self) -> Vec2 {
        self.motion.as_ref().filter(|_| !self.taken().pointer).map_or(Vec2::ZERO, |m| m.delta)
    }

    /// The wheel's turn this frame, in lines.
    pub fn wheel(&self) -> f32 {
        self.scroll.as_ref().filter(|_| !self.taken().pointer).map_or(0.0, |s| s.delta.y)
    }

    /// Whether a key or a button is held, the mouse moved or the wheel turned this frame.
    pub fn gave_input(&self) -> bool {
        self.keys().is_some_and(|k| k.get_pressed().next().is_some())
            || self.buttons().is_some_and(|b| b.get_pressed().next().is_some())
            || self.motion() != Vec2::ZERO
            || self.wheel() != 0.0
    }
}
