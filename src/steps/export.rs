//! The export step: saves the print beside the model, as one closed solid STL the slicer opens
//! without repair, in the background (the union takes a second or two), and says where it went.

use crate::model::background::{AnalysisThreads, Background};
use crate::model::current::{CurrentModel, Profile};
use crate::schedule::AppSystems;
use bevy::prelude::*;
use printready_core::io::export::{ExportError, ExportFormat, Exported, export_solid};
use std::path::{Path, PathBuf};

pub(super) fn plugin(app: &mut App) {
    app.add_message::<ExportPrint>().init_resource::<PrintExport>().add_systems(
        Update,
        (start_export.run_if(on_message::<ExportPrint>), finish_export).chain().in_set(AppSystems::Analyse),
    );
}

/// Asks to save the current model for the printer.
#[derive(Message, Clone, Copy, Debug, PartialEq, Eq)]
pub struct ExportPrint;

pub type PrintExport = Background<Result<Exported, ExportError>>;

/// Where the print of the model at `model` goes: beside it, so the child finds it where the model
/// is (`robot.obj` gives `robot-print.stl`).
pub fn print_path(model: &Path) -> PathBuf {
    let stem = model.file_stem().map_or_else(|| "model".into(), |s| s.to_string_lossy().into_owned());
    model.with_file_name(format!("{stem}-print.stl"))
}

fn start_export(
    mut requests: MessageReader<ExportPrint>,
    current: Option<Res<CurrentModel>>,
    (profile, threads): (Res<Profile>, Res<AnalysisThreads>),
    mut export: ResMut<PrintExport>,
) {
    requests.clear();
    let Some(current) = current else { return };
    let (model, profile, path) = (current.shared(), profile.0.clone(), print_path(current.path()));
    export.start(current.revision(), *threads, move || {
        // The panel says why in the child's words; the log keeps the details, in English.
        export_solid(&model, &path, ExportFormat::StlBinary, &profile)
            .inspect_err(|e| warn!("{}: not saved: {e}", path.display()))
    });
}

fn finish_export(current: Option<Res<CurrentModel>>, mut export: ResMut<PrintExport>) {
    export.finish(current.map(|c| c.revision()));
}
