//! A [`Controller`] is one hand's buttons, its pose the entity's transform (the tip at its
//! translation), and [`ControllerSystems`] the order they are read and used in.

use crate::schedule::AppSystems;
use bevy::prelude::*;

pub(super) fn plugin(app: &mut App) {
    app.register_type::<Controller>().configure_sets(
        Update,
        (ControllerSystems::Read, ControllerSystems::Route, ControllerSystems::Use).chain().in_set(AppSystems::Input),
    );
}

/// The controllers' part of [`AppSystems::Input`]: devices write their controllers, a panel in the
/// world takes the presses aimed at it, then the tools, the grab and the stick use what is left.
#[derive(SystemSet, Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum ControllerSystems {
    Read,
    Route,
    Use,
}

#[derive(Reflect, Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Hand {
    Left,
    #[default]
    Right,
}

/// A hand's buttons; its pose is the entity's [`Transform`].
#[derive(Component, Reflect, Clone, Debug, Default, PartialEq)]
#[reflect(Component)]
#[require(Transform)]
pub struct Controller {
    pub hand: Hand,
    pub trigger: bool,
    pub grip: bool,
    /// Thumbstick or touchpad, each axis from -1 to 1.
    pub stick: Vec2,
}
