//! `printready export MODEL -o OUT`: the model for the slicer at its print size, as its shells or
//! (`--solid`) as one closed surface; a rejected model only with `--force`.

use super::{ModelOptions, OK, REJECTED, display};
use crate::text::summary;
use clap::Args;
use printready_core::io::export::{ExportFormat, Exported, export as export_shells, export_solid};
use printready_core::io::import::load_path;
use printready_core::report::ModelReport;
use printready_core::{Model, PrintProfile};
use std::path::{Path, PathBuf};

#[derive(Args, Debug)]
pub struct ExportArgs {
    #[arg(value_name = "MODEL")]
    pub model: PathBuf,
    /// Output file: .stl, .3mf or .obj (with its .mtl beside it).
    #[arg(short, long, value_name = "OUT")]
    pub output: PathBuf,
    /// ASCII STL instead of binary.
    #[arg(long)]
    pub ascii: bool,
    /// Export even when the checks reject the model.
    #[arg(long)]
    pub force: bool,
    /// Write the union of all shells as one closed surface, so the slicer has nothing to repair.
    #[arg(long)]
    pub solid: bool,
    #[command(flatten)]
    pub options: ModelOptions,
}

pub(super) fn run(args: &ExportArgs) -> Result<u8, String> {
    let profile = args.options.profile()?;
    let format = ExportFormat::for_path(&args.output, args.ascii).map_err(|e| e.to_string())?;
    let file = display(&args.model);
    let loaded = load_path(&args.model, &args.options.import());
    let report = ModelReport::new(&file, &loaded, &profile);
    let loaded = loaded.map_err(|e| format!("{file}: cannot be read: {e}"))?;
    if !report.approved && !args.force {
        print!("{}", summary::model_report(&report, &profile));
        eprintln!("printready: not exported because the checks reject the model; --force exports it anyway");
        return Ok(REJECTED);
    }
    let done = write(&loaded.model, &args.output, format, &profile, args.solid)?;
    let names: Vec<String> = done.files.iter().map(|p| display(p)).collect();
    println!(
        "wrote {}: {} triangles, {:.1} x {:.1} x {:.1} mm",
        names.join(" and "),
        done.triangles,
        done.size_mm.x,
        done.size_mm.y,
        done.size_mm.z
    );
    Ok(OK)
}

/// Exports `model` at the profile's size, as one solid or as its shells, saying what was repaired.
pub(super) fn write(
    model: &Model,
    path: &Path,
    format: ExportFormat,
    profile: &PrintProfile,
    solid: bool,
) -> Result<Exported, String> {
    let done = if solid {
        export_solid(model, path, format, profile)
    } else {
        export_shells(model, path, format, profile.target_size_mm)
    }
    .map_err(|e| e.to_string())?;
    for sentence in summary::repairs(&done.repairs) {
        println!("{sentence}");
    }
    Ok(done)
}
