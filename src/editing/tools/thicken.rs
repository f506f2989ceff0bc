//! The thicken tool: hold the trigger on a thin place; on release the surface around it moves out,
//! the more the longer it was held.

use super::gesture::{GestureEnded, Target, Tool, ToolSystems};
use crate::editing::history::Edit;
use bevy::prelude::*;
use printready_core::edit::corrections::Correction;

pub(super) fn plugin(app: &mut App) {
    app.add_systems(Update, thicken.in_set(ToolSystems));
}

/// Thickening grows by this much per second held, from the least to the most, millimetres at
/// print size.
const MM_PER_S: f32 = 1.0;
const LEAST_MM: f32 = 0.5;
const MOST_MM: f32 = 3.0;
/// How far around the place pressed the surface moves.
const RADIUS_MM: f64 = 6.0;

fn thicken(mut ended: MessageReader<GestureEnded>, target: Target, mut edits: MessageWriter<Edit>) {
    let (Some(per_mm), Some(placement)) = (target.model_units_per_mm(), &target.placement) else { return };
    for GestureEnded { gesture, .. } in ended.read().filter(|e| e.tool == Tool::Thicken) {
        edits.write(Edit::Apply(Correction::Thicken {
            centre: placement.to_model(gesture.start),
            radius: RADIUS_MM * per_mm,
            amount: f64::from((gesture.held_s * MM_PER_S).clamp(LEAST_MM, MOST_MM)) * per_mm,
        }));
    }
}
