//! The steps layer: the five steps a model goes through, each with its analysis in the background
//! and its view on the model (connectedness, balance with its simulation, strength with the
//! cross-section viewer), the suggested fixes, the export, and the gate that opens each step.

pub mod balance;
pub mod connectedness;
pub mod export;
pub mod gate;
pub mod kept;
pub mod step;
pub mod strength;
pub mod suggestions;

use bevy::prelude::*;

pub(super) fn plugin(app: &mut App) {
    app.add_plugins((
        step::plugin,
        connectedness::plugin,
        balance::plugin,
        strength::plugin,
        suggestions::plugin,
        export::plugin,
        gate::plugin,
        kept::plugin,
    ));
}
