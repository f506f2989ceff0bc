//! The flatten tool: a slider in the panel sets how much of the model's height, from the bottom, is
//! pressed flat into a foot (previewed live), a button flattens it.

use super::draft::Draft;
use crate::schedule::AppSystems;
use bevy::prelude::*;
use printready_core::edit::corrections::Correction;

pub(super) fn plugin(app: &mut App) {
    app.init_resource::<FlattenPercent>()
        .add_systems(Update, draft_flattening.run_if(resource_changed::<FlattenPercent>).in_set(AppSystems::Input));
}

/// The slider's share of the height, in percent; 0 is none.
#[derive(Resource, Clone, Copy, Debug, Default, PartialEq)]
pub struct FlattenPercent(pub f32);

fn draft_flattening(percent: Res<FlattenPercent>, mut draft: ResMut<Draft>) {
    draft.0 = (percent.0 > 0.0).then(|| Correction::FlattenGround { fraction: f64::from(percent.0) / 100.0 });
}
