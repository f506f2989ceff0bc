//! The delete tool: a click on a piece removes it (its component: the triangles joined to the one
//! clicked).

use super::gesture::{GestureEnded, REACH_M, Target, Tool, ToolSystems};
use crate::editing::history::Edit;
use bevy::prelude::*;
use printready_core::edit::corrections::Correction;

pub(super) fn plugin(app: &mut App) {
    app.add_systems(Update, delete_component.in_set(ToolSystems));
}

fn delete_component(mut ended: MessageReader<GestureEnded>, target: Target, mut edits: MessageWriter<Edit>) {
    let (Some(current), Some(placement)) = (&target.current, &target.placement) else { return };
    for GestureEnded { gesture, .. } in ended.read().filter(|e| e.tool == Tool::Delete) {
        let clicked =
            placement.nearest_triangle(gesture.start, REACH_M).filter(|&t| t < current.model().triangles.len());
        edits.write_batch(clicked.map(|triangle| Edit::Apply(Correction::DeleteComponent { triangle })));
    }
}
