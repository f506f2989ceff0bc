//! The pedestal tool: a slider in the panel sets the height of a pedestal under the model's whole
//! footprint (previewed live), a button adds it.

use super::draft::Draft;
use crate::model::placement::ModelPlacement;
use crate::schedule::AppSystems;
use bevy::prelude::*;
use printready_core::edit::corrections::Correction;

pub(super) fn plugin(app: &mut App) {
    app.init_resource::<PedestalHeight>()
        .add_systems(Update, draft_pedestal.run_if(resource_changed::<PedestalHeight>).in_set(AppSystems::Input));
}

/// The slider's height in millimetres at print size; 0 is no pedestal.
#[derive(Resource, Clone, Copy, Debug, Default, PartialEq)]
pub struct PedestalHeight(pub f32);

fn draft_pedestal(height: Res<PedestalHeight>, placement: Option<Res<ModelPlacement>>, mut draft: ResMut<Draft>) {
    let Some(placement) = placement else { return };
    let height_units = f64::from(height.0) * placement.model_units_per_mm();
    draft.0 = (height.0 > 0.0).then_some(Correction::AddPedestal { height: height_units });
}
