//! The export step: saves the print beside the model (or in the [`PrintFolder`]), as one closed
//! solid STL the slicer opens without repair, in the background (the union takes a second or two),
//! and says where it went.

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

/// Where prints go instead of beside their models (the open day's demo writes nothing there).
#[derive(Resource, Clone, Debug, PartialEq, Eq)]
pub struct PrintFolder(pub PathBuf);

/// The print's file name for the model at `model`: `robot.obj` gives `robot-print.stl`.
pub fn print_name(model: &Path) -> String {
    let stem = model.file_stem().map_or_else(|| "model".into(), |s| s.to_string_lossy().into_owned());
    format!("{stem}-print.stl")
}

/// Where the print of the model at `model` goes: beside it, so the child finds it where the model
/// is, or in `folder` when there is one.
pub fn print_path(model: &Path, folder: Option<&PrintFolder>) -> PathBuf {
    let name = print_name(model);
    folder.map_or_else(|| model.with_file_name(&name), |PrintFolder(folder)| folder.join(&name))
}

fn start_export(
    mut requests: MessageReader<ExportPrint>,
    current: Option<Res<CurrentModel>>,
    (profile, threads): (Res<Profile>, Res<AnalysisThreads>),
    folder: Option<Res<PrintFolder>>,
    mut export: ResMut<PrintExport>,
) {
    requests.clear();
    let Some(current) = current else { return };
    let path = print_path(current.path(), folder.as_deref());
    let (model, profile) = (current.shared(), profile.0.clone());
    export.start(current.revision(), *threads, move || {
        if let Some(folder) = path.parent() {
            // The print folder may not be there yet; a failure shows as the save's own.
            let _ = std::fs::create_dir_all(folder);
        }
        // The panel says why in the child's words; the log keeps the details, in English.
        export_solid(&model, &path, ExportFormat::StlBinary, &profile)
            .inspect_err(|e| warn!("{}: not saved: {e}", path.display()))
    });
}

fn finish_export(current: Option<Res<CurrentModel>>, mut export: ResMut<PrintExport>) {
    export.finish(current.map(|c| c.revision()));
}
